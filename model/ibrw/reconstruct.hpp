// Reconstruction buffer: a region's resolved warpbuffer filtered to its pixels, holes found and filled.
//
// Forward (the WarpEngine's): pixel (i, j), centre c = ((i + 1/2) s, (j + 1/2) s) in locations,
// is the weighted mean of the surviving subsamples at true positions p = location + offset with
// |p - c| < R along both axes (R = filter_radius_locations), weight (1 - |dx|/R)(1 - |dy|/R): a
// tent on where the subsample really is, not on its location's centre. With the default R = 1 at
// 2x2 a pixel reads just its own four locations, and a sample warped onto a pixel centre (identity)
// is reproduced exactly.
// Splat (the baseline): the plain mean of the non-empty locations among the pixel's s x s.
//
// Holes: a pixel with no subsample of positive weight. Rule: up to hole_fill_passes passes, each
// giving every hole that has a non-hole among its 8 neighbours in the region the mean of those
// neighbours (as they stood before the pass); holes still left are black. Everything stays in the
// region, so regions reconstruct independently, in any order, with the same result.
#pragma once

#include <cstdint>
#include <vector>

#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::ibrw {

struct ReconstructCounts {
  std::int64_t pixels = 0;
  std::int64_t hole_pixels = 0;      // before filling
  std::int64_t empty_locations = 0;  // of the region's own locations
};

class RegionReconstructor {
 public:
  explicit RegionReconstructor(const KernelParams& params) : params_(params) {}

  // Writes region (rx, ry)'s pixels of `out` (the whole desired image) from `wb`, which
  // `layout.prepare` set up for that region. `holes`, when given, is image-sized: 1 marks a hole.
  ReconstructCounts reconstruct(const Warpbuffer& wb, const RegionLayout& layout, int rx, int ry, Image& out,
                                std::vector<std::uint8_t>* holes = nullptr);

 private:
  // Fills the pw x ph region's `left` holes from their neighbours, hole_fill_passes passes at most.
  void fill_holes(int pw, int ph, std::int64_t left);

  KernelParams params_;
  std::vector<glm::vec3> color_, next_;
  std::vector<std::uint8_t> hole_, next_hole_;
};

}  // namespace we::ibrw
