// The host's side of the engine (paper 2.4): for each frame it starts every node and streams each
// node's work over AGP as the command stream it is (contract::host_stream): each region job's bin,
// and the tiles the directory said are missing: tiles from the host, and forward requests to the
// nodes that hold the others. The next frame starts when the frame buffer swaps.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <functional>
#include <systemc>
#include <vector>

#include "model/contract/frame_job.hpp"
#include "model/engine/engine_stats.hpp"
#include "model/engine/frame_buffer.hpp"
#include "model/engine/interconnect/link_timing.hpp"
#include "model/engine/node/node.hpp"
#include "model/engine/trace_layout.hpp"

namespace we::model {

class HostPort : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<HostPort> to_agp;

  HostPort(sc_core::sc_module_name name, const EngineParams& p, std::vector<Node*> nodes, FrameBuffer& fb,
           contract::FrameSource& frames, std::vector<FrameStats>& stats,
           const std::function<void(FrameStats&)>& on_frame);

  const sc_core::sc_event& done() const { return done_; }
  bool finished() const { return finished_; }
  void trace(TraceLayout& layout);

 private:
  void run();

  std::vector<Node*> nodes_;
  FrameBuffer& fb_;
  contract::FrameSource& frames_;
  std::vector<FrameStats>& stats_;
  bool decoupled_, contended_;
  EngineParams p_;
  LinkTiming agp_;  // AGP's figures, to pace the stream at `lt`
  std::function<void(FrameStats&)> on_frame_;
  sc_core::sc_event done_;
  bool finished_ = false;
  bool tracing_ = false;
  sc_core::sc_signal<int> frame_{"frame"};
};

}  // namespace we::model
