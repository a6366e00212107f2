// Scenes of a user's mesh: a scene file naming it (`geometry:`) with its own images, cells and
// paths or the built-in layouts (a ring around an object, wider than the output so that the
// background is covered; panoramas inside a room or level), their options from the file and the
// command line, the errors; and the scanned-object case measured: a frame of the path from the
// ring's images against the ray-cast truth, over all pixels.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "model/ibrw/metrics.hpp"
#include "model/ibrw/render.hpp"
#include "scenes/error.hpp"
#include "scenes/import.hpp"
#include "scenes/scene.hpp"
#include "scenes/texture.hpp"
#include "test_files.hpp"
#include "test_meshes.hpp"
#include "test_util.hpp"

using namespace we;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace we::scenes::test;

namespace {

// A scanned-bunny-like object: a lumpy body, a head, two long ears and a tail (ellipsoids displaced
// by noise, as a scan's surface is), no colours (a scan's usual PLY): about 20000 triangles.
void write_bunny_ply(const std::string& path) {
  scenes::Mesh m;
  m.add_ellipsoid({0, 0, 0.5}, {0.6, 0.45, 0.45}, 64, scenes::Material::vertex_color);       // body
  m.add_ellipsoid({0.55, 0, 0.85}, {0.28, 0.24, 0.25}, 48, scenes::Material::vertex_color);  // head
  m.add_ellipsoid({0.5, -0.1, 1.3}, {0.06, 0.05, 0.3}, 32, scenes::Material::vertex_color);  // ears
  m.add_ellipsoid({0.5, 0.1, 1.3}, {0.06, 0.05, 0.3}, 32, scenes::Material::vertex_color);
  m.add_ellipsoid({-0.62, 0, 0.55}, {0.1, 0.1, 0.1}, 16, scenes::Material::vertex_color);  // tail
  // Displaced along the direction from the body's axis by a function of position alone, so that the
  // quads' shared corners stay together.
  for (auto& p : m.positions) {
    const glm::vec3 out = glm::normalize(p - glm::vec3(0, 0, 0.5f) + glm::vec3(1e-6f));
    p += 0.04f * (scenes::value_noise(6.0f * p, 7) - 0.5f) * out;
  }
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.positions.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangles.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : m.positions) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const auto& t : m.triangles) out << "3 " << t.x << ' ' << t.y << ' ' << t.z << '\n';
}

// A room's walls, floor and ceiling: a box seen from inside.
void write_room_obj(const std::string& path) {
  scenes::Mesh m;
  m.add_box({0, 0, 0}, {12, 8, 3}, scenes::Material::vertex_color);
  m.add_box({5, 3, 0}, {7, 5, 0.8}, scenes::Material::vertex_color);  // a table
  std::ofstream out(path);
  for (const auto& p : m.positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const auto& t : m.triangles) out << "f " << t.x + 1 << ' ' << t.y + 1 << ' ' << t.z + 1 << '\n';
}

double horizontal_fov(const ibrw::Camera& c) {
  return glm::degrees(2 * std::atan(0.5 * c.width() / c.intrinsics().fx));
}

// The frame rendered by the golden renderer from the images of its cell, and its truth.
std::pair<ibrw::Image, ibrw::Image> frame_and_truth(const scenes::Scene& s, const ibrw::Camera& cam) {
  std::vector<std::shared_ptr<const ibrw::DepthImage>> held;
  std::vector<const ibrw::DepthImage*> refs;
  for (auto i : s.images_for(cam.center())) {
    held.push_back(s.image(i));
    refs.push_back(held.back().get());
  }
  REQUIRE(!refs.empty());
  return {ibrw::render_golden(refs, cam, {}).image, s.ground_truth(cam).color};
}

}  // namespace

