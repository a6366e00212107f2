// The knobs of the functional kernels (rasterization, box, reconstruction), in one place.
#pragma once

#include <cmath>

namespace we::ibrw {

// Which reconstruction the kernels do: the WarpEngine's forward rasterization with offsets, or the
// baseline that splats every sample into one warpbuffer location and box-filters location centres.
enum class Reconstruction { forward, splat };

struct KernelParams {
  int supersampling = 2;  // warpbuffer locations a pixel along each axis (2: 2x2)
  int tile_size = 16;     // samples along a tile's side
  double hither = 1e-3;   // desired view-axis depth below which a sample is rejected (scene units)
  // Two neighbouring samples are connected only if their disparities differ by at most this share
  // of the larger one (depth ratio within 1 / (1 - t)): beyond it they are a disocclusion.
  double max_disparity_step = 0.1;
  // ... and only if their warped edge is at most this long (Chebyshev, in warpbuffer locations;
  // at most 255): a longer edge is a disocclusion seen edge-on, and it bounds the interpolation factors.
  double max_edge_locations = 16;
  // Reconstruction tent radius around a pixel centre, in warpbuffer locations. 1 (half a pixel at
  // 2x2) keeps a pixel's filter inside its own s x s locations, so a region needs no guard band.
  double filter_radius_locations = 1;
  int hole_fill_passes = 8;  // passes of the hole-filling rule (see reconstruct.hpp)
  Reconstruction reconstruction = Reconstruction::forward;
  // Visibility between reference images that sample the same surface at different rates: a
  // subsample's z-test key is its 1/z times 1 - density_bias log2(n_u n_v) (its quad's interpolation
  // factors), so of two subsamples within about density_bias relative depth per doubling of their
  // quads' areas, the one from the more densely sampled reference wins. 0 turns it off; the splat
  // baseline (one subsample a sample) is never biased.
  double density_bias = 0.01;

  // Locations beyond a region's own that its pixels' filters reach: the guard band of a region's
  // warpbuffer, and how far a tile box grows for the filter. Pixel centres sit at (i + 1/2) s.
  int guard() const {
    const double g = std::ceil(filter_radius_locations - 0.5 * supersampling);
    return g > 0 ? static_cast<int>(g) : 0;
  }
};

}  // namespace we::ibrw
