// TUM RGB-D sequences: association of colour, depth and pose by timestamp, and the scene they make.
#include "scenes/sequence.hpp"

#include <fmt/format.h>
#include <stb/stb_image.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <optional>
#include <sstream>

#include "model/config/quoting.hpp"
#include "scenes/error.hpp"

namespace we::scenes {
namespace fs = std::filesystem;
namespace {

struct Stamped {
  double t = 0;
  std::vector<std::string> fields;  // after the timestamp
};

// The lines of a TUM list: each a timestamp and `count` fields; '#' lines and blank lines skipped.
std::vector<Stamped> read_list(const fs::path& file, std::size_t count, const char* expected) {
  std::ifstream in(file);
  if (!in) throw SceneError(fmt::format("{}: cannot open; expected a TUM RGB-D list ({})", file.string(), expected));
  std::vector<Stamped> rows;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    Stamped r;
    std::string field;
    const bool stamped = static_cast<bool>(s >> r.t) && std::isfinite(r.t);
    while (s >> field) r.fields.push_back(field);
    if (!stamped || r.fields.size() != count)
      throw SceneError(fmt::format("{}:{}: {}; expected {}", file.string(), n, config::quoted(line), expected));
    if (!rows.empty() && !(r.t > rows.back().t))
      throw SceneError(
          fmt::format("{}:{}: timestamp {} is not after the previous line's {}; expected increasing "
                      "timestamps",
                      file.string(), n, s.str().substr(0, s.str().find_first_of(" \t")), rows.back().t));
    rows.push_back(std::move(r));
  }
  return rows;
}

// The row nearest t, or none past `max_difference` seconds.
const Stamped* nearest(const std::vector<Stamped>& rows, double t, double max_difference) {
  const auto it = std::lower_bound(rows.begin(), rows.end(), t, [](const Stamped& r, double v) { return r.t < v; });
  const Stamped* best = nullptr;
  if (it != rows.end()) best = &*it;
  if (it != rows.begin() && (!best || t - std::prev(it)->t < best->t - t)) best = &*std::prev(it);
  return best && std::abs(best->t - t) <= max_difference ? best : nullptr;
}

struct Pose6 {
  glm::dvec3 position;
  glm::dquat rotation;  // camera to world
};

}  // namespace

bool is_tum_sequence(const std::string& folder) {
  std::error_code ec;
  const fs::path f(folder);
  return fs::is_directory(f, ec) && fs::exists(f / "rgb.txt", ec) && fs::exists(f / "depth.txt", ec) &&
         fs::exists(f / "groundtruth.txt", ec);
}

namespace {

// The ground truth's poses parsed once, each checked: a quaternion of (nearly) unit length.
std::vector<Pose6> read_poses(const fs::path& file, const std::vector<Stamped>& truth) {
  std::vector<Pose6> poses;
  std::ifstream in(file);
  std::size_t i = 0;
  std::string line;
  for (int n = 1; std::getline(in, line) && i < truth.size(); ++n) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    double v[7];
    for (int k = 0; k < 7; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(truth[i].fields[static_cast<std::size_t>(k)].c_str(), &end);
      if (*end != '\0' || !std::isfinite(v[k]))
        throw SceneError(fmt::format("{}:{}: {} is not a number; expected 'timestamp tx ty tz qx qy qz qw'",
                                     file.string(), n, config::quoted(truth[i].fields[static_cast<std::size_t>(k)])));
    }
    const glm::dquat q(v[6], v[3], v[4], v[5]);  // glm: (w, x, y, z)
    if (std::abs(glm::length(q) - 1) > 1e-3)
      throw SceneError(fmt::format("{}:{}: quaternion of length {:.4g}; expected a unit quaternion qx qy qz qw",
                                   file.string(), n, glm::length(q)));
    poses.push_back({{v[0], v[1], v[2]}, glm::normalize(q)});
    ++i;
  }
  return poses;
}

