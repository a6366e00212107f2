// Camera conventions that every part relies on.
#include <catch2/catch.hpp>

#include "model/ibrw/camera.hpp"

using namespace we::ibrw;

TEST_CASE("ibrw camera: look_at projects known points where a pinhole puts them", "[ibrw][camera]") {
  const Camera cam = Camera::look_at(640, 480, 90.0, {0, 0, 0}, {1, 0, 0});
  CHECK(cam.intrinsics().fx == Approx(320));
  // On the view axis: the image centre, depth 5.
  auto p = cam.project({5, 0, 0});
  CHECK(p.x == Approx(320));
  CHECK(p.y == Approx(240));
  CHECK(p.z == Approx(5));
  // World +z is up: it appears above the centre (smaller v). World +y is to the left.
  p = cam.project({5, 0, 1});
  CHECK(p.y == Approx(240 - 320.0 / 5));
  p = cam.project({5, 1, 0});
  CHECK(p.x == Approx(320 - 320.0 / 5));
  // A point behind has negative depth.
  CHECK(cam.project({-1, 0, 0}).z < 0);
  CHECK(cam.hfov_deg() == Approx(90));
}

TEST_CASE("ibrw camera: unproject inverts project, with view-axis depth", "[ibrw][camera]") {
  const Camera cam = Camera::look_at(320, 200, 70.0, {1, 2, 3}, {4, -1, 2.5});
  for (double u : {0.0, 17.5, 160.0, 319.9})
    for (double v : {0.0, 99.5, 200.0})
      for (double z : {0.1, 1.0, 123.0}) {
        const auto w = cam.unproject(u, v, z);
        const auto p = cam.project(w);
        CHECK(p.x == Approx(u).margin(1e-9));
        CHECK(p.y == Approx(v).margin(1e-9));
        CHECK(p.z == Approx(z));
        CHECK(glm::dot(w - cam.center(), cam.forward()) == Approx(z));
      }
}

TEST_CASE("ibrw camera: the six cube faces cover every direction once", "[ibrw][camera]") {
  // Each direction projects inside exactly one face (ties on edges aside).
  const glm::dvec3 c{0.5, -2, 1};
  for (const glm::dvec3 d : {glm::dvec3(1, 0.2, 0.3), glm::dvec3(-0.1, -1, 0.5), glm::dvec3(0.2, 0.3, 1),
                             glm::dvec3(0.3, -0.4, -1), glm::dvec3(-1, 0.9, -0.8)}) {
    int inside = 0;
    for (CubeFace f : kCubeFaces) {
      const Camera cam = cube_face_camera(64, f, c);
      const auto p = cam.project(c + d);
      if (p.z > 0 && p.x >= 0 && p.x < 64 && p.y >= 0 && p.y < 64) ++inside;
    }
    CHECK(inside == 1);
  }
  CHECK(cube_face_name(CubeFace::neg_z) == "nz");
}

// An up along the view gives no roll: refused, never replaced by another axis behind the caller's back.
TEST_CASE("ibrw camera: look_at refuses an up along the view; up -y looking down +z is the identity",
          "[ibrw][camera]") {
  CHECK(look_at_rotation({0, 0, 1}, {0, -1, 0}) == glm::dmat3(1.0));  // OpenCV's camera, world = camera axes
  CHECK_FALSE(look_at_rotation({0, 0, 1}, {0, 0, 1}));
  CHECK_FALSE(look_at_rotation({0, 0, 2}, {0, 0, -5}));
  CHECK_FALSE(look_at_rotation({1, 0, 0}, {0, 0, 0}));
  CHECK_FALSE(look_at_rotation({1e-8, 0, 1}, {0, 0, 1}));  // within 0.0001 degrees: rounding's roll
  CHECK(look_at_rotation({0.001, 0, 1}, {0, 0, 1}));
  CHECK_THROWS_WITH(Camera::look_at(64, 48, 90, {1, 2, 3}, {1, 2, 4}),
                    "up (0, 0, 1) is parallel to the view direction (0, 0, 1); expected an up vector across it (an "
                    "OpenCV camera looking down +z: up 0,-1,0)");
  CHECK(look_at_defect({1, 0, 0}, {0, 0, 1}).empty());
}
