// The built-in scenes: a city of textured blocks (Eurotown), a helicopter with thin rotors over a
// field (Kamov), a reading room with shelves (two panoramas), and the unit scenes of the tests.
#include "scenes/generators.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "scenes/error.hpp"
#include "scenes/texture.hpp"

namespace we::scenes {
namespace {

using glm::dvec3;
using glm::vec3;

double option(const GeneratorSpec& spec, const std::string& key) {
  const auto* info = find_generator(spec.name);
  const auto it = spec.options.find(key);
  return it != spec.options.end() ? it->second : info->options.at(key);
}

SceneDesc base_desc(const GeneratorSpec& spec, int width, int height, double fov_deg) {
  SceneDesc d;
  d.width = width;
  d.height = height;
  d.fov_deg = fov_deg;  // before the images: they sample at the output's rate
  d.name = spec.name;
  d.origin = "generator " + spec.name;
  d.generator = spec;
  return d;
}

int size_for(const SceneDesc& d, const GeneratorSpec& spec) { return reference_size(spec.scale, d.width, d.fov_deg); }

void add_cell(SceneDesc& d, const std::string& name, const dvec3& lo, const dvec3& hi,
              const std::vector<std::string>& groups) {
  Cell c{name, lo, hi, {}};
  for (std::size_t i = 0; i < d.images.size(); ++i)
    for (const auto& g : groups)
      if (d.images[i].group == g) c.images.push_back(i);
  d.cells.push_back(std::move(c));
}

void add_rotation(SceneDesc& d, const dvec3& eye, double yaw_deg = 0) {
  CameraPath p;
  p.name = "rot";
  p.kind = CameraPath::Kind::rotation;
  p.eye = eye;
  p.rate_deg_s = 90;  // the paper's rot: 90 degrees a second, one full turn
  p.duration_s = 4;
  p.yaw_deg = yaw_deg;
  d.paths.push_back(p);
}

// Keyframes at `speed` scene units a second through `points`, looking `ahead` along each leg; at an
// inner point the camera stops and turns to the next leg in `turn_s` seconds (so that it never
// stares sideways into a wall halfway down a street).
void add_walk(SceneDesc& d, const std::vector<dvec3>& points, double speed, double ahead, double drop = 0.05,
              double turn_s = 1) {
  CameraPath p;
  p.name = "typ";
  double t = 0;
  const auto look = [&](const dvec3& from, const dvec3& to) {
    return ahead * (glm::normalize(to - from) - dvec3(0, 0, drop));
  };
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k == 0) {
      p.keyframes.push_back(Keyframe::look(0, points[0], points[0] + look(points[0], points[1])));
      continue;
    }
    t += glm::length(points[k] - points[k - 1]) / speed;
    p.keyframes.push_back(Keyframe::look(t, points[k], points[k] + look(points[k - 1], points[k])));
    if (k + 1 < points.size() && turn_s > 0) {
      t += turn_s;
      p.keyframes.push_back(Keyframe::look(t, points[k], points[k] + look(points[k], points[k + 1])));
    }
  }
  d.paths.push_back(p);
}

// ---- town: Eurotown's analog ------------------------------------------------------------------
// Blocks of kBlock metres on a kPitch grid, streets between; street centres at -5 + 40 i.
constexpr float kPitch = 40, kBlock = 30;
constexpr double kStreet0 = -5;

