// The generators and Scene: known depths of the unit scenes, textured surfaces, the town's cells,
// the helicopter's images, the room's noise, laziness and the cache, ground truth.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/png_image.hpp"
#include "scenes/scene.hpp"
#include "test_util.hpp"

using namespace we;

namespace {

constexpr double kTiny = 0.05;  // 48 x 48 faces for VGA

bool same_pixels(const ibrw::DepthImage& a, const ibrw::DepthImage& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.color.rgb.data(), b.color.rgb.data(), a.color.rgb.size() * sizeof(glm::vec3)) == 0 &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0;
}

// Standard deviation of the luminance of pixels with a surface: a flat colour would give ~0.
double texture_spread(const ibrw::DepthImage& img) {
  double s = 0, s2 = 0;
  int n = 0;
  for (std::size_t p = 0; p < img.depth.size(); ++p)
    if (std::isfinite(img.depth[p])) {
      const double l = glm::dot(glm::dvec3(img.color.rgb[p]), glm::dvec3(0.3, 0.6, 0.1));
      s += l, s2 += l * l, ++n;
    }
  return n ? std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n))) : 0;
}

int sky_pixels(const ibrw::DepthImage& img) {
  int n = 0;
  for (float z : img.depth) n += std::isinf(z);
  return n;
}

}  // namespace

TEST_CASE("scenes: reference images sample at the output's rate", "[scenes][generators]") {
  scenes::test::TempDir dir;                          // a private cache: the user's may hold the town already
  CHECK(scenes::reference_size(1, 720, 70) == 1024);  // VGA at 70 degrees: 1K x 1K faces
  CHECK(scenes::reference_size(kTiny, 720, 70) == 48);
  CHECK(scenes::reference_size(0.001, 720, 70) == 16);
  const auto town = scenes::Scene::open("town", 1);
  CHECK(town.image_camera(0).width() == 1024);  // made lazily: nothing is ray cast here
  CHECK_FALSE(town.cached(0));
}

TEST_CASE("scenes: unit scenes have the depths their geometry says", "[scenes][generators]") {
  scenes::test::TempDir dir;
  SECTION("step: depth 3 on the left, 6 on the right") {
    const auto s = scenes::Scene::open("step", kTiny);
    const auto img = s.image(0);
    const int h = img->height(), w = img->width();
    CHECK(img->z(2, h / 2) == Approx(3).epsilon(1e-5));
    CHECK(img->z(w - 3, h / 2) == Approx(6).epsilon(1e-5));
    CHECK(img->z(w / 2 - 1, 0) == Approx(3).epsilon(1e-5));  // view-axis depth, not ray length
    CHECK(texture_spread(*img) > 0.03);
  }
  SECTION("plane: every pixel below the horizon on the plane z = 0") {
    const auto s = scenes::Scene::open("plane", kTiny);
    const auto img = s.image(0);
    for (int j = 0; j < img->height(); ++j)
      for (int i = 0; i < img->width(); ++i)
        if (std::isfinite(img->z(i, j)))
          CHECK(std::abs(img->camera.unproject(i + 0.5, j + 0.5, img->z(i, j)).z) < 1e-3);
    CHECK(texture_spread(*img) > 0.03);
  }
  SECTION("sphere: the centre pixel is 3 away, the corners are sky") {
    const auto s = scenes::Scene::open("sphere", kTiny);
    const auto img = s.image(0);
    CHECK(img->z(img->width() / 2, img->height() / 2) == Approx(3).epsilon(5e-3));
    CHECK(std::isinf(img->z(0, 0)));
    CHECK(texture_spread(*img) > 0.03);
  }
  SECTION("box and sky: some pixels are sky, with no depth") {
    for (const char* name : {"box", "sky"}) {
      const auto img = scenes::Scene::open(name, kTiny).image(0);
      CHECK(sky_pixels(*img) > 0);
      CHECK(sky_pixels(*img) < img->width() * img->height());
      CHECK(texture_spread(*img) > 0.03);
    }
    const auto img = scenes::Scene::open("sky", kTiny).image(0);
    for (int i = 0; i < img->width(); ++i) CHECK(std::isinf(img->z(i, 0)));  // the top row is sky
  }
}

