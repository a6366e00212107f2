// The GTKWave save file of a trace, and the nodes' state names.
#include "model/engine/trace_layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "model/engine/node/node.hpp"

namespace we::model {

namespace {
// GTKWave's trace flags (its save-file format, in hex): decimal, signed (an idle node's region is
// -1), right-justified, translated by a filter file; a group's first and last line.
constexpr unsigned kDecimal = 0x4 | 0x20, kSigned = 0x400 | 0x20, kTranslated = 0x2000;
constexpr unsigned kGroupBegin = 0x800000 | 0x200, kGroupEnd = 0x1000000 | 0x200;
}  // namespace

std::string TraceLayout::gtkw(const std::string& vcd_file, const std::string& filter_file,
                              const sc_core::sc_time& span) const {
  // GTKWave's zoom Z shows about 2^-Z / 200 time units (ps here) a pixel (measured on 3.3.118): the
  // span on the 600 or so pixels of its default window's waves.
  const double zoom = -std::log2(std::max(1.0, span.to_seconds() * 1e12) / 2.5);
  std::string s =
      fmt::format("[*] warpengine-sim trace: gtkwave {}\n[dumpfile] \"{}\"\n[timestart] 0\n*{:.6f} -1{}\n",
                  vcd_file.substr(0, vcd_file.rfind('.')) + ".gtkw", vcd_file, zoom, std::string(26 * 3, ' '));
  std::string open;
  const auto close = [&] {
    if (!open.empty()) s += fmt::format("@{:x}\n-{}\n", kGroupEnd, open);
  };
  for (const auto& sig : signals_) {
    if (sig.group != open) {
      close();
      open = sig.group;
      s += fmt::format("@{:x}\n-{}\n", kGroupBegin, open);
    }
    if (sig.state)
      s += fmt::format("@{:x}\n^1 {}\n", kDecimal | kTranslated, filter_file);
    else
      s += fmt::format("@{:x}\n", sig.bits > 1 ? kSigned : kDecimal);
    // SystemC's VCD writer puts every scope under "SystemC", and GTKWave names a vector with its
    // bits; the alias is the name below the group (a link's, not just `busy`).
    // GTKWave shows an alias's last dotted part only: a link's stops are joined by '/'.
    std::string shown = sig.name.substr(sig.name.find('.') + 1);
    if (shown.rfind(sig.group + ".", 0) == 0) shown.erase(0, sig.group.size() + 1);
    if (sig.group == "links") shown.erase(shown.rfind('.'));  // every link's signal is `busy`
    std::replace(shown.begin(), shown.end(), '.', '/');
    s += fmt::format("+{{{}}} SystemC.{}{}\n", shown, sig.name,
                     sig.bits > 1 ? fmt::format("[{}:0]", sig.bits - 1) : std::string());
  }
  close();
  return s;
}

std::string state_filter() {
  std::string s = "# warpengine-sim: a node's state (VCD `state`), value and name\n";
  for (int v = 0; v <= static_cast<int>(Node::State::stall_ring); ++v)
    s += fmt::format("{} {}\n", v, Node::state_name(static_cast<Node::State>(v)));
  return s;
}

}  // namespace we::model
