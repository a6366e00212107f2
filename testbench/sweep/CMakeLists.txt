# scripts/sweep and scripts/report (issue 7), driven on a unit scene.
we_test(test_sweep SOURCES test_sweep.cpp DEPS we_config)
target_compile_definitions(test_sweep PRIVATE WE_SIM_EXE="$<TARGET_FILE:warpengine-sim>"
                           WE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_sweep warpengine-sim)

# The Python package weexp's own unittest suites (testbench/sweep/python/test_*.py), one CTest test a
# file, with Debian's python3 as scripts/sweep runs it and the build's simulator.
if(EXISTS /usr/bin/python3)
  set(WE_PYTHON3 /usr/bin/python3)
else()
  find_program(WE_PYTHON3 python3 REQUIRED)
endif()
file(GLOB we_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(file ${we_python_tests})
  get_filename_component(module ${file} NAME_WE)
  string(REPLACE "test_" "weexp_" name ${module})
  add_test(NAME ${name} COMMAND ${WE_PYTHON3} -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(${name} PROPERTIES LABELS "python"
    ENVIRONMENT "WARPENGINE_SIM=$<TARGET_FILE:warpengine-sim>;WARPENGINE_CACHE=${PROJECT_BINARY_DIR}/test-cache;PYTHONDONTWRITEBYTECODE=1")
endforeach()
