// Scene files: YAML in, YAML out; every error one line naming the file, line and key.
#include "scenes/scene_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <set>
#include <sstream>

#include "model/config/quoting.hpp"
#include "model/config/units.hpp"
#include "scenes/error.hpp"
#include "scenes/sequence.hpp"
#include "scenes/yaml_reader.hpp"

namespace we::scenes {
namespace fs = std::filesystem;

std::optional<std::size_t> SceneDesc::find_image(const std::string& n) const {
  for (std::size_t i = 0; i < images.size(); ++i)
    if (images[i].name == n) return i;
  return std::nullopt;
}

const CameraPath* SceneDesc::find_path(const std::string& n) const {
  for (const auto& p : paths)
    if (p.name == n) return &p;
  return nullptr;
}

void SceneDesc::add_panorama(const std::string& n, const glm::dvec3& center, int size) {
  for (std::size_t f = 0; f < ibrw::kCubeFaces.size(); ++f) {
    const auto face = ibrw::kCubeFaces[f];
    images.push_back({fmt::format("{}.{}", n, ibrw::cube_face_name(face)), n, static_cast<int>(f), "",
                      ibrw::cube_face_camera(size, face, center), std::nullopt});
  }
}

void SceneDesc::add_image(const std::string& n, const ibrw::Camera& camera) {
  images.push_back({n, n, -1, "", camera, std::nullopt});
}

ibrw::Camera SceneDesc::output_camera(const Pose& pose) const {
  const double f = 0.5 * width / std::tan(glm::radians(fov_deg) * 0.5);
  return ibrw::Camera(width, height, ibrw::Intrinsics{f, f, 0.5 * width, 0.5 * height}, pose.rotation, pose.eye);
}

namespace {
glm::dmat3 keyframe_rotation(const Keyframe& k) {
  if (k.rotation) return *k.rotation;
  // Checked when the path was read: a keyframe's own up always gives a roll.
  return *ibrw::look_at_rotation(k.target - k.eye, k.up);
}
}  // namespace

glm::dvec3 CameraPath::eye_at(double t) const {
  if (kind == Kind::rotation) return eye;
  const double at = keyframes.front().t + std::clamp(t, 0.0, duration());
  std::size_t k = 0;
  while (k + 2 < keyframes.size() && keyframes[k + 1].t <= at) ++k;
  const Keyframe& a = keyframes[k];
  const Keyframe& b = keyframes[k + 1];
  return glm::mix(a.eye, b.eye, std::clamp((at - a.t) / (b.t - a.t), 0.0, 1.0));
}

Pose CameraPath::pose(double t) const {
  if (kind == Kind::rotation) {
    const double yaw = glm::radians(yaw_deg + rate_deg_s * std::clamp(t, 0.0, duration_s));
    const double pitch = glm::radians(pitch_deg);
    // |pitch| < 90 degrees (checked when read): the vertical is never along the view.
    const glm::dvec3 target =
        eye + glm::dvec3(std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), std::sin(pitch));
    return {eye, *ibrw::look_at_rotation(target - eye, {0, 0, 1})};
  }
  const double at = keyframes.front().t + std::clamp(t, 0.0, duration());
  std::size_t k = 0;
  while (k + 2 < keyframes.size() && keyframes[k + 1].t <= at) ++k;
  const Keyframe& a = keyframes[k];
  const Keyframe& b = keyframes[k + 1];
  const double s = std::clamp((at - a.t) / (b.t - a.t), 0.0, 1.0);
  const glm::dvec3 eye = glm::mix(a.eye, b.eye, s);
  if (a.rotation || b.rotation) {
    const glm::dquat q = glm::slerp(glm::quat_cast(keyframe_rotation(a)), glm::quat_cast(keyframe_rotation(b)), s);
    return {eye, glm::mat3_cast(q)};
  }
  const glm::dvec3 target = glm::mix(a.target, b.target, s), up = glm::mix(a.up, b.up, s);
  const auto r = ibrw::look_at_rotation(target - eye, up);
  if (!r)
    throw SceneError(fmt::format("path '{}' at {:g} s, between keyframes {} and {}: {}", name, t, k, k + 1,
                                 ibrw::look_at_defect(target - eye, up)));
  return {eye, *r};
}

