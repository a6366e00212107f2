// Tiles of a reference image, their footprint (the tile and its apron), which samples connect, and
// the frustum (corner rays x disparity range) that holds everything a tile can write.
//
// Neighbours' border samples: a tile owns the quads whose top-left sample is one of its own, so the
// quads along its right and bottom edges also use the first column of the tile to its right and the
// first row of the tile below (and that tile's corner sample). That one-sample apron makes the
// footprint (size + 1) x (size + 1) samples, clipped at the image edge; the kernels read it from the
// reference image as the warp array's edge processors read it from their neighbour tiles. Every quad
// is thus rasterized by exactly one tile, and each tile's box covers its apron as well.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"

namespace we::ibrw {

// A tile: the size x size samples with top-left sample (i0, j0), clipped to the reference image.
struct TileCoord {
  int i0 = 0, j0 = 0;
  int size = 16;
};

// Disparities close enough to be the same surface (both sky counts as close; an absent sample,
// NaN, is close to nothing).
inline bool disparities_connect(double d0, double d1, double max_step) {
  const double lo = d0 < d1 ? d0 : d1, hi = d0 < d1 ? d1 : d0;
  return hi - lo <= max_step * hi;
}
inline bool disparities_connect(double d0, double d1, double d2, double d3, double max_step) {
  const double lo = std::min(std::min(d0, d1), std::min(d2, d3));  // std::min drops a NaN operand
  const double hi = std::max(std::max(d0, d1), std::max(d2, d3));
  return hi - lo <= max_step * hi && !std::isnan(d0 + d1 + d2 + d3);
}

// Everything a tile (or one segment of it) can write lies in this frustum: reference positions in
// the rectangle of sample centres [u0, u1] x [v0, v1], disparities in [d_min, d_max] (d_min = 0 when
// some sample is sky). In (u, v, d) it is a box, and the warp maps it affinely to h.
struct TileFrustum {
  double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  double d_min = 0, d_max = -1;
  bool empty() const { return d_max < d_min; }
};

// The frustum of a tile, or of the samples of a segment (`mask`: size x size, row-major, non-zero
// for a member; nullptr for the whole tile). Apron samples count only when the rasterizer could
// connect them to an owned sample (same disparity test), so a distant neighbour does not widen it.
TileFrustum tile_frustum(const DepthImage& ref, const TileCoord& tile, const KernelParams& params,
                         const std::uint8_t* mask = nullptr);

}  // namespace we::ibrw
