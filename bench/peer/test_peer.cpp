// The llvmpipe peer draws what the warp says: checked against closed forms on analytic planes
// (testbench/ibrw/synthetic.hpp ray casts them; nothing here comes from the peer itself).
#include <catch2/catch.hpp>
#include <cmath>

#include "bench/peer/gl_peer.hpp"
#include "model/ibrw/render.hpp"
#include "testbench/ibrw/synthetic.hpp"

using namespace we;
using ibrw::test::Quadrilateral;

namespace {

// 64 x 48, 60 degrees, at the origin looking along +y (world +z up): camera x is world +x.
ibrw::Camera camera_at(const glm::dvec3& eye) {
  return ibrw::Camera::look_at(64, 48, 60, eye, eye + glm::dvec3(0, 5, 0));
}

// A fronto-parallel textured plane at y = 5, features 40 units wide (nearly linear across the view),
// covering x <= x_max.
ibrw::test::Scene wall(double x_max, const glm::vec3& tint = {1, 1, 1}) {
  ibrw::test::Scene s;
  s.surfaces.push_back(Quadrilateral{{-50, 5, -50}, {x_max + 50, 0, 0}, {0, 0, 100}, false, tint});
  return s;
}

float max_diff(const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 d = glm::abs(a - b);
  return std::max({d.x, d.y, d.z});
}

}  // namespace

TEST_CASE("peer: the identity warp reproduces the reference image at 2x2 and with 4x MSAA", "[peer]") {
  const ibrw::DepthImage ref = ibrw::test::render_analytic(wall(50), camera_at({0, 0, 0}), 40.0);
  ibrw::KernelParams kp;
  peer::GlPeer gl(64, 48, kp);
  CHECK(gl.renderer().find("llvmpipe") != std::string::npos);
  const std::vector<int> images{gl.add_image(ref)};
  for (auto ss : {peer::Supersampling::x2, peer::Supersampling::msaa4}) {
    const peer::PeerFrameStats st = gl.render(images, ref.camera, ss);
    CHECK(st.tiles == 4 * 3);
    CHECK(st.samples == 64 * 48);
    CHECK(st.triangles == 2 * 63 * 47);  // one plane: every quad connects
    const ibrw::Image out = gl.read();
    // Interior pixels (the outer half pixel lies beyond the outermost sample centres): the reference
    // colour up to 8-bit rounding of the vertex colour and of the render target.
    float worst = 0;
    for (int j = 1; j < 47; ++j)
      for (int i = 1; i < 63; ++i) worst = std::max(worst, max_diff(out.at(i, j), ref.color.at(i, j)));
    CHECK(worst <= 2.5f / 255);
  }
}

TEST_CASE("peer: a sideways step moves the wall by f t / z and opens a disocclusion before the sky", "[peer]") {
  const glm::vec3 sky = ibrw::test::Scene{}.sky;
  const ibrw::DepthImage ref = ibrw::test::render_analytic(wall(0), camera_at({0, 0, 0}), 40.0);
  const ibrw::Camera desired = camera_at({0.5, 0, 0});
  ibrw::KernelParams kp;
  peer::GlPeer gl(64, 48, kp);
  const std::vector<int> images{gl.add_image(ref)};
  const peer::PeerFrameStats st = gl.render(images, desired, peer::Supersampling::x2);
  const ibrw::Image out = gl.read();
  // The wall's last sample column (centre u = 31.5) lands f t / z = 32 / tan 30 deg * 0.5 / 5 pixels
  // to the left; the sky's first (32.5) stays (it is at infinity); between them nothing is drawn.
  const double f = 32 / std::tan(M_PI / 6), edge = 31.5 - f * 0.5 / 5;
  REQUIRE(edge == Approx(25.96).margin(0.01));
  for (int j = 1; j < 47; ++j) {
    for (int i = 1; i < int(edge) - 1; ++i) {
      INFO("wall pixel " << i << ", " << j);
      CHECK(max_diff(out.at(i, j), sky) > 0.05f);
      CHECK(out.at(i, j).r + out.at(i, j).g + out.at(i, j).b > 0.3f);
    }
    for (int i = int(edge) + 1; i < 32; ++i) {
      INFO("disocclusion pixel " << i << ", " << j);
      CHECK(max_diff(out.at(i, j), glm::vec3(0)) == 0.0f);
    }
    for (int i = 33; i < 63; ++i) {
      INFO("sky pixel " << i << ", " << j);
      CHECK(max_diff(out.at(i, j), sky) <= 1.5f / 255);
    }
  }
  // The same tiles as the golden renderer selects (the selection is the kernels' box rule).
  ibrw::RenderParams rp;
  rp.kernel = kp;
  CHECK(st.tiles == ibrw::render_golden({&ref}, desired, rp).stats.primitives);
}

