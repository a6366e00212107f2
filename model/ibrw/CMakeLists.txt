# Functional IBRW kernels: plain C++, no SystemC; shared by scenes, host, model and golden renderer.
find_package(Threads REQUIRED)  # the golden renderer splits regions over threads
# SIMD: Highway's headers (Debian libhwy-dev); the dispatch is ours, libhwy.so is not linked.
find_path(HWY_INCLUDE_DIR hwy/highway.h REQUIRED)
we_library(we_ibrw
  SOURCES camera.cpp warp.cpp tile.cpp box.cpp warpbuffer.cpp raster.cpp raster_simd.cpp reconstruct.cpp segment.cpp
          metrics.cpp render.cpp
  DEPS glm::glm Threads::Threads)
target_include_directories(we_ibrw SYSTEM PRIVATE "${HWY_INCLUDE_DIR}")
# The SIMD path must compute exactly what the scalar reference does: no fused multiply-adds.
set_source_files_properties(raster_simd.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
