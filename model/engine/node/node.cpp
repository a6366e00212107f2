// The node's render loop.
#include "model/engine/node/node.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>

namespace we::model {

Node::Node(sc_core::sc_module_name name, const EngineParams& p, int stop, int frame_buffer_stop)
    : sc_module(name), tile_bytes_(p.tile_bytes), region_pixels_(p.region_pixels), warp_reads_(p.warp_reads),
      cache_("tile_cache", p),
      ni_("network_interface", stop, tile_bytes_, cache_),
      warp_("warp_array", p),
      rb_("reconstruction_buffer", p, ni_, frame_buffer_stop),
      acc_("region_accumulator", p, rb_),
      decoupled_(p.decoupled()) {
  SC_HAS_PROCESS(Node);
  SC_THREAD(run);
}

const char* Node::state_name(State s) {
  switch (s) {
    case State::idle: return "idle";
    case State::wait_tile: return "wait_tile";
    case State::warping: return "warping";
    case State::output: return "output";
    case State::stall_cache: return "stall_cache";
    case State::stall_buffer: return "stall_buffer";
    case State::stall_bank: return "stall_bank";
  }
  return "?";
}

void Node::trace(TraceLayout& layout, bool tiles) {
  tracing_ = true;
  tracing_tiles_ = tiles;
  const std::string prefix = name(), group = basename();
  layout.add(state_, prefix + ".state", group, true);
  layout.add(region_, prefix + ".region", group);
  if (tiles) layout.add(tile_, prefix + ".tile", group);
}

void Node::set_state(Timeline& time, State s, int region, int tile, bool per_tile) {
  if (!tracing_ || (per_tile && !tracing_tiles_)) return;
  time.sync();  // a traced change lands at its true time; untraced runs keep their decoupling
  state_.write(static_cast<int>(s));
  region_.write(region);
  if (tracing_tiles_) tile_.write(tile);
}

void Node::start(const contract::NodeJob& job, int frame, NodeFrameStats& stats) {
  job_ = &job;
  frame_ = frame;
  stats_ = &stats;
  started_ = true;
  start_.notify(sc_core::SC_ZERO_TIME);
}

void Node::run() {
  Timeline time(decoupled_);
  for (;;) {
    set_state(time, State::idle, -1, -1, false);
    time.sync();
    while (!started_) sc_core::wait(start_);
    started_ = false;
    const sc_core::sc_time frame_start = sc_core::sc_time_stamp();
    NodeFrameStats& st = *stats_;
    acc_.new_frame();
    std::unordered_map<contract::TileId, contract::TileSource> incoming;
    for (const auto& d : job_->deliveries)
      if (d.source != contract::TileSource::cache) incoming.emplace(d.tile, d.source);

    for (const auto& region : job_->regions) {
      acc_.begin(region);
      set_state(time, State::warping, region.region.value, -1, false);  // the region, as a whole
      int index = 0;
      for (const auto& tile : region.tiles) {
        const int rid = region.region.value, tid = index++;
        if (const auto in = incoming.find(tile.tile); in != incoming.end()) {
          set_state(time, State::wait_tile, rid, tid);
          const sc_core::sc_time before = time.now();
          sc_core::sc_time at;
          while (!ni_.arrival(tile.tile, at)) {
            time.sync();
            sc_core::wait(ni_.tile_arrived());
          }
          time.advance_to(at);
          (in->second == contract::TileSource::host ? st.stall_host_s : st.stall_peer_s) += (time.now() - before).to_seconds();
        }
        if (warp_reads_) {  // the warp array loads the tile through the shared tile-cache port
          set_state(time, State::stall_cache, rid, tid);
          const sc_core::sc_time loaded = cache_.access(time.now(), tile_bytes_);
          st.stall_cache_s += (loaded - time.now()).to_seconds();
          time.advance_to(loaded);
        }
        // Warping, then outputting the subsamples: one rounding a tile, so the two phases add up.
        const sc_core::sc_time w = warp_.time(tile);
        const sc_core::sc_time warping = std::min(w, warp_.cycles_time(warp_.warp_cycles()));
        st.warp_s += w.to_seconds();
        set_state(time, State::warping, rid, tid);
        time.advance(warping);
        set_state(time, State::output, rid, tid);
        time.advance(w - warping);
        // The output phase lasts until the busiest sample processor has resolved its share.
        const std::uint64_t resolve = acc_.resolve_cycles(static_cast<std::size_t>(tid), tile);
        if (resolve > warp_.cycles(tile) - warp_.warp_cycles()) {
          const sc_core::sc_time stall = warp_.cycles_time(warp_.warp_cycles() + resolve) - w;
          set_state(time, State::stall_bank, rid, tid);
          st.stall_bank_s += stall.to_seconds();
          time.advance(stall);
        }
        ++st.tiles;
        st.subsamples += tile.subsamples;
      }
      set_state(time, State::stall_buffer, region.region.value, -1, false);
      const sc_core::sc_time go = acc_.swap({region.region.value, frame_, region.pixels(region_pixels_), {}}, time.now());
      st.stall_buffer_s += (go - time.now()).to_seconds();
      time.advance_to(go);
      ++st.regions;
    }
    st.finish_s = (time.now() - frame_start).to_seconds();
    st.sample_processor_busy_s = warp_.cycles_time(acc_.busiest_cycles()).to_seconds();
  }
}

}  // namespace we::model
