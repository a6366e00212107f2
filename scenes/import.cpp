// Importing a user's data: PLY and OBJ meshes, and RGB-D frames (PNG/JPEG colour, 16-bit PNG depth).
#include "scenes/import.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include <fmt/format.h>
#include <stb/stb_image.h>

#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/generators.hpp"
#include "scenes/input_file.hpp"
#include "scenes/texture.hpp"
#include "scenes/yaml_reader.hpp"

namespace we::scenes {
namespace fs = std::filesystem;

namespace {

std::string extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// ---- PLY ---------------------------------------------------------------------------------------

enum class PlyFormat { ascii, little, big };

struct PlyProperty {
  std::string name;
  int bytes = 0;        // of the value (of the list's items for a list)
  bool is_float = false, is_signed = false;
  bool list = false;
  int count_bytes = 0;  // of a list's length
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> props;
};

bool ply_type(const std::string& t, int& bytes, bool& is_float, bool& is_signed) {
  static const struct {
    const char* name;
    int bytes;
    bool f, s;
  } types[] = {{"char", 1, false, true},    {"int8", 1, false, true},    {"uchar", 1, false, false},
               {"uint8", 1, false, false},  {"short", 2, false, true},   {"int16", 2, false, true},
               {"ushort", 2, false, false}, {"uint16", 2, false, false}, {"int", 4, false, true},
               {"int32", 4, false, true},   {"uint", 4, false, false},   {"uint32", 4, false, false},
               {"float", 4, true, true},    {"float32", 4, true, true},  {"double", 8, true, true},
               {"float64", 8, true, true}};
  for (const auto& x : types)
    if (t == x.name) {
      bytes = x.bytes, is_float = x.f, is_signed = x.s;
      return true;
    }
  return false;
}

// Reads the values of a PLY body, ASCII or binary, as doubles.
class PlyValues {
 public:
  PlyValues(std::istream& in, PlyFormat f, std::string path) : in_(in), format_(f), path_(std::move(path)) {}

  double read(int bytes, bool is_float, bool is_signed, const std::string& where) {
    if (format_ == PlyFormat::ascii) {
      double v = 0;
      if (!(in_ >> v)) throw SceneError(fmt::format("{}: {}: expected a number (file truncated?)", path_, where));
      return v;
    }
    unsigned char b[8] = {};
    if (!in_.read(reinterpret_cast<char*>(b), bytes))
      throw SceneError(fmt::format("{}: {}: unexpected end of file (truncated?)", path_, where));
    // Host order is little-endian on every machine we build for; swap big-endian files.
    if (format_ == PlyFormat::big) std::reverse(b, b + bytes);
    if (is_float) {
      if (bytes == 4) {
        float f;
        std::memcpy(&f, b, 4);
        return f;
      }
      double d;
      std::memcpy(&d, b, 8);
      return d;
    }
    std::uint64_t u = 0;
    for (int i = bytes - 1; i >= 0; --i) u = (u << 8) | b[i];
    if (is_signed && bytes < 8 && (u >> (8 * bytes - 1)) & 1) return static_cast<double>(static_cast<std::int64_t>(u) - (std::int64_t{1} << (8 * bytes)));
    return static_cast<double>(u);
  }

