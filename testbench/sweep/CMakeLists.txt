# scripts/sweep and scripts/report (issue 7), driven on a unit scene.
we_test(test_sweep SOURCES test_sweep.cpp DEPS we_config)
target_compile_definitions(test_sweep PRIVATE WE_SIM_EXE="$<TARGET_FILE:warpengine-sim>"
                           WE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_sweep warpengine-sim)
