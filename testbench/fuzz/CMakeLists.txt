# libFuzzer executables of the readers (issue 9), built only by the `fuzz` preset (clang,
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