 private:
  std::istream& in_;
  PlyFormat format_;
  std::string path_;
};

// Colours in files are sRGB (8-bit: 0 to 255, float: 0 to 1); we keep linear.
glm::vec3 file_color(double r, double g, double b, bool bytes) {
  const float s = bytes ? 1.0f / 255.0f : 1.0f;
  return {srgb_decode(static_cast<float>(r) * s), srgb_decode(static_cast<float>(g) * s), srgb_decode(static_cast<float>(b) * s)};
}

// The polygon's vertices idx[i..j], closed by the edge from idx[j] to idx[i], as triangles: those of
// the part before its middle vertex, the middle one's, then the part after. A triangle or a quad
// comes out as a fan from its first vertex. A long polygon's triangles stay about as wide as they
// are long, where a fan's are slivers across the whole polygon whose boxes every ray meets: a convex
// 100000-vertex polygon took 17 s to ray cast as a fan (one frame, scale 1), 0.8 s split so. Time
// and triangles (n - 2) are linear in n; the recursion is log2(n) deep.
void add_polygon_part(Mesh& m, const std::vector<long>& idx, std::size_t i, std::size_t j) {
  while (j - i >= 2) {
    const std::size_t mid = (i + j + 1) / 2;
    add_polygon_part(m, idx, i, mid);
    m.triangles.push_back({static_cast<unsigned>(idx[i]), static_cast<unsigned>(idx[mid]), static_cast<unsigned>(idx[j])});
    m.materials.push_back(Material::vertex_color);
    i = mid;
  }
}

void add_polygon(Mesh& m, const std::vector<long>& idx, const std::string& where) {
  const auto n = static_cast<long>(m.positions.size());
  for (long i : idx)
    if (i < 0 || i >= n) throw SceneError(fmt::format("{}: vertex index {} out of range ({} vertices)", where, i, n));
  add_polygon_part(m, idx, 0, idx.size() - 1);
}

Mesh read_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(fmt::format("{}: cannot open mesh file", path));
  std::string line;
  std::getline(in, line);
  if (line != "ply" && line != "ply\r") throw SceneError(fmt::format("{}:1: not a PLY file; expected 'ply' on the first line", path));
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  int lineno = 1;
  bool header_done = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    const auto bad = [&](const std::string& what) { return SceneError(fmt::format("{}:{}: {}", path, lineno, what)); };
    if (word == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii") format = PlyFormat::ascii;
      else if (f == "binary_little_endian") format = PlyFormat::little;
      else if (f == "binary_big_endian") format = PlyFormat::big;
      else throw bad(fmt::format("format {}: expected ascii, binary_little_endian or binary_big_endian", f));
    } else if (word == "element") {
      PlyElement e;
      long long count = -1;
      // A count past long long (found by fuzzing) fails the stream and reads as its maximum.
      if (!(ls >> e.name >> count) || count < 0) throw bad("element: expected a name and a count");
      e.count = static_cast<std::size_t>(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw bad("property before any element");
      PlyProperty p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        bool f = false;
        if (!ply_type(ct, p.count_bytes, f, p.count_signed) || f || !ply_type(it, p.bytes, p.is_float, p.is_signed))
          throw bad(fmt::format("property list {} {}: unknown types", ct, it));
        p.list = true;
      } else {
        ls >> p.name;
        if (!ply_type(t, p.bytes, p.is_float, p.is_signed)) throw bad(fmt::format("property {}: unknown type {}", p.name, t));
      }
      elements.back().props.push_back(p);
    } else if (word == "end_header") {
      header_done = true;
      break;
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      throw bad(fmt::format("unknown header line '{}'", word));
    }
  }
  if (!header_done) throw SceneError(fmt::format("{}: no end_header (truncated?)", path));

