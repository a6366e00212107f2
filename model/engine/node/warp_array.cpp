// The warp array's cycle model, from the config.
#include "model/engine/node/warp_array.hpp"

namespace we::model {

CycleModel::CycleModel(const config::Config& cfg)
    : warp_cycles_(static_cast<std::uint64_t>(cfg.integer("warp_array.warp_cycles"))),
      output_cycles_(static_cast<std::uint64_t>(cfg.integer("warp_array.output_cycles"))),
      tile_samples_(static_cast<std::uint64_t>(cfg.integer("tile.size") * cfg.integer("tile.size"))),
      clock_hz_(cfg.real("warp_array.clock")) {}

}  // namespace we::model
