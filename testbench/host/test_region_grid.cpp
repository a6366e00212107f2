// Regions and binning: the paper's 6x4 VGA grid, box edges, and the analytic overlap on random boxes.
#include <catch2/catch.hpp>
#include <random>

#include "host/region_grid.hpp"

using namespace we::host;
using namespace we::contract;

namespace {
std::vector<int> overlapped(const RegionGrid& g, ScreenBox b) {
  std::vector<int> out;
  g.for_each_overlapped(b, [&](RegionId r) { out.push_back(r.value); });
  return out;
}
}  // namespace

TEST_CASE("region grid: VGA at 2x2 supersampling in 128x128-pixel regions is 6x4 (paper 3.2)", "[host][binning]") {
  const auto g = RegionGrid::from_config(we::config::Config());
  CHECK(g.width() == 1440);
  CHECK(g.height() == 972);
  CHECK(g.columns() == 6);
  CHECK(g.rows() == 4);
  CHECK(g.region_width() == 256);
  const auto last = g.rect(RegionId(23));
  CHECK(last.x0 == 1280);
  CHECK(last.x1 == 1440);  // the last column is partial
  CHECK(last.y1 == 972);
}

TEST_CASE("region grid: a box covers the regions whose locations it touches, clipped to the screen",
          "[host][binning]") {
  const RegionGrid g(512, 512, 256, 256);
  CHECK(overlapped(g, {10, 10, 256, 20}) == std::vector<int>{0});  // ends exactly on the edge: exclusive
  CHECK(overlapped(g, {10, 10, 256.5, 20}) == std::vector<int>{0, 1});
  CHECK(overlapped(g, {-100, -100, 1000, 1000}) == std::vector<int>{0, 1, 2, 3});
  CHECK(overlapped(g, {300, 300, 301, 301}) == std::vector<int>{3});
  CHECK(overlapped(g, {600, 0, 700, 10}).empty());  // off screen
  CHECK(overlapped(g, {5, 5, 5, 50}).empty());      // empty box
}

TEST_CASE("binning: duplication of random boxes matches (1 + w/W)(1 + h/H) within 1%", "[host][binning]") {
  // Boxes are placed uniformly modulo the region size and never clipped, so the closed form is exact
  // in expectation (DESIGN.md 3).
  const int W = 256, H = 128;
  const RegionGrid g(64 * W, 64 * H, W, H);
  std::mt19937_64 rng(7);
  for (const auto& [w, h] : {std::pair{40.0, 30.0}, std::pair{200.0, 90.0}, std::pair{300.0, 250.0}}) {
    std::uniform_real_distribution<double> ux(0, g.width() - w - 1), uy(0, g.height() - h - 1);
    std::vector<ScreenBox> boxes;
    for (int i = 0; i < 200000; ++i) {
      const double x = ux(rng), y = uy(rng);
      boxes.push_back({x, y, x + w, y + h});
    }
    const Bins bins = bin_tiles(g, boxes);
    const double expected = (1 + w / W) * (1 + h / H);
    INFO("box " << w << "x" << h << ": measured " << bins.overlap_factor() << ", closed form " << expected);
    CHECK(bins.distinct_tiles == boxes.size());
    CHECK(bins.overlap_factor() == Approx(expected).epsilon(0.01));
  }
}

TEST_CASE("binning: overlap factor counts tiles in all bins over distinct tiles", "[host][binning]") {
  const RegionGrid g(512, 256, 256, 256);
  const Bins b = bin_tiles(g, {{0, 0, 10, 10}, {250, 0, 260, 10}, {900, 0, 910, 10}});
  CHECK(b.binned_tiles == 3);
  CHECK(b.distinct_tiles == 2);  // the third is off screen
  CHECK(b.overlap_factor() == Approx(1.5));
  CHECK(b.tiles[1] == std::vector<std::uint32_t>{1});
  CHECK(bin_tiles(g, {}).overlap_factor() == 1.0);
}