  Mesh m;
  PlyValues values(in, format, path);
  for (const auto& e : elements) {
    const auto find = [&](std::initializer_list<const char*> names) {
      for (std::size_t i = 0; i < e.props.size(); ++i)
        for (const char* n : names)
          if (e.props[i].name == n) return static_cast<int>(i);
      return -1;
    };
    const int px = find({"x"}), py = find({"y"}), pz = find({"z"});
    const int cr = find({"red", "r", "diffuse_red"}), cg = find({"green", "g", "diffuse_green"}), cb = find({"blue", "b", "diffuse_blue"});
    const int fi = find({"vertex_indices", "vertex_index"});
    const bool vertex = e.name == "vertex", face = e.name == "face";
    if (vertex && (px < 0 || py < 0 || pz < 0)) throw SceneError(fmt::format("{}: element vertex has no x, y and z", path));
    if (face && fi < 0) throw SceneError(fmt::format("{}: element face has no vertex_indices", path));
    const bool colored = vertex && cr >= 0 && cg >= 0 && cb >= 0;
    // An element without properties holds no bytes, whatever its count (found by fuzzing: a count
    // of 2^63 - 1 spun here).
    if (e.props.empty()) continue;
    std::vector<double> row(e.props.size());
    std::vector<long> idx;
    for (std::size_t r = 0; r < e.count; ++r) {
      const std::string where = fmt::format("{} {}", e.name, r);
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        if (!p.list) {
          row[k] = values.read(p.bytes, p.is_float, p.is_signed, where);
          continue;
        }
        const double n = values.read(p.count_bytes, false, p.count_signed, where);
        if (n < 0 || n > 1e6) throw SceneError(fmt::format("{}: {}: list of {} items", path, where, n));
        if (static_cast<int>(k) == fi) idx.clear();
        for (int i = 0; i < static_cast<int>(n); ++i) {
          const double v = values.read(p.bytes, p.is_float, p.is_signed, where);
          if (static_cast<int>(k) != fi) continue;
          // A float index (found by fuzzing: 7.8e31) must fit a long before it is one.
          if (!(std::fabs(v) < 9.007199254740992e15))
            throw SceneError(fmt::format("{}: {}: vertex index {} out of range", path, where, v));
          idx.push_back(static_cast<long>(v));
        }
      }
      if (vertex) {
        m.positions.emplace_back(row[px], row[py], row[pz]);
        if (colored) m.colors.push_back(file_color(row[cr], row[cg], row[cb], !e.props[cr].is_float));
      } else if (face) {
        if (idx.size() < 3)
          throw SceneError(fmt::format("{}: face {}: {} vertices; expected at least 3", path, r, idx.size()));
        add_polygon(m, idx, fmt::format("{}: face {}", path, r));
      }
    }
  }
  return m;
}

// ---- OBJ ---------------------------------------------------------------------------------------

Mesh read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(fmt::format("{}: cannot open mesh file", path));
  Mesh m;
  bool any_color = false, all_color = true;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "v") {
      std::vector<double> v;
      for (double x; ls >> x;) v.push_back(x);
      if (v.size() != 3 && v.size() != 4 && v.size() != 6 && v.size() != 7)
        throw SceneError(fmt::format("{}:{}: v: {} numbers; expected x y z, optionally w or r g b", path, lineno, v.size()));
      m.positions.emplace_back(v[0], v[1], v[2]);
      if (v.size() >= 6) {
        m.colors.push_back(file_color(v[v.size() - 3], v[v.size() - 2], v[v.size() - 1], false));
        any_color = true;
      } else {
        m.colors.emplace_back(0.5f);
        all_color = false;
      }
    } else if (word == "f") {
      std::vector<long> idx;
      for (std::string tok; ls >> tok;) {
        char* end = nullptr;
        const long i = std::strtol(tok.c_str(), &end, 10);
        if (end == tok.c_str() || i == 0) throw SceneError(fmt::format("{}:{}: f: '{}' is not a vertex index", path, lineno, tok));
        // OBJ counts from 1; negative indices count back from the latest vertex.
        idx.push_back(i > 0 ? i - 1 : static_cast<long>(m.positions.size()) + i);
      }
      if (idx.size() < 3) throw SceneError(fmt::format("{}:{}: f: {} vertices; expected at least 3", path, lineno, idx.size()));
      add_polygon(m, idx, fmt::format("{}:{}: f", path, lineno));
    }
  }
  if (!any_color || !all_color) m.colors.clear();
  return m;
}

// A mesh without colours gets a procedural field over its own size: textured, like the generators.
void color_field(Mesh& m) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const float scale = 12.0f / std::max(glm::length(hi - lo), 1e-6f);
  m.colors.clear();
  for (const auto& p : m.positions) {
    const glm::vec3 q = (p - lo) * scale;
    const float a = value_noise(q, 3), b = value_noise(2.7f * q, 5);
    m.colors.push_back(glm::mix(glm::vec3(0.75f, 0.6f, 0.35f), glm::vec3(0.2f, 0.35f, 0.6f), a) * (0.6f + 0.5f * b));
  }
}

}  // namespace

