// sim.trace_format: the engine writes trace.vcd; for `fst` the run converts it with GTKWave's
// vcd2fst (Debian's gtkwave package) into trace.fst, and trace.gtkw is pointed at that.
#pragma once

#include <filesystem>
#include <string>

#include "model/config/config.hpp"

namespace we::cli {

// The vcd2fst to convert this run's trace with: "" when the run writes no FST (no trace, analytic,
// or sim.trace_format vcd). Throws std::invalid_argument, one line, when FST is asked for and
// vcd2fst is not on PATH: checked before the run, not after it.
std::string trace_converter(const config::Config& cfg);

// Converts `base`.vcd to `base`.fst with `vcd2fst` (into a temporary name, renamed when complete),
// removes the VCD and points `base`.gtkw at the FST. Throws std::runtime_error if vcd2fst fails.
void convert_trace(const std::filesystem::path& base, const std::string& vcd2fst);

}  // namespace we::cli