TEST_CASE("mesh scenes: a scene file names a mesh and lists its own images, cells and paths",
          "[scenes][import][mesh]") {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "models");
  write_textured_gltf((dir.path() / "models").string(), true);
  std::ofstream(dir.file("square.yaml"))
      << "name: sq\ngeometry: models/square.glb\noutput: {resolution: 64x48, fov: 60 deg}\n"
         "images:\n  - name: above\n    camera: {size: [32, 32], fov: 60 deg, eye: [0, 0, 2], target: [0, 0, 0], up: "
         "[0, 1, 0]}\n"
         "cells:\n  - {name: all, min: [-2, -2, 0], max: [2, 2, 3], images: [above]}\n"
         "paths:\n  - name: down\n    keyframes:\n"
         "      - {t: 0 s, eye: [0, 0, 2], target: [0, 0, 0], up: [0, 1, 0]}\n"
         "      - {t: 1 s, eye: [0.2, 0, 2], target: [0.2, 0, 0], up: [0, 1, 0]}\n";
  const auto s = scenes::Scene::open(dir.file("square.yaml"));
  REQUIRE(s.image_count() == 1);
  CHECK(s.name() == "sq");
  CHECK(s.has_geometry());
  const auto img = s.image(0);  // ray cast from the mesh: the square's texture, +y up in the file, +z here
  CHECK(img->z(16, 16) == Approx(2));
  CHECK(img->color.at(16, 16) != img->color.at(20, 16));
  CHECK(s.path_frames("down") == 31);
  CHECK_THROWS_WITH(s.path("typ"), Contains("no path named 'typ'; expected one of down"));
  // Written back, the scene file names its geometry again (relative to where it is written).
  const auto yaml = scenes::to_yaml(s.desc(), dir.path().string());
  CHECK_THAT(yaml, Contains("geometry: {file: models/square.glb}"));
  std::ofstream(dir.file("again.yaml")) << yaml;
  CHECK(scenes::Scene::open(dir.file("again.yaml")).image(0)->color.rgb == img->color.rgb);
}

TEST_CASE("mesh scenes: the built-in layout of a named mesh, its options from the file and the command line",
          "[scenes][import][mesh]") {
  TempDir dir;
  write_ply_ascii(dir.file("cube.ply"));
  std::ofstream(dir.file("cube.yaml"))
      << "geometry: {file: cube.ply, images: 4, top: 0}\noutput: {resolution: 96x64, fov: 70 deg}\n";
  const auto s = scenes::Scene::open(dir.file("cube.yaml"));
  CHECK(s.image_count() == 4);
  CHECK(s.name() == "cube");
  CHECK(s.desc().paths.size() == 2);  // typ and rot
  // At least as wide as the output, by the ring's angle between neighbours (90 degrees at 4).
  CHECK(horizontal_fov(s.image_camera(0)) == Approx(150).margin(0.5));                       // 70 + 90, at most 150
  CHECK(scenes::Scene::open(dir.file("cube.yaml"), 1, {{"images", 6}}).image_count() == 6);  // the command line wins
  CHECK(scenes::Scene::open(dir.file("cube.ply"), 1, {{"images", 12}}).image_count() == 13);
  CHECK(horizontal_fov(scenes::Scene::open(dir.file("cube.ply"), 1, {{"images", 12}}).image_camera(0)) ==
        Approx(100).margin(0.5));
  REQUIRE_THROWS_WITH(scenes::Scene::open(dir.file("cube.yaml"), 1, {{"sides", 3}}),
                      StartsWith(dir.file("cube.yaml") + ": option sides=3: unknown or out of range; expected images"));
}

