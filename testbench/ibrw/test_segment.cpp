// Tile segmentation: separate surfaces become separate segments whose boxes are smaller than the
// tile's and still hold everything each segment writes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "box_check.hpp"
#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/segment.hpp"

using namespace we::ibrw;

namespace {

DepthImage wall(int size, float z) {
  DepthImage im;
  im.camera = Camera::look_at(size, size, 90, {0, 0, 0}, {1, 0, 0});
  im.color = Image(size, size);
  im.depth.assign(std::size_t(size) * size, z);
  return im;
}

// Rasterizes `mask` of the tile into a checking sink against `box`; returns the violations.
std::int64_t violations(TileRasterizer& r, const DepthImage& ref, const TileCoord& tile, const Camera& des,
                        const KernelParams& p, const WarpbufferBox& box, const std::uint8_t* mask) {
  test::BoxCheck check;
  check.box = box;
  check.guard = p.guard();
  check.width = des.width() * p.supersampling;
  check.height = des.height() * p.supersampling;
  r.warp(ref, tile, WarpTransform::between(ref.camera, des, p.supersampling), mask);
  test::CheckSink sink{&check, -8, -8, check.width + 16, check.height + 16, true};
  r.rasterize(sink);
  return check.violations;
}

// Locations covered by the union of boxes (what the binner sees), on a width x height image.
std::int64_t union_area(const std::vector<WarpbufferBox>& boxes, int width, int height) {
  std::vector<std::uint8_t> covered(std::size_t(width) * height, 0);
  for (const auto& b : boxes)
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) covered[std::size_t(y) * width + x] = 1;
  std::int64_t n = 0;
  for (auto c : covered) n += c;
  return n;
}

bool inside(const WarpbufferBox& b, const WarpbufferBox& outer) {
  return b.empty() || (b.x0 >= outer.x0 && b.x1 <= outer.x1 && b.y0 >= outer.y0 && b.y1 <= outer.y1);
}

}  // namespace

TEST_CASE("ibrw segment: one surface is one segment, masks partition the tile, at most 8", "[ibrw][segment]") {
  KernelParams p;
  DepthImage ref = wall(64, 4.f);
  const TileCoord tile{16, 16, 16};
  auto segs = segment_tile(ref, tile, p);
  REQUIRE(segs.size() == 1);
  CHECK(segs[0].samples == 256);
  // Twelve depth levels far apart: capped at 8 segments that still cover every sample once.
  for (int b = 0; b < 16; ++b)
    for (int a = 0; a < 16; ++a) ref.depth[std::size_t(16 + b) * 64 + 16 + a] = float(std::pow(1.5, (a + 3 * b) % 12));
  segs = segment_tile(ref, tile, p);
  CHECK(segs.size() == 8);
  std::vector<int> cover(256, 0);
  for (const auto& s : segs)
    for (int k = 0; k < 256; ++k) cover[std::size_t(k)] += s.mask[std::size_t(k)];
  for (int c : cover) CHECK(c == 1);
  // Nearest first.
  for (std::size_t k = 1; k < segs.size(); ++k) CHECK(segs[k].frustum.d_max < segs[k - 1].frustum.d_min);
}

TEST_CASE("ibrw segment: a two-depth tile splits in two with boxes whose union is smaller, and conservative",
          "[ibrw][segment]") {
  KernelParams p;
  TileRasterizer r(p);
  DepthImage ref = wall(64, 20.f);
  const TileCoord tile{16, 16, 16};
  for (int b = 0; b < 16; ++b)
    for (int a = 0; a < 16; ++a)
      if (a + b < 14) ref.depth[std::size_t(16 + b) * 64 + 16 + a] = 2.f;
  const auto segs = segment_tile(ref, tile, p);
  REQUIRE(segs.size() == 2);
  const Camera des = Camera::look_at(160, 120, 70, {-1.0, -1.5, 0.4}, {3, 0.3, 0});
  const WarpTransform w = WarpTransform::between(ref.camera, des, p.supersampling);
  const WarpbufferBox whole = frustum_box(tile_frustum(ref, tile, p), w, p, 320, 240);
  std::vector<WarpbufferBox> boxes;
  for (const auto& s : segs) {
    const WarpbufferBox b = frustum_box(s.frustum, w, p, 320, 240);
    std::printf("two-depth tile: segment of %d samples, box area %lld (whole tile %lld)\n", s.samples,
                (long long)b.area(), (long long)whole.area());
    CHECK(b.area() < whole.area());
    CHECK(inside(b, whole));
    CHECK(violations(r, ref, tile, des, p, b, s.mask.data()) == 0);
    boxes.push_back(b);
  }
  CHECK(union_area(boxes, 320, 240) < whole.area());
}

