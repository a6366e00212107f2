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
      contended_(p.contended()),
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
  host_->to_agp.bind(agp_.in);
  agp_.to_ring.bind(ring_.stop(0).inject);
  for (int i = 0; i < n; ++i) {
    Node& node = *nodes_[static_cast<std::size_t>(i)];
    RingStop& stop = ring_.stop(i + 1);
    stop.eject.bind(node.network_interface().in);
    node.network_interface().to_ring.bind(stop.inject);
    // At `at` a node's forwards wait for its stop's injection slots, its pixels for the link.
    node.tile_cache().set_injection(&stop.injection_slots());
    stop.on_pixels_left([&rb = node.reconstruction_buffer()] { rb.left(); });
  }
  ring_.stop(n + 1).eject.bind(fb_.from_ring);
  counted_.push_back({&agp_.timing()});
  for (int i = 0; i < ring_.stops(); ++i) counted_.push_back({&ring_.stop(i).link()});
  for (auto& node : nodes_) counted_.push_back({&node->tile_cache().port()});
  if (p.decoupled())  // lt charges each resource by bandwidth, a quantum at a time
    for (Counted& c : counted_) c.link->charge_window(p.quantum);
  rb_busy0_.assign(nodes_.size(), sc_core::SC_ZERO_TIME);
}

void WarpEngine::trace(TraceLayout& layout, bool tiles) {
  host_->trace(layout);
  for (auto& n : nodes_) n->trace(layout, tiles);
  // One VCD scope a part, as the module hierarchy: warpengine.agp, warpengine.ring.host_to_node_0, ...
  const auto names = link_names(nodes());
  for (std::size_t k = 0; k < counted_.size(); ++k) {
    const std::string name = std::string(this->name()) + "." + names[k];
    std::string module = name + "_trace";
    std::replace(module.begin(), module.end(), '.', '_');  // module names may not hold dots
    link_traces_.push_back(std::make_unique<LinkTrace>(module.c_str(), layout, name, arbiter_ != nullptr));
    counted_[k].link->set_trace(link_traces_.back().get());
  }
}

void WarpEngine::frame_done(FrameStats& st) {
  // Tile caches serve forwards and reconstruction buffers filter after their node's own work is
  // done: both are counted when the frame is.
  const auto names = link_names(nodes());
  for (std::size_t k = 0; k < counted_.size(); ++k) {
    Counted& c = counted_[k];
    LinkFrameStats& l = st.links.emplace_back();
    l.name = names[k];
    l.busy_s = (c.link->busy() - c.busy0).to_seconds();
    l.bytes = c.link->bytes() - c.bytes0;
    l.transfers = c.link->transfers() - c.transfers0;
    if (contended_) l.queue_high_water = c.link->take_queue_high_water();  // lt queues nothing
    c.busy0 = c.link->busy();
    c.bytes0 = c.link->bytes();
    c.transfers0 = c.link->transfers();
  }
  sum_links(st);
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const sc_core::sc_time rb = nodes_[i]->reconstruction_buffer().busy();
    st.nodes[i].reconstruction_busy_s = (rb - rb_busy0_[i]).to_seconds();
    rb_busy0_[i] = rb;
  }

  name_bottleneck(st);
  if (!contended_) apply_roofline(st);  // at `at` the frame waits for every resource itself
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
