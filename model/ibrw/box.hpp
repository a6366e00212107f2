// Conservative warpbuffer box of a tile frustum (paper 2.3, Fig. 1), clipped at the hither plane.
#pragma once

#include <cstdint>

#include "model/ibrw/params.hpp"
#include "model/ibrw/tile.hpp"
#include "model/ibrw/warp.hpp"

namespace we::ibrw {

// Warpbuffer locations [x0, x1) x [y0, y1) of the whole desired image (pixel (i, j) owns locations
// s i .. s i + s - 1 along each axis).
struct WarpbufferBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
  std::int64_t area() const { return empty() ? 0 : std::int64_t(x1 - x0) * (y1 - y0); }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// The box of every warpbuffer location a tile with frustum `f` can write, grown by the
// reconstruction filter's reach (KernelParams::guard()) and clipped to the desired image's
// width x height locations. So a region needs the tile iff this box meets the region's own
// locations. `w` must map to warpbuffer locations (WarpTransform::between(..., supersampling)).
//
// How: the frustum is the box [u0, u1] x [v0, v1] x [d_min, d_max] in (u, v, d), and h is affine in
// it; the hither half-space h.z - hither d >= 0 is a plane there. Clip the box's 8 corners and 12
// edges by it; project the surviving vertices; take their bounds, padded for the rasterizer's
// fixed-point rounding. A vertex on the plane with d = 0 is a point at infinity: the box runs to the
// image edge on that side. Empty when the frustum is wholly behind or off the image.
WarpbufferBox frustum_box(const TileFrustum& f, const WarpTransform& w, const KernelParams& params, int width_locations,
                          int height_locations);

}  // namespace we::ibrw

namespace we::ibrw {

// The box of a whole tile (or of one segment's mask): frustum_box of tile_frustum.
inline WarpbufferBox tile_box(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                              const KernelParams& params, int width_locations, int height_locations,
                              const std::uint8_t* mask = nullptr) {
  return frustum_box(tile_frustum(ref, tile, params, mask), w, params, width_locations, height_locations);
}

}  // namespace we::ibrw
