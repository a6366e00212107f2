// Writes the EXR and binary-mesh seeds of scripts/fuzz into a folder: good files of each layout the
// readers take, and EXRs with bad header depth ranges, for the fuzzers to mutate (text seeds come
// from testbench/reliability/corpus).
//   fuzz_seeds DIR
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "model/ibrw/camera.hpp"
#include "reliability/bad_files.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/test_meshes.hpp"  // testbench/scenes/

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir / "exr");
  std::filesystem::create_directories(dir / "mesh");
  for (const int size : {16, 70}) {  // one storage tile, and several with partial ones
    we::ibrw::DepthImage img;
    img.camera = we::ibrw::Camera::look_at(size, size - 6, 90, {0, 0, 0}, {0, 1, 0});
    img.color = we::ibrw::Image(size, size - 6);
    img.depth.resize(img.color.rgb.size());
    for (std::size_t p = 0; p < img.depth.size(); ++p) {
      img.color.rgb[p] = glm::vec3(0.1f * static_cast<float>(p % 7), 0.5f, 0.25f);
      img.depth[p] = p % 5 == 0 ? std::numeric_limits<float>::infinity() : 1.0f + static_cast<float>(p % 11);
    }
    we::scenes::write_depth_image((dir / "exr" / ("image" + std::to_string(size) + ".exr")).string(), img);
  }
  // Header depth ranges (weTileDepthRange) the reader refuses: NaN, and narrower than the pixels
  // (found only when they are read), so that mutations start at both checks.
  we::test::write_exr_with_ranges(dir / "exr" / "ranges_nan.exr",
                                  [](std::vector<float>& r) { r[0] = std::numeric_limits<float>::quiet_NaN(); });
  we::test::write_exr_with_ranges(dir / "exr" / "ranges_narrow.exr",
                                  [](std::vector<float>& r) { r[6] = 2.5, r[7] = 3; });
  // A binary little-endian PLY: one coloured triangle.
  std::ofstream ply(dir / "mesh" / "triangle.ply", std::ios::binary);
  ply << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n";
  const float v[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (const auto& p : v) {
    ply.write(reinterpret_cast<const char*>(p), sizeof p);
    const unsigned char rgb[3] = {200, 100, 50};
    ply.write(reinterpret_cast<const char*>(rgb), 3);
  }
  const unsigned char n = 3;
  const int idx[3] = {0, 1, 2};
  ply.write(reinterpret_cast<const char*>(&n), 1);
  ply.write(reinterpret_cast<const char*>(idx), sizeof idx);
  // A GLB: a textured square, its PNG embedded.
  we::scenes::test::write_textured_gltf((dir / "mesh").string(), true);
  return 0;
}
