# Helpers that keep every part's CMakeLists short: one library a part, tests beside it.

option(WE_WERROR "Treat warnings in our code as errors" ON)
set(WE_SANITIZE "" CACHE STRING "Sanitizers for our code and tests, e.g. address,undefined")

set(WE_WARNINGS -Wall -Wextra -Wpedantic)
if(WE_WERROR)
  list(APPEND WE_WARNINGS -Werror)
endif()

if(WE_SANITIZE)
  add_compile_options(-fsanitize=${WE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${WE_SANITIZE})
endif()

# we_library(NAME SOURCES ... DEPS ...): a part's library, its headers included as "part/file.hpp".
function(we_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${WE_WARNINGS})
  target_link_libraries(${name} PUBLIC ${A_DEPS})
endfunction()

# we_test(NAME SOURCES ... DEPS ... [SYSTEMC] [LABELS label]): a Catch2 test binary whose test
# cases CTest runs one process each. SYSTEMC tests run inside sc_main (a SystemC kernel cannot be
# restarted in-process). LABELS gives every case a CTest label (`ctest -L stability`); one label only,
# since catch_discover_tests splits a property's value at semicolons.
function(we_test name)
  cmake_parse_arguments(A "SYSTEMC" "LABELS" "SOURCES;DEPS" ${ARGN})
  if(A_SYSTEMC)
    set(runner we_test_main_systemc)
  else()
    set(runner we_test_main)
  endif()
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${WE_WARNINGS})
  target_link_libraries(${name} PRIVATE ${runner} ${A_DEPS})
  set(labels)
  if(A_LABELS)
    set(labels LABELS "${A_LABELS}")
  endif()
  catch_discover_tests(${name}
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    # Tests make their scenes in the build tree, never in the user's cache. (One variable only:
    # catch_discover_tests splits a property's value at semicolons. The runners silence SystemC's banner.)
    PROPERTIES ENVIRONMENT "WARPENGINE_CACHE=${PROJECT_BINARY_DIR}/test-cache" ${labels})
endfunction()
