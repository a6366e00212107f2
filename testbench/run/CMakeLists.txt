# The main job end to end: scene, host, engine and run folder together.
we_test(test_run SYSTEMC SOURCES test_golden.cpp DEPS we_host we_engine we_scenes)
we_test(test_run_cli SOURCES test_run_cli.cpp test_run_properties.cpp DEPS we_config)
target_compile_definitions(test_run_cli PRIVATE WE_SIM_EXE="$<TARGET_FILE:warpengine-sim>")
add_dependencies(test_run_cli warpengine-sim)
# The FST trace needs GTKWave's vcd2fst: a test of its own, skipped (saying why) where it is missing.
add_test(NAME run_cli_fst COMMAND test_run_cli "[.fst]" WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(run_cli_fst PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: vcd2fst"
                     ENVIRONMENT "WARPENGINE_CACHE=${PROJECT_BINARY_DIR}/test-cache")
