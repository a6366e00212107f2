# Functional IBRW kernels: plain C++, no SystemC; shared by scenes, host, model and golden renderer.
find_package(Threads REQUIRED)  # the golden renderer splits regions over threads
we_library(we_ibrw
  SOURCES camera.cpp warp.cpp tile.cpp box.cpp warpbuffer.cpp raster.cpp reconstruct.cpp segment.cpp
          metrics.cpp render.cpp
  DEPS glm::glm Threads::Threads)
