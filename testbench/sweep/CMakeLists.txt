# scripts/sweep and scripts/report, driven on a unit scene.
we_test(test_sweep SOURCES test_sweep.cpp DEPS we_config)
target_compile_definitions(test_sweep PRIVATE WE_SIM_EXE="$<TARGET_FILE:warpengine-sim>"
                           WE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_sweep warpengine-sim)

# The Python package weexp's own unittest suites (testbench/sweep/python/test_*.py), one CTest test a
# file, with Debian's python3 as scripts/sweep runs it and the build's simulator. Exit code 77 is a
# skip (weexp_slurm without the Slurm packages); weexp_slurm runs alone (its cluster's 1-minute time
# limit is waited for, and it wants the machine's cores).
if(EXISTS /usr/bin/python3)
  set(WE_PYTHON3 /usr/bin/python3)
else()
  find_program(WE_PYTHON3 python3 REQUIRED)
endif()
file(GLOB we_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(file ${we_python_tests})
  get_filename_component(module ${file} NAME_WE)
  string(REPLACE "test_" "weexp_" name ${module})
  add_test(NAME ${name} COMMAND ${WE_PYTHON3} ${file} -v WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(${name} PROPERTIES LABELS "python" SKIP_RETURN_CODE 77
    ENVIRONMENT "WARPENGINE_SIM=$<TARGET_FILE:warpengine-sim>;WARPENGINE_CACHE=${PROJECT_BINARY_DIR}/test-cache;PYTHONDONTWRITEBYTECODE=1")
endforeach()
if(TEST weexp_slurm)
  set_tests_properties(weexp_slurm PROPERTIES LABELS "python;slurm" RUN_SERIAL ON TIMEOUT 300)
endif()
