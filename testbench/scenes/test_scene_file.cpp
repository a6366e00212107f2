// Scene files: what they describe, exact round trips, paths at 30 Hz, and errors naming file, line, key.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "scenes/error.hpp"
#include "scenes/scene_file.hpp"
#include "test_util.hpp"

using namespace we;

namespace {

const char* kScene = R"(name: demo
output: {resolution: 320x200, fov: 60 deg}
images:
  - name: front
    camera: {size: [64, 48], fov: 70 deg, eye: [0, -5, 1], target: [0, 0, 1]}
  - name: scan
    panorama: {center: [1, 2, 1.5], size: 32}
  - name: disk
    file: images/disk.exr
cells:
  - name: a
    min: [-6, -6, 0]
    max: [0, 6, 3]
    images: [front, scan]
  - name: b
    min: [0, -6, 0]
    max: [6, 6, 3]
    images: [scan, disk]
paths:
  - name: typ
    keyframes:
      - {t: 0 s, eye: [-3, 0, 1], target: [0, 0, 1]}
      - {t: 1 s, eye: [0, 0, 1], target: [3, 0, 1]}
      - {t: 2 s, eye: [3, 0, 1], target: [6, 0, 1]}
  - name: rot
    rotation: {eye: [1, 1, 1], rate: 90 deg/s, duration: 4 s}
)";

scenes::SceneDesc parse(const std::string& text) { return scenes::parse_scene_yaml(text, "s.yaml", "/data"); }

// The error parse(text) throws, as text.
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const scenes::SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("scenes: a scene file describes images, panoramas, cells and paths", "[scenes][file]") {
  const auto s = parse(kScene);
  CHECK(s.name == "demo");
  CHECK(s.width == 320);
  CHECK(s.height == 200);
  CHECK(s.fov_deg == 60);
  REQUIRE(s.images.size() == 8);  // one camera, six faces, one file
  CHECK(s.images[1].name == "scan.px");
  CHECK(s.images[6].name == "scan.nz");
  CHECK(s.images[3].group == "scan");
  CHECK(s.images[7].file == "/data/images/disk.exr");
  CHECK_FALSE(s.images[7].camera);
  CHECK(s.images[0].camera->width() == 64);
  CHECK(s.images[0].camera->hfov_deg() == Approx(70));
  REQUIRE(s.cells.size() == 2);
  CHECK(s.cells[0].images == std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6});
  CHECK(s.cells[1].images == std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 7});
  CHECK(s.images[2].camera->forward().x == Approx(-1));  // the nx face
}

TEST_CASE("scenes: paths are sampled at 30 Hz: keyframes and the 90-degree-a-second rotation", "[scenes][file]") {
  const auto s = parse(kScene);
  const auto typ = scenes::path_cameras(s, *s.find_path("typ"));
  REQUIRE(typ.size() == 61);  // 2 s at 30 Hz, both ends
  CHECK(typ[0].center().x == Approx(-3));
  CHECK(typ[15].center().x == Approx(-1.5));  // halfway through the first leg
  CHECK(typ[60].center().x == Approx(3));
  CHECK(typ[0].width() == 320);
  CHECK(typ[0].hfov_deg() == Approx(60));
  const auto rot = scenes::path_cameras(s, *s.find_path("rot"));
  REQUIRE(rot.size() == 121);
  CHECK(rot[0].forward().x == Approx(1));
  CHECK(rot[30].forward().y == Approx(1));  // 1 s later: 90 degrees to the left (counter-clockwise)
  CHECK(rot[60].forward().x == Approx(-1));
  for (const auto& c : rot) CHECK(c.center() == glm::dvec3(1, 1, 1));
}

TEST_CASE("scenes: a scene written out reads back with the same cameras, bit for bit", "[scenes][file]") {
  scenes::test::TempDir dir;
  auto s = parse(kScene);
  s.images[7].file = dir.file("images/disk.exr");
  const std::string yaml = scenes::to_yaml(s, dir.path().string());
  CHECK(yaml.find("file: images/disk.exr") != std::string::npos);  // relative to the scene file
  std::ofstream(dir.file("s.yaml")) << yaml;
  const auto back = scenes::load_scene_file(dir.file("s.yaml"));
  REQUIRE(back.images.size() == s.images.size());
  for (std::size_t i = 0; i + 1 < s.images.size(); ++i) {
    const auto &a = *s.images[i].camera, &b = *back.images[i].camera;
    CHECK(a.rotation() == b.rotation());
    CHECK(a.center() == b.center());
    CHECK(a.K() == b.K());
    CHECK(a.width() == b.width());
  }
  CHECK(back.images[7].file == s.images[7].file);
  CHECK(back.images[3].group == "scan");  // faces written one by one keep their panorama
  CHECK(back.images[3].face == 2);
  CHECK(back.cells[1].images == s.cells[1].images);
  CHECK(back.paths.size() == 2);
  CHECK(back.paths[1].rate_deg_s == 90);
  CHECK(back.paths[0].keyframes[2].eye == s.paths[0].keyframes[2].eye);
  CHECK(back.width == 320);
}