TEST_CASE("ibrw segment: random two-depth tiles, segment boxes conservative, their union smaller", "[ibrw][segment]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> U(0, 1);
  KernelParams p;
  TileRasterizer r(p);
  DepthImage ref = wall(64, 1.f);
  std::int64_t total_violations = 0, shrunk = 0, trials = 0, outside = 0;
  double ratio = 0;
  for (int k = 0; k < 2000; ++k) {
    const double z_near = 0.5 + 5 * U(rng), z_far = z_near * (2 + 10 * U(rng));
    const double cut = U(rng) * 24, slope = U(rng) * 2 - 1;
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const double zn = z_near * (1 + 0.02 * (i - 16) * U(rng) * 0.1);
        ref.depth[std::size_t(j) * 64 + i] = float(i - 16 + slope * (j - 16) < cut ? zn : z_far);
      }
    const glm::dvec3 eye{U(rng) - 0.5, 2 * U(rng) - 1, U(rng) - 0.5};
    const Camera des = Camera::look_at(160, 120, 60 + 40 * U(rng), eye, {4, 2 * U(rng) - 1, U(rng) - 0.5});
    const TileCoord tile{16, 16, 16};
    const WarpTransform w = WarpTransform::between(ref.camera, des, p.supersampling);
    const WarpbufferBox whole = frustum_box(tile_frustum(ref, tile, p), w, p, 320, 240);
    const auto segs = segment_tile(ref, tile, p);
    if (segs.size() < 2 || whole.empty()) continue;
    ++trials;
    std::vector<WarpbufferBox> boxes;
    for (const auto& s : segs) {
      const WarpbufferBox b = frustum_box(s.frustum, w, p, 320, 240);
      boxes.push_back(b);
      outside += !inside(b, whole);
      if (!b.empty()) total_violations += violations(r, ref, tile, des, p, b, s.mask.data());
    }
    const std::int64_t area = union_area(boxes, 320, 240);
    shrunk += area < whole.area();
    ratio += double(area) / double(whole.area());
  }
  std::printf(
      "random two-depth tiles: %lld trials, union of segment boxes smaller on %lld, mean union / whole box %.3f\n",
      (long long)trials, (long long)shrunk, ratio / double(trials));
  CHECK(trials > 1000);
  CHECK(total_violations == 0);
  CHECK(outside == 0);  // a segment's box never exceeds its tile's
  CHECK(double(shrunk) > 0.9 * double(trials));
}

// A sample with no depth (NaN: an unmeasured range-finder pixel) is absent, not sky: in no segment,
// outside the tile's frustum, never warped; a tile of nothing but such samples has none of them.
TEST_CASE("ibrw segment: samples without depth are in no segment, frustum or warp", "[ibrw][segment]") {
  DepthImage im = wall(32, 3.f);
  for (int j = 0; j < 16; ++j)
    for (int i = 8; i < 16; ++i) im.depth[std::size_t(j) * 32 + i] = std::nanf("");  // the tile's right half
  const KernelParams p;
  const TileCoord tile{0, 0, 16};
  const auto segs = segment_tile(im, tile, p);
  REQUIRE(segs.size() == 1);
  CHECK(segs[0].samples == 128);
  const TileFrustum f = tile_frustum(im, tile, p);
  CHECK(f.u1 == 7.5);  // the left half's last column: the absent half and the next tile's apron are not in it
  CHECK(f.d_min == Approx(1 / 3.0));
  TileRasterizer r(p);
  CHECK(r.warp(im, tile, WarpTransform::between(im.camera, im.camera, p.supersampling)).samples == 128);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) im.depth[std::size_t(j) * 32 + i] = std::nanf("");
  CHECK(segment_tile(im, tile, p).empty());
  CHECK(tile_frustum(im, tile, p).empty());
}
