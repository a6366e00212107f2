// A WarpEngine node (paper 2.4, Fig. 3): network interface, tile cache, warp array, region
// accumulator and reconstruction buffer. Its thread renders the frame's regions in order: each
// tile waits until it is in the tile cache (and, with tile_cache.warp_reads, loaded by the warp
// array through the cache port: at `at` a second process prefetches tile k+1 while tile k is
// warped), is warped, and its subsamples output to the region accumulator's sample processors
// (waiting for a full queue at `at`); at a region's end the accumulator swaps its double-buffered
// warpbuffer into the reconstruction buffer once the processors are done and the buffer is free.
#pragma once

#include <deque>
#include <systemc>
#include <unordered_map>
#include <vector>

#include "model/contract/frame_job.hpp"
#include "model/engine/engine_params.hpp"
#include "model/engine/engine_stats.hpp"
#include "model/engine/interconnect/arbiter.hpp"
#include "model/engine/interconnect/timeline.hpp"
#include "model/engine/node/network_interface.hpp"
#include "model/engine/node/reconstruction_buffer.hpp"
#include "model/engine/node/region_accumulator.hpp"
#include "model/engine/node/tile_cache.hpp"
#include "model/engine/node/warp_array.hpp"
#include "model/engine/trace_layout.hpp"

namespace we::model {

class Node : public sc_core::sc_module {
 public:
  // `arbiter` only at `at`.
  Node(sc_core::sc_module_name name, const EngineParams& p, int stop, int frame_buffer_stop, Arbiter* arbiter);

  NetworkInterface& network_interface() { return ni_; }
  TileCache& tile_cache() { return cache_; }
  const WarpArray& warp_array() const { return warp_; }
  ReconstructionBuffer& reconstruction_buffer() { return rb_; }
  RegionAccumulator& region_accumulator() { return acc_; }

  // What the node is doing, as traced (VCD `state`).
  enum class State : int {
    idle = 0,
    wait_tile = 1,
    warping = 2,
    output = 3,
    stall_cache = 4,
    stall_buffer = 5,
    stall_bank = 6,  // outputting, waiting for a sample processor's full queue (or, at a region's end, its backlog)
    stall_ring = 7,  // at a region's end, waiting for the ring to take the last region's pixels (at)
  };
  static const char* state_name(State s);

  // Adds state and region to the trace, and with `tiles` every tile's states and its index (a
  // change a tile instead of a region); call before the simulation starts.
  void trace(TraceLayout& layout, bool tiles);

  // Starts a frame at the current simulation time; the job must live until the frame ends.
  void start(const contract::NodeJob& job, int frame, NodeFrameStats& stats);

 private:
  void run();
  // A frame's start: the accumulator reset, the loader given the frame's tiles; the tiles that
  // arrive this frame and where from.
  std::unordered_map<contract::TileId, contract::TileSource> begin_frame();
  // Waits for region `rid`'s swap after the warp array is free at `free`, the stalls counted in
  // `st`; returns the swap's time.
  sc_core::sc_time swap_time(int rid, const sc_core::sc_time& free, Timeline& time, NodeFrameStats& st);
  // When the warp array starts the frame's j-th tile (`tile`, the tid-th of region job ri; `source`
  // where it comes from if it arrives this frame): once it is ready and, with warp reads, loaded,
  // not before `free`; the wait is counted by its cause in `st`.
  sc_core::sc_time tile_start(const contract::TileJob& tile, const contract::TileSource* source, std::size_t ri,
                              std::size_t j, int tid, const sc_core::sc_time& free, const sc_core::sc_time& warp_start,
                              Timeline& time, NodeFrameStats& st);
  // At `at` with warp reads: loads the frame's tiles in order through the cache port, each once
  // it is in the cache and the tile before it is being warped.
  void load();
  // A traced state change; one of a tile's (`per_tile`) only when tiles are traced.
  void set_state(const Timeline& time, State s, int region, int tile, bool per_tile = true);
  void replay_state();
  // When a tile of the frame's `job`-th region job can be used (waiting until that is known): its
  // job's bin is at the node and, if it is `incoming`, the tile is in the tile cache.
  sc_core::sc_time ready(const contract::TileId& tile, bool incoming, std::size_t job, Timeline* time);
  // Waits until known(at) is true, woken by `news` (at `lt` syncing `time` first, then looking
  // again); returns at.
  template <class Known>
  sc_core::sc_time when_known(Known known, const sc_core::sc_event& news, Timeline* time);

  std::uint64_t tile_bytes_;
  std::uint64_t region_pixels_;
  bool warp_reads_, contended_;
  TileCache cache_;
  NetworkInterface ni_;
  WarpArray warp_;
  ReconstructionBuffer rb_;
  RegionAccumulator acc_;
  bool decoupled_;
  const contract::NodeJob* job_ = nullptr;
  NodeFrameStats* stats_ = nullptr;
  int frame_ = 0;
  sc_core::sc_event start_;
  bool started_ = false;  // a start that came while the thread was not yet waiting is not lost
  bool tracing_ = false, tracing_tiles_ = false;
  sc_core::sc_signal<int> state_{"state"}, region_{"region"}, tile_{"tile"};
  struct StateChange {
    sc_core::sc_time at;
    int state, region, tile;
  };
  std::deque<StateChange> changes_;  // traced changes not yet shown, in time order
  sc_core::sc_event_queue change_event_;

  // The loader's side (at, warp reads): the frame's tiles in order, when each started warping
  // (warp_started_) and when its load ends (loaded_).
  struct FrameTile {
    contract::TileId tile;
    bool incoming;
    std::size_t job;  // its region job
  };
  sc_core::sc_time frame_start_;
  std::vector<FrameTile> tiles_;
  std::vector<sc_core::sc_time> warp_started_, loaded_;
  sc_core::sc_event load_start_, warp_started_event_, loaded_event_, load_served_;
  bool load_pending_ = false, load_known_ = false;
  sc_core::sc_time load_end_;
};

}  // namespace we::model
