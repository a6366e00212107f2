// Loading, overriding, checking and dumping configs; every error is one line naming where and what.
#include "model/config/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "model/config/derived.hpp"
#include "model/config/input_file.hpp"
#include "model/config/quoting.hpp"
#include "model/config/yaml_input.hpp"

namespace we::config {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string unknown_key_message(std::string_view key) {
  std::string msg = fmt::format("{}: unknown key", shown(key));
  const auto near = similar_keys(key);
  if (!near.empty()) {
    msg += " (did you mean ";
    for (std::size_t i = 0; i < near.size(); ++i) msg += fmt::format("{}{}", i ? " or " : "", near[i]);
    msg += "?)";
  }
  return msg + "; `warpengine-sim config list` shows every key";
}

// `scene.options.KEY`: the scene's own options, not in the parameter table (each scene checks its own).
constexpr std::string_view kSceneOptions = "scene.options";

bool is_scene_option(std::string_view key) {
  return key.size() > kSceneOptions.size() + 1 && key.substr(0, kSceneOptions.size()) == kSceneOptions &&
         key[kSceneOptions.size()] == '.';
}

bool is_section(std::string_view prefix) {
  if (prefix == kSceneOptions) return true;
  for (const auto& p : param_table())
    if (p.key.size() > prefix.size() && p.key.substr(0, prefix.size()) == prefix && p.key[prefix.size()] == '.')
      return true;
  return false;
}

std::optional<Resolution> parse_resolution(const std::string& text) {
  const std::string t = lower(text);
  if (t == "vga") return Resolution{720, 486};
  if (t == "xvga") return Resolution{1280, 1024};
  if (t == "hdtv") return Resolution{2000, 1000};
  int w = 0, h = 0;
  char x = 0, extra = 0;
  std::istringstream in(t);
  if ((in >> w >> x >> h) && x == 'x' && !(in >> extra)) return Resolution{w, h};
  return std::nullopt;
}

}  // namespace

Config::Config() {
  for (const auto& p : param_table()) assign(p, std::string(p.default_value), "default");
}

Config Config::load(const std::string& path) {
  if (const std::string what = regular_file_problem(path); !what.empty())
    throw ConfigError(fmt::format("{}: cannot open config file: {}", shown(path, kShownPath), what));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open config file", shown(path, kShownPath)));
  std::ostringstream text;
  text << in.rdbuf();
  Config c;
  c.merge_yaml(text.str(), path);
  return c;
}

void Config::merge_yaml(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = load_document(text, origin);
  } catch (const YamlInputError& e) {
    throw ConfigError(e.what());
  }
  const std::string file = shown(origin, kShownPath);
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap())
    throw ConfigError(fmt::format("{}:{}: expected a map of keys at the top level", file, root.Mark().line + 1));

  // Walks nested maps; a leaf's dotted path must be a declared key, an inner map's a section. A key
  // given both dotted and nested (`ring.bandwidth:` and `ring: {bandwidth:}`) is given twice.
  std::map<std::string, int> given;  // key -> its line
  auto walk = [&](auto&& self, const YAML::Node& map, const std::string& prefix) -> void {
    for (const auto& kv : map) {
      const int line = kv.first.Mark().line + 1;
      const std::string where = fmt::format("{}:{}", file, line);
      if (!kv.first.IsScalar())
        throw ConfigError(
            fmt::format("{}: {}expected a key name, not a map or list", where, prefix.empty() ? "" : prefix + ": "));
      const std::string name = kv.first.Scalar();
      const std::string key = prefix.empty() ? name : prefix + "." + name;
      // A key's value, once: `expected` names what it must be.
      auto scalar_once = [&](const std::string& expected) {
        if (!kv.second.IsScalar())
          throw ConfigError(fmt::format("{}: {}: expected {}, not a {}", where, key, expected,
                                        kv.second.IsMap()        ? "map"
                                        : kv.second.IsSequence() ? "list"
                                                                 : "null"));
        if (const auto [first, fresh] = given.emplace(key, line); !fresh)
          throw ConfigError(fmt::format("{}: {}: given a second time (first at line {}); expected each key once", where,
                                        key, first->second));
        return kv.second.Scalar();
      };
      if (is_scene_option(key)) {
        assign_scene_option(key.substr(kSceneOptions.size() + 1), scalar_once("a number"), where);
      } else if (const ParamSpec* p = find_param(key)) {
        assign(*p, scalar_once(fmt::format("a {} value", type_name(*p))), where);
      } else if (is_section(key)) {
        if (!kv.second.IsMap())
          throw ConfigError(fmt::format("{}: {}: is a section; expected a map of its keys", where, key));
        self(self, kv.second, key);
      } else {
        throw ConfigError(fmt::format("{}: {}", where, unknown_key_message(key)));
      }
    }
  };
  walk(walk, root, "");
}