GeneratedScene town(const GeneratorSpec& spec, SceneDesc base) {
  const int n = static_cast<int>(option(spec, "blocks"));
  const double cell_height = option(spec, "cell_height");
  const int k_blocks = static_cast<int>(option(spec, "cell_blocks"));
  if (n < 1 || n > 64) throw SceneError(fmt::format("generator town: blocks {}: expected 1 to 64", n));
  if (k_blocks < 1 || n % k_blocks != 0 || option(spec, "cell_blocks") != k_blocks)
    throw SceneError(fmt::format("generator town: cell_blocks {}: expected a whole number that divides blocks ({})",
                                 option(spec, "cell_blocks"), n));
  GeneratedScene g{std::move(base), {}, {}};
  Mesh& m = g.mesh;
  const float extent = n * kPitch;
  m.add_quad({-10, -10, 0}, {extent, -10, 0}, {extent, extent, 0}, {-10, extent, 0}, Material::asphalt);
  // Fields beyond the town, so that low views see ground rather than sky under the horizon.
  m.add_quad({-400, -400, -0.05f}, {400, -400, -0.05f}, {400, 400, -0.05f}, {-400, 400, -0.05f}, Material::grass);
  for (int bx = 0; bx < n; ++bx)
    for (int by = 0; by < n; ++by) {
      const float x0 = bx * kPitch, y0 = by * kPitch;
      m.add_box({x0, y0, 0}, {x0 + kBlock, y0 + kBlock, 0.15f}, Material::pavement);
      // 2 x 2 buildings a block, of varied height and facade.
      for (int q = 0; q < 4; ++q) {
        const float qx = x0 + 2 + (q & 1) * 13.5f, qy = y0 + 2 + (q >> 1) * 13.5f;
        const float hgt = 8 + 22 * hash01(bx, by, q, 101);
        const Material facade = hash01(bx, by, q, 103) < 0.5f ? Material::brick : Material::plaster;
        m.add_box({qx, qy, 0.15f}, {qx + 12.5f, qy + 12.5f, hgt}, facade);
        m.add_box({qx + 0.4f, qy + 0.4f, hgt}, {qx + 12.1f, qy + 12.1f, hgt + 0.6f}, Material::roof);
      }
    }
  SceneDesc& d = g.desc;
  const int size = size_for(d, spec);
  // Panoramas at every cell_blocks-th street crossing, on two levels: a regular 3D grid.
  auto pano = [](int i, int j, int k) { return fmt::format("p{}_{}_{}", i, j, k); };
  const double z0 = 2, z1 = z0 + cell_height, pitch = double(kPitch) * k_blocks;
  const int cells = n / k_blocks;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j <= cells; ++j)
      for (int i = 0; i <= cells; ++i)
        d.add_panorama(pano(i, j, k), dvec3(kStreet0 + pitch * i, kStreet0 + pitch * j, k ? z1 : z0), size);
  // A cell between 8 panoramas: crossing into a neighbour keeps 4 and replaces 4.
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      std::vector<std::string> corners;
      for (int k = 0; k < 2; ++k)
        for (int dj = 0; dj < 2; ++dj)
          for (int di = 0; di < 2; ++di) corners.push_back(pano(i + di, j + dj, k));
      add_cell(d, fmt::format("c{}_{}", i, j), dvec3(kStreet0 + pitch * i, kStreet0 + pitch * j, z0),
               dvec3(kStreet0 + pitch * (i + 1), kStreet0 + pitch * (j + 1), z1), corners);
    }
  // typ: down the first street, round a corner and up the next (a drive at 10 m/s, 4 m up).
  const int m2 = std::min(n, 2);
  const double x_turn = kStreet0 + kPitch * m2 - 4, zc = z0 + 2;
  std::vector<dvec3> pts{{kStreet0 + 2, kStreet0 + 1, zc}, {x_turn, kStreet0 + 1, zc}};
  if (n >= 2) pts.push_back({x_turn, kStreet0 + kPitch * m2 - 4, zc});
  add_walk(d, pts, 10, 20);
  add_rotation(d, {kStreet0 + 0.5 * kPitch, kStreet0 + 1, zc});
  return g;
}

