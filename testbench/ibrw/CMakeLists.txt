# Tests of the functional IBRW kernels (plain C++, no SystemC kernel).
we_test(test_ibrw SOURCES test_camera.cpp test_warp.cpp test_box.cpp test_raster.cpp test_render.cpp test_segment.cpp
          test_metrics.cpp DEPS we_ibrw)
