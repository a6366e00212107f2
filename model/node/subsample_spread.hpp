// Where a region's subsamples land among the region accumulator's sample processors (paper 2.4):
// the warpbuffer's locations are interleaved over the processors, and a tile's subsamples load
// each processor by how many of them fall on its locations. Plain C++: no SystemC.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "host/frame_renderer.hpp"
#include "host/host_model.hpp"
#include "host/stream.hpp"
#include "model/config/config.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/warp.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::model {

// The interleaving of warpbuffer locations over P sample processors: an a x b block repeated over
// the warpbuffer (a x b = P, b the largest divisor of P not above its square root), so with four
// processors and 2x2 supersampling a pixel's four locations sit on four different processors.
class WarpbufferBanks {
 public:
  explicit WarpbufferBanks(int processors);
  int processors() const { return a_ * b_; }
  int block_width() const { return a_; }  // the a of the a x b block
  // The processor of global warpbuffer location (x, y).
  int of(int x, int y) const { return mod(x, a_) + a_ * mod(y, b_); }

 private:
  static int mod(int v, int m) { return ((v % m) + m) % m; }
  int a_ = 1, b_ = 1;
};

// A tile's subsamples per sample processor, indexed by processor.
using BankLoad = std::vector<std::uint64_t>;

// A rasterizer sink (see TileRasterizer::rasterize) that counts, per processor, the subsamples
// reaching one region's warpbuffer instead of storing them. A location's processor is looked up
// by column and by row (WarpbufferBanks::of split in two), not divided out a subsample.
class BankCounter {
 public:
  BankCounter(const WarpbufferBanks& banks, int x0, int y0, int width, int height)
      : banks_(banks), x0_(x0), y0_(y0), width_(width), height_(height),
        column_(static_cast<std::size_t>(width)), row_(static_cast<std::size_t>(height)) {
    // of(x, y) = of(x, 0) + of(0, y): the column part steps by 1 and wraps at a, the row part by a
    // and wraps at a x b.
    const int a = banks.block_width(), p = banks.processors();
    for (int x = 0, c = banks.of(x0, 0); x < width; ++x, c = c + 1 == a ? 0 : c + 1) column_[static_cast<std::size_t>(x)] = c;
    for (int y = 0, r = banks.of(0, y0); y < height; ++y, r = r + a == p ? 0 : r + a) row_[static_cast<std::size_t>(y)] = r;
  }
  int x0() const { return x0_; }
  int y0() const { return y0_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Zeroes the counts for the next tile.
  void clear(BankLoad& load) const { load.assign(static_cast<std::size_t>(banks_.processors()), 0); }
  void count_into(BankLoad* load) { load_ = load; }

  template <bool checked, class Channels>
  void span(Channels p, const Channels& d, int n) {
    for (int k = 0; k < n; ++k, p += d) {
      const int lx = p.x >> 16, ly = p.y >> 16;  // as Warpbuffer::span places a subsample
      if constexpr (checked)
        if (unsigned(lx) >= unsigned(width_) || unsigned(ly) >= unsigned(height_)) continue;
      ++(*load_)[static_cast<std::size_t>(column_[static_cast<std::size_t>(lx)] + row_[static_cast<std::size_t>(ly)])];
    }
  }

 private:
  const WarpbufferBanks& banks_;
  int x0_, y0_, width_, height_;
  std::vector<int> column_, row_;  // of(x0 + x, 0) and of(0, y0 + y)
  BankLoad* load_ = nullptr;
};

// The counter of the warpbuffer of the job at `at` (its guard band included, as
// RegionLayout::prepare lays it out): made once a region job, its look-up tables serve every tile.
BankCounter bank_counter(const WarpbufferBanks& banks, const host::FrameLayouts::Place& at);
// Counts into `load` (cleared first) the subsamples of the tile last warped by `raster` that reach
// `counter`'s warpbuffer.
void count_banks(const ibrw::TileRasterizer& raster, BankCounter& counter, BankLoad& load);

// Where each tile of a region puts its subsamples: known where the detail warps tiles (image,
// counts). Without one the engine assumes them spread evenly over the processors.
class SubsampleSpread {
 public:
  virtual ~SubsampleSpread() = default;
  // out[k][p]: the subsamples of the region's k-th tile (bin order) that reach processor p.
  virtual void spread(const host::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) = 0;
};

// The real spread of the host's current frame: each tile is warped again with the kernels and
// rasterized into a counter the size of the region's warpbuffer (its guard band included).
class HostFrameSpread final : public SubsampleSpread {
 public:
  explicit HostFrameSpread(const config::Config& cfg);
  // The frame whose regions spread() is asked about next; it must live while they are.
  void set_frame(const host::HostFrame& frame);
  void spread(const host::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) override;

 private:
  const config::Config& cfg_;
  ibrw::KernelParams kp_;
  ibrw::TileRasterizer raster_;
  const host::HostFrame* frame_ = nullptr;
  host::FrameLayouts layouts_;
};

// The sample-processor loads of a frame a FrameRenderer renders (the image detail), counted in the
// workers' pass from the warp that rasterizes each tile into its piece, so no tile is warped twice.
// One a frame: a frame's first pass (HostModel::plan) may run while the engine simulates the one
// before. The loads are HostFrameSpread's.
class RenderedLoads final : public host::TileObserver {
 public:
  explicit RenderedLoads(const config::Config& cfg);
  void pieces(const std::vector<std::size_t>& tiles) override;
  void tile(std::size_t piece, std::size_t k, const ibrw::TileRasterizer& raster, const host::FrameLayouts::Place& at) override;
  int processors() const { return banks_.processors(); }
  // Piece `piece`'s loads, tile by tile (once it is rendered).
  const std::vector<BankLoad>& of(std::size_t piece) const { return loads_[piece]; }

 private:
  WarpbufferBanks banks_;
  std::vector<std::vector<BankLoad>> loads_;          // per piece, per tile
  std::vector<std::optional<BankCounter>> counters_;  // per piece, made at its first tile
};

// The real spread of the frame the engine simulates at the image detail: its renderer's loads.
// spread() waits until the region's job is rendered.
class RenderedSpread final : public SubsampleSpread {
 public:
  // The frame whose regions spread() is asked about next (after renderer.start); both must live
  // while they are.
  void set_frame(const host::FrameRenderer& renderer, const RenderedLoads& loads);
  void spread(const host::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) override;

 private:
  const host::FrameRenderer* renderer_ = nullptr;
  const RenderedLoads* loads_ = nullptr;
};

}  // namespace we::model
