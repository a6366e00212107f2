// Data the simulator used to trust, each case run through `warpengine-sim run` as a user would: an
// EXR's header depth ranges checked like its pixels, NaN colours, depths all before the hither
// plane, inputs that are not regular files (a FIFO blocked forever), the scene cache's checksum and
// a cache that cannot be written, degenerate and overflowing meshes, and a huge polygon.
#include <sys/stat.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "bad_files.hpp"
#include "common/process.hpp"
#include "refusal.hpp"
#include "scenes/import.hpp"
#include "scenes/png_image.hpp"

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

// The entries (EXRs) of a scene cache folder.
std::vector<fs::path> cached_images(const fs::path& cache) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(cache / "scenes"))
    if (e.path().extension() == ".exr") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// A run of the plane unit scene with the scene cache at `cache`, into `out`; its result.
ProcessResult run_plane(const fs::path& cache, const fs::path& out) {
  return run_process("WARPENGINE_CACHE=" + cache.string() + " " + timed_sim + " run" + small +
                     " --no-truth --set scene.name=plane -o " + out.string());
}

}  // namespace

TEST_CASE("data checks: an EXR's header tile depth ranges are checked, not trusted", "[reliability][exr][data]") {
  TempDir dir;
  const auto exr = dir.path / "a.exr";
  const std::string args = one_image_run(dir);
  const auto refused = [&](const std::string& what) { expect_refused(dir, args, exr.string(), what); };
  // The good image is 2 x 2 tiles, every depth 2: ranges (2, 2) four times.
  SECTION("a NaN range") {
    write_exr_with_ranges(exr, [](std::vector<float>& r) { r[0] = std::numeric_limits<float>::quiet_NaN(); });
    refused("header attribute weTileDepthRange: tile (0, 0) has depth range (nan, 2); expected 0 <= min <= max");
  }
  SECTION("a negative range") {
    write_exr_with_ranges(exr, [](std::vector<float>& r) { r[2] = -1; });
    refused("header attribute weTileDepthRange: tile (1, 0) has depth range (-1, 2); expected 0 <= min <= max");
  }
  SECTION("min above max") {
    write_exr_with_ranges(exr, [](std::vector<float>& r) { r[4] = 3, r[5] = 1; });
    refused("header attribute weTileDepthRange: tile (0, 1) has depth range (3, 1); expected 0 <= min <= max");
  }
  SECTION("a range too few") {
    write_exr_with_ranges(exr, [](std::vector<float>& r) { r.resize(6); });
    refused(
        "header attribute weTileDepthRange holds 6 numbers; expected 8, the (min, max) depth of each of the "
        "image's 2x2 tiles of 16x16 pixels");
  }
  SECTION("a valid-looking range narrower than its tile's pixels, found when they are read") {
    write_exr_with_ranges(exr, [](std::vector<float>& r) { r[6] = 2.5, r[7] = 3; });
    refused("depth 2 at pixel (16, 16) is outside its tile's range (2.5, 3) in header attribute weTileDepthRange");
  }
}

TEST_CASE("data checks: NaN and infinite colours are refused like NaN depths", "[reliability][exr][data]") {
  TempDir dir;
  const auto exr = dir.path / "a.exr";
  const std::string args = one_image_run(dir);
  SECTION("NaN") {
    write_edited_exr(exr,
                     [](we::ibrw::DepthImage& img) { img.color.at(3, 4).g = std::numeric_limits<float>::quiet_NaN(); });
    expect_refused(dir, args, exr.string(), "bad colour (0.5, nan, 0.125) at pixel (3, 4); expected finite R, G, B");
  }
  SECTION("infinite") {
    write_edited_exr(exr,
                     [](we::ibrw::DepthImage& img) { img.color.at(3, 4).r = std::numeric_limits<float>::infinity(); });
    expect_refused(dir, args, exr.string(), "bad colour (inf, 0.25, 0.125) at pixel (3, 4); expected finite R, G, B");
  }
}

