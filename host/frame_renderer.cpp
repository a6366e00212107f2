// Rendering a frame's regions with the kernels on worker threads: whole before allocation, the
// split regions' quadrants after it.
#include "host/frame_renderer.hpp"

#include <algorithm>

#include "model/ibrw/threads.hpp"

namespace we::host {

FrameLayouts::FrameLayouts(const config::Config& cfg, const ibrw::Camera& camera, const ibrw::KernelParams& kp) {
  const int w = static_cast<int>(cfg.integer("region.width")), h = static_cast<int>(cfg.integer("region.height"));
  whole = ibrw::RegionLayout::of(camera.width(), camera.height(), kp, w, h);
  quadrants = ibrw::RegionLayout::of(camera.width(), camera.height(), kp, w / 2, h / 2);
}

FrameLayouts::Place FrameLayouts::place(contract::RegionId region, int quadrant) const {
  const int rx = region.value % whole.columns(), ry = region.value / whole.columns(), q = quadrant;
  if (q < 0) return {whole, rx, ry};
  return {quadrants, 2 * rx + q % 2, 2 * ry + q / 2};
}

FrameRenderer::FrameRenderer(const config::Config& cfg, int threads, TileObserver* observer)
    : cfg_(cfg), kp_(kernel_params(cfg)), threads_(std::max(1, threads)), observer_(observer) {}

FrameRenderer::~FrameRenderer() {
  stop_ = true;
  for (auto& w : workers_) w.join();
}

void FrameRenderer::set_frame(const HostFrame& frame) {
  const bool first = !frame_;
  frame_ = &frame;  // start() may see the frame render_bins saw moved (HostModel::plan returns it)
  if (!first) return;
  layouts_ = FrameLayouts(cfg_, frame.camera, kp_);
  const ibrw::RegionLayout& w = layouts_.whole;
  grid_.emplace(w.width_locations(), w.height_locations(), w.region_width * w.supersampling,
                w.region_height * w.supersampling);
  image_ = ibrw::Image(frame.camera.width(), frame.camera.height());
  holes_.assign(static_cast<std::size_t>(frame.camera.width()) * frame.camera.height(), 0);
}

void FrameRenderer::begin_pass() {
  piece_holes_.resize(pieces_.size(), 0);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_.resize(pieces_.size(), 0);
  }
  if (observer_) {
    std::vector<std::size_t> tiles;
    for (const Piece& p : pieces_) tiles.push_back(p.primitives.size());
    observer_->pieces(tiles);
  }
}

void FrameRenderer::render_bins(const HostFrame& frame, const Bins& bins, std::vector<std::vector<EntryCounts>>& out) {
  set_frame(frame);
  out.assign(bins.tiles.size(), {});
  for (std::size_t r = 0; r < bins.tiles.size(); ++r) {
    out[r].resize(bins.tiles[r].size());
    pieces_.push_back({contract::RegionId(static_cast<int>(r)), -1, bins.tiles[r]});
  }
  whole_ = pieces_.size();
  counts_ = &out;
  begin_pass();
  ibrw::run_threads(static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads_), pieces_.size())),
                    [this](int) { work(); });
  counts_ = nullptr;
  if (failure_) std::rethrow_exception(failure_);
}

void FrameRenderer::start(const HostFrame& frame) {
  set_frame(frame);
  std::size_t most = 0;
  for (const contract::NodeJob& n : frame.job.nodes) most = std::max(most, n.regions.size());
  const std::size_t first = pieces_.size();
  for (std::size_t i = 0; i < most; ++i)
    for (const contract::NodeJob& n : frame.job.nodes)
      if (i < n.regions.size()) {
        const contract::RegionJob& job = n.regions[i];
        if (job.quadrant < 0 && whole_ > 0) {
          index_.emplace(&job, static_cast<std::size_t>(job.region.value));  // rendered by the first pass
          continue;
        }
        index_.emplace(&job, pieces_.size());
        Piece p{job.region, job.quadrant, {}};
        for (const contract::TileJob& t : job.tiles) p.primitives.push_back(t.primitive);
        pieces_.push_back(std::move(p));
      }
  next_ = first;
  begin_pass();
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads_), pieces_.size() - first));
  for (int t = 0; t < n; ++t) workers_.emplace_back([this] { work(); });
}

void FrameRenderer::work() {
  ibrw::TileRasterizer raster(kp_);
  ibrw::Warpbuffer wb;
  ibrw::RegionReconstructor recon(kp_);
  while (!stop_) {
    const std::size_t j = next_++;
    if (j >= pieces_.size()) return;
    try {
      render(j, raster, wb, recon);
    } catch (...) {
      stop_ = true;
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!failed_) failure_ = std::current_exception();
      failed_ = true;
      rendered_.notify_all();
      return;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    done_[j] = 1;
    rendered_.notify_all();
  }
}

void FrameRenderer::render(std::size_t piece, ibrw::TileRasterizer& raster, ibrw::Warpbuffer& wb,
                           ibrw::RegionReconstructor& recon) {
  const Piece& pc = pieces_[piece];
  const FrameLayouts::Place at = layouts_.place(pc.region, pc.quadrant);
  // The first pass counts each entry from its own warp: the primitive's subsamples, and whether a
  // sample of its own lands in this region.
  std::vector<EntryCounts>* counts = counts_ && piece < whole_ ? &(*counts_)[piece] : nullptr;
  // The region's own locations, clipped to the screen (where landed_regions counts a sample).
  const RegionRect own = grid_->rect(pc.region);
  at.layout.prepare(wb, at.rx, at.ry);
  for (std::size_t k = 0; k < pc.primitives.size(); ++k) {
    const SelectedPrimitive& p = frame_->primitives[pc.primitives[k]];
    const ibrw::DepthImage& ref = *frame_->images.at(p.image);
    const ibrw::TileWarpCounts c = raster.warp(ref, p.tile, frame_->transforms.at(p.image), p.mask);
    if (counts) (*counts)[k] = {c.subsamples, raster.lands_in(ref, p.tile, p.mask, own.x0, own.y0, own.x1, own.y1)};
    raster.rasterize(wb);
    if (observer_) observer_->tile(piece, k, raster, at);
  }
  piece_holes_[piece] = recon.reconstruct(wb, at.layout, at.rx, at.ry, image_, &holes_).hole_pixels;
}

void FrameRenderer::wait(std::size_t piece) const {
  std::unique_lock<std::mutex> lock(mutex_);
  rendered_.wait(lock, [&] { return done_[piece] != 0 || failed_; });
}

void FrameRenderer::finish() {
  for (auto& w : workers_) w.join();
  workers_.clear();
  if (failure_) std::rethrow_exception(failure_);
  // The frame's jobs' holes: a cut region's quadrants', not its whole render's.
  hole_pixels_ = 0;
  for (const auto& [job, piece] : index_) hole_pixels_ += piece_holes_[piece];
}

}  // namespace we::host
