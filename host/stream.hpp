// What the host hands the engine for one frame (paper 2.4): the tiles to deliver to each node and
// where from, and each node's regions with the tiles it renders in them. The SystemC model consumes
// exactly this; the host produces it from selection, binning, allocation and the directory.
#pragma once

#include <cstdint>
#include <vector>

#include "host/ids.hpp"
#include "host/tile_cache_directory.hpp"

namespace we::host {

// One tile rendered into one region: its cost inputs for the warp array.
struct TileJob {
  TileId tile;
  std::uint32_t samples = 256;     // samples of the tile (or segment) that the warp array warps
  std::uint32_t subsamples = 0;    // subsamples it generates in this region (measured or predicted)
};

struct RegionJob {
  RegionId region;
  std::vector<TileJob> tiles;
};

struct NodeJob {
  std::vector<TileDelivery> deliveries;  // tiles arriving this frame (sources: peer or host)
  std::vector<RegionJob> regions;        // rendered in this order
};

struct FrameJob {
  int frame = 0;
  std::vector<NodeJob> nodes;  // one a node
  int regions = 0;             // regions in the frame; the frame buffer swaps when all have arrived
};

}  // namespace we::host
