// The scene a command opens from its config: a mesh's built-in layouts (the ring, `inside`) plan
// for the run's output camera (output.resolution, output.fov or output.intrinsics), not the
// scene's default VGA at 70 degrees.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <string>

#include "common/process.hpp"
#include "testbench/cli/app.hpp"

using namespace we::test;  // the helpers of common/process.hpp
using namespace we;

namespace {
// A unit cube as an OBJ (no MTL: the colour field).
std::string write_cube(const TempDir& dir) {
  const std::string path = (dir.path / "cube.obj").string();
  std::ofstream out(path);
  out << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n";
  return path;
}

scenes::Scene open_with(const std::vector<std::string>& sets) {
  cli::ConfigOptions co;
  co.sets = sets;
  return cli::open_scene(co.resolve());
}

double fov_deg(const ibrw::Camera& c) { return 2 * std::atan(0.5 * c.width() / c.intrinsics().fx) * 180 / M_PI; }
}  // namespace

TEST_CASE("open_scene: a mesh's ring is as wide as the run's output field of view plus the ring's angle",
          "[cli][scenes]") {
  TempDir dir;
  const std::string cube = "scene.name=" + write_cube(dir);
  // 160 x 120 at 40 degrees: f = 80 / tan(20 deg) = 219.8 pixels; 8 images, 45 degrees apart.
  const scenes::Scene s = open_with({cube, "output.resolution=160x120", "output.fov=40deg"});
  const ibrw::Camera view = s.image_camera(0);
  CHECK(fov_deg(view) == Approx(40 + 45).margin(1e-6));
  // Sampled at the output's rate: side = 2 f tan(85 / 2 deg) = 402.8, whole 16-pixel tiles: 400.
  CHECK(view.width() == 400);
  // A calibrated output camera: 2 atan(80 / 200) = 43.6 degrees, f = 200.
  const scenes::Scene k = open_with({cube, "output.resolution=160x120", "output.intrinsics=200 200 79.5 59.5"});
  CHECK(fov_deg(k.image_camera(0)) == Approx(2 * std::atan(0.4) * 180 / M_PI + 45).margin(1e-6));
  // The defaults (VGA, 70 degrees) still give the default layout: 70 + 45 degrees.
  CHECK(fov_deg(open_with({cube}).image_camera(0)) == Approx(115).margin(1e-6));
}

TEST_CASE("open_scene: a mesh's inside panoramas sample at the run's output rate", "[cli][scenes]") {
  TempDir dir;
  const std::string cube = "scene.name=" + write_cube(dir);
  // A cube face is 2 f pixels, whole 16-pixel tiles: f = 219.8 gives 439.6, so 432 (27 tiles);
  // VGA at 70 degrees (f = 514.1) gave 1024.
  const scenes::Scene s = open_with({cube, "scene.options.inside=1", "output.resolution=160x120", "output.fov=40deg"});
  CHECK(s.image_camera(0).width() == 432);
  CHECK(open_with({cube, "scene.options.inside=1"}).image_camera(0).width() == 1024);
}
