// Tile selection policies: the occlusion buffer, the nearest-depth bound, and oc on scenes whose
// hidden and coincident tiles are known by construction (analytic planes, not the kernels).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "host/host_model.hpp"
#include "host/tile_selection.hpp"
#include "model/ibrw/raster.hpp"
#include "testbench/ibrw/synthetic.hpp"

using namespace we;
using namespace we::host;
using namespace we::contract;

namespace {

// A wall facing the camera at y = distance, the camera at the origin looking along +y.
ibrw::test::Scene wall(double distance) {
  ibrw::test::Scene s;
  s.surfaces.push_back({{-100, distance, -100}, {200, 0, 0}, {0, 0, 200}, true, {1, 1, 1}});
  return s;
}

struct Views {
  std::vector<ibrw::DepthImage> refs;
  std::vector<ibrw::WarpTransform> warps;
  std::vector<Candidate> candidates;
  std::vector<std::size_t> image_of;
};

// Every tile of every reference whose box meets the desired view.
void candidates(Views& v, const ibrw::Camera& desired, const ibrw::KernelParams& kp) {
  const int W = desired.width() * kp.supersampling, H = desired.height() * kp.supersampling;
  v.warps.reserve(v.refs.size());
  for (std::size_t r = 0; r < v.refs.size(); ++r) {
    const auto& ref = v.refs[r];
    v.warps.push_back(ibrw::WarpTransform::between(ref.camera, desired, kp.supersampling));
    for (int j = 0; j < ref.height(); j += kp.tile_size)
      for (int i = 0; i < ref.width(); i += kp.tile_size) {
        const ibrw::TileCoord t{i, j, kp.tile_size};
        const auto f = ibrw::tile_frustum(ref, t, kp);
        const auto b = ibrw::frustum_box(f, v.warps.back(), kp, W, H);
        if (b.empty()) continue;
        const int samples = std::min(kp.tile_size, ref.width() - i) * std::min(kp.tile_size, ref.height() - j);
        v.candidates.push_back({&ref, &v.warps.back(), t, nullptr, samples, f, b});
        v.image_of.push_back(r);
      }
  }
}

std::vector<std::size_t> per_image(const Views& v, const std::vector<std::size_t>& selected) {
  std::vector<std::size_t> n(v.refs.size(), 0);
  for (std::size_t k : selected) ++n[v.image_of[k]];
  return n;
}

// Whether every candidate of image r whose centre sample warps onto the screen is selected.
bool keeps_visible(const Views& v, const std::vector<std::size_t>& selected, std::size_t r, int W, int H) {
  std::size_t onscreen = 0;
  for (std::size_t k = 0; k < v.candidates.size(); ++k) {
    const Candidate& c = v.candidates[k];
    if (v.image_of[k] != r) continue;
    const int i = std::min(c.tile.i0 + c.tile.size / 2, c.ref->width() - 1),
              j = std::min(c.tile.j0 + c.tile.size / 2, c.ref->height() - 1);
    const auto p = ibrw::warp_point(*c.warp, i + 0.5, j + 0.5, ibrw::disparity_of(c.ref->z(i, j)), 1e-3);
    if (!(p.valid && p.x >= 0 && p.x < W && p.y >= 0 && p.y < H)) continue;
    ++onscreen;
    if (std::find(selected.begin(), selected.end(), k) == selected.end()) return false;
  }
  return onscreen > 0;
}

}  // namespace