TEST_CASE("data checks: an image whose depths all lie before the hither plane is refused", "[reliability][exr][data]") {
  TempDir dir;
  const auto exr = dir.path / "a.exr";
  const std::string args = one_image_run(dir);
  const std::string what =
      "every depth is below the hither plane (0.001; the largest is 1e-09), so the warp would "
      "cull every sample";
  SECTION("the project's tiled EXR, by its header's ranges") {
    write_edited_exr(exr, [](we::ibrw::DepthImage& img) { std::fill(img.depth.begin(), img.depth.end(), 1e-9f); });
    expect_refused(dir, args, exr.string(), what);
  }
  SECTION("a scanline EXR without ranges, by its pixels") {
    write_exr_channels(exr, {{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::HALF}, {"Z", Imf::FLOAT}}, 1e-9f);
    expect_refused(dir, args, exr.string(), what);
  }
}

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
  SECTION("a config file that is a FIFO") {
    make_fifo(dir.path / "c.yaml");
    expect_refused(dir, small + " -c " + (dir.path / "c.yaml").string(), (dir.path / "c.yaml").string(),
                   "cannot open config file: is a FIFO (named pipe), " + expected);
  }
  SECTION("an RGB-D description that is a FIFO") {
    write_image_scene(dir.path / "scene.yaml", "frame.yaml");
    make_fifo(dir.path / "frame.yaml");
    expect_refused(dir, small + " --no-truth --set scene.name=" + (dir.path / "scene.yaml").string(),
                   (dir.path / "frame.yaml").string(), "is a FIFO (named pipe), " + expected);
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

TEST_CASE("data checks: a damaged byte in a cached image is found by its checksum and the image made again",
          "[reliability][cache][data]") {
  TempDir dir;
  const auto cache = dir.path / "cache";
  const auto first = run_plane(cache, dir.path / "first");
  INFO(first.err);
  REQUIRE(first.exit_code == 0);
  const auto images = cached_images(cache);
  REQUIRE(images.size() == 1);
  REQUIRE(fs::exists(images[0].string() + ".sum"));
  const std::string good = slurp(images[0]);
  // One bit of the camera's focal length in the header: OpenEXR reads the file without complaint.
  std::string bad = good;
  const std::string attribute("weIntrinsics\0m33d\0", 18);
  const auto at = bad.find(attribute);
  REQUIRE(at != std::string::npos);
  bad[at + attribute.size() + 4 + 6] ^= 0x10;
  write_bytes(images[0], bad);

  const auto second = run_plane(cache, dir.path / "second");
  INFO(second.err);
  CHECK(second.exit_code == 0);
  CHECK_THAT(second.err, !Catch::Contains("warning") && !Catch::Contains("error"));
  CHECK(slurp(images[0]) == good);  // made again, and written over the damaged one
  CHECK(slurp(dir.path / "second" / "stats.csv") == slurp(dir.path / "first" / "stats.csv"));
}

TEST_CASE("data checks: a scene cache that cannot be written: the run goes on without it, with one warning",
          "[reliability][cache][data]") {
  TempDir dir;
  const auto writable = run_plane(dir.path / "cache", dir.path / "cached");
  INFO(writable.err);
  REQUIRE(writable.exit_code == 0);
  // A regular file where the cache folder should be: nothing can be made under it, not even by root.
  write_bytes(dir.path / "not_a_folder", "");
  const auto r = run_plane(dir.path / "not_a_folder", dir.path / "uncached");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  // One warning (the images' and the tile records' writes both fail), beside the progress lines.
  std::vector<std::string> warnings;
  std::istringstream err(r.err);
  for (std::string line; std::getline(err, line);)
    if (line.find("warning") != std::string::npos) warnings.push_back(line);
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::StartsWith("warpengine-sim: warning: "));
  CHECK_THAT(warnings[0], Catch::Contains((dir.path / "not_a_folder").string()));
  CHECK_THAT(warnings[0], Catch::EndsWith("; going on without the scene cache"));
  CHECK(slurp(dir.path / "uncached" / "stats.csv") == slurp(dir.path / "cached" / "stats.csv"));
}

TEST_CASE("data checks: meshes with no area or overflowing coordinates are refused", "[reliability][mesh][data]") {
  expect_each_refused(
      {
          {"meshes/degenerate_faces.obj",
           "all 4 triangles have zero area (their vertices coincide or are collinear); "
           "expected a surface"},
          {"meshes/huge_vertex.obj",
           "vertex (1e+31, 0, 0): not finite or too large; expected coordinates within "
           "+-1e+12"},
          {"meshes/infinite_vertex.ply", "vertex (inf, 0, 0): not finite or too large"},
      },
      small + " --set scene.name=");
}

TEST_CASE("data checks: a polygon of 400000 vertices is split into n - 2 triangles, none a sliver across it",
          "[reliability][mesh][data]") {
  TempDir dir;
  const auto obj = dir.path / "polygon.obj";
  constexpr int n = 400000;
  {
    std::ofstream out(obj);
    for (int k = 0; k < n; ++k)
      out << "v " << std::cos(2 * M_PI * k / n) << ' ' << std::sin(2 * M_PI * k / n) << " 0\n";
    out << 'f';
    for (int k = 1; k <= n; ++k) out << ' ' << k;
    out << '\n';
  }
  const auto mesh = we::scenes::read_mesh(obj.string());
  REQUIRE(mesh.triangles.size() == n - 2);
  CHECK(mesh.triangles.front() == glm::uvec3(0, 1, 2));
  // The triangles' longest edges add up to about the perimeter a level of the split (19 levels);
  // as a fan from vertex 0 (what took 30 s to ray cast at 100000) they add up to about n.
  double longest = 0;
  for (const auto& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    longest += std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
  }
  CHECK(longest < 20 * 2 * M_PI);
}
