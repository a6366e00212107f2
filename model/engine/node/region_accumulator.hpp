// The region accumulator (paper 2.4): four sample processors resolve visibility in a
// double-buffered warpbuffer for one region. The warp array outputs one subsample an output cycle;
// each subsample goes to the processor that owns its warpbuffer location (WarpbufferBanks), and a
// processor takes region_accumulator.subsample_cycles to resolve one. At `at` a tile's output
// phase lasts until its busiest processor has resolved its share: subsamples that fall on a busy
// processor wait (bank contention), which stalls the warp array. The processors are fed through
// queues deep enough for the tile's stream (a fluid model): a tile whose busiest processor keeps up
// costs no stall, and one whose subsamples all fall on one processor costs subsamples x
// subsample_cycles. Where each tile's subsamples fall comes from a SubsampleSpread (the host
// frame's real one at the image and counts details); without one (the predicted detail) they are
// assumed spread evenly, as the paper (2.2) finds samples spread in the warpbuffer. At `lt` and
// `analytic` the processors keep up by assumption (no contention). At a region's end the
// accumulator swaps its halves: the finished half goes to the reconstruction buffer.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <systemc>

#include "model/contract/frame_job.hpp"
#include "model/engine/engine_params.hpp"
#include "model/engine/node/reconstruction_buffer.hpp"
#include "model/engine/node/subsample_spread.hpp"

namespace we::model {

// One sample processor: what it resolved and how long it was busy.
class SampleProcessor : public sc_core::sc_module {
 public:
  explicit SampleProcessor(sc_core::sc_module_name name) : sc_module(name) {}
  void resolve(std::uint64_t subsamples, std::uint64_t cycles) {
    subsamples_ += subsamples;
    busy_cycles_ += cycles;
  }
  std::uint64_t subsamples() const { return subsamples_; }
  std::uint64_t busy_cycles() const { return busy_cycles_; }

 private:
  std::uint64_t subsamples_ = 0, busy_cycles_ = 0;
};

class RegionAccumulator : public sc_core::sc_module {
 public:
  RegionAccumulator(sc_core::sc_module_name name, const EngineParams& p, ReconstructionBuffer& rb);

  // Where the subsamples of the regions to come land (null: evenly); only `at` asks it.
  void set_spread(SubsampleSpread* spread) { spread_ = spread; }

  // A region starts accumulating.
  void begin(const contract::RegionJob& region);
  // Cycles the busiest sample processor needs for the region's k-th tile (0 at lt: not modelled).
  // The warp array's output phase takes the longer of this and its own output cycles.
  std::uint64_t resolve_cycles(std::size_t k, const contract::TileJob& tile);
  // The region's last tile is in: the halves swap at `at`; returns when accumulation may go on
  // (later if the reconstruction buffer still filters the previous region).
  sc_core::sc_time swap(const FinishedRegion& r, sc_core::sc_time at) { return rb_.take(r, at); }

  int processors() const { return static_cast<int>(processors_.size()); }
  const SampleProcessor& processor(int p) const { return *processors_[static_cast<std::size_t>(p)]; }
  // Starts a frame's count of busy cycles; busiest_cycles() is the busiest processor's since then.
  void new_frame();
  std::uint64_t busiest_cycles() const;

 private:
  ReconstructionBuffer& rb_;
  bool contended_;
  std::uint64_t subsample_cycles_;
  WarpbufferBanks banks_;
  std::vector<std::unique_ptr<SampleProcessor>> processors_;
  SubsampleSpread* spread_ = nullptr;
  std::vector<BankLoad> loads_;  // the current region's tiles, when a spread is known
  std::vector<std::uint64_t> busy0_;  // each processor's busy cycles at the frame's start
};

}  // namespace we::model
