// The host along a small town's paths: split regions render the frame of whole ones, a cell
// transition is the peak of host-to-engine traffic, and rotation raises node-to-node traffic
// (the paper's appendix 2).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>

#include "host/frame_renderer.hpp"
#include "host/host_model.hpp"
#include "model/ibrw/metrics.hpp"
#include "scenes/scene.hpp"

using namespace we;

namespace {

config::Config small_town(const char* path) {
  config::Config c;
  c.set("scene.name=town");
  c.set("scene.scale=0.1");
  c.set("output.resolution=200x136");
  c.set(std::string("scene.path=") + path);
  return c;
}

const scenes::Scene& town() {
  static const scenes::Scene s = scenes::Scene::open("town", 0.1);
  return s;
}

struct Frame {
  ibrw::Image image;
  std::vector<std::uint8_t> holes;
};

Frame render(const config::Config& cfg, const host::HostFrame& frame) {
  host::FrameRenderer r(cfg, 2);
  r.start(frame);
  r.finish();
  return {r.image(), r.holes()};
}

// The same primitives, counted figures and jobs.
void check_same_plan(const host::HostFrame& fa, const host::HostFrame& fb) {
  REQUIRE(fa.primitives.size() == fb.primitives.size());
  for (std::size_t p = 0; p < fa.primitives.size(); ++p) {
    INFO("primitive " << p);
    CHECK(fa.primitives[p].subsamples == fb.primitives[p].subsamples);
  }
  CHECK(fa.figures.samples == fb.figures.samples);
  CHECK(fa.figures.subsamples == fb.figures.subsamples);
  CHECK(fa.figures.binned == fb.figures.binned);
  CHECK(fa.figures.rendered_nowhere == fb.figures.rendered_nowhere);
  CHECK(fa.figures.error_percent == fb.figures.error_percent);
  CHECK(fa.figures.predicted_imbalance == fb.figures.predicted_imbalance);
  CHECK(fa.figures.host_tiles == fb.figures.host_tiles);
  CHECK(fa.figures.peer_tiles == fb.figures.peer_tiles);
  CHECK(fa.figures.cache_hits == fb.figures.cache_hits);
  CHECK(fa.job.regions == fb.job.regions);
  REQUIRE(fa.job.nodes.size() == fb.job.nodes.size());
  for (std::size_t n = 0; n < fa.job.nodes.size(); ++n) {
    REQUIRE(fa.job.nodes[n].regions.size() == fb.job.nodes[n].regions.size());
    CHECK(fa.job.nodes[n].deliveries.size() == fb.job.nodes[n].deliveries.size());
    for (std::size_t r = 0; r < fa.job.nodes[n].regions.size(); ++r) {
      const auto &ja = fa.job.nodes[n].regions[r], &jb = fb.job.nodes[n].regions[r];
      CHECK(ja.region.value == jb.region.value);
      CHECK(ja.quadrant == jb.quadrant);
      REQUIRE(ja.tiles.size() == jb.tiles.size());
      for (std::size_t t = 0; t < ja.tiles.size(); ++t) {
        CHECK(ja.tiles[t].primitive == jb.tiles[t].primitive);
        CHECK(ja.tiles[t].subsamples == jb.tiles[t].subsamples);
      }
    }
  }
}

}  // namespace

// At the image detail the host counts a frame from the renderer's first pass (every region
// rendered whole) instead of counting warps of its own: the plan and the figures are the
// counting warps', and the image is the one rendered from the finished plan's jobs alone (a split
// region's quadrants rendered over its whole render).
TEST_CASE("host: counting from the render's first pass plans and renders what the counting warps do",
          "[host][allocation][determinism]") {
  const char* allocation = GENERATE("static", "greedy", "quasi_static", "split");
  const char* mode = GENERATE("vfc", "vfcts");
  const int threads = GENERATE(1, 2);
  INFO(allocation << ", " << mode << ", " << threads << " threads");
  config::Config cfg = small_town("typ");
  cfg.set("region.width=64");
  cfg.set("region.height=64");
  cfg.set("nodes=8");
  cfg.set(std::string("host.allocation=") + allocation);
  cfg.set(std::string("host.mode=") + mode);
  cfg.set("sim.threads=" + std::to_string(threads));
  const auto cameras = host::output_path(cfg, town());
  host::HostModel a(cfg, town()), b(cfg, town());
  std::size_t nowhere = 0, quarters = 0;
  for (std::size_t k = 0; k < cameras.size(); k += cameras.size() / 4) {
    INFO("frame " << k);
    const host::HostFrame fa = a.plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted());
    host::FrameRenderer rb(cfg, threads);
    const host::HostFrame fb = b.plan(cameras[k], static_cast<int>(k), host::PlanDetail::rendered(rb));
    check_same_plan(fa, fb);
    rb.start(fb);
    rb.finish();
    host::FrameRenderer ra(cfg, threads);
    ra.start(fa);
    ra.finish();
    CHECK(std::memcmp(ra.image().rgb.data(), rb.image().rgb.data(), ra.image().rgb.size() * sizeof(glm::vec3)) == 0);
    CHECK(ra.holes() == rb.holes());
    CHECK(ra.hole_pixels() == rb.hole_pixels());
    nowhere += fb.figures.rendered_nowhere;
    for (const auto& node : fb.job.nodes)
      for (const auto& r : node.regions) quarters += r.quadrant >= 0;
  }
  CHECK(nowhere > 0);                                           // the error figure is not trivially zero
  if (std::string(allocation) == "split") CHECK(quarters > 0);  // the second pass rendered something
}