std::size_t path_frames(const CameraPath& path, double rate_hz) {
  constexpr double kMost = 1e12;
  // A small tolerance so that a 2 s path at 30 Hz has 61 frames despite rounding.
  const double n = std::floor(path.duration() * rate_hz + 1e-9) + 1;
  if (!(n <= kMost))
    throw SceneError(
        fmt::format("path '{}': lasts {:g} s, {:g} frames at {:g} Hz; expected at most {:g} frames "
                    "(keyframe times are in seconds)",
                    path.name, path.duration(), n, rate_hz, kMost));
  return static_cast<std::size_t>(n);
}

std::vector<ibrw::Camera> path_cameras(const SceneDesc& scene, const CameraPath& path, double rate_hz,
                                       std::size_t max_frames) {
  std::size_t n = path_frames(path, rate_hz);
  if (max_frames > 0) n = std::min(n, max_frames);
  std::vector<ibrw::Camera> frames;
  frames.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    try {
      frames.push_back(scene.output_camera(path.pose(static_cast<double>(k) / rate_hz)));
    } catch (const SceneError& e) {
      throw SceneError(fmt::format("{}: frame {} of {}", scene.origin, k, e.what()));
    }
  }
  return frames;
}

namespace {

// Reads one scene file, each error located by the node's line and its key path.
class Reader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  void resolution(const YAML::Node& n, const std::string& key, int& w, int& h) const {
    std::string t = text(n, key);
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (t == "vga")
      w = 720, h = 486;
    else if (t == "xvga")
      w = 1280, h = 1024;
    else if (t == "hdtv")
      w = 2000, h = 1000;
    else {
      std::istringstream in(t);
      char x = 0, extra = 0;
      if (!(in >> w >> x >> h) || x != 'x' || (in >> extra) || w < 1 || h < 1 || w > 16384 || h > 16384)
        fail(n, key,
             fmt::format("{} is not a resolution; expected VGA, XVGA, HDTV or WxH", config::quoted(n.Scalar())));
    }
  }

