// Figures derived from several keys, computed here once for the host, the engine and the closed
// forms alike (a tile's bytes, what a tile cache holds and moves).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "model/config/config.hpp"

namespace we::config {

// Bytes of one tile as it is moved and stored: (tile.size + tile.apron)^2 samples of
// tile.sample_bytes (2 KB at the paper's 16 x 16 x 8 B; 2312 B with a one-sample apron).
double tile_bytes(const Config& cfg);

// Whole tiles one node's tile cache holds: tile_cache.chips x tile_cache.capacity / tile bytes.
std::uint64_t tile_cache_tiles(const Config& cfg);

// The tile cache's bandwidth left for tiles, B/s: chips x tile_cache.bandwidth, less the share kept
// for the warp array's instructions (paper 3.2).
double tile_cache_tile_bandwidth(const Config& cfg);

// output.intrinsics as fx, fy, cx, cy in our convention (pixel centres at i + 0.5: output.convention
// opencv's cx and cy plus 0.5), or none for `fov`. Throws ConfigError naming the key and its source
// for anything but four finite numbers with positive focal lengths.
std::optional<std::array<double, 4>> output_intrinsics(const Config& cfg);

}  // namespace we::config
