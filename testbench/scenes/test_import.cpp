// Import of a user's data: PLY (ASCII and binary) and OBJ meshes become scenes; RGB-D frames
// (colour PNG, 16-bit depth PNG, intrinsics and pose) become reference images; bad files are errors.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <stb/stb_image_write.h>

#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/import.hpp"
#include "scenes/scene.hpp"
#include "test_util.hpp"

using namespace we;
using Catch::Matchers::Contains;

namespace {

const float kCube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

std::string ply_header(const char* format) {
  return fmt::format("ply\nformat {} 1.0\ncomment a unit cube\nelement vertex 8\nproperty float x\nproperty float y\n"
                     "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 6\n"
                     "property list uchar int vertex_indices\nend_header\n",
                     format);
}

void write_ply_ascii(const std::string& path) {
  std::ofstream out(path);
  out << ply_header("ascii");
  for (int v = 0; v < 8; ++v) out << kCube[v][0] << " " << kCube[v][1] << " " << kCube[v][2] << " " << 30 * v << " 128 255\n";
  for (const auto& q : kQuads) out << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
}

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

std::uint32_t crc32(const std::string& s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1)));
  }
  return ~c;
}

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// A 16-bit greyscale PNG (stb writes only 8-bit): zlib stored blocks, no compression.
void write_png16(const std::string& path, int w, int h, const std::vector<std::uint16_t>& px) {
  std::string raw;
  for (int j = 0; j < h; ++j) {
    raw += '\0';  // filter: none
    for (int i = 0; i < w; ++i) {
      const std::uint16_t v = px[static_cast<std::size_t>(j) * w + i];
      raw += static_cast<char>(v >> 8);
      raw += static_cast<char>(v & 0xFF);
    }
  }
  std::string z = "\x78\x01";
  for (std::size_t off = 0; off < raw.size() || off == 0; off += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - off);
    z += static_cast<char>(off + n >= raw.size() ? 1 : 0);
    z += static_cast<char>(n & 0xFF), z += static_cast<char>(n >> 8);
    z += static_cast<char>(~n & 0xFF), z += static_cast<char>((~n >> 8) & 0xFF);
    z += raw.substr(off, n);
    if (n == 0) break;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  z += be32((b << 16) | a);
  auto chunk = [](const std::string& type, const std::string& data) {
    return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(w) + be32(h) + std::string("\x10\x00\x00\x00\x00", 5);
  std::ofstream(path, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << chunk("IHDR", ihdr) << chunk("IDAT", z)
                                        << chunk("IEND", "");
}

// A 32 x 24 RGB-D frame: depth 2.5 m on the left half, 4 m on the right, one pixel unmeasured.
void write_rgbd(const scenes::test::TempDir& dir, const std::string& extra = "", int depth_width = 32) {
  std::vector<unsigned char> rgb(32 * 24 * 3);
  for (std::size_t p = 0; p < 32 * 24; ++p) rgb[3 * p] = static_cast<unsigned char>(p % 256), rgb[3 * p + 1] = 200, rgb[3 * p + 2] = 10;
  stbi_write_png(dir.file("color.png").c_str(), 32, 24, 3, rgb.data(), 32 * 3);
  std::vector<std::uint16_t> d(static_cast<std::size_t>(depth_width) * 24);
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < depth_width; ++i) d[static_cast<std::size_t>(j) * depth_width + i] = i < 16 ? 2500 : 4000;
  d[0] = 0;
  write_png16(dir.file("depth.png"), depth_width, 24, d);
  std::ofstream(dir.file("frame.yaml")) << "color: color.png\ndepth: depth.png\ndepth_scale: 1000\n"
                                           "intrinsics: {fx: 30, fy: 31, cx: 16.5, cy: 11.5}\n"
                                           "pose: [[0, 0, 1, 2], [-1, 0, 0, 3], [0, -1, 0, 1.5], [0, 0, 0, 1]]\n"
                                        << extra;
}

}  // namespace

