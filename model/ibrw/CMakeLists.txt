# Functional IBRW kernels: plain C++, no SystemC; shared by scenes, host, model and golden renderer.
we_library(we_ibrw SOURCES camera.cpp DEPS glm::glm)