bool is_mesh_file(const std::string& path) {
  const auto e = extension(path);
  return e == ".ply" || e == ".obj";
}

bool is_rgbd_frame(const std::string& path) {
  const auto e = extension(path);
  return e == ".yaml" || e == ".yml" || e == ".json";
}

Mesh read_mesh(const std::string& path, bool y_up) {
  const auto e = extension(path);
  if (e != ".ply" && e != ".obj") throw SceneError(fmt::format("{}: not a mesh file; expected .ply or .obj", path));
  require_regular_file(path);
  Mesh m = e == ".ply" ? read_ply(path) : read_obj(path);
  if (m.triangles.empty()) throw SceneError(fmt::format("{}: no faces; expected a triangle or polygon mesh", path));
  // The ray caster works in single precision: a unit cube scaled by 1e12 keeps its 81 selected
  // tiles, by 1e13 it kept 38, by 1e18 Embree aborted on an invalid ray (a double read into a
  // float is +inf past 3.4e38).
  constexpr float kLargestCoordinate = 1e12f;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3& p = m.positions[v];
    if (!(std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) <= kLargestCoordinate))
      throw SceneError(fmt::format("{}: vertex {} ({}, {}, {}): not finite or too large; expected coordinates within "
                                   "+-{:g}",
                                   path, v + (e == ".obj"), p.x, p.y, p.z, kLargestCoordinate));
  }
  const auto has_area = [&](const glm::uvec3& t) {
    const glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
    return glm::length(glm::cross(b - a, c - a)) > 0;
  };
  if (std::none_of(m.triangles.begin(), m.triangles.end(), has_area))
    throw SceneError(fmt::format("{}: all {} triangles have zero area (their vertices coincide or are collinear); "
                                 "expected a surface",
                                 path, m.triangles.size()));
  if (y_up)
    for (auto& p : m.positions) p = glm::vec3(p.x, -p.z, p.y);  // +y up becomes +z up, right-handed
  if (m.colors.size() != m.positions.size()) color_field(m);
  return m;
}

SceneDesc mesh_scene_layout(const Mesh& mesh, const std::string& name, const MeshLayout& l) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const auto& p : mesh.positions) lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
  const glm::dvec3 c = 0.5 * (lo + hi);
  const double r = std::max(0.5 * glm::length(hi - lo), 1e-6);
  const double dist = std::max(l.distance, 1.05) * r;
  SceneDesc d;
  d.name = name;
  d.origin = "mesh " + name;
  // The bounding sphere fills the view with a margin.
  const double fov = std::min(170.0, glm::degrees(2.2 * std::asin(r / dist)));
  const double f_out = d.width / (2 * std::tan(glm::radians(d.fov_deg) / 2));
  const int size = l.size > 0 ? l.size : std::max(16, 16 * static_cast<int>(std::lround(l.scale * f_out * 2 * std::tan(glm::radians(fov) / 2) / 16)));
  const double e = glm::radians(l.elevation);
  for (int k = 0; k < l.images; ++k) {
    const double a = 2 * M_PI * k / l.images;
    d.add_image(fmt::format("view{}", k), ibrw::Camera::look_at(size, size, fov, c + dist * glm::dvec3(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e)), c));
  }
  if (l.top) d.add_image("top", ibrw::Camera::look_at(size, size, fov, c + glm::dvec3(0, 0, dist), c, {1, 0, 0}));
  Cell cell{"all", c - glm::dvec3(1.3 * dist), c + glm::dvec3(1.3 * dist), {}};
  for (std::size_t i = 0; i < d.images.size(); ++i) cell.images.push_back(i);
  d.cells.push_back(cell);
  CameraPath typ;
  typ.name = "typ";
  for (int k = 0; k <= 8; ++k) {
    const double a = 2 * M_PI * k / 8 + M_PI / 8;
    typ.keyframes.push_back(Keyframe::look(1.5 * k, c + 1.15 * dist * glm::dvec3(std::cos(a) * std::cos(e / 2), std::sin(a) * std::cos(e / 2), std::sin(e / 2)), c));
  }
  d.paths.push_back(typ);
  CameraPath rot;
  rot.name = "rot";
  rot.kind = CameraPath::Kind::rotation;
  rot.eye = c + glm::dvec3(1.15 * dist, 0, 0);
  rot.yaw_deg = 180;  // starts facing the object
  d.paths.push_back(rot);
  return d;
}