TEST_CASE("tile selection: the occlusion buffer covers the samples inside a polygon", "[host][selection]") {
  OcclusionBuffer b(64, 32, 4);  // samples at 2, 6, 10, ... locations
  CHECK(b.columns() == 16);
  CHECK(b.rows() == 8);
  // A square from (4, 4) to (20, 20): samples at 6 .. 18 are in, 2 and 22 out.
  b.fill({4, 20, 20, 4}, {4, 4, 20, 20}, 10.0);
  CHECK(b.at(1, 1) == 10.0);
  CHECK(b.at(4, 4) == 10.0);
  CHECK(std::isinf(b.at(0, 1)));  // nothing covers it
  CHECK(std::isinf(b.at(5, 1)));
  CHECK(b.hidden({4, 4, 20, 20}, 10.5));
  CHECK_FALSE(b.hidden({4, 4, 20, 20}, 10.0));  // not nearer than the box
  CHECK_FALSE(b.hidden({4, 4, 21, 20}, 100));   // reaches the uncovered column of samples at 22
  // Wound the other way it covers the same; a nearer fill over it wins where it covers.
  OcclusionBuffer c(64, 32, 4);
  c.fill({4, 4, 20, 20}, {4, 20, 20, 4}, 10.0);
  CHECK(c.at(2, 2) == 10.0);
  c.fill({0, 64, 64, 0}, {0, 0, 32, 32}, 5.0);
  CHECK(c.hidden({0, 0, 64, 32}, 5.5));
  CHECK(c.at(2, 2) == 5.0);
  c.fill({0, 64, 64, 0}, {0, 0, 32, 32}, 50.0);  // a farther one changes nothing
  CHECK(c.hidden({0, 0, 64, 32}, 5.5));
  c.clear();
  CHECK_FALSE(c.hidden({0, 0, 4, 4}, 1e300));
  // Two triangles sharing an edge leave no crack between them.
  OcclusionBuffer d(64, 64, 1);
  d.fill({0, 64, 0}, {0, 0, 64}, 1.0);
  d.fill({64, 64, 0}, {0, 64, 64}, 1.0);
  CHECK(d.hidden({0, 0, 64, 64}, 2.0));
}

TEST_CASE("tile selection: an occlusion buffer filled again from recorded spans equals the scanned fill",
          "[host][selection]") {
  // Random quads (either winding, some off the buffer, some self-crossing) at random depths.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> at(-20, 100), depth(1, 50);
  OcclusionBuffer scanned(80, 60, 4), replayed(80, 60, 4);
  std::vector<OcclusionBuffer::Span> spans;
  for (int q = 0; q < 300; ++q) {
    std::vector<double> xs(4 + q % 5), ys(xs.size());
    for (std::size_t k = 0; k < xs.size(); ++k) xs[k] = at(rng), ys[k] = at(rng);
    scanned.fill(xs.data(), ys.data(), xs.size(), depth(rng), spans);
  }
  REQUIRE(!spans.empty());
  replayed.fill(spans.data(), spans.data() + spans.size());
  int covered = 0;
  for (int r = 0; r < scanned.rows(); ++r)
    for (int c = 0; c < scanned.columns(); ++c) {
      CHECK(replayed.at(c, r) == scanned.at(c, r));
      covered += std::isfinite(scanned.at(c, r));
    }
  CHECK(covered > 0);
}

TEST_CASE("tile selection: nearest_depth bounds every warped sample of a tile from below", "[host][selection]") {
  const ibrw::KernelParams kp;
  // A tilted plane seen from the reference; desired cameras around it.
  ibrw::test::Scene s;
  s.surfaces.push_back({{-20, 6, -20}, {40, 10, 0}, {0, 0, 40}, true, {1, 1, 1}});
  const auto ref_cam = ibrw::Camera::look_at(64, 48, 70, {0, 0, 0}, {0, 1, 0});
  const auto ref = ibrw::test::render_analytic(s, ref_cam);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> off(-1.5, 1.5);
  ibrw::TileRasterizer raster(kp);
  int checked = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const glm::dvec3 eye{off(rng), off(rng), off(rng)};
    const auto desired = ibrw::Camera::look_at(64, 48, 70, eye, eye + glm::dvec3(off(rng) * 0.3, 1, off(rng) * 0.3));
    const auto w = ibrw::WarpTransform::between(ref_cam, desired, kp.supersampling);
    for (int j = 0; j < 48; j += 16)
      for (int i = 0; i < 64; i += 16) {
        const ibrw::TileCoord t{i, j, 16};
        const double bound = nearest_depth(ibrw::tile_frustum(ref, t, kp), w);
        raster.warp(ref, t, w);
        for (int b = 0; b < raster.footprint_height(); ++b)
          for (int a = 0; a < raster.footprint_width(); ++a) {
            const auto& c = raster.corner(a, b);
            if (!c.valid) continue;
            CHECK(bound <= 1.0 / c.inv_z * (1 + 1e-6));
            ++checked;
          }
      }
  }
  CHECK(checked > 10000);
  // The same camera: a fronto-parallel wall's nearest depth is its distance; a step forward takes 1 off.
  const auto flat = ibrw::test::render_analytic(wall(5), ref_cam);
  const auto f = ibrw::tile_frustum(flat, {16, 16, 16}, kp);
  CHECK(nearest_depth(f, ibrw::WarpTransform::between(ref_cam, ref_cam, 2)) == Approx(5).epsilon(1e-6));
  const auto ahead = ibrw::Camera::look_at(64, 48, 70, {0, 1, 0}, {0, 2, 0});
  CHECK(nearest_depth(f, ibrw::WarpTransform::between(ref_cam, ahead, 2)) == Approx(4).epsilon(1e-6));
}

