// Golden renderer: select tiles by box, bin into regions, rasterize and reconstruct region by region.
#include "model/ibrw/render.hpp"

#include <algorithm>
#include <thread>

#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/reconstruct.hpp"
#include "model/ibrw/segment.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::ibrw {

namespace {

struct Primitive {
  int ref = 0;
  TileCoord tile;
  int segment = -1;  // into masks, -1 for the whole tile
  WarpbufferBox box;
};

// Runs work(t) for t in [0, threads), each on its own thread (in this one when threads is 1).
template <class Work>
void run_threads(int threads, const Work& work) {
  if (threads <= 1) {
    work(0);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
  for (auto& th : pool) th.join();
}

}  // namespace

RenderResult render_golden(const std::vector<const DepthImage*>& refs, const Camera& desired,
                           const RenderParams& params) {
  const KernelParams& kp = params.kernel;
  const RegionLayout layout =
      RegionLayout::of(desired.width(), desired.height(), kp, params.region_width, params.region_height);
  std::vector<WarpTransform> transforms;
  for (const DepthImage* r : refs) transforms.push_back(WarpTransform::between(r->camera, desired, kp.supersampling));

  // Pre-transformation: every tile's (or segment's) box. Reference images are independent: each
  // thread takes every nthreads-th one, and their primitives are joined in image order, so the
  // selection does not depend on the thread count.
  struct RefPrimitives {
    std::vector<Primitive> prims;
    std::vector<std::vector<std::uint8_t>> masks;  // Primitive::segment indexes these
  };
  std::vector<RefPrimitives> per_ref(refs.size());
  auto pretransform = [&](int r) {
    const DepthImage& ref = *refs[std::size_t(r)];
    RefPrimitives& out = per_ref[std::size_t(r)];
    for (int j0 = 0; j0 < ref.height(); j0 += kp.tile_size)
      for (int i0 = 0; i0 < ref.width(); i0 += kp.tile_size) {
        const TileCoord tile{i0, j0, kp.tile_size};
        auto add = [&](const TileFrustum& f, int segment) {
          const WarpbufferBox box =
              frustum_box(f, transforms[std::size_t(r)], kp, layout.width_locations(), layout.height_locations());
          if (!box.empty()) out.prims.push_back({r, tile, segment, box});
        };
        if (!params.segments) {
          add(tile_frustum(ref, tile, kp), -1);
          continue;
        }
        for (TileSegment& s : segment_tile(ref, tile, kp, params.max_segments)) {
          out.masks.push_back(std::move(s.mask));
          add(s.frustum, int(out.masks.size()) - 1);
        }
      }
  };
  const int pre_threads = std::max(1, std::min(params.threads, int(refs.size())));
  run_threads(pre_threads, [&](int t) {
    for (int r = t; r < int(refs.size()); r += pre_threads) pretransform(r);
  });
  std::vector<Primitive> prims;
  std::vector<std::vector<std::uint8_t>> masks;
  for (RefPrimitives& rp : per_ref) {
    const int offset = int(masks.size());
    for (Primitive& p : rp.prims) {
      if (p.segment >= 0) p.segment += offset;
      prims.push_back(p);
    }
    for (auto& m : rp.masks) masks.push_back(std::move(m));
  }

  // Binning, in primitive order.
  const int cols = layout.columns(), rows = layout.rows();
  std::vector<std::vector<std::uint32_t>> bins(std::size_t(cols) * rows);
  RenderStats stats;
  stats.primitives = std::int64_t(prims.size());
  for (std::uint32_t p = 0; p < prims.size(); ++p) {
    const WarpbufferBox& b = prims[p].box;
    const int rx0 = b.x0 / (params.region_width * kp.supersampling), rx1 = (b.x1 - 1) / (params.region_width * kp.supersampling);
    const int ry0 = b.y0 / (params.region_height * kp.supersampling), ry1 = (b.y1 - 1) / (params.region_height * kp.supersampling);
    for (int ry = ry0; ry <= std::min(ry1, rows - 1); ++ry)
      for (int rx = rx0; rx <= std::min(rx1, cols - 1); ++rx) {
        bins[std::size_t(ry) * cols + rx].push_back(p);
        ++stats.bin_entries;
      }
  }

  RenderResult result;
  result.image = Image(desired.width(), desired.height());
  result.holes.assign(std::size_t(desired.width()) * desired.height(), 0);

  // Regions, split over threads by index; each thread owns its warpbuffer, rasterizer and
  // reconstructor, and writes only its regions' pixels, so the image does not depend on threads.
  struct PerThread {
    std::vector<TileWarpCounts> counts;  // per primitive, samples = -1 until warped
    std::int64_t arrivals = 0, holes = 0, empty = 0;
  };
  const int nthreads = std::max(1, std::min(params.threads, cols * rows));
  std::vector<PerThread> per(static_cast<std::size_t>(nthreads));
  auto work = [&](int t) {
    PerThread& me = per[std::size_t(t)];
    me.counts.assign(prims.size(), TileWarpCounts{-1, 0});
    TileRasterizer raster(kp);
    RegionReconstructor recon(kp);
    Warpbuffer wb;
    for (int region = t; region < cols * rows; region += nthreads) {
      const int rx = region % cols, ry = region / cols;
      layout.prepare(wb, rx, ry);
      for (std::uint32_t p : bins[std::size_t(region)]) {
        const Primitive& prim = prims[p];
        const std::uint8_t* mask = prim.segment >= 0 ? masks[std::size_t(prim.segment)].data() : nullptr;
        me.counts[p] = raster.warp(*refs[std::size_t(prim.ref)], prim.tile, transforms[std::size_t(prim.ref)], mask);
        raster.rasterize(wb);
      }
      me.arrivals += wb.arrivals();
      const ReconstructCounts rc = recon.reconstruct(wb, layout, rx, ry, result.image, &result.holes);
      me.holes += rc.hole_pixels;
      me.empty += rc.empty_locations;
    }
  };
  run_threads(nthreads, work);

  for (std::size_t p = 0; p < prims.size(); ++p)
    for (const PerThread& me : per)
      if (me.counts[p].samples >= 0) {
        stats.samples += me.counts[p].samples;
        stats.subsamples += me.counts[p].subsamples;
        break;
      }
  for (const PerThread& me : per) {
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