// The pose at time t, between the two ground-truth rows about it; none when t is outside the
// ground truth or its rows about t are too far apart.
std::optional<Pose6> pose_at(const std::vector<Stamped>& truth, const std::vector<Pose6>& poses, double t,
                             double max_difference) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const Stamped& r, double v) { return r.t < v; });
  if (it == truth.end() || (it == truth.begin() && it->t != t)) return std::nullopt;
  const std::size_t b = static_cast<std::size_t>(it - truth.begin()), a = b == 0 ? 0 : b - 1;
  if (truth[b].t - truth[a].t > 2 * max_difference + 1e-9 && truth[b].t != t) return std::nullopt;
  const double s = b == a ? 0 : (t - truth[a].t) / (truth[b].t - truth[a].t);
  return Pose6{glm::mix(poses[a].position, poses[b].position, s), glm::slerp(poses[a].rotation, poses[b].rotation, s)};
}

// The frame size from the first colour image's header (the rest must match: checked when read).
void read_frame_size(const std::string& origin, const std::string& color, int& width, int& height) {
  int n = 0;
  if (!fs::is_regular_file(color) || !stbi_info(color.c_str(), &width, &height, &n))
    throw SceneError(fmt::format("{}: {}: cannot read the colour image's size; expected a PNG or JPEG", origin, color));
}

// A path needs two keyframes: a single frame is held still for its 1/30 s.
void add_paths(SceneDesc& d, CameraPath& held, CameraPath& all) {
  for (CameraPath* p : {&held, &all}) {
    if (p->keyframes.empty()) continue;
    if (p->keyframes.size() == 1) {
      Keyframe again = p->keyframes.back();
      again.t += 1 / 30.0;
      again.photo.clear();
      p->keyframes.push_back(again);
    }
    d.paths.push_back(*p);
  }
}

}  // namespace

SceneDesc read_tum_sequence(const std::string& folder, const SequenceOptions& o) {
  const fs::path dir(folder);
  const auto rgb = read_list(dir / "rgb.txt", 1, "'timestamp file' a line");
  const auto depth = read_list(dir / "depth.txt", 1, "'timestamp file' a line");
  const auto truth = read_list(dir / "groundtruth.txt", 7, "'timestamp tx ty tz qx qy qz qw' a line");
  const std::vector<Pose6> poses = read_poses(dir / "groundtruth.txt", truth);
  SceneDesc d;
  d.name = dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  d.origin = (dir / "rgb.txt").string();
  CameraPath held;
  held.name = "typ";
  CameraPath all = held;
  all.name = "all";
  int frames = 0;
  int width = 0, height = 0;
  for (const auto& c : rgb) {
    const Stamped* dp = nearest(depth, c.t, o.max_difference_s);
    if (!dp) continue;
    const std::optional<Pose6> pose = pose_at(truth, poses, c.t, o.max_difference_s);
    if (!pose) continue;
    RgbdFrame f;
    f.color = (dir / c.fields[0]).string();
    f.depth = (dir / dp->fields[0]).string();
    f.depth_scale = o.depth_factor;
    f.k = {o.k.fx, o.k.fy, o.k.cx + 0.5, o.k.cy + 0.5};  // OpenCV's pixel centres at integers, ours at i + 0.5
    f.rotation = glm::transpose(glm::mat3_cast(pose->rotation));
    f.center = pose->position;
    if (width == 0) read_frame_size(d.origin, f.color, width, height);
    f.width = width, f.height = height;
    Keyframe kf;
    kf.t = frames / 30.0;
    kf.eye = pose->position;
    kf.rotation = f.rotation;
    kf.photo = f.color;
    all.keyframes.push_back(kf);
    if (frames % o.every == 0) {
      ImageSpec spec{fmt::format("f{}", frames),
                     fmt::format("f{}", frames),
                     -1,
                     f.color,
                     ibrw::Camera(f.width, f.height, f.k, f.rotation, f.center),
                     f};
      d.images.push_back(spec);
    } else {
      kf.t = static_cast<double>(held.keyframes.size()) / 30.0;
      held.keyframes.push_back(kf);
    }
    ++frames;
  }
  if (d.images.empty())
    throw SceneError(
        fmt::format("{}: no colour frame has a depth frame and a pose within {:g} s; expected an "
                    "associated sequence",
                    d.origin, o.max_difference_s));
  d.width = width, d.height = height;
  d.fov_deg = glm::degrees(2 * std::atan(0.5 * width / o.k.fx));
  add_paths(d, held, all);
  return d;
}

}  // namespace we::scenes
