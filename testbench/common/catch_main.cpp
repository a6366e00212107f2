// Catch2's own main, for tests of plain-C++ parts.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
