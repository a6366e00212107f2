// The host port's frame loop.
#include "model/engine/host_port.hpp"

#include <algorithm>
#include <string>

#include "model/engine/interconnect/timeline.hpp"

namespace we::model {

HostPort::HostPort(sc_core::sc_module_name name, const EngineParams& p, std::vector<Node*> nodes, FrameBuffer& fb,
                   contract::FrameSource& frames, std::vector<FrameStats>& stats,
                   const std::function<void(FrameStats&)>& on_frame)
    : sc_module(name),
      to_agp("to_agp"),
      nodes_(std::move(nodes)),
      fb_(fb),
      frames_(frames),
      stats_(stats),
      decoupled_(p.decoupled()),
      contended_(p.contended()),
      p_(p),
      agp_(p.agp_bandwidth, p.agp_latency),
      on_frame_(on_frame) {
  SC_HAS_PROCESS(HostPort);
  SC_THREAD(run);
}

void HostPort::trace(TraceLayout& layout) {
  tracing_ = true;
  layout.add(frame_, std::string(name()) + ".frame", "host");
}

void HostPort::run() {
  Timeline time(decoupled_);
  while (const contract::FrameJob* next = frames_.next()) {
    const contract::FrameJob& job = *next;
    if (job.nodes.size() != nodes_.size())
      SC_REPORT_FATAL("warpengine/host_port", ("a frame has work for " + std::to_string(job.nodes.size()) +
                                               " nodes; the engine has " + std::to_string(nodes_.size()))
                                                  .c_str());
    time.sync();
    const sc_core::sc_time start = sc_core::sc_time_stamp();
    FrameStats& st = stats_.emplace_back();
    st.frame = job.frame;
    st.nodes.resize(nodes_.size());
    fb_.expect(job.frame, job.regions);
    if (tracing_) frame_.write(job.frame);
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      nodes_[n]->network_interface().new_frame();
      nodes_[n]->start(job.nodes[n], job.frame, st.nodes[n]);
    }

    const contract::SourceCounts sources = contract::count_sources(job);
    st.host_tiles = sources.host;
    st.peer_tiles = sources.peer;
    // At `lt` the host's DMA streams back to back, ready for the next message once this one has
    // crossed AGP; at `at` it hands AGP the whole stream, which AGP sends as the ring takes it.
    for (const contract::StreamEntry& e : contract::host_stream(job)) {
      const NetworkInterface& to = nodes_[e.node]->network_interface();
      RingRoute route;
      route.src = 0;
      route.frame = job.frame;
      route.dst = to.stop();
      auto bytes = static_cast<unsigned>(p_.tile_bytes);
      if (!e.delivery) {  // the region job's bin
        route.message = RingMessage::bin;
        route.region = static_cast<int>(e.region);
        bytes = static_cast<unsigned>(p_.bin_bytes(job.nodes[e.node].regions[e.region]));
      } else if (e.delivery->source == contract::TileSource::host) {
        route.message = RingMessage::tile;
        route.tile = e.delivery->tile;
      } else {
        route.message = RingMessage::forward_request;
        route.tile = e.delivery->tile;
        route.dst = nodes_[static_cast<std::size_t>(e.delivery->from.value)]->network_interface().stop();
        route.forward_to = to.stop();
        bytes = static_cast<unsigned>(p_.forward_request_bytes);
      }
      sc_core::sc_time delay = time.offset();
      send_on_ring(to_agp.operator->(), route, bytes, delay);
      if (!contended_) time.advance(agp_.serialization(bytes));
    }

    time.sync();
    while (!fb_.complete()) sc_core::wait(fb_.swapped());  // a swap notified for a frame not waited on may be pending
    if (fb_.swap_time() > sc_core::sc_time_stamp()) sc_core::wait(fb_.swap_time() - sc_core::sc_time_stamp());
    st.frame_time_s = (sc_core::sc_time_stamp() - start).to_seconds();
    if (on_frame_) on_frame_(st);
    // At lt the stats may stretch the frame to a resource's busy time (a roofline): the next starts after it.
    const sc_core::sc_time end = start + kernel_time(st.frame_time_s);
    if (end > sc_core::sc_time_stamp()) sc_core::wait(end - sc_core::sc_time_stamp());
    frames_.done(job, st.frame_time_s);
  }
  finished_ = true;
  done_.notify(sc_core::SC_ZERO_TIME);
}

}  // namespace we::model
