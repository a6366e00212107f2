// What a scene is, as data: its reference images (single cameras or cube panoramas), the
// viewing-volume cells with the images used inside each, camera paths, the output's resolution and
// field of view; read from and written to scene files (YAML). Format: scenes/README.md.
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/ibrw/camera.hpp"

namespace we::scenes {

// An RGB-D frame's images and camera, in our convention (intrinsics converted already).
struct RgbdFrame {
  std::string color, depth;  // 8-bit colour (sRGB), 16-bit depth x depth_scale (0: not measured)
  double depth_scale = 1000;
  // Or a stereo pair's disparity instead of depth: an 8- or 16-bit image of disparity x
  // disparity_scale in pixels (0: unknown), depth = fx baseline / (disparity + disparity_offset).
  std::string disparity;
  double baseline = 0, disparity_scale = 1, disparity_offset = 0;
  ibrw::Intrinsics k;
  glm::dmat3 rotation{1.0};  // world to camera
  glm::dvec3 center{0.0};
  int width = 0, height = 0;
};

struct ImageSpec {
  std::string name;   // unique; a panorama's faces are "<panorama>.px", ".nx", ... (cube_face_name)
  std::string group;  // the panorama's name for its faces; the image's own name otherwise
  int face = -1;      // index into ibrw::kCubeFaces for a panorama face, -1 otherwise
  std::string file;   // an EXR depth image (resolved path), or empty: ray cast from the scene's geometry
  std::optional<ibrw::Camera> camera;  // always known for ray-cast images; for files, from the header
  std::optional<RgbdFrame> rgbd;       // a sequence's frame, described in memory (`file` its colour image)
};

// A box of the viewing volume and the reference images a camera inside it renders from.
struct Cell {
  std::string name;
  glm::dvec3 lo{0.0}, hi{0.0};
  std::vector<std::size_t> images;  // indices into SceneDesc::images
  bool contains(const glm::dvec3& p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
};

// A keyframe's camera: at `eye`, looking at `target` with `up` up in its image, or turned by a
// whole `rotation` (world to camera: its rows are the camera's x right, y down, z forward).
struct Keyframe {
  double t = 0;  // seconds
  glm::dvec3 eye{0.0}, target{0.0, 1.0, 0.0}, up{0.0, 0.0, 1.0};
  std::optional<glm::dmat3> rotation;  // when given, target and up are unused
  std::string photo;  // a photograph of this view (resolved path), the truth of the frame at t; or empty

  static Keyframe look(double t, const glm::dvec3& eye, const glm::dvec3& target) {
    Keyframe k;
    k.t = t, k.eye = eye, k.target = target;
    return k;
  }
};

// Where a path's camera is and how it is turned (rows of `rotation`: the camera's axes).
struct Pose {
  glm::dvec3 eye{0.0};
  glm::dmat3 rotation{1.0};
};

// `keyframes`: between two look-at keyframes eye, target and up interpolated linearly (the paper's
// `typ`); where either keyframe gives a rotation, the eye linearly and the rotation by slerp (a
// look-at keyframe's turned into one); `rotation`: a camera turning about the vertical at `eye` at
// a constant rate (the paper's `rot`).
struct CameraPath {
  enum class Kind { keyframes, rotation };
  std::string name;
  Kind kind = Kind::keyframes;
  std::vector<Keyframe> keyframes;
  glm::dvec3 eye{0.0};
  double rate_deg_s = 90, duration_s = 4, yaw_deg = 0, pitch_deg = 0;

  double duration() const { return kind == Kind::rotation ? duration_s : keyframes.back().t - keyframes.front().t; }
  // The camera at time t seconds from the start (clamped to the path). Throws SceneError naming the
  // path and the time where the interpolated up is parallel to the view (no roll follows from it).
  Pose pose(double t) const;
  // Only the eye, which is always defined.
  glm::dvec3 eye_at(double t) const;
};

// A built-in generator and its parameters; the scene's geometry comes from it.
struct GeneratorSpec {
  std::string name;
  double scale = 1;                       // reference-image resolution factor (1: the output's rate)
  std::map<std::string, double> options;  // generator-specific (scenes/README.md)
};

// A mesh file the scene's geometry comes from (import.hpp's read_mesh), and its options (the
// mesh's layout, y_up).
struct GeometrySpec {
  std::string file;                       // resolved path
  std::map<std::string, double> options;  // scenes/README.md
};

struct SceneDesc {
  std::string name;
  std::string origin;  // the scene file, or "generator NAME"
  std::optional<GeneratorSpec> generator;
  std::optional<GeometrySpec> geometry;
  int width = 720, height = 486;  // output resolution
  double fov_deg = 70;            // output horizontal field of view
  std::vector<ImageSpec> images;
  std::vector<Cell> cells;
  std::vector<CameraPath> paths;

  std::optional<std::size_t> find_image(const std::string& name) const;
  const CameraPath* find_path(const std::string& name) const;
  // Appends the six faces of a cube panorama (ray cast: `size` x `size` at `center`).
  void add_panorama(const std::string& name, const glm::dvec3& center, int size);
  void add_image(const std::string& name, const ibrw::Camera& camera);
  // The output camera (the scene's size and field of view) at a pose.
  ibrw::Camera output_camera(const Pose& pose) const;
};

// Reads a scene file. Throws SceneError "file:line: key: what is wrong; expected ...".
SceneDesc load_scene_file(const std::string& path);
// The same from text; `origin` names it in errors, relative image files resolve against `base_dir`.
SceneDesc parse_scene_yaml(const std::string& text, const std::string& origin, const std::string& base_dir);

// The scene as a scene file; image files are written relative to `base_dir` where under it.
// load_scene_file reads it back to the same cameras, bit for bit (17 significant digits).
std::string to_yaml(const SceneDesc& scene, const std::string& base_dir);

// Frames of a path at `rate_hz` (the first at t = 0, the last at or before its end).
// Frames of the path at `rate_hz` (both ends included). Throws SceneError for a path too long to
// count (past 10^12 frames: keyframe times of 1e300 s), so no caller sizes anything by it.
std::size_t path_frames(const CameraPath& path, double rate_hz);
// The first `max_frames` of the path's cameras (0: all): only the frames asked for are made.
std::vector<ibrw::Camera> path_cameras(const SceneDesc& scene, const CameraPath& path, double rate_hz = 30,
                                       std::size_t max_frames = 0);

}  // namespace we::scenes
