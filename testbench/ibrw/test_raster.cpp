// Forward rasterization: interpolation factors, offsets, the z-test, disocclusion and n.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "box_check.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/warpbuffer.hpp"
#include "synthetic.hpp"

using namespace we::ibrw;
using we::ibrw::test::render_analytic;

namespace {

// Records every subsample (global position, rounded to the 16th the warpbuffer keeps) span by span.
struct RecordingSink : test::SinkExtent {
  struct Sub {
    double x, y;
    float z;
  };
  RecordingSink() : SinkExtent{-4096, -4096, 8192, 8192} {}
  std::vector<std::vector<Sub>> spans;
  template <bool, class Ch>
  void span(Ch p, const Ch& d, int n) {
    spans.emplace_back();
    for (int k = 0; k < n; ++k, p += d)
      spans.back().push_back(
          {ox + (p.x >> 16) + ((p.x >> 12) & 15) / 16.0, oy + (p.y >> 16) + ((p.y >> 12) & 15) / 16.0, p.z});
  }
  std::size_t count() const {
    std::size_t n = 0;
    for (auto& s : spans) n += s.size();
    return n;
  }
};

DepthImage flat_wall(int size, float z, glm::vec3 color = {0.5f, 0.5f, 0.5f}) {
  DepthImage im;
  im.camera = Camera::look_at(size, size, 90, {0, 0, 0}, {1, 0, 0});
  im.color = Image(size, size);
  for (auto& c : im.color.rgb) c = color;
  im.depth.assign(std::size_t(size) * size, z);
  return im;
}

}  // namespace

TEST_CASE("ibrw raster: identity warp at 2x2 makes 4 subsamples a sample, on pixel centres and midpoints",
          "[ibrw][raster]") {
  const DepthImage ref = flat_wall(64, 3.f);
  KernelParams p;
  TileRasterizer r(p);
  const TileWarpCounts c = r.warp(ref, {16, 16, 16}, WarpTransform::between(ref.camera, ref.camera, 2));
  CHECK(c.samples == 256);
  CHECK(c.subsamples == 4 * 256);
  RecordingSink sink;
  r.rasterize(sink);
  REQUIRE(sink.count() == 4 * 256);
  // Sample (i, j) is at locations (2i + 1, 2j + 1); the other three at +1 along u, v or both.
  for (auto& s : sink.spans)
    for (auto& sub : s) {
      CHECK(sub.x == std::floor(sub.x));
      CHECK(sub.y == std::floor(sub.y));
      CHECK(sub.x >= 33);
      CHECK(sub.x <= 33 + 31);
    }
}

TEST_CASE("ibrw raster: consecutive subsamples are at most one location apart, at their exact positions",
          "[ibrw][raster]") {
  // A magnifying, rotating view of a slanted wall: each quad's subsamples must be within a
  // location of the next along a row and of the one below, and each must sit where bilinear
  // interpolation of the corners (projected independently with Camera::project) puts it.
  DepthImage ref = flat_wall(64, 3.f);
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) ref.depth[std::size_t(j) * 64 + i] = float(3.0 + 0.01 * i + 0.005 * j);
  const Camera des = Camera::look_at(320, 240, 90, {0.8, 0.3, 0.2}, {3, -0.2, 0.1}, {0.1, 0.2, 1});
  KernelParams p;
  p.max_edge_locations = 32;
  TileRasterizer r(p);
  const TileCoord tile{24, 24, 16};
  const WarpTransform w = WarpTransform::between(ref.camera, des, 2);
  const TileWarpCounts counts = r.warp(ref, tile, w);
  RecordingSink sink;
  r.rasterize(sink);
  CHECK(std::int64_t(sink.count()) == counts.subsamples);
  const double n = double(counts.subsamples) / counts.samples;
  CHECK(n > 9);  // magnified: more than the identity's 4
  // Spans come quad by quad, nv spans of nu; walk quads in the same order.
  std::size_t span = 0;
  double worst_step = 0, worst_pos = 0;
  for (int b = 0; b < 16; ++b)
    for (int a = 0; a < 16; ++a) {
      const int i = tile.i0 + a, j = tile.j0 + b;
      auto corner = [&](int di, int dj) {
        const glm::dvec3 q = des.project(ref.camera.unproject(i + di + 0.5, j + dj + 0.5, ref.z(i + di, j + dj)));
        return glm::dvec2(2 * q.x, 2 * q.y);
      };
      const glm::dvec2 c00 = corner(0, 0), c10 = corner(1, 0), c01 = corner(0, 1), c11 = corner(1, 1);
      auto cheb = [](glm::dvec2 d) { return std::max(std::fabs(d.x), std::fabs(d.y)); };
      const int nu = int(std::ceil(std::max(cheb(c10 - c00), cheb(c11 - c01)) - 1e-6));
      const int nv = int(std::ceil(std::max(cheb(c01 - c00), cheb(c11 - c10)) - 1e-6));
      for (int l = 0; l < nv; ++l, ++span) {
        REQUIRE(span < sink.spans.size());
        REQUIRE(int(sink.spans[span].size()) == nu);
        for (int k = 0; k < nu; ++k) {
          const double s = double(k) / nu, t = double(l) / nv;
          const glm::dvec2 exact = (1 - t) * ((1 - s) * c00 + s * c10) + t * ((1 - s) * c01 + s * c11);
          const auto& sub = sink.spans[span][std::size_t(k)];
          worst_pos = std::max(worst_pos, cheb(glm::dvec2(sub.x, sub.y) - exact));
          if (k > 0) {
            const auto& prev = sink.spans[span][std::size_t(k - 1)];
            worst_step = std::max(worst_step, cheb(glm::dvec2(sub.x - prev.x, sub.y - prev.y)));
          }
          if (l > 0) {
            const auto& above = sink.spans[span - 1][std::size_t(k)];
            worst_step = std::max(worst_step, cheb(glm::dvec2(sub.x - above.x, sub.y - above.y)));
          }
        }
      }
    }
  CHECK(span == sink.spans.size());
  // One location, plus the 1/16 rounding of the kept offsets at each end.
  CHECK(worst_step <= 1.0 + 1.0 / 16 + 1e-9);
  // Rounding to the kept 16th, plus the fixed-point forward differences' drift (a few 1000ths).
  CHECK(worst_pos <= 1.0 / 32 + 1.0 / 256);
}

