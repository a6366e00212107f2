// Import of a user's data: PLY (ASCII and binary) and OBJ meshes (through Assimp) become scenes; RGB-D frames
// (colour PNG, 16-bit depth PNG, intrinsics and pose) become reference images; bad files are errors.
#include <fmt/format.h>
#include <stb/stb_image_write.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/import.hpp"
#include "scenes/png_image.hpp"
#include "scenes/scene.hpp"
#include "test_files.hpp"
#include "test_util.hpp"

using namespace we;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace we::scenes::test;

namespace {

template <typename T>
void put(std::ofstream& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  out.write(b, sizeof(T));
}

void write_ply_binary(const std::string& path, bool big, bool truncate = false) {
  std::ofstream out(path, std::ios::binary);
  out << ply_header(big ? "binary_big_endian" : "binary_little_endian");
  for (int v = 0; v < 8; ++v) {
    for (int k = 0; k < 3; ++k) put<float>(out, kCube[v][k], big);
    for (int c : {30 * v, 128, 255}) put<std::uint8_t>(out, static_cast<std::uint8_t>(c), big);
  }
  for (int f = 0; f < (truncate ? 3 : 6); ++f) {
    put<std::uint8_t>(out, 4, big);
    for (int k = 0; k < 4; ++k) put<std::int32_t>(out, kQuads[f][k], big);
  }
}

}  // namespace

TEST_CASE("scenes: PLY meshes, ASCII and binary in either byte order, read the same", "[scenes][import]") {
  scenes::test::TempDir dir;
  write_ply_ascii(dir.file("a.ply"));
  write_ply_binary(dir.file("le.ply"), false);
  write_ply_binary(dir.file("be.ply"), true);
  const auto a = scenes::read_mesh(dir.file("a.ply"));
  REQUIRE(a.triangles.size() == 12);  // six quads as fans
  REQUIRE(a.colors.size() == 8);
  CHECK(a.colors[0].x == 0);
  CHECK(a.colors[3].z == Approx(1));
  CHECK(a.colors[2].y == Approx(scenes::srgb_decode(128 / 255.0f)));  // sRGB in the file, linear in memory
  for (const char* f : {"le.ply", "be.ply"}) {
    const auto b = scenes::read_mesh(dir.file(f));
    CHECK(b.positions == a.positions);
    CHECK(b.triangles == a.triangles);
    CHECK(b.colors == a.colors);
  }
}

TEST_CASE("scenes: an imported mesh becomes a scene with images around it", "[scenes][import]") {
  scenes::test::TempDir dir;
  write_ply_ascii(dir.file("cube.ply"));
  const auto s = scenes::Scene::open(dir.file("cube.ply"), 1, {{"images", 6}, {"size", 32}});
  REQUIRE(s.image_count() == 7);  // six around, one above
  CHECK(s.name() == "cube");
  for (std::size_t i = 0; i < s.image_count(); ++i) {
    const auto img = s.image(i);
    CHECK(std::isfinite(img->z(16, 16)));  // the object is in the middle of every view
    CHECK(std::isinf(img->z(0, 0)));       // and the corners see past it
  }
  CHECK(s.cached(0));
  for (const auto& f : s.path_cameras("typ")) CHECK(s.cell_of(f.center()));
  REQUIRE_THROWS_WITH(scenes::Scene::open(dir.file("cube.ply"), 1, {{"sides", 3}}),
                      Contains("option sides=3: unknown"));
}

TEST_CASE("scenes: OBJ meshes: polygons, negative indices, vertex colours or a colour field", "[scenes][import]") {
  scenes::test::TempDir dir;
  std::ofstream(dir.file("c.obj")) << "# quad\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\nvn 0 0 1\n"
                                      "f 1//1 2//1 3//1 4//1\nf -4 -2 -1\n";
  const auto m = scenes::read_mesh(dir.file("c.obj"));
  CHECK(m.triangles.size() == 3);
  // "f -4 -2 -1": vertices 1, 3 and 4 (Assimp gives the face's corners their own vertices where
  // their normals differ from the first face's).
  const glm::uvec3 t = m.triangles[2];
  CHECK(m.positions[t.x] == glm::vec3(0, 0, 0));
  CHECK(m.positions[t.y] == glm::vec3(1, 1, 0));
  CHECK(m.positions[t.z] == glm::vec3(0, 1, 0));
  CHECK(m.colors.at(m.triangles[0].y) == glm::vec3(0, 1, 0));
  std::ofstream(dir.file("plain.obj")) << "v 0 0 0\nv 5 0 0\nv 5 5 0\nv 0 5 0\nf 1 2 3 4\n";
  const auto plain = scenes::read_mesh(dir.file("plain.obj"));
  REQUIRE(plain.colors.size() == 4);
  CHECK(plain.colors[0] != plain.colors[2]);  // textured, not flat
  const auto up = scenes::read_mesh(dir.file("c.obj"), true);
  CHECK(up.positions[m.triangles[2].z] == glm::vec3(0, 0, 1));  // +y up turned to +z up
}