TEST_CASE("scenes: generated images are cached and read back bit for bit", "[scenes][generators][cache]") {
  scenes::test::TempDir dir;
  const auto s = scenes::Scene::open("box", kTiny);
  const auto made = s.image(0);
  REQUIRE(s.cached(0));
  CHECK(s.cache_path(0).parent_path() == dir.path() / "cache" / "scenes");
  const auto back = scenes::read_depth_image(s.cache_path(0).string());
  CHECK(same_pixels(*made, back));
  CHECK(back.camera.K() == made->camera.K());
  // A second scene object finds it in the cache; another scale is another entry.
  const auto again = scenes::Scene::open("box", kTiny);
  CHECK(again.cached(0));
  CHECK(same_pixels(*again.image(0), *made));
  CHECK(s.image(0) == made);  // held by a caller: the same object
  // Tile by tile from the cache, the same pixels.
  const auto tiles = s.reader(0);
  const auto window = tiles->read(16, 16, 16, 16);
  CHECK(window.z(3, 4) == made->z(19, 20));
  CHECK(tiles->depth_range(1, 1).x <= window.z(3, 4));
  const auto fresh = scenes::Scene::open("sphere", kTiny);
  CHECK(fresh.reader(0)->width() == 48);  // made and cached on the way
  CHECK(fresh.cached(0));
  const auto other = scenes::Scene::open("box", 2 * kTiny);
  CHECK_FALSE(other.cached(0));
  CHECK(other.cache_path(0) != s.cache_path(0));
}

TEST_CASE("scenes: ground truth of a reference camera is that reference image", "[scenes][generators][truth]") {
  scenes::test::TempDir dir;
  const auto s = scenes::Scene::open("sky", kTiny);
  const auto truth = s.ground_truth(s.image_camera(0));
  CHECK(same_pixels(truth, *s.image(0)));
  const auto frame = s.path_cameras("typ").at(10);
  const auto view = s.ground_truth(frame);
  CHECK(view.width() == 720);
  CHECK(view.height() == 486);
  // Supersampled: the colour is filtered, the depth still the centre ray's.
  const auto smooth = s.ground_truth(frame, 3);
  CHECK(std::memcmp(smooth.depth.data(), view.depth.data(), view.depth.size() * sizeof(float)) == 0);
  CHECK(smooth.color.rgb != view.color.rgb);
  CHECK(texture_spread(smooth) < texture_spread(view));
  scenes::write_depth_image(dir.file("truth.exr"), view);
  scenes::write_png(dir.file("truth.png"), view.color);
  CHECK(same_pixels(scenes::read_depth_image(dir.file("truth.exr")), view));
}

TEST_CASE("scenes: town: panoramas on a 3D grid, a cell between 8, a neighbour shares 4",
          "[scenes][generators][town]") {
  scenes::test::TempDir dir;
  const auto s = scenes::Scene::open("town", 0.03, {{"blocks", 3}});
  const auto& d = s.desc();
  CHECK(d.images.size() == 2 * 4 * 4 * 6);
  REQUIRE(d.cells.size() == 9);
  const auto panos = [&](std::size_t c) {
    std::set<std::string> g;
    for (auto i : d.cells[c].images) g.insert(d.images[i].group);
    return g;
  };
  for (std::size_t c = 0; c < d.cells.size(); ++c) CHECK(panos(c).size() == 8);
  const auto a = panos(0), b = panos(1), far = panos(8);  // c0_0, its +x neighbour c1_0, c2_2
  std::vector<std::string> shared;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
  CHECK(shared.size() == 4);
  shared.clear();
  std::set_intersection(a.begin(), a.end(), far.begin(), far.end(), std::back_inserter(shared));
  CHECK(shared.empty());

  // The typ path stays in cells; only the cells it visits are generated.
  const auto frames = s.path_cameras("typ");
  CHECK(frames.size() > 100);
  for (const auto& f : frames) CHECK(s.cell_of(f.center()));
  const auto visited = s.cells_visited("typ");
  CHECK(visited.size() == 3);
  std::set<std::size_t> wanted;
  for (auto c : visited)
    for (auto i : s.cell(c).images) wanted.insert(i);
  s.generate({wanted.begin(), wanted.end()});
  std::size_t cached = 0;
  for (std::size_t i = 0; i < s.image_count(); ++i) {
    CHECK(s.cached(i) == (wanted.count(i) == 1));
    cached += s.cached(i);
  }
  CHECK(cached < s.image_count());
  // Panoramas stand in the streets, never inside a building, and see textured surfaces.
  const auto face = s.image(*wanted.begin());
  for (float z : face->depth) CHECK(z > 0.5f);
  CHECK(texture_spread(*face) > 0.02);
}

