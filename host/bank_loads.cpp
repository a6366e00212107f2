// Counting a warped tile's subsamples per sample processor.
#include "host/bank_loads.hpp"

#include <algorithm>

namespace we::host {

BankCounter::BankCounter(const contract::WarpbufferBanks& banks, int x0, int y0, int width, int height)
    : x0_(x0),
      y0_(y0),
      width_(width),
      height_(height),
      processors_(banks.processors()),
      column_(static_cast<std::size_t>(width)),
      row_(static_cast<std::size_t>(height)) {
  // of(x, y) = of(x, 0) + of(0, y): the column part steps by 1 and wraps at a, the row part by a
  // and wraps at a x b.
  const int a = banks.block_width(), p = banks.processors();
  for (int x = 0, c = banks.of(x0, 0); x < width; ++x, c = c + 1 == a ? 0 : c + 1)
    column_[static_cast<std::size_t>(x)] = c;
  for (int y = 0, r = banks.of(0, y0); y < height; ++y, r = r + a == p ? 0 : r + a)
    row_[static_cast<std::size_t>(y)] = r;
}

BankCounter bank_counter(const contract::WarpbufferBanks& banks, const FrameLayouts::Place& at) {
  const ibrw::WarpbufferBox core = at.layout.core(at.rx, at.ry);
  const int g = at.layout.guard;
  return BankCounter(banks, core.x0 - g, core.y0 - g, core.x1 - core.x0 + 2 * g, core.y1 - core.y0 + 2 * g);
}

void count_banks(const ibrw::TileRasterizer& raster, BankCounter& counter, std::uint64_t* load) {
  std::fill(load, load + counter.processors(), std::uint64_t{0});
  counter.count_into(load);
  raster.rasterize(counter);
}

}  // namespace we::host
