# libFuzzer executables of the readers, built only by the `fuzz` preset (clang,
# WE_FUZZ=ON); scripts/fuzz builds and runs them. No SystemC. The targets themselves (targets.cpp)
# are also compiled into the reliability test, which replays the inputs the fuzzers found.
add_library(we_fuzz_targets STATIC targets.cpp)
target_compile_options(we_fuzz_targets PRIVATE ${WE_WARNINGS})
target_link_libraries(we_fuzz_targets PUBLIC we_config we_scenes)

foreach(target config scene_file exr mesh)
  add_executable(fuzz_${target} fuzz_main.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE WE_FUZZ_TARGET=${target}_input)
  target_compile_options(fuzz_${target} PRIVATE ${WE_WARNINGS})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE we_fuzz_targets)
endforeach()

add_executable(fuzz_seeds seeds.cpp)
target_compile_options(fuzz_seeds PRIVATE ${WE_WARNINGS})
target_link_libraries(fuzz_seeds PRIVATE we_scenes)
target_include_directories(fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/testbench)  # reliability/bad_files.hpp

# The readers' tests that need no simulator, with these sanitizers (CI's sanitizer step, via
# scripts/test): the config and units tests, the EXR, scene-file and mesh-import tests, and the
# replay of what the fuzzers found. The same sources are also in the default build's test_config,
# test_scenes and test_reliability.
add_library(we_test_main STATIC ${PROJECT_SOURCE_DIR}/testbench/common/catch_main.cpp)
target_link_libraries(we_test_main PUBLIC Catch2::Catch2)
target_include_directories(we_test_main PUBLIC ${PROJECT_SOURCE_DIR}/testbench)
set(tb ${PROJECT_SOURCE_DIR}/testbench)
we_test(test_readers_sanitized
  SOURCES ${tb}/config/test_units.cpp ${tb}/config/test_config.cpp ${tb}/scenes/test_depth_image_io.cpp
          ${tb}/scenes/test_scene_file.cpp ${tb}/scenes/test_import.cpp ${tb}/scenes/test_mesh_import.cpp
          ${tb}/reliability/test_fuzz_regressions.cpp
  DEPS we_fuzz_targets)
target_include_directories(test_readers_sanitized PRIVATE ${tb}/scenes)
target_compile_definitions(test_readers_sanitized PRIVATE WE_CORPUS_DIR="${tb}/reliability/corpus")
