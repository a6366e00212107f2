// Test files the scenes tests write: a coloured cube (PLY) and an RGB-D frame (PNGs and YAML).
#pragma once

#include <fmt/format.h>
#include <stb/stb_image_write.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "scenes/png_image.hpp"
#include "test_util.hpp"

namespace we::scenes::test {

inline constexpr float kCube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                      {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr int kQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

inline std::string ply_header(const char* format) {
  return fmt::format(
      "ply\nformat {} 1.0\ncomment a unit cube\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 6\n"
      "property list uchar int vertex_indices\nend_header\n",
      format);
}

inline void write_ply_ascii(const std::string& path) {
  std::ofstream out(path);
  out << ply_header("ascii");
  for (int v = 0; v < 8; ++v)
    out << kCube[v][0] << " " << kCube[v][1] << " " << kCube[v][2] << " " << 30 * v << " 128 255\n";
  for (const auto& q : kQuads) out << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
}

inline std::uint32_t crc32(const std::string& s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1)));
  }
  return ~c;
}

inline std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// A 16-bit greyscale PNG (stb writes only 8-bit): zlib stored blocks, no compression.
inline void write_png16(const std::string& path, int w, int h, const std::vector<std::uint16_t>& px) {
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
  std::ofstream(path, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << chunk("IHDR", ihdr)
                                        << chunk("IDAT", z) << chunk("IEND", "");
}

// A 32 x 24 RGB-D frame: depth 2.5 m on the left half, 4 m on the right, one pixel unmeasured.
inline void write_rgbd(const TempDir& dir, const std::string& extra = "", int depth_width = 32) {
  std::vector<unsigned char> rgb(32 * 24 * 3);
  for (std::size_t p = 0; p < 32 * 24; ++p)
    rgb[3 * p] = static_cast<unsigned char>(p % 256), rgb[3 * p + 1] = 200, rgb[3 * p + 2] = 10;
  stbi_write_png(dir.file("color.png").c_str(), 32, 24, 3, rgb.data(), 32 * 3);
  std::vector<std::uint16_t> d(static_cast<std::size_t>(depth_width) * 24);
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < depth_width; ++i) d[static_cast<std::size_t>(j) * depth_width + i] = i < 16 ? 2500 : 4000;
  d[0] = 0;
  write_png16(dir.file("depth.png"), depth_width, 24, d);
  std::ofstream(dir.file("frame.yaml")) << "color: color.png\ndepth: depth.png\ndepth_scale: 1000\n"
                                           "intrinsics: {fx: 30, fy: 31, cx: 15.5, cy: 11.5}\n"  // OpenCV: the centre
                                           "pose: [[0, 0, 1, 2], [-1, 0, 0, 3], [0, -1, 0, 1.5], [0, 0, 0, 1]]\n"
                                        << extra;
}

}  // namespace we::scenes::test
