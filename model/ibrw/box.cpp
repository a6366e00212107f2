// Tile box: clip the (u, v, d) frustum box at the hither plane, project, bound, pad, clamp.
#include "model/ibrw/box.hpp"

#include <algorithm>
#include <cmath>

namespace we::ibrw {

namespace {

// Rasterized positions can stray from the exact hull of the warped corners by fixed-point rounding
// (well under 1/16 location) plus the 1/32 location rounding of offsets; pad by more than both.
constexpr double kPadLocations = 0.125;
constexpr double kPadRelative = 1e-9;

}  // namespace

WarpbufferBox frustum_box(const TileFrustum& f, const WarpTransform& w, const KernelParams& params, int width_locations,
                          int height_locations) {
  WarpbufferBox box;
  if (f.empty()) return box;
  // The 8 corners of the (u, v, d) box, index bits: u (1), v (2), d (4), and their images under h.
  glm::dvec3 p[8], hp[8];
  double s[8];
  int front = 0;
  // h = A (u, v, 1) + d b (WarpTransform::h), its (u, v) part once for both depths.
  const glm::dvec3 db_min = f.d_min * w.b, db_max = f.d_max * w.b;
  for (int k = 0; k < 4; ++k) {
    const double u = (k & 1) ? f.u1 : f.u0, v = (k & 2) ? f.v1 : f.v0;
    const glm::dvec3 a = w.A * glm::dvec3(u, v, 1.0);
    p[k] = {u, v, f.d_min};
    p[k + 4] = {u, v, f.d_max};
    hp[k] = a + db_min;
    hp[k + 4] = a + db_max;
  }
  for (int k = 0; k < 8; ++k) {
    s[k] = hp[k].z - params.hither * p[k].z;  // >= 0: in front
    front += s[k] >= 0;
  }
  double x_lo = HUGE_VAL, x_hi = -HUGE_VAL, y_lo = HUGE_VAL, y_hi = -HUGE_VAL;
  // Bounds the projection of a surviving vertex, given as h.
  auto take = [&](const glm::dvec3& h) {
    const double mag = std::fabs(h.x) + std::fabs(h.y) + std::fabs(h.z);
    if (h.z <= 1e-12 * mag) {
      // At infinity (sky on the plane through the desired centre): unbounded towards the sign of
      // h.x, h.y, and both ways along an axis where that sign is too close to call.
      const double tie = 1e-9 * mag;
      if (h.x > -tie) x_hi = HUGE_VAL;
      if (h.x < tie) x_lo = -HUGE_VAL;
      if (h.y > -tie) y_hi = HUGE_VAL;
      if (h.y < tie) y_lo = -HUGE_VAL;
      return;
    }
    const double x = h.x / h.z, y = h.y / h.z;
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  };
  if (front == 0) return box;  // wholly behind the hither plane
  for (int k = 0; k < 8; ++k)
    if (s[k] >= 0) take(hp[k]);
  // Where an edge crosses the plane (only when some corner is behind it): the crossing point.
  if (front < 8)
    for (int a = 0; a < 8; ++a)
      for (int bit = 1; bit < 8; bit <<= 1) {
        if (a & bit) continue;
        const int b = a | bit;
        if ((s[a] >= 0) == (s[b] >= 0)) continue;
        const double t = s[a] / (s[a] - s[b]);
        const glm::dvec3 v = p[a] + t * (p[b] - p[a]);
        take(w.h(v.x, v.y, v.z));
      }
  const int g = params.guard();
  // Clamp in double before converting: vertices near the plane project very far.
  auto lo = [&](double v, int limit) {
    v -= kPadLocations + kPadRelative * std::fabs(v);
    return static_cast<int>(std::clamp(std::floor(v) - g, 0.0, double(limit)));
  };
  auto hi = [&](double v, int limit) {
    v += kPadLocations + kPadRelative * std::fabs(v);
    return static_cast<int>(std::clamp(std::floor(v) + 1 + g, 0.0, double(limit)));
  };
  box.x0 = lo(x_lo, width_locations);
  box.x1 = hi(x_hi, width_locations);
  box.y0 = lo(y_lo, height_locations);
  box.y1 = hi(y_hi, height_locations);
  if (box.empty()) box = WarpbufferBox{};
  return box;
}

}  // namespace we::ibrw
