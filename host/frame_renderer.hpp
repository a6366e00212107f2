// The image detail's functional work: a frame's regions rendered with the kernels, tile by tile in
// their bins' order, into the frame's image. It runs in two passes:
// - before allocation (render_bins, called by HostModel::plan): every region rendered whole, on the
//   calling thread's workers; each bin entry's warp gives its primitive's subsample count and
//   whether the primitive's own samples land in the region (the error figure), so the host needs no
//   counting warp of its own and allocates from what the render counted;
// - after allocation (start): the region jobs that pass did not render, the quadrants of the
//   regions split allocation cut (all of the frame's jobs when render_bins was not called), on
//   worker threads of their own, off the engine's SystemC thread, while the engine simulates.
// A region's whole render does not depend on the node it goes to; a quadrant's pixels do depend on
// the cut (hole filling stays inside the piece, reconstruct.hpp), so a cut region's quadrants are
// rendered over its whole render. Each worker has its own rasterizer, warpbuffer and
// reconstructor; a piece writes only its own pixels, holes and results, so the image and the counts
// are the same for any number of workers and whichever takes which piece, and the image is the
// golden renderer's.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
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
  // The layout and region coordinates region `region` (quadrant -1: whole) renders into.
  Place place(contract::RegionId region, int quadrant) const;
  Place place(const contract::RegionJob& job) const { return place(job.region, job.quadrant); }

  ibrw::RegionLayout whole, quadrants;
};

// Sees each tile right after a worker has rasterized it into a piece's warpbuffer, with the tile's
// warp still set up in `raster` (the k-th tile of piece `piece`, FrameRenderer's numbering, in the
// warpbuffer `at`). pieces() comes first, before each pass, with every piece's tile count so far
// (the list only grows). tile() is called on the workers: a piece's tiles on one worker, in order;
// different pieces at the same time, so an observer writes only what belongs to its piece.
class TileObserver {
 public:
  virtual ~TileObserver() = default;
  virtual void pieces(const std::vector<std::size_t>& tiles) = 0;
  virtual void tile(std::size_t piece, std::size_t k, const ibrw::TileRasterizer& raster,
                    const FrameLayouts::Place& at) = 0;
};

class FrameRenderer final : public BinRenderer {
 public:
  // Renders on up to `threads` workers; `observer` (may be null) sees every tile they rasterize.
  FrameRenderer(const config::Config& cfg, int threads, TileObserver* observer = nullptr);
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;
  ~FrameRenderer() override;  // stops the workers after their current piece and joins them

  // The first pass: region r of `frame` rendered whole (piece r) from bins.tiles[r], and
  // out[r][k] the counts of its k-th entry. Returns when every region is rendered; rethrows the
  // first error a worker met.
  void render_bins(const HostFrame& frame, const Bins& bins, std::vector<std::vector<EntryCounts>>& out) override;

  // The second pass: starts the workers on the region jobs of `frame` (the frame render_bins saw,
  // if it was called, perhaps moved since; it must outlive the renderer) that the first pass did not render, every
  // node's first job, then every node's second, ..., so each node's next region is among the first
  // done. Returns at once.
  void start(const HostFrame& frame);
  // The piece one of the frame's region jobs is rendered as (after start).
  std::size_t index(const contract::RegionJob& job) const { return index_.at(&job); }
  // Blocks until piece `piece` is rendered (or a worker failed: finish() says how).
  void wait(std::size_t piece) const;
  // Joins the workers; rethrows the first error a worker met. The image is complete after it.
  void finish();

  const ibrw::Image& image() const { return image_; }
  const std::vector<std::uint8_t>& holes() const { return holes_; }
  std::int64_t hole_pixels() const { return hole_pixels_; }

 private:
  struct Piece {
    contract::RegionId region;
    int quadrant;                           // -1: the whole region
    std::vector<std::uint32_t> primitives;  // in bin order
  };
  void set_frame(const HostFrame& frame);
  // Pieces [next_, pieces_.size()) to the observer and the flags; the pass begins.
  void begin_pass();
  void work();
  void render(std::size_t piece, ibrw::TileRasterizer& raster, ibrw::Warpbuffer& wb, ibrw::RegionReconstructor& recon);

  const config::Config& cfg_;
  ibrw::KernelParams kp_;
  int threads_;
  TileObserver* observer_;
  const HostFrame* frame_ = nullptr;
  FrameLayouts layouts_;
  std::optional<RegionGrid> grid_;  // the whole regions, in locations (where a sample lands)
  std::vector<Piece> pieces_;       // the first pass's regions (piece r: region r), then the second's jobs
  std::size_t whole_ = 0;           // pieces the first pass rendered
  std::vector<std::vector<EntryCounts>>* counts_ = nullptr;  // the first pass's results, during it
  std::unordered_map<const contract::RegionJob*, std::size_t> index_;
  ibrw::Image image_;
  std::vector<std::uint8_t> holes_;
  std::vector<std::int64_t> piece_holes_;  // each piece's hole pixels; the frame's jobs' summed when all are in
  std::int64_t hole_pixels_ = 0;

  std::vector<std::thread> workers_;
  std::atomic<std::size_t> next_{0};  // the next piece a worker takes
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  mutable std::condition_variable rendered_;
  std::vector<char> done_;  // under mutex_
  bool failed_ = false;     // under mutex_
  std::exception_ptr failure_;
};

}  // namespace we::host
