# A test (cmake -P): scripts/lib.sh and the CMake side agree on SystemC's build.
#   -DROOT=<source dir> -DPRESETS=<CMakePresets.json> -DCXX=<compiler> -DCOROUTINES=<this tree's>
#   -DFOUND=<SystemCLanguage_DIR found> -DUSER_PREFIX=<WARPENGINE_SYSTEMC_PREFIX at configure, or empty>
# Checks (1) every configure preset's WE_SYSTEMC_COROUTINES (qt when absent) is what lib.sh's
# we_preset_coroutines gives that preset, so scripts/test bootstraps the SystemC the preset looks
# for, and (2) unless the user gave a prefix, the SystemC this tree found lives under the key
# lib.sh's we_systemc_key computes, so cmake/SystemCCache.cmake and lib.sh compute the same key.
function(lib_sh out)
  execute_process(COMMAND bash -c ". '${ROOT}/scripts/lib.sh' && ${ARGN}" OUTPUT_VARIABLE v RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "scripts/lib.sh: '${ARGN}' failed (${rc})")
  endif()
  set(${out} "${v}" PARENT_SCOPE)
endfunction()

file(READ "${PRESETS}" json)
string(JSON n LENGTH "${json}" configurePresets)
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${json}" configurePresets ${i} name)
  string(JSON want ERROR_VARIABLE absent GET "${json}" configurePresets ${i} cacheVariables WE_SYSTEMC_COROUTINES)
  if(absent)
    set(want qt)
  endif()
  lib_sh(got "we_preset_coroutines ${name}")
  if(NOT got STREQUAL want)
    message(FATAL_ERROR "preset ${name}: CMakePresets.json has WE_SYSTEMC_COROUTINES=${want}, "
            "scripts/lib.sh we_preset_coroutines gives '${got}'")
  endif()
  message(STATUS "preset ${name}: ${want} in both")
endforeach()

if(USER_PREFIX)
  message(STATUS "SystemC from WARPENGINE_SYSTEMC_PREFIX (${USER_PREFIX}): no cache key to compare")
  return()
endif()
lib_sh(key "CXX='${CXX}' we_systemc_key ${COROUTINES}")
# FOUND is <prefix>/lib/cmake/SystemCLanguage; the prefix's name is the key.
get_filename_component(prefix "${FOUND}/../../.." ABSOLUTE)
get_filename_component(found_key "${prefix}" NAME)
if(NOT found_key STREQUAL key)
  message(FATAL_ERROR "SystemC found under ${found_key} (${prefix}), but scripts/lib.sh's key is ${key}")
endif()
message(STATUS "SystemC key ${key} in both")
