// The bad-input corpus, run through `warpengine-sim run` as a user would: every case is refused with
// one line on stderr that names the bad file and what is wrong with it, exit code 2, and no run
// folder (nor a staging folder) left behind. Text cases live in corpus/; binary ones are made here.
#include <catch2/catch.hpp>
#include <filesystem>
#include <vector>

#include "bad_files.hpp"
#include "common/process.hpp"
#include "refusal.hpp"
#include "scenes/png_image.hpp"

using namespace we::test;
namespace fs = std::filesystem;

TEST_CASE("bad input: configs are refused naming file, line, key and what was expected", "[reliability][config]") {
  expect_each_refused(
      {
          {"configs/unknown_key.yaml", ":3: ring.bandwith: unknown key (did you mean ring.bandwidth?)"},
          {"configs/wrong_type.yaml", ":2: nodes: 'four' is not a number"},
          {"configs/list_for_number.yaml", ":2: nodes: expected a integer value, not a list"},
          {"configs/bad_unit.yaml", ":3: ring.bandwidth:"},
          {"configs/out_of_range.yaml", ":2: nodes: 5000 is out of range; expected 1 to 1024"},
          {"configs/region_smaller_than_tile.yaml", ":3: region.width: 8 is not a multiple of tile.size (16)"},
          {"configs/quantum_longer_than_frame.yaml", ":3: sim.quantum: 50 ms is not shorter than a frame"},
          {"configs/malformed.yaml", "malformed YAML"},
          {"configs/section_as_value.yaml", ":2: ring: is a section; expected a map of its keys"},
          {"configs/map_as_key.yaml", ":2: expected a key name"},
      },
      " -c ");
}

TEST_CASE("bad input: scene files are refused naming file, line and key", "[reliability][scene]") {
  expect_each_refused(
      {
          {"scenes/cell_without_images.yaml", ":8: cells[0].images: expected a list of image or panorama names"},
          {"scenes/one_keyframe.yaml", ":7: paths[0].keyframes: expected a list of at least two keyframes"},
          {"scenes/nan_camera.yaml", ":6: images[0].camera.eye[0]:"},
          {"scenes/nan_keyframe.yaml", ":7: paths[0].keyframes[0].eye[2]:"},
      },
      small + " --set scene.name=");
}

TEST_CASE("bad input: a missing image file is refused when the host first needs it", "[reliability][scene]") {
  TempDir dir;
  // Inside the simulation, where the kernel would make a multi-line report of it: still one line.
  const auto f = in_corpus("scenes/missing_image.yaml");
  expect_refused(dir, small + " --no-truth --set scene.name=" + f, in_corpus("scenes/nowhere.exr"), "no such file");
}

TEST_CASE("bad input: a good EXR runs, so each defect below is what the refusal is about", "[reliability][exr]") {
  TempDir dir;
  we::scenes::write_depth_image((dir.path / "a.exr").string(), good_depth_image());
  write_image_scene(dir.path / "scene.yaml", "a.exr");
  const auto r =
      run_process(timed_sim + " run" + small + " --no-truth --set scene.name=" + (dir.path / "scene.yaml").string() +
                  " -o " + (dir.path / "run").string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(dir.path / "run" / "stats.csv"));
}