// ---- helicopter: the Kamov's analog -----------------------------------------------------------
GeneratedScene helicopter(const GeneratorSpec& spec, SceneDesc base) {
  GeneratedScene g{std::move(base), {}, {}};
  Mesh& m = g.mesh;
  m.add_quad({-150, -150, 0}, {150, -150, 0}, {150, 150, 0}, {-150, 150, 0}, Material::grass);
  const float hz = 1.2f;                                                        // hovering: the skids clear the ground
  m.add_ellipsoid({0, 0, hz + 1.5f}, {5.0f, 1.3f, 1.4f}, 32, Material::paint);  // fuselage
  m.add_ellipsoid({3.6f, 0, hz + 1.9f}, {1.6f, 1.0f, 0.9f}, 24, Material::metal);             // cockpit glazing
  m.add_cylinder({-3.5f, 0, hz + 1.8f}, {-10.5f, 0, hz + 2.3f}, 0.35f, 12, Material::paint);  // tail boom
  m.add_box({-10.8f, -0.08f, hz + 2.0f}, {-9.6f, 0.08f, hz + 4.0f}, Material::paint);         // fin
  m.add_box({-10.6f, -2.0f, hz + 2.2f}, {-9.8f, 2.0f, hz + 2.32f}, Material::paint);          // stabiliser
  m.add_box({-1.0f, -3.2f, hz + 1.3f}, {0.6f, 3.2f, hz + 1.45f}, Material::paint);            // stub wings
  // Coaxial rotors: two hubs, three thin blades each (the thin parts IBRW finds hard).
  m.add_cylinder({0, 0, hz + 2.8f}, {0, 0, hz + 4.4f}, 0.18f, 12, Material::metal);
  for (int r = 0; r < 2; ++r) {
    const float z = hz + 3.4f + r * 0.9f;
    for (int b = 0; b < 3; ++b) {
      const float a = static_cast<float>(2 * M_PI / 3 * b + r * M_PI / 3 + 0.3);
      const glm::mat3 axes(vec3(std::cos(a), std::sin(a), 0), vec3(-std::sin(a), std::cos(a), 0), vec3(0, 0, 1));
      m.add_oriented_box(vec3(0, 0, z) + 3.6f * axes[0], {3.5f, 0.22f, 0.04f}, axes, Material::metal);
    }
  }
  for (float side : {-1.0f, 1.0f}) {  // skids on struts
    m.add_cylinder({-2.0f, side * 1.3f, 0.35f}, {2.6f, side * 1.3f, 0.35f}, 0.07f, 8, Material::metal);
    for (float x : {-1.2f, 1.6f})
      m.add_cylinder({x, side * 1.3f, 0.35f}, {x, side * 0.8f, hz + 0.6f}, 0.05f, 8, Material::metal);
  }
  SceneDesc& d = g.desc;
  const int size = size_for(d, spec);
  const double dist = option(spec, "distance");
  const dvec3 center(0, 0, hz + 2);
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * M_PI * k / 8;
    d.add_image(
        fmt::format("side{}", k),
        ibrw::Camera::look_at(size, size, 60, center + dvec3(dist * std::cos(a), dist * std::sin(a), 2.5), center));
  }
  // From above: its tiles straddle the helicopter and the ground far below it.
  d.add_image("top", ibrw::Camera::look_at(size, size, 60, center + dvec3(0, 0, 1.5 * dist), center, {1, 0, 0}));
  std::vector<std::string> all;
  for (const auto& im : d.images) all.push_back(im.group);
  add_cell(d, "all", dvec3(-2 * dist, -2 * dist, 0.3), dvec3(2 * dist, 2 * dist, 2 * dist), all);
  std::vector<dvec3> orbit;
  for (int k = 0; k <= 8; ++k) {
    const double a = 2 * M_PI * k / 8 + M_PI / 8;
    orbit.push_back(center + dvec3(1.1 * dist * std::cos(a), 1.1 * dist * std::sin(a), 1.5));
  }
  add_walk(d, orbit, 6, 1, 0.05, 0);  // an orbit: no stops
  // The orbit's targets: the helicopter, not the direction of travel.
  for (auto& k : d.paths.back().keyframes) k.target = center;
  add_rotation(d, center + dvec3(1.1 * dist, 0, 1.5), 180);
  return g;
}

