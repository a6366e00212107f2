// Golden renderer: select tiles by box, bin into regions, rasterize and reconstruct region by region.
#include "model/ibrw/render.hpp"

#include <algorithm>
#include <atomic>
#include <memory>
#include <stdexcept>

#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/reconstruct.hpp"
#include "model/ibrw/segment.hpp"
#include "model/ibrw/threads.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::ibrw {

namespace {

// A prepared primitive that reaches the desired view, with its reference image and its box there.
struct RenderPrimitive {
  int ref = 0;
  const ReferenceTiles::PreparedPrimitive* prepared = nullptr;
  WarpbufferBox box;
};

}  // namespace

ReferenceTiles::ReferenceTiles(const DepthImage& image, const RenderParams& params)
    : image_(&image),
      tile_size_(params.kernel.tile_size),
      max_segments_(params.max_segments),
      max_disparity_step_(params.kernel.max_disparity_step),
      segments_(params.segments) {
  const KernelParams& kp = params.kernel;
  for (int j0 = 0; j0 < image.height(); j0 += kp.tile_size)
    for (int i0 = 0; i0 < image.width(); i0 += kp.tile_size) {
      const TileCoord tile{i0, j0, kp.tile_size};
      if (!segments_) {
        const TileFrustum f = tile_frustum(image, tile, kp);
        if (!f.empty()) prims_.push_back({tile, -1, f});
        continue;
      }
      const int ni = std::min(kp.tile_size, image.width() - i0), nj = std::min(kp.tile_size, image.height() - j0);
      for (const TileSegment& s : segment_tile(image, tile, kp, params.max_segments)) {
        if (s.frustum.empty()) continue;
        // A segment of all the tile's samples draws as the whole tile: no mask to keep.
        if (s.samples == ni * nj) {
          prims_.push_back({tile, -1, s.frustum});
          continue;
        }
        prims_.push_back({tile, int(masks_.size()), s.frustum});
        masks_.insert(masks_.end(), s.mask.begin(), s.mask.end());
      }
    }
}

bool ReferenceTiles::prepared_for(const RenderParams& params) const {
  return tile_size_ == params.kernel.tile_size && max_disparity_step_ == params.kernel.max_disparity_step &&
         segments_ == params.segments && (!segments_ || max_segments_ == params.max_segments);
}

std::vector<ReferenceTiles> prepare_references(const std::vector<const DepthImage*>& refs, const RenderParams& params) {
  std::vector<std::unique_ptr<ReferenceTiles>> made(refs.size());
  for_each_item(params.threads, refs.size(),
                [&](std::size_t r) { made[r] = std::make_unique<ReferenceTiles>(*refs[r], params); });
  std::vector<ReferenceTiles> out;
  out.reserve(refs.size());
  for (auto& m : made) out.push_back(std::move(*m));
  return out;
}

RenderResult render_golden(const std::vector<const DepthImage*>& refs, const Camera& desired,
                           const RenderParams& params) {
  const std::vector<ReferenceTiles> prepared = prepare_references(refs, params);
  std::vector<const ReferenceTiles*> ptrs;
  for (const ReferenceTiles& p : prepared) ptrs.push_back(&p);
  return render_golden(ptrs, desired, params);
}

