# Functional IBRW kernels: plain C++, no SystemC; shared by scenes, host, model and golden renderer.
find_package(Threads REQUIRED)  # the golden renderer splits regions over threads
# SIMD: Highway (Debian libhwy-dev), its dynamic dispatch in libhwy.so.
find_package(hwy REQUIRED)
we_library(we_ibrw
  SOURCES camera.cpp warp.cpp tile.cpp box.cpp warpbuffer.cpp raster.cpp raster_simd.cpp reconstruct.cpp segment.cpp
          metrics.cpp render.cpp
  DEPS glm::glm Threads::Threads)
# The SIMD path must compute exactly what the scalar reference does: no fused multiply-adds.
set(simd_options -ffp-contract=off)
# The callgrind preset: Highway's AVX2 target alone (valgrind emulates no AVX-512), so the dispatch
# is static and libhwy.so, whose start-up code (RDTSCP) valgrind cannot run, is not linked. Its
# binaries need an AVX2 processor.
option(WE_SIMD_AVX2_ONLY "Compile the SIMD kernels for Highway's AVX2 target only, without libhwy.so" OFF)
if(WE_SIMD_AVX2_ONLY)
  # Highway's AVX2 target as the baseline: its target attributes (HWY_TARGET_STR) and SSE4's.
  list(APPEND simd_options -mavx2 -mbmi -mbmi2 -mfma -mf16c -mpclmul -maes)
  set_source_files_properties(raster_simd.cpp PROPERTIES COMPILE_DEFINITIONS HWY_COMPILE_ONLY_STATIC)
  target_include_directories(we_ibrw SYSTEM PRIVATE $<TARGET_PROPERTY:hwy::hwy,INTERFACE_INCLUDE_DIRECTORIES>)
else()
  target_link_libraries(we_ibrw PRIVATE hwy::hwy)
endif()
set_source_files_properties(raster_simd.cpp PROPERTIES COMPILE_OPTIONS "${simd_options}")