void Config::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError(fmt::format("--set {}: expected key=value", shown(assignment)));
  const std::string key(assignment.substr(0, eq));
  if (is_scene_option(key))
    return assign_scene_option(key.substr(kSceneOptions.size() + 1), std::string(assignment.substr(eq + 1)), "--set");
  const ParamSpec* p = find_param(key);
  if (!p) throw ConfigError(fmt::format("--set {}: {}", shown(assignment), unknown_key_message(key)));
  assign(*p, std::string(assignment.substr(eq + 1)), "--set");
}

void Config::assign(const ParamSpec& p, const std::string& text, const std::string& where) {
  auto fail = [&](const std::string& why, const std::string& expected = {}) {
    const std::string loc = where == "--set" ? fmt::format("--set {}={}", p.key, shown(text)) : where;
    return ConfigError(
        fmt::format("{}: {}: {}; expected {}", loc, p.key, why, expected.empty() ? valid_values(p) : expected));
  };
  Value v;
  v.source = where;
  switch (p.type) {
    case ParamType::integer: {
      std::string why;
      const auto n = parse_quantity(text, Dimension::none, why);
      if (!n) throw fail(why);
      if (*n != std::floor(*n)) throw fail(fmt::format("{} is not a whole number", quoted(text)));
      v.number = *n;
      break;
    }
    case ParamType::real: {
      std::string why;
      // A number that parses without a dimension has no unit: 16 for 16 Gb/s would be 16 B/s.
      if (const auto bare = parse_quantity(text, Dimension::none, why); bare && p.dim != Dimension::none)
        throw fail(fmt::format("{} has no unit", shown(text)), expected_quantity(p.dim, *bare, p.unit));
      const auto n = parse_quantity(text, p.dim, why);
      if (!n) throw fail(why);
      v.number = *n;
      break;
    }
    case ParamType::boolean: {
      const std::string t = lower(text);
      if (t == "true" || t == "yes" || t == "on")
        v.number = 1;
      else if (t == "false" || t == "no" || t == "off")
        v.number = 0;
      else
        throw fail(fmt::format("{} is not a boolean", quoted(text)));
      break;
    }
    case ParamType::choice: {
      bool ok = false;
      for (auto c : split_choices(p.choices)) ok = ok || c == text;
      if (!ok) throw fail(fmt::format("{} is not one of the choices", quoted(text)));
      v.text = text;
      break;
    }
    case ParamType::text:
      // A file name: a NUL would open another file than the one named, and none is longer than PATH_MAX.
      if (text.empty()) throw fail("an empty value");
      if (text.find('\0') != std::string::npos) throw fail(fmt::format("{} holds a NUL byte", quoted(text)));
      if (text.size() > kShownPath) throw fail(fmt::format("{} is longer than {} bytes", quoted(text), kShownPath));
      v.text = text;
      break;
    case ParamType::resolution: {
      const auto r = parse_resolution(text);
      if (!r) throw fail(fmt::format("{} is not a resolution", quoted(text)));
      if (r->width < p.min || r->height < p.min || r->width > p.max || r->height > p.max)
        throw fail(fmt::format("{}x{} is out of range", r->width, r->height));
      v.text = text;
      v.size = *r;
      break;
    }
  }
  if ((p.type == ParamType::integer || p.type == ParamType::real) && (v.number < p.min || v.number > p.max))
    throw fail(fmt::format("{} is out of range", shown(text)));
  values_[std::string(p.key)] = std::move(v);
}

void Config::assign_scene_option(const std::string& name, const std::string& text, const std::string& where) {
  const std::string key = fmt::format("{}.{}", kSceneOptions, name);
  const std::string loc = where == "--set" ? fmt::format("--set {}={}", shown(key), shown(text)) : where;
  bool word = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
  for (char c : name) word = word && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!word)
    throw ConfigError(fmt::format(
        "{}: {}: not an option name; expected letters, digits and _ (e.g. scene.options.y_up)", loc, shown(key)));
  std::string why;
  const auto n = parse_quantity(text, Dimension::none, why);
  if (!n || !std::isfinite(*n))
    throw ConfigError(fmt::format("{}: {}: {}; expected a number (the scene's option: scenes/README.md)", loc, key,
                                  n ? fmt::format("{} is not finite", shown(text)) : why));
  Value v;
  v.number = *n;
  v.source = where;
  scene_options_[name] = std::move(v);
}

std::map<std::string, double> Config::scene_options() const {
  std::map<std::string, double> out;
  for (const auto& [k, v] : scene_options_) out[k] = v.number;
  return out;
}

const Config::Value& Config::at(std::string_view key, ParamType expected) const {
  const ParamSpec* p = find_param(key);
  // A wrong key or type here is a bug in our code, not in the user's config.
  if (!p || p->type != expected) throw std::logic_error(fmt::format("config key '{}' read with the wrong type", key));
  return values_.find(key)->second;
}

