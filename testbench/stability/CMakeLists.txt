# The stability suite: each method driven to where it breaks, on small scenes (label `stability`).
we_test(test_stability SOURCES test_stability.cpp DEPS we_config LABELS stability)
target_compile_definitions(test_stability PRIVATE WE_SIM_EXE="$<TARGET_FILE:warpengine-sim>"
                           WE_STABILITY_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
                           WE_STABILITY_DIR="${PROJECT_BINARY_DIR}/stability")
add_dependencies(test_stability warpengine-sim)
