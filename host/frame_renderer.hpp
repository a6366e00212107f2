// The image detail's functional work: every region job of a frame rendered with the kernels, tile
// by tile in its bin's order, into the frame's image. The jobs run on worker threads of their own,
// off the engine's SystemC thread, so the timing simulation goes on while they render. Each worker
// has its own rasterizer, warpbuffer and reconstructor; a job writes only its own pixels and holes
// (reconstruction stays inside the piece, reconstruct.hpp), so the image is the same for any number
// of workers and whichever takes which job, and it is the golden renderer's.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include "host/host_model.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/reconstruct.hpp"
#include "model/ibrw/warp.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::host {

// The warpbuffer layouts of a frame's region jobs: whole regions, and the half-size regions whose
// quarters a split region's quadrant jobs are (host.allocation split).
struct FrameLayouts {
  FrameLayouts() = default;
  FrameLayouts(const config::Config& cfg, const ibrw::Camera& camera, const ibrw::KernelParams& kp);
  struct Place {
    const ibrw::RegionLayout& layout;
    int rx, ry;
  };
  // The layout and region coordinates a job renders into.
  Place place(const RegionJob& job) const;

  ibrw::RegionLayout whole, quadrants;
};

// Sees each tile right after a worker has rasterized it into a region job's warpbuffer, with the
// tile's warp still set up in `raster` (the k-th tile of job `job`, FrameRenderer::jobs order, in
// the warpbuffer `at`). Called on the workers: a job's tiles on one worker, in order; different
// jobs at the same time, so an observer writes only what belongs to its job.
class TileObserver {
 public:
  virtual ~TileObserver() = default;
  virtual void tile(std::size_t job, std::size_t k, const ibrw::TileRasterizer& raster, const FrameLayouts::Place& at) = 0;
};

class FrameRenderer {
 public:
  // Renders `frame` (which must outlive the renderer) on up to `threads` workers, once started.
  FrameRenderer(const config::Config& cfg, const HostFrame& frame, int threads);
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;
  ~FrameRenderer();  // stops the workers after their current job and joins them

  // The frame's region jobs in the order the workers take them: every node's first region, then
  // every node's second, ..., so each node's next region is among the first done.
  const std::vector<const RegionJob*>& jobs() const { return jobs_; }
  // The index in jobs() of one of the frame's region jobs.
  std::size_t index(const RegionJob& job) const { return index_.at(&job); }

  // Starts the workers; `observer` (may be null) sees every tile they rasterize.
  void start(TileObserver* observer = nullptr);
  // Blocks until job `job` is rendered (or a worker failed: finish() says how).
  void wait(std::size_t job) const;
  // Joins the workers; rethrows the first error a worker met. The image is complete after it.
  void finish();

  const ibrw::Image& image() const { return image_; }
  const std::vector<std::uint8_t>& holes() const { return holes_; }
  std::int64_t hole_pixels() const { return hole_pixels_; }

 private:
  void work();
  void render(std::size_t job, ibrw::TileRasterizer& raster, ibrw::Warpbuffer& wb, ibrw::RegionReconstructor& recon);

  const HostFrame& frame_;
  ibrw::KernelParams kp_;
  FrameLayouts layouts_;
  int threads_;
  std::vector<const RegionJob*> jobs_;
  std::unordered_map<const RegionJob*, std::size_t> index_;
  TileObserver* observer_ = nullptr;
  ibrw::Image image_;
  std::vector<std::uint8_t> holes_;
  std::vector<std::int64_t> job_holes_;  // each job's hole pixels, summed when all are in
  std::int64_t hole_pixels_ = 0;

  std::vector<std::thread> workers_;
  std::atomic<std::size_t> next_{0};  // the next job a worker takes
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  mutable std::condition_variable rendered_;
  std::vector<char> done_;  // under mutex_
  bool failed_ = false;     // under mutex_
  std::exception_ptr failure_;
};

}  // namespace we::host
