// Rendering a frame's region jobs with the kernels on worker threads.
#include "host/frame_renderer.hpp"

#include <algorithm>

namespace we::host {

FrameLayouts::FrameLayouts(const config::Config& cfg, const ibrw::Camera& camera, const ibrw::KernelParams& kp) {
  const int w = static_cast<int>(cfg.integer("region.width")), h = static_cast<int>(cfg.integer("region.height"));
  whole = ibrw::RegionLayout::of(camera.width(), camera.height(), kp, w, h);
  quadrants = ibrw::RegionLayout::of(camera.width(), camera.height(), kp, w / 2, h / 2);
}

FrameLayouts::Place FrameLayouts::place(const RegionJob& job) const {
  const int rx = job.region.value % whole.columns(), ry = job.region.value / whole.columns(), q = job.quadrant;
  if (q < 0) return {whole, rx, ry};
  return {quadrants, 2 * rx + q % 2, 2 * ry + q / 2};
}

FrameRenderer::FrameRenderer(const config::Config& cfg, const HostFrame& frame, int threads)
    : frame_(frame), kp_(kernel_params(cfg)), layouts_(cfg, frame.camera, kp_), threads_(std::max(1, threads)),
      image_(frame.camera.width(), frame.camera.height()),
      holes_(static_cast<std::size_t>(frame.camera.width()) * frame.camera.height(), 0) {
  std::size_t most = 0;
  for (const NodeJob& n : frame.job.nodes) most = std::max(most, n.regions.size());
  for (std::size_t i = 0; i < most; ++i)
    for (const NodeJob& n : frame.job.nodes)
      if (i < n.regions.size()) {
        index_.emplace(&n.regions[i], jobs_.size());
        jobs_.push_back(&n.regions[i]);
      }
  job_holes_.assign(jobs_.size(), 0);
  done_.assign(jobs_.size(), 0);
}

FrameRenderer::~FrameRenderer() {
  stop_ = true;
  for (auto& w : workers_) w.join();
}

void FrameRenderer::start(TileObserver* observer) {
  observer_ = observer;
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads_), jobs_.size()));
  for (int t = 0; t < n; ++t) workers_.emplace_back([this] { work(); });
}

void FrameRenderer::work() {
  ibrw::TileRasterizer raster(kp_);
  ibrw::Warpbuffer wb;
  ibrw::RegionReconstructor recon(kp_);
  while (!stop_) {
    const std::size_t j = next_++;
    if (j >= jobs_.size()) return;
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

void FrameRenderer::render(std::size_t job, ibrw::TileRasterizer& raster, ibrw::Warpbuffer& wb,
                           ibrw::RegionReconstructor& recon) {
  const RegionJob& region = *jobs_[job];
  const FrameLayouts::Place at = layouts_.place(region);
  at.layout.prepare(wb, at.rx, at.ry);
  for (std::size_t k = 0; k < region.tiles.size(); ++k) {
    const Primitive& p = frame_.primitives[region.tiles[k].primitive];
    raster.warp(*frame_.images.at(p.image), p.tile, frame_.transforms.at(p.image), p.mask);
    raster.rasterize(wb);
    if (observer_) observer_->tile(job, k, raster, at);
  }
  job_holes_[job] = recon.reconstruct(wb, at.layout, at.rx, at.ry, image_, &holes_).hole_pixels;
}

void FrameRenderer::wait(std::size_t job) const {
  std::unique_lock<std::mutex> lock(mutex_);
  rendered_.wait(lock, [&] { return done_[job] != 0 || failed_; });
}

void FrameRenderer::finish() {
  for (auto& w : workers_) w.join();
  workers_.clear();
  if (failure_) std::rethrow_exception(failure_);
  hole_pixels_ = 0;
  for (const std::int64_t h : job_holes_) hole_pixels_ += h;
}

}  // namespace we::host