// Hole filling stays inside the piece a node reconstructs (reconstruct.hpp), so a filled hole on a
// quadrant's inner edge may differ; every other pixel is the same, bit for bit.
TEST_CASE("host: split regions render the frame whole regions do, but for holes on the cuts", "[host][allocation]") {
  config::Config whole = small_town("typ");
  whole.set("region.width=64");
  whole.set("region.height=64");
  whole.set("nodes=8");
  config::Config split = whole;
  split.set("host.allocation=split");
  whole.set("host.allocation=greedy");
  const auto cameras = host::output_path(whole, town());
  host::HostModel a(whole, town()), b(split, town());
  std::size_t quarters = 0;
  for (std::size_t k = 0; k < cameras.size(); k += cameras.size() / 4) {
    const host::HostFrame fa = a.plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted());
    const host::HostFrame fb = b.plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted());
    for (const auto& node : fb.job.nodes)
      for (const auto& r : node.regions) quarters += r.quadrant >= 0;
    CHECK(fb.figures.predicted_imbalance <= fa.figures.predicted_imbalance);
    const Frame ra = render(whole, fa), rb = render(split, fb);
    REQUIRE(ra.image.rgb.size() == rb.image.rgb.size());
    CHECK(ra.holes == rb.holes);
    std::size_t differ = 0, differ_not_hole = 0;
    for (std::size_t p = 0; p < ra.image.rgb.size(); ++p)
      if (std::memcmp(&ra.image.rgb[p], &rb.image.rgb[p], sizeof(glm::vec3)) != 0)
        ++differ, differ_not_hole += !rb.holes[p];
    INFO(differ << " pixels differ");
    CHECK(differ_not_hole == 0);
  }
  CHECK(quarters > 0);  // something was cut, so the comparison means something
}

TEST_CASE("host: a cell transition is the peak of host-to-engine traffic", "[host][traffic]") {
  const config::Config cfg = small_town("typ");
  const auto cameras = host::output_path(cfg, town());
  host::HostModel h(cfg, town());
  std::vector<std::size_t> host_tiles;
  std::vector<bool> transition;
  std::optional<std::size_t> cell;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    host_tiles.push_back(h.plan(cameras[k], static_cast<int>(k), host::PlanDetail::predicted()).figures.host_tiles);
    const auto c = town().cell_of(cameras[k].center());
    transition.push_back(k > 0 && c != cell);
    cell = c;
  }
  REQUIRE(std::count(transition.begin(), transition.end(), true) >= 1);
  // After the first frame (which loads everything), the busiest frame for AGP is a transition.
  const auto peak =
      static_cast<std::size_t>(std::max_element(host_tiles.begin() + 1, host_tiles.end()) - host_tiles.begin());
  std::string where;
  for (std::size_t k = 0; k < transition.size(); ++k)
    if (transition[k]) where += std::to_string(k) + ": " + std::to_string(host_tiles[k]) + " ";
  INFO("peak " << host_tiles[peak] << " tiles at frame " << peak << " of " << cameras.size() << "; transitions "
               << where);
  CHECK(transition[peak]);
}

TEST_CASE("host: a 90-degree-a-second rotation raises node-to-node traffic over the walk", "[host][traffic]") {
  auto mean_peer = [](const char* path) {
    const config::Config cfg = small_town(path);
    auto cameras = host::output_path(cfg, town());
    cameras.resize(std::min<std::size_t>(cameras.size(), 60));
    host::HostModel h(cfg, town());
    double sum = 0;
    for (std::size_t k = 0; k < cameras.size(); ++k)
      sum += double(h.plan(cameras[k], static_cast<int>(k), host::PlanDetail::predicted()).figures.peer_tiles);
    return sum / double(cameras.size());
  };
  const double typ = mean_peer("typ"), rot = mean_peer("rot");
  INFO("peer tiles a frame: typ " << typ << ", rot " << rot);
  CHECK(rot > typ);
}

