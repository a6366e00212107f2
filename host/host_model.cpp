// The host's frame: selection, pre-transformation, binning, allocation, directory, job.
#include "host/host_model.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>

#include "host/bank_loads.hpp"
#include "model/config/derived.hpp"
#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/segment.hpp"
#include "model/ibrw/threads.hpp"
#include "model/ibrw/warp.hpp"

namespace we::host {

ibrw::KernelParams kernel_params(const config::Config& cfg) {
  ibrw::KernelParams kp;
  kp.supersampling = static_cast<int>(cfg.integer("warpbuffer.supersampling"));
  kp.tile_size = static_cast<int>(cfg.integer("tile.size"));
  kp.reconstruction =
      cfg.choice("reconstruction.method") == "splat" ? ibrw::Reconstruction::splat : ibrw::Reconstruction::forward;
  return kp;
}

ibrw::RenderParams render_params(const config::Config& cfg) {
  ibrw::RenderParams rp;
  rp.kernel = kernel_params(cfg);
  rp.region_width = static_cast<int>(cfg.integer("region.width"));
  rp.region_height = static_cast<int>(cfg.integer("region.height"));
  rp.segments = cfg.choice("host.mode") == "vfcts";
  rp.max_segments = static_cast<int>(cfg.integer("host.segments"));
  rp.threads = worker_threads(cfg);
  return rp;
}

int worker_threads(const config::Config& cfg) {
  const auto n = static_cast<int>(cfg.integer("sim.threads"));
  return n > 0 ? n : ibrw::available_cores();
}

ibrw::Camera output_camera(const config::Config& cfg, const ibrw::Camera& path_camera) {
  const auto res = cfg.resolution("output.resolution");
  if (const auto k = config::output_intrinsics(cfg))
    return ibrw::Camera(res.width, res.height, ibrw::Intrinsics{(*k)[0], (*k)[1], (*k)[2], (*k)[3]},
                        path_camera.rotation(), path_camera.center());
  const double f = 0.5 * res.width / std::tan(0.5 * cfg.real("output.fov") * M_PI / 180.0);
  return ibrw::Camera(res.width, res.height, ibrw::Intrinsics{f, f, 0.5 * res.width, 0.5 * res.height},
                      path_camera.rotation(), path_camera.center());
}

std::vector<ibrw::Camera> output_path(const config::Config& cfg, const scenes::Scene& scene) {
  std::vector<ibrw::Camera> cameras = scene.path_cameras(cfg.text("scene.path"), cfg.real("output.rate"),
                                                         static_cast<std::size_t>(cfg.integer("sim.frames")));
  for (auto& c : cameras) c = output_camera(cfg, c);
  return cameras;
}

std::size_t output_frames(const config::Config& cfg, const scenes::Scene& scene) {
  const std::size_t all = scene.path_frames(cfg.text("scene.path"), cfg.real("output.rate"));
  const auto limit = static_cast<std::size_t>(cfg.integer("sim.frames"));
  return limit > 0 ? std::min(all, limit) : all;
}

HostModel::HostModel(const config::Config& cfg, const scenes::Scene& scene)
    : cfg_(cfg),
      scene_(scene),
      kp_(kernel_params(cfg)),
      grid_(RegionGrid::from_config(cfg)),
      selector_(make_tile_selector(cfg.choice("host.mode"), cfg, kp_)),
      max_segments_(static_cast<int>(cfg.integer("host.segments"))),
      nodes_(static_cast<int>(cfg.integer("nodes"))),
      threads_(worker_threads(cfg)),
      predicted_n_(cfg.real("warp_array.subsamples")),
      allocator_(make_allocator(cfg.choice("host.allocation"), cfg)),
      quadrants_(cfg.choice("host.allocation") == "split" && cfg.integer("region.width") % 2 == 0 &&
                         cfg.integer("region.height") % 2 == 0
                     ? std::optional<RegionGrid>(RegionGrid(grid_.width(), grid_.height(), grid_.region_width() / 2,
                                                            grid_.region_height() / 2))
                     : std::nullopt),
      directory_(nodes_, parse_cache_policy(cfg.choice("host.cache_policy")),
                 static_cast<std::size_t>(config::tile_cache_tiles(cfg))) {}

namespace {
// Pixels are read in blocks of the reference images' EXR tiles (depth_image_io.hpp), each once.
constexpr int kBlock = 64;
// Tiles a side of a group whose header bounds are joined into one (ImageTiles::group_bound).
constexpr int kGroup = 4;

// The least frustum holding both (an empty one holds nothing).
void join(ibrw::TileFrustum& into, const ibrw::TileFrustum& f) {
  if (f.empty()) return;
  if (into.empty()) {
    into = f;
    return;
  }
  into.u0 = std::min(into.u0, f.u0), into.u1 = std::max(into.u1, f.u1);
  into.v0 = std::min(into.v0, f.v0), into.v1 = std::max(into.v1, f.v1);
  into.d_min = std::min(into.d_min, f.d_min), into.d_max = std::max(into.d_max, f.d_max);
}

}  // namespace

ibrw::TileFrustum HostModel::header_bound(const ImageTiles& t, int tx, int ty) const {
  // The frustum of everything the tile can write, footprint and apron included, from the header's
  // depth ranges of the tile and of the three tiles its apron reaches into: it holds tile_frustum's
  // (of any segment), so its box holds theirs, and a tile whose bound misses the view is never read.
  const scenes::DepthImageReader& r = *t.reader;
  const int ts = kp_.tile_size, W = r.width(), H = r.height();
  float lo = std::numeric_limits<float>::infinity(), hi = 0;
  for (int b = ty; b <= std::min(ty + 1, t.tiles_y - 1); ++b)
    for (int a = tx; a <= std::min(tx + 1, t.tiles_x - 1); ++a) {
      const glm::vec2 range = t.ranges[static_cast<std::size_t>(b) * t.tiles_x + a];
      lo = std::min(lo, range.x), hi = std::max(hi, range.y);
    }
  const int i0 = tx * ts, j0 = ty * ts;
  ibrw::TileFrustum f;
  f.u0 = i0 + 0.5, f.u1 = std::min(i0 + ts, W - 1) + 0.5;
  f.v0 = j0 + 0.5, f.v1 = std::min(j0 + ts, H - 1) + 0.5;
  f.d_min = ibrw::disparity_of(hi);
  f.d_max = ibrw::disparity_of(lo);
  return f;
}

HostModel::ImageTiles HostModel::open_image(std::uint32_t image) const {
  ImageTiles t;
  t.reader = scene_.reader(image);
  const scenes::DepthImageReader& r = *t.reader;
  const int ts = kp_.tile_size, W = r.width(), H = r.height();
  t.tiles_x = (W + ts - 1) / ts;
  t.tiles_y = (H + ts - 1) / ts;
  const auto n = static_cast<std::size_t>(t.tiles_x) * static_cast<std::size_t>(t.tiles_y);
  t.records = TileRecords(t.tiles_x, t.tiles_y, ts);
  t.pixels_in.assign(n, 0);
  t.one_surface.assign(n, 0);
  if (const std::string file = r.file(); !file.empty()) {
    TileRecordsKey key;
    key.content = scenes::file_content_hash(file);
    key.width = W, key.height = H, key.tile_size = ts;
    key.segments = selector_->segments();
    key.max_segments = max_segments_;
    key.max_disparity_step = kp_.max_disparity_step;
    t.records.load(TileRecords::file_for(key), key);  // a missing, damaged or stale file: made again
    t.key = key;
  }
  t.block_loaded.assign(
      static_cast<std::size_t>((W + kBlock - 1) / kBlock) * static_cast<std::size_t>((H + kBlock - 1) / kBlock), 0);
  if (r.range_tile() == ts) {
    t.bounded = true;
    t.ranges.resize(n);
    for (int ty = 0; ty < t.tiles_y; ++ty)
      for (int tx = 0; tx < t.tiles_x; ++tx)
        t.ranges[static_cast<std::size_t>(ty) * t.tiles_x + tx] = r.depth_range(tx, ty);
    // frustum_box is monotonic in its frustum (the box of the projected corners, padded by an
    // increasing function), so a group's or the image's empty box means every tile's is empty.
    t.groups_x = (t.tiles_x + kGroup - 1) / kGroup;
    t.group_bound.resize(static_cast<std::size_t>(t.groups_x) *
                         static_cast<std::size_t>((t.tiles_y + kGroup - 1) / kGroup));
    for (int ty = 0; ty < t.tiles_y; ++ty)
      for (int tx = 0; tx < t.tiles_x; ++tx) {
        const ibrw::TileFrustum f = header_bound(t, tx, ty);
        join(t.group_bound[static_cast<std::size_t>(ty / kGroup) * t.groups_x + tx / kGroup], f);
        join(t.image_bound, f);
      }
  }
  return t;
}

void HostModel::prepare(ImageTiles& it, int tx, int ty, bool pixels) {
  const std::size_t k = static_cast<std::size_t>(ty) * it.tiles_x + tx;
  const bool known = it.records.known(k);
  if (known && (!pixels || it.pixels_in[k])) return;
  const scenes::DepthImageReader& r = *it.reader;
  const int ts = kp_.tile_size, W = r.width(), H = r.height(), i0 = tx * ts, j0 = ty * ts;
  if (!it.image) {
    auto img = std::make_shared<ibrw::DepthImage>();
    img->camera = r.camera();
    img->color = ibrw::Image(W, H);
    img->depth.assign(static_cast<std::size_t>(W) * H, 0.f);
    it.image = std::move(img);
  }
  // The footprint: the tile and its one-sample apron.
  const int blocks_x = (W + kBlock - 1) / kBlock;
  for (int by = j0 / kBlock; by <= std::min(j0 + ts, H - 1) / kBlock; ++by)
    for (int bx = i0 / kBlock; bx <= std::min(i0 + ts, W - 1) / kBlock; ++bx) {
      std::uint8_t& loaded = it.block_loaded[static_cast<std::size_t>(by) * blocks_x + bx];
      if (loaded) continue;
      const scenes::PixelWindow win = r.read(bx * kBlock, by * kBlock, kBlock, kBlock);
      for (int j = 0; j < win.color.height; ++j)
        for (int i = 0; i < win.color.width; ++i) {
          const std::size_t at = static_cast<std::size_t>(win.y0 + j) * W + win.x0 + i;
          it.image->color.rgb[at] = win.color.at(i, j);
          it.image->depth[at] = win.z(i, j);
        }
      loaded = 1;
    }
  it.pixels_in[k] = 1;
  if (known) return;
  const ibrw::DepthImage& ref = *it.image;
  const ibrw::TileCoord tile{i0, j0, ts};
  if (!selector_->segments())
    it.records.set_whole(k, std::min(ts, W - i0) * std::min(ts, H - j0), ibrw::tile_frustum(ref, tile, kp_));
  else
    it.records.set_segments(k, ibrw::segment_tile(ref, tile, kp_, max_segments_));
}

void HostModel::save_records(const ImageTiles& it) {
  if (!it.key || !it.records.changed()) return;
  try {
    it.records.save(TileRecords::file_for(*it.key), *it.key);
  } catch (const std::exception& e) {
    // A cache folder that cannot be written (read-only, full): the next run makes the tiles again.
    scenes::warn_cache_unwritable(e.what());
  }
}

HostModel::~HostModel() {
  for (const auto& [image, it] : tiles_) save_records(it);
}

HostFrame HostModel::plan(const ibrw::Camera& camera, int frame, const PlanDetail& detail) {
  HostFrame hf;
  hf.camera = camera;
  hf.job.frame = frame;
  const std::vector<std::uint32_t> images = hold_cell(camera);
  const Selection selection = select(images, detail.counts(), hf);
  Binned binned = bin(selection, hf);
  count(selection, detail, binned, hf);
  const std::vector<WorkUnit> units = allocate(binned, hf);
  make_jobs(units, selection, binned, detail.loads() != nullptr, hf);
  return hf;
}

HostModel::Binned HostModel::bin(const Selection& sel, HostFrame& hf) const {
  Binned binned;
  binned.bins = bin_tiles(grid_, sel.boxes);
  hf.figures.binned = binned.bins.binned_tiles;
  hf.figures.overlap = binned.bins.overlap_factor();
  if (quadrants_) binned.quadrant_bins = bin_tiles(*quadrants_, sel.boxes);
  return binned;
}

std::vector<std::uint32_t> HostModel::hold_cell(const ibrw::Camera& camera) {
  // 1. The camera's cell's images; images of other cells are let go (memory follows the view).
  std::vector<std::uint32_t> images;
  for (std::size_t i : scene_.images_for(camera.center())) images.push_back(static_cast<std::uint32_t>(i));
  for (auto it = tiles_.begin(); it != tiles_.end();)
    if (std::find(images.begin(), images.end(), it->first) == images.end()) {
      save_records(it->second);
      it = tiles_.erase(it);
    } else {
      ++it;
    }

  // The cell's new images opened (header, content hash, records, header bounds) on sim.threads
  // threads, an image to a thread at a time. Images are taken in order and none after a failure,
  // so the first that fails (a missing or corrupt file) is the one reported, as on one thread.
  {
    std::vector<std::uint32_t> fresh;
    for (std::uint32_t i : images)
      if (tiles_.find(i) == tiles_.end()) fresh.push_back(i);
    std::vector<ImageTiles> opened(fresh.size());
    ibrw::for_each_item(threads_, fresh.size(), [&](std::size_t m) { opened[m] = open_image(fresh[m]); });
    for (std::size_t m = 0; m < fresh.size(); ++m) tiles_.emplace(fresh[m], std::move(opened[m]));
  }
  return images;
}

HostModel::Selection HostModel::select(const std::vector<std::uint32_t>& images, bool counts, HostFrame& hf) {
  // 2-3. Pre-transformation and selection: every primitive whose box meets the screen is a
  // candidate; the selector (host.mode) chooses among them. Pixels are read only for what warps
  // tiles: the counting warps and the image detail (`counts`), and oc's occluders.
  gather_candidates(images, counts || selector_->reads_pixels(), hf);
  const std::vector<Candidate>& candidates = candidates_;
  const std::vector<std::pair<std::uint32_t, std::uint8_t>>& origin = origin_;
  const ibrw::Camera& camera = hf.camera;
  Selection s;
  s.boxes.reserve(candidates.size());
  s.tile_of.reserve(candidates.size());
  s.selected = selector_->select(candidates, grid_.width(), grid_.height());
  hf.primitives.reserve(s.selected.size());
  for (std::size_t k : s.selected) {
    const Candidate& c = candidates[k];
    const std::uint32_t image = origin[k].first;
    const bool same_tile = !hf.primitives.empty() && hf.primitives.back().image == image &&
                           hf.primitives.back().tile.i0 == c.tile.i0 && hf.primitives.back().tile.j0 == c.tile.j0;
    s.distinct_tiles += !same_tile;
    s.tile_of.push_back(s.distinct_tiles - 1);
    hf.primitives.push_back(SelectedPrimitive{image, c.tile, origin[k].second, c.mask, c.samples, 0});
    s.boxes.push_back({double(c.box.x0), double(c.box.y0), double(c.box.x1), double(c.box.y1)});
  }
  HostFigures& fig = hf.figures;
  fig.selected_primitives = hf.primitives.size();
  fig.selected_tiles = s.distinct_tiles;
  fig.tiles_per_pixel = static_cast<double>(fig.selected_tiles) / (double(camera.width()) * camera.height());
  return s;
}

void HostModel::gather_candidates(const std::vector<std::uint32_t>& images, bool pixels, HostFrame& hf) {
  const ibrw::Camera& camera = hf.camera;
  const int W = grid_.width(), H = grid_.height();
  // (a) Which tiles can reach the view, by the header bounds: the image's, its tile group's, the tile's.
  std::vector<ImageTiles*> held;
  std::vector<std::vector<std::uint32_t>> reaching(images.size());  // tile indices, row by row
  std::vector<std::vector<std::uint32_t>> unprepared(images.size());
  for (std::size_t m = 0; m < images.size(); ++m) {
    ImageTiles& it = tiles_.at(images[m]);
    held.push_back(&it);
    const ibrw::WarpTransform& w =
        hf.transforms.emplace(images[m], ibrw::WarpTransform::between(it.reader->camera(), camera, kp_.supersampling))
            .first->second;
    const bool bounded = it.bounded;
    if (bounded && ibrw::frustum_box(it.image_bound, w, kp_, W, H).empty())
      continue;  // nothing of it can reach the view
    // Per group: -1 not tested yet, 0 its bound misses the view, 1 it meets it.
    std::vector<std::int8_t> group_meets(it.group_bound.size(), -1);
    for (int ty = 0; ty < it.tiles_y; ++ty)
      for (int tx = 0; tx < it.tiles_x; ++tx) {
        const std::size_t k = static_cast<std::size_t>(ty) * it.tiles_x + tx;
        if (bounded) {
          std::int8_t& g = group_meets[static_cast<std::size_t>(ty / kGroup) * it.groups_x + tx / kGroup];
          if (g < 0)
            g = !ibrw::frustum_box(it.group_bound[static_cast<std::size_t>(ty / kGroup) * it.groups_x + tx / kGroup], w,
                                   kp_, W, H)
                     .empty();
          if (!g) continue;
          // A prepared tile with one primitive: its own box below is as cheap as the bound's, and
          // empty whenever the bound's is.
          if (!(it.records.known(k) && it.records.count(k) == 1) &&
              ibrw::frustum_box(header_bound(it, tx, ty), w, kp_, W, H).empty())
            continue;  // nothing of it can reach the view: its pixels are not read
        }
        reaching[m].push_back(static_cast<std::uint32_t>(k));
        if (!it.records.known(k) || (pixels && !it.pixels_in[k]))
          unprepared[m].push_back(static_cast<std::uint32_t>(k));
      }
  }
  // (b) Their segments and frusta made where the records lack them, and their pixels read where
  // those or the detail need them, an image to a thread at a time (an image's reader, records and
  // pixels are its thread's alone); what a tile gets does not depend on the order.
  std::size_t to_prepare = 0;
  for (const auto& u : unprepared) to_prepare += u.size();
  // Images are taken in order and none after a failure, so the first image that fails (a corrupt
  // file) is the one reported, as when reading on one thread.
  ibrw::for_each_item(to_prepare >= 64 ? threads_ : 1, images.size(), [&](std::size_t m) {
    for (std::uint32_t k : unprepared[m])
      prepare(*held[m], static_cast<int>(k % held[m]->tiles_x), static_cast<int>(k / held[m]->tiles_x), pixels);
  });
  box_candidates(images, held, reaching, pixels, hf);
}

// (c) The candidates, image by image, tile by tile, in row order: each image's boxes on a thread
// (the selection's cost), joined in image order, so they do not depend on the threads.
void HostModel::box_candidates(const std::vector<std::uint32_t>& images, const std::vector<ImageTiles*>& held,
                               const std::vector<std::vector<std::uint32_t>>& reaching, bool pixels, HostFrame& hf) {
  const int W = grid_.width(), H = grid_.height();
  // Each image's primitives own a run of boxes_ (image m's from first[m]), so the threads, an image
  // each, write apart; the candidates are then assembled in image order, as on one thread.
  std::vector<std::size_t> first(images.size() + 1, 0);
  for (std::size_t m = 0; m < images.size(); ++m) {
    first[m + 1] = first[m];
    for (std::uint32_t k : reaching[m]) first[m + 1] += held[m]->records.count(k);
  }
  boxes_.resize(first.back());
  ibrw::for_each_item(first.back() >= 1024 ? threads_ : 1, images.size(), [&](std::size_t m) {
    const ImageTiles& it = *held[m];
    const ibrw::WarpTransform& w = hf.transforms.at(images[m]);
    std::size_t at = first[m];
    for (std::uint32_t k : reaching[m])
      for (const TileRecords::SegmentRecord* e = it.records.begin(k); e != it.records.end(k); ++e)
        boxes_[at++] = ibrw::frustum_box(e->frustum, w, kp_, W, H);
  });
  std::vector<Candidate>& candidates = candidates_;
  std::vector<std::pair<std::uint32_t, std::uint8_t>>& origin = origin_;  // image and segment of a candidate
  candidates.clear();
  origin.clear();
  for (std::size_t m = 0; m < images.size(); ++m) {
    ImageTiles& it = *held[m];
    const ibrw::WarpTransform& w = hf.transforms.at(images[m]);
    std::size_t at = first[m];
    for (std::uint32_t k : reaching[m])
      for (const TileRecords::SegmentRecord* e = it.records.begin(k); e != it.records.end(k); ++e) {
        const ibrw::WarpbufferBox& b = boxes_[at++];
        if (b.empty()) continue;
        const ibrw::TileCoord tile{static_cast<int>(k % it.tiles_x) * kp_.tile_size,
                                   static_cast<int>(k / it.tiles_x) * kp_.tile_size, kp_.tile_size};
        candidates.push_back(
            {pixels ? it.image.get() : nullptr, &w, tile, e->mask, e->samples, e->frustum, b, &it.one_surface[k]});
        origin.emplace_back(images[m], e->segment);
      }
    if (pixels && it.image) hf.images[images[m]] = it.image;
  }
}

int HostModel::quadrant_bin(int region, int q) const {
  // Quadrant q of region (c, r) is region (2c + q % 2, 2r + q / 2) of the half-size grid, when it exists.
  const int c = 2 * (region % grid_.columns()) + q % 2, r = 2 * (region / grid_.columns()) + q / 2;
  return c < quadrants_->columns() && r < quadrants_->rows() ? r * quadrants_->columns() + c : -1;
}

void HostModel::count(const Selection& sel, const PlanDetail& detail, Binned& binned, HostFrame& hf) {
  HostFigures& fig = hf.figures;
  const Bins& bins = binned.bins;
  BinRenderer* render = detail.renderer();
  // Counting. With a renderer, each bin entry's render warp counts it (every entry of a primitive
  // gives the same subsamples); otherwise the host's own counting warps do (count_warps).
  std::vector<std::vector<EntryCounts>> entries;
  std::vector<std::vector<std::uint32_t>> landed;
  if (render) {
    render->render_bins(hf, bins, entries);
    for (std::size_t r = 0; r < bins.tiles.size(); ++r)
      for (std::size_t k = 0; k < bins.tiles[r].size(); ++k)
        hf.primitives[bins.tiles[r][k]].subsamples = entries[r][k].subsamples;
  } else if (detail.counts()) {
    count_warps(sel, detail.loads(), binned, landed, hf);
  } else {
    for (SelectedPrimitive& p : hf.primitives)
      p.subsamples = static_cast<std::int64_t>(std::llround(predicted_n_ * p.samples));
  }
  for (const SelectedPrimitive& p : hf.primitives) {
    fig.samples += p.samples;
    fig.subsamples += p.subsamples;
  }

  // Error (paper 3.1): a bin entry whose primitive has no sample landing in that region.
  if (detail.counts()) {
    for (int r = 0; r < grid_.regions(); ++r)
      for (std::size_t k = 0; k < bins.tiles[static_cast<std::size_t>(r)].size(); ++k) {
        if (render) {
          fig.rendered_nowhere += !entries[static_cast<std::size_t>(r)][k].landed;
          continue;
        }
        const auto& in = landed[bins.tiles[static_cast<std::size_t>(r)][k]];
        fig.rendered_nowhere += !std::binary_search(in.begin(), in.end(), static_cast<std::uint32_t>(r));
      }
    fig.error_percent = fig.binned ? 100.0 * double(fig.rendered_nowhere) / double(fig.binned) : 0.0;
  }
}

void HostModel::count_warps(const Selection& sel, const contract::WarpbufferBanks* banks, Binned& binned,
                            std::vector<std::vector<std::uint32_t>>& landed, HostFrame& hf) {
  // Each primitive is warped once, count-only (no quad setup): its subsamples, and the regions its
  // own samples land in (for the error figure), from the same warp. Primitives are independent, so
  // they are shared out over the threads, each with its own rasterizer, and every result lands in
  // the primitive's own slot: the same figures for any thread count. With `banks` the warp is set
  // up for rasterizing too (warp, whose counts and landed regions are count's), and rasterized into
  // a BankCounter of the warpbuffer of each of the primitive's entries, in the whole regions' bins
  // and the quadrants' (split allocation cuts only a few regions, but which is known only after
  // allocation, and allocation needs the counts): each entry's loads in its own slot, so no tile is
  // warped twice.
  const Bins& bins = binned.bins;
  const std::vector<std::size_t>& selected = sel.selected;
  const std::vector<Candidate>& candidates = candidates_;
  PrimitiveEntries& bin_entries = binned.entries;
  std::optional<FrameLayouts> layouts;
  if (banks) {
    std::vector<const std::vector<std::uint32_t>*> all;
    for (const auto& b : bins.tiles) all.push_back(&b);
    for (const auto& b : binned.quadrant_bins.tiles) all.push_back(&b);
    bin_entries = PrimitiveEntries(all, selected.size());
    layouts.emplace(cfg_, hf.camera, kp_);
    hf.loads.processors = banks->processors();
    hf.loads.counts.resize(bin_entries.first.back() * static_cast<std::size_t>(banks->processors()));
    hf.loads.first.resize(5 * static_cast<std::size_t>(grid_.regions()));
  }
  // The warpbuffer of bin b's jobs.
  auto place_of = [&](std::uint32_t b) {
    const auto r = static_cast<int>(b) - grid_.regions();
    return r < 0 ? layouts->place(contract::RegionId(static_cast<int>(b)), -1)
                 : FrameLayouts::Place{layouts->quadrants, r % quadrants_->columns(), r / quadrants_->columns()};
  };
  landed.resize(selected.size());
  const ibrw::RegionLayout spec = FrameLayouts(cfg_, hf.camera, kp_).whole;
  constexpr std::size_t kChunk = 32;  // primitives a thread takes at a time
  std::atomic<std::size_t> next{0};
  auto work = [&](int) {
    ibrw::TileRasterizer raster(kp_);
    std::vector<std::optional<BankCounter>> counters(
        bin_entries.first.empty() ? 0 : bin_entries.first.size() - 1);  // per bin, at its first entry
    for (std::size_t b; (b = next.fetch_add(kChunk)) < selected.size();)
      for (std::size_t i = b; i < std::min(b + kChunk, selected.size()); ++i) {
        const Candidate& c = candidates[selected[i]];
        if (!banks) {
          hf.primitives[i].subsamples = raster.count(*c.ref, c.tile, *c.warp, c.mask, spec, landed[i]).subsamples;
          continue;
        }
        hf.primitives[i].subsamples = raster.warp(*c.ref, c.tile, *c.warp, c.mask, spec, landed[i]).subsamples;
        for (std::size_t e = bin_entries.start[i]; e < bin_entries.start[i + 1]; ++e) {
          std::optional<BankCounter>& counter = counters[bin_entries.at[e].bin];
          if (!counter) counter.emplace(bank_counter(*banks, place_of(bin_entries.at[e].bin)));
          count_banks(raster, *counter,
                      &hf.loads.counts[bin_entries.at[e].entry * static_cast<std::size_t>(banks->processors())]);
        }
      }
  };
  ibrw::run_threads(
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads_), selected.size() / (2 * kChunk) + 1)),
      work);
}

