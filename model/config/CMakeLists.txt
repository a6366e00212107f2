we_library(we_config SOURCES units.cpp params.cpp config.cpp derived.cpp input_file.cpp quoting.cpp yaml_input.cpp DEPS fmt::fmt yaml-cpp)