TEST_CASE("ibrw raster: foreground and background are not connected across a disocclusion", "[ibrw][raster]") {
  // Left half of the tile at depth 2, right half at depth 8; moving the camera left opens a gap
  // between them. No subsample may land in the gap on the tile's middle row.
  DepthImage ref = flat_wall(64, 8.f);
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 24; ++i) ref.depth[std::size_t(j) * 64 + i] = 2.f;
  const Camera des = Camera::look_at(64, 64, 90, {0, -0.5, 0}, {1, -0.5, 0});  // moving right: the near half moves left
  KernelParams p;
  TileRasterizer r(p);
  r.warp(ref, {16, 16, 16}, WarpTransform::between(ref.camera, des, 2));
  RecordingSink sink;
  r.rasterize(sink);
  // The foreground's last sample (i = 23) and the background's first (i = 24) on row j = 24.
  const double fg = 2 * des.project(ref.camera.unproject(23.5, 24.5, 2)).x;
  const double bg = 2 * des.project(ref.camera.unproject(24.5, 24.5, 8)).x;
  const double row_y = 2 * des.project(ref.camera.unproject(23.5, 24.5, 2)).y;
  REQUIRE(bg - fg > 4);  // a gap of several locations
  int in_gap = 0, on_row = 0;
  for (auto& s : sink.spans)
    for (auto& sub : s) {
      if (std::fabs(sub.y - row_y) > 0.5) continue;
      ++on_row;
      if (sub.x > fg + 0.5 && sub.x < bg - 0.5) ++in_gap;
    }
  CHECK(on_row > 0);
  CHECK(in_gap == 0);
  // Without the disocclusion test the gap would be bridged: the threshold is what keeps it open.
  KernelParams bridged = p;
  bridged.max_disparity_step = 1.0;
  TileRasterizer rb(bridged);
  rb.warp(ref, {16, 16, 16}, WarpTransform::between(ref.camera, des, 2));
  RecordingSink sink_b;
  rb.rasterize(sink_b);
  int bridged_in_gap = 0;
  for (auto& s : sink_b.spans)
    for (auto& sub : s)
      if (std::fabs(sub.y - row_y) <= 0.5 && sub.x > fg + 0.5 && sub.x < bg - 0.5) ++bridged_in_gap;
  CHECK(bridged_in_gap > 0);
}

