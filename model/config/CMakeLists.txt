we_library(we_config SOURCES units.cpp params.cpp config.cpp DEPS fmt::fmt yaml-cpp)
