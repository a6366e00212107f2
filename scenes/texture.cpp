// Procedural textures of the generated scenes: bricks, windows, asphalt, wood, books, ...
#include "scenes/texture.hpp"

#include <cmath>

namespace we::scenes {
namespace {

float fract(float x) { return x - std::floor(x); }

float fbm(const glm::vec3& p, std::uint32_t seed) {
  return 0.5f * value_noise(p, seed) + 0.3f * value_noise(2.03f * p, seed + 1) + 0.2f * value_noise(4.1f * p, seed + 2);
}

// Two texture coordinates on the surface: the world axes most nearly in its plane.
glm::vec2 planar(const glm::vec3& p, const glm::vec3& n) {
  const glm::vec3 a = glm::abs(n);
  if (a.z >= a.x && a.z >= a.y) return {p.x, p.y};
  if (a.x >= a.y) return {p.y, p.z};
  return {p.x, p.z};
}

bool vertical(const glm::vec3& n) { return std::abs(n.z) < 0.5f; }

// A facade: windows on a 3.2 m x 3 m grid above the ground floor's door height.
bool window_at(const glm::vec2& uv) {
  const float fu = fract(uv.x / 3.2f), fv = fract(uv.y / 3.0f);
  return uv.y > 2.5f && fu > 0.25f && fu < 0.75f && fv > 0.3f && fv < 0.8f;
}

glm::vec3 window_color(const glm::vec2& uv) {
  const auto cell = glm::floor(uv / glm::vec2(3.2f, 3.0f));
  const float lit = hash01(static_cast<int>(cell.x), static_cast<int>(cell.y), 7);
  return lit > 0.8f ? glm::vec3(0.9f, 0.8f, 0.45f) : glm::vec3(0.08f, 0.1f, 0.16f) * (0.6f + lit);
}

glm::vec3 base_color(Material m, const glm::vec3& p, const glm::vec3& n) {
  const glm::vec2 uv = planar(p, n);
  switch (m) {
    case Material::vertex_color:
    case Material::textured:
      return glm::vec3(0.5f);
    case Material::checker: {
      const int c = static_cast<int>(std::floor(uv.x * 2.0f) + std::floor(uv.y * 2.0f)) & 1;
      const float g = 0.8f + 0.2f * fbm(8.0f * p, 11);
      return (c ? glm::vec3(0.9f, 0.55f, 0.2f) : glm::vec3(0.15f, 0.25f, 0.6f)) * g;
    }
    case Material::brick: {
      if (vertical(n) && window_at(uv)) return window_color(uv);
      // Large facing bricks (0.15 m courses): finer ones alias at VGA from across a street.
      const float row = std::floor(uv.y / 0.15f);
      const float u = uv.x / 0.45f + 0.5f * (static_cast<int>(row) & 1);
      const bool mortar = fract(uv.y / 0.15f) < 0.12f || fract(u) < 0.05f;
      const float h = hash01(static_cast<int>(std::floor(u)), static_cast<int>(row), 3);
      return mortar ? glm::vec3(0.7f, 0.68f, 0.62f) : glm::vec3(0.55f + 0.2f * h, 0.22f + 0.08f * h, 0.15f);
    }
    case Material::plaster: {
      if (vertical(n) && window_at(uv)) return window_color(uv);
      const float tint = hash01(static_cast<int>(std::floor(p.x / 20)), static_cast<int>(std::floor(p.y / 20)), 5);
      const glm::vec3 base = glm::mix(glm::vec3(0.85f, 0.78f, 0.6f), glm::vec3(0.6f, 0.7f, 0.75f), tint);
      return base * (0.85f + 0.15f * fbm(3.0f * p, 13));
    }
    case Material::roof: {
      const bool seam = fract(uv.x / 0.4f) < 0.08f || fract(uv.y / 0.3f) < 0.08f;
      return (seam ? glm::vec3(0.25f, 0.12f, 0.1f) : glm::vec3(0.5f, 0.22f, 0.16f)) * (0.8f + 0.2f * fbm(p, 17));
    }
    case Material::asphalt: {
      const float g = 0.18f + 0.1f * fbm(6.0f * p, 19);
      // Dashed centre lines along both axes of the street grid (streets centred on -5 + 40 k).
      const float cx = std::abs(fract((p.x + 5.0f) / 40.0f + 0.5f) - 0.5f) * 40.0f;
      const float cy = std::abs(fract((p.y + 5.0f) / 40.0f + 0.5f) - 0.5f) * 40.0f;
      const bool mark = (cx < 0.12f && fract(p.y / 6.0f) < 0.5f) || (cy < 0.12f && fract(p.x / 6.0f) < 0.5f);
      return mark ? glm::vec3(0.85f, 0.85f, 0.8f) : glm::vec3(g);
    }
    case Material::pavement: {
      const bool joint = fract(uv.x / 0.6f) < 0.05f || fract(uv.y / 0.6f) < 0.05f;
      return joint ? glm::vec3(0.35f) : glm::vec3(0.6f, 0.58f, 0.55f) * (0.85f + 0.15f * fbm(4.0f * p, 23));
    }
    case Material::grass: {
      const float g = fbm(2.0f * p, 29), d = fbm(0.2f * p, 31);
      return glm::mix(glm::vec3(0.15f, 0.35f, 0.1f), glm::vec3(0.45f, 0.4f, 0.22f), d) * (0.7f + 0.5f * g);
    }
    case Material::paint: {
      const float c = fbm(0.8f * p, 37);
      return c < 0.45f  ? glm::vec3(0.25f, 0.3f, 0.18f)
             : c < 0.6f ? glm::vec3(0.45f, 0.42f, 0.3f)
                        : glm::vec3(0.15f, 0.17f, 0.12f);
    }
    case Material::metal:
      return glm::vec3(0.3f, 0.32f, 0.35f) * (0.8f + 0.3f * fbm(10.0f * p, 41));
    case Material::wood: {
      const float plank = std::floor(uv.x / 0.15f);
      const float ring = fract(4.0f * uv.y + 3.0f * value_noise(glm::vec3(uv * 2.0f, plank), 43));
      const float h = hash01(static_cast<int>(plank), 0, 0, 47);
      return glm::vec3(0.45f + 0.15f * h, 0.28f + 0.08f * h, 0.14f) * (0.8f + 0.25f * ring) *
             (fract(uv.x / 0.15f) < 0.04f ? 0.5f : 1.0f);
    }
    case Material::wallpaper: {
      const float stripe = fract(uv.x / 0.3f) < 0.5f ? 1.0f : 0.85f;
      const float dots = std::sin(40.0f * uv.x) * std::sin(40.0f * uv.y) > 0.7f ? 0.8f : 1.0f;
      return glm::vec3(0.75f, 0.72f, 0.6f) * stripe * dots;
    }
    case Material::books: {
      const int spine = static_cast<int>(std::floor((std::abs(n.x) > std::abs(n.y) ? p.y : p.x) / 0.035f));
      const glm::vec3 c(hash01(spine, 0, 1, 53), hash01(spine, 0, 2, 53), hash01(spine, 0, 3, 53));
      return 0.15f + 0.6f * c;
    }
    case Material::fabric: {
      const float weave = 0.5f + 0.5f * std::sin(120.0f * uv.x) * std::sin(120.0f * uv.y);
      return glm::vec3(0.5f, 0.12f, 0.12f) * (0.8f + 0.2f * weave);
    }
  }
  return glm::vec3(1, 0, 1);
}

}  // namespace

float hash01(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  // Coordinates folded by large odd multipliers, then a two-round integer finalizer (lowbias32):
  // cheap, since textures call it two dozen times a ray, and well mixed in every bit.
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8DA6B343u ^ static_cast<std::uint32_t>(y) * 0xD8163841u ^
                    static_cast<std::uint32_t>(z) * 0xCB1AB31Fu ^ seed * 0x9E3779B9u;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

float value_noise(const glm::vec3& p, std::uint32_t seed) {
  const glm::vec3 f = glm::floor(p);
  const glm::vec3 t = p - f;
  const glm::vec3 s = t * t * (3.0f - 2.0f * t);
  const int x = static_cast<int>(f.x), y = static_cast<int>(f.y), z = static_cast<int>(f.z);
  auto h = [&](int dx, int dy, int dz) { return hash01(x + dx, y + dy, z + dz, seed); };
  const float x00 = glm::mix(h(0, 0, 0), h(1, 0, 0), s.x), x10 = glm::mix(h(0, 1, 0), h(1, 1, 0), s.x);
  const float x01 = glm::mix(h(0, 0, 1), h(1, 0, 1), s.x), x11 = glm::mix(h(0, 1, 1), h(1, 1, 1), s.x);
  return glm::mix(glm::mix(x00, x10, s.y), glm::mix(x01, x11, s.y), s.z);
}

glm::vec3 light(const glm::vec3& base, const glm::vec3& n) {
  static const glm::vec3 sun = glm::normalize(glm::vec3(0.4f, 0.25f, 0.88f));
  return base * (0.45f + 0.55f * std::abs(glm::dot(n, sun)));
}

glm::vec3 shade(Material m, const glm::vec3& p, const glm::vec3& n) { return light(base_color(m, p, n), n); }

}  // namespace we::scenes