TEST_CASE("ibrw raster: the z-test keeps the nearer surface whatever the order", "[ibrw][raster]") {
  const DepthImage near = flat_wall(64, 2.f, {1, 0, 0}), far = flat_wall(64, 5.f, {0, 0, 1});
  const WarpTransform w = WarpTransform::between(near.camera, near.camera, 2);
  KernelParams p;
  TileRasterizer r(p);
  const RegionLayout layout = RegionLayout::of(64, 64, p, 32, 32);
  Warpbuffer a, b;
  layout.prepare(a, 0, 0);
  layout.prepare(b, 0, 0);
  r.warp(near, {0, 0, 16}, w);
  r.rasterize(a);
  r.warp(far, {0, 0, 16}, w);
  r.rasterize(a);
  r.rasterize(b);
  r.warp(near, {0, 0, 16}, w);
  r.rasterize(b);
  int red = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      REQUIRE(a.payload(x, y) == b.payload(x, y));
      REQUIRE(a.inv_z(x, y) == b.inv_z(x, y));
      if (!a.empty_at(x, y) && SubsamplePayload::color(a.payload(x, y)).r == 1.f) ++red;
    }
  CHECK(red > 30 * 30);
}

TEST_CASE("ibrw raster: a tile lands identically in every region it meets", "[ibrw][raster]") {
  // Rasterize one tile into four small regions and into one big warpbuffer: every location agrees.
  const test::Scene scene = test::ground_plane();
  const Camera cam = Camera::look_at(64, 64, 80, {0, 0, 2}, {3, 0, 0});
  const DepthImage ref = render_analytic(scene, cam, 3.0);
  const Camera des = Camera::look_at(64, 64, 60, {0.2, 0.1, 1.9}, {3, 0.2, 0});
  KernelParams p;
  TileRasterizer r(p);
  const WarpTransform w = WarpTransform::between(ref.camera, des, 2);
  const RegionLayout small = RegionLayout::of(64, 64, p, 8, 8), big = RegionLayout::of(64, 64, p, 64, 64);
  Warpbuffer whole;
  big.prepare(whole, 0, 0);
  r.warp(ref, {16, 32, 16}, w);
  r.rasterize(whole);
  std::int64_t arrivals = 0;
  for (int ry = 0; ry < small.rows(); ++ry)
    for (int rx = 0; rx < small.columns(); ++rx) {
      Warpbuffer part;
      small.prepare(part, rx, ry);
      r.rasterize(part);
      arrivals += part.arrivals();
      for (int y = 0; y < part.height(); ++y)
        for (int x = 0; x < part.width(); ++x) {
          const int gx = part.x0() + x - whole.x0(), gy = part.y0() + y - whole.y0();
          REQUIRE(part.inv_z(x, y) == whole.inv_z(gx, gy));
          if (!part.empty_at(x, y)) REQUIRE(part.payload(x, y) == whole.payload(gx, gy));
        }
    }
  CHECK(arrivals == whole.arrivals());
  CHECK(arrivals > 0);
}

TEST_CASE("ibrw raster: the splat baseline makes one subsample a sample", "[ibrw][raster]") {
  const DepthImage ref = flat_wall(64, 3.f);
  KernelParams p;
  p.reconstruction = Reconstruction::splat;
  TileRasterizer r(p);
  const Camera des = Camera::look_at(64, 64, 50, {0, 0, 0}, {1, 0, 0});
  const TileWarpCounts c = r.warp(ref, {16, 16, 16}, WarpTransform::between(ref.camera, des, 2));
  CHECK(c.samples == 256);
  CHECK(c.subsamples == 256);
}

TEST_CASE("ibrw raster: the warpbuffer does not depend on the order tiles arrive in", "[ibrw][raster]") {
  // Two references of the same wall from two cameras (equal depths where they meet) and a nearer
  // tile: every order of the three tiles gives the same warpbuffer, bit for bit.
  DepthImage a = flat_wall(64, 4.f, {1, 0, 0}), b = flat_wall(64, 4.f, {0, 1, 0}), c = flat_wall(64, 2.5f, {0, 0, 1});
  const Camera des = Camera::look_at(64, 64, 80, {0.2, 0.1, 0.05}, {1.2, 0.15, 0});
  KernelParams p;
  const RegionLayout layout = RegionLayout::of(64, 64, p, 64, 64);
  struct Item {
    const DepthImage* ref;
    TileCoord tile;
  };
  const Item items[3] = {{&a, {16, 16, 16}}, {&b, {16, 16, 16}}, {&c, {24, 24, 16}}};
  int order[3] = {0, 1, 2};
  Warpbuffer first;
  bool have_first = false;
  do {
    TileRasterizer r(p);
    Warpbuffer wb;
    layout.prepare(wb, 0, 0);
    for (int k : order) {
      r.warp(*items[k].ref, items[k].tile, WarpTransform::between(items[k].ref->camera, des, 2));
      r.rasterize(wb);
    }
    if (!have_first) {
      first = wb;
      have_first = true;
      continue;
    }
    for (int y = 0; y < wb.height(); ++y)
      for (int x = 0; x < wb.width(); ++x) {
        REQUIRE(wb.inv_z(x, y) == first.inv_z(x, y));
        REQUIRE(wb.payload(x, y) == first.payload(x, y));
      }
  } while (std::next_permutation(order, order + 3));
}

