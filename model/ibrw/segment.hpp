// Tile segmentation (VFCTS, paper 2.3 and 3): a tile spanning separate surfaces split into up to 8
// segments of similar depth, each with its own sample mask and frustum (a preprocess).
#pragma once

#include <cstdint>
#include <vector>

#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"
#include "model/ibrw/tile.hpp"

namespace we::ibrw {

struct TileSegment {
  std::vector<std::uint8_t> mask;  // size x size, row-major: 1 for the segment's samples
  int samples = 0;
  TileFrustum frustum;  // tile_frustum of the mask (apron included by the same rule)
};

// Sorts the tile's disparities and cuts wherever two consecutive ones would not connect
// (disparities_connect with max_disparity_step: the rasterizer's own disocclusion rule, so a cut
// never separates samples it would join); while there are more than `max_segments` groups, the two
// neighbours (in disparity) with the smallest relative gap merge. Returns the segments nearest
// first; a tile of one surface is one segment; none for a tile outside the image.
std::vector<TileSegment> segment_tile(const DepthImage& ref, const TileCoord& tile, const KernelParams& params,
                                      int max_segments = 8);

}  // namespace we::ibrw
