// The measured subsample spreads the engine's region accumulator asks for (model/engine/node/
// subsample_spread.hpp): where each tile's subsamples land among the sample processors, counted
// with the kernels from the host's frame. They read the host's frames and renderer, so they live
// here, where host and engine are wired together, not in the engine.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "host/frame_renderer.hpp"
#include "host/host_model.hpp"
#include "model/config/config.hpp"
#include "model/engine/node/subsample_spread.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/warp.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::harness {

using model::BankLoad;
using model::SubsampleSpread;
using model::WarpbufferBanks;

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

// The real spread of the host's current frame: each tile is warped again with the kernels and
// rasterized into a counter the size of the region's warpbuffer (its guard band included).
class HostFrameSpread final : public SubsampleSpread {
 public:
  explicit HostFrameSpread(const config::Config& cfg);
  // The frame whose regions spread() is asked about next; it must live while they are.
  void set_frame(const host::HostFrame& frame);
  void spread(const contract::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) override;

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
  void spread(const contract::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) override;

 private:
  const host::FrameRenderer* renderer_ = nullptr;
  const RenderedLoads* loads_ = nullptr;
};

}  // namespace we::harness
