// The golden renderer against analytically ray-cast ground truth: identity, small view changes,
// forward rasterization against the splat baseline, and byte-for-byte determinism.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>

#include "model/ibrw/metrics.hpp"
#include "model/ibrw/render.hpp"
#include "synthetic.hpp"

using namespace we::ibrw;
using we::ibrw::test::render_analytic;

namespace {

// A ground plane seen from 3 units up, looking 45 degrees down: all ground, texture features of
// a few pixels (texture period 0.5 units: the reference resolves it, barely, at the far edge).
constexpr double kPeriod = 0.5;
const glm::dvec3 kEye{0, 0, 3}, kTarget{3, 0, 0};

Camera reference_camera(double fov = 90) { return Camera::look_at(256, 192, fov, kEye, kTarget); }

RenderResult render(const DepthImage& ref, const Camera& des, Reconstruction mode = Reconstruction::forward,
                    int threads = 1) {
  RenderParams p;
  p.kernel.reconstruction = mode;
  p.region_width = 64;  // several regions, so region borders are exercised
  p.region_height = 64;
  p.threads = threads;
  return render_golden({&ref}, des, p);
}

void report(const char* what, const RenderResult& r, const Image& truth) {
  std::printf("%s: PSNR %.2f dB, SSIM %.4f, holes %.4f%%, samples %lld, subsamples %lld, n %.2f\n", what,
              psnr(r.image, truth), ssim(r.image, truth), 100 * r.stats.hole_fraction, (long long)r.stats.samples,
              (long long)r.stats.subsamples, r.stats.n);
}

}  // namespace

TEST_CASE("ibrw render: identity warp reproduces the reference image (>= 45 dB)", "[ibrw][render]") {
  const test::Scene scene = test::ground_plane();
  const DepthImage ref = render_analytic(scene, reference_camera(70), kPeriod);
  const RenderResult r = render(ref, ref.camera);
  report("identity, ground plane", r, ref.color);
  CHECK(psnr(r.image, ref.color) >= 45);
  CHECK(r.stats.n == Approx(4).margin(0.2));  // 2 x 2 a sample, fewer on the image's last row and column
  CHECK(r.stats.hole_pixels == 0);

  const test::Scene step = test::two_depth_step();
  const DepthImage ref2 = render_analytic(step, Camera::look_at(256, 192, 70, {0, 0, 0}, {1, 0, 0}), kPeriod);
  const RenderResult r2 = render(ref2, ref2.camera);
  report("identity, two-depth step", r2, ref2.color);
  CHECK(psnr(r2.image, ref2.color) >= 45);
}

TEST_CASE("ibrw render: a small view change stays above 35 dB against ground truth", "[ibrw][render]") {
  const test::Scene scene = test::ground_plane();
  // The reference sees a little wider than the desired view, so the desired view has nothing new.
  const DepthImage ref = render_analytic(scene, reference_camera(85), kPeriod);
  const Camera des = Camera::look_at(256, 192, 70, kEye + glm::dvec3(0.15, -0.2, 0.1), kTarget + glm::dvec3(0, 0.3, 0));
  const Image truth = render_analytic(scene, des, kPeriod).color;
  const RenderResult fwd = render(ref, des);
  report("small view change, ground plane, forward", fwd, truth);
  CHECK(psnr(fwd.image, truth) >= 35);
  CHECK(ssim(fwd.image, truth) > 0.95);
}

TEST_CASE("ibrw render: forward rasterization beats the splat baseline", "[ibrw][render]") {
  const test::Scene scene = test::ground_plane();
  const DepthImage ref = render_analytic(scene, reference_camera(100), kPeriod);
  // Closer and zoomed in: the reference is magnified, so splats leave gaps that forward
  // rasterization fills by interpolation.
  for (double zoom : {1.0, 1.3, 2.0}) {
    const Camera des = Camera::look_at(256, 192, 70 / zoom, kEye + glm::dvec3(0.3, 0.1, -0.4), kTarget);
    const Image truth = render_analytic(scene, des, kPeriod).color;
    const RenderResult fwd = render(ref, des), splat = render(ref, des, Reconstruction::splat);
    char what[64];
    std::snprintf(what, sizeof what, "zoom %.1f, forward", zoom);
    report(what, fwd, truth);
    std::snprintf(what, sizeof what, "zoom %.1f, splat", zoom);
    report(what, splat, truth);
    CHECK(psnr(fwd.image, truth) > psnr(splat.image, truth));
    CHECK(fwd.stats.hole_fraction <= splat.stats.hole_fraction);
  }
}

