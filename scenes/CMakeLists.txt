# Scenes: EXR depth images, scene files, generators, ground truth. No SystemC here.
# An interface target until its sources land (issue 3), so that dependants can name it now.
add_library(we_scenes INTERFACE)
target_link_libraries(we_scenes INTERFACE we_ibrw we_config)