  ibrw::Camera camera(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap())
      fail(n, key, "expected a map: size with fov, eye and target, or with intrinsics, rotation and center");
    int w = 0, h = 0;
    size2(required(n, key, "size"), join(key, "size"), w, h);
    if (n["intrinsics"] || n["rotation"] || n["center"]) {
      expect_map(n, key, {"size", "intrinsics", "rotation", "center"});
      const auto k = numbers(required(n, key, "intrinsics"), join(key, "intrinsics"), 4);
      const glm::dmat3 rot = rotation(required(n, key, "rotation"), join(key, "rotation"));
      const glm::dvec3 c = vec3(required(n, key, "center"), join(key, "center"));
      if (!(k[0] > 0) || !(k[1] > 0))
        fail(n["intrinsics"], join(key, "intrinsics"), "expected positive focal lengths [fx, fy, cx, cy]");
      return ibrw::Camera(w, h, ibrw::Intrinsics{k[0], k[1], k[2], k[3]}, rot, c);
    }
    expect_map(n, key, {"size", "fov", "eye", "target", "up"});
    const double fov = angle(required(n, key, "fov"), join(key, "fov"));
    if (fov <= 0 || fov >= 180) fail(n["fov"], join(key, "fov"), fmt::format("{} deg; expected 1 deg to 179 deg", fov));
    const glm::dvec3 eye = vec3(required(n, key, "eye"), join(key, "eye"));
    const glm::dvec3 target = vec3(required(n, key, "target"), join(key, "target"));
    const glm::dvec3 up = n["up"] ? vec3(n["up"], join(key, "up")) : glm::dvec3(0, 0, 1);
    if (glm::length(up) == 0) fail(n["up"], join(key, "up"), "is zero; expected the direction up in the image");
    if (glm::length(target - eye) == 0)
      fail(n["target"], join(key, "target"), "equals eye; expected a point to look at");
    check_up(n, key, target - eye, up);
    return ibrw::Camera::look_at(w, h, fov, eye, target, up);
  }

  // A look-at camera whose up (given, or the default +z) is along its view has no roll: refused,
  // at its `up` or, when defaulted, at the camera.
  void check_up(const YAML::Node& n, const std::string& key, const glm::dvec3& forward, const glm::dvec3& up) const {
    const std::string why = ibrw::look_at_defect(forward, up);
    if (why.empty()) return;
    if (n["up"]) fail(n["up"], join(key, "up"), why);
    fail(n, key, "the default " + why);
  }

  glm::dmat3 rotation(const YAML::Node& n, const std::string& key) const {
    const glm::dmat3 rot = matrix_by_rows(numbers(n, key, 9), 3);
    if (const auto why = rotation_defect(rot, 1e-6); !why.empty())
      fail(n, key,
           fmt::format("not a rotation ({}); expected 9 numbers, the rows of an orthonormal matrix of determinant 1",
                       why));
    return rot;
  }

  void image(SceneDesc& s, const YAML::Node& n, const std::string& key) const {
    expect_map(n, key, {"name", "file", "camera", "panorama", "group", "face"});
    const std::string name = text(required(n, key, "name"), join(key, "name"));
    const int kinds = (n["camera"] || n["file"] ? 1 : 0) + (n["panorama"] ? 1 : 0);
    if (kinds != 1) fail(n, key, "expected a file, a camera, or a panorama (one of them)");
    if (const auto pano = n["panorama"]) {
      const std::string pk = join(key, "panorama");
      expect_map(pano, pk, {"center", "size", "file"});
      if (pano["file"]) {
        const std::string pattern = path(pano["file"], join(pk, "file"));
        if (pattern.find("{face}") == std::string::npos)
          fail(pano["file"], join(pk, "file"), "expected a file pattern with {face} (px, nx, py, ny, pz, nz)");
        for (std::size_t f = 0; f < ibrw::kCubeFaces.size(); ++f) {
          std::string file = pattern;
          file.replace(file.find("{face}"), 6, ibrw::cube_face_name(ibrw::kCubeFaces[f]));
          s.images.push_back({fmt::format("{}.{}", name, ibrw::cube_face_name(ibrw::kCubeFaces[f])), name,
                              static_cast<int>(f), file, std::nullopt, std::nullopt});
        }
        if (pano["center"] && pano["size"]) {
          const glm::dvec3 c = vec3(pano["center"], join(pk, "center"));
          const int size = size_value(pano["size"], join(pk, "size"));
          for (std::size_t f = 0; f < 6; ++f)
            s.images[s.images.size() - 6 + f].camera = ibrw::cube_face_camera(size, ibrw::kCubeFaces[f], c);
        }
      } else {
        s.add_panorama(name, vec3(required(pano, pk, "center"), join(pk, "center")),
                       size_value(required(pano, pk, "size"), join(pk, "size")));
      }
      return;
    }
    ImageSpec spec{name, name, -1, "", std::nullopt, std::nullopt};
    // A panorama's face written as an image of its own (as `scene generate` does) keeps its panorama.
    if (n["group"]) spec.group = text(n["group"], join(key, "group"));
    if (n["face"]) {
      const std::string f = text(n["face"], join(key, "face"));
      for (std::size_t k = 0; k < ibrw::kCubeFaces.size(); ++k)
        if (ibrw::cube_face_name(ibrw::kCubeFaces[k]) == f) spec.face = static_cast<int>(k);
      if (spec.face < 0)
        fail(n["face"], join(key, "face"),
             fmt::format("{} is not a cube face; expected px, nx, py, ny, pz or nz", config::quoted(f)));
    }
    if (n["file"]) spec.file = path(n["file"], join(key, "file"));
    if (n["camera"]) spec.camera = camera(n["camera"], join(key, "camera"));
    s.images.push_back(spec);
  }

  void cell(SceneDesc& s, const YAML::Node& n, const std::string& key) const {
    expect_map(n, key, {"name", "min", "max", "images"});
    Cell c;
    c.name = n["name"] ? text(n["name"], join(key, "name")) : fmt::format("cell{}", s.cells.size());
    c.lo = vec3(required(n, key, "min"), join(key, "min"));
    c.hi = vec3(required(n, key, "max"), join(key, "max"));
    if (c.lo.x > c.hi.x || c.lo.y > c.hi.y || c.lo.z > c.hi.z)
      fail(n["max"], join(key, "max"), "below min; expected max >= min on every axis");
    const YAML::Node imgs = required(n, key, "images");
    if (!imgs.IsSequence() || imgs.size() == 0)
      fail(imgs, join(key, "images"), "expected a list of image or panorama names");
    for (std::size_t i = 0; i < imgs.size(); ++i) {
      const std::string ik = fmt::format("{}[{}]", join(key, "images"), i);
      const std::string name = text(imgs[i], ik);
      bool found = false;
      for (std::size_t j = 0; j < s.images.size(); ++j)
        if (s.images[j].name == name || s.images[j].group == name) c.images.push_back(j), found = true;
      if (!found) fail(imgs[i], ik, fmt::format("no image or panorama named {}", config::quoted(name)));
    }
    s.cells.push_back(std::move(c));
  }

  void camera_path(SceneDesc& s, const YAML::Node& n, const std::string& key) const {
    expect_map(n, key, {"name", "keyframes", "rotation"});
    CameraPath p;
    p.name = text(required(n, key, "name"), join(key, "name"));
    if (s.find_path(p.name))
      fail(n["name"], join(key, "name"),
           fmt::format("a second path named {}; expected unique names", config::quoted(p.name)));
    if (static_cast<bool>(n["keyframes"]) == static_cast<bool>(n["rotation"]))
      fail(n, key, "expected keyframes or rotation (one of them)");
    if (const auto kf = n["keyframes"]) {
      const std::string kk = join(key, "keyframes");
      if (!kf.IsSequence() || kf.size() < 2) fail(kf, kk, "expected a list of at least two keyframes");
      for (std::size_t i = 0; i < kf.size(); ++i) {
        const std::string ek = fmt::format("{}[{}]", kk, i);
        expect_map(kf[i], ek, {"t", "eye", "target", "up", "rotation", "photo"});
        Keyframe k;
        k.t = seconds(required(kf[i], ek, "t"), join(ek, "t"));
        k.eye = vec3(required(kf[i], ek, "eye"), join(ek, "eye"));
        if (kf[i]["rotation"]) {
          if (kf[i]["target"] || kf[i]["up"]) fail(kf[i], ek, "expected a target (and up) or a rotation, not both");
          k.rotation = rotation(kf[i]["rotation"], join(ek, "rotation"));
        } else {
          k.target = vec3(required(kf[i], ek, "target"), join(ek, "target"));
          if (kf[i]["up"]) k.up = vec3(kf[i]["up"], join(ek, "up"));
          if (glm::length(k.target - k.eye) == 0)
            fail(kf[i]["target"], join(ek, "target"), "equals eye; expected a point to look at");
          check_up(kf[i], ek, k.target - k.eye, k.up);
        }
        if (kf[i]["photo"]) k.photo = path(kf[i]["photo"], join(ek, "photo"));
        if (!p.keyframes.empty() && !(k.t > p.keyframes.back().t))
          fail(kf[i]["t"], join(ek, "t"),
               fmt::format("{} s is not after the previous keyframe's {} s; expected increasing times", k.t,
                           p.keyframes.back().t));
        p.keyframes.push_back(k);
      }
    } else {
      const auto r = n["rotation"];
      const std::string rk = join(key, "rotation");
      expect_map(r, rk, {"eye", "rate", "duration", "yaw", "pitch"});
      p.kind = CameraPath::Kind::rotation;
      p.eye = vec3(required(r, rk, "eye"), join(rk, "eye"));
      if (r["rate"]) {
        std::string t = text(r["rate"], join(rk, "rate"));
        const auto slash = t.rfind("/s");
        if (slash == std::string::npos || slash + 2 != t.size())
          fail(r["rate"], join(rk, "rate"), "expected an angular rate such as 90 deg/s");
        std::string why;
        const auto v = config::parse_quantity(t.substr(0, slash), config::Dimension::angle, why);
        if (!v) fail(r["rate"], join(rk, "rate"), fmt::format("{}; expected an angular rate such as 90 deg/s", why));
        p.rate_deg_s = *v;
      }
      if (r["duration"]) p.duration_s = seconds(r["duration"], join(rk, "duration"));
      if (!(p.duration_s > 0)) fail(r["duration"], join(rk, "duration"), "expected a positive time");
      if (r["yaw"]) p.yaw_deg = angle(r["yaw"], join(rk, "yaw"));
      if (r["pitch"]) p.pitch_deg = angle(r["pitch"], join(rk, "pitch"));
      if (std::abs(p.pitch_deg) >= 90)
        fail(r["pitch"], join(rk, "pitch"), "expected a pitch between -90 deg and 90 deg");
    }
    s.paths.push_back(std::move(p));
  }

  // `sequence: {tum: FOLDER, every: K, intrinsics: [fx, fy, cx, cy], depth_factor: F}`: a TUM RGB-D
  // sequence (sequence.hpp), its intrinsics OpenCV's.
  SceneDesc sequence(const YAML::Node& root, const YAML::Node& q) const {
    expect_map(root, "", {"name", "sequence"});
    expect_map(q, "sequence", {"tum", "every", "intrinsics", "depth_factor"});
    SequenceOptions o;
    const std::string folder = path(required(q, "sequence", "tum"), "sequence.tum");
    if (q["every"]) {
      const double k = positive(q["every"], "sequence.every");
      if (k != std::floor(k)) fail(q["every"], "sequence.every", "expected a whole number of frames, 1 or more");
      o.every = static_cast<int>(k);
    }
    if (q["intrinsics"]) {
      const auto k = numbers(q["intrinsics"], "sequence.intrinsics", 4);
      if (!(k[0] > 0) || !(k[1] > 0))
        fail(q["intrinsics"], "sequence.intrinsics", "expected positive focal lengths [fx, fy, cx, cy]");
      o.k = {k[0], k[1], k[2], k[3]};
    }
    if (q["depth_factor"]) o.depth_factor = positive(q["depth_factor"], "sequence.depth_factor");
    if (!is_tum_sequence(folder))
      fail(q["tum"], "sequence.tum",
           fmt::format("{} holds no rgb.txt, depth.txt and groundtruth.txt; expected a TUM "
                       "RGB-D sequence's folder",
                       config::quoted(folder)));
    SceneDesc s = read_tum_sequence(folder, o);
    if (root["name"]) s.name = text(root["name"], "name");
    return s;
  }

  SceneDesc scene(const YAML::Node& root) const {
    // A subscript of a node that is not a map throws yaml-cpp's own error: expect_map says what it is.
    if (root.IsMap())
      if (const auto q = root["sequence"]) return sequence(root, q);
    expect_map(root, "", {"name", "generator", "geometry", "output", "images", "cells", "paths", "sequence"});
    SceneDesc s;
    s.origin = origin_;
    s.name = root["name"] ? text(root["name"], "name") : fs::path(origin_).stem().string();
    if (const auto g = root["generator"]) {
      if (!g.IsMap()) fail(g, "generator", "expected a map: name, scale and the generator's options");
      GeneratorSpec spec;
      for (const auto& kv : g) {
        const auto k = key_name(kv.first, "generator");
        if (k == "name")
          spec.name = text(kv.second, "generator.name");
        else if (k == "scale")
          spec.scale = positive(kv.second, "generator.scale");
        else
          spec.options[k] = number(kv.second, "generator." + k);
      }
      if (spec.name.empty()) fail(g, "generator.name", "missing");
      s.generator = spec;
    }
    if (const auto g = root["geometry"]) {
      // `geometry: mesh.glb` or `geometry: {file: mesh.glb, y_up: 1, images: 12, ...}`: a mesh file.
      if (s.generator) fail(g, "geometry", "given with a generator; expected one source of geometry");
      GeometrySpec spec;
      if (g.IsMap()) {
        for (const auto& kv : g) {
          const auto k = key_name(kv.first, "geometry");
          if (k == "file")
            spec.file = path(kv.second, "geometry.file");
          else
            spec.options[k] = number(kv.second, "geometry." + k);
        }
        if (spec.file.empty()) fail(g, "geometry.file", "missing; expected a mesh file (.obj, .ply, .gltf or .glb)");
      } else {
        spec.file = path(g, "geometry");
      }
      s.geometry = spec;
    }
    if (const auto o = root["output"]) {
      expect_map(o, "output", {"resolution", "fov"});
      if (o["resolution"]) resolution(o["resolution"], "output.resolution", s.width, s.height);
      if (o["fov"]) {
        s.fov_deg = angle(o["fov"], "output.fov");
        if (s.fov_deg < 1 || s.fov_deg > 179)
          fail(o["fov"], "output.fov", fmt::format("{} deg; expected 1 deg to 179 deg", s.fov_deg));
      }
    }
    const auto list = [&](const char* name, auto&& each) {
      const auto n = root[name];
      if (!n) return;
      if (!n.IsSequence()) fail(n, name, "expected a list");
      for (std::size_t i = 0; i < n.size(); ++i) each(n[i], fmt::format("{}[{}]", name, i));
    };
    std::set<std::string> names;
    list("images", [&](const YAML::Node& n, const std::string& key) {
      const std::size_t before = s.images.size();
      image(s, n, key);
      for (std::size_t i = before; i < s.images.size(); ++i)
        if (!names.insert(s.images[i].name).second)
          fail(n["name"], join(key, "name"),
               fmt::format("a second image named {}; expected unique names", config::quoted(s.images[i].name)));
    });
    list("cells", [&](const YAML::Node& n, const std::string& key) { cell(s, n, key); });
    list("paths", [&](const YAML::Node& n, const std::string& key) { camera_path(s, n, key); });
    if (s.images.empty() && !s.generator && !s.geometry)
      fail(root, "images", "missing; expected reference images (or a generator or geometry)");
    return s;
  }
};

