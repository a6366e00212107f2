// The 16x16 SIMD warp array (paper 3.3): warping a tile takes warp_cycles, and outputting its
// subsamples takes output_cycles for every subsample of every sample (n x 256 for a full tile
// with n subsamples a sample), so a tile costs warp_cycles + subsamples x output_cycles / samples a tile.
#pragma once

#include <cstdint>
#include <systemc>
#include <vector>

#include "model/contract/frame_job.hpp"
#include "model/engine/engine_params.hpp"
#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

// The cycle model alone, shared by the module and the analytic fidelity. Each phase is rounded
// to the kernel's picosecond once (timing.md's cyc()), so every fidelity adds the same durations.
class CycleModel {
 public:
  explicit CycleModel(const EngineParams& p)
      : tile_{p.warp_cycles, p.output_cycles, p.tile_samples},
        clock_hz_(p.clock_hz),
        warp_time_(cycles_time(double(tile_.warp))) {}
  std::uint64_t output_cycles(const contract::TileJob& t) const { return tile_.output_of(t.subsamples); }
  std::uint64_t cycles(const contract::TileJob& t) const { return tile_.of(t.subsamples); }
  std::uint64_t warp_cycles() const { return tile_.warp; }
  const sc_core::sc_time& warp_time() const { return warp_time_; }
  // Memoized by cycle count: tiles share few counts, and a time costs a rounding from double.
  sc_core::sc_time output_time(const contract::TileJob& t) const {
    const std::uint64_t c = output_cycles(t);
    if (c >= output_time_.size()) {
      output_time_.resize(c + 1);
      known_.resize(c + 1, 0);
    }
    if (!known_[c]) {
      output_time_[c] = cycles_time(double(c));
      known_[c] = 1;
    }
    return output_time_[c];
  }
  sc_core::sc_time time(const contract::TileJob& t) const { return warp_time() + output_time(t); }
  sc_core::sc_time cycles_time(double cycles) const { return kernel_time(cycles / clock_hz_); }

 private:
  contract::TileCycles tile_;
  double clock_hz_;
  sc_core::sc_time warp_time_;
  // One model a module, or a frame at analytic: used on one thread.
  mutable std::vector<sc_core::sc_time> output_time_;
  mutable std::vector<char> known_;
};

class WarpArray : public sc_core::sc_module {
 public:
  WarpArray(sc_core::sc_module_name name, const EngineParams& p) : sc_module(name), model_(p) {}

  const CycleModel& model() const { return model_; }

 private:
  CycleModel model_;
};

}  // namespace we::model
