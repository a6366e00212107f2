// Data the simulator used to trust, each case run through `warpengine-sim run` as a user would:
// inputs that are not regular files (a FIFO blocked forever).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include <sys/stat.h>

#include "bad_files.hpp"
#include "common/process.hpp"
#include "refusal.hpp"

using namespace we::test;
namespace fs = std::filesystem;

namespace {

// A scene of one EXR, a.exr, in `dir`, and the arguments of a run of it.
std::string one_image_run(const TempDir& dir) {
  write_image_scene(dir.path / "scene.yaml", "a.exr");
  return small + " --no-truth --set scene.name=" + (dir.path / "scene.yaml").string();
}

// A FIFO at `p`, which nothing ever writes: opening it for reading would block for good.
void make_fifo(const fs::path& p) { REQUIRE(::mkfifo(p.c_str(), 0600) == 0); }

}  // namespace

TEST_CASE("data checks: an input that is a FIFO or a device is refused without being opened", "[reliability][data]") {
  TempDir dir;
  const std::string expected = "not a regular file; expected a regular file";
  SECTION("an EXR that is a FIFO") {
    const std::string args = one_image_run(dir);
    make_fifo(dir.path / "a.exr");
    expect_refused(dir, args, (dir.path / "a.exr").string(), "is a FIFO (named pipe), " + expected);
  }
  SECTION("an EXR that is a character device") {
    write_image_scene(dir.path / "scene.yaml", "/dev/zero");
    expect_refused(dir, small + " --no-truth --set scene.name=" + (dir.path / "scene.yaml").string(), "/dev/zero",
                   "is a character device, " + expected);
  }
  SECTION("a mesh that is a FIFO") {
    make_fifo(dir.path / "m.obj");
    expect_refused(dir, small + " --set scene.name=" + (dir.path / "m.obj").string(), (dir.path / "m.obj").string(),
                   "is a FIFO (named pipe), " + expected);
  }
  SECTION("a scene file that is a FIFO") {
    make_fifo(dir.path / "scene.yaml");
    expect_refused(dir, small + " --set scene.name=" + (dir.path / "scene.yaml").string(),
                   (dir.path / "scene.yaml").string(), "is a FIFO (named pipe), " + expected);
  }
  SECTION("an RGB-D frame's depth PNG that is a FIFO") {
    write_image_scene(dir.path / "scene.yaml", "frame.yaml");
    write_rgbd_yaml(dir.path / "frame.yaml", "color.png", "depth.png");
    write_png8(dir.path / "color.png", 32, 32, 3);
    make_fifo(dir.path / "depth.png");
    expect_refused(dir, small + " --no-truth --set scene.name=" + (dir.path / "scene.yaml").string(),
                   (dir.path / "frame.yaml").string() + ": depth: " + (dir.path / "depth.png").string(),
                   "is a FIFO (named pipe), " + expected);
  }
}

