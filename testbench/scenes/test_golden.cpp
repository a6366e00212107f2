// Scenes through the golden renderer (model/ibrw): a town frame from its cell's panoramas, an
// imported mesh and an imported RGB-D frame each render to an image close to the truth. These tie
// the scenes' conventions (cube faces, depth, EXR cameras) to the kernels'.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "model/ibrw/metrics.hpp"
#include "model/ibrw/render.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/import.hpp"
#include "scenes/png_image.hpp"
#include "scenes/scene.hpp"
#include "test_files.hpp"

using namespace we;
using namespace we::scenes::test;

TEST_CASE("scenes: a town frame renders from its cell's eight panoramas close to the truth", "[scenes][town][golden]") {
  TempDir dir;
  // A small output, so that the panoramas sample at its rate while the test stays quick.
  std::ofstream(dir.file("town.yaml")) << "generator: {name: town, scale: 1, blocks: 2}\n"
                                          "output: {resolution: 96x64, fov: 70 deg}\n";
  const auto s = scenes::Scene::open(dir.file("town.yaml"));
  REQUIRE(s.image_camera(0).width() == 144);  // 2 f = 137 at 96 pixels and 70 degrees, in whole tiles
  const auto frames = s.path_cameras("typ");
  for (const std::size_t f : {std::size_t{40}, frames.size() - 1}) {  // a street, and after the corner
    const auto& cam = frames[f];
    std::vector<std::shared_ptr<const ibrw::DepthImage>> held;
    std::vector<const ibrw::DepthImage*> refs;
    for (auto i : s.images_for(cam.center())) {
      held.push_back(s.image(i));
      refs.push_back(held.back().get());
    }
    REQUIRE(refs.size() == 48);
    const auto out = ibrw::render_golden(refs, cam, {});
    const auto truth = s.ground_truth(cam);
    const double p = ibrw::psnr(out.image, truth.color);
    INFO("frame " << f << ": PSNR " << p << " dB, holes " << out.stats.hole_fraction);
    CHECK(p > 20);
    CHECK(out.stats.hole_fraction < 0.02);
  }
}

TEST_CASE("scenes: an imported mesh renders through the golden path", "[scenes][import][golden]") {
  TempDir dir;
  write_ply_ascii(dir.file("cube.ply"));
  const auto s = scenes::Scene::open(dir.file("cube.ply"), 1, {{"images", 8}, {"size", 448}});
  std::vector<std::shared_ptr<const ibrw::DepthImage>> held;
  std::vector<const ibrw::DepthImage*> refs;
  const ibrw::Camera near_view = s.image_camera(1);
  const glm::dvec3 eye =
      near_view.center() + 0.2 * glm::normalize(glm::cross(near_view.forward(), glm::dvec3(0, 0, 1)));
  const ibrw::Camera desired = ibrw::Camera::look_at(160, 128, 50, eye, {0.5, 0.5, 0.5});
  for (auto i : s.images_for(eye)) {
    held.push_back(s.image(i));
    refs.push_back(held.back().get());
  }
  REQUIRE(refs.size() == 9);
  const auto out = ibrw::render_golden(refs, desired, {});
  const auto truth = s.ground_truth(desired);
  // The images around an object cover the object, not all of the sky behind it: compare the object.
  ibrw::Image got = out.image, want = truth.color;
  for (std::size_t q = 0; q < truth.depth.size(); ++q)
    if (std::isinf(truth.depth[q])) got.rgb[q] = want.rgb[q] = glm::vec3(0);
  // 34.3 dB: the ring's images are 115 degrees wide (the output's 70 and the ring's 45), 448 pixels;
  // 39 dB when they fitted the object (47.5 degrees) at 192.
  const double p = ibrw::psnr(got, want);
  if (const char* dump = std::getenv("WE_DUMP")) {
    scenes::write_png(std::string(dump) + "/golden.png", out.image);
    scenes::write_png(std::string(dump) + "/truth.png", truth.color);
  }
  INFO("PSNR " << p << " dB, holes " << out.stats.hole_fraction);
  CHECK(p > 30);
}

TEST_CASE("scenes: an imported RGB-D frame renders through the golden path", "[scenes][import][rgbd][golden]") {
  TempDir dir;
  write_rgbd(dir);
  const auto frame = scenes::read_rgbd_frame(dir.file("frame.yaml"));
  // From the frame's own camera the warp is the identity: the image is the frame's colour.
  const auto out = ibrw::render_golden({&frame}, frame.camera, {});
  const double p = ibrw::psnr(out.image, frame.color);
  INFO("PSNR " << p << " dB, holes " << out.stats.hole_fraction);
  CHECK(p > 40);  // 60 dB when written: half rounding and the filter
}
