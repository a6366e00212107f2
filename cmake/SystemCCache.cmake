# Finds the SystemC that scripts/bootstrap built and makes its C++ standard the project's.
# The cache key must match we_systemc_key in scripts/lib.sh.
set(WE_SYSTEMC_VERSION 2.3.4)
# SystemC's process coroutines: qt (QuickThreads) or pthreads (the asan preset's: ASan follows real
# threads' stacks, not QuickThreads' switches). A pthreads build has its own key, suffix -pthreads.
set(WE_SYSTEMC_COROUTINES qt CACHE STRING "SystemC's coroutines: qt or pthreads")
set_property(CACHE WE_SYSTEMC_COROUTINES PROPERTY STRINGS qt pthreads)
if(WE_SYSTEMC_COROUTINES STREQUAL "pthreads")
  set(_we_suffix -pthreads)
elseif(WE_SYSTEMC_COROUTINES STREQUAL "qt")
  set(_we_suffix "")
else()
  message(FATAL_ERROR "WE_SYSTEMC_COROUTINES=${WE_SYSTEMC_COROUTINES}: expected qt or pthreads")
endif()

if(DEFINED ENV{WARPENGINE_SYSTEMC_PREFIX})
  list(PREPEND CMAKE_PREFIX_PATH "$ENV{WARPENGINE_SYSTEMC_PREFIX}")
else()
  if(DEFINED ENV{WARPENGINE_CACHE})
    set(_we_cache "$ENV{WARPENGINE_CACHE}")
  elseif(DEFINED ENV{XDG_CACHE_HOME})
    set(_we_cache "$ENV{XDG_CACHE_HOME}/warpengine-sim")
  else()
    set(_we_cache "$ENV{HOME}/.cache/warpengine-sim")
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(_we_id clang)
  else()
    set(_we_id gnu)
  endif()
  # The standard is part of the key, so the bootstrap's standard (17) is the only one we look for.
  list(PREPEND CMAKE_PREFIX_PATH
       "${_we_cache}/systemc-${WE_SYSTEMC_VERSION}-${_we_id}-${CMAKE_CXX_COMPILER_VERSION}-cxx17${_we_suffix}")
endif()

find_package(SystemCLanguage ${WE_SYSTEMC_VERSION} CONFIG)
if(NOT SystemCLanguage_FOUND)
  message(FATAL_ERROR "SystemC ${WE_SYSTEMC_VERSION} not found for ${CMAKE_CXX_COMPILER_ID} "
          "${CMAKE_CXX_COMPILER_VERSION} with ${WE_SYSTEMC_COROUTINES} coroutines: run "
          "scripts/bootstrap --coroutines ${WE_SYSTEMC_COROUTINES} (or set WARPENGINE_SYSTEMC_PREFIX).")
endif()

if(NOT SystemC_CXX_STANDARD OR SystemC_CXX_STANDARD LESS 17)
  message(FATAL_ERROR "SystemC at ${SystemCLanguage_DIR} was built as C++${SystemC_CXX_STANDARD}; "
          "warpengine-sim needs C++17 or later: rebuild it with scripts/bootstrap.")
endif()
if(DEFINED CMAKE_CXX_STANDARD AND NOT CMAKE_CXX_STANDARD EQUAL SystemC_CXX_STANDARD)
  message(FATAL_ERROR "CMAKE_CXX_STANDARD=${CMAKE_CXX_STANDARD} but SystemC was built as "
          "C++${SystemC_CXX_STANDARD}: the two must match (SystemC checks its ABI at link time).")
endif()
set(CMAKE_CXX_STANDARD ${SystemC_CXX_STANDARD})
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
message(STATUS "SystemC ${SystemCLanguage_VERSION} (C++${SystemC_CXX_STANDARD}) from ${SystemCLanguage_DIR}")
