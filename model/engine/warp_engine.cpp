// Building the engine, per-frame link accounting, and the bottleneck of each frame.
#include "model/engine/warp_engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "model/engine/analytic_engine.hpp"

namespace we::model {

namespace {
void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path));
}
}  // namespace

WarpEngine::WarpEngine(sc_core::sc_module_name name, const EngineParams& p, contract::FrameSource& frames,
                       SubsampleSpread* spread)
    : sc_module(name),
      arbiter_(p.contended() ? &Arbiter::shared() : nullptr),
      ring_("ring", p.nodes + 2, p.ring_bandwidth, p.ring_hop_latency, arbiter_, p.ring_buffer_depth),
      agp_("agp", LinkTiming(p.agp_bandwidth, p.agp_latency), arbiter_, &ring_.stop(0).injection_slots()),
      fb_("frame_buffer") {
  const int n = p.nodes;
  std::vector<Node*> raw;
  for (int i = 0; i < n; ++i) {
    nodes_.push_back(std::make_unique<Node>(fmt::format("node_{}", i).c_str(), p, i + 1, n + 1, arbiter_));
    nodes_.back()->region_accumulator().set_spread(spread);
    raw.push_back(nodes_.back().get());
  }
  host_ =
      std::make_unique<HostPort>("host_port", p, raw, fb_, frames, stats_, [this](FrameStats& st) { frame_done(st); });
  host_->to_agp.bind(agp_.from_host);
  agp_.to_ring.bind(ring_.stop(0).inject);
  for (int i = 0; i < n; ++i) {
    ring_.stop(i + 1).eject.bind(nodes_[static_cast<std::size_t>(i)]->network_interface().from_ring);
    nodes_[static_cast<std::size_t>(i)]->network_interface().to_ring.bind(ring_.stop(i + 1).inject);
  }
  ring_.stop(n + 1).eject.bind(fb_.from_ring);
  ring_busy0_.assign(static_cast<std::size_t>(ring_.stops()), sc_core::SC_ZERO_TIME);
  cache_busy0_.assign(nodes_.size(), sc_core::SC_ZERO_TIME);
  rb_busy0_.assign(nodes_.size(), sc_core::SC_ZERO_TIME);
}

void WarpEngine::trace(TraceLayout& layout, bool tiles) {
  host_->trace(layout);
  for (auto& n : nodes_) n->trace(layout, tiles);
  if (!tiles) return;  // links change a transfer at a time: a tile's detail
  auto add = [&](LinkTiming& link, const std::string& name) {
    std::string module = name + "_trace";
    std::replace(module.begin(), module.end(), '.', '_');  // module names may not hold dots
    link_traces_.push_back(std::make_unique<LinkTrace>(module.c_str(), layout, name + ".busy"));
    link.set_trace(link_traces_.back().get());
  };
  // One VCD scope a part, as the module hierarchy: warpengine.agp, warpengine.ring.host_to_node_0, ...
  const std::string top = name();
  const auto stop = [this](int i) {
    return i == 0                   ? std::string("host")
           : i == ring_.stops() - 1 ? std::string("frame_buffer")
                                    : fmt::format("node_{}", i - 1);
  };
  add(agp_.timing(), top + ".agp");
  for (int i = 0; i < ring_.stops(); ++i)
    add(ring_.stop(i).link(), fmt::format("{}.ring.{}_to_{}", top, stop(i), stop((i + 1) % ring_.stops())));
  for (auto& n : nodes_) add(n->tile_cache().port(), std::string(n->name()) + ".tile_cache");
}

void WarpEngine::frame_done(FrameStats& st) {
  st.agp_busy_s = (agp_.timing().busy() - agp_busy0_).to_seconds();
  st.agp_bytes = agp_.timing().bytes() - agp_bytes0_;
  agp_busy0_ = agp_.timing().busy();
  agp_bytes0_ = agp_.timing().bytes();
  std::uint64_t ring_bytes = 0;
  for (int i = 0; i < ring_.stops(); ++i) {
    const LinkTiming& l = ring_.stop(i).link();
    st.ring_busiest_link_s =
        std::max(st.ring_busiest_link_s, (l.busy() - ring_busy0_[static_cast<std::size_t>(i)]).to_seconds());
    ring_busy0_[static_cast<std::size_t>(i)] = l.busy();
    ring_bytes += l.bytes();
  }
  st.ring_bytes = ring_bytes - ring_bytes0_;
  ring_bytes0_ = ring_bytes;
  // Tile caches serve forwards and reconstruction buffers filter after their node's own work is
  // done: both are counted when the frame is.
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const sc_core::sc_time busy = nodes_[i]->tile_cache().port().busy(), rb = nodes_[i]->reconstruction_buffer().busy();
    st.nodes[i].tile_cache_busy_s = (busy - cache_busy0_[i]).to_seconds();
    st.nodes[i].reconstruction_busy_s = (rb - rb_busy0_[i]).to_seconds();
    cache_busy0_[i] = busy;
    rb_busy0_[i] = rb;
  }

  name_bottleneck(st);
}

std::vector<FrameStats> simulate(const config::Config& cfg, const std::vector<contract::FrameJob>& frames,
                                 const std::string& vcd_path) {
  contract::FrameList list(frames);
  return simulate(cfg, list, vcd_path);
}

std::vector<FrameStats> simulate(const config::Config& cfg, contract::FrameSource& frames, const std::string& vcd_path,
                                 SubsampleSpread* spread) {
  const EngineParams p = EngineParams::from(cfg);
  if (p.fidelity == Fidelity::analytic) return simulate_analytic(p, frames);
  tlm::tlm_global_quantum::instance().set(p.quantum);
  WarpEngine engine("warpengine", p, frames, spread);
  sc_core::sc_trace_file* vcd = nullptr;
  std::unique_ptr<TraceLayout> layout;
  if (!vcd_path.empty()) {
    vcd = sc_core::sc_create_vcd_trace_file(vcd_path.c_str());
    vcd->set_time_unit(1, sc_core::SC_PS);  // the kernel's resolution: every change at its true time
    layout = std::make_unique<TraceLayout>(vcd);
    engine.trace(*layout, p.trace_level == TraceLevel::tiles);
  }
  sc_core::sc_start();
  if (vcd) {
    sc_core::sc_close_vcd_trace_file(vcd);
    // Beside it, named relative to it: GTKWave opens `gtkwave trace.gtkw` from the run folder.
    const std::string base = std::filesystem::path(vcd_path).filename().string();
    write_text(vcd_path + ".gtkw", layout->gtkw(base + ".vcd", base + "_states.txt", sc_core::sc_time_stamp()));
    write_text(vcd_path + "_states.txt", state_filter());
  }
  if (!engine.finished())
    throw std::runtime_error(
        fmt::format("the engine stopped after {} frames with work left (deadlock?)", engine.stats().size()));
  return engine.stats();
}

}  // namespace we::model