// ---- room: the reading room's analog ----------------------------------------------------------
GeneratedScene room(const GeneratorSpec& spec, SceneDesc base) {
  GeneratedScene g{std::move(base), {}, {}};
  g.render.depth_noise = option(spec, "noise");
  g.render.noise_seed = 7;
  Mesh& m = g.mesh;
  const float lx = 7, ly = 4.5f, lz = 4.2f;  // half length, half width, height
  m.add_quad({-lx, -ly, 0}, {lx, -ly, 0}, {lx, ly, 0}, {-lx, ly, 0}, Material::wood);
  m.add_quad({-lx, -ly, lz}, {-lx, ly, lz}, {lx, ly, lz}, {lx, -ly, lz}, Material::plaster);
  m.add_quad({-lx, -ly, 0}, {-lx, -ly, lz}, {lx, -ly, lz}, {lx, -ly, 0}, Material::wallpaper);
  m.add_quad({-lx, ly, 0}, {lx, ly, 0}, {lx, ly, lz}, {-lx, ly, lz}, Material::wallpaper);
  m.add_quad({-lx, -ly, 0}, {-lx, ly, 0}, {-lx, ly, lz}, {-lx, -ly, lz}, Material::wallpaper);
  m.add_quad({lx, -ly, 0}, {lx, -ly, lz}, {lx, ly, lz}, {lx, ly, 0}, Material::wallpaper);
  // Shelves along both long walls: frames, five boards, rows of books of varied height and depth.
  for (float side : {-1.0f, 1.0f}) {
    const float y_wall = side * ly, y_front = side * (ly - 0.4f);
    const float y_lo = std::min(y_wall, y_front), y_hi = std::max(y_wall, y_front);
    for (int s = 0; s < 5; ++s) {
      const float x0 = -6.0f + s * 2.4f, x1 = x0 + 2.2f;
      m.add_box({x0, y_lo, 0}, {x0 + 0.05f, y_hi, 2.4f}, Material::wood);
      m.add_box({x1 - 0.05f, y_lo, 0}, {x1, y_hi, 2.4f}, Material::wood);
      for (int b = 0; b < 5; ++b) {
        const float z = 0.1f + b * 0.5f;
        m.add_box({x0, y_lo, z - 0.03f}, {x1, y_hi, z}, Material::wood);
        if (b == 4) continue;
        for (float x = x0 + 0.08f; x < x1 - 0.12f;) {
          const float run = 0.2f + 0.4f * hash01(static_cast<int>(x * 100), b, s, side > 0 ? 61 : 67);
          const float bh = 0.25f + 0.17f * hash01(static_cast<int>(x * 100), b, s, 71);
          const float depth = 0.22f + 0.12f * hash01(static_cast<int>(x * 100), b, s, 73);
          const float xe = std::min(x + run, x1 - 0.08f);
          const float yb = side > 0 ? ly - depth : -ly + depth;
          m.add_box({x, std::min(y_wall, yb), z}, {xe, std::max(y_wall, yb), z + bh}, Material::books);
          x = xe + 0.05f;
        }
      }
    }
  }
  // Tables with chairs down the middle.
  for (int t = 0; t < 3; ++t) {
    const float cx = -4.5f + 4.5f * t;
    m.add_box({cx - 1.2f, -0.6f, 0.72f}, {cx + 1.2f, 0.6f, 0.78f}, Material::wood);
    for (float sx : {-1.1f, 1.1f})
      for (float sy : {-0.5f, 0.5f})
        m.add_box({cx + sx - 0.04f, sy - 0.04f, 0}, {cx + sx + 0.04f, sy + 0.04f, 0.72f}, Material::wood);
    for (float sy : {-1.0f, 1.0f})
      for (float dx : {-0.6f, 0.6f}) {
        const float x = cx + dx, y = sy * 1.0f;
        m.add_box({x - 0.22f, y - 0.22f, 0.42f}, {x + 0.22f, y + 0.22f, 0.48f}, Material::fabric);
        const float yb = y + sy * 0.2f;
        m.add_box({x - 0.22f, std::min(yb, yb + sy * 0.04f), 0.48f}, {x + 0.22f, std::max(yb, yb + sy * 0.04f), 0.95f},
                  Material::wood);
        for (float lxo : {-0.18f, 0.18f})
          for (float lyo : {-0.18f, 0.18f})
            m.add_box({x + lxo - 0.02f, y + lyo - 0.02f, 0}, {x + lxo + 0.02f, y + lyo + 0.02f, 0.42f},
                      Material::metal);
      }
  }
  SceneDesc& d = g.desc;
  const int size = size_for(d, spec);
  d.add_panorama("scan0", {-2.25, 0.0, 1.5}, size);
  d.add_panorama("scan1", {2.25, 0.0, 1.5}, size);
  add_cell(d, "room", dvec3(-lx + 0.5, -ly + 0.5, 0.3), dvec3(lx - 0.5, ly - 0.5, lz - 0.3), {"scan0", "scan1"});
  add_walk(d, {{-5, -1.6, 1.6}, {0, -1.6, 1.6}, {5, 1.6, 1.6}}, 1.2, 3);
  add_rotation(d, {0, -1.6, 1.6});
  return g;
}

// ---- unit scenes ------------------------------------------------------------------------------
// One image from `eye` at `target`, one cell around the eye, a short sideways path.
GeneratedScene unit(const GeneratorSpec& spec, SceneDesc base, Mesh mesh, const dvec3& eye, const dvec3& target) {
  GeneratedScene g{std::move(base), std::move(mesh), {}};
  SceneDesc& d = g.desc;
  const int size = size_for(d, spec);
  d.add_image("ref", ibrw::Camera::look_at(size, size, 90, eye, target));
  add_cell(d, "cell", eye - dvec3(1.0), eye + dvec3(1.0), {"ref"});
  const dvec3 side = glm::normalize(glm::cross(target - eye, dvec3(0, 0, 1)));
  CameraPath p;
  p.name = "typ";
  p.keyframes = {Keyframe::look(0, eye - 0.5 * side, target), Keyframe::look(1, eye + 0.5 * side, target)};
  d.paths.push_back(p);
  add_rotation(d, eye);
  return g;
}

GeneratedScene plane(const GeneratorSpec& spec, SceneDesc base) {
  Mesh m;
  m.add_quad({-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}, Material::checker);
  return unit(spec, std::move(base), std::move(m), {0, -4, 3}, {0, 2, 0});
}

