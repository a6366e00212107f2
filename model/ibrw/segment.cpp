// Tile segmentation by gaps in the sorted disparities.
#include "model/ibrw/segment.hpp"

#include <algorithm>
#include <cmath>

#include "model/ibrw/warp.hpp"

namespace we::ibrw {

std::vector<TileSegment> segment_tile(const DepthImage& ref, const TileCoord& tile, const KernelParams& params,
                                      int max_segments) {
  std::vector<TileSegment> out;
  const int ni = std::min(tile.size, ref.width() - tile.i0), nj = std::min(tile.size, ref.height() - tile.j0);
  if (ni <= 0 || nj <= 0) return out;
  struct Sample {
    double d;
    int index;
  };
  std::vector<Sample> s;
  s.reserve(std::size_t(ni) * nj);
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a)
      if (const double d = disparity_of(ref.z(tile.i0 + a, tile.j0 + b)); !std::isnan(d))  // absent: in no segment
        s.push_back({d, b * tile.size + a});
  if (s.empty()) return out;
  // Nearest first (larger disparity); ties by index keep it deterministic.
  std::sort(s.begin(), s.end(),
            [](const Sample& x, const Sample& y) { return x.d != y.d ? x.d > y.d : x.index < y.index; });
  std::vector<std::size_t> starts{0};  // group k is s[starts[k] .. starts[k + 1])
  for (std::size_t k = 1; k < s.size(); ++k)
    if (!disparities_connect(s[k - 1].d, s[k].d, params.max_disparity_step)) starts.push_back(k);
  auto gap = [&](std::size_t g) {  // relative gap between group g - 1 and group g
    const double hi = s[starts[g] - 1].d, lo = s[starts[g]].d;
    return (hi - lo) / hi;
  };
  while (starts.size() > std::size_t(std::max(1, max_segments))) {
    std::size_t best = 1;
    for (std::size_t g = 2; g < starts.size(); ++g)
      if (gap(g) < gap(best)) best = g;
    starts.erase(starts.begin() + std::ptrdiff_t(best));
  }
  starts.push_back(s.size());
  for (std::size_t g = 0; g + 1 < starts.size(); ++g) {
    TileSegment seg;
    seg.mask.assign(std::size_t(tile.size) * tile.size, 0);
    for (std::size_t k = starts[g]; k < starts[g + 1]; ++k) seg.mask[std::size_t(s[k].index)] = 1;
    seg.samples = int(starts[g + 1] - starts[g]);
    seg.frustum = tile_frustum(ref, tile, params, seg.mask.data());
    out.push_back(std::move(seg));
  }
  return out;
}

}  // namespace we::ibrw