TEST_CASE("scenes: scene-file errors name the file, line and key", "[scenes][file]") {
  CHECK(error_of("name: x\nimagez: []\n") ==
        "s.yaml:2: imagez: unknown key; expected one of name, generator, geometry, output, images, cells, paths, "
        "sequence");
  CHECK(error_of("images:\n  - name: a\n    camera: {size: 8, fov: 70 deg, eye: [0, 0], target: [1, 0, 0]}\n") ==
        "s.yaml:3: images[0].camera.eye: expected a list of 3 numbers");
  CHECK(error_of("images:\n  - name: a\n    camera: {size: 8, fov: 70 furlongs, eye: [0, 0, 0], target: [1, 0, 0]}\n")
            .rfind("s.yaml:3: images[0].camera.fov: ", 0) == 0);
  CHECK(error_of("images:\n  - name: a\n    camera: {size: 8, eye: [0, 0, 0], target: [1, 0, 0]}\n") ==
        "s.yaml:3: images[0].camera.fov: missing");
  CHECK(error_of("images:\n  - name: a\n    panorama: {center: [0, 0, 0], size: 0}\n") ==
        "s.yaml:3: images[0].panorama.size: 0 is not a size; expected a whole number 1 to 65536");
  CHECK(error_of("images:\n  - name: a\n    file: a.exr\n  - name: a\n    file: b.exr\n") ==
        "s.yaml:4: images[1].name: a second image named 'a'; expected unique names");
  CHECK(error_of("images:\n  - name: a\n    file: a.exr\ncells:\n  - min: [0, 0, 0]\n    max: [1, 1, 1]\n    images: "
                 "[a, b]\n") == "s.yaml:7: cells[0].images[1]: no image or panorama named 'b'");
  CHECK(error_of("images:\n  - name: a\n    file: a.exr\ncells:\n  - min: [0, 0, 0]\n    max: [1, -1, 1]\n    images: "
                 "[a]\n") == "s.yaml:6: cells[0].max: below min; expected max >= min on every axis");
  CHECK(error_of("images: [{name: a, file: a.exr}]\npaths:\n  - name: p\n    keyframes:\n      - {t: 1 s, eye: [0, 0, "
                 "0], target: [1, 0, 0]}\n"
                 "      - {t: 1 s, eye: [1, 0, 0], target: [2, 0, 0]}\n") ==
        "s.yaml:6: paths[0].keyframes[1].t: 1 s is not after the previous keyframe's 1 s; expected increasing times");
  CHECK(error_of(
            "images: [{name: a, file: a.exr}]\npaths:\n  - name: r\n    rotation: {eye: [0, 0, 0], rate: 90 deg}\n") ==
        "s.yaml:4: paths[0].rotation.rate: expected an angular rate such as 90 deg/s");
  CHECK(error_of("images: [{name: a, file: a.exr}]\noutput: {resolution: SVGA}\n") ==
        "s.yaml:2: output.resolution: 'SVGA' is not a resolution; expected VGA, XVGA, HDTV or WxH");
  CHECK(error_of("images: [{name: a, file: a.exr}\n").rfind("s.yaml:2: malformed YAML", 0) == 0);
  CHECK(error_of("name: x\n") == "s.yaml:1: images: missing; expected reference images (or a generator or geometry)");
  CHECK(error_of("images:\n  - name: a\n") ==
        "s.yaml:2: images[0]: expected a file, a camera, or a panorama (one of them)");
}

TEST_CASE("scenes: a scene file that cannot be opened says so", "[scenes][file]") {
  REQUIRE_THROWS_WITH(scenes::load_scene_file("/nonexistent/s.yaml"),
                      "/nonexistent/s.yaml: cannot open scene file: no such file");
}

