// The WarpEngine top (paper Fig. 3): N nodes, the host port with its AGP link, and the frame
// buffer on one ring. It only builds and binds; the parts own time, buffers and contention.
#pragma once

#include <memory>
#include <systemc>
#include <vector>

#include "model/config/config.hpp"
#include "model/contract/frame_job.hpp"
#include "model/engine/engine_params.hpp"
#include "model/engine/engine_stats.hpp"
#include "model/engine/frame_buffer.hpp"
#include "model/engine/host_port.hpp"
#include "model/engine/interconnect/agp_link.hpp"
#include "model/engine/interconnect/arbiter.hpp"
#include "model/engine/interconnect/link_trace.hpp"
#include "model/engine/interconnect/ring.hpp"
#include "model/engine/node/node.hpp"
#include "model/engine/trace_layout.hpp"

namespace we::model {

class WarpEngine : public sc_core::sc_module {
 public:
  // Ring stops: 0 the host port, 1..nodes the nodes, nodes + 1 the frame buffer.
  // `spread` (may be null: subsamples spread evenly) tells the region accumulators at `at` where
  // each tile's subsamples land; it must answer for the frame the source last handed out.
  WarpEngine(sc_core::sc_module_name name, const EngineParams& p, contract::FrameSource& frames,
             SubsampleSpread* spread = nullptr);

  const std::vector<FrameStats>& stats() const { return stats_; }
  Ring& ring() { return ring_; }
  AgpLink& agp() { return agp_; }
  Node& node(int i) { return *nodes_[static_cast<std::size_t>(i)]; }
  int nodes() const { return static_cast<int>(nodes_.size()); }
  FrameBuffer& frame_buffer() { return fb_; }
  const sc_core::sc_event& done() const { return host_->done(); }
  bool finished() const { return host_->finished(); }

  // Traces the frame number, every node's state and region, and every resource's busy (and at `at`
  // what waits for it: AGP, ring links named by the stops they join, tile-cache ports) into
  // `layout`'s file, and with `tiles` each node's per-tile states and tile index; call before the
  // simulation starts.
  void trace(TraceLayout& layout, bool tiles);

 private:
  void frame_done(FrameStats& st);

  bool contended_;
  Arbiter* arbiter_;  // at `at`
  Ring ring_;
  AgpLink agp_;
  FrameBuffer fb_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<FrameStats> stats_;
  std::unique_ptr<HostPort> host_;
  std::vector<std::unique_ptr<LinkTrace>> link_traces_;
  // Every resource that moves bytes, in link_names() order, with its counters at the start of the
  // current frame, to report per-frame figures.
  struct Counted {
    LinkTiming* link;
    sc_core::sc_time busy0 = sc_core::SC_ZERO_TIME;
    std::uint64_t bytes0 = 0, transfers0 = 0;
  };
  std::vector<Counted> counted_;
  std::vector<sc_core::sc_time> rb_busy0_;
};

// Runs the frames through the engine at the config's sim.fidelity (its EngineParams made once,
// here) and returns the stats. At lt and
// at it elaborates and simulates: once a process (a SystemC kernel does not restart); analytic
// runs no kernel (and writes no trace).
// With `vcd_path` (without its .vcd) the run is traced there at sim.trace_level; `spread` as for WarpEngine.
std::vector<FrameStats> simulate(const config::Config& cfg, contract::FrameSource& frames,
                                 const std::string& vcd_path = {}, SubsampleSpread* spread = nullptr);
std::vector<FrameStats> simulate(const config::Config& cfg, const std::vector<contract::FrameJob>& frames,
                                 const std::string& vcd_path = {});

}  // namespace we::model