std::vector<WorkUnit> HostModel::allocate(const Binned& binned, HostFrame& hf) {
  const Bins &bins = binned.bins, &quadrant_bins = binned.quadrant_bins;
  // 5. Allocation from predicted region costs: the warp array's cycles for each tile in its bin.
  const contract::TileCycles cycles{std::uint64_t(cfg_.integer("warp_array.warp_cycles")),
                                    std::uint64_t(cfg_.integer("warp_array.output_cycles")),
                                    std::uint64_t(kp_.tile_size) * std::uint64_t(kp_.tile_size)};
  auto bin_cycles = [&](const std::vector<std::uint32_t>& bin) {
    std::uint64_t c = 0;
    for (std::uint32_t pi : bin) c += cycles.of(hf.primitives[pi].subsamples);
    return double(c);
  };
  AllocationInput in;
  in.nodes = nodes_;
  in.previous = previous_;
  for (int r = 0; r < grid_.regions(); ++r)
    in.region_cycles.push_back(bin_cycles(bins.tiles[static_cast<std::size_t>(r)]));
  if (quadrants_) {
    for (int r = 0; r < grid_.regions(); ++r) {
      std::array<double, 4> q{};
      for (int k = 0; k < 4; ++k)
        if (const int f = quadrant_bin(r, k); f >= 0)
          q[static_cast<std::size_t>(k)] = bin_cycles(quadrant_bins.tiles[static_cast<std::size_t>(f)]);
      in.quadrant_cycles.push_back(q);
    }
  }
  const std::vector<WorkUnit> units = allocator_->allocate_units(in);
  previous_.assign(static_cast<std::size_t>(grid_.regions()), contract::NodeId(0));
  for (const WorkUnit& u : units)
    if (u.quadrant <= 0) previous_[static_cast<std::size_t>(u.region.value)] = u.node;
  hf.figures.predicted_imbalance = predicted_imbalance(units, nodes_);

  return units;
}

