// The tile box is conservative: nothing a tile's rasterization writes (its apron quads and the
// reconstruction filter's reach included) falls outside it. Property tests over random tiles and
// cameras, with the looseness of the boxes reported.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "box_check.hpp"
#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/tile.hpp"
#include "synthetic.hpp"

using namespace we::ibrw;

namespace {

using test::BoxCheck;
using test::CheckSink;
constexpr float kSky = std::numeric_limits<float>::infinity();

// SplitMix64: a million trials draw ~10^8 numbers, and std::mt19937 with its distributions was a
// fifth of this test's time.
struct Rng {
  std::uint64_t state;
  double operator()() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

glm::dvec3 random_unit(Rng& rng) {
  glm::dvec3 v;
  do v = {2 * rng() - 1, 2 * rng() - 1, 2 * rng() - 1};
  while (glm::length(v) > 1 || glm::length(v) < 1e-3);
  return glm::normalize(v);
}

// Random reference tiles and desired cameras, cycling through the hard cases.
struct Trial {
  DepthImage ref;
  Camera desired;
  TileCoord tile;
  KernelParams params;
  int kind = 0;
};

class TrialMaker {
 public:
  explicit TrialMaker(unsigned seed) : rng_{seed} {
    trial_.ref.color = Image(kMax, kMax);
    trial_.ref.depth.assign(std::size_t(kMax) * kMax, 1.f);
  }

  Trial& next(int kind, int tile_size) {
    Trial& t = trial_;
    t.kind = kind;
    auto U = [](Rng& r) { return r(); };
    const int rw = 16 + int(U(rng_) * (kMax - 16)), rh = 16 + int(U(rng_) * (kMax - 16));
    t.ref.color.width = rw;  // the buffers stay kMax x kMax; only this view of them changes
    t.ref.color.height = rh;
    const glm::dvec3 rc = 10.0 * glm::dvec3(U(rng_) - 0.5, U(rng_) - 0.5, U(rng_) - 0.5);
    t.ref.camera = Camera::look_at(rw, rh, 30 + 100 * U(rng_), rc, rc + random_unit(rng_), random_unit(rng_));
    t.tile = {tile_size * int(U(rng_) * ((rw + tile_size - 1) / tile_size)),
              tile_size * int(U(rng_) * ((rh + tile_size - 1) / tile_size)), tile_size};
    t.params = KernelParams{};
    t.params.hither = U(rng_) < 0.5 ? 1e-3 : 0.2;
    t.params.filter_radius_locations = U(rng_) < 0.7 ? 1.0 : 2.5;  // guard 0 or 2 at 2x2
    t.params.supersampling = U(rng_) < 0.8 ? 2 : 1;
    t.params.tile_size = tile_size;

    // Depths: a range, and a pattern that reaches its ends (kind 3: some or all sky).
    const double z_min = std::exp(std::log(0.05) + U(rng_) * std::log(1000.0));
    const double z_max = z_min * std::exp(U(rng_) * std::log(30.0));
    const int pattern = int(U(rng_) * 4);
    const bool sky_some = kind == 3 && U(rng_) < 0.7, sky_all = kind == 3 && !sky_some;
    const double a = U(rng_), b = U(rng_), c = U(rng_);
    const int fw = std::min(tile_size + 1, rw - t.tile.i0), fh = std::min(tile_size + 1, rh - t.tile.j0);
    for (int j = 0; j < fh; ++j)
      for (int i = 0; i < fw; ++i) {
        double z;
        const double s = double(i) / tile_size, r = double(j) / tile_size;
        switch (pattern) {
          case 0:
            z = 1.0 / (1.0 / z_max + (1.0 / z_min - 1.0 / z_max) * std::clamp(a * s + b * r + c * s * r, 0.0, 1.0));
            break;
          case 1:
            z = U(rng_) < 0.5 ? z_min : z_max;
            break;
          case 2:
            z = (s + r * c < a + 0.5 * b) ? z_min : z_max;
            break;
          default:
            z = z_min + (z_max - z_min) * U(rng_);
            break;
        }
        float zf = float(z);
        if (sky_all || (sky_some && U(rng_) < 0.3)) zf = kSky;
        t.ref.depth[std::size_t(t.tile.j0 + j) * rw + t.tile.i0 + i] = zf;
      }

    // The desired camera.
    const int dw = 16 + int(U(rng_) * 400), dh = 16 + int(U(rng_) * 300);
    const double fov = 20 + 140 * U(rng_);
    const double tu = t.tile.i0 + 0.5 + U(rng_) * (fw - 1), tv = t.tile.j0 + 0.5 + U(rng_) * (fh - 1);
    const glm::dvec3 target = t.ref.camera.unproject(tu, tv, z_min + (std::min(z_max, 1e3) - z_min) * U(rng_));
    glm::dvec3 eye, dir;
    switch (kind) {
      case 1:  // inside the tile's frustum, looking anywhere: the frustum straddles the hither plane
        eye = t.ref.camera.unproject(tu, tv, z_min + (z_max - z_min) * U(rng_));
        dir = random_unit(rng_);
        break;
      case 2: {  // just beside the frustum, looking across it: grazing, and straddling the hither plane
        const glm::dvec3 ray = glm::normalize(target - rc);
        const glm::dvec3 side = glm::normalize(glm::cross(ray, random_unit(rng_)));
        eye = target + side * (glm::length(target - rc) * 0.05 * U(rng_));
        dir = glm::normalize(glm::cross(ray, side) + 0.05 * (U(rng_) - 0.5) * ray);
        break;
      }
      default:  // near the reference camera, looking roughly at the tile (or anywhere, 1 in 4)
        eye = rc + random_unit(rng_) * (z_min * 2 * U(rng_));
        dir = U(rng_) < 0.25 ? random_unit(rng_)
                             : glm::normalize(target - eye + random_unit(rng_) * glm::length(target - eye) * 0.3);
        break;
    }
    t.desired = Camera::look_at(dw, dh, fov, eye, eye + dir, random_unit(rng_));
    return t;
  }

