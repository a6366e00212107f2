# SystemC tests: every test case elaborates a design, so CTest runs each in a process of its own.
we_test(test_engine SYSTEMC SOURCES test_links.cpp test_engine.cpp test_accumulator.cpp DEPS we_engine we_harness we_cli)

# The differential test: the engine at `at` and an independent event simulator (des/, Python, no
# shared code) on random small frames, every node's finish within 1 ps.
add_executable(engine_case engine_case.cpp)
target_compile_options(engine_case PRIVATE ${WE_WARNINGS})
target_link_libraries(engine_case PRIVATE we_engine yaml-cpp)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME engine.des.unit COMMAND ${Python3_EXECUTABLE} -m unittest discover -s "${CMAKE_CURRENT_SOURCE_DIR}/des")
add_test(NAME engine.des.differential
         COMMAND ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/des/differential.py" --engine $<TARGET_FILE:engine_case>
                 --seed 1 --count 1000)
set_tests_properties(engine.des.differential PROPERTIES ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE" TIMEOUT 900)