TEST_CASE("ibrw render: a disocclusion behind a step leaves holes, not a bridge", "[ibrw][render]") {
  const test::Scene step = test::two_depth_step();
  const DepthImage ref = render_analytic(step, Camera::look_at(256, 192, 90, {0, 0, 0}, {1, 0, 0}), kPeriod);
  const Camera des = Camera::look_at(256, 192, 70, {0.3, -0.4, 0.1}, {1.3, -0.4, 0.1});
  const Image truth = render_analytic(step, des, kPeriod).color;
  const RenderResult fwd = render(ref, des);
  report("two-depth step, sideways", fwd, truth);
  CHECK(fwd.stats.hole_pixels > 0);  // the background the near wall hid in the reference
  CHECK(psnr(fwd.image, truth) > 25);
}

TEST_CASE("ibrw render: deterministic byte for byte, whatever the thread count", "[ibrw][render]") {
  const test::Scene step = test::two_depth_step();
  const DepthImage ref = render_analytic(step, Camera::look_at(200, 150, 90, {0, 0, 0}, {1, 0, 0}), kPeriod);
  const Camera des = Camera::look_at(190, 140, 70, {0.3, -0.2, 0.1}, {1.3, -0.3, 0.2});
  const RenderResult a = render(ref, des), b = render(ref, des), c = render(ref, des, Reconstruction::forward, 2);
  REQUIRE(a.image.rgb.size() == b.image.rgb.size());
  CHECK(std::memcmp(a.image.rgb.data(), b.image.rgb.data(), a.image.rgb.size() * sizeof(glm::vec3)) == 0);
  CHECK(std::memcmp(a.image.rgb.data(), c.image.rgb.data(), a.image.rgb.size() * sizeof(glm::vec3)) == 0);
  CHECK(a.holes == c.holes);
  CHECK(a.stats.subsamples == c.stats.subsamples);
  CHECK(a.stats.arrivals == c.stats.arrivals);
}

TEST_CASE("ibrw render: rendering tile segments (VFCTS) gives the same image", "[ibrw][render]") {
  // Every owned sample belongs to one segment and draws the same quads, and the warpbuffer does not
  // depend on arrival order, so the image is the same byte for byte; segments whose box is off the
  // image are culled, so fewer samples are warped (the point of VFCTS).
  const test::Scene step = test::two_depth_step();
  const DepthImage ref = render_analytic(step, Camera::look_at(256, 192, 90, {0, 0, 0}, {1, 0, 0}), kPeriod);
  const Camera des = Camera::look_at(256, 192, 70, {0.3, -0.4, 0.1}, {1.3, -0.4, 0.1});
  RenderParams p;
  p.region_width = p.region_height = 64;
  const RenderResult whole = render_golden({&ref}, des, p);
  p.segments = true;
  const RenderResult segs = render_golden({&ref}, des, p);
  std::printf("two-depth step: %lld tiles in %lld bin entries; %lld segments in %lld bin entries\n",
              (long long)whole.stats.primitives, (long long)whole.stats.bin_entries, (long long)segs.stats.primitives,
              (long long)segs.stats.bin_entries);
  CHECK(segs.stats.primitives > whole.stats.primitives);
  CHECK(segs.stats.samples <= whole.stats.samples);
  CHECK(segs.stats.subsamples <= whole.stats.subsamples);
  CHECK(std::memcmp(segs.image.rgb.data(), whole.image.rgb.data(), whole.image.rgb.size() * sizeof(glm::vec3)) == 0);
}

TEST_CASE("ibrw render: a second reference image fills the disocclusion of the first", "[ibrw][render]") {
  const test::Scene step = test::two_depth_step();
  const DepthImage left = render_analytic(step, Camera::look_at(256, 192, 90, {0, 0.5, 0}, {1, 0.5, 0}), kPeriod);
  const DepthImage right = render_analytic(step, Camera::look_at(256, 192, 90, {0, -0.8, 0}, {1, -0.8, 0}), kPeriod);
  const Camera des = Camera::look_at(256, 192, 70, {0.3, -0.3, 0.1}, {1.3, -0.3, 0.1});
  const Image truth = render_analytic(step, des, kPeriod).color;
  RenderParams p;
  const std::vector<const DepthImage*> refs{&left, &right};
  const RenderResult one = render_golden({&left}, des, p), both = render_golden(refs, des, p);
  report("two-depth step, one reference", one, truth);
  report("two-depth step, two references", both, truth);
  CHECK(one.stats.hole_pixels > 0);
  CHECK(both.stats.hole_fraction < 0.2 * one.stats.hole_fraction);
  CHECK(psnr(both.image, truth) > psnr(one.image, truth));

  // Both images' tile segments, pre-transformed on one thread or split over two: the frame of whole
  // tiles, byte for byte (a segment must keep its own image's mask).
  const auto same = [&](const RenderResult& r) {
    return std::memcmp(r.image.rgb.data(), both.image.rgb.data(), both.image.rgb.size() * sizeof(glm::vec3)) == 0;
  };
  p.segments = true;
  CHECK(same(render_golden(refs, des, p)));
  p.threads = 2;
  CHECK(same(render_golden(refs, des, p)));
}

