// Warpbuffer storage and the region layout.
#include "model/ibrw/warpbuffer.hpp"

#include <algorithm>

namespace we::ibrw {

void Warpbuffer::reset(int x0, int y0, int width, int height) {
  x0_ = x0;
  y0_ = y0;
  width_ = width;
  height_ = height;
  const std::size_t n = std::size_t(width) * std::size_t(height);
  inv_z_.assign(n, kEmpty);  // assign keeps capacity: no allocation after the first region
  payload_.assign(n, 0u);
  arrivals_ = 0;
}

WarpbufferBox RegionLayout::core(int rx, int ry) const {
  WarpbufferBox b;
  b.x0 = rx * region_width * supersampling;
  b.y0 = ry * region_height * supersampling;
  b.x1 = std::min((rx + 1) * region_width, image_width) * supersampling;
  b.y1 = std::min((ry + 1) * region_height, image_height) * supersampling;
  return b;
}

void RegionLayout::prepare(Warpbuffer& wb, int rx, int ry) const {
  const WarpbufferBox c = core(rx, ry);
  wb.reset(c.x0 - guard, c.y0 - guard, c.x1 - c.x0 + 2 * guard, c.y1 - c.y0 + 2 * guard);
}

}  // namespace we::ibrw