long long Config::integer(std::string_view key) const {
  return static_cast<long long>(at(key, ParamType::integer).number);
}
double Config::real(std::string_view key) const { return at(key, ParamType::real).number; }
bool Config::flag(std::string_view key) const { return at(key, ParamType::boolean).number != 0; }
const std::string& Config::choice(std::string_view key) const { return at(key, ParamType::choice).text; }
const std::string& Config::text(std::string_view key) const { return at(key, ParamType::text).text; }
Resolution Config::resolution(std::string_view key) const { return at(key, ParamType::resolution).size; }

const std::string& Config::source(std::string_view key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error(fmt::format("config key '{}' is not declared", key));
  return it->second.source;
}

void Config::validate() const {
  auto fail = [&](std::string_view key, const std::string& why) {
    const std::string& src = source(key);
    return ConfigError(fmt::format("{}: {}: {}", src == "--set" ? std::string("--set") : src, key, why));
  };
  const long long tile = integer("tile.size");
  for (const char* key : {"region.width", "region.height"})
    if (integer(key) % tile != 0)
      throw fail(key, fmt::format("{} is not a multiple of tile.size ({}); expected a multiple of {}", integer(key),
                                  tile, tile));
  const double tile_bytes = config::tile_bytes(*this);
  if (real("tile_cache.capacity") < tile_bytes)
    throw fail("tile_cache.capacity",
               fmt::format("{} holds less than one tile ({} B); expected at least {} B",
                           format_quantity(real("tile_cache.capacity"), Dimension::size, "B"), tile_bytes, tile_bytes));
  if (real("sim.quantum") >= 1.0 / real("output.rate"))
    throw fail("sim.quantum", fmt::format("{} is not shorter than a frame ({} at output.rate); expected less",
                                          format_quantity(real("sim.quantum"), Dimension::time, "ms"),
                                          format_quantity(1.0 / real("output.rate"), Dimension::time, "ms")));
  output_intrinsics(*this);  // throws for what is not 'fx fy cx cy' or fov
  const long long chips = integer("tile_cache.chips");
  if (chips != 1 && chips != 2 && chips != 4)
    throw fail("tile_cache.chips", fmt::format("{} chips; expected 1, 2 or 4", chips));
}

std::string Config::value_text(std::string_view key) const {
  const ParamSpec* p = find_param(key);
  if (!p) throw std::logic_error(fmt::format("config key '{}' is not declared", key));
  const Value& v = values_.find(key)->second;
  switch (p->type) {
    case ParamType::integer:
      return fmt::format("{}", static_cast<long long>(v.number));
    case ParamType::real:
      return format_exact(v.number, p->dim, p->unit);
    case ParamType::boolean:
      return v.number != 0 ? "true" : "false";
    case ParamType::choice:
    case ParamType::text:
    case ParamType::resolution:
      return v.text;
  }
  return {};
}

std::string Config::to_yaml() const {
  std::string out = "# warpengine-sim resolved configuration: every key, with its source when not the default.\n";
  std::vector<std::string_view> open;  // the sections the previous key was in
  for (const auto& p : param_table()) {
    std::vector<std::string_view> parts;
    for (std::string_view k = p.key;;) {
      const auto dot = k.find('.');
      parts.push_back(k.substr(0, dot));
      if (dot == std::string_view::npos) break;
      k.remove_prefix(dot + 1);
    }
    std::size_t same = 0;
    while (same < open.size() && same + 1 < parts.size() && open[same] == parts[same]) ++same;
    for (std::size_t i = same; i + 1 < parts.size(); ++i) out += fmt::format("{:{}}{}:\n", "", 2 * i, parts[i]);
    open.assign(parts.begin(), parts.end() - 1);

    const Value& v = values_.find(p.key)->second;
    // The emitter quotes and escapes what YAML would read otherwise: a path with " #" or a newline.
    YAML::Emitter value;
    value << value_text(p.key);
    const std::string line = fmt::format("{:{}}{}: {}", "", 2 * (parts.size() - 1), parts.back(), value.c_str());
    out += fmt::format("{:<44} # {}{}\n", line, p.description,
                       v.source == "default" ? "" : fmt::format(" [{}]", v.source));
    // The scene's options, in its section after its last declared key.
    const bool last_of_scene =
        p.key.substr(0, 6) == "scene." && (&p == &param_table().back() || (&p + 1)->key.substr(0, 6) != "scene.");
    if (last_of_scene && !scene_options_.empty()) {
      out += "  options:\n";
      for (const auto& [k, o] : scene_options_)
        out += fmt::format("{:<44} # the scene's option {} [{}]\n",
                           fmt::format("    {}: {}", k, format_exact(o.number, Dimension::none, "")), k, o.source);
    }
  }
  return out;
}

}  // namespace we::config