TEST_CASE("scenes: bad meshes are errors naming the file", "[scenes][import]") {
  scenes::test::TempDir dir;
  std::ofstream(dir.file("bad.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 7\n";
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("bad.obj")),
                      dir.file("bad.obj") +
                          ": cannot read the mesh: OBJ: vertex index out of range; "
                          "expected an OBJ, PLY, glTF 2.0 or GLB file with faces");
  std::ofstream(dir.file("bad2.obj")) << "v 0 0\n";
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("bad2.obj")),
                      Contains(dir.file("bad2.obj") + ": cannot read the mesh: "));
  write_ply_binary(dir.file("cut.ply"), false, true);
  // Assimp reads the missing faces from past the end: an index out of range.
  REQUIRE_THROWS_WITH(
      scenes::read_mesh(dir.file("cut.ply")),
      StartsWith(dir.file("cut.ply") + ": face 3: vertex index ") && Contains("(is the file truncated or corrupt?)"));
  std::ofstream(dir.file("no.ply")) << "plyx\n";
  // No end_header: refused before Assimp reads it (its PLY reader spins on such a header).
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("no.ply")),
                      dir.file("no.ply") +
                          ": no end_header line in its first MiB; expected a PLY header ending in "
                          "end_header (a truncated header?)");
  // PLY headers Assimp's PLY reader spun on for good or overran the heap with (all found by
  // fuzzing), refused before Assimp reads them, naming the header's line.
  const struct {
    const char *name, *header, *what;
  } bad_headers[] = {
      // A property before any element (it spun when the file also ended at its end_header).
      {"orphan.ply", "ply\nformat binary_little_endian 1.0\nproperty float x\nend_header\n",
       "header line 3: a property before any element; expected each property line after the element line it "
       "belongs to"},
      // The file ending at end_header, no line end after it (it spun so after a malformed line).
      {"end.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float z\nend_header",
       "header line 5: end_header ends the file without a line end; expected a line end after it, then the data "
       "(is the file truncated?)"},
      // An element declared twice: Assimp sized the vertices by one declaration and wrote them by
      // the other, past the end of its block (the heap damage AddressSanitizer saw only later).
      {"twice.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float z\nelement vertex 6\nproperty "
       "float x\nend_header\n",
       "header line 5: element 'vertex' declared again (first on line 3); expected each element once"},
      // An element line without its count: Assimp took the name for it and asked for 11 GB.
      {"nocount.ply", "ply\nformat ascii 1.0\nelement 444444440\nend_header\n",
       "header line 3: 'element 444444440': expected element NAME COUNT, the count a whole number"},
      {"big.ply", "ply\nformat ascii 1.0\nelement vertex 444444440\nproperty float x\nend_header\n0\n",
       "header line 3: element 'vertex' of 444444440 instances in a file of 76 bytes; expected at most one instance "
       "a byte (is the count corrupt?)"},
  };
  for (const auto& b : bad_headers) {
    std::ofstream(dir.file(b.name), std::ios::binary) << b.header;
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file(b.name)), dir.file(b.name) + ": " + b.what);
  }
  std::ofstream(dir.file("empty.obj")) << "v 0 0 0\n";
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("empty.obj")), Contains(dir.file("empty.obj") + ": "));
}

