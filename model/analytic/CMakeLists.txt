we_library(we_analytic SOURCES cost.cpp DEPS we_config nlohmann_json::nlohmann_json)