void HostModel::make_jobs(const std::vector<WorkUnit>& units, const Selection& sel, const Binned& binned, bool loads,
                          HostFrame& hf) {
  const Bins &bins = binned.bins, &quadrant_bins = binned.quadrant_bins;
  // 6. The directory: each node's distinct tiles, in the order its regions first use them.
  hf.job.nodes.resize(static_cast<std::size_t>(nodes_));
  std::vector<std::vector<contract::TileId>> needs(static_cast<std::size_t>(nodes_));
  // Whether node n already needs tile t: bit n of the tile's `words` words.
  const std::size_t words = (static_cast<std::size_t>(nodes_) + 63) / 64;
  std::vector<std::uint64_t>& seen = seen_;
  seen.assign(sel.distinct_tiles * words, 0);
  hf.job.regions = 0;
  for (const WorkUnit& u : units) {
    const auto n = static_cast<std::size_t>(u.node.value);
    const int fine = u.quadrant < 0 ? -1 : quadrant_bin(u.region.value, u.quadrant);
    if (u.quadrant >= 0 && fine < 0) continue;  // a quadrant past the screen's edge
    contract::RegionJob rj{u.region, {}, u.quadrant};
    if (loads)
      hf.loads.first[5 * static_cast<std::size_t>(u.region.value) + static_cast<std::size_t>(u.quadrant + 1)] =
          binned.entries.first[u.quadrant < 0 ? static_cast<std::size_t>(u.region.value)
                                              : static_cast<std::size_t>(grid_.regions() + fine)];
    for (std::uint32_t pi : u.quadrant < 0 ? bins.tiles[static_cast<std::size_t>(u.region.value)]
                                           : quadrant_bins.tiles[static_cast<std::size_t>(fine)]) {
      const SelectedPrimitive& p = hf.primitives[pi];
      const contract::TileId id{p.image, std::uint16_t(p.tile.i0 / kp_.tile_size),
                                std::uint16_t(p.tile.j0 / kp_.tile_size), 0};
      // Segments travel and are cached as their whole tile: the engine waits for the tile.
      rj.tiles.push_back(
          contract::TileJob{id, pi, static_cast<std::uint32_t>(p.samples), static_cast<std::uint32_t>(p.subsamples)});
      std::uint64_t& bit = seen[sel.tile_of[pi] * words + n / 64];
      if (!((bit >> (n % 64)) & 1)) bit |= std::uint64_t{1} << (n % 64), needs[n].push_back(id);
    }
    hf.job.nodes[n].regions.push_back(std::move(rj));
    ++hf.job.regions;
  }
  const FrameTraffic traffic = directory_.resolve_frame(needs);
  hf.figures.host_tiles = traffic.host_tiles;
  hf.figures.peer_tiles = traffic.peer_tiles;
  hf.figures.cache_hits = traffic.cache_hits;

  // 7. The job's deliveries: what does not come from the node's own cache.
  for (int n = 0; n < nodes_; ++n)
    for (const contract::TileDelivery& d : traffic.by_node[static_cast<std::size_t>(n)])
      if (d.source != contract::TileSource::cache) hf.job.nodes[static_cast<std::size_t>(n)].deliveries.push_back(d);
}

}  // namespace we::host
