// Test helpers: checking what a rasterized tile writes against its box (filter reach included).
#pragma once

#include <algorithm>
#include <cstdint>

#include "model/ibrw/box.hpp"

namespace we::ibrw::test {

// Checks written locations against a box: a location L affects the locations [L - g, L + g] (the
// filter's reach) of the image, and all of those that lie on the image must be inside the box.
// Also keeps the bounds of what was affected, to measure how loose the box is.
struct BoxCheck {
  WarpbufferBox box;
  int guard = 0, width = 0, height = 0;  // image in locations
  std::int64_t checked = 0, violations = 0;
  std::int64_t tight_violations = 0;  // against the box shrunk by one location a side: the check bites
  int bx0 = 1 << 30, by0 = 1 << 30, bx1 = -(1 << 30), by1 = -(1 << 30);

  void location(int x, int y) {
    const int ax0 = std::max(0, x - guard), ax1 = std::min(width, x + guard + 1);
    const int ay0 = std::max(0, y - guard), ay1 = std::min(height, y + guard + 1);
    if (ax0 >= ax1 || ay0 >= ay1) return;  // affects nothing on the image
    ++checked;
    if (ax0 < box.x0 || ax1 > box.x1 || ay0 < box.y0 || ay1 > box.y1) ++violations;
    if (ax0 < box.x0 + 1 || ax1 > box.x1 - 1 || ay0 < box.y0 + 1 || ay1 > box.y1 - 1) ++tight_violations;
    bx0 = std::min(bx0, ax0);
    by0 = std::min(by0, ay0);
    bx1 = std::max(bx1, ax1);
    by1 = std::max(by1, ay1);
  }
  std::int64_t affected_area() const { return bx1 > bx0 ? std::int64_t(bx1 - bx0) * (by1 - by0) : 0; }
};

// The extent part of the rasterizer's sink interface, in global warpbuffer locations.
struct SinkExtent {
  int ox = 0, oy = 0, w = 0, h = 0;
  int x0() const { return ox; }
  int y0() const { return oy; }
  int width() const { return w; }
  int height() const { return h; }
};

// A rasterizer sink covering the image plus a margin. `every` visits each subsample; otherwise
// only both ends of each span, which bound it exactly: positions step by integer adds, so the last
// one is p + (n - 1) d (the cheap per-tile check).
struct CheckSink : SinkExtent {
  CheckSink(BoxCheck* c, int x, int y, int width, int height, bool all)
      : SinkExtent{x, y, width, height}, check(c), every(all) {}
  BoxCheck* check;
  bool every;
  template <bool, class Ch>
  void span(Ch p, const Ch& d, int n) {
    if (every) {
      for (int k = 0; k < n; ++k, p += d) check->location((p.x >> 16) + ox, (p.y >> 16) + oy);
      return;
    }
    check->location((p.x >> 16) + ox, (p.y >> 16) + oy);
    check->location(((p.x + (n - 1) * d.x) >> 16) + ox, ((p.y + (n - 1) * d.y) >> 16) + oy);
  }
};

}  // namespace we::ibrw::test
