// Reading YAML documents (scene files, RGB-D frame descriptions) with every error one line
// naming the file, line and key path: "file:line: key: what is wrong; expected ...".
#pragma once

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/glm.hpp>
#include <initializer_list>
#include <string>
#include <vector>

#include "model/config/quoting.hpp"
#include "model/config/units.hpp"
#include "scenes/error.hpp"

namespace we::scenes {

// Typed access to the nodes of one document; relative paths resolve against `base_dir`.
class YamlReader {
 public:
  YamlReader(std::string origin, std::string base_dir) : origin_(std::move(origin)), base_(std::move(base_dir)) {}

  const std::string& origin() const { return origin_; }

  // "origin:line: key: what", without the line where the node has none (an empty document) and
  // without the key at the top level.
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    const int line = n.Mark().line;
    throw SceneError(fmt::format("{}{}: {}{}", config::shown(origin_, config::kShownPath),
                                 line >= 0 ? fmt::format(":{}", line + 1) : std::string(),
                                 key.empty() ? std::string() : config::shown(key) + ": ", what));
  }

  void expect_map(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!n.IsMap())
      fail(n, key, key.empty() && n.IsNull() ? "expected a map, not an empty document" : "expected a map");
    for (const auto& kv : n) {
      const auto name = key_name(kv.first, key);
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; })) {
        std::string list;
        for (const char* a : allowed) list += fmt::format("{}{}", list.empty() ? "" : ", ", a);
        fail(kv.first, join(key, name), fmt::format("unknown key; expected one of {}", list));
      }
    }
  }

  // A map's key as text; a map or list as a key is an error, not a conversion failure.
  std::string key_name(const YAML::Node& k, const std::string& key) const {
    if (!k.IsScalar()) fail(k, key, "expected a key name, not a map or list");
    return k.Scalar();
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  const YAML::Node required(const YAML::Node& map, const std::string& key, const char* name) const {
    if (!map.IsMap())
      fail(map, key, fmt::format("expected a map with {}", name));  // yaml-cpp throws on a scalar's [name]
    const YAML::Node n = map[name];
    if (!n) fail(map, join(key, name), "missing");
    return n;
  }

  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a text value");
    return n.Scalar();
  }

  double quantity(const YAML::Node& n, const std::string& key, config::Dimension d, const char* expected) const {
    if (!n.IsScalar()) fail(n, key, fmt::format("expected {}", expected));
    std::string why;
    const auto v = config::parse_quantity(n.Scalar(), d, why);
    if (!v || !std::isfinite(*v))
      fail(n, key, fmt::format("{}; expected {}", why.empty() ? "not a number" : why, expected));
    return *v;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    return quantity(n, key, config::Dimension::none, "a number");
  }

  double positive(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v > 0)) fail(n, key, fmt::format("{} is not positive; expected a number > 0", v));
    return v;
  }

  double angle(const YAML::Node& n, const std::string& key) const {
    return quantity(n, key, config::Dimension::angle, "an angle such as 70 deg");
  }

  double seconds(const YAML::Node& n, const std::string& key) const {
    return quantity(n, key, config::Dimension::time, "a time such as 4 s");
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t count) const {
    if (!n.IsSequence() || n.size() != count) fail(n, key, fmt::format("expected a list of {} numbers", count));
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) v.push_back(number(n[i], fmt::format("{}[{}]", key, i)));
    return v;
  }

  glm::dvec3 vec3(const YAML::Node& n, const std::string& key) const {
    const auto v = numbers(n, key, 3);
    return {v[0], v[1], v[2]};
  }

  int size_value(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (v != std::floor(v) || v < 1 || v > 65536)
      fail(n, key, fmt::format("{} is not a size; expected a whole number 1 to 65536", v));
    return static_cast<int>(v);
  }

  // [w, h] or one number for a square.
  void size2(const YAML::Node& n, const std::string& key, int& w, int& h) const {
    if (n.IsSequence()) {
      if (n.size() != 2) fail(n, key, "expected [width, height] or one size");
      w = size_value(n[0], key + "[0]");
      h = size_value(n[1], key + "[1]");
    } else {
      w = h = size_value(n, key);
    }
  }

  // A NUL would open another file than the one named, and none is longer than PATH_MAX.
  std::string path(const YAML::Node& n, const std::string& key) const {
    const std::filesystem::path p = text(n, key);
    const std::string& s = p.native();
    if (s.find('\0') != std::string::npos)
      fail(n, key, fmt::format("{} holds a NUL byte; expected a file name", config::quoted(s)));
    if (s.size() > config::kShownPath)
      fail(n, key,
           fmt::format("{} is longer than {} bytes; expected a file name", config::quoted(s), config::kShownPath));
    return p.is_absolute() || base_.empty() ? p.string() : (std::filesystem::path(base_) / p).string();
  }

 protected:
  std::string origin_, base_;
};

// A 3x3 matrix from numbers given by rows, `stride` apart (3 for a 3x3 list, 4 for a 4x4's top left).
inline glm::dmat3 matrix_by_rows(const std::vector<double>& v, std::size_t stride) {
  glm::dmat3 m;
  for (std::size_t row = 0; row < 3; ++row)
    for (std::size_t col = 0; col < 3; ++col) m[col][row] = v[stride * row + col];  // glm: m[col][row]
  return m;
}

// Why m is not a rotation, or empty when it is one: orthonormal (m m^T - I within `tolerance`) and
// proper (determinant +1; -1 is a reflection, which would mirror the image and turn its faces inside out).
inline std::string rotation_defect(const glm::dmat3& m, double tolerance) {
  const glm::dmat3 e = m * glm::transpose(m) - glm::dmat3(1.0);
  double err = 0;
  for (int i = 0; i < 3; ++i) err = std::max({err, std::abs(e[i][0]), std::abs(e[i][1]), std::abs(e[i][2])});
  if (!(err <= tolerance)) return fmt::format("not orthonormal: R R^T - I off by {:.3g}", err);
  if (glm::determinant(m) < 0) return "determinant -1: a reflection";
  return {};
}

// Parses the one document (config::load_document: a second document, a key given twice or a NUL
// refused), every error "origin:line: ..." as a SceneError.
YAML::Node load_yaml(const std::string& text, const std::string& origin);
// The same from a file; `what` names the kind of file in the cannot-open error.
YAML::Node load_yaml_file(const std::string& path, const char* what);

}  // namespace we::scenes
