// Meshes through Assimp: OBJ with its MTL and a map_Kd texture, glTF 2.0 (.gltf and .glb, the
// texture beside it or embedded), PLY colours; the ray caster's bilinear texture sampling in linear
// light, checked against the texture itself; and the files refused, each naming the file.
#include <fmt/format.h>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "model/ibrw/metrics.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/import.hpp"
#include "scenes/png_image.hpp"
#include "scenes/raycaster.hpp"
#include "scenes/scene.hpp"
#include "scenes/texture.hpp"
#include "test_meshes.hpp"
#include "test_util.hpp"

using namespace we;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace we::scenes::test;

namespace {

// The test's own expectation of the texture at (u, v): bilinear between the four nearest texel
// centres, each decoded from sRGB first (linear light), v up from the bottom row.
glm::vec3 expected_texture(const TestTexture& t, double u, double v) {
  const double x = u * t.width - 0.5, y = (1 - v) * t.height - 0.5;
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  const double a = x - i, b = y - j;
  const auto texel = [&](int ii, int jj) {
    ii = std::clamp(ii, 0, t.width - 1), jj = std::clamp(jj, 0, t.height - 1);
    const unsigned char* p = &t.rgb[static_cast<std::size_t>(3 * (jj * t.width + ii))];
    glm::dvec3 c;
    for (int k = 0; k < 3; ++k) {
      const double s = p[k] / 255.0;  // the sRGB transfer function, written out
      c[k] = s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
    }
    return c;
  };
  return glm::vec3((1 - b) * ((1 - a) * texel(i, j) + a * texel(i + 1, j)) +
                   b * ((1 - a) * texel(i, j + 1) + a * texel(i + 1, j + 1)));
}

// The square seen face-on from above (image right +x, image up +y), magnified 2.3 times so that
// pixel centres fall between texels; its true image computed from the texture: PSNR in dB.
double square_psnr(const scenes::Mesh& mesh, double* worst = nullptr) {
  const scenes::RayCaster caster(mesh);
  const ibrw::Camera cam = ibrw::Camera::look_at(37, 29, 45, {0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  const ibrw::DepthImage got = caster.render(cam);
  const TestTexture t;
  ibrw::Image want(cam.width(), cam.height());
  // The fixed sun's diffuse light on a face of normal +z, the same at every pixel of the square.
  const float lit = scenes::light(glm::vec3(1.0f), glm::vec3(0, 0, 1)).x;
  double max_error = 0;
  for (int j = 0; j < cam.height(); ++j)
    for (int i = 0; i < cam.width(); ++i) {
      const glm::dvec3 d = cam.ray(i + 0.5, j + 0.5);
      const glm::dvec3 p = cam.center() + (-cam.center().z / d.z) * d;  // on z = 0
      REQUIRE(std::abs(p.x) < 1);
      REQUIRE(std::abs(p.y) < 1);
      const glm::vec3 c = lit * expected_texture(t, (p.x + 1) / 2, (p.y + 1) / 2);
      want.at(i, j) = c;
      const glm::vec3 e = glm::abs(got.color.at(i, j) - c);
      max_error = std::max<double>(max_error, std::max({e.x, e.y, e.z}));
    }
  if (worst) *worst = max_error;
  return ibrw::psnr(got.color, want);
}

}  // namespace

TEST_CASE("mesh import: an OBJ with its MTL's map_Kd texture", "[scenes][import][mesh]") {
  TempDir dir;
  write_textured_obj(dir.path().string());
  const auto m = scenes::read_mesh(dir.file("square.obj"));
  REQUIRE(m.triangles.size() == 2);
  REQUIRE(m.textures.size() == 1);
  CHECK(m.textures[0].width == 16);
  CHECK(m.textures[0].height == 12);
  CHECK(m.textures[0].factor == glm::vec3(1.0f));  // the MTL's Kd 0.8 left out: the texture is the colour
  CHECK(m.textures[0].texels[0].x == Approx(scenes::srgb_decode(20 / 255.0f)));  // decoded to linear light
  CHECK(m.materials[0] == scenes::Material::textured);
  REQUIRE(m.uvs.size() == m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v)  // u along x, v along y
    CHECK(m.uvs[v] == (glm::vec2(m.positions[v]) + 1.0f) / 2.0f);
}

TEST_CASE("mesh import: textures sampled bilinearly in linear light match the texture (OBJ, glTF, GLB)",
          "[scenes][import][mesh][texture]") {
  TempDir dir;
  write_textured_obj(dir.path().string());
  write_textured_gltf(dir.path().string(), false);
  write_textured_gltf(dir.path().string(), true);
  for (const char* file : {"square.obj", "square.gltf", "square.glb"}) {
    scenes::Mesh m = scenes::read_mesh(dir.file(file));
    REQUIRE(m.textures.size() == 1);
    m.textures[0].factor = glm::vec3(1.0f);  // the OBJ's Kd aside: the texture alone
    double worst = 0;
    const double p = square_psnr(m, &worst);
    INFO(file << ": PSNR " << p << " dB, largest error " << worst);
    CHECK(p >= 40);
    CHECK(worst < 0.005);  // half rounding of colours near 1 (0.0005) and float ray hits
  }
  // The glTF square's positions are +y up in the file and +z up here; its v flipped by Assimp.
  const auto obj = scenes::read_mesh(dir.file("square.obj")), glb = scenes::read_mesh(dir.file("square.glb"));
  CHECK(glb.textures[0].name == "embedded texture '*0'");
  CHECK(glb.positions.size() == 4);
  for (const auto& p : glb.positions) CHECK(p.z == 0);
}

TEST_CASE("mesh import: a material's colour alone, and a texture times its factor", "[scenes][import][mesh]") {
  TempDir dir;
  write_textured_obj(dir.path().string());
  // Kd alone: the material's colour, flat (no texture, no field).
  std::ofstream(dir.file("flat.mtl")) << "newmtl red\nKd 0.7 0.1 0.1\n";
  std::ofstream(dir.file("flat.obj")) << "mtllib flat.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n";
  const auto flat = scenes::read_mesh(dir.file("flat.obj"));
  REQUIRE(flat.colors.size() == 3);
  for (const auto& c : flat.colors) CHECK(c == glm::vec3(0.7f, 0.1f, 0.1f));
  CHECK(flat.textures.empty());
  // A textured square scaled by its factor (the MTL's Kd, asked for) renders as the factor times the texture.
  scenes::Mesh m = scenes::read_mesh(dir.file("square.obj"), std::nullopt, true);
  REQUIRE(m.textures[0].factor == glm::vec3(0.8f));
  const scenes::RayCaster caster(m);
  m.textures[0].factor = glm::vec3(1.0f);
  const scenes::RayCaster plain(m);
  const ibrw::Camera cam = ibrw::Camera::look_at(8, 8, 30, {0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  CHECK(caster.render(cam).color.at(3, 4).y == Approx(0.8f * plain.render(cam).color.at(3, 4).y).epsilon(2e-3));
}

TEST_CASE("mesh import: glTF's baseColorFactor scales its texture; sampling wraps and survives a NaN uv",
          "[scenes][import][mesh][texture]") {
  TempDir dir;
  write_textured_gltf(dir.path().string(), true, TestTexture().png(), {0.5f, 1, 0.25f});
  const auto m = scenes::read_mesh(dir.file("square.glb"));
  REQUIRE(m.textures.size() == 1);
  CHECK(m.textures[0].factor == glm::vec3(0.5f, 1, 0.25f));
  scenes::Texture t = m.textures[0];
  t.factor = glm::vec3(1.0f);
  const TestTexture want;
  // Repeat: u = 1 is half way between the last column's centre and the first's, at row 0's centre.
  const glm::vec2 uv(1, 1 - 0.5f / 12);
  const glm::vec3 s = t.sample(uv);
  CHECK(s.x == Approx(0.5f * (expected_texture(want, 15.5 / 16, uv.y).x + expected_texture(want, 0.5 / 16, uv.y).x))
                   .epsilon(1e-4));
  CHECK(t.sample({-1 + 0.5f / 16, uv.y}).x == Approx(expected_texture(want, 0.5 / 16, uv.y).x).epsilon(1e-4));
  const glm::vec3 nan = t.sample({std::nanf(""), 0.5f});
  CHECK(std::isfinite(nan.x));
}

TEST_CASE("mesh import: missing and broken files and textures are refused naming the file", "[scenes][import][mesh]") {
  TempDir dir;
  SECTION("no such mesh") {
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("none.glb")), dir.file("none.glb") + ": no such file");
  }
  SECTION("not a mesh format") {
    std::ofstream(dir.file("a.stl")) << "solid\n";
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("a.stl")),
                        dir.file("a.stl") + ": not a mesh file; expected .obj, .ply, .gltf or .glb");
  }
  SECTION("an MTL's texture that is not there") {
    write_textured_obj(dir.path().string(), "gone.png");
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.obj")),
                        dir.file("square.obj") + ": texture " + dir.file("gone.png") + ": no such file");
  }
  SECTION("a texture that is not an image") {
    write_textured_obj(dir.path().string());
    std::ofstream(dir.file("tex.png")) << "not a PNG";
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.obj")),
                        StartsWith(dir.file("square.obj") + ": texture " + dir.file("tex.png") + ": cannot read: ") &&
                            Contains("; expected a PNG or JPEG image"));
  }
  SECTION("a texture past 16384 texels a side (3.2 GB as linear floats)") {
    write_textured_obj(dir.path().string());
    const std::vector<unsigned char> row(3 * 16385, 128);
    REQUIRE(stbi_write_png(dir.file("tex.png").c_str(), 16385, 1, 3, row.data(), 3 * 16385));
    REQUIRE_THROWS_WITH(
        scenes::read_mesh(dir.file("square.obj")),
        dir.file("square.obj") + ": " + dir.file("tex.png") + ": 16385x1 texels; expected at most 16384 a side");
  }
  SECTION("a GLB whose embedded image is not an image") {
    write_textured_gltf(dir.path().string(), true, std::string(64, 'x'));
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.glb")),
                        StartsWith(dir.file("square.glb") + ": embedded texture '*0': cannot decode: ") &&
                            Contains("; expected a PNG or JPEG image"));
  }
  SECTION("a truncated GLB") {
    write_textured_gltf(dir.path().string(), true);
    std::filesystem::resize_file(dir.file("square.glb"), 100);
    // Its header's length past the file's end: refused before Assimp reads it.
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.glb")),
                        StartsWith(dir.file("square.glb") + ": GLB header declares ") &&
                            Contains(" bytes but the file has 100; expected its own length (is it truncated?)"));
    try {
      scenes::read_mesh(dir.file("square.glb"));
    } catch (const scenes::SceneError& e) {
      CHECK(std::string(e.what()).find('\n') == std::string::npos);  // one line
    }
  }
  SECTION("a glTF whose buffer is missing") {
    write_textured_gltf(dir.path().string(), false);
    std::filesystem::remove(dir.file("square.bin"));
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.gltf")),
                        dir.file("square.gltf") + ": " + dir.file("square.bin") + " (named by it): no such file");
  }
  SECTION("an OBJ whose MTL is missing (Assimp would go on without it)") {
    write_textured_obj(dir.path().string());
    std::filesystem::remove(dir.file("square.mtl"));
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.obj")),
                        dir.file("square.obj") + ": " + dir.file("square.mtl") + " (named by it): no such file");
  }
  SECTION("an OBJ whose MTL is a FIFO") {
    write_textured_obj(dir.path().string());
    std::filesystem::remove(dir.file("square.mtl"));
    REQUIRE(::mkfifo(dir.file("square.mtl").c_str(), 0600) == 0);
    REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.obj")),
                        dir.file("square.obj") + ": " + dir.file("square.mtl") +
                            " (named by it): is a FIFO (named pipe), not a regular file; expected a regular file");
  }
}