TEST_CASE("host: oc selects far fewer tiles than vfc on the town, and its frames stay close", "[host][selection]") {
  // Reference images sampled at the output's rate (scale 1 is 720 pixels wide), as oc's sampling
  // arbitration assumes; the first cell's frames only.
  config::Config vfc;
  vfc.set("scene.name=town");
  vfc.set("scene.scale=0.25");
  vfc.set("output.resolution=180x122");
  config::Config oc = vfc;
  oc.set("host.mode=oc");
  const scenes::Scene scene = scenes::Scene::open("town", 0.25);
  const auto cameras = host::output_path(vfc, scene);
  host::HostModel a(vfc, scene), b(oc, scene);
  double tiles_vfc = 0, tiles_oc = 0;
  for (std::size_t k = 0; k < 30; k += 10) {
    REQUIRE(scene.cell_of(cameras[k].center()) == scene.cell_of(cameras[0].center()));
    const host::HostFrame fa = a.plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted());
    const host::HostFrame fb = b.plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted());
    tiles_vfc += double(fa.figures.selected_tiles);
    tiles_oc += double(fb.figures.selected_tiles);
    const double db = ibrw::psnr(render(oc, fb).image, render(vfc, fa).image);
    INFO("frame " << k << ": " << fa.figures.selected_tiles << " -> " << fb.figures.selected_tiles
                  << " tiles, PSNR of oc against vfc " << db << " dB");
    CHECK(db > 30);
  }
  // At this scale 0.62 (the full-size town: 0.40, host/README.md); vfcts alone selects all but a few.
  INFO("tiles vfc " << tiles_vfc << ", oc " << tiles_oc);
  CHECK(tiles_oc < 0.7 * tiles_vfc);
}

TEST_CASE("host: counting over 1, 2 and 3 threads gives the same primitives, figures and jobs", "[host][determinism]") {
  config::Config one = small_town("typ");
  one.set("host.mode=vfcts");  // segments: masked warps as well as whole tiles
  one.set("sim.threads=1");
  config::Config two = one, three = one;
  two.set("sim.threads=2");
  three.set("sim.threads=3");
  const auto cameras = host::output_path(one, town());
  host::HostModel a(one, town()), b(two, town()), c(three, town());
  std::int64_t subsamples = 0;
  std::size_t most = 0;
  for (std::size_t k = 0; k < cameras.size(); k += cameras.size() / 5) {
    const host::HostFrame fa = a.plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted());
    for (host::HostModel* other : {&b, &c}) {
      INFO("frame " << k);
      check_same_plan(fa, other->plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted()));
    }
    subsamples += fa.figures.subsamples;
    most = std::max(most, fa.primitives.size());
  }
  CHECK(subsamples > 0);
  CHECK(most > 3 * 64);  // enough primitives that every thread takes some (64 a thread at least)
}

