// The warpengine-sim executable: our own main (it takes precedence over SystemC's) silences the
// kernel's banner, so a command's output is only its own, then SystemC calls sc_main.
#include <cstdlib>
#include <systemc>

#include "testbench/cli/app.hpp"

int sc_main(int argc, char* argv[]) {
  // The kernel's informational reports (trace timescale and the like) are not the user's business;
  // warnings and errors still show.
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  return we::cli::run(argc, argv);
}

int main(int argc, char* argv[]) {
  ::setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", 0);
  return sc_core::sc_elab_and_sim(argc, argv);
}