TEST_CASE("mesh import: an MTL's Kd beside map_Kd is left out unless mtl_kd asks for the product",
          "[scenes][import][mesh][texture]") {
  TempDir dir;
  write_textured_obj(dir.path().string());  // Kd 0.8 with map_Kd: what Blender writes
  // The texture alone renders as the texture: the same image as with the factor set to 1 by hand.
  const scenes::Mesh alone = scenes::read_mesh(dir.file("square.obj"));
  scenes::Mesh by_hand = scenes::read_mesh(dir.file("square.obj"), std::nullopt, true);
  REQUIRE(by_hand.textures[0].factor == glm::vec3(0.8f));
  by_hand.textures[0].factor = glm::vec3(1.0f);
  const ibrw::Camera cam = ibrw::Camera::look_at(8, 8, 30, {0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  const ibrw::DepthImage a = scenes::RayCaster(alone).render(cam), b = scenes::RayCaster(by_hand).render(cam);
  CHECK(a.color.rgb == b.color.rgb);
  // A Kd that is white is the same either way; an MTL with no Kd gives the texture alone too.
  std::ofstream(dir.file("white.mtl")) << "newmtl w\nKd 1 1 1\nmap_Kd tex.png\n";
  std::ofstream(dir.file("nokd.mtl")) << "newmtl n\nmap_Kd tex.png\n";
  for (const char* mtl : {"white", "nokd"}) {
    std::ifstream in(dir.file("square.obj"));
    std::string obj((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    obj.replace(obj.find("square.mtl"), 10, std::string(mtl) + ".mtl");
    obj.replace(obj.find("usemtl painted"), 14, std::string("usemtl ") + (mtl[0] == 'w' ? "w" : "n"));
    std::ofstream(dir.file(std::string(mtl) + ".obj")) << obj;
    const scenes::Mesh m = scenes::read_mesh(dir.file(std::string(mtl) + ".obj"));
    REQUIRE(m.textures.size() == 1);
    CHECK(m.textures[0].factor == glm::vec3(1.0f));
  }
}

TEST_CASE("mesh import: a texture named with Windows backslashes is found (map_Kd and glTF uri)",
          "[scenes][import][mesh][texture]") {
  TempDir dir;
  write_textured_obj(dir.path().string(), "maps\\tex.png");
  write_textured_gltf(dir.path().string(), false);
  std::filesystem::create_directory(dir.file("maps"));
  std::filesystem::rename(dir.file("tex.png"), dir.file("maps/tex.png"));
  // The glTF's image uri as a Windows exporter writes it (a JSON string "maps\\tex.png").
  std::ifstream in(dir.file("square.gltf"));
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  json.replace(json.find(R"("uri": "tex.png")"), 16, R"("uri": "maps\\tex.png")");
  std::ofstream(dir.file("square.gltf")) << json;
  for (const char* file : {"square.obj", "square.gltf"}) {
    INFO(file);
    const scenes::Mesh m = scenes::read_mesh(dir.file(file));
    REQUIRE(m.textures.size() == 1);
    CHECK(m.textures[0].name == dir.file("maps/tex.png"));
    CHECK(m.textures[0].width == 16);
    CHECK(m.textures[0].texels[0].x == Approx(scenes::srgb_decode(20 / 255.0f)));
  }
  // Without the folder the texture is missing, named with forward slashes.
  std::filesystem::remove_all(dir.file("maps"));
  REQUIRE_THROWS_WITH(scenes::read_mesh(dir.file("square.obj")),
                      Catch::Matchers::Contains("texture " + dir.file("maps/tex.png") + ": "));
}

TEST_CASE("mesh import: glTF vertex colours (COLOR_0) are linear, taken as they are", "[scenes][import][mesh]") {
  TempDir dir;
  // One triangle at z = 0 (glTF's y = 0), its corners coloured 0.2, 0.5 and 0.9 (linear light, as
  // glTF's specification says): no sRGB decoding (which would make 0.2 into 0.033).
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 0, -1};
  const float col[9] = {0.2f, 0.2f, 0.2f, 0.5f, 0.1f, 0.0f, 0.9f, 0.3f, 0.6f};
  std::string bin(reinterpret_cast<const char*>(pos), sizeof pos);
  bin.append(reinterpret_cast<const char*>(col), sizeof col);
  std::ofstream(dir.file("tri.bin"), std::ios::binary) << bin;
  std::ofstream(dir.file("tri.gltf"))
      << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],)"
         R"( "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}}]}],)"
         R"( "buffers": [{"byteLength": 72, "uri": "tri.bin"}],)"
         R"( "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36}],)"
         R"( "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, -1], "max": [1, 0, 0]},)"
         R"( {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}]})";
  const scenes::Mesh m = scenes::read_mesh(dir.file("tri.gltf"));
  REQUIRE(m.triangles.size() == 1);
  REQUIRE(m.colors.size() == 3);
  CHECK(m.textures.empty());
  CHECK(m.materials[0] == scenes::Material::vertex_color);
  // Each position's colour, wherever joining vertices put it (glTF's (x, y, z) is our (x, -z, y)).
  for (std::size_t v = 0; v < 3; ++v) {
    const glm::vec3 p = m.positions[v];
    const int corner = p.x == 1 ? 1 : p.y == 1 ? 2 : 0;
    INFO("vertex " << v << " at " << p.x << " " << p.y << " " << p.z);
    CHECK(m.colors[v] == glm::vec3(col[3 * corner], col[3 * corner + 1], col[3 * corner + 2]));
  }
}

