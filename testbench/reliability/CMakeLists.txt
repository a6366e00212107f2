# Reliability (issue 9): the bad-input corpus, fuzz-found regressions, determinism, interruption
# and memory refusal; all but the regressions run the real executable as a user runs it.
we_test(test_reliability
  SOURCES test_bad_input.cpp test_run_reliability.cpp test_fuzz_regressions.cpp ${PROJECT_SOURCE_DIR}/testbench/fuzz/targets.cpp
  DEPS we_scenes we_config)
target_compile_definitions(test_reliability PRIVATE WE_SIM_EXE="$<TARGET_FILE:warpengine-sim>"
                                                    WE_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
add_dependencies(test_reliability warpengine-sim)
