// The golden renderer: the WarpEngine's kernels run without the architecture, tile by tile and
// region by region in the order the engine uses, so the simulated engine must match it byte for byte.
#pragma once

#include <cstdint>
#include <vector>

#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"
#include "model/ibrw/tile.hpp"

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

// A reference image prepared for rendering in retained mode (the paper segments its tiles in a
// preprocess): every tile's frustum, or with `segments` every segment's frustum and sample mask,
// in tile order (row-major). They depend on the image and on the tile size, the disocclusion rule
// and the segmentation only, never on the desired camera, so they are made once an image and
// reused for every frame rendered from it. The image must outlive this.
class ReferenceTiles {
 public:
  ReferenceTiles(const DepthImage& image, const RenderParams& params);

  // A tile, or one of its segments, with its frustum: what a frame selects from.
  struct PreparedPrimitive {
    TileCoord tile;
    int mask = -1;  // offset of its size x size sample mask in masks(), -1 for every sample of the tile
    TileFrustum frustum;
  };
  const DepthImage& image() const { return *image_; }
  const std::vector<PreparedPrimitive>& primitives() const { return prims_; }
  const std::uint8_t* mask(const PreparedPrimitive& p) const { return p.mask < 0 ? nullptr : masks_.data() + p.mask; }
  // Whether these were made with the same tiling, disocclusion rule and segmentation as `params`
  // ask for (render_golden refuses others).
  bool prepared_for(const RenderParams& params) const;

 private:
  const DepthImage* image_;
  int tile_size_, max_segments_;
  double max_disparity_step_;
  bool segments_;
  std::vector<PreparedPrimitive> prims_;
  std::vector<std::uint8_t> masks_;  // masks of segments that leave out some of their tile's samples
};

// Prepares each image, the images split over params.threads (each is independent, so the result
// does not depend on the count).
std::vector<ReferenceTiles> prepare_references(const std::vector<const DepthImage*>& refs, const RenderParams& params);

// Renders `desired` from `refs` (the caller selects them, e.g. its cell's panorama faces): every
// prepared primitive of every reference image, in order, gets its box for this camera; the boxes
// are binned into regions; each region (row-major) rasterizes its bin in order into its
// warpbuffer and is reconstructed. Throws std::invalid_argument for references prepared with other
// parameters than `params`.
RenderResult render_golden(const std::vector<const ReferenceTiles*>& refs, const Camera& desired,
                           const RenderParams& params);
// One-off frame: prepares `refs` (prepare_references) and renders from them.
RenderResult render_golden(const std::vector<const DepthImage*>& refs, const Camera& desired,
                           const RenderParams& params);

}  // namespace we::ibrw
