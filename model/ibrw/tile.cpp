// A tile's frustum from its footprint, with the rasterizer's own connection rule for the apron.
#include "model/ibrw/tile.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/ibrw/warp.hpp"

namespace we::ibrw {

TileFrustum tile_frustum(const DepthImage& ref, const TileCoord& tile, const KernelParams& params,
                         const std::uint8_t* mask) {
  TileFrustum f;
  const int w = ref.width(), h = ref.height();
  const int ni = std::min(tile.size, w - tile.i0), nj = std::min(tile.size, h - tile.j0);
  double d_lo = 1e300, d_hi = -1;
  int i_lo = w, i_hi = -1, j_lo = h, j_hi = -1;
  auto take = [&](int i, int j, double d) {
    d_lo = std::min(d_lo, d);
    d_hi = std::max(d_hi, d);
    i_lo = std::min(i_lo, i);
    i_hi = std::max(i_hi, i);
    j_lo = std::min(j_lo, j);
    j_hi = std::max(j_hi, j);
  };
  // Disparities of the footprint once (each is read by up to four primitives).
  const int fw = std::min(tile.size + 1, w - tile.i0), fh = std::min(tile.size + 1, h - tile.j0);
  thread_local std::vector<double> footprint;
  footprint.resize(std::size_t(std::max(fw, 0)) * std::size_t(std::max(fh, 0)));
  for (int b = 0; b < fh; ++b)
    for (int a = 0; a < fw; ++a) footprint[std::size_t(b) * fw + a] = disparity_of(ref.z(tile.i0 + a, tile.j0 + b));
  auto disp = [&](int i, int j) { return footprint[std::size_t(j - tile.j0) * fw + (i - tile.i0)]; };
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      if (mask && !mask[b * tile.size + a]) continue;
      const int i = tile.i0 + a, j = tile.j0 + b;
      const double d00 = disp(i, j);
      if (std::isnan(d00)) continue;  // absent: draws nothing
      take(i, j, d00);
      const bool right = i + 1 < w, down = j + 1 < h;
      // The same three primitives the rasterizer may draw from this sample: its right edge, its
      // down edge and its quad; a corner joins the frustum if its primitive passes the depth test.
      if (right && disparities_connect(d00, disp(i + 1, j), params.max_disparity_step)) take(i + 1, j, disp(i + 1, j));
      if (down && disparities_connect(d00, disp(i, j + 1), params.max_disparity_step)) take(i, j + 1, disp(i, j + 1));
      if (right && down &&
          disparities_connect(d00, disp(i + 1, j), disp(i, j + 1), disp(i + 1, j + 1), params.max_disparity_step)) {
        take(i + 1, j, disp(i + 1, j));
        take(i, j + 1, disp(i, j + 1));
        take(i + 1, j + 1, disp(i + 1, j + 1));
      }
    }
  if (d_hi < 0) return f;  // no member sample
  f.u0 = i_lo + 0.5;
  f.u1 = i_hi + 0.5;
  f.v0 = j_lo + 0.5;
  f.v1 = j_hi + 0.5;
  f.d_min = d_lo;
  f.d_max = d_hi;
  return f;
}

}  // namespace we::ibrw