TEST_CASE("peer: the nearer surface wins whatever order the images are drawn in", "[peer]") {
  const ibrw::Camera cam = camera_at({0, 0, 0});
  ibrw::test::Scene near_scene, far_scene;
  near_scene.surfaces.push_back(Quadrilateral{{-50, 3, -50}, {100, 0, 0}, {0, 0, 100}, true, {1, 0.2f, 0.2f}});
  far_scene.surfaces.push_back(Quadrilateral{{-50, 6, -50}, {100, 0, 0}, {0, 0, 100}, true, {0.2f, 0.2f, 1}});
  const ibrw::DepthImage near_ref = ibrw::test::render_analytic(near_scene, cam, 40.0);
  const ibrw::DepthImage far_ref = ibrw::test::render_analytic(far_scene, cam, 40.0);
  ibrw::KernelParams kp;
  peer::GlPeer gl(64, 48, kp);
  const int n = gl.add_image(near_ref), f = gl.add_image(far_ref);
  for (const std::vector<int>& order : {std::vector<int>{n, f}, std::vector<int>{f, n}}) {
    gl.render(order, cam, peer::Supersampling::x2);
    const ibrw::Image out = gl.read();
    for (int j = 1; j < 47; ++j)
      for (int i = 1; i < 63; ++i) {
        INFO("pixel " << i << ", " << j << ", near image drawn " << (order[0] == n ? "first" : "last"));
        CHECK(max_diff(out.at(i, j), near_ref.color.at(i, j)) <= 2.5f / 255);
      }
  }
}

TEST_CASE("peer: a turned and tilted camera sees the ray-cast truth of the plane", "[peer]") {
  const ibrw::test::Scene scene = wall(50);
  const ibrw::DepthImage ref = ibrw::test::render_analytic(scene, camera_at({0, 0, 0}), 40.0);
  // 5 degrees to the right and a little up: the warp is a homography with no symmetry to hide a
  // transposed matrix behind.
  const double yaw = 5 * M_PI / 180;
  const ibrw::Camera desired =
      ibrw::Camera::look_at(64, 48, 60, {0, 0, 0}, {5 * std::sin(yaw), 5 * std::cos(yaw), 0.3});
  const ibrw::DepthImage truth = ibrw::test::render_analytic(scene, desired, 40.0);
  ibrw::KernelParams kp;
  peer::GlPeer gl(64, 48, kp);
  const std::vector<int> images{gl.add_image(ref)};
  gl.render(images, desired, peer::Supersampling::x2);
  const ibrw::Image out = gl.read();
  // Away from the edges the reference does not reach after the turn (about 6 pixels on the right;
  // at the top, its edge is a slanted line down to row 5).
  float worst = 0;
  for (int j = 6; j < 46; ++j)
    for (int i = 2; i < 54; ++i) worst = std::max(worst, max_diff(out.at(i, j), truth.color.at(i, j)));
  CHECK(worst <= 3.0f / 255);
}

TEST_CASE("peer: the edge rule drops triangles magnified beyond max_edge_locations", "[peer]") {
  const ibrw::DepthImage ref = ibrw::test::render_analytic(wall(50), camera_at({0, 0, 0}), 40.0);
  ibrw::KernelParams kp;
  peer::GlPeer gl(64, 48, kp);
  const std::vector<int> images{gl.add_image(ref)};
  // Walking from 5 to 1.5 units of the wall magnifies it 5 / 1.5 = 3.3x: a sample spacing is 6.7
  // locations at 2x2, under the limit of 16; from 0.5 units it is 10x, 20 locations: over it.
  for (double y : {3.5, 4.5}) {
    const ibrw::Camera desired = camera_at({0, y, 0});
    const double spacing_locations = 2 * 5 / (5 - y);
    INFO("step " << y << ": " << spacing_locations << " locations a sample");
    gl.render(images, desired, peer::Supersampling::x2, false);
    const glm::vec3 plain = gl.read().at(32, 24);
    gl.render(images, desired, peer::Supersampling::x2, true);
    const glm::vec3 ruled = gl.read().at(32, 24);
    CHECK(plain.r + plain.g + plain.b > 0.3f);
    if (spacing_locations < kp.max_edge_locations)
      CHECK(ruled == plain);
    else
      CHECK(ruled == glm::vec3(0));
  }
}