TEST_CASE("scenes: an RGB-D frame becomes a reference image with its camera", "[scenes][import][rgbd]") {
  scenes::test::TempDir dir;
  write_rgbd(dir);
  const auto img = scenes::read_rgbd_frame(dir.file("frame.yaml"));
  REQUIRE(img.width() == 32);
  REQUIRE(img.height() == 24);
  CHECK(std::isnan(img.z(0, 0)));  // depth 0: no measurement, no sample
  CHECK(img.z(3, 5) == 2.5f);
  CHECK(img.z(20, 5) == 4.0f);
  CHECK(img.color.at(1, 0).y == Approx(scenes::srgb_decode(200 / 255.0f)).epsilon(1e-3));
  // OpenCV's intrinsics (the default): its centre (15.5, 11.5) is ours, (16, 12).
  CHECK(img.camera.intrinsics().cx == 16);
  CHECK(img.camera.intrinsics().cy == 12);
  write_rgbd(dir, "convention: pixel_corner\n");  // already ours: taken as they are
  CHECK(scenes::read_rgbd_camera(dir.file("frame.yaml")).intrinsics().cx == 15.5);
  write_rgbd(dir, "convention: opencv\n");
  CHECK(scenes::read_rgbd_camera(dir.file("frame.yaml")).intrinsics().cx == 16);
  write_rgbd(dir);
  // The pose is camera to world: the camera looks along world +x from (2, 3, 1.5), image down is -z.
  CHECK(img.camera.center() == glm::dvec3(2, 3, 1.5));
  CHECK(img.camera.forward().x == Approx(1));
  const glm::dvec3 x = img.camera.unproject(20.5, 5.5, 4.0);
  const glm::dvec3 back = scenes::read_rgbd_camera(dir.file("frame.yaml")).project(x);
  CHECK(std::abs(back.x - 20.5) < 1e-9);
  CHECK(std::abs(back.y - 5.5) < 1e-9);
  CHECK(x.z > 1.5);  // above the image centre row (v < cy): higher in the world

  // In a scene file, an image may be an RGB-D frame.
  std::ofstream(dir.file("s.yaml")) << "images:\n  - name: kinect\n    file: frame.yaml\n";
  const auto s = scenes::Scene::from_file(dir.file("s.yaml"));
  CHECK(s.image(0)->z(3, 5) == 2.5f);
  CHECK(s.reader(0)->read(3, 5, 1, 1).depth.at(0) == 2.5f);
  CHECK(s.image_camera(0).intrinsics().fy == 31);
}

TEST_CASE("scenes: bad RGB-D frames are errors naming the file and key", "[scenes][import][rgbd]") {
  scenes::test::TempDir dir;
  SECTION("colour and depth of different sizes") {
    write_rgbd(dir, "", 30);
    REQUIRE_THROWS_WITH(
        scenes::read_rgbd_frame(dir.file("frame.yaml")),
        dir.file("frame.yaml") + ": color is 32x24 but depth is 30x24; expected the same size (registered frames)");
  }
  SECTION("an 8-bit depth image") {
    write_rgbd(dir);
    std::filesystem::copy_file(dir.file("color.png"), dir.file("depth.png"),
                               std::filesystem::copy_options::overwrite_existing);
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("frame.yaml")), Contains("depth.png: not a 16-bit image"));
  }
  SECTION("a bad key, a bad pose") {
    write_rgbd(dir, "colour: x.png\n");
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("frame.yaml")),
                        Contains(dir.file("frame.yaml") + ":6: colour: unknown key"));
    std::ofstream(dir.file("f2.json"))
        << R"({"color": "color.png", "depth": "depth.png", "intrinsics": [30, 30, 16, 12],)"
           "\n"
           R"( "pose": [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]})";
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("f2.json")),
                        Contains(dir.file("f2.json") + ":2: pose: not a rigid camera-to-world transform"));
  }
  SECTION("an unknown camera convention") {
    write_rgbd(dir, "convention: opengl\n");
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("frame.yaml")),
                        dir.file("frame.yaml") +
                            ":6: convention: 'opengl' is not a camera convention; expected opencv "
                            "(pixel centres at integers) or pixel_corner (centres at i + 0.5)");
  }
  SECTION("missing intrinsics") {
    std::ofstream(dir.file("f3.yaml")) << "color: c.png\ndepth: d.png\n";
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("f3.yaml")), dir.file("f3.yaml") + ":1: intrinsics: missing");
  }
}