// Numbers with every digit needed to read back the same double.
std::string exact(double v) { return fmt::format("{:.17g}", v); }

void emit_vec(YAML::Emitter& out, const glm::dvec3& v) {
  out << YAML::Flow << YAML::BeginSeq << exact(v.x) << exact(v.y) << exact(v.z) << YAML::EndSeq;
}

std::string relative_to(const std::string& file, const std::string& base) {
  if (base.empty()) return file;
  const auto rel = fs::path(file).lexically_relative(base);
  return rel.empty() || *rel.begin() == ".." ? file : rel.string();
}

// A rotation as the key `rotation`: its 9 numbers by rows.
void emit_rotation(YAML::Emitter& out, const glm::dmat3& r) {
  out << YAML::Key << "rotation" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) out << exact(r[col][row]);
  out << YAML::EndSeq;
}

void emit_camera(YAML::Emitter& out, const ibrw::Camera& c) {
  const auto& k = c.intrinsics();
  out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.width() << c.height() << YAML::EndSeq;
  out << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq << exact(k.fx) << exact(k.fy)
      << exact(k.cx) << exact(k.cy) << YAML::EndSeq;
  emit_rotation(out, c.rotation());
  out << YAML::Key << "center" << YAML::Value;
  emit_vec(out, c.center());
  out << YAML::EndMap;
}

}  // namespace