TEST_CASE("scenes: helicopter: eight images around it and one from above", "[scenes][generators][helicopter]") {
  scenes::test::TempDir dir;
  const auto s = scenes::Scene::open("helicopter", kTiny);
  REQUIRE(s.image_count() == 9);
  REQUIRE(s.desc().cells.size() == 1);
  CHECK(s.desc().cells[0].images.size() == 9);
  const auto top = s.image(8);
  CHECK(top->camera.forward().z == Approx(-1));
  // The top view straddles the helicopter (near) and the ground (far) in one image.
  float lo = 1e9f, hi = 0;
  for (float z : top->depth) lo = std::min(lo, z), hi = std::max(hi, z);
  CHECK(hi - lo > 3);
  CHECK(sky_pixels(*top) == 0);
  for (std::size_t i = 0; i < 8; ++i) {
    const auto side = s.image_camera(i);
    CHECK(glm::length(glm::dvec2(side.center())) == Approx(18));
  }
  CHECK(texture_spread(*top) > 0.02);
  for (const auto& f : s.path_cameras("typ")) CHECK(s.cell_of(f.center()));
}

TEST_CASE("scenes: room: two panoramas, range-finder noise on depth only when asked", "[scenes][generators][room]") {
  scenes::test::TempDir dir;
  const auto clean = scenes::Scene::open("room", 0.03);
  const auto noisy = scenes::Scene::open("room", 0.03, {{"noise", 0.01}});
  REQUIRE(clean.image_count() == 12);
  CHECK(clean.desc().cells.at(0).images.size() == 12);
  CHECK(clean.cache_path(0) != noisy.cache_path(0));
  const auto a = clean.image(0), b = noisy.image(0);
  CHECK(sky_pixels(*a) == 0);  // an interior: every ray hits something
  double sum = 0, sum2 = 0;
  for (std::size_t p = 0; p < a->depth.size(); ++p) {
    const double e = b->depth[p] - a->depth[p];
    sum += e, sum2 += e * e;
  }
  const double n = static_cast<double>(a->depth.size());
  CHECK(std::sqrt(sum2 / n) == Approx(0.01).epsilon(0.15));
  CHECK(std::abs(sum / n) < 0.002);
  CHECK(std::memcmp(a->color.rgb.data(), b->color.rgb.data(), a->color.rgb.size() * sizeof(glm::vec3)) == 0);
  // Ground truth has no noise.
  const auto truth = noisy.ground_truth(noisy.image_camera(0));
  CHECK(std::memcmp(truth.depth.data(), a->depth.data(), a->depth.size() * sizeof(float)) == 0);
}

TEST_CASE("scenes: a scene file can name a generator and keep its own layout", "[scenes][generators][file]") {
  scenes::test::TempDir dir;
  std::ofstream(dir.file("s.yaml"))
      << "name: mine\ngenerator: {name: sphere, scale: 0.05}\n"
         "output: {resolution: 64x48, fov: 50 deg}\n"
         "images:\n  - name: left\n    camera: {size: 16, fov: 60 deg, eye: [-4, 0, 0], target: [0, 0, 0]}\n";
  const auto s = scenes::Scene::open(dir.file("s.yaml"));
  REQUIRE(s.image_count() == 1);
  CHECK(s.name() == "mine");
  CHECK(s.image(0)->z(8, 8) == Approx(3).epsilon(5e-3));
  CHECK(s.path_cameras("typ").at(0).width() == 64);  // the generator's paths at the file's output
  CHECK(s.images_for({0, 0, 0}).size() == 1);        // no cells: every image
  std::ofstream(dir.file("bad.yaml")) << "generator: {name: sphere, sides: 3}\n";
  REQUIRE_THROWS_WITH(scenes::Scene::open(dir.file("bad.yaml")),
                      dir.file("bad.yaml") + ": generator sphere: option sides: unknown; expected none");
  REQUIRE_THROWS_WITH(scenes::Scene::open("castle"),
                      Catch::Matchers::StartsWith("castle: no such scene file or generator"));
}
