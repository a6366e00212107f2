// Shape builders for the generated scenes.
#include "scenes/mesh.hpp"

#include <algorithm>
#include <cmath>

namespace we::scenes {

glm::vec3 Texture::sample(const glm::vec2& uv) const {
  // Texel centres at (i + 0.5) / width; rows from the top, v from the bottom.
  const float x = uv.x * static_cast<float>(width) - 0.5f, y = (1.0f - uv.y) * static_cast<float>(height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  const auto wrap = [](float i, int n) {
    const long k = static_cast<long>(i) % n;
    return static_cast<std::size_t>(k < 0 ? k + n : k);
  };
  if (!(std::fabs(fx) < 1e9f) || !(std::fabs(fy) < 1e9f)) return factor * texels[0];  // a NaN or far-off uv
  const std::size_t x0 = wrap(fx, width), x1 = wrap(fx + 1, width), y0 = wrap(fy, height), y1 = wrap(fy + 1, height);
  const auto at = [&](std::size_t i, std::size_t j) { return texels[j * static_cast<std::size_t>(width) + i]; };
  return factor * glm::mix(glm::mix(at(x0, y0), at(x1, y0), ax), glm::mix(at(x0, y1), at(x1, y1), ax), ay);
}

void Mesh::append(const Mesh& other) {
  const auto base = static_cast<unsigned>(positions.size());
  const std::size_t triangles_before = triangles.size();
  const bool had_colors = !colors.empty() || positions.empty();
  if (!other.uvs.empty() || !uvs.empty()) {  // texture coordinates where either part has them
    uvs.resize(positions.size());
    if (other.uvs.empty())
      uvs.resize(positions.size() + other.positions.size());
    else
      uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  }
  if (!other.texture_of.empty() || !texture_of.empty()) {
    texture_of.resize(triangles_before, -1);
    const auto first = static_cast<std::int32_t>(textures.size());
    for (std::size_t t = 0; t < other.triangles.size(); ++t)
      texture_of.push_back(other.texture_of.empty() || other.texture_of[t] < 0 ? -1 : first + other.texture_of[t]);
  }
  textures.insert(textures.end(), other.textures.begin(), other.textures.end());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  for (const auto& t : other.triangles) triangles.push_back(t + glm::uvec3(base));
  materials.insert(materials.end(), other.materials.begin(), other.materials.end());
  if (!other.colors.empty() && had_colors)
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
  else
    colors.clear();  // colours only where every part has them
}

void Mesh::add_quad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d, Material m) {
  const auto base = static_cast<unsigned>(positions.size());
  positions.insert(positions.end(), {a, b, c, d});
  triangles.push_back({base, base + 1, base + 2});
  triangles.push_back({base, base + 2, base + 3});
  materials.insert(materials.end(), 2, m);
  colors.clear();
  if (!uvs.empty()) uvs.resize(positions.size());
  if (!texture_of.empty()) texture_of.resize(triangles.size(), -1);
}

void Mesh::add_oriented_box(const glm::vec3& c, const glm::vec3& h, const glm::mat3& axes, Material m) {
  auto p = [&](float sx, float sy, float sz) { return c + axes * glm::vec3(sx * h.x, sy * h.y, sz * h.z); };
  add_quad(p(-1, -1, -1), p(-1, 1, -1), p(1, 1, -1), p(1, -1, -1), m);  // bottom
  add_quad(p(-1, -1, 1), p(1, -1, 1), p(1, 1, 1), p(-1, 1, 1), m);      // top
  add_quad(p(-1, -1, -1), p(1, -1, -1), p(1, -1, 1), p(-1, -1, 1), m);  // -y
  add_quad(p(1, 1, -1), p(-1, 1, -1), p(-1, 1, 1), p(1, 1, 1), m);      // +y
  add_quad(p(-1, 1, -1), p(-1, -1, -1), p(-1, -1, 1), p(-1, 1, 1), m);  // -x
  add_quad(p(1, -1, -1), p(1, 1, -1), p(1, 1, 1), p(1, -1, 1), m);      // +x
}

void Mesh::add_box(const glm::vec3& lo, const glm::vec3& hi, Material m) {
  add_oriented_box(0.5f * (lo + hi), 0.5f * (hi - lo), glm::mat3(1.0f), m);
}

void Mesh::add_ellipsoid(const glm::vec3& c, const glm::vec3& r, int segments, Material m) {
  const int rings = std::max(2, segments / 2);
  auto p = [&](int i, int j) {
    const float phi = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
    const float theta = static_cast<float>(M_PI) * static_cast<float>(j) / static_cast<float>(rings);
    return c + r * glm::vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) add_quad(p(i, j), p(i, j + 1), p(i + 1, j + 1), p(i + 1, j), m);
}

void Mesh::add_cylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments, Material m) {
  const glm::vec3 axis = glm::normalize(b - a);
  const glm::vec3 any = std::abs(axis.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
  const glm::vec3 u = glm::normalize(glm::cross(axis, any)), v = glm::cross(axis, u);
  auto ring = [&](const glm::vec3& o, int i) {
    const float phi = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
    return o + radius * (std::cos(phi) * u + std::sin(phi) * v);
  };
  for (int i = 0; i < segments; ++i) {
    add_quad(ring(a, i), ring(a, i + 1), ring(b, i + 1), ring(b, i), m);
    add_quad(a, a, ring(a, i + 1), ring(a, i), m);  // caps as fans (one degenerate triangle each)
    add_quad(b, b, ring(b, i), ring(b, i + 1), m);
  }
}

}  // namespace we::scenes
