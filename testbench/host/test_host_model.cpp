// The host along a small town's paths: split regions render the frame of whole ones, a cell
// transition is the peak of host-to-engine traffic, and rotation raises node-to-node traffic
// (the paper's appendix 2).
#include <catch2/catch.hpp>

#include <algorithm>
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
  host::FrameRenderer r(cfg, frame, 2);
  r.start();
  r.finish();
  return {r.image(), r.holes()};
}

}  // namespace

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
    const host::HostFrame fa = a.plan(cameras[k], static_cast<int>(k), true);
    const host::HostFrame fb = b.plan(cameras[k], static_cast<int>(k), true);
    for (const auto& node : fb.job.nodes)
      for (const auto& r : node.regions) quarters += r.quadrant >= 0;
    CHECK(fb.figures.predicted_imbalance <= fa.figures.predicted_imbalance);
    const Frame ra = render(whole, fa), rb = render(split, fb);
    REQUIRE(ra.image.rgb.size() == rb.image.rgb.size());
    CHECK(ra.holes == rb.holes);
    std::size_t differ = 0, differ_not_hole = 0;
    for (std::size_t p = 0; p < ra.image.rgb.size(); ++p)
      if (std::memcmp(&ra.image.rgb[p], &rb.image.rgb[p], sizeof(glm::vec3)) != 0) ++differ, differ_not_hole += !rb.holes[p];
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
    host_tiles.push_back(h.plan(cameras[k], static_cast<int>(k), false).figures.host_tiles);
    const auto c = town().cell_of(cameras[k].center());
    transition.push_back(k > 0 && c != cell);
    cell = c;
  }
  REQUIRE(std::count(transition.begin(), transition.end(), true) >= 1);
  // After the first frame (which loads everything), the busiest frame for AGP is a transition.
  const auto peak = static_cast<std::size_t>(std::max_element(host_tiles.begin() + 1, host_tiles.end()) - host_tiles.begin());
  std::string where;
  for (std::size_t k = 0; k < transition.size(); ++k)
    if (transition[k]) where += std::to_string(k) + ": " + std::to_string(host_tiles[k]) + " ";
  INFO("peak " << host_tiles[peak] << " tiles at frame " << peak << " of " << cameras.size() << "; transitions " << where);
  CHECK(transition[peak]);
}

TEST_CASE("host: a 90-degree-a-second rotation raises node-to-node traffic over the walk", "[host][traffic]") {
  auto mean_peer = [](const char* path) {
    const config::Config cfg = small_town(path);
    auto cameras = host::output_path(cfg, town());
    cameras.resize(std::min<std::size_t>(cameras.size(), 60));
    host::HostModel h(cfg, town());
    double sum = 0;
    for (std::size_t k = 0; k < cameras.size(); ++k) sum += double(h.plan(cameras[k], static_cast<int>(k), false).figures.peer_tiles);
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
    const host::HostFrame fa = a.plan(cameras[k], static_cast<int>(k), true);
    const host::HostFrame fb = b.plan(cameras[k], static_cast<int>(k), true);
    tiles_vfc += double(fa.figures.selected_tiles);
    tiles_oc += double(fb.figures.selected_tiles);
    const double db = ibrw::psnr(render(oc, fb).image, render(vfc, fa).image);
    INFO("frame " << k << ": " << fa.figures.selected_tiles << " -> " << fb.figures.selected_tiles << " tiles, PSNR of oc against vfc " << db << " dB");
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
    const host::HostFrame fa = a.plan(cameras[k], static_cast<int>(k), true);
    for (host::HostModel* other : {&b, &c}) {
      const host::HostFrame fb = other->plan(cameras[k], static_cast<int>(k), true);
      REQUIRE(fa.primitives.size() == fb.primitives.size());
      for (std::size_t p = 0; p < fa.primitives.size(); ++p) {
        INFO("frame " << k << ", primitive " << p);
        CHECK(fa.primitives[p].subsamples == fb.primitives[p].subsamples);
      }
      CHECK(fa.figures.subsamples == fb.figures.subsamples);
      CHECK(fa.figures.rendered_nowhere == fb.figures.rendered_nowhere);
      CHECK(fa.figures.predicted_imbalance == fb.figures.predicted_imbalance);
      for (std::size_t n = 0; n < fa.job.nodes.size(); ++n) {
        REQUIRE(fa.job.nodes[n].regions.size() == fb.job.nodes[n].regions.size());
        for (std::size_t r = 0; r < fa.job.nodes[n].regions.size(); ++r) {
          const auto &ta = fa.job.nodes[n].regions[r].tiles, &tb = fb.job.nodes[n].regions[r].tiles;
          REQUIRE(ta.size() == tb.size());
          for (std::size_t t = 0; t < ta.size(); ++t) CHECK(ta[t].subsamples == tb[t].subsamples);
        }
      }
    }
    subsamples += fa.figures.subsamples;
    most = std::max(most, fa.primitives.size());
  }
  CHECK(subsamples > 0);
  CHECK(most > 3 * 64);  // enough primitives that every thread takes some (64 a thread at least)
}
