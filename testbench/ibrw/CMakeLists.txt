we_test(test_ibrw SOURCES test_camera.cpp DEPS we_ibrw)
