we_test(test_config SOURCES test_units.cpp test_config.cpp DEPS we_config)
