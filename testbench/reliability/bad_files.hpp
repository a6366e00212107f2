// Bad binary inputs, made when a test needs them rather than committed: EXR depth images with one
// defect each, and PNGs for RGB-D frames. Each starts from a good file written by the project's own
// writer, so the one defect is the only thing wrong with it.
#pragma once

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatVectorAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfTiledInputFile.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <stb/stb_image_write.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "common/process.hpp"
#include "model/ibrw/camera.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/png_image.hpp"

namespace we::test {

// A 32 x 32 reference image at the origin looking along +y, a wall 2 m away.
inline ibrw::DepthImage good_depth_image() {
  ibrw::DepthImage img;
  img.camera = ibrw::Camera::look_at(32, 32, 90, {0, 0, 0}, {0, 1, 0});
  img.color = ibrw::Image(32, 32);
  for (auto& c : img.color.rgb) c = glm::vec3(0.5f, 0.25f, 0.125f);
  img.depth.assign(32 * 32, 2.0f);
  return img;
}

inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// A scanline EXR with the good image's header (camera included; no tile depth ranges, as from
// another tool) but the channels given: name, type and sampling. Pixel values are the good image's
// (colour 0.5, depth `z`).
struct ChannelSpec {
  const char* name;
  Imf::PixelType type;
  int sampling = 1;
};
inline void write_exr_channels(const std::filesystem::path& p, const std::vector<ChannelSpec>& channels,
                               float z = 2.0f) {
  const auto good = p.string() + ".good.exr";
  scenes::write_depth_image(good, good_depth_image());
  const int w = 32, h = 32;
  // A scanline header with the good one's attributes but its tiling, channels and tile depth ranges,
  // as another tool would write it (copied one by one: OpenEXR 3.1's Header::erase leaks the
  // attribute it drops).
  Imf::Header header(w, h);
  {
    const Imf::InputFile in(good.c_str());
    for (auto a = in.header().begin(); a != in.header().end(); ++a) {
      const std::string name = a.name();
      if (name != "tiles" && name != "channels" && name != "type" && name != "weTileDepthRange")
        header.insert(name, a.attribute());
    }
  }
  std::filesystem::remove(good);
  std::vector<std::vector<char>> data;
  Imf::FrameBuffer fb;
  for (const auto& c : channels) {
    header.channels().insert(c.name, Imf::Channel(c.type, c.sampling, c.sampling));
    const int bytes = c.type == Imf::HALF ? 2 : 4;
    data.emplace_back(static_cast<std::size_t>(w) * h * bytes);
    auto& d = data.back();
    for (std::size_t i = 0; i < d.size() / bytes; ++i) {
      const bool depth = std::string(c.name) == "Z";
      if (c.type == Imf::HALF) {
        const Imath::half v(depth ? z : 0.5f);
        std::memcpy(&d[i * 2], &v, 2);
      } else if (c.type == Imf::FLOAT) {
        const float v = depth ? z : 0.5f;
        std::memcpy(&d[i * 4], &v, 4);
      } else {
        const std::uint32_t v = depth ? static_cast<std::uint32_t>(z) : 1u;
        std::memcpy(&d[i * 4], &v, 4);
      }
    }
    // Subsampled channels are stored one value every `sampling` pixels of the full-size layout.
    fb.insert(c.name, Imf::Slice(c.type, d.data(), static_cast<std::size_t>(bytes) * c.sampling,
                                 static_cast<std::size_t>(bytes) * w * c.sampling, c.sampling, c.sampling));
  }
  Imf::OutputFile out(p.c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(h);
}

// The good image changed by `edit` (a function of its ibrw::DepthImage), then written.
template <typename Edit>
inline void write_edited_exr(const std::filesystem::path& p, Edit&& edit) {
  auto img = good_depth_image();
  edit(img);
  scenes::write_depth_image(p.string(), img);
}

// The good image with depth `z` at pixel (3, 4).
inline void write_exr_with_depth(const std::filesystem::path& p, float z) {
  write_edited_exr(p, [&](ibrw::DepthImage& img) { img.depth[4 * 32 + 3] = z; });
}

// The good image (2 x 2 tiles of 16 x 16, every depth 2), its header's tile depth ranges
// (`weTileDepthRange`: min, max a tile, row-major) changed by `edit` (a function of the
// std::vector<float>), then its header and pixels written again by OpenEXR.
template <typename Edit>
inline void write_exr_with_ranges(const std::filesystem::path& p, Edit&& edit) {
  const auto good = p.string() + ".good.exr";
  scenes::write_depth_image(good, good_depth_image());
  {
    Imf::TiledInputFile in(good.c_str());
    Imf::Header header = in.header();
    edit(header.typedAttribute<Imf::FloatVectorAttribute>("weTileDepthRange").value());
    const int w = 32, h = 32;
    std::vector<Imath::half> rgb(3 * w * h);
    std::vector<float> z(w * h);
    Imf::FrameBuffer fb;
    const std::size_t px = 3 * sizeof(Imath::half);
    for (int k = 0; k < 3; ++k)
      fb.insert(std::string(1, "RGB"[k]), Imf::Slice(Imf::HALF, reinterpret_cast<char*>(rgb.data() + k), px, px * w));
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), sizeof(float), sizeof(float) * w));
    in.setFrameBuffer(fb);
    in.readTiles(0, in.numXTiles() - 1, 0, in.numYTiles() - 1);
    Imf::TiledOutputFile out(p.c_str(), header);
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  }
  std::filesystem::remove(good);
}