TEST_CASE("ibrw render: references prepared once render every frame as a one-off render does", "[ibrw][render]") {
  // Retained mode: the tiles' frusta and segment masks are made once an image (on one or two
  // threads) and reused for desired cameras on either side; each frame must be the one-off
  // render's byte for byte, stats included. References prepared for other parameters are refused.
  const test::Scene step = test::two_depth_step();
  const DepthImage left = render_analytic(step, Camera::look_at(256, 192, 90, {0, 0.5, 0}, {1, 0.5, 0}), kPeriod);
  const DepthImage right = render_analytic(step, Camera::look_at(256, 192, 90, {0, -0.8, 0}, {1, -0.8, 0}), kPeriod);
  const std::vector<const DepthImage*> refs{&left, &right};
  const Camera cams[] = {Camera::look_at(256, 192, 70, {0.3, -0.3, 0.1}, {1.3, -0.3, 0.1}),
                         Camera::look_at(256, 192, 70, {0.2, 0.6, -0.1}, {1.2, 0.4, 0.0})};
  for (const bool segments : {false, true}) {
    RenderParams p;
    p.region_width = p.region_height = 64;
    p.segments = segments;
    for (const int threads : {1, 2}) {
      p.threads = threads;
      const std::vector<ReferenceTiles> prepared = prepare_references(refs, p);
      REQUIRE(prepared.size() == 2);
      CHECK(&prepared[1].image() == &right);
      const std::vector<const ReferenceTiles*> ptrs{&prepared[0], &prepared[1]};
      for (const Camera& des : cams) {
        const RenderResult once = render_golden(refs, des, p), kept = render_golden(ptrs, des, p);
        CHECK(std::memcmp(kept.image.rgb.data(), once.image.rgb.data(), once.image.rgb.size() * sizeof(glm::vec3)) ==
              0);
        CHECK(kept.holes == once.holes);
        CHECK(kept.stats.primitives == once.stats.primitives);
        CHECK(kept.stats.bin_entries == once.stats.bin_entries);
        CHECK(kept.stats.subsamples == once.stats.subsamples);
        CHECK(kept.stats.arrivals == once.stats.arrivals);
      }
    }
    RenderParams other = p;
    other.segments = !segments;
    const ReferenceTiles l(left, p);
    CHECK(l.prepared_for(p));
    CHECK_FALSE(l.prepared_for(other));
    CHECK_THROWS_AS(render_golden(std::vector<const ReferenceTiles*>{&l}, cams[0], other), std::invalid_argument);
  }
}

TEST_CASE("ibrw render: a view across the six faces of a cube panorama", "[ibrw][render]") {
  // References are the six 90-degree faces around one centre; the desired view, a step away,
  // looks across face edges (down and to the side), so tiles of three faces meet in it. Faces of
  // 320 samples a side sample at least at the output's rate (as the paper's panoramas do); at 192
  // they undersample this view's texture and the loss is sampling, not the kernels (about 34 dB).
  const test::Scene scene = test::ground_plane();
  const glm::dvec3 c{0, 0, 2};
  std::vector<DepthImage> faces;
  for (CubeFace f : kCubeFaces) faces.push_back(render_analytic(scene, cube_face_camera(320, f, c), kPeriod));
  std::vector<const DepthImage*> refs;
  for (const auto& f : faces) refs.push_back(&f);
  const Camera des = Camera::look_at(200, 150, 70, c + glm::dvec3(0.1, 0.1, -0.1), c + glm::dvec3(1, 1, -1.2));
  const Image truth = render_analytic(scene, des, kPeriod).color;
  RenderParams p;
  p.region_width = p.region_height = 64;
  const RenderResult r = render_golden(refs, des, p);
  report("cube panorama, across face edges", r, truth);
  CHECK(psnr(r.image, truth) >= 35);
  CHECK(r.stats.hole_fraction < 0.001);
}
