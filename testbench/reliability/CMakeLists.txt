# Reliability: the bad-input corpus, fuzz-found regressions, determinism, interruption
# and memory refusal, the data checks; all but the regressions run the real executable as a user runs it.
we_test(test_reliability
  SOURCES test_bad_input.cpp test_data_checks.cpp test_input_checks.cpp test_run_reliability.cpp test_outputs.cpp
          test_fuzz_regressions.cpp ${PROJECT_SOURCE_DIR}/testbench/fuzz/targets.cpp
  DEPS we_scenes we_config)
target_compile_definitions(test_reliability PRIVATE WE_SIM_EXE="$<TARGET_FILE:warpengine-sim>"
                                                    WE_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus"
                                                    WE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_reliability warpengine-sim)

# scripts/lib.sh and cmake/SystemCCache.cmake (and CMakePresets.json) agree on SystemC's key.
add_test(NAME "reliability: scripts/lib.sh and CMake agree on the SystemC build (coroutines, cache key)"
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DPRESETS=${PROJECT_SOURCE_DIR}/CMakePresets.json
          -DCXX=${CMAKE_CXX_COMPILER} -DCOROUTINES=${WE_SYSTEMC_COROUTINES} -DFOUND=${SystemCLanguage_DIR}
          "-DUSER_PREFIX=$ENV{WARPENGINE_SYSTEMC_PREFIX}" -P ${PROJECT_SOURCE_DIR}/cmake/CheckSystemCKey.cmake)
