// What the engine tests feed the engine and what they expect it to cost: a config of N nodes at a
// fidelity, frames of identical resident or delivered tiles, and the cycle model's and the links'
// closed forms for them (the default config: 300 MHz, AGP 1 us and 533 MB/s, ring hops 10 ns and
// 1 GB/s).
#pragma once

#include <cstdint>
#include <string>
#include <systemc>
#include <vector>

#include "model/config/config.hpp"
#include "model/contract/frame_job.hpp"

namespace we::test {

// The default config with `nodes` nodes at `fidelity`.
inline config::Config engine_config(int nodes, const std::string& fidelity) {
  config::Config c;
  c.set("nodes=" + std::to_string(nodes));
  c.set("sim.fidelity=" + fidelity);
  return c;
}

// A frame in which node n renders `regions_per_node[n]` regions of `tiles` tiles each, the tiles
// from `source` (cache: already resident), each with n = 8 subsamples a sample.
inline contract::FrameJob frame(const std::vector<int>& regions_per_node, int tiles, contract::TileSource source,
                                int frame_no = 0) {
  contract::FrameJob f;
  f.frame = frame_no;
  std::uint16_t next = 0;
  int region = 0;
  for (std::size_t n = 0; n < regions_per_node.size(); ++n) {
    contract::NodeJob nj;
    for (int r = 0; r < regions_per_node[n]; ++r) {
      contract::RegionJob rj{contract::RegionId(region++), {}};
      for (int t = 0; t < tiles; ++t) {
        const contract::TileId id{static_cast<std::uint32_t>(n), next++, 0, 0};
        rj.tiles.push_back(contract::TileJob{id, 0, 256, 8 * 256});
        if (source != contract::TileSource::cache) nj.deliveries.push_back(contract::TileDelivery{id, source, {}});
      }
      nj.regions.push_back(rj);
    }
    f.nodes.push_back(nj);
  }
  f.regions = region;
  return f;
}

// `cycles` of the 300 MHz clock in seconds, rounded to the picosecond as the engine's times are.
inline double cycles_s(double cycles) { return sc_core::sc_time(cycles / 300e6, sc_core::SC_SEC).to_seconds(); }

// A tile of n = 8: the warp and the output phase (8 x 256 cycles), each rounded to the picosecond.
inline const double kTile = cycles_s(2000) + cycles_s(8 * 256);

// A region job's bin of `tiles` tiles: its bytes (a 16-byte header and 8 a tile), and when it
// reaches a node `hops` stops from the host: AGP's 1 us latency and 533 MB/s, each hop 10 ns and
// 1 GB/s (store and forward).
inline double bin_bytes(int tiles) { return 16 + 8.0 * tiles; }
inline double bin_arrival(int tiles, int hops) {
  return 1e-6 + bin_bytes(tiles) / 533e6 + hops * (10e-9 + bin_bytes(tiles) / 1e9);
}

// After a region's last tile: its filter (`pixels` at a cycle each) and its pixels (4 bytes each)
// over one ring hop to the frame buffer.
inline double region_tail_s(int pixels) { return cycles_s(pixels) + 10e-9 + pixels * 4 / 1e9; }

}  // namespace we::test