TEST_CASE("mesh import: a GLB whose length or chunk runs past the file's end is refused before Assimp",
          "[scenes][import][mesh]") {
  TempDir dir;
  write_textured_gltf(dir.path().string(), true);
  std::ifstream in(dir.file("square.glb"), std::ios::binary);
  const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(scenes::read_mesh(dir.file("square.glb")).triangles.size() == 2);
  const auto patched = [&](std::size_t at, std::uint32_t v) {
    std::string b = glb;
    for (int k = 0; k < 4; ++k) b[at + k] = static_cast<char>(v >> (8 * k));
    std::ofstream(dir.file("bad.glb"), std::ios::binary) << b;
    return dir.file("bad.glb");
  };
  // The JSON chunk's length 4294966356 (what fuzzing found: Assimp asked for 4 GB).
  REQUIRE_THROWS_WITH(scenes::read_mesh(patched(12, 4294966356u)),
                      dir.file("bad.glb") + fmt::format(": GLB chunk at byte 12 declares 4294966356 bytes, past the "
                                                        "file's end at {}; expected chunks within the file (is it "
                                                        "truncated?)",
                                                        glb.size()));
  REQUIRE_THROWS_WITH(scenes::read_mesh(patched(8, static_cast<std::uint32_t>(glb.size() + 1))),
                      dir.file("bad.glb") + fmt::format(": GLB header declares {} bytes but the file has {}; expected "
                                                        "its own length (is it truncated?)",
                                                        glb.size() + 1, glb.size()));
}
