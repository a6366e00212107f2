# Tests of the functional IBRW kernels (plain C++, no SystemC kernel).
we_test(test_ibrw SOURCES test_camera.cpp test_warp.cpp test_box.cpp test_raster.cpp test_render.cpp test_segment.cpp
          test_metrics.cpp test_reconstruct.cpp DEPS we_ibrw)
# Issue 4's quality criterion on a built-in scene (ray cast into the test cache, scenes/).
we_test(test_ibrw_quality SOURCES test_quality.cpp DEPS we_ibrw we_scenes)

# Kernel micro-benchmarks (run by hand or by scripts/bench; not a CTest test).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_ibrw bench_ibrw.cpp)
  target_compile_options(bench_ibrw PRIVATE ${WE_WARNINGS})
  target_link_libraries(bench_ibrw PRIVATE we_ibrw benchmark::benchmark)
endif()
