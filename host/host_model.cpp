// The host's frame: selection, pre-transformation, binning, allocation, directory, job.
#include "host/host_model.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "model/analytic/cost.hpp"
#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/segment.hpp"
#include "model/ibrw/warp.hpp"

namespace we::host {

ibrw::KernelParams kernel_params(const config::Config& cfg) {
  ibrw::KernelParams kp;
  kp.supersampling = static_cast<int>(cfg.integer("warpbuffer.supersampling"));
  kp.tile_size = static_cast<int>(cfg.integer("tile.size"));
  kp.reconstruction = cfg.choice("reconstruction.method") == "splat" ? ibrw::Reconstruction::splat
                                                                     : ibrw::Reconstruction::forward;
  return kp;
}

ibrw::Camera output_camera(const config::Config& cfg, const ibrw::Camera& path_camera) {
  const auto res = cfg.resolution("output.resolution");
  const double f = 0.5 * res.width / std::tan(0.5 * cfg.real("output.fov") * M_PI / 180.0);
  return ibrw::Camera(res.width, res.height, ibrw::Intrinsics{f, f, 0.5 * res.width, 0.5 * res.height},
                      path_camera.rotation(), path_camera.center());
}

std::vector<ibrw::Camera> output_path(const config::Config& cfg, const scenes::Scene& scene) {
  std::vector<ibrw::Camera> cameras;
  for (const auto& c : scene.path_cameras(cfg.text("scene.path"), cfg.real("output.rate")))
    cameras.push_back(output_camera(cfg, c));
  if (const auto limit = static_cast<std::size_t>(cfg.integer("sim.frames")); limit > 0 && cameras.size() > limit)
    cameras.resize(limit);
  return cameras;
}

HostModel::HostModel(const config::Config& cfg, const scenes::Scene& scene)
    : cfg_(cfg), scene_(scene), kp_(kernel_params(cfg)), grid_(RegionGrid::from_config(cfg)),
      segments_(cfg.choice("host.mode") == "vfcts"), max_segments_(static_cast<int>(cfg.integer("host.segments"))),
      nodes_(static_cast<int>(cfg.integer("nodes"))), predicted_n_(cfg.real("warp_array.subsamples")),
      allocator_(make_allocator(cfg.choice("host.allocation"), cfg)),
      directory_(nodes_, parse_cache_policy(cfg.choice("host.cache_policy")),
                 static_cast<std::size_t>(static_cast<double>(cfg.integer("tile_cache.chips")) *
                                          cfg.real("tile_cache.capacity") /
                                          (static_cast<double>(kp_.tile_size * kp_.tile_size) *
                                           cfg.real("tile.sample_bytes")))) {}

const HostModel::ImageTiles& HostModel::tiles_of(std::uint32_t image) {
  auto it = tiles_.find(image);
  if (it != tiles_.end()) return it->second;
  ImageTiles t;
  t.image = scene_.image(image);
  const ibrw::DepthImage& ref = *t.image;
  for (int j0 = 0; j0 < ref.height(); j0 += kp_.tile_size)
    for (int i0 = 0; i0 < ref.width(); i0 += kp_.tile_size) {
      const ibrw::TileCoord tile{i0, j0, kp_.tile_size};
      if (!segments_) {
        const int samples = std::min(kp_.tile_size, ref.width() - i0) * std::min(kp_.tile_size, ref.height() - j0);
        t.entries.push_back({tile, 0, samples, ibrw::tile_frustum(ref, tile, kp_), {}});
        continue;
      }
      std::uint8_t seg = 0;
      for (ibrw::TileSegment& s : ibrw::segment_tile(ref, tile, kp_, max_segments_))
        t.entries.push_back({tile, seg++, s.samples, s.frustum, std::move(s.mask)});
    }
  return tiles_.emplace(image, std::move(t)).first->second;
}

HostFrame HostModel::plan(const ibrw::Camera& camera, int frame, bool count) {
  HostFrame hf;
  hf.camera = camera;
  hf.job.frame = frame;
  HostFigures& fig = hf.figures;

  // 1. The camera's cell's images; images of other cells are let go (memory follows the view).
  std::vector<std::uint32_t> images;
  for (std::size_t i : scene_.images_for(camera.center())) images.push_back(static_cast<std::uint32_t>(i));
  for (auto it = tiles_.begin(); it != tiles_.end();)
    it = std::find(images.begin(), images.end(), it->first) == images.end() ? tiles_.erase(it) : std::next(it);

  // 2-3. Selection and pre-transformation: a primitive is selected when its box meets the screen.
  const int W = grid_.width(), H = grid_.height();
  std::vector<ScreenBox> boxes;
  std::unordered_set<std::uint64_t> distinct_tiles;
  ibrw::TileRasterizer raster(kp_);
  for (std::uint32_t image : images) {
    const ImageTiles& it = tiles_of(image);
    hf.images[image] = it.image;
    const ibrw::WarpTransform w = ibrw::WarpTransform::between(it.image->camera, camera, kp_.supersampling);
    for (const auto& e : it.entries) {
      const ibrw::WarpbufferBox b = ibrw::frustum_box(e.frustum, w, kp_, W, H);
      if (b.empty()) continue;
      Primitive p{image, e.tile, e.segment, e.mask.empty() ? nullptr : e.mask.data(), e.samples, 0};
      if (count) p.subsamples = raster.warp(*it.image, e.tile, w, p.mask).subsamples;
      else p.subsamples = static_cast<std::int64_t>(std::llround(predicted_n_ * e.samples));
      hf.primitives.push_back(p);
      boxes.push_back({double(b.x0), double(b.y0), double(b.x1), double(b.y1)});
      distinct_tiles.insert(TileId{image, std::uint16_t(e.tile.i0 / kp_.tile_size), std::uint16_t(e.tile.j0 / kp_.tile_size), 0}.key());
      fig.samples += p.samples;
      fig.subsamples += p.subsamples;
    }
  }
  fig.selected_primitives = hf.primitives.size();
  fig.selected_tiles = distinct_tiles.size();
  fig.tiles_per_pixel = static_cast<double>(fig.selected_tiles) / (double(camera.width()) * camera.height());

  // 4. Binning.
  const Bins bins = bin_tiles(grid_, boxes);
  fig.binned = bins.binned_tiles;
  fig.overlap = bins.overlap_factor();

  // Error (paper 3.1): a bin entry whose primitive has no sample landing in that region.
  if (count) {
    for (int r = 0; r < grid_.regions(); ++r) {
      const RegionRect rect = grid_.rect(RegionId(r));
      for (std::uint32_t pi : bins.tiles[static_cast<std::size_t>(r)]) {
        const Primitive& p = hf.primitives[pi];
        const ibrw::DepthImage& ref = *hf.images[p.image];
        raster.warp(ref, p.tile, ibrw::WarpTransform::between(ref.camera, camera, kp_.supersampling), p.mask);
        bool lands = false;
        const int nx = std::min(p.tile.size, ref.width() - p.tile.i0), ny = std::min(p.tile.size, ref.height() - p.tile.j0);
        for (int b = 0; b < ny && !lands; ++b)
          for (int a = 0; a < nx && !lands; ++a) {
            if (p.mask && !p.mask[b * p.tile.size + a]) continue;
            const auto& c = raster.corner(a, b);
            lands = c.valid && c.x >= rect.x0 && c.x < rect.x1 && c.y >= rect.y0 && c.y < rect.y1;
          }
        fig.rendered_nowhere += !lands;
      }
    }
    fig.error_percent = fig.binned ? 100.0 * double(fig.rendered_nowhere) / double(fig.binned) : 0.0;
  }

  // 5. Allocation from predicted region costs: warp cycles plus output cycles of the subsamples.
  const double warp_cycles = static_cast<double>(cfg_.integer("warp_array.warp_cycles"));
  const double output_cycles = static_cast<double>(cfg_.integer("warp_array.output_cycles"));
  const double tile_samples = double(kp_.tile_size) * kp_.tile_size;
  AllocationInput in;
  in.nodes = nodes_;
  in.previous = previous_;
  in.region_cycles.assign(static_cast<std::size_t>(grid_.regions()), 0.0);
  for (int r = 0; r < grid_.regions(); ++r)
    for (std::uint32_t pi : bins.tiles[static_cast<std::size_t>(r)])
      in.region_cycles[static_cast<std::size_t>(r)] +=
          analytic::tile_cycles(double(hf.primitives[pi].subsamples) / tile_samples, warp_cycles, output_cycles);
  const std::vector<NodeId> node_of = allocator_->allocate(in);
  previous_ = node_of;
  fig.predicted_imbalance = predicted_imbalance(in.region_cycles, node_of, nodes_);

  // 6. The directory: each node's distinct tiles, in the order its regions first use them.
  hf.job.nodes.resize(static_cast<std::size_t>(nodes_));
  std::vector<std::vector<TileId>> needs(static_cast<std::size_t>(nodes_));
  std::vector<std::unordered_set<std::uint64_t>> seen(static_cast<std::size_t>(nodes_));
  for (int r = 0; r < grid_.regions(); ++r) {
    const auto n = static_cast<std::size_t>(node_of[static_cast<std::size_t>(r)].value);
    RegionJob rj{RegionId(r), {}};
    for (std::uint32_t pi : bins.tiles[static_cast<std::size_t>(r)]) {
      const Primitive& p = hf.primitives[pi];
      const TileId id{p.image, std::uint16_t(p.tile.i0 / kp_.tile_size), std::uint16_t(p.tile.j0 / kp_.tile_size), 0};
      // Segments travel and are cached as their whole tile: the engine waits for the tile.
      rj.tiles.push_back(TileJob{id, pi, static_cast<std::uint32_t>(p.samples), static_cast<std::uint32_t>(p.subsamples)});
      if (seen[n].insert(id.key()).second) needs[n].push_back(id);
    }
    hf.job.nodes[n].regions.push_back(std::move(rj));
  }
  hf.job.regions = grid_.regions();
  const FrameTraffic traffic = directory_.resolve_frame(needs);
  fig.host_tiles = traffic.host_tiles;
  fig.peer_tiles = traffic.peer_tiles;
  fig.cache_hits = traffic.cache_hits;

  // 7. The job's deliveries: what does not come from the node's own cache.
  for (int n = 0; n < nodes_; ++n)
    for (const TileDelivery& d : traffic.by_node[static_cast<std::size_t>(n)])
      if (d.source != TileSource::cache) hf.job.nodes[static_cast<std::size_t>(n)].deliveries.push_back(d);
  return hf;
}

}  // namespace we::host