 private:
  static constexpr int kMax = 320;
  Rng rng_;
  Trial trial_;
};

struct Tally {
  std::int64_t tiles = 0, checked = 0, violations = 0, tight_violations = 0, culled = 0, false_boxes = 0;
  std::int64_t measured[4] = {0, 0, 0, 0};
  double looseness[4] = {0, 0, 0, 0};  // per kind: sum of box area / affected area
  std::vector<double> ratios;
};

// Runs `count` trials: box from the frustum, rasterization into a checking sink.
Tally run_trials(unsigned seed, std::int64_t count, bool every, const std::vector<int>& sizes) {
  TrialMaker maker(seed);
  Tally tally;
  TileRasterizer raster{KernelParams{}};
  for (std::int64_t k = 0; k < count; ++k) {
    const int tile_size = sizes[std::size_t(k) % sizes.size()];
    Trial& t = maker.next(int(k % 4), tile_size);
    if (raster.params().supersampling != t.params.supersampling ||
        raster.params().filter_radius_locations != t.params.filter_radius_locations ||
        raster.params().hither != t.params.hither)
      raster = TileRasterizer(t.params);
    const int s = t.params.supersampling, g = t.params.guard();
    const int width = t.desired.width() * s, height = t.desired.height() * s;
    const WarpTransform w = WarpTransform::between(t.ref.camera, t.desired, s);
    const TileFrustum f = tile_frustum(t.ref, t.tile, t.params);
    BoxCheck check;
    check.box = frustum_box(f, w, t.params, width, height);
    check.guard = g;
    check.width = width;
    check.height = height;
    raster.warp(t.ref, t.tile, w);
    CheckSink sink{&check, -g - 2, -g - 2, width + 2 * g + 4, height + 2 * g + 4, every};
    raster.rasterize(sink);
    ++tally.tiles;
    tally.checked += check.checked;
    tally.violations += check.violations;
    tally.tight_violations += check.tight_violations;
    if (check.box.empty()) ++tally.culled;
    if (check.affected_area() == 0) {
      tally.false_boxes += !check.box.empty();
    } else {
      const double ratio = double(check.box.area()) / double(check.affected_area());
      ++tally.measured[t.kind];
      tally.looseness[t.kind] += ratio;
      tally.ratios.push_back(ratio);
    }
    if (check.violations && tally.violations == check.violations)
      UNSCOPED_INFO("first violation: trial " << k << " kind " << t.kind << " tile " << t.tile.i0 << "," << t.tile.j0
                                              << " box " << check.box.x0 << ".." << check.box.x1 << " x "
                                              << check.box.y0 << ".." << check.box.y1 << " written " << check.bx0
                                              << ".." << check.bx1 << " x " << check.by0 << ".." << check.by1);
  }
  return tally;
}

void report(const char* what, Tally& t, double seconds) {
  std::printf(
      "%s: %lld tiles, %lld locations checked, %lld violations (%lld against the box shrunk by 1); "
      "%lld culled, %lld boxes with nothing written on screen; %.1f s\n",
      what, (long long)t.tiles, (long long)t.checked, (long long)t.violations, (long long)t.tight_violations,
      (long long)t.culled, (long long)t.false_boxes, seconds);
  const char* kinds[4] = {"generic", "camera inside frustum", "grazing across hither", "sky"};
  for (int k = 0; k < 4; ++k)
    std::printf("  looseness (box area / area actually affected), %s: mean %.2f over %lld tiles\n", kinds[k],
                t.measured[k] ? t.looseness[k] / double(t.measured[k]) : 0.0, (long long)t.measured[k]);
  if (!t.ratios.empty()) {
    std::sort(t.ratios.begin(), t.ratios.end());
    std::printf("  looseness, all kinds: median %.2f, 90th percentile %.2f\n", t.ratios[t.ratios.size() / 2],
                t.ratios[t.ratios.size() * 9 / 10]);
  }
}

}  // namespace

TEST_CASE("ibrw box: conservative over a million random tiles and cameras (span ends)", "[ibrw][box]") {
  // The hard cases cycle: generic views, cameras inside the tile's frustum, cameras grazing it across
  // the hither plane, tiles with some or all samples at infinity. Tile sizes mix 16, 8 and 4 (the
  // property does not depend on the size; small tiles buy more cameras for the time).
  const auto start = std::chrono::steady_clock::now();
  Tally t = run_trials(20261213, 1000000, false, {16, 4, 8, 4});
  report("box property (span ends)", t,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  CHECK(t.checked > 10000000);
  CHECK(t.violations == 0);
  CHECK(t.tight_violations > 0);
}

TEST_CASE("ibrw box: conservative for every subsample of random 16x16 tiles", "[ibrw][box]") {
  const auto start = std::chrono::steady_clock::now();
  Tally t = run_trials(4242, 20000, true, {16});
  report("box property (every subsample)", t,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  CHECK(t.violations == 0);
}

TEST_CASE("ibrw box: a tile wholly behind the desired camera is culled", "[ibrw][box]") {
  DepthImage ref;
  ref.camera = Camera::look_at(64, 64, 90, {0, 0, 0}, {1, 0, 0});
  ref.color = Image(64, 64);
  ref.depth.assign(64 * 64, 5.f);
  const Camera des = Camera::look_at(64, 64, 90, {10, 0, 0}, {11, 0, 0});  // looking away, past the tile
  const KernelParams p;
  const TileFrustum f = tile_frustum(ref, {16, 16, 16}, p);
  CHECK_FALSE(f.empty());
  CHECK(f.d_min == Approx(0.2));
  CHECK(f.d_max == Approx(0.2));
  CHECK(frustum_box(f, WarpTransform::between(ref.camera, des, 2), p, 128, 128).empty());
  // Seen from the front, the same tile's box is where its corners project (an independent check).
  const Camera front = Camera::look_at(64, 64, 90, {-1, 0, 0}, {0, 0, 0});
  const WarpbufferBox b = frustum_box(f, WarpTransform::between(ref.camera, front, 2), p, 128, 128);
  const glm::dvec3 c0 = front.project(ref.camera.unproject(16.5, 16.5, 5)),
                   c1 = front.project(ref.camera.unproject(32.5, 32.5, 5));
  CHECK(b.x0 <= int(std::floor(2 * c0.x)));
  CHECK(b.x0 >= int(std::floor(2 * c0.x)) - 1);
  CHECK(b.x1 >= int(std::floor(2 * c1.x)) + 1);
  CHECK(b.x1 <= int(std::floor(2 * c1.x)) + 2);
}

TEST_CASE("ibrw box: looseness on a textured ground plane seen from a nearby camera", "[ibrw][box]") {
  // A realistic case beside the adversarial ones: every tile of a ground-plane reference image,
  // desired view a small step away; how much bigger the box is than what the tile really affects.
  const test::Scene scene = test::ground_plane();
  const DepthImage ref = test::render_analytic(scene, Camera::look_at(256, 192, 90, {0, 0, 3}, {3, 0, 0}), 0.5);
  const Camera des = Camera::look_at(256, 192, 70, {0.3, 0.2, 2.8}, {3.2, 0.3, 0});
  const KernelParams p;
  TileRasterizer r(p);
  const WarpTransform w = WarpTransform::between(ref.camera, des, p.supersampling);
  const int width = des.width() * 2, height = des.height() * 2;
  double sum = 0;
  int n = 0;
  std::int64_t bad = 0;
  for (int j0 = 0; j0 < ref.height(); j0 += 16)
    for (int i0 = 0; i0 < ref.width(); i0 += 16) {
      const TileCoord tile{i0, j0, 16};
      BoxCheck check;
      check.box = frustum_box(tile_frustum(ref, tile, p), w, p, width, height);
      check.width = width;
      check.height = height;
      r.warp(ref, tile, w);
      CheckSink sink{&check, -2, -2, width + 4, height + 4, true};
      r.rasterize(sink);
      bad += check.violations;
      if (check.affected_area() > 0 && check.box.x0 > 0 && check.box.y0 > 0 && check.box.x1 < width &&
          check.box.y1 < height) {  // wholly on screen: clipping does not flatter the ratio
        sum += double(check.box.area()) / double(check.affected_area());
        ++n;
      }
    }
  std::printf("ground plane, small view change: mean box area / area affected %.3f over %d tiles on screen\n", sum / n,
              n);
  CHECK(bad == 0);
  CHECK(n > 50);
  CHECK(sum / n < 2.0);
}