GeneratedScene box(const GeneratorSpec& spec, SceneDesc base) {
  Mesh m;
  m.add_box({-1, -1, -1}, {1, 1, 1}, Material::checker);
  return unit(spec, std::move(base), std::move(m), {2.5, -4, 2}, {0, 0, 0});
}

GeneratedScene step(const GeneratorSpec& spec, SceneDesc base) {
  Mesh m;  // facing the camera: the left half at depth 3, the right half at depth 6
  m.add_quad({-10, 3, -10}, {0, 3, -10}, {0, 3, 10}, {-10, 3, 10}, Material::checker);
  m.add_quad({0, 6, -10}, {10, 6, -10}, {10, 6, 10}, {0, 6, 10}, Material::checker);
  return unit(spec, std::move(base), std::move(m), {0, 0, 0}, {0, 1, 0});
}

GeneratedScene sphere(const GeneratorSpec& spec, SceneDesc base) {
  Mesh m;
  m.add_ellipsoid({0, 0, 0}, vec3(1), 64, Material::checker);
  return unit(spec, std::move(base), std::move(m), {0, -4, 0}, {0, 0, 0});
}

GeneratedScene sky(const GeneratorSpec& spec, SceneDesc base) {
  Mesh m;  // a ground and a box, seen level: the top half of the view is sky
  m.add_quad({-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}, Material::checker);
  m.add_box({-1, 4, 0}, {1, 6, 1.5f}, Material::brick);
  return unit(spec, std::move(base), std::move(m), {0, 0, 1}, {0, 5, 1});
}

using Builder = GeneratedScene (*)(const GeneratorSpec&, SceneDesc);

const std::map<std::string, Builder>& builders() {
  static const std::map<std::string, Builder> b{
      {"town", town}, {"helicopter", helicopter}, {"room", room}, {"plane", plane}, {"box", box},
      {"step", step}, {"sphere", sphere},         {"sky", sky}};
  return b;
}

}  // namespace

const std::vector<GeneratorInfo>& generator_list() {
  static const std::vector<GeneratorInfo> list{
      {"town",
       "a grid of city blocks with textured facades and streets; panoramas on a regular 3D grid, at every "
       "cell_blocks-th street crossing, a cell between each 8 (the paper's Eurotown)",
       {{"blocks", 4}, {"cell_height", 8}, {"cell_blocks", 1}}},
      {"helicopter",
       "a helicopter with thin rotor blades hovering over a field; eight images around it and one from "
       "above (the paper's Kamov)",
       {{"distance", 18}}},
      {"room",
       "a reading room with shelves, tables and chairs; two panoramas, optional range-finder noise on depth "
       "(noise: standard deviation in metres)",
       {{"noise", 0}}},
      {"plane", "unit: a checkered ground plane seen obliquely", {}},
      {"box", "unit: a checkered box against the sky", {}},
      {"step", "unit: two facing planes at depths 3 and 6", {}},
      {"sphere", "unit: a checkered sphere against the sky", {}},
      {"sky", "unit: a ground and a box seen level, the top half sky", {}},
  };
  return list;
}

const GeneratorInfo* find_generator(const std::string& name) {
  for (const auto& g : generator_list())
    if (g.name == name) return &g;
  return nullptr;
}

int reference_size(double scale, int width, double fov_deg) {
  const double rate = width / std::tan(glm::radians(fov_deg) / 2);  // 2 f: a 90-degree face's side
  return std::max(16, 16 * static_cast<int>(std::lround(scale * rate / 16)));
}

GeneratedScene generate(const GeneratorSpec& spec, int width, int height, double fov_deg) {
  const auto* info = find_generator(spec.name);
  if (!info) {
    std::string names;
    for (const auto& g : generator_list()) names += (names.empty() ? "" : ", ") + g.name;
    throw SceneError(fmt::format("generator {}: unknown; expected one of {}", spec.name, names));
  }
  for (const auto& [k, v] : spec.options)
    if (!info->options.count(k)) {
      std::string names;
      for (const auto& [o, d] : info->options) names += fmt::format("{}{}", names.empty() ? "" : ", ", o);
      throw SceneError(
          fmt::format("generator {}: option {}: unknown; expected {}", spec.name, k, names.empty() ? "none" : names));
    }
  if (!(spec.scale > 0) || spec.scale > 16)
    throw SceneError(
        fmt::format("generator {}: scale {}: expected a factor above 0 and at most 16", spec.name, spec.scale));
  return builders().at(spec.name)(spec, base_desc(spec, width, height, fov_deg));
}

}  // namespace we::scenes