TEST_CASE("ibrw raster: the SIMD path leaves the reference's warpbuffer bit for bit, on every target",
          "[ibrw][raster]") {
  // Two references of one textured ground plane and of a two-depth step (several references on one
  // surface make ties and many lanes on one location), random desired cameras from minification to
  // 8x magnification, and region warpbuffers of odd sizes and offsets so that records straddle them.
  const test::Scene plane = test::ground_plane(), step = test::two_depth_step();
  const DepthImage refs[4] = {render_analytic(plane, Camera::look_at(96, 80, 80, {0, 0, 2}, {3, 0, 0}), 0.5),
                              render_analytic(plane, Camera::look_at(96, 80, 70, {0.3, 0.2, 2.1}, {3, 0.1, 0}), 0.5),
                              render_analytic(step, Camera::look_at(96, 80, 70, {0, 0, 0}, {1, 0, 0}), 0.5),
                              render_analytic(step, Camera::look_at(96, 80, 75, {0.1, 0.3, 0.1}, {1, 0.2, 0}), 0.5)};
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> U(-1, 1);
  KernelParams p;
  std::int64_t compared = 0, stored = 0;
  for (const SimdTarget& target : simd_targets()) {
    INFO("target " << target.name);
    for (int trial = 0; trial < 12; ++trial) {
      const int pair = trial % 2;  // the planes, or the steps
      const double fov = 70 / std::pow(8.0, 0.5 + 0.5 * U(rng));
      const glm::dvec3 eye = pair == 0 ? glm::dvec3(0.2 * U(rng), 0.2 * U(rng), 2 + 0.2 * U(rng))
                                       : glm::dvec3(0.1 * U(rng), 0.2 * U(rng), 0.1 * U(rng));
      const glm::dvec3 at = pair == 0 ? glm::dvec3(3, 0.3 * U(rng), 0) : glm::dvec3(1, 0.2 * U(rng), 0.1 * U(rng));
      const Camera des = Camera::look_at(72, 60, fov, eye, at);
      Warpbuffer ref_wb, simd_wb;
      const int x0 = int(40 * U(rng)) + 40, y0 = int(30 * U(rng)) + 30, w = 37 + trial, h = 29 + 2 * trial;
      ref_wb.reset(x0, y0, w, h);
      simd_wb.reset(x0, y0, w, h);
      TileRasterizer r(p);
      for (int k = 0; k < 2; ++k) {
        const DepthImage& ref = refs[2 * pair + k];
        const WarpTransform wt = WarpTransform::between(ref.camera, des, 2);
        for (int j0 = 0; j0 < ref.height(); j0 += 16)
          for (int i0 = 0; i0 < ref.width(); i0 += 16) {
            r.warp(ref, {i0, j0, 16}, wt);
            r.rasterize_reference(ref_wb);
            r.rasterize(simd_wb, target.name);
          }
      }
      REQUIRE(simd_wb.arrivals() == ref_wb.arrivals());
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          REQUIRE(std::memcmp(&ref_wb.inv_z_data()[ref_wb.index(x, y)], &simd_wb.inv_z_data()[simd_wb.index(x, y)],
                              sizeof(float)) == 0);
          REQUIRE(ref_wb.payload(x, y) == simd_wb.payload(x, y));
          stored += !ref_wb.empty_at(x, y);
        }
      compared += ref_wb.arrivals();
    }
  }
  std::printf("SIMD against scalar: %lld subsamples compared, %lld locations written, targets", (long long)compared,
              (long long)stored);
  for (const SimdTarget& t : simd_targets()) std::printf(" %s", t.name);
  std::printf("\n");
  CHECK(compared > 100000);
  CHECK(stored > 10000);
}