TEST_CASE("mesh scenes: bad geometry in a scene file is refused naming the file", "[scenes][import][mesh]") {
  TempDir dir;
  const auto refused = [&](const std::string& text) {
    std::ofstream(dir.file("s.yaml")) << text;
    try {
      (void)scenes::Scene::open(dir.file("s.yaml"));
    } catch (const scenes::SceneError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK(refused("geometry: gone.obj\n") == dir.file("gone.obj") + ": no such file");
  CHECK(refused("geometry: {y_up: 1}\n") ==
        dir.file("s.yaml") + ":1: geometry.file: missing; expected a mesh file (.obj, .ply, .gltf or .glb)");
  CHECK(refused("geometry: {file: a.obj, y_up: yes}\n") ==
        dir.file("s.yaml") + ":1: geometry.y_up: 'yes' is not a number; expected a number");
  CHECK_THAT(refused("generator: {name: box}\ngeometry: a.obj\n"),
             StartsWith(dir.file("s.yaml") + ":2: geometry: given with a generator"));
  write_ply_ascii(dir.file("cube.ply"));
  CHECK_THAT(refused("geometry: {file: cube.ply, inside: 2}\n"),
             StartsWith(dir.file("s.yaml") + ": option inside=2: unknown or out of range"));
  CHECK_THAT(refused("images:\n  - {name: a, file: a.exr}\n"), !Contains("option"));
  std::ofstream(dir.file("img.yaml")) << "images:\n  - {name: a, file: a.exr}\n";
  REQUIRE_THROWS_WITH(
      scenes::Scene::open(dir.file("img.yaml"), 1, {{"y_up", 1}}),
      dir.file("img.yaml") +
          ": option y_up: the scene is images only; expected no options (or a generator or geometry to take them)");
}

TEST_CASE("mesh scenes: the inside layout puts panoramas on a grid in a room, cells between them",
          "[scenes][import][mesh]") {
  TempDir dir;
  write_room_obj(dir.file("room.obj"));
  const auto s = scenes::Scene::open(dir.file("room.obj"), 0.1, {{"inside", 1}, {"spacing", 4}});
  // 12 x 8 x 3 at a 4 m pitch: 3 x 2 x 1 panoramas at the centres of the parts, 2 x 1 cells.
  REQUIRE(s.image_count() == 6 * 6);
  CHECK(s.image_camera(0).center() == glm::dvec3(2, 2, 1.5));
  REQUIRE(s.desc().cells.size() == 2);
  CHECK(s.cell(0).lo == glm::dvec3(0, 0, 0));
  CHECK(s.cell(0).hi == glm::dvec3(6, 8, 3));
  CHECK(s.cell(0).images.size() == 4 * 6);  // four panoramas' faces
  for (const auto& cam : s.path_cameras("typ")) CHECK(s.cell_of(cam.center()));
  // A frame of the walk from its cell's panoramas: the room seen from inside, no sky.
  const auto frames = s.path_cameras("typ");
  const ibrw::Camera& f = frames[frames.size() / 2];
  const ibrw::Camera small = ibrw::Camera(72, 48, {51.4, 51.4, 36, 24}, f.rotation(), f.center());
  const auto [got, truth] = frame_and_truth(s, small);
  const double p = ibrw::psnr(got, truth);
  INFO("inside: PSNR " << p << " dB");
  CHECK(p > 35);  // 40.4 dB when written
}

TEST_CASE("mesh scenes: a scanned-object-like mesh renders from the ring close to the truth, background included",
          "[scenes][import][mesh][golden]") {
  TempDir dir;
  write_bunny_ply(dir.file("bunny.ply"));
  // The output at a quarter of VGA and the images at its rate: the ring's nine 400 x 400 images.
  std::ofstream(dir.file("bunny.yaml")) << "geometry: bunny.ply\noutput: {resolution: 180x122, fov: 70 deg}\n";
  const auto s = scenes::Scene::open(dir.file("bunny.yaml"));
  REQUIRE(s.image_count() == 9);
  // 70 + 360 / 8 = 115 degrees at the output's rate: 2 f tan(57.5 deg) = 404 for f = 128.5, in whole tiles.
  CHECK(s.image_camera(0).width() == 400);
  const auto frames = s.path_cameras("typ");
  double worst = 1e9;
  for (const std::size_t k : {std::size_t{0}, std::size_t{20}, frames.size() / 2}) {
    const auto [got, truth] = frame_and_truth(s, frames[k]);
    const double p = ibrw::psnr(got, truth);  // every pixel, the background's too
    INFO("frame " << k << ": PSNR " << p << " dB");
    CHECK(p >= 25);
    worst = std::min(worst, p);
  }
  WARN("bunny-like scan, typ frames 0, 20 and the middle: worst PSNR " << worst << " dB over all pixels");
}
