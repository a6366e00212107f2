// McMillan and Bishop's warp from a reference image to a desired image, direct and incremental.
//
// With x = (u, v, 1) a reference-image point and d = 1/z its generalized disparity, the desired
// image point is h = A x + d b, A = S K_d R_d R_r^T K_r^-1, b = S K_d R_d (C_r - C_d), where
// S = diag(s, s, 1) takes desired pixels to warpbuffer locations (s = 1: pixels). The position is
// (h.x / h.z, h.y / h.z) and the desired 1/z is d / h.z. Because h.z = d * (desired view-axis depth),
// the hither test z_d > hither becomes h.z > hither * d: linear in (u, v, d), so the tile box can
// clip by the very same plane, and it is tested before any division. Sky (d = 0) warps by A alone.
#pragma once

#include <cmath>
#include <glm/glm.hpp>

#include "model/ibrw/camera.hpp"

namespace we::ibrw {

// Generalized disparity of a view-axis depth: 0 for sky (+inf) and for anything not in front; NaN
// for NaN, a sample with no depth (an unmeasured range-finder pixel): its warp fails the hither
// test, so it is absent, never sky.
inline double disparity_of(float z) { return !(z <= 0) ? 1.0 / static_cast<double>(z) : 0.0; }

struct WarpTransform {
  glm::dmat3 A{1.0};
  glm::dvec3 b{0.0};
  double scale = 1;  // desired locations a pixel (warpbuffer supersampling), folded into A and b

  static WarpTransform between(const Camera& reference, const Camera& desired, double scale = 1);

  glm::dvec3 h(double u, double v, double d) const { return A * glm::dvec3(u, v, 1.0) + d * b; }
};

// One warped point: position in desired locations, desired 1/z (0: sky) and whether it survives
// the hither test. Position and 1/z are only set when `valid`.
struct WarpedPoint {
  double x = 0, y = 0;
  double inv_z = 0;
  bool valid = false;
};

// The hither test, shared by every warp and by the tile box clip.
inline bool in_front(const glm::dvec3& h, double d, double hither) { return h.z > hither * d; }

inline WarpedPoint finish_warp(const glm::dvec3& h, double d, double hither) {
  WarpedPoint p;
  if (!in_front(h, d, hither)) return p;  // behind the desired camera: no division
  const double w = 1.0 / h.z;
  p.x = h.x * w;
  p.y = h.y * w;
  p.inv_z = d * w;
  p.valid = true;
  return p;
}

// Direct form, one point.
inline WarpedPoint warp_point(const WarpTransform& w, double u, double v, double d, double hither) {
  return finish_warp(w.h(u, v, d), d, hither);
}

// Incremental form over a grid of nx x ny reference samples whose first sample centre is (u0, v0):
// along a row h grows by A's first column, from row to row by its second; only d b is per sample.
// `d` is row-major with row stride `stride` (>= nx); emit(i, j, p) receives sample (i, j)'s warp.
template <class Emit>
void warp_grid_each(const WarpTransform& w, double u0, double v0, int nx, int ny, const double* d, int stride,
                    double hither, Emit&& emit) {
  const glm::dvec3 du = w.A[0];  // glm is column-major: A[0] is the first column
  const glm::dvec3 dv = w.A[1];
  glm::dvec3 row = w.A * glm::dvec3(u0, v0, 1.0);
  for (int j = 0; j < ny; ++j, row += dv) {
    glm::dvec3 ax = row;
    for (int i = 0; i < nx; ++i, ax += du) {
      const double di = d[j * stride + i];
      emit(i, j, finish_warp(ax + di * w.b, di, hither));
    }
  }
}
// The same into `out` (row stride `stride`).
void warp_grid(const WarpTransform& w, double u0, double v0, int nx, int ny, const double* d, int stride, double hither,
               WarpedPoint* out);

}  // namespace we::ibrw