// ---- RGB-D -------------------------------------------------------------------------------------

namespace {

// An image a frame description names, looked at before stb opens it: a FIFO would block the open.
void require_image_file(const std::string& description, const char* key, const std::string& image) {
  if (const std::string what = config::regular_file_problem(image); !what.empty())
    throw SceneError(fmt::format("{}: {}: {}: {}", description, key, image, what));
}

RgbdFrame read_rgbd_description(const std::string& path) {
  YamlReader r(path, fs::path(path).parent_path().string());
  const YAML::Node root = load_yaml_file(path, "RGB-D frame description");
  r.expect_map(root, "", {"color", "depth", "depth_scale", "convention", "intrinsics", "pose"});
  RgbdFrame f;
  f.color = r.path(r.required(root, "", "color"), "color");
  f.depth = r.path(r.required(root, "", "depth"), "depth");
  if (root["depth_scale"]) f.depth_scale = r.positive(root["depth_scale"], "depth_scale");
  const YAML::Node k = r.required(root, "", "intrinsics");
  if (k.IsMap()) {
    r.expect_map(k, "intrinsics", {"fx", "fy", "cx", "cy"});
    f.k = {r.positive(r.required(k, "intrinsics", "fx"), "intrinsics.fx"), r.positive(r.required(k, "intrinsics", "fy"), "intrinsics.fy"),
           r.number(r.required(k, "intrinsics", "cx"), "intrinsics.cx"), r.number(r.required(k, "intrinsics", "cy"), "intrinsics.cy")};
  } else if (k.IsSequence() && k.size() == 3) {  // the 3x3 matrix K, by rows
    std::vector<double> m;
    for (std::size_t i = 0; i < 3; ++i)
      for (double v : r.numbers(k[i], fmt::format("intrinsics[{}]", i), 3)) m.push_back(v);
    if (!(m[0] > 0) || !(m[4] > 0) || m[1] != 0 || m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1)
      r.fail(k, "intrinsics", "expected K = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
    f.k = {m[0], m[4], m[2], m[5]};
  } else {
    const auto v = r.numbers(k, "intrinsics", 4);
    if (!(v[0] > 0) || !(v[1] > 0)) r.fail(k, "intrinsics", "expected positive focal lengths [fx, fy, cx, cy]");
    f.k = {v[0], v[1], v[2], v[3]};
  }
  // OpenCV (TUM, Open3D, Kinect SDKs) puts pixel centres at integers, we at i + 1/2: its principal
  // point is half a pixel short of ours (cx = 319.5 is the centre of a 640-wide image).
  const std::string convention = root["convention"] ? r.text(root["convention"], "convention") : "opencv";
  if (convention == "opencv") {
    f.k.cx += 0.5;
    f.k.cy += 0.5;
  } else if (convention != "pixel_corner") {
    r.fail(root["convention"], "convention",
           fmt::format("{} is not a camera convention; expected opencv (pixel centres at integers) or pixel_corner "
                       "(centres at i + 0.5)",
                       config::quoted(convention)));
  }
  if (const YAML::Node p = root["pose"]) {
    // Camera to world, 4x4 by rows (16 numbers or 4 rows); the camera is x right, y down, z forward.
    std::vector<double> m;
    if (p.IsSequence() && p.size() == 4) {
      for (std::size_t i = 0; i < 4; ++i)
        for (double v : r.numbers(p[i], fmt::format("pose[{}]", i), 4)) m.push_back(v);
    } else {
      m = r.numbers(p, "pose", 16);
    }
    const glm::dmat3 cam_to_world = matrix_by_rows(m, 4);
    std::string why = rotation_defect(cam_to_world, 1e-4);
    if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1) why = "last row not 0 0 0 1";
    if (!why.empty())
      r.fail(p, "pose",
             fmt::format("not a rigid camera-to-world transform ({}); expected [R t; 0 0 0 1] with R a rotation", why));
    f.rotation = glm::transpose(cam_to_world);
    f.center = {m[3], m[7], m[11]};
  }
  int n = 0;
  require_image_file(path, "depth", f.depth);
  if (!stbi_info(f.depth.c_str(), &f.width, &f.height, &n))
    throw SceneError(fmt::format("{}: depth: {}: cannot read image: {}", path, f.depth, stbi_failure_reason()));
  return f;
}

}  // namespace

