# The host-to-engine contract: headers only, plain C++, depending on nothing of ours.
add_library(we_contract INTERFACE)
target_include_directories(we_contract INTERFACE "${PROJECT_SOURCE_DIR}")