TEST_CASE("bad input: EXR depth images are refused naming the file and the defect", "[reliability][exr]") {
  TempDir dir;
  const auto exr = dir.path / "a.exr";
  const auto scene = dir.path / "scene.yaml";
  write_image_scene(scene, "a.exr");
  const std::string args = small + " --no-truth --set scene.name=" + scene.string();
  const auto refused = [&](const std::string& what) { expect_refused(dir, args, exr.string(), what); };
  const Imf::PixelType H = Imf::HALF, F = Imf::FLOAT, U = Imf::UINT;

  SECTION("truncated to half its bytes") {
    write_truncated_exr(exr, 0.5);
    refused("truncated");
  }
  SECTION("truncated inside its header") {
    write_truncated_exr(exr, 0.02);
    refused("not a readable OpenEXR file");
  }
  SECTION("not an EXR at all") {
    write_bytes(exr, "P6 32 32 255\n");
    refused("no OpenEXR magic number");
  }
  SECTION("an empty file") {
    write_bytes(exr, "");
    refused("no OpenEXR magic number");
  }
  SECTION("no Z") {
    write_exr_channels(exr, {{"R", H}, {"G", H}, {"B", H}});
    refused("missing channel Z");
  }
  SECTION("Z as half") {
    write_exr_channels(exr, {{"R", H}, {"G", H}, {"B", H}, {"Z", H}});
    refused("channel Z is half; expected float");
  }
  SECTION("Z as unsigned int") {
    write_exr_channels(exr, {{"R", H}, {"G", H}, {"B", H}, {"Z", U}});
    refused("channel Z is uint; expected float");
  }
  SECTION("R as unsigned int") {
    write_exr_channels(exr, {{"R", U}, {"G", H}, {"B", H}, {"Z", F}});
    refused("channel R is uint; expected half or float");
  }
  SECTION("Z at half the resolution of R, G, B") {
    write_exr_channels(exr, {{"R", H}, {"G", H}, {"B", H}, {"Z", F, 2}});
    refused("channel Z is subsampled 2x2");
  }
  SECTION("a negative depth (in the header's range of its tile, which is checked first)") {
    write_exr_with_depth(exr, -1.0f);
    refused("header attribute weTileDepthRange: tile (0, 0) has depth range (-1, 2)");
  }
  SECTION("a huge declared size in a small file") {
    write_exr_declaring_size(exr, 60000, 60000, 64 * 1024);
    refused("declares 60000x60000 pixels (14400 MB of depth) in a file of ");
  }
  SECTION("a huge declared size without the chunk table it needs") {
    write_exr_declaring_size(exr, 60000, 60000);
    refused("not a readable OpenEXR file");
  }
  SECTION("a declared size past the largest image") {
    write_exr_declaring_size(exr, 1 << 30, 1 << 30);
    refused("not a readable OpenEXR file");
  }
  SECTION("a camera in the scene file of another size than the file") {
    we::scenes::write_depth_image(exr.string(), good_depth_image());
    write_image_scene(scene, "a.exr", 64);
    refused("is 32x32 but the scene file's camera is 64x64");
  }
}

TEST_CASE("bad input: meshes are refused naming the file (and line) and the defect", "[reliability][mesh]") {
  expect_each_refused(
      {
          // Assimp's own messages where it refuses the file (it gives no line numbers).
          {"meshes/empty.obj",
           "cannot read the mesh: OBJ-file is too small.; expected an OBJ, PLY, glTF 2.0 or GLB file with faces"},
          {"meshes/empty.ply", "cannot read the mesh: Invalid .ply file: Unable to extract mesh data"},
          {"meshes/two_vertex_face.obj", "face 1: 2 vertices; expected at least 3"},
          {"meshes/two_vertex_face.ply", "face 1: 2 vertices; expected at least 3"},
          {"meshes/index_out_of_range.obj", "cannot read the mesh: OBJ: vertex index out of range"},
          {"meshes/nan_vertex.obj", "vertex (nan, 0, 0): not finite or too large"},
          // Assimp reads the last face's count from the missing vertex's place: a face of 1 vertex.
          {"meshes/truncated.ply", "face 0: 1 vertex; expected at least 3 (a polygon; is the file truncated?)"},
      },
      small + " --set scene.name=");
}

TEST_CASE("bad input: RGB-D frames are refused naming the description, the image and the defect",
          "[reliability][rgbd]") {
  TempDir dir;
  const auto frame = dir.path / "frame.yaml";
  const auto scene = dir.path / "scene.yaml";
  write_image_scene(scene, "frame.yaml");
  const std::string args = small + " --no-truth --set scene.name=" + scene.string();
  write_png8(dir.path / "color.png", 32, 32, 3);
  write_rgbd_yaml(frame, "color.png", "depth.png");

  SECTION("an 8-bit depth PNG") {
    write_png8(dir.path / "depth.png", 32, 32, 1);
    expect_refused(dir, args, frame.string(), "not a 16-bit image; expected a 16-bit PNG");
  }
  SECTION("an empty depth file") {
    write_bytes(dir.path / "depth.png", "");
    expect_refused(dir, args, frame.string(), "depth: " + (dir.path / "depth.png").string() + ": cannot read image");
  }
  SECTION("no depth file") {
    expect_refused(dir, args, frame.string(), "depth: " + (dir.path / "depth.png").string() + ": no such file");
  }
  SECTION("an empty description") {
    write_bytes(frame, "");
    expect_refused(dir, args, frame.string() + ": expected a map, not an empty document", "");
  }
}
