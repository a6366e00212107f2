// McMillan and Bishop's warp: the transform between two cameras and the incremental grid form.
#include "model/ibrw/warp.hpp"

namespace we::ibrw {

WarpTransform WarpTransform::between(const Camera& reference, const Camera& desired, double scale) {
  glm::dmat3 s(1.0);
  s[0][0] = scale;
  s[1][1] = scale;
  const glm::dmat3 kd = s * desired.K();
  WarpTransform w;
  w.A = kd * desired.rotation() * glm::transpose(reference.rotation()) * reference.K_inverse();
  w.b = kd * desired.rotation() * (reference.center() - desired.center());
  w.scale = scale;
  return w;
}

void warp_grid(const WarpTransform& w, double u0, double v0, int nx, int ny, const double* d, int stride,
               double hither, WarpedPoint* out) {
  const glm::dvec3 du = w.A[0];  // glm is column-major: A[0] is the first column
  const glm::dvec3 dv = w.A[1];
  glm::dvec3 row = w.A * glm::dvec3(u0, v0, 1.0);
  for (int j = 0; j < ny; ++j, row += dv) {
    glm::dvec3 ax = row;
    for (int i = 0; i < nx; ++i, ax += du) {
      const double di = d[j * stride + i];
      out[j * stride + i] = finish_warp(ax + di * w.b, di, hither);
    }
  }
}

}  // namespace we::ibrw
