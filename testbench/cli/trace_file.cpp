// sim.trace_format fst: trace.vcd converted by vcd2fst.
#include "testbench/cli/trace_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "testbench/cli/spawn.hpp"

namespace we::cli {
namespace fs = std::filesystem;

std::string trace_converter(const config::Config& cfg) {
  if (!cfg.flag("sim.trace") || cfg.choice("sim.fidelity") == "analytic" || cfg.choice("sim.trace_format") != "fst")
    return {};
  std::string exe = find_on_path("vcd2fst");
  if (exe.empty())
    throw std::invalid_argument(
        "sim.trace_format: fst needs vcd2fst, which is not on PATH: install Debian's gtkwave "
        "package (apt-get install gtkwave), or set sim.trace_format: vcd");
  return exe;
}

void convert_trace(const fs::path& base, const std::string& vcd2fst) {
  const fs::path vcd = fs::path(base.string() + ".vcd"), fst = fs::path(base.string() + ".fst");
  const fs::path partial = fs::path(fst.string() + ".partial"), log = fs::path(base.string() + ".vcd2fst.log");
  const int rc = spawn({vcd2fst, "--vcdname", vcd.string(), "--fstname", partial.string()}, log);
  std::error_code ec;
  if (rc != 0 || !fs::is_regular_file(partial, ec)) {
    const std::string why = last_line(log);
    fs::remove(partial, ec);
    fs::remove(log, ec);
    throw std::runtime_error(fmt::format("sim.trace_format fst: {} failed (exit {}) on {}{}{}", vcd2fst, rc,
                                         vcd.filename().string(), why.empty() ? "" : ": ", why));
  }
  fs::rename(partial, fst);
  fs::remove(log);
  fs::remove(vcd);
  // The save file names its dump relative to itself, as the engine wrote it.
  const fs::path gtkw = fs::path(base.string() + ".gtkw");
  std::ifstream in(gtkw);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string from = fmt::format("[dumpfile] \"{}\"", vcd.filename().string());
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("convert_trace: " + gtkw.string() + " names no " + from);
  s.replace(at, from.size(), fmt::format("[dumpfile] \"{}\"", fst.filename().string()));
  std::ofstream out(gtkw, std::ios::trunc);
  out << s;
  if (!out.flush()) throw std::runtime_error("cannot write " + gtkw.string());
}

}  // namespace we::cli
