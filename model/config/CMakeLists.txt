we_library(we_config SOURCES units.cpp params.cpp config.cpp derived.cpp DEPS fmt::fmt yaml-cpp)
