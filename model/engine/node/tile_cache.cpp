// Tile-cache bandwidth and capacity from the config: chips x per-chip figures.
#include "model/engine/node/tile_cache.hpp"

namespace we::model {

TileCache::TileCache(sc_core::sc_module_name name, const config::Config& cfg, bool contended)
    : sc_module(name) {
  const double chips = static_cast<double>(cfg.integer("tile_cache.chips"));
  const double tile_bw = chips * cfg.real("tile_cache.bandwidth") * (1.0 - cfg.real("tile_cache.instruction_share"));
  port_ = LinkTiming(tile_bw, sc_core::SC_ZERO_TIME, contended);
  const double side = static_cast<double>(cfg.integer("tile.size"));
  capacity_tiles_ = static_cast<std::uint64_t>(chips * cfg.real("tile_cache.capacity") / (side * side * cfg.real("tile.sample_bytes")));
}

}  // namespace we::model
