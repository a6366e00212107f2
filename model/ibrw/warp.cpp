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

void warp_grid(const WarpTransform& w, double u0, double v0, int nx, int ny, const double* d, int stride, double hither,
               WarpedPoint* out) {
  warp_grid_each(w, u0, v0, nx, ny, d, stride, hither,
                 [=](int i, int j, const WarpedPoint& p) { out[j * stride + i] = p; });
}

}  // namespace we::ibrw