namespace {

// Every prepared primitive's box for this camera. Reference images are independent: the threads
// take them one at a time, and their primitives are joined in image order, so the selection does
// not depend on the thread count.
std::vector<RenderPrimitive> select_primitives(const std::vector<const ReferenceTiles*>& refs,
                                               const std::vector<WarpTransform>& transforms, const RegionLayout& layout,
                                               const RenderParams& params) {
  std::vector<std::vector<RenderPrimitive>> per_ref(refs.size());
  for_each_item(params.threads, refs.size(), [&](std::size_t r) {
    for (const ReferenceTiles::PreparedPrimitive& p : refs[r]->primitives()) {
      const WarpbufferBox box =
          frustum_box(p.frustum, transforms[r], params.kernel, layout.width_locations(), layout.height_locations());
      if (!box.empty()) per_ref[r].push_back({int(r), &p, box});
    }
  });
  std::vector<RenderPrimitive> prims;
  for (const std::vector<RenderPrimitive>& rp : per_ref) prims.insert(prims.end(), rp.begin(), rp.end());
  return prims;
}

// Each region's primitives, in primitive order: those whose boxes overlap it.
std::vector<std::vector<std::uint32_t>> bin_primitives(const std::vector<RenderPrimitive>& prims,
                                                       const RegionLayout& layout, const RenderParams& params) {
  const int cols = layout.columns(), rows = layout.rows(), ss = params.kernel.supersampling;
  std::vector<std::vector<std::uint32_t>> bins(std::size_t(cols) * rows);
  for (std::uint32_t p = 0; p < prims.size(); ++p) {
    const WarpbufferBox& b = prims[p].box;
    const int rx0 = b.x0 / (params.region_width * ss), rx1 = (b.x1 - 1) / (params.region_width * ss);
    const int ry0 = b.y0 / (params.region_height * ss), ry1 = (b.y1 - 1) / (params.region_height * ss);
    for (int ry = ry0; ry <= std::min(ry1, rows - 1); ++ry)
      for (int rx = rx0; rx <= std::min(rx1, cols - 1); ++rx) bins[std::size_t(ry) * cols + rx].push_back(p);
  }
  return bins;
}

// What one thread of render_regions counted.
struct RegionCounts {
  std::vector<TileWarpCounts> counts;  // per primitive, samples = -1 until warped
  std::int64_t arrivals = 0, holes = 0, empty = 0;
};

// Regions, taken by the threads one at a time, the largest bins first (so that no thread is left
// with a long region at the end); each thread owns its warpbuffer, rasterizer and reconstructor
// and writes only its regions' pixels, and the counts are sums, so nothing depends on threads.
std::vector<RegionCounts> render_regions(const std::vector<const ReferenceTiles*>& refs,
                                         const std::vector<WarpTransform>& transforms,
                                         const std::vector<RenderPrimitive>& prims,
                                         const std::vector<std::vector<std::uint32_t>>& bins,
                                         const RegionLayout& layout, const RenderParams& params, RenderResult& result) {
  const int cols = layout.columns(), regions = layout.columns() * layout.rows();
  const int nthreads = std::max(1, std::min(params.threads, regions));
  std::vector<RegionCounts> per(static_cast<std::size_t>(nthreads));
  std::vector<int> order(static_cast<std::size_t>(regions));
  for (int r = 0; r < regions; ++r) order[std::size_t(r)] = r;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return bins[std::size_t(a)].size() > bins[std::size_t(b)].size(); });
  std::atomic<std::size_t> next{0};
  run_threads(nthreads, [&](int t) {
    RegionCounts& me = per[std::size_t(t)];
    me.counts.assign(prims.size(), TileWarpCounts{-1, 0});
    TileRasterizer raster(params.kernel);
    RegionReconstructor recon(params.kernel);
    Warpbuffer wb;
    for (std::size_t k; (k = next.fetch_add(1)) < order.size();) {
      const int region = order[k], rx = region % cols, ry = region / cols;
      layout.prepare(wb, rx, ry);
      for (std::uint32_t p : bins[std::size_t(region)]) {
        const RenderPrimitive& prim = prims[p];
        const ReferenceTiles& ref = *refs[std::size_t(prim.ref)];
        me.counts[p] =
            raster.warp(ref.image(), prim.prepared->tile, transforms[std::size_t(prim.ref)], ref.mask(*prim.prepared));
        raster.rasterize(wb);
      }
      me.arrivals += wb.arrivals();
      const ReconstructCounts rc = recon.reconstruct(wb, layout, rx, ry, result.image, &result.holes);
      me.holes += rc.hole_pixels;
      me.empty += rc.empty_locations;
    }
  });
  return per;
}

}  // namespace

RenderResult render_golden(const std::vector<const ReferenceTiles*>& refs, const Camera& desired,
                           const RenderParams& params) {
  const KernelParams& kp = params.kernel;
  for (const ReferenceTiles* r : refs)
    if (!r->prepared_for(params))
      throw std::invalid_argument(
          "render_golden: a reference image was prepared with another tile size, disocclusion step or segmentation");
  const RegionLayout layout =
      RegionLayout::of(desired.width(), desired.height(), kp, params.region_width, params.region_height);
  std::vector<WarpTransform> transforms;
  for (const ReferenceTiles* r : refs)
    transforms.push_back(WarpTransform::between(r->image().camera, desired, kp.supersampling));
  const std::vector<RenderPrimitive> prims = select_primitives(refs, transforms, layout, params);
  const std::vector<std::vector<std::uint32_t>> bins = bin_primitives(prims, layout, params);

  RenderResult result;
  result.image = Image(desired.width(), desired.height());
  result.holes.assign(std::size_t(desired.width()) * desired.height(), 0);
  const std::vector<RegionCounts> per = render_regions(refs, transforms, prims, bins, layout, params, result);

  RenderStats stats;
  stats.primitives = std::int64_t(prims.size());
  for (const auto& bin : bins) stats.bin_entries += std::int64_t(bin.size());
  for (std::size_t p = 0; p < prims.size(); ++p)
    for (const RegionCounts& me : per)
      if (me.counts[p].samples >= 0) {
        stats.samples += me.counts[p].samples;
        stats.subsamples += me.counts[p].subsamples;
        break;
      }
  for (const RegionCounts& me : per) {
    stats.arrivals += me.arrivals;
    stats.hole_pixels += me.holes;
    stats.empty_locations += me.empty;
  }
  stats.n = stats.samples ? double(stats.subsamples) / double(stats.samples) : 0;
  stats.hole_fraction = double(stats.hole_pixels) / double(result.holes.size());
  result.stats = stats;
  return result;
}

}  // namespace we::ibrw
