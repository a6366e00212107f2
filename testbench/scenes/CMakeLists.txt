# Tests of scenes/ (issue 3), and the generation benchmark (not a CTest case).
we_test(test_scenes SOURCES test_depth_image_io.cpp test_scene_file.cpp test_generators.cpp DEPS we_scenes)
