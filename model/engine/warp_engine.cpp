// Building the engine, per-frame link accounting, and the bottleneck of each frame.
#include "model/engine/warp_engine.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "model/engine/analytic_engine.hpp"

namespace we::model {

WarpEngine::WarpEngine(sc_core::sc_module_name name, const EngineParams& p, contract::FrameSource& frames,
                       SubsampleSpread* spread)
    : sc_module(name),
      ring_("ring", p.nodes + 2, p.ring_bandwidth, p.ring_hop_latency, p.contended(), p.ring_buffer_depth),
      agp_("agp", LinkTiming(p.agp_bandwidth, p.agp_latency, p.contended())),
      fb_("frame_buffer") {
  const int n = p.nodes;
  std::vector<Node*> raw;
  for (int i = 0; i < n; ++i) {
    nodes_.push_back(std::make_unique<Node>(fmt::format("node_{}", i).c_str(), p, i + 1, n + 1));
    nodes_.back()->region_accumulator().set_spread(spread);
    raw.push_back(nodes_.back().get());
  }
  host_ = std::make_unique<HostPort>("host_port", p, raw, fb_, frames, stats_,
                                     [this](FrameStats& st) { frame_done(st); });
  host_->to_agp.bind(agp_.from_host);
  agp_.to_ring.bind(ring_.stop(0).inject);
  ring_.stop(0).set_inject_feeder(&agp_.timing());  // a full host stop holds AGP
  for (int i = 0; i < n; ++i) {
    ring_.stop(i + 1).eject.bind(nodes_[static_cast<std::size_t>(i)]->network_interface().from_ring);
    nodes_[static_cast<std::size_t>(i)]->network_interface().to_ring.bind(ring_.stop(i + 1).inject);
  }
  ring_.stop(n + 1).eject.bind(fb_.from_ring);
  ring_busy0_.assign(static_cast<std::size_t>(ring_.stops()), sc_core::SC_ZERO_TIME);
  cache_busy0_.assign(nodes_.size(), sc_core::SC_ZERO_TIME);
  rb_busy0_.assign(nodes_.size(), sc_core::SC_ZERO_TIME);
}

void WarpEngine::trace(sc_core::sc_trace_file* file, bool tiles) {
  host_->trace(file);
  for (auto& n : nodes_) n->trace(file, tiles);
  if (!tiles) return;  // links change a transfer at a time: a tile's detail
  auto add = [&](LinkTiming& link, const std::string& name) {
    std::string module = name + "_trace";
    std::replace(module.begin(), module.end(), '.', '_');  // module names may not hold dots
    link_traces_.push_back(std::make_unique<LinkTrace>(module.c_str(), file, name + ".busy"));
    link.set_trace(link_traces_.back().get());
  };
  // One VCD scope a part, as the module hierarchy: warpengine.agp, warpengine.ring.link_0_1, ...
  const std::string top = name();
  add(agp_.timing(), top + ".agp");
  for (int i = 0; i < ring_.stops(); ++i)
    add(ring_.stop(i).link(), fmt::format("{}.ring.link_{}_{}", top, i, (i + 1) % ring_.stops()));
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
    st.ring_busiest_link_s = std::max(st.ring_busiest_link_s, (l.busy() - ring_busy0_[static_cast<std::size_t>(i)]).to_seconds());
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
  if (!vcd_path.empty()) {
    vcd = sc_core::sc_create_vcd_trace_file(vcd_path.c_str());
    vcd->set_time_unit(1, sc_core::SC_PS);  // the kernel's resolution: every change at its true time
    engine.trace(vcd, p.trace_level == TraceLevel::tiles);
  }
  sc_core::sc_start();
  if (vcd) sc_core::sc_close_vcd_trace_file(vcd);
  if (!engine.finished())
    throw std::runtime_error(fmt::format("the engine stopped after {} frames with work left (deadlock?)", engine.stats().size()));
  return engine.stats();
}

}  // namespace we::model