// An OpenCV camera looks down +z with y down its image: as a look-at keyframe it needs up -y (+z,
// the default, is along its view), and it is the identity rotation. Both forms give the same
// cameras, between keyframes too, and read back from a written file bit for bit.
TEST_CASE("scenes: path keyframes take an up or a whole rotation and an up along the view is refused",
          "[scenes][file]") {
  const auto s = parse(
      "images: [{name: a, file: a.exr}]\npaths:\n"
      "  - name: up\n    keyframes:\n"
      "      - {t: 0 s, eye: [0, 0, 0], target: [0, 0, 1], up: [0, -1, 0]}\n"
      "      - {t: 1 s, eye: [1, 0, 0], target: [1, 0, 2], up: [0, -2, 0]}\n"
      "  - name: rot\n    keyframes:\n"
      "      - {t: 0 s, eye: [0, 0, 0], rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
      "      - {t: 1 s, eye: [1, 0, 0], rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
      "  - name: turn\n    keyframes:\n"
      "      - {t: 0 s, eye: [0, 0, 0], target: [0, 0, 1], up: [0, -1, 0]}\n"
      "      - {t: 1 s, eye: [0, 0, 0], rotation: [0, -1, 0, 1, 0, 0, 0, 0, 1]}\n");
  const auto up = scenes::path_cameras(s, *s.find_path("up"));
  const auto rot = scenes::path_cameras(s, *s.find_path("rot"));
  REQUIRE(up.size() == rot.size());
  for (std::size_t k = 0; k < up.size(); ++k) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) CHECK(up[k].rotation()[a][b] == Approx(a == b ? 1.0 : 0.0).margin(1e-15));
    CHECK(rot[k].rotation() == glm::dmat3(1.0));
    CHECK(up[k].center() == rot[k].center());
  }
  // Halfway through a 90-degree roll about the view axis (slerp): 45 degrees.
  const auto turn = scenes::path_cameras(s, *s.find_path("turn"));
  const glm::dvec3 right = glm::transpose(turn[15].rotation())[0];
  CHECK(right.x == Approx(std::sqrt(0.5)));
  CHECK(right.y == Approx(-std::sqrt(0.5)));
  CHECK(turn[15].forward().z == Approx(1));
  scenes::test::TempDir dir;
  std::ofstream(dir.file("s.yaml")) << scenes::to_yaml(s, dir.path().string());
  const auto back = scenes::load_scene_file(dir.file("s.yaml"));
  for (const char* name : {"up", "rot", "turn"}) {
    const auto a = scenes::path_cameras(s, *s.find_path(name)), b = scenes::path_cameras(back, *back.find_path(name));
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) CHECK(a[k].rotation() == b[k].rotation());
  }

  const std::string head = "images: [{name: a, file: a.exr}]\npaths:\n  - name: p\n    keyframes:\n";
  CHECK(error_of(head + "      - {t: 0 s, eye: [0, 0, 0], target: [0, 0, 1]}\n      - {t: 1 s, eye: [1, 0, 0], target: "
                        "[2, 0, 0]}\n") ==
        "s.yaml:5: paths[0].keyframes[0]: the default up (0, 0, 1) is parallel to the view direction (0, 0, 1); "
        "expected an up vector across it (an OpenCV camera looking down +z: up 0,-1,0)");
  CHECK(error_of(head + "      - {t: 0 s, eye: [0, 0, 0], target: [1, 0, 0]}\n"
                        "      - {t: 1 s, eye: [1, 0, 0], target: [2, 0, 0], up: [-3, 0, 0]}\n")
            .rfind("s.yaml:6: paths[0].keyframes[1].up: up (-3, 0, 0) is parallel to the view direction (1, 0, 0)",
                   0) == 0);
  CHECK(error_of(head + "      - {t: 0 s, eye: [0, 0, 0], target: [1, 0, 0], rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
                        "      - {t: 1 s, eye: [1, 0, 0], target: [2, 0, 0]}\n") ==
        "s.yaml:5: paths[0].keyframes[0]: expected a target (and up) or a rotation, not both");
  CHECK(error_of(head + "      - {t: 0 s, eye: [0, 0, 0], rotation: [1, 0, 0, 0, 1, 0, 0, 0, -1]}\n"
                        "      - {t: 1 s, eye: [1, 0, 0], target: [2, 0, 0]}\n")
            .rfind("s.yaml:5: paths[0].keyframes[0].rotation: not a rotation (determinant -1", 0) == 0);
  CHECK(error_of("images:\n  - name: a\n    camera: {size: 8, fov: 70 deg, eye: [0, 0, 0], target: [0, 0, -1]}\n")
            .rfind("s.yaml:3: images[0].camera: the default up (0, 0, 1) is parallel to the view direction (0, 0, -1)",
                   0) == 0);
  // Keyframes whose own ups are fine can pass through a view along the up between them: that
  // frame is refused, naming the path, the time and the keyframes, rather than rolled.
  const auto between = parse(head +
                             "      - {t: 0 s, eye: [0, 0, 0], target: [1, 0, 1]}\n"
                             "      - {t: 1 s, eye: [0, 0, 0], target: [-1, 0, 1]}\n");
  REQUIRE_THROWS_WITH(scenes::path_cameras(between, between.paths[0]),
                      "s.yaml: frame 15 of path 'p' at 0.5 s, between keyframes 0 and 1: up (0, 0, 1) is parallel to "
                      "the view direction (0, 0, 1); expected an up vector across it (an OpenCV camera looking down "
                      "+z: up 0,-1,0)");
}
