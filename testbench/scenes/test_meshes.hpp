// Meshes the import tests write, tiny and made when a test runs: a textured square as OBJ (with its
// MTL and a PNG), as glTF 2.0 (.gltf beside a .bin and the PNG) and as GLB (the PNG embedded),
// and the texture they share.
#pragma once

#include <fmt/format.h>
#include <stb/stb_image_write.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace we::scenes::test {

// An sRGB texture of w x h texels with colours that change from texel to texel.
struct TestTexture {
  int width = 16, height = 12;
  std::vector<unsigned char> rgb;  // rows from the top
  TestTexture() {
    rgb.resize(static_cast<std::size_t>(3 * width * height));
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i) {
        unsigned char* p = &rgb[static_cast<std::size_t>(3 * (j * width + i))];
        p[0] = static_cast<unsigned char>(20 + 14 * i);
        p[1] = static_cast<unsigned char>(30 + 19 * j);
        p[2] = static_cast<unsigned char>((i * 7 + j * 13) % 17 * 14);
      }
  }
  std::string png() const {
    std::string out;
    stbi_write_png_to_func(
        [](void* ctx, void* data, int size) {
          static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
        },
        &out, width, height, 3, rgb.data(), 3 * width);
    return out;
  }
};

// The square [-1, 1] x [-1, 1] at z = 0, facing +z, its texture upright seen from above with +y up
// in the image: u along +x, v along +y (v = 0 at y = -1, Assimp's and OBJ's convention).
inline constexpr float kSquare[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};

inline void write_textured_obj(const std::string& dir, const std::string& texture = "tex.png") {
  std::ofstream(dir + "/tex.png", std::ios::binary) << TestTexture().png();
  std::ofstream(dir + "/square.mtl") << "newmtl painted\nKd 0.8 0.8 0.8\nmap_Kd " << texture << "\n";
  std::ofstream obj(dir + "/square.obj");
  obj << "mtllib square.mtl\nusemtl painted\n";
  for (const auto& p : kSquare) obj << "v " << p[0] << " " << p[1] << " 0\n";
  for (const auto& p : kSquare) obj << "vt " << (p[0] + 1) / 2 << " " << (p[1] + 1) / 2 << "\n";
  obj << "f 1/1 2/2 3/3 4/4\n";
}

// The same square as glTF 2.0: +y up (ours z), so our (x, y, z) is glTF's (x, z, -y); glTF's v runs
// down from the image's top, so its v is 1 - ours. `glb`: one binary file, the PNG embedded in its
// buffer; otherwise square.gltf with square.bin and tex.png beside it.
// `factor`: the material's baseColorFactor (RGB; alpha 1).
inline void write_textured_gltf(const std::string& dir, bool glb, const std::string& png = TestTexture().png(),
                                const float (&factor)[3] = {1, 1, 1}) {
  std::string bin;
  const auto put = [&](const void* p, std::size_t n) { bin.append(static_cast<const char*>(p), n); };
  for (const auto& p : kSquare) {
    const float g[3] = {p[0], 0.0f, -p[1]};
    put(g, sizeof g);
  }
  for (const auto& p : kSquare) {
    const float uv[2] = {(p[0] + 1) / 2, 1 - (p[1] + 1) / 2};
    put(uv, sizeof uv);
  }
  const std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  put(idx, sizeof idx);
  // 48 + 32 + 12 = 92 bytes of geometry, then (glb) the image from byte 92.
  while (bin.size() % 4) bin.push_back('\0');
  const std::size_t image_at = bin.size();
  if (glb) bin += png;
  while (bin.size() % 4) bin.push_back('\0');
  const std::string image =
      glb ? fmt::format(R"({{"bufferView": 3, "mimeType": "image/png"}})") : R"({"uri": "tex.png"})";
  const std::string views =
      fmt::format(
          R"({{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 32}},)"
          R"( {{"buffer": 0, "byteOffset": 80, "byteLength": 12}})") +
      (glb ? fmt::format(R"(, {{"buffer": 0, "byteOffset": {}, "byteLength": {}}})", image_at, png.size()) : "");
  std::string json = fmt::format(
      R"({{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],)"
      R"( "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "TEXCOORD_0": 1}}, "indices": 2, "material": 0}}]}}],)"
      R"( "materials": [{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}, "metallicFactor": 0,)"
      R"( "baseColorFactor": [{}, {}, {}, 1]}}}}],)"
      R"( "textures": [{{"source": 0}}], "images": [{}],)"
      R"( "buffers": [{{"byteLength": {}{}}}], "bufferViews": [{}],)"
      R"( "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, 0, -1], "max": [1, 0, 1]}},)"
      R"( {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"}},)"
      R"( {{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}}]}})",
      factor[0], factor[1], factor[2], image, bin.size(), glb ? "" : R"(, "uri": "square.bin")", views);
  if (!glb) {
    std::ofstream(dir + "/square.gltf") << json;
    std::ofstream(dir + "/square.bin", std::ios::binary) << bin;
    std::ofstream(dir + "/tex.png", std::ios::binary) << png;
    return;
  }
  while (json.size() % 4) json.push_back(' ');
  std::string out;
  const auto u32 = [&](std::uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    out.append(b, 4);
  };
  u32(0x46546C67u);  // "glTF"
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  u32(0x4E4F534Au);  // "JSON"
  out += json;
  u32(static_cast<std::uint32_t>(bin.size()));
  u32(0x004E4942u);  // "BIN"
  out += bin;
  std::ofstream(dir + "/square.glb", std::ios::binary) << out;
}

}  // namespace we::scenes::test
