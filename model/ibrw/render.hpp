// The golden renderer: the WarpEngine's kernels run without the architecture, tile by tile and
// region by region in the order the engine uses, so the simulated engine must match it byte for byte.
#pragma once

#include <cstdint>
#include <vector>

#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"

namespace we::ibrw {

struct RenderParams {
  KernelParams kernel;
  int region_width = 128, region_height = 128;  // pixels
  bool segments = false;                        // VFCTS: bin and rasterize tile segments
  int max_segments = 8;
  int threads = 1;  // regions are independent: any count gives the same image
};

struct RenderStats {
  std::int64_t primitives = 0;   // tiles (or segments) with a non-empty box
  std::int64_t bin_entries = 0;  // primitives in all region bins, with repeats
  std::int64_t samples = 0;      // samples warped, each primitive once
  std::int64_t subsamples = 0;   // subsamples generated, each primitive once
  double n = 0;                  // subsamples a sample: the cycle model's n
  std::int64_t arrivals = 0;     // subsamples that reached a region warpbuffer, over all bins
  std::int64_t hole_pixels = 0;
  std::int64_t empty_locations = 0;
  double hole_fraction = 0;
};

struct RenderResult {
  Image image;
  std::vector<std::uint8_t> holes;  // image-sized, 1 where reconstruction found a hole
  RenderStats stats;
};

// Renders `desired` from `refs` (the caller selects them, e.g. its cell's panorama faces): every
// tile of every reference image, in order, gets its frustum and box; the boxes are binned into
// regions; each region (row-major) rasterizes its bin in order into its warpbuffer and is
// reconstructed.
RenderResult render_golden(const std::vector<const DepthImage*>& refs, const Camera& desired,
                           const RenderParams& params);

}  // namespace we::ibrw