ibrw::Camera read_rgbd_camera(const std::string& path) {
  const RgbdFrame f = read_rgbd_description(path);
  return ibrw::Camera(f.width, f.height, f.k, f.rotation, f.center);
}

ibrw::DepthImage read_rgbd_frame(const std::string& path) { return read_rgbd_images(read_rgbd_description(path), path); }

ibrw::DepthImage read_rgbd_images(const RgbdFrame& f, const std::string& path) {
  require_image_file(path, "depth", f.depth);
  if (!stbi_is_16_bit(f.depth.c_str()))
    throw SceneError(fmt::format("{}: depth: {}: not a 16-bit image; expected a 16-bit PNG of depth x depth_scale", path, f.depth));
  int dw = 0, dh = 0, dn = 0, cw = 0, ch = 0, cn = 0;
  const std::unique_ptr<stbi_us, void (*)(void*)> depth(stbi_load_16(f.depth.c_str(), &dw, &dh, &dn, 1), stbi_image_free);
  if (!depth) throw SceneError(fmt::format("{}: depth: {}: cannot read: {}", path, f.depth, stbi_failure_reason()));
  require_image_file(path, "color", f.color);
  const std::unique_ptr<stbi_uc, void (*)(void*)> color(stbi_load(f.color.c_str(), &cw, &ch, &cn, 3), stbi_image_free);
  if (!color) throw SceneError(fmt::format("{}: color: {}: cannot read: {}", path, f.color, stbi_failure_reason()));
  if (cw != dw || ch != dh)
    throw SceneError(fmt::format("{}: color is {}x{} but depth is {}x{}; expected the same size (registered frames)", path, cw, ch, dw, dh));
  ibrw::DepthImage img;
  img.camera = ibrw::Camera(dw, dh, f.k, f.rotation, f.center);
  img.color = ibrw::Image(dw, dh);
  img.depth.resize(static_cast<std::size_t>(dw) * dh);
  for (std::size_t p = 0; p < img.depth.size(); ++p) {
    for (int c = 0; c < 3; ++c) img.color.rgb[p][c] = srgb_decode(color.get()[3 * p + c] / 255.0f);
    const stbi_us z = depth.get()[p];
    // 0: not measured (a sensor's shadow, glass, out of range), a hole; +inf (sky) would keep its
    // colour at infinity, where it stays put as the camera moves.
    img.depth[p] = z == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(z / f.depth_scale);
  }
  round_to_half(img.color);
  check_depths_reach_hither(path, img.depth);
  return img;
}

ibrw::Image read_photo(const std::string& path) {
  if (extension(path) == ".exr") return read_color_image(path);
  require_regular_file(path);
  int w = 0, h = 0, n = 0;
  const std::unique_ptr<stbi_uc, void (*)(void*)> px(stbi_load(path.c_str(), &w, &h, &n, 3), stbi_image_free);
  if (!px) throw SceneError(fmt::format("{}: cannot read: {}; expected a PNG, JPEG or EXR image", path, stbi_failure_reason()));
  ibrw::Image img(w, h);
  for (std::size_t p = 0; p < img.rgb.size(); ++p)
    for (int c = 0; c < 3; ++c) img.rgb[p][c] = srgb_decode(px.get()[3 * p + c] / 255.0f);
  return img;
}

}  // namespace we::scenes
