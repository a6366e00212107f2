// The screen cut into regions, in warpbuffer locations (pixels x supersampling), and binning of
// conservative tile boxes into the regions they overlap (paper 2.3, 2.4).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "model/config/config.hpp"
#include "model/contract/ids.hpp"

namespace we::host {

// An axis-aligned box in warpbuffer coordinates: [x0, x1) x [y0, y1), continuous.
struct ScreenBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return !(x1 > x0 && y1 > y0); }
};

// A region's rectangle in warpbuffer locations, half-open.
struct RegionRect {
  int x0, y0, x1, y1;
};

class RegionGrid {
 public:
  // width x height warpbuffer locations cut into region_w x region_h regions (the last row and
  // column may be partial).
  RegionGrid(int width, int height, int region_w, int region_h);
  // From a config: output.resolution x warpbuffer.supersampling, region.width x region.height pixels.
  static RegionGrid from_config(const config::Config& cfg);

  int width() const { return width_; }
  int height() const { return height_; }
  int columns() const { return cols_; }
  int rows() const { return rows_; }
  int regions() const { return cols_ * rows_; }
  int region_width() const { return region_w_; }
  int region_height() const { return region_h_; }
  RegionRect rect(contract::RegionId r) const;

  // Calls f(RegionId) for every region the box overlaps, after clipping it to the screen.
  template <typename F>
  void for_each_overlapped(const ScreenBox& b, F&& f) const;

 private:
  int width_, height_, region_w_, region_h_, cols_, rows_;
};

// One bin a region: the indices (into the caller's tile list) of the tiles whose boxes meet it.
struct Bins {
  std::vector<std::vector<std::uint32_t>> tiles;  // tiles[region]
  std::size_t binned_tiles = 0;                   // tiles in all bins, counting duplicates
  std::size_t distinct_tiles = 0;                 // tiles in at least one bin

  // Overlap factor (paper 3.1): tiles in all bins / distinct tiles; 1 when nothing is binned.
  double overlap_factor() const;
};

Bins bin_tiles(const RegionGrid& grid, const std::vector<ScreenBox>& boxes);

template <typename F>
void RegionGrid::for_each_overlapped(const ScreenBox& b, F&& f) const {
  if (b.empty() || b.x1 <= 0 || b.y1 <= 0 || b.x0 >= width_ || b.y0 >= height_) return;
  const int c0 = b.x0 <= 0 ? 0 : static_cast<int>(b.x0) / region_w_;
  const int r0 = b.y0 <= 0 ? 0 : static_cast<int>(b.y0) / region_h_;
  // x1 is exclusive: a box ending exactly on a region edge does not reach the next region.
  const int c1 = std::min(cols_ - 1, static_cast<int>(std::ceil(std::min<double>(b.x1, width_)) - 1) / region_w_);
  const int r1 = std::min(rows_ - 1, static_cast<int>(std::ceil(std::min<double>(b.y1, height_)) - 1) / region_h_);
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) f(contract::RegionId(r * cols_ + c));
}

}  // namespace we::host
