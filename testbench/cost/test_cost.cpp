// The closed forms against every number the paper prints for them (sections 1.2, 3.2, 3.3).
#include <catch2/catch.hpp>
#include <cmath>

#include "model/cost/cost.hpp"

using namespace we::cost;
using we::config::Config;

TEST_CASE("cost: MWarps/s table of section 1.2", "[cost][paper]") {
  const auto r = cost_report(Config(), 22000);
  REQUIRE(r.warping.size() == 3);
  // VGA, XVGA, HDTV at 30 and 60 Hz, two samples a pixel, the paper's rounded megapixels.
  const double paper[3][2] = {{18, 36}, {60, 120}, {120, 240}};
  for (int i = 0; i < 3; ++i) {
    INFO(r.warping[i].format);
    CHECK(r.warping[i].mwarps_30 == Approx(paper[i][0]));
    CHECK(r.warping[i].mwarps_60 == Approx(paper[i][1]));
  }
}

TEST_CASE("cost: warpbuffer GB/s table of section 1.2", "[cost][paper]") {
  const auto r = cost_report(Config(), 22000);
  const double paper[3][2] = {{2.88, 5.76}, {9.6, 19.2}, {19.2, 38.4}};
  for (int i = 0; i < 3; ++i) {
    INFO(r.warping[i].format);
    CHECK(r.warping[i].gbytes_30 == Approx(paper[i][0]));
    CHECK(r.warping[i].gbytes_60 == Approx(paper[i][1]));
  }
}

TEST_CASE("cost: tiles a frame through AGP, tile cache and ring (section 3.2)", "[cost][paper]") {
  const auto r = cost_report(Config(), 22000);
  auto find = [&](const std::string& prefix) {
    for (const auto& l : r.links)
      if (l.link.rfind(prefix, 0) == 0) return l;
    FAIL("no link " << prefix);
    return r.links.front();
  };
  // "at most 8 Ktiles per frame through an AGP2x 533 MB/s interface" at 30 Hz
  CHECK(std::floor(find("AGP 2x").tiles_at_30_hz / 1024) == 8);
  CHECK(r.tile_bytes == 2048);
  // "266 MB/s, which at 30 Hz (60 Hz) means about 2 (1) Ktiles / frame if half ... for the instructions"
  CHECK(std::round(find("tile cache").tiles_at_30_hz / 1024) == 2);
  CHECK(std::round(find("tile cache").tiles_at_60_hz / 1024) == 1);
  // "ring bandwidths of 8 to 64 Gb/s ... At 60Hz this translates into 8 to 64 Ktiles / frame"
  CHECK(std::round(find("ring 8 Gb/s").tiles_at_60_hz / 1024) == 8);
  CHECK(std::round(find("ring 64 Gb/s").tiles_at_60_hz / 1024) == 64);
  // AGP 4x doubles AGP 2x.
  CHECK(find("AGP 4x").tiles_at_30_hz == Approx(2 * find("AGP 2x").tiles_at_30_hz));
}

TEST_CASE("cost: 22 Ktiles on 32 nodes at 300 MHz is about 110 fps (section 3.3)", "[cost][paper]") {
  const auto r = cost_report(Config(), 22000);
  CHECK(r.cycles_per_tile == Approx(2000 + 8 * 256));  // "about 4 Kcycles" at n = 8
  bool found = false;
  for (const auto& f : r.frame_rates)
    if (f.nodes == 32) {
      found = true;
      CHECK(f.fps == Approx(110).epsilon(0.05));
    }
  CHECK(found);
}

TEST_CASE("cost: the closed forms follow the config", "[cost]") {
  Config c;
  c.set("agp.bandwidth=1066 MB/s");
  c.set("tile_cache.chips=4");
  c.set("nodes=7");
  const auto base = cost_report(Config(), 1000);
  const auto r = cost_report(c, 1000);
  CHECK(r.links[0].tiles_at_30_hz == Approx(2 * base.links[0].tiles_at_30_hz));
  CHECK(r.links[3].tiles_at_30_hz == Approx(4 * base.links[3].tiles_at_30_hz));
  bool has7 = false;
  for (const auto& f : r.frame_rates) has7 = has7 || f.nodes == 7;
  CHECK(has7);
  CHECK(ideal_frame_rate(1000, 4048, 4, 300e6) == Approx(300e6 / (1000 * 4048 / 4.0)));
}
