// The node's render loop, and its tile loader.
#include "model/engine/node/node.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>

namespace we::model {

Node::Node(sc_core::sc_module_name name, const EngineParams& p, int stop, int frame_buffer_stop, Arbiter* arbiter)
    : sc_module(name),
      tile_bytes_(p.tile_bytes),
      region_pixels_(p.region_pixels),
      warp_reads_(p.warp_reads),
      contended_(arbiter != nullptr),
      cache_("tile_cache", p, arbiter),
      ni_("network_interface", stop, tile_bytes_, cache_, contended_),
      warp_("warp_array", p),
      rb_("reconstruction_buffer", p, ni_, frame_buffer_stop, contended_),
      acc_("region_accumulator", p),
      decoupled_(p.decoupled()) {
  SC_HAS_PROCESS(Node);
  SC_THREAD(run);
  SC_METHOD(replay_state);
  sensitive << change_event_;
  dont_initialize();
  if (contended_) {
    cache_.set_served([this](const TileCache::Request& r, const sc_core::sc_time& end) {
      switch (r.use) {
        case TileCache::Use::write:
          ni_.written(r.tile, end);
          break;
        case TileCache::Use::forward:
          ni_.forward(r.tile, r.forward_to, end);
          break;
        case TileCache::Use::load:
          load_end_ = end;
          load_known_ = true;
          load_served_.notify(sc_core::SC_ZERO_TIME);
          break;
      }
    });
    if (warp_reads_) SC_THREAD(load);
  }
}

const char* Node::state_name(State s) {
  switch (s) {
    case State::idle:
      return "idle";
    case State::wait_tile:
      return "wait_tile";
    case State::warping:
      return "warping";
    case State::output:
      return "output";
    case State::stall_cache:
      return "stall_cache";
    case State::stall_buffer:
      return "stall_buffer";
    case State::stall_bank:
      return "stall_bank";
    case State::stall_ring:
      return "stall_ring";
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

void Node::set_state(const Timeline& time, State s, int region, int tile, bool per_tile) {
  if (!tracing_ || (per_tile && !tracing_tiles_)) return;
  // Replayed at its true time, so tracing never makes the thread sync: traced or not, lt's threads
  // reach the shared resources in the same order and every figure is the same.
  const sc_core::sc_time at = time.now(), now = sc_core::sc_time_stamp();
  changes_.push_back({at, static_cast<int>(s), region, tile});
  change_event_.notify(at - now);
}

void Node::replay_state() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  while (!changes_.empty() && !(changes_.front().at > now)) {  // the last change of an instant shows
    const StateChange& c = changes_.front();
    state_.write(c.state);
    region_.write(c.region);
    if (tracing_tiles_) tile_.write(c.tile);
    changes_.pop_front();
  }
}

void Node::start(const contract::NodeJob& job, int frame, NodeFrameStats& stats) {
  job_ = &job;
  frame_ = frame;
  stats_ = &stats;
  started_ = true;
  start_.notify(sc_core::SC_ZERO_TIME);
}

template <class Known>
sc_core::sc_time Node::when_known(Known known, const sc_core::sc_event& news, Timeline* time) {
  sc_core::sc_time at;
  while (!known(at)) {
    if (time && time->offset() > sc_core::SC_ZERO_TIME) {
      time->sync();  // catching up may take long enough for it to become known: look again
      continue;
    }
    sc_core::wait(news);
  }
  return at;
}

sc_core::sc_time Node::ready(const contract::TileId& tile, bool incoming, std::size_t job, Timeline* time) {
  const sc_core::sc_time bin =
      when_known([&](sc_core::sc_time& at) { return ni_.bin_arrival(job, at); }, ni_.tile_arrived(), time);
  if (!incoming) return bin;
  return std::max(bin,
                  when_known([&](sc_core::sc_time& at) { return ni_.arrival(tile, at); }, ni_.tile_arrived(), time));
}

void Node::load() {
  for (;;) {
    while (!load_pending_) sc_core::wait(load_start_);
    load_pending_ = false;
    for (std::size_t j = 0; j < tiles_.size(); ++j) {
      // One tile ahead: tile j is loaded while tile j-1 is warped.
      while (warp_started_.size() < j) sc_core::wait(warp_started_event_);
      const sc_core::sc_time issue = std::max(ready(tiles_[j].tile, tiles_[j].incoming, tiles_[j].job, nullptr),
                                              j > 0 ? warp_started_[j - 1] : frame_start_);
      if (issue > sc_core::sc_time_stamp()) sc_core::wait(issue - sc_core::sc_time_stamp());
      load_known_ = false;
      cache_.request({sc_core::sc_time_stamp(), TileCache::Use::load, tiles_[j].tile, 0});
      while (!load_known_) sc_core::wait(load_served_);
      loaded_.push_back(load_end_);
      loaded_event_.notify(sc_core::SC_ZERO_TIME);
    }
  }
}

std::unordered_map<contract::TileId, contract::TileSource> Node::begin_frame() {
  frame_start_ = sc_core::sc_time_stamp();
  acc_.new_frame(frame_start_);
  std::unordered_map<contract::TileId, contract::TileSource> incoming;
  for (const auto& d : job_->deliveries)
    if (d.source != contract::TileSource::cache) incoming.emplace(d.tile, d.source);
  if (contended_ && warp_reads_) {  // the loader's list: the frame's tiles in order
    tiles_.clear();
    warp_started_.clear();
    loaded_.clear();
    for (std::size_t r = 0; r < job_->regions.size(); ++r)
      for (const auto& tile : job_->regions[r].tiles) tiles_.push_back({tile.tile, incoming.count(tile.tile) > 0, r});
    load_pending_ = true;
    load_start_.notify(sc_core::SC_ZERO_TIME);
  }
  return incoming;
}

sc_core::sc_time Node::swap_time(int rid, const sc_core::sc_time& free, Timeline& time, NodeFrameStats& st) {
  // The swap: once the processors are done and the reconstruction buffer is free: the last
  // region filtered and (at `at`) its pixels gone from the node's ring stop.
  const sc_core::sc_time drained = acc_.drained(free), filtered = std::max(drained, rb_.filtered_at());
  if (drained > free) set_state(time, State::stall_bank, rid, -1, false);
  st.stall_bank_s += (drained - free).to_seconds();
  time.advance_to(drained);
  if (filtered > drained) set_state(time, State::stall_buffer, rid, -1, false);
  st.stall_buffer_s += (filtered - drained).to_seconds();
  time.advance_to(filtered);
  sc_core::sc_time left;
  if (!rb_.free_at(left)) set_state(time, State::stall_ring, rid, -1, false);
  left = when_known([&](sc_core::sc_time& at) { return rb_.free_at(at); }, rb_.freed(), &time);
  const sc_core::sc_time swap = std::max(filtered, left);
  st.stall_ring_s += (swap - filtered).to_seconds();
  time.advance_to(swap);
  return swap;
}

sc_core::sc_time Node::tile_start(const contract::TileJob& tile, const contract::TileSource* source, std::size_t ri,
                                  std::size_t j, int tid, const sc_core::sc_time& free,
                                  const sc_core::sc_time& warp_start, Timeline& time, NodeFrameStats& st) {
  const int rid = job_->regions[ri].region.value;
  const bool arriving = source != nullptr;
  set_state(time, State::wait_tile, rid, tid);
  const sc_core::sc_time at = ready(tile.tile, arriving, ri, &time);
  sc_core::sc_time ok = at;
  if (contended_ && warp_reads_) {
    while (loaded_.size() <= j) {
      time.sync();
      sc_core::wait(loaded_event_);
    }
    ok = loaded_[j];
  } else if (warp_reads_) {  // lt: an idle port, the load prefetched while the tile before is warped
    ok = cache_.access(std::max(at, warp_start), tile_bytes_);
  }
  const sc_core::sc_time start = std::max(free, ok);
  if (start > free) {  // waiting: for the tile's arrival, then for its load
    const sc_core::sc_time arrived = std::min(start, std::max(at, free));
    (!arriving                               ? st.stall_cache_s
     : *source == contract::TileSource::host ? st.stall_host_s
                                             : st.stall_peer_s) += (arrived - free).to_seconds();
    st.stall_cache_s += (start - arrived).to_seconds();
    if (start > arrived) {
      time.advance_to(arrived);
      set_state(time, State::stall_cache, rid, tid);
    }
  }
  return start;
}

void Node::run() {
  Timeline time(decoupled_);
  const CycleModel& cycles = warp_.model();
  for (;;) {
    set_state(time, State::idle, -1, -1, false);
    time.sync();
    while (!started_) sc_core::wait(start_);
    started_ = false;
    NodeFrameStats& st = *stats_;
    const std::unordered_map<contract::TileId, contract::TileSource> incoming = begin_frame();
    const bool loader = contended_ && warp_reads_;

    sc_core::sc_time free = frame_start_, warp_start = frame_start_;  // the warp array's, and its last tile's start
    std::size_t j = 0;                                                // the tile's index in the frame
    for (std::size_t ri = 0; ri < job_->regions.size(); ++ri) {
      const contract::RegionJob& region = job_->regions[ri];
      acc_.begin(region);
      const int rid = region.region.value;
      // The region job starts once its bin, the host's command, is at the node.
      const sc_core::sc_time bin =
          when_known([&](sc_core::sc_time& at) { return ni_.bin_arrival(ri, at); }, ni_.tile_arrived(), &time);
      if (bin > free) {
        set_state(time, State::wait_tile, rid, -1, false);
        st.stall_host_s += (bin - free).to_seconds();
        free = bin;
      }
      set_state(time, State::warping, rid, -1, false);  // the region, as a whole
      for (std::size_t k = 0; k < region.tiles.size(); ++k, ++j) {
        const contract::TileJob& tile = region.tiles[k];
        const int tid = static_cast<int>(k);
        const auto in = incoming.find(tile.tile);
        const sc_core::sc_time start =
            tile_start(tile, in == incoming.end() ? nullptr : &in->second, ri, j, tid, free, warp_start, time, st);
        if (loader) {
          warp_started_.push_back(start);
          warp_started_event_.notify(sc_core::SC_ZERO_TIME);
        }
        warp_start = start;
        time.advance_to(start);
        set_state(time, State::warping, rid, tid);
        const sc_core::sc_time warped = start + cycles.warp_time(), output = cycles.output_time(tile);
        time.advance_to(warped);
        set_state(time, State::output, rid, tid);
        const sc_core::sc_time next = acc_.output(k, tile, warped, output);
        st.warp_s += (cycles.warp_time() + output).to_seconds();
        if (next > warped + output) {  // a sample processor's queue is full
          time.advance_to(warped + output);
          set_state(time, State::stall_bank, rid, tid);
          st.stall_bank_s += (next - warped - output).to_seconds();
        }
        time.advance_to(next);
        free = next;
        ++st.tiles;
        st.subsamples += tile.subsamples;
      }
      const sc_core::sc_time swap = swap_time(rid, free, time, st);
      const std::uint64_t pixels = region.pixels(region_pixels_);
      rb_.filter(rid, frame_, pixels, swap);
      acc_.swapped(swap, pixels);
      free = swap;
      ++st.regions;
    }
    st.finish_s = (free - frame_start_).to_seconds();
    st.sample_processor_busy_s = cycles.cycles_time(static_cast<double>(acc_.busiest_cycles())).to_seconds();
  }
}

}  // namespace we::model
