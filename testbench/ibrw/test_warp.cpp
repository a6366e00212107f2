// The McMillan and Bishop warp: incremental against direct, against Camera::project, edge cases.
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "model/ibrw/warp.hpp"

using namespace we::ibrw;

namespace {

// Where a reference sample (u, v, depth z) lands in the desired image, the long way round: unproject
// to the world, then project.
glm::dvec3 project_through_world(const Camera& ref, const Camera& des, double u, double v, double z) {
  return des.project(ref.unproject(u, v, z));
}

}  // namespace

TEST_CASE("ibrw warp: incremental tile warp equals the direct warp within 1e-4 px", "[ibrw][warp]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Camera ref = Camera::look_at(1280, 1024, 70, {U(rng), U(rng), 1 + U(rng)}, {5 + U(rng), 3 * U(rng), U(rng)});
    const Camera des =
        Camera::look_at(2000, 1000, 60, {2 * U(rng), 2 * U(rng), 1 + U(rng)}, {6 + U(rng), 3 * U(rng), U(rng)});
    const WarpTransform w = WarpTransform::between(ref, des);
    const int n = 17, i0 = 16 * int(40 + 30 * U(rng)), j0 = 16 * int(30 + 20 * U(rng));
    std::vector<double> d(n * n);
    for (double& x : d) x = (trial % 5 == 0) ? 0.0 : 1.0 / (1 + 50 * (U(rng) + 1));
    std::vector<WarpedPoint> out(n * n);
    warp_grid(w, i0 + 0.5, j0 + 0.5, n, n, d.data(), n, 1e-3, out.data());
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const WarpedPoint direct = warp_point(w, i0 + a + 0.5, j0 + b + 0.5, d[b * n + a], 1e-3);
        const WarpedPoint& inc = out[b * n + a];
        REQUIRE(inc.valid == direct.valid);
        if (!direct.valid) continue;
        CHECK(std::fabs(inc.x - direct.x) < 1e-4);
        CHECK(std::fabs(inc.y - direct.y) < 1e-4);
        CHECK(inc.inv_z == Approx(direct.inv_z).epsilon(1e-9));
      }
  }
}

TEST_CASE("ibrw warp: known 3D points land where Camera::project puts them, in pixels and locations", "[ibrw][warp]") {
  const Camera ref = Camera::look_at(640, 480, 80, {0, 0, 1.5}, {10, 2, 0.5});
  const Camera des = Camera::look_at(720, 486, 70, {1.0, -0.7, 1.8}, {8, 4, 0});
  for (double scale : {1.0, 2.0}) {
    const WarpTransform w = WarpTransform::between(ref, des, scale);
    for (double u : {3.5, 100.5, 320.5, 639.5})
      for (double v : {0.5, 240.5, 479.5})
        for (double z : {0.7, 5.0, 80.0}) {
          const glm::dvec3 truth = project_through_world(ref, des, u, v, z);
          const WarpedPoint p = warp_point(w, u, v, 1 / z, 1e-3);
          REQUIRE(p.valid == (truth.z > 1e-3));
          if (!p.valid) continue;
          CHECK(p.x == Approx(scale * truth.x).margin(1e-7));
          CHECK(p.y == Approx(scale * truth.y).margin(1e-7));
          CHECK(1 / p.inv_z == Approx(truth.z).epsilon(1e-10));
        }
  }
}

TEST_CASE("ibrw warp: sky (disparity 0) warps by rotation alone", "[ibrw][warp]") {
  const Camera ref = Camera::look_at(256, 256, 90, {0, 0, 0}, {1, 0, 0.2});
  // Far translation, same orientation as a rotation of the reference: a direction lands where a
  // camera at the reference centre with the desired orientation puts it.
  const Camera des = Camera::look_at(300, 200, 75, {40, -30, 5}, {40 + 1, -30 + 0.5, 5.1});
  const Camera des_at_ref = Camera(des.width(), des.height(), des.intrinsics(), des.rotation(), ref.center());
  const WarpTransform w = WarpTransform::between(ref, des);
  for (double u : {10.5, 128.5, 250.5})
    for (double v : {5.5, 128.5}) {
      const WarpedPoint p = warp_point(w, u, v, 0.0, 1e-3);
      const glm::dvec3 dir = ref.ray(u, v);
      const glm::dvec3 truth = des_at_ref.project(ref.center() + 1e6 * dir);
      if (truth.z <= 0) {
        CHECK_FALSE(p.valid);
        continue;
      }
      REQUIRE(p.valid);
      CHECK(p.x == Approx(truth.x).margin(1e-6));
      CHECK(p.y == Approx(truth.y).margin(1e-6));
      CHECK(p.inv_z == 0);
    }
  CHECK(disparity_of(std::numeric_limits<float>::infinity()) == 0);
}

TEST_CASE("ibrw warp: epipole inside the image and points behind the desired camera", "[ibrw][warp]") {
  // The desired camera moves 3 units straight ahead: its centre projects to the reference image's
  // centre (the epipole), samples nearer than 3 units are behind it and rejected, the rest warp
  // away from the epipole, and nothing is NaN.
  const Camera ref = Camera::look_at(256, 256, 90, {0, 0, 0}, {1, 0, 0});
  const Camera des = Camera::look_at(256, 256, 90, {3, 0, 0}, {4, 0, 0});
  const WarpTransform w = WarpTransform::between(ref, des);
  const int n = 17, i0 = 120, j0 = 120;  // a tile around the epipole (128, 128)
  for (double z : {1.0, 2.999, 3.0, 3.001, 5.0, 1e9}) {
    std::vector<double> d(n * n, 1 / z);
    std::vector<WarpedPoint> out(n * n);
    warp_grid(w, i0 + 0.5, j0 + 0.5, n, n, d.data(), n, 1e-3, out.data());
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const WarpedPoint& p = out[b * n + a];
        const glm::dvec3 truth = des.project(ref.unproject(i0 + a + 0.5, j0 + b + 0.5, z));
        REQUIRE(p.valid == (truth.z > 1e-3));
        if (!p.valid) continue;
        REQUIRE(std::isfinite(p.x));
        REQUIRE(std::isfinite(p.y));
        CHECK(p.x == Approx(truth.x).margin(1e-6));
        CHECK(p.y == Approx(truth.y).margin(1e-6));
        // Moving towards the epipole magnifies: the sample moves away from the image centre.
        const double r_ref = std::hypot(i0 + a + 0.5 - 128, j0 + b + 0.5 - 128);
        CHECK(std::hypot(p.x - 128, p.y - 128) >= r_ref - 1e-9);
      }
  }
}