namespace {

// A reference image made to break the SIMD warp: smooth planes cut into 4x4 blocks of random depth
// (disocclusions), sky (+inf), depths the disparity rule drops (0, negative, NaN), depths so small
// that a desired camera nearby sees them behind its hither plane or beside it at |x| > 2^24, and
// colours outside [0, 1]; width and height not multiples of the tile (partial tiles).
DepthImage adversarial_image(std::mt19937& rng, int width, int height) {
  std::uniform_real_distribution<float> U(0, 1);
  DepthImage im;
  im.camera = Camera::look_at(width, height, 80, {0, 0, 0}, {1, 0, 0});
  im.color = Image(width, height);
  im.depth.assign(std::size_t(width) * height, 0.f);
  std::vector<float> block_depth(std::size_t((width + 3) / 4) * ((height + 3) / 4));
  for (float& z : block_depth) {
    const float r = U(rng);
    z = r < 0.08f   ? HUGE_VALF
        : r < 0.1f  ? 0.f
        : r < 0.11f ? -1.f
        : r < 0.12f ? std::nanf("")
        : r < 0.2f  ? 0.002f * (1 + U(rng))
        : r < 0.5f  ? 3 * (1 + U(rng))
                    : 0.f;  // 0 here: the smooth plane
  }
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const float block = block_depth[std::size_t(j / 4) * ((width + 3) / 4) + i / 4];
      const float plane = 1.5f + 0.02f * float(i) + 0.01f * float(j);
      im.depth[std::size_t(j) * width + i] = block != 0.f || (j / 4 + i / 4) % 7 == 0 ? block : plane;
      im.color.at(i, j) = {1.4f * U(rng) - 0.2f, U(rng), 1.2f * U(rng)};
    }
  return im;
}

// What compare_warps saw.
struct WarpComparison {
  std::int64_t records = 0, edge_records = 0, invalid = 0, far = 0, sky = 0, landed = 0, samples = 0;
};

// One tile warped (or counted) by a SIMD target and by the scalar reference: counts, landed
// regions, every footprint corner and every record field the same bit for bit.
void compare_warps(TileRasterizer& simd, TileRasterizer& scalar, const DepthImage& ref, const TileCoord& tile,
                   const WarpTransform& wt, const std::uint8_t* m, const RegionLayout& grid, bool set_up,
                   WarpComparison& st) {
  auto bits = [](auto u, auto v) { return std::memcmp(&u, &v, sizeof u) == 0; };
  std::vector<std::uint32_t> simd_regions, scalar_regions;
  const int i0 = tile.i0, j0 = tile.j0;
  const TileWarpCounts a =
      set_up ? simd.warp(ref, tile, wt, m, grid, simd_regions) : simd.count(ref, tile, wt, m, grid, simd_regions);
  const TileWarpCounts b = set_up ? scalar.warp(ref, tile, wt, m, grid, scalar_regions)
                                  : scalar.count(ref, tile, wt, m, grid, scalar_regions);
  REQUIRE(a.samples == b.samples);
  REQUIRE(a.subsamples == b.subsamples);
  REQUIRE(simd_regions == scalar_regions);
  st.samples += b.samples;
  st.landed += std::int64_t(scalar_regions.size());
  REQUIRE(simd.footprint_width() == scalar.footprint_width());
  REQUIRE(simd.footprint_height() == scalar.footprint_height());
  for (int bb = 0; bb < scalar.footprint_height(); ++bb)
    for (int aa = 0; aa < scalar.footprint_width(); ++aa) {
      const TileRasterizer::Corner x = simd.corner(aa, bb), y = scalar.corner(aa, bb);
      REQUIRE(x.valid == y.valid);
      st.sky += !std::isfinite(ref.z(i0 + aa, j0 + bb)) && y.valid;
      if (!y.valid) {
        ++st.invalid;
        continue;
      }
      REQUIRE((bits(x.x, y.x) && bits(x.y, y.y) && bits(x.inv_z, y.inv_z)));
      if (!set_up) continue;
      REQUIRE((x.channel[0] == y.channel[0] && x.channel[1] == y.channel[1] && x.channel[2] == y.channel[2]));
      st.far += std::max(std::fabs(y.x), std::fabs(y.y)) > double(1 << 24);
    }
  REQUIRE(simd.records() == scalar.records());
  const std::size_t n = simd.records(), cs = simd.record_capacity(), cr = scalar.record_capacity();
  for (int f = 0; f < soa::kIntFields; ++f)
    REQUIRE(std::memcmp(simd.record_ints() + f * cs, scalar.record_ints() + f * cr, n * 4) == 0);
  for (int f = 0; f < soa::kFloatFields; ++f)
    REQUIRE(std::memcmp(simd.record_floats() + f * cs, scalar.record_floats() + f * cr, n * 4) == 0);
  st.records += std::int64_t(n);
  for (std::size_t k = 0; k < n; ++k)
    st.edge_records += scalar.record_ints()[soa::kNv * cr + k] == 1 || scalar.record_ints()[soa::kNu * cr + k] == 1;
}

}  // namespace

