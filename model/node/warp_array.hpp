// The 16x16 SIMD warp array (paper 3.3): warping a tile takes warp_cycles, and outputting its
// subsamples takes output_cycles for every subsample of every sample (n x 256 for a full tile
// with n subsamples a sample), so a tile costs warp_cycles + subsamples x output_cycles / samples a tile.
#pragma once

#include <cstdint>

#include <systemc>

#include "host/stream.hpp"
#include "model/config/config.hpp"

namespace we::model {

class WarpArray : public sc_core::sc_module {
 public:
  WarpArray(sc_core::sc_module_name name, const config::Config& cfg);

  std::uint64_t cycles(const host::TileJob& t) const;
  std::uint64_t warp_cycles() const { return warp_cycles_; }
  // Rounded to the kernel's time resolution once a tile, not once a cycle.
  sc_core::sc_time time(const host::TileJob& t) const { return cycles_time(cycles(t)); }
  sc_core::sc_time cycles_time(std::uint64_t cycles) const {
    return sc_core::sc_time(static_cast<double>(cycles) / clock_hz_, sc_core::SC_SEC);
  }

 private:
  std::uint64_t warp_cycles_;
  std::uint64_t output_cycles_;
  std::uint64_t tile_samples_;
  double clock_hz_;
};

}  // namespace we::model