TEST_CASE("tile selection: oc culls a wall hidden behind a nearer one, vfc keeps it", "[host][selection]") {
  const ibrw::KernelParams kp;
  const auto cam = ibrw::Camera::look_at(64, 48, 70, {0, 0, 0}, {0, 1, 0});
  Views v;
  v.refs.push_back(ibrw::test::render_analytic(wall(3), cam));
  // The far wall from a camera beside the desired one: the whole desired view of it lies behind the near wall.
  v.refs.push_back(ibrw::test::render_analytic(wall(10), ibrw::Camera::look_at(64, 48, 70, {0.5, 0, 0}, {0.5, 1, 0})));
  const auto desired = ibrw::Camera::look_at(64, 48, 60, {0, 0, 0}, {0, 1, 0});  // narrower: inside the near wall
  candidates(v, desired, kp);
  const int W = 64 * kp.supersampling, H = 48 * kp.supersampling;
  const auto vfc = per_image(v, make_tile_selector("vfc", config::Config(), kp)->select(v.candidates, W, H));
  const auto selected = make_tile_selector("oc", config::Config(), kp)->select(v.candidates, W, H);
  CHECK(vfc[1] > 0);
  CHECK(per_image(v, selected)[1] == 0);       // all hidden
  CHECK(keeps_visible(v, selected, 0, W, H));  // nothing in front of the near wall
}

TEST_CASE("tile selection: oc keeps the better-sampled of two images of the same wall", "[host][selection]") {
  const ibrw::KernelParams kp;
  const auto desired = ibrw::Camera::look_at(64, 48, 60, {0, 0, 0}, {0, 1, 0});
  for (const bool fine_first : {true, false}) {
    INFO("fine image listed first: " << fine_first);
    Views v;
    // One image sampled as the desired view needs it (one sample a pixel), one at half that rate.
    const auto fine = ibrw::test::render_analytic(wall(4), ibrw::Camera::look_at(72, 54, 66, {0, 0, 0}, {0, 1, 0}));
    const auto coarse = ibrw::test::render_analytic(wall(4), ibrw::Camera::look_at(36, 27, 66, {0, 0, 0}, {0, 1, 0}));
    v.refs.push_back(fine_first ? fine : coarse);
    v.refs.push_back(fine_first ? coarse : fine);
    candidates(v, desired, kp);
    const auto selected = make_tile_selector("oc", config::Config(), kp)->select(v.candidates, 64 * 2, 48 * 2);
    const std::size_t f = fine_first ? 0 : 1, c = 1 - f;
    CHECK(per_image(v, selected)[c] == 0);
    CHECK(keeps_visible(v, selected, f, 64 * 2, 48 * 2));
  }
  CHECK_THROWS_WITH(make_tile_selector("hzb", config::Config(), kp), Catch::Contains("not a selection mode"));
}