TEST_CASE(
    "ibrw raster: the SIMD warp gives the reference's counts, footprint, regions and records bit for bit, on every "
    "target",
    "[ibrw][raster]") {
  // Textured planes, a two-depth step and adversarial images (above), random desired cameras from
  // minification to 8x magnification, behind the plane's horizon and among the samples (corners
  // behind the hither plane and far out), whole tiles, masked ones and partial ones at the image
  // edge, tiles of 8, 16 and 32 samples, forward and splat, warp() and count(): every count,
  // footprint corner, landed region and record field of every target's warp against the scalar
  // reference's, bit for bit.
  const test::Scene plane = test::ground_plane(), step = test::two_depth_step();
  std::mt19937 rng(20261214);
  const DepthImage refs[4] = {render_analytic(plane, Camera::look_at(96, 80, 80, {0, 0, 2}, {3, 0, 0}), 0.5),
                              render_analytic(step, Camera::look_at(96, 80, 70, {0, 0, 0}, {1, 0, 0}), 0.5),
                              adversarial_image(rng, 93, 71), adversarial_image(rng, 50, 37)};
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<std::uint8_t> thirds(32 * 32), noise(32 * 32);  // masks of tiles up to 32 x 32
  for (std::size_t k = 0; k < thirds.size(); ++k) {
    thirds[k] = k % 3 != 0;
    noise[k] = std::uint8_t(rng() % 2);
  }
  WarpComparison st;
  for (const SimdTarget& target : simd_targets()) {
    INFO("target " << target.name);
    for (int trial = 0; trial < 24; ++trial) {
      INFO("trial " << trial);
      KernelParams p;
      if (trial % 4 == 3) p.reconstruction = Reconstruction::splat;
      if (trial % 8 >= 4) p.hither = 1e-7;  // corners warp just in front of the camera: far out
      const DepthImage& ref = refs[trial % 4];
      const double fov = 70 / std::pow(8.0, 0.5 + 0.5 * U(rng));
      glm::dvec3 eye, at;
      if (trial % 4 == 0) {
        eye = {0.2 * U(rng), 0.2 * U(rng), 2 + 0.2 * U(rng)};
        at = {3, 0.3 * U(rng), 0.5 * U(rng)};
      } else {  // among the samples, looking anywhere (with the tiny hither, among the nearest ones)
        const double r = trial % 8 >= 4 ? 0.004 : 0.8;
        eye = {r + r * U(rng), r * U(rng), r * U(rng)};
        at = eye + glm::dvec3(U(rng), U(rng), 0.5 * U(rng));
      }
      const Camera des = Camera::look_at(72, 60, fov, eye, at);
      const WarpTransform wt = WarpTransform::between(ref.camera, des, 2);
      const RegionLayout grid{72, 60, 24, 16, 2, 0};  // 144 x 120 locations, 48 x 32 a region
      TileRasterizer simd(p), scalar(p);
      simd.set_warp_target(target.name);
      scalar.set_warp_target("reference");
      const int size = trial % 3 == 0 ? 16 : trial % 3 == 1 ? 8 : 32;  // tile sizes: another stride, other tails
      for (int j0 = 0; j0 < ref.height(); j0 += size)
        for (int i0 = 0; i0 < ref.width(); i0 += size)
          for (const std::uint8_t* m :
               {static_cast<const std::uint8_t*>(nullptr), static_cast<const std::uint8_t*>(thirds.data()),
                static_cast<const std::uint8_t*>(noise.data())})
            for (const bool set_up : {true, false}) {
              compare_warps(simd, scalar, ref, {i0, j0, size}, wt, m, grid, set_up, st);
            }
    }
  }
  std::printf(
      "SIMD warp against scalar: %lld samples, %lld records (%lld edges or points), %lld landed regions, "
      "%lld corners behind the hither plane, %lld far out, %lld sky\n",
      (long long)st.samples, (long long)st.records, (long long)st.edge_records, (long long)st.landed,
      (long long)st.invalid, (long long)st.far, (long long)st.sky);
  CHECK(st.records > 20000);
  CHECK(st.edge_records > 1000);
  CHECK(st.landed > 1000);
  CHECK(st.invalid > 1000);
  CHECK(st.sky > 1000);
  TileRasterizer r(KernelParams{});
  CHECK_THROWS_AS(r.set_warp_target("no such target"), std::invalid_argument);
}

