// The region accumulator (paper 2.4): P sample processors resolve visibility in a double-buffered
// warpbuffer for one region. The warp array outputs one subsample an output cycle; each subsample
// goes to the processor that owns its warpbuffer location (WarpbufferBanks), and a processor
// takes region_accumulator.subsample_cycles to resolve one. At `at` (timing.md) each processor
// works through what it was given in order, and its input queue holds queue_depth subsamples:
// a tile's output phase lasts until every processor's backlog fits its queue, the backlog carries
// over into the next tile's warp, and a region's swap waits until every processor is done. After
// the swap the processors clear the new half and give the reconstruction buffer the cycles it
// steals to read the finished one. Where each tile's subsamples fall comes from a SubsampleSpread
// (the host frame's real one at the image and counts details); without one they are assumed
// spread evenly, as the paper (2.2) finds samples spread in the warpbuffer. At `lt` and `analytic`
// the processors keep up by assumption.
#pragma once

#include <cstdint>
#include <memory>
#include <systemc>
#include <vector>

#include "model/contract/frame_job.hpp"
#include "model/engine/engine_params.hpp"
#include "model/engine/node/subsample_spread.hpp"
#include "model/engine/node/warp_array.hpp"

namespace we::model {

// One sample processor: what it resolved, how long it was busy, and when it is next free (at).
class SampleProcessor : public sc_core::sc_module {
 public:
  explicit SampleProcessor(sc_core::sc_module_name name) : sc_module(name) {}
  void resolve(std::uint64_t subsamples, std::uint64_t cycles) {
    subsamples_ += subsamples;
    busy_cycles_ += cycles;
  }
  std::uint64_t subsamples() const { return subsamples_; }
  std::uint64_t busy_cycles() const { return busy_cycles_; }
  sc_core::sc_time free_at;

 private:
  std::uint64_t subsamples_ = 0, busy_cycles_ = 0;
};

class RegionAccumulator : public sc_core::sc_module {
 public:
  RegionAccumulator(sc_core::sc_module_name name, const EngineParams& p);

  // Where the subsamples of the regions to come land (null: evenly); only `at` asks it.
  void set_spread(SubsampleSpread* spread) { spread_ = spread; }

  // A frame starts at `t0`, a region starts accumulating.
  void new_frame(const sc_core::sc_time& t0);
  void begin(const contract::RegionJob& region);
  // The region's k-th tile was warped by `warped` and outputs its subsamples for `output`: when
  // the warp array may go on to the next tile (later than warped + output if a processor's queue is full).
  sc_core::sc_time output(std::size_t k, const contract::TileJob& tile, const sc_core::sc_time& warped,
                          const sc_core::sc_time& output);
  // When every processor has resolved all it was given, the warp array done at `done`.
  sc_core::sc_time drained(const sc_core::sc_time& done) const;
  // The halves swapped at `at`, the finished one `pixels` pixels.
  void swapped(const sc_core::sc_time& at, std::uint64_t pixels);

  int processors() const { return static_cast<int>(processors_.size()); }
  const SampleProcessor& processor(int p) const { return *processors_[static_cast<std::size_t>(p)]; }
  // The busiest processor's busy cycles since the frame began.
  std::uint64_t busiest_cycles() const;

 private:
  bool contended_;
  std::uint64_t subsample_cycles_, queue_depth_;
  double swap_cycles_per_pixel_;  // clearing and the reconstruction buffer's stolen cycles
  CycleModel cycles_;
  WarpbufferBanks banks_;
  std::vector<std::unique_ptr<SampleProcessor>> processors_;
  SubsampleSpread* spread_ = nullptr;
  std::vector<BankLoad> loads_;       // the current region's tiles, when a spread is known
  BankLoad even_;                     // a tile's loads without one
  std::vector<std::uint64_t> busy0_;  // each processor's busy cycles at the frame's start
};

}  // namespace we::model
