// Analytic test scenes for the IBRW tests: textured planes ray cast in closed form, an independent
// path to reference depth images and ground truth (nothing here calls the kernels under test).
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "model/ibrw/camera.hpp"
#include "model/ibrw/image.hpp"

namespace we::ibrw::test {

// A rectangle in 3D: origin + s e1 + t e2, 0 <= s, t <= 1 (set `infinite` for a whole plane).
struct Quadrilateral {
  glm::dvec3 origin, e1, e2;
  bool infinite = false;
  glm::vec3 tint{1, 1, 1};
};

struct Scene {
  std::vector<Quadrilateral> surfaces;
  glm::vec3 sky{0.55f, 0.7f, 0.9f};
};

// A smooth procedural texture in surface coordinates: a few low-frequency sinusoids, features of
// about `period` scene units, values well inside (0, 1).
inline glm::vec3 texture_at(double s, double t, double period, const glm::vec3& tint) {
  const double k = 2 * M_PI / period;
  const double a = 0.5 + 0.2 * std::sin(k * s) * std::cos(0.7 * k * t) + 0.15 * std::sin(0.45 * k * (s + t) + 1.0);
  const double b = 0.5 + 0.25 * std::cos(0.8 * k * t + 0.3) * std::sin(0.35 * k * s);
  const double c = 0.45 + 0.2 * std::sin(0.6 * k * (s - t));
  return glm::vec3(float(a), float(b), float(c)) * tint;
}

// Nearest hit of the ray C + z * dir (dir with view-axis component 1, so z is the depth).
struct Hit {
  double z = std::numeric_limits<double>::infinity();
  glm::vec3 color;
};

inline Hit cast(const Scene& scene, const glm::dvec3& c, const glm::dvec3& dir, double period) {
  Hit best;
  best.color = scene.sky;
  for (const Quadrilateral& q : scene.surfaces) {
    const glm::dvec3 n = glm::cross(q.e1, q.e2);
    const double den = glm::dot(n, dir);
    if (std::fabs(den) < 1e-15) continue;
    const double z = glm::dot(n, q.origin - c) / den;
    if (!(z > 1e-9) || z >= best.z) continue;
    const glm::dvec3 p = c + z * dir - q.origin;
    // Surface coordinates of p: solve p = s e1 + t e2 (e1, e2 orthogonal here).
    const double s = glm::dot(p, q.e1) / glm::dot(q.e1, q.e1), t = glm::dot(p, q.e2) / glm::dot(q.e2, q.e2);
    if (!q.infinite && (s < 0 || s > 1 || t < 0 || t > 1)) continue;
    best.z = z;
    best.color = texture_at(s * glm::length(q.e1), t * glm::length(q.e2), period, q.tint);
  }
  return best;
}

// Colour and depth at every pixel centre.
inline DepthImage render_analytic(const Scene& scene, const Camera& cam, double period = 1.0) {
  DepthImage im;
  im.camera = cam;
  im.color = Image(cam.width(), cam.height());
  im.depth.assign(std::size_t(cam.width()) * cam.height(), 0.f);
  for (int j = 0; j < cam.height(); ++j)
    for (int i = 0; i < cam.width(); ++i) {
      const Hit h = cast(scene, cam.center(), cam.ray(i + 0.5, j + 0.5), period);
      im.color.at(i, j) = h.color;
      im.depth[std::size_t(j) * cam.width() + i] = float(h.z);
    }
  return im;
}

// A textured ground plane z = 0 (world +z up), with sky above the horizon.
inline Scene ground_plane() {
  Scene s;
  s.surfaces.push_back({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, true, {1, 1, 1}});
  return s;
}

// A wall facing -x at x = `x_wall` (the near depth) in front of a far wall at x = `x_far`.
inline Scene two_depth_step(double x_wall = 4, double x_far = 12) {
  Scene s;
  s.surfaces.push_back({{x_far, -50, -50}, {0, 100, 0}, {0, 0, 100}, false, {0.9f, 1.0f, 0.8f}});
  s.surfaces.push_back(
      {{x_wall, -1.1, -3}, {0, 1.17, 0}, {0, 0, 6}, false, {1.0f, 0.8f, 0.9f}});  // edges off the tile grid
  return s;
}

}  // namespace we::ibrw::test