TEST_CASE("ibrw raster: the SIMD warp drops far corners' records as the reference does, on every target",
          "[ibrw][raster]") {
  // A wall seen edge-on: the desired camera sits 1e-6 (desired view axis) before a row of wall
  // samples, half a unit off the wall, and looks along the wall, so that row warps to |y| far
  // beyond 2^24 locations while the rows above stay near. Records of far corners are not queued.
  const DepthImage ref = flat_wall(64, 3.f);
  WarpComparison st;
  for (const SimdTarget& target : simd_targets()) {
    INFO("target " << target.name);
    for (int row = 3; row < 64; row += 12) {
      KernelParams p;
      p.hither = 1e-8;
      const glm::dvec3 on_row = ref.camera.unproject(23.5, row + 0.5, 3.0);
      const glm::dvec3 forward = glm::normalize(glm::dvec3(1e-3, 0, 1)), base = on_row - glm::dvec3(0.5, 0, 0);
      const glm::dvec3 eye = base + (glm::dot(on_row - base, forward) - 1e-6) * forward;
      const Camera des = Camera::look_at(72, 60, 60, eye, eye + forward);
      const WarpTransform wt = WarpTransform::between(ref.camera, des, 2);
      TileRasterizer simd(p), scalar(p);
      simd.set_warp_target(target.name);
      scalar.set_warp_target("reference");
      for (int j0 = 0; j0 < ref.height(); j0 += 16)
        for (int i0 = 0; i0 < ref.width(); i0 += 16)
          compare_warps(simd, scalar, ref, {i0, j0, 16}, wt, nullptr, RegionLayout{72, 60, 24, 16, 2, 0}, true, st);
    }
  }
  std::printf("SIMD warp against scalar, far corners: %lld far out, %lld records\n", (long long)st.far,
              (long long)st.records);
  CHECK(st.far > 100);
  CHECK(st.records > 1000);
}

TEST_CASE("ibrw raster: the footprint alone and its summaries agree with the counting warp's corners",
          "[ibrw][raster]") {
  // footprint() (occlusion culling's warp) gives count()'s corners bit for bit on every target and
  // the reference; footprint_in_front, footprint_edges_within and least_inv_z agree with the
  // corners one by one, for tiles wholly in front, tiles partly off the image and a view whose
  // hither plane cuts the ground.
  const test::Scene scene = test::ground_plane();
  const DepthImage ref = render_analytic(scene, Camera::look_at(96, 80, 80, {0, 0, 2}, {3, 0, 0}), 0.5);
  KernelParams p;
  TileRasterizer r(p), counter(p);
  std::vector<const char*> targets{"reference"};
  for (const SimdTarget& t : simd_targets()) targets.push_back(t.name);
  int in_front = 0, behind = 0, long_edges = 0;
  for (const char* target : targets)
    for (const Camera& des : {Camera::look_at(100, 70, 60, {0.3, 0.1, 1.9}, {3, 0.2, 0}),
                              Camera::look_at(100, 70, 60, {2.5, 0, 0.05}, {3, 0, 0})}) {
      INFO("target " << target);
      r.set_warp_target(target);
      const WarpTransform w = WarpTransform::between(ref.camera, des, 2);
      for (int j0 = 0; j0 < ref.height(); j0 += 16)
        for (int i0 = 0; i0 < ref.width(); i0 += 16) {
          r.footprint(ref, TileCoord{i0, j0, 16}, w);
          counter.count(ref, TileCoord{i0, j0, 16}, w);
          const int fw = r.footprint_width(), fh = r.footprint_height();
          REQUIRE((fw == counter.footprint_width() && fh == counter.footprint_height()));
          for (int b = 0; b < fh; ++b)
            for (int a = 0; a < fw; ++a) {
              const auto x = r.corner(a, b), y = counter.corner(a, b);
              REQUIRE(x.valid == y.valid);
              if (y.valid) REQUIRE((x.x == y.x && x.y == y.y && x.inv_z == y.inv_z));
            }
          REQUIRE(fw == TileRasterizer::footprint_extent(16, ref.width(), i0));
          REQUIRE(fh == TileRasterizer::footprint_extent(16, ref.height(), j0));
          bool front = true;
          for (int b = 0; b < fh; ++b)
            for (int a = 0; a < fw; ++a) front &= r.corner(a, b).valid && r.corner(a, b).inv_z > 0;
          REQUIRE(r.footprint_in_front() == front);
          if (!front) {
            ++behind;
            continue;
          }
          ++in_front;
          double longest = 0;
          float least = r.corner(0, 0).inv_z;
          for (int b = 0; b < fh; ++b)
            for (int a = 0; a < fw; ++a) {
              const auto k = r.corner(a, b);
              least = std::min(least, k.inv_z);
              for (const auto& [da, db] : {std::pair{1, 0}, std::pair{0, 1}})
                if (a + da < fw && b + db < fh) {
                  const auto q = r.corner(a + da, b + db);
                  longest = std::max({longest, std::abs(q.x - k.x), std::abs(q.y - k.y)});
                }
            }
          REQUIRE(r.least_inv_z(0, 0, fw - 1, fh - 1) == least);
          for (int qb = 0; qb + 1 < fh; qb += 4)  // occlusion culling's quads, tails included
            for (int qa = 0; qa + 1 < fw; qa += 4) {
              const int a1 = std::min(qa + 4, fw - 1), b1 = std::min(qb + 4, fh - 1);
              float quad = r.corner(qa, qb).inv_z;
              for (int b = qb; b <= b1; ++b)
                for (int a = qa; a <= a1; ++a) quad = std::min(quad, r.corner(a, b).inv_z);
              REQUIRE(r.least_inv_z(qa, qb, a1, b1) == quad);
            }
          REQUIRE(r.footprint_edges_within(longest));
          REQUIRE_FALSE(r.footprint_edges_within(std::nextafter(longest, 0.0)));
          long_edges += !r.footprint_edges_within(p.max_edge_locations);
        }
    }
  CHECK(in_front > 10);
  CHECK(behind > 0);
  CHECK(long_edges > 0);
}