SceneDesc parse_scene_yaml(const std::string& text, const std::string& origin, const std::string& base_dir) {
  return Reader(origin, base_dir).scene(load_yaml(text, origin));
}

SceneDesc load_scene_file(const std::string& path) {
  return Reader(path, fs::path(path).parent_path().string()).scene(load_yaml_file(path, "scene file"));
}

namespace {

void emit_source(YAML::Emitter& out, const SceneDesc& s, const std::string& base_dir) {
  if (s.generator) {
    out << YAML::Key << "generator" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << s.generator->name << YAML::Key << "scale" << YAML::Value
        << exact(s.generator->scale);
    for (const auto& [k, v] : s.generator->options) out << YAML::Key << k << YAML::Value << exact(v);
    out << YAML::EndMap;
  }
  if (s.geometry) {
    out << YAML::Key << "geometry" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "file" << YAML::Value << relative_to(s.geometry->file, base_dir);
    for (const auto& [k, v] : s.geometry->options) out << YAML::Key << k << YAML::Value << exact(v);
    out << YAML::EndMap;
  }
}

// Every image as its own camera (panorama faces too), so that any camera reads back exactly.
void emit_images(YAML::Emitter& out, const SceneDesc& s, const std::string& base_dir) {
  out << YAML::Key << "images" << YAML::Value << YAML::BeginSeq;
  for (const auto& im : s.images) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << im.name;
    if (im.group != im.name) out << YAML::Key << "group" << YAML::Value << im.group;
    if (im.face >= 0)
      out << YAML::Key << "face" << YAML::Value << std::string(ibrw::cube_face_name(ibrw::kCubeFaces[im.face]));
    if (!im.file.empty()) out << YAML::Key << "file" << YAML::Value << relative_to(im.file, base_dir);
    if (im.camera) emit_camera(out, *im.camera);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void emit_cells(YAML::Emitter& out, const SceneDesc& s) {
  if (s.cells.empty()) return;
  out << YAML::Key << "cells" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : s.cells) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << c.name << YAML::Key << "min" << YAML::Value;
    emit_vec(out, c.lo);
    out << YAML::Key << "max" << YAML::Value;
    emit_vec(out, c.hi);
    out << YAML::Key << "images" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (auto i : c.images) out << s.images[i].name;
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void emit_rotation_path(YAML::Emitter& out, const CameraPath& p) {
  out << YAML::Key << "rotation" << YAML::Value << YAML::BeginMap << YAML::Key << "eye" << YAML::Value;
  emit_vec(out, p.eye);
  out << YAML::Key << "rate" << YAML::Value << fmt::format("{} deg/s", exact(p.rate_deg_s)) << YAML::Key << "duration"
      << YAML::Value << fmt::format("{} s", exact(p.duration_s)) << YAML::Key << "yaw" << YAML::Value
      << fmt::format("{} deg", exact(p.yaw_deg)) << YAML::Key << "pitch" << YAML::Value
      << fmt::format("{} deg", exact(p.pitch_deg)) << YAML::EndMap;
}

void emit_keyframe(YAML::Emitter& out, const Keyframe& k, const std::string& base_dir) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "t" << YAML::Value << fmt::format("{} s", exact(k.t)) << YAML::Key
      << "eye" << YAML::Value;
  emit_vec(out, k.eye);
  if (k.rotation) {
    emit_rotation(out, *k.rotation);
  } else {
    out << YAML::Key << "target" << YAML::Value;
    emit_vec(out, k.target);
    if (k.up != glm::dvec3(0, 0, 1)) {
      out << YAML::Key << "up" << YAML::Value;
      emit_vec(out, k.up);
    }
  }
  if (!k.photo.empty()) out << YAML::Key << "photo" << YAML::Value << relative_to(k.photo, base_dir);
  out << YAML::EndMap;
}

void emit_paths(YAML::Emitter& out, const SceneDesc& s, const std::string& base_dir) {
  if (s.paths.empty()) return;
  out << YAML::Key << "paths" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.paths) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.name;
    if (p.kind == CameraPath::Kind::rotation) {
      emit_rotation_path(out, p);
    } else {
      out << YAML::Key << "keyframes" << YAML::Value << YAML::BeginSeq;
      for (const auto& k : p.keyframes) emit_keyframe(out, k, base_dir);
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

}  // namespace

std::string to_yaml(const SceneDesc& s, const std::string& base_dir) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name;
  emit_source(out, s, base_dir);
  out << YAML::Key << "output" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "resolution"
      << YAML::Value << fmt::format("{}x{}", s.width, s.height) << YAML::Key << "fov" << YAML::Value
      << fmt::format("{} deg", exact(s.fov_deg)) << YAML::EndMap;
  emit_images(out, s, base_dir);
  emit_cells(out, s);
  emit_paths(out, s, base_dir);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace we::scenes
