// The 16x16 SIMD warp array (paper 3.3): warping a tile takes warp_cycles, and outputting its
// subsamples takes output_cycles for every subsample of every sample (n x 256 for a full tile
// with n subsamples a sample), so a tile costs warp_cycles + subsamples x output_cycles / samples a tile.
#pragma once

#include <cstdint>

#include <systemc>

#include "model/contract/frame_job.hpp"
#include "model/engine/engine_params.hpp"

namespace we::model {

// The cycle model alone, shared by the module and the analytic fidelity.
class CycleModel {
 public:
  explicit CycleModel(const EngineParams& p)
      : warp_cycles_(p.warp_cycles), output_cycles_(p.output_cycles), tile_samples_(p.tile_samples), clock_hz_(p.clock_hz) {}
  std::uint64_t cycles(const contract::TileJob& t) const {
    // Rounded up: a partial cycle is a whole one.
    return warp_cycles_ + (t.subsamples * output_cycles_ + tile_samples_ - 1) / tile_samples_;
  }
  std::uint64_t warp_cycles() const { return warp_cycles_; }
  // Rounded to the kernel's time resolution once a tile, not once a cycle.
  sc_core::sc_time time(const contract::TileJob& t) const { return cycles_time(cycles(t)); }
  sc_core::sc_time cycles_time(std::uint64_t cycles) const {
    return sc_core::sc_time(static_cast<double>(cycles) / clock_hz_, sc_core::SC_SEC);
  }

 private:
  std::uint64_t warp_cycles_, output_cycles_, tile_samples_;
  double clock_hz_;
};

class WarpArray : public sc_core::sc_module {
 public:
  WarpArray(sc_core::sc_module_name name, const EngineParams& p) : sc_module(name), model_(p) {}

  std::uint64_t cycles(const contract::TileJob& t) const { return model_.cycles(t); }
  std::uint64_t warp_cycles() const { return model_.warp_cycles(); }
  sc_core::sc_time time(const contract::TileJob& t) const { return model_.time(t); }
  sc_core::sc_time cycles_time(std::uint64_t cycles) const { return model_.cycles_time(cycles); }

 private:
  CycleModel model_;
};

}  // namespace we::model