TEST_CASE("ibrw raster: one warp gives the counts and the regions the tile's samples land in", "[ibrw][raster]") {
  // Against a brute force over every region's rectangle (the host's error rule), for whole tiles
  // and half-masked ones, on a screen whose last column and row of regions are partial; count()
  // gives the same counts, regions and footprint and sets up nothing.
  const test::Scene scene = test::ground_plane();
  const DepthImage ref = render_analytic(scene, Camera::look_at(96, 80, 80, {0, 0, 2}, {3, 0, 0}), 0.5);
  const Camera des = Camera::look_at(100, 70, 60, {0.3, 0.1, 1.9}, {3, 0.2, 0});
  const WarpTransform w = WarpTransform::between(ref.camera, des, 2);
  const RegionLayout grid{100, 70, 24, 16, 2, 0};  // 200 x 140 locations, 48 x 32 a region
  KernelParams p;
  TileRasterizer once(p), plain(p), counter(p);
  std::vector<std::uint8_t> half(16 * 16);
  for (std::size_t k = 0; k < half.size(); ++k) half[k] = (k / 16 + k % 16) % 2;
  std::vector<std::uint32_t> regions, counted;
  int hits = 0;
  const std::uint8_t* const masks[2] = {nullptr, half.data()};
  for (const std::uint8_t* mask : masks)
    for (int j0 = 0; j0 < ref.height(); j0 += 16)
      for (int i0 = 0; i0 < ref.width(); i0 += 16) {
        const TileCoord tile{i0, j0, 16};
        const TileWarpCounts c = once.warp(ref, tile, w, mask, grid, regions);
        const TileWarpCounts d = plain.warp(ref, tile, w, mask);
        REQUIRE(c.samples == d.samples);
        REQUIRE(c.subsamples == d.subsamples);
        const TileWarpCounts e = counter.count(ref, tile, w, mask, grid, counted);
        REQUIRE(e.samples == d.samples);
        REQUIRE(e.subsamples == d.subsamples);
        REQUIRE(counted == regions);
        REQUIRE(counter.records() == 0);
        REQUIRE(counter.count(ref, tile, w, mask).subsamples == d.subsamples);
        for (int b = 0; b < plain.footprint_height(); ++b)
          for (int a = 0; a < plain.footprint_width(); ++a) {
            const auto &x = counter.corner(a, b), &y = plain.corner(a, b);
            REQUIRE(x.valid == y.valid);
            if (y.valid) REQUIRE((x.x == y.x && x.y == y.y && x.inv_z == y.inv_z));
          }
        std::vector<std::uint32_t> want;
        const int W = grid.width_locations(), H = grid.height_locations();  // regions RW x RH locations
        const int RW = grid.region_width * grid.supersampling, RH = grid.region_height * grid.supersampling;
        for (int ry = 0; ry * RH < H; ++ry)
          for (int rx = 0; rx * RW < W; ++rx) {
            const int x0 = rx * RW, x1 = std::min(x0 + RW, W);
            const int y0 = ry * RH, y1 = std::min(y0 + RH, H);
            bool lands = false;
            for (int b = 0; b < 16 && b + j0 < ref.height(); ++b)
              for (int a = 0; a < 16 && a + i0 < ref.width(); ++a) {
                if (mask && !mask[b * 16 + a]) continue;
                const WarpedPoint q =
                    warp_point(w, i0 + a + 0.5, j0 + b + 0.5, disparity_of(ref.z(i0 + a, j0 + b)), p.hither);
                lands |= q.valid && q.x >= x0 && q.x < x1 && q.y >= y0 && q.y < y1;
              }
            if (lands) want.push_back(std::uint32_t(ry * grid.columns() + rx));
          }
        REQUIRE(regions == want);
        hits += int(want.size());
      }
  CHECK(hits > 20);
}
