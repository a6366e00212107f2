// Catch2 inside sc_main, for tests that elaborate a SystemC design: CTest runs each test case in a
// process of its own, since a SystemC kernel cannot be restarted once it has run.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdlib>
#include <systemc>

int sc_main(int argc, char* argv[]) { return Catch::Session().run(argc, argv); }

int main(int argc, char* argv[]) {
  ::setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", 0);  // keeps test discovery's output clean
  return sc_core::sc_elab_and_sim(argc, argv);
}