// The good image cut to `fraction` of its bytes.
inline void write_truncated_exr(const std::filesystem::path& p, double fraction) {
  scenes::write_depth_image(p.string(), good_depth_image());
  const std::string bytes = slurp(p);
  write_bytes(p, bytes.substr(0, static_cast<std::size_t>(fraction * static_cast<double>(bytes.size()))));
}

// The good image whose header claims a data window of width x height pixels (the pixels stay 32 x
// 32), and `padding` zero bytes after them (room for the chunk table such a size needs).
inline void write_exr_declaring_size(const std::filesystem::path& p, int width, int height, std::size_t padding = 0) {
  write_exr_channels(p, {{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::HALF}, {"Z", Imf::FLOAT}});
  std::string bytes = slurp(p);
  // The attribute is "dataWindow\0box2i\0", its size (16), then xMin, yMin, xMax, yMax (int32 each).
  const std::string name("dataWindow\0box2i\0", 17);
  const auto at = bytes.find(name);
  if (at == std::string::npos) throw std::runtime_error("no dataWindow attribute in " + p.string());
  const std::int32_t xmax = width - 1, ymax = height - 1;
  std::memcpy(&bytes[at + name.size() + 4 + 8], &xmax, 4);
  std::memcpy(&bytes[at + name.size() + 4 + 12], &ymax, 4);
  write_bytes(p, bytes + std::string(padding, '\0'));
}

// An 8-bit grey PNG (stb writes only 8 bits a channel): a depth image of the wrong bit depth.
inline void write_png8(const std::filesystem::path& p, int width, int height, int channels) {
  std::vector<unsigned char> px(static_cast<std::size_t>(width) * height * channels, 100);
  stbi_write_png(p.c_str(), width, height, channels, px.data(), width * channels);
}

// An RGB-D frame description naming `color` and `depth` beside it.
inline void write_rgbd_yaml(const std::filesystem::path& p, const std::string& color, const std::string& depth) {
  write_bytes(p, "color: " + color + "\ndepth: " + depth +
                     "\ndepth_scale: 1000\n"
                     "intrinsics: {fx: 16, fy: 16, cx: 15.5, cy: 15.5}\n"
                     "pose: [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]\n");
}

// A scene file of one reference image from `file` (an EXR or RGB-D frame), no geometry, and a
// short `typ` path in front of it; `camera_size` > 0 also gives the image a camera of that size.
inline void write_image_scene(const std::filesystem::path& p, const std::string& file, int camera_size = 0) {
  std::string camera;
  if (camera_size > 0)
    camera = "\n    camera: {size: [" + std::to_string(camera_size) + ", " + std::to_string(camera_size) +
             "], fov: 90 deg, eye: [0, 0, 0], target: [0, 1, 0]}";
  write_bytes(p, "name: one_image\noutput: {resolution: 64x48}\nimages:\n  - name: a\n    file: " + file + camera +
                     "\npaths:\n  - name: typ\n    keyframes:\n"
                     "      - {t: 0 s, eye: [0, 0, 0], target: [0, 1, 0]}\n"
                     "      - {t: 0.1 s, eye: [0.05, 0, 0], target: [0.05, 1, 0]}\n");
}

}  // namespace we::test
