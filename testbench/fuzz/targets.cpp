// The fuzz targets: each feeds one input to one reader and lets only that reader's error through.
#include "testbench/fuzz/targets.hpp"

#include <OpenEXR/ImfThreading.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/config/config.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/import.hpp"
#include "scenes/scene_file.hpp"

namespace we::fuzz {
namespace {

std::string text(const std::uint8_t* data, std::size_t size) { return {reinterpret_cast<const char*>(data), size}; }

// The input as a file of this process named `name`, for readers that take a path.
std::string as_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("we-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

}  // namespace

void config_input(const std::uint8_t* data, std::size_t size) {
  config::Config c;
  try {
    c.merge_yaml(text(data, size), "fuzz.yaml");
    c.validate();
    (void)c.to_yaml();
  } catch (const config::ConfigError&) {
  }
}

void scene_file_input(const std::uint8_t* data, std::size_t size) {
  try {
    const scenes::SceneDesc s = scenes::parse_scene_yaml(text(data, size), "fuzz.yaml", "/nonexistent");
    for (const auto& p : s.paths)
      if (p.duration() < 60) (void)scenes::path_cameras(s, p, 30);  // longer paths only cost time
    (void)scenes::to_yaml(s, "/nonexistent");
  } catch (const scenes::SceneError&) {
  }
}

void exr_input(const std::uint8_t* data, std::size_t size) {
  const std::string path = as_file(data, size, "input.exr");
  try {
    const scenes::DepthImageReader reader(path);
    // Decoding on this thread (the reader sets up a pool of one a core on first use): a busy
    // machine's thread hand-offs made the target 20 times slower.
    Imf::setGlobalThreadCount(0);
    // Every tile's header depth range, checked on opening (finite or +inf, ordered, one a tile).
    for (int ty = 0; ty * reader.range_tile() < reader.height(); ++ty)
      for (int tx = 0; tx * reader.range_tile() < reader.width(); ++tx) (void)reader.depth_range(tx, ty);
    (void)reader.read(0, 0, reader.width(), reader.height());
    (void)reader.read(reader.width() / 3, reader.height() / 3, 17, 9);  // a window across tiles
  } catch (const scenes::SceneError&) {
  }
}

void mesh_input(const std::uint8_t* data, std::size_t size) {
  // By the first bytes, the name Assimp's reader is chosen by: PLY, GLB ("glTF"), glTF (JSON), OBJ.
  const auto starts = [&](std::string_view s) {
    return size >= s.size() && std::memcmp(data, s.data(), s.size()) == 0;
  };
  const char* name = starts("ply")    ? "input.ply"
                     : starts("glTF") ? "input.glb"
                     : starts("{")    ? "input.gltf"
                                      : "input.obj";
  const std::string path = as_file(data, size, name);
  try {
    (void)scenes::read_mesh(path, size % 2 == 1);
  } catch (const scenes::SceneError&) {
  }
}

Target find(std::string_view name) {
  if (name == "config") return config_input;
  if (name == "scene_file") return scene_file_input;
  if (name == "exr") return exr_input;
  if (name == "mesh") return mesh_input;
  return nullptr;
}

}  // namespace we::fuzz
