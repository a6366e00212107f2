// Figures derived from several keys.
#include "model/config/derived.hpp"

namespace we::config {

double tile_bytes(const Config& cfg) {
  const auto side = static_cast<double>(cfg.integer("tile.size"));
  return side * side * cfg.real("tile.sample_bytes");
}

std::uint64_t tile_cache_tiles(const Config& cfg) {
  return static_cast<std::uint64_t>(static_cast<double>(cfg.integer("tile_cache.chips")) * cfg.real("tile_cache.capacity") /
                                    tile_bytes(cfg));
}

double tile_cache_tile_bandwidth(const Config& cfg) {
  return static_cast<double>(cfg.integer("tile_cache.chips")) * cfg.real("tile_cache.bandwidth") *
         (1.0 - cfg.real("tile_cache.instruction_share"));
}

}  // namespace we::config