TEST_CASE("PLY meshes, ASCII and binary in either byte order, read the same", "[scenes][import]") {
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

TEST_CASE("an imported mesh becomes a scene with images around it", "[scenes][import]") {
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
  REQUIRE_THROWS_WITH(scenes::Scene::open(dir.file("cube.ply"), 1, {{"sides", 3}}), Contains("option sides=3: unknown"));
}

TEST_CASE("OBJ meshes: polygons, negative indices, vertex colours or a colour field", "[scenes][import]") {
  scenes::test::TempDir dir;
  std::ofstream(dir.file("c.obj")) << "# quad\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\nvn 0 0 1\n"
                                      "f 1//1 2//1 3//1 4//1\nf -4 -2 -1\n";
  const auto m = scenes::read_mesh(dir.file("c.obj"));
  CHECK(m.triangles.size() == 3);
  CHECK(m.triangles[2] == glm::uvec3(0, 2, 3));
  CHECK(m.colors.at(1) == glm::vec3(0, 1, 0));
  std::ofstream(dir.file("plain.obj")) << "v 0 0 0\nv 5 0 0\nv 5 5 0\nv 0 5 0\nf 1 2 3 4\n";
  const auto plain = scenes::read_mesh(dir.file("plain.obj"));
  REQUIRE(plain.colors.size() == 4);
  CHECK(plain.colors[0] != plain.colors[2]);  // textured, not flat
  const auto up = scenes::read_mesh(dir.file("c.obj"), true);
  CHECK(up.positions[3] == glm::vec3(0, 0, 1));  // +y up turned to +z up
}

TEST_CASE("bad meshes are errors naming the file", "[scenes][import]") {
  scenes::test::TempDir dir;
  std::ofstream(dir.file("bad.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 7\n";
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("bad.obj")), dir.file("bad.obj") + ":4: f: vertex index 6 out of range (3 vertices)");
  std::ofstream(dir.file("bad2.obj")) << "v 0 0\n";
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("bad2.obj")), Contains(dir.file("bad2.obj") + ":1: v: 2 numbers"));
  write_ply_binary(dir.file("cut.ply"), false, true);
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("cut.ply")), dir.file("cut.ply") + ": face 3: unexpected end of file (truncated?)");
  std::ofstream(dir.file("no.ply")) << "plyx\n";
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("no.ply")), Contains("not a PLY file"));
  std::ofstream(dir.file("empty.obj")) << "v 0 0 0\n";
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("empty.obj")), Contains("no faces"));
}

TEST_CASE("an RGB-D frame becomes a reference image with its camera", "[scenes][import][rgbd]") {
  scenes::test::TempDir dir;
  write_rgbd(dir);
  const auto img = scenes::read_rgbd_frame(dir.file("frame.yaml"));
  REQUIRE(img.width() == 32);
  REQUIRE(img.height() == 24);
  CHECK(std::isinf(img.z(0, 0)));  // depth 0: no measurement
  CHECK(img.z(3, 5) == 2.5f);
  CHECK(img.z(20, 5) == 4.0f);
  CHECK(img.color.at(1, 0).y == Approx(scenes::srgb_decode(200 / 255.0f)).epsilon(1e-3));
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
  CHECK(s.image_camera(0).intrinsics().fy == 31);
}

TEST_CASE("bad RGB-D frames are errors naming the file and key", "[scenes][import][rgbd]") {
  scenes::test::TempDir dir;
  SECTION("colour and depth of different sizes") {
    write_rgbd(dir, "", 30);
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("frame.yaml")), dir.file("frame.yaml") + ": color is 32x24 but depth is 30x24; expected the same size (registered frames)");
  }
  SECTION("an 8-bit depth image") {
    write_rgbd(dir);
    std::filesystem::copy_file(dir.file("color.png"), dir.file("depth.png"), std::filesystem::copy_options::overwrite_existing);
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("frame.yaml")), Contains("depth.png: not a 16-bit image"));
  }
  SECTION("a bad key, a bad pose") {
    write_rgbd(dir, "colour: x.png\n");
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("frame.yaml")), Contains(dir.file("frame.yaml") + ":6: colour: unknown key"));
    std::ofstream(dir.file("f2.json")) << R"({"color": "color.png", "depth": "depth.png", "intrinsics": [30, 30, 16, 12],)"
                                          "\n" R"( "pose": [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]})";
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("f2.json")), Contains(dir.file("f2.json") + ":2: pose: not a rigid camera-to-world transform"));
  }
  SECTION("missing intrinsics") {
    std::ofstream(dir.file("f3.yaml")) << "color: c.png\ndepth: d.png\n";
    REQUIRE_THROWS_WITH(scenes::read_rgbd_frame(dir.file("f3.yaml")), dir.file("f3.yaml") + ":1: intrinsics: missing");
  }
}
