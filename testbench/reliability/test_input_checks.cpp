// Inputs that used to be taken silently, each now refused up front with one located line, exit 2 and
// nothing written: a key twice (also dotted and nested), a second YAML document, an improper
// rotation, a NUL or a 50 MB value (quoted and cut in the line). And two things that must be exact:
// a scene file's generator under scene.scale, and a run folder's config.yaml, which reproduces the
// run whatever its values hold.
#include <catch2/catch.hpp>
#include <filesystem>

#include "bad_files.hpp"
#include "model/config/config.hpp"
#include "refusal.hpp"
#include "scenes/png_image.hpp"

using namespace we::test;
namespace fs = std::filesystem;

namespace {
// A run that must succeed, at the corpus's small size; its stats.csv.
std::string run_ok(const fs::path& out, const std::string& args) {
  const auto r = run_process(timed_sim + " run" + small + " --no-truth" + args + " -o '" + out.string() + "'");
  INFO(args << "\nstderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  return slurp(out / "stats.csv");
}

// yaml-cpp reads 50 MB in seconds: one value that size in each kind of file, the other cases 100 kB.
const std::string huge(std::size_t{50} << 20, 'x'), long_text(100000, 'x');
}  // namespace

TEST_CASE("input checks: a config key twice, dotted and nested, or a second document", "[reliability][config]") {
  expect_each_refused(
      {
          {"configs/duplicate_key.yaml", ":3: nodes: given a second time (first at line 2); expected each key once"},
          {"configs/duplicate_nested_key.yaml", ":4: ring.bandwidth: given a second time (first at line 3)"},
          {"configs/duplicate_section.yaml", ":4: ring: given a second time (first at line 2)"},
          {"configs/flat_and_nested.yaml", ":4: ring.bandwidth: given a second time (first at line 2)"},
          {"configs/two_documents.yaml", ":3: ---: a second YAML document; expected one"},
      },
      " -c ");
}

TEST_CASE("input checks: a scene-file key twice, a second document, a camera that is no rotation",
          "[reliability][scene]") {
  expect_each_refused(
      {
          {"scenes/duplicate_key.yaml", ":10: images[0].camera.eye: given a second time (first at line 9)"},
          {"scenes/two_documents.yaml", ":4: ---: a second YAML document; expected one"},
          {"scenes/reflected_rotation.yaml",
           ":9: images[0].camera.rotation: not a rotation (determinant -1: a reflection)"},
          {"scenes/skewed_rotation.yaml",
           ":9: images[0].camera.rotation: not a rotation (not orthonormal: R R^T - I off by"},
          {"scenes/zero_up.yaml", ":6: images[0].camera.up: is zero; expected the direction up"},
      },
      small + " --set scene.name=");
}

TEST_CASE("input checks: an RGB-D frame whose pose mirrors", "[reliability][rgbd]") {
  TempDir dir;
  write_image_scene(dir.path / "scene.yaml", "frame.yaml");
  write_png8(dir.path / "color.png", 32, 32, 3);
  write_bytes(dir.path / "frame.yaml",
              "color: color.png\ndepth: depth.png\nintrinsics: {fx: 16, fy: 16, cx: 15.5, cy: 15.5}\n"
              "pose: [[-1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]\n");
  expect_refused(dir, small + " --no-truth --set scene.name=" + (dir.path / "scene.yaml").string(),
                 (dir.path / "frame.yaml").string(),
                 ":4: pose: not a rigid camera-to-world transform (determinant -1: a reflection)");
}

TEST_CASE("input checks: a NUL or a 50 MB value is quoted and cut in the one line", "[reliability][config][scene]") {
  TempDir dir;
  const auto file = dir.path / "input.yaml";
  const auto refused = [&](const std::string& option, const std::string& text, const std::string& what) {
    write_bytes(file, text);
    const auto r = expect_refused(dir, option + file.string(), file.string() + what, "");
    CHECK(r.err.size() < 400);
  };
  const std::string config = " -c ", scene = small + " --set scene.name=";
  SECTION("config: a NUL byte in the file") {
    refused(config, std::string("nodes: 2\nsim.frames: 1") + '\0' + "\n", ":2: a NUL byte; expected text");
  }
  SECTION("config: a NUL in a file name") {
    refused(config, "scene:\n  name: \"box\\0.yaml\"\n", ":2: scene.name: 'box\\x00.yaml' holds a NUL byte");
  }
  SECTION("config: a NUL after a number") {
    refused(config, "nodes: \"4\\0 junk\"\n", ":1: nodes: '4\\x00 junk' has a unit ('\\x00 junk')");
  }
  SECTION("config: a key with a newline") {
    refused(config, "\"ring\\nbandwidth\": 8 Gb/s\n", ":1: 'ring\\nbandwidth': unknown key");
  }
  SECTION("config: a 50 MB value") {
    refused(config, "nodes: " + huge + "\n",
            ":1: nodes: '" + huge.substr(0, 80) + "...' (52428800 bytes) is not a number");
  }
  SECTION("config: a long key (written explicitly: YAML's implicit keys stop at 1024 characters)") {
    refused(config, "? " + long_text + "\n: 1\n",
            ":1: '" + long_text.substr(0, 80) + "...' (100000 bytes): unknown key");
  }
  SECTION("config: a long file name") {
    refused(config, "scene:\n  path: " + long_text + "\n",
            ":2: scene.path: '" + long_text.substr(0, 80) + "...' (100000 bytes) is longer than 4096 bytes");
  }
  SECTION("scene file: a NUL in an image's file name") {
    refused(scene, "images:\n  - {name: a, file: \"a\\0.exr\"}\n",
            ":2: images[0].file: 'a\\x00.exr' holds a NUL byte; expected a file name");
  }
  SECTION("scene file: a 50 MB resolution") {
    refused(scene, "generator: {name: box}\noutput: {resolution: " + huge + "}\n",
            ":2: output.resolution: '" + huge.substr(0, 80) + "...' (52428800 bytes) is not a resolution");
  }
  SECTION("scene file: a key with control characters") {
    refused(scene, "generator: {name: box}\n\"\\e[2J\\r\": 1\n", ":2: '\\x1b[2J\\r': unknown key");
  }
}

TEST_CASE("input checks: a scene file's generator samples at its own scale times scene.scale", "[reliability][scene]") {
  TempDir dir;
  const auto file = dir.path / "half_box.yaml";
  write_bytes(file, "generator: {name: box, scale: 0.5}\n");
  // small sets scene.scale=0.1: the file's box at 0.5 x 0.2 is the built-in box at 0.1, frame for frame.
  const auto file_at_fifth = run_ok(dir.path / "file", " --set scene.name=" + file.string() + " --set scene.scale=0.2");
  const auto box_at_tenth = run_ok(dir.path / "box", " --set scene.name=box");
  const auto file_alone = run_ok(dir.path / "alone", " --set scene.name=" + file.string() + " --set scene.scale=1");
  CHECK(file_at_fifth == box_at_tenth);
  CHECK(file_alone != box_at_tenth);
  const auto info = run_process(timed_sim + " scene info " + file.string() + " --scale 0.2");
  CHECK_THAT(info.out, Catch::Contains("generator box at scale 0.1\n"));
}

TEST_CASE("input checks: the run folder's config.yaml reproduces the run, whatever a value holds",
          "[reliability][config]") {
  TempDir dir;
  const fs::path odd = dir.path / "odd #dir\nx";  // a comment marker and a newline in the scene's path
  fs::create_directories(odd);
  write_bytes(odd / "scene.yaml", "generator: {name: box}\n");
  const std::string bandwidth = "ring.bandwidth=8.123456789012345 Gb/s";  // more digits than a display keeps
  const auto first =
      run_ok(dir.path / "first", " --set '" + bandwidth + "' --set 'scene.name=" + (odd / "scene.yaml").string() + "'");
  const auto again = run_ok(dir.path / "again", " --config " + (dir.path / "first" / "config.yaml").string());
  CHECK(again == first);
  const auto a = we::config::Config::load((dir.path / "first" / "config.yaml").string());
  const auto b = we::config::Config::load((dir.path / "again" / "config.yaml").string());
  for (const auto& p : we::config::param_table()) CHECK(a.value_text(p.key) == b.value_text(p.key));
  CHECK(a.text("scene.name") == (odd / "scene.yaml").string());
  we::config::Config set;
  set.set(bandwidth);
  CHECK(a.real("ring.bandwidth") == set.real("ring.bandwidth"));
}