// plan()'s steps called one at a time, at the start of the walk and past a cell transition: each
// leaves what it says, and together they make plan()'s frame.
TEST_CASE("host: plan's steps one at a time hold the cell, select, bin, count, allocate and make plan()'s jobs",
          "[host]") {
  const config::Config cfg = small_town("typ");
  const auto cameras = host::output_path(cfg, town());
  host::HostModel steps(cfg, town()), whole(cfg, town());
  const int nodes = static_cast<int>(cfg.integer("nodes"));
  for (const std::size_t k : {std::size_t(0), cameras.size() / 2, cameras.size() - 1}) {
    INFO("frame " << k);
    const ibrw::Camera& camera = cameras[k];
    host::HostFrame hf;
    hf.camera = camera;
    hf.job.frame = static_cast<int>(k);
    // 1. The images of the camera's cell.
    const std::vector<std::uint32_t> images = steps.hold_cell(camera);
    const std::vector<std::size_t> cell = town().images_for(camera.center());
    REQUIRE(!images.empty());
    CHECK(std::equal(images.begin(), images.end(), cell.begin(), cell.end()));
    // 2-3. Primitives, each with a box that meets the screen; distinct tiles numbered in order.
    const host::HostModel::Selection sel = steps.select(images, true, hf);
    REQUIRE(!sel.selected.empty());
    REQUIRE(sel.selected.size() == hf.primitives.size());
    REQUIRE(sel.boxes.size() == sel.selected.size());
    REQUIRE(sel.tile_of.size() == sel.selected.size());
    const host::RegionGrid& grid = steps.grid();
    for (std::size_t p = 0; p < sel.boxes.size(); ++p) {
      const host::ScreenBox& b = sel.boxes[p];
      REQUIRE_FALSE(b.empty());
      REQUIRE((b.x1 > 0 && b.y1 > 0 && b.x0 < grid.width() && b.y0 < grid.height()));
      REQUIRE(sel.tile_of[p] <= (p == 0 ? 0 : sel.tile_of[p - 1] + 1));
    }
    CHECK(sel.distinct_tiles == sel.tile_of.back() + 1);
    // 4. Every primitive in a bin; the figures are the bins'.
    host::HostModel::Binned binned = steps.bin(sel, hf);
    REQUIRE(binned.bins.tiles.size() == static_cast<std::size_t>(grid.regions()));
    std::size_t entries = 0;
    std::vector<int> bins_of(sel.selected.size(), 0);
    for (const auto& bin : binned.bins.tiles)
      for (std::uint32_t p : bin) ++entries, ++bins_of[p];
    CHECK(hf.figures.binned == entries);
    CHECK(std::count(bins_of.begin(), bins_of.end(), 0) == 0);
    CHECK(hf.figures.overlap == binned.bins.overlap_factor());
    CHECK(hf.figures.overlap >= 1.0);
    // Counting: every primitive's subsamples.
    steps.count(sel, host::PlanDetail::counted(), binned, hf);
    CHECK(hf.figures.subsamples > 0);
    // 5. Each region with a bin given to one node.
    const std::vector<host::WorkUnit> units = steps.allocate(binned, hf);
    std::vector<int> given(static_cast<std::size_t>(grid.regions()), 0);
    for (const host::WorkUnit& u : units) {
      REQUIRE((u.node.value >= 0 && u.node.value < nodes));
      ++given[static_cast<std::size_t>(u.region.value)];
    }
    for (int r = 0; r < grid.regions(); ++r)
      if (!binned.bins.tiles[static_cast<std::size_t>(r)].empty()) CHECK(given[static_cast<std::size_t>(r)] == 1);
    // 6-7. The jobs: what plan() makes of the same frame.
    steps.make_jobs(units, sel, binned, false, hf);
    check_same_plan(hf, whole.plan(camera, static_cast<int>(k), host::PlanDetail::counted()));
  }
}

// A real second camera's calibration (OpenCV's convention: pixel centres at integers) as the
// desired camera: its K is the calibration's with cx, cy moved half a pixel, and a point projects
// where that camera puts it.
TEST_CASE("host: output.intrinsics make the desired camera any pinhole, a known projection", "[host]") {
  config::Config cfg;
  cfg.set("output.resolution=64x48");
  cfg.set("output.intrinsics=40 36 28.5 20.5");
  cfg.validate();
  const ibrw::Camera path_camera(1, 1, {}, glm::dmat3(1.0), {0, 0, 0});  // OpenCV's: looking down +z
  ibrw::Camera c = host::output_camera(cfg, path_camera);
  CHECK(c.width() == 64);
  CHECK(c.height() == 48);
  CHECK(c.intrinsics().fx == 40);
  CHECK(c.intrinsics().fy == 36);
  const glm::dvec3 p = c.project({0.1, 0.2, 2});
  CHECK(p.x == Approx(40 * 0.05 + 29));  // 31: OpenCV's pixel 30.5, whose centre is at 31 in ours
  CHECK(p.y == Approx(36 * 0.1 + 21));
  CHECK(p.z == 2);
  cfg.set("output.convention=pixel_corner");
  c = host::output_camera(cfg, path_camera);
  CHECK(c.intrinsics().cx == 28.5);
  cfg.set("output.intrinsics=fov");  // the default: square pixels from output.fov, centred
  c = host::output_camera(cfg, path_camera);
  CHECK(c.intrinsics().cx == 32);
  CHECK(c.hfov_deg() == Approx(70));
  for (const char* bad : {"40 36 28.5", "40 36 28.5 20.5 1", "0 36 28.5 20.5", "40 36 nan 20.5", "wide"}) {
    cfg.set(std::string("output.intrinsics=") + bad);
    INFO(bad);
    CHECK_THROWS_WITH(cfg.validate(), Catch::Contains("--set: output.intrinsics: '") &&
                                          Catch::Contains("' is not four numbers with positive focal lengths; expected "
                                                          "'fx fy cx cy' in pixels, or fov"));
  }
}
