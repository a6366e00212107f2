# SystemC tests: every test case elaborates a design, so CTest runs each in a process of its own.
we_test(test_engine SYSTEMC SOURCES test_links.cpp test_engine.cpp test_accumulator.cpp DEPS we_engine we_harness we_cli)
