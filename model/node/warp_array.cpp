// The warp array's cycle model.
#include "model/node/warp_array.hpp"

namespace we::model {

WarpArray::WarpArray(sc_core::sc_module_name name, const config::Config& cfg)
    : sc_module(name),
      warp_cycles_(static_cast<std::uint64_t>(cfg.integer("warp_array.warp_cycles"))),
      output_cycles_(static_cast<std::uint64_t>(cfg.integer("warp_array.output_cycles"))),
      tile_samples_(static_cast<std::uint64_t>(cfg.integer("tile.size") * cfg.integer("tile.size"))),
      clock_hz_(cfg.real("warp_array.clock")) {}

std::uint64_t WarpArray::cycles(const host::TileJob& t) const {
  // Rounded up: a partial cycle is a whole one.
  return warp_cycles_ + (t.subsamples * output_cycles_ + tile_samples_ - 1) / tile_samples_;
}

}  // namespace we::model
