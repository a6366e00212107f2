// An architecture configuration: the parameter table's defaults, overlaid by a YAML file and by
// `--set key=value` overrides, each value checked where it enters and remembered with its source.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

#include "model/config/params.hpp"

namespace we::config {

// A bad config: the message names the file and line (or --set), the key, and what was expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Resolution {
  int width = 0;
  int height = 0;
};

class Config {
 public:
  // Every parameter at its default.
  Config();

  // Defaults overlaid by the YAML file at `path`; throws ConfigError.
  static Config load(const std::string& path);

  // Overlays one `key=value` (the command line's --set); throws ConfigError.
  void set(std::string_view assignment);

  // Overlays a YAML document (text), its errors reported against `origin` (a file name).
  void merge_yaml(const std::string& text, const std::string& origin);

  // Cross-field checks (a region not a multiple of the tile, a cache smaller than a tile, ...).
  void validate() const;

  long long integer(std::string_view key) const;
  // A real value in the base unit of its dimension (Hz, B/s, s, B, deg).
  double real(std::string_view key) const;
  bool flag(std::string_view key) const;
  const std::string& choice(std::string_view key) const;
  const std::string& text(std::string_view key) const;
  Resolution resolution(std::string_view key) const;

  // The scene's own options, `scene.options.KEY: NUMBER` (a generator's, a mesh's or a sequence's:
  // scenes/README.md), each checked by the scene that takes it; empty by default.
  std::map<std::string, double> scene_options() const;

  // Where the value came from: "default", "--set", or "file:line".
  const std::string& source(std::string_view key) const;

  // The value as the dumped YAML writes it, in the key's display unit ("8 Gb/s") with the digits
  // that read back to the same value.
  std::string value_text(std::string_view key) const;

  // The fully resolved config as YAML, each key with its unit and description; load() reads it back
  // to the same values, whatever they hold.
  std::string to_yaml() const;

 private:
  struct Value {
    double number = 0;  // integer, real (base unit) and boolean values
    std::string text;   // choice and resolution values, as written
    Resolution size;    // resolution values
    std::string source;
  };

  void assign(const ParamSpec& p, const std::string& text, const std::string& where);
  // `scene.options.<name>` = text, from `where`.
  void assign_scene_option(const std::string& name, const std::string& text, const std::string& where);
  const Value& at(std::string_view key, ParamType expected) const;

  std::map<std::string, Value, std::less<>> values_;
  std::map<std::string, Value, std::less<>> scene_options_;
};

}  // namespace we::config
