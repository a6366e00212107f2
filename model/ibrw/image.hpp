// Images the kernels read and write: colour images, and reference depth images with their camera.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "model/ibrw/camera.hpp"

namespace we::ibrw {

// Linear RGB, row-major, v down: pixel (i, j) is rgb[j * width + i].
struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> rgb;

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h, glm::vec3(0)) {}
  glm::vec3& at(int i, int j) { return rgb[static_cast<std::size_t>(j) * width + i]; }
  const glm::vec3& at(int i, int j) const { return rgb[static_cast<std::size_t>(j) * width + i]; }
};

// A reference image: colour, view-axis depth (+inf where there is no surface) and the camera.
struct DepthImage {
  Camera camera;
  Image color;
  std::vector<float> depth;  // same layout as color.rgb

  int width() const { return color.width; }
  int height() const { return color.height; }
  float z(int i, int j) const { return depth[static_cast<std::size_t>(j) * color.width + i]; }
};

}  // namespace we::ibrw
