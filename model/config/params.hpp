// The one table of configuration parameters: validation, `config explain`, the docs and the dump
// all read it, so a parameter is declared here once and nowhere else.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "model/config/units.hpp"

namespace we::config {

enum class ParamType {
  integer,     // a whole number
  real,        // a number, with a unit when `dim` is not none
  boolean,     // true or false
  choice,      // one of `choices`
  resolution,  // VGA, XVGA, HDTV or WxH
  text,        // any non-empty string (a name or a path)
};

struct ParamSpec {
  std::string_view key;  // dotted path: "ring.bandwidth" is `ring: {bandwidth: ...}`
  ParamType type;
  std::string_view default_value;  // as a user would write it in the YAML file
  Dimension dim = Dimension::none;
  std::string_view unit = {};  // unit the value is shown in (the paper's)
  double min = 0;              // valid range, inclusive, in the base unit of `dim`
  double max = 0;
  std::string_view choices = {};  // '|'-separated, for ParamType::choice
  std::string_view description = {};
  std::string_view paper = {};  // where the default comes from
};

const std::vector<ParamSpec>& param_table();

// nullptr when no parameter has this key.
const ParamSpec* find_param(std::string_view key);

// Up to three declared keys close to `key` (edit distance), best first, for "did you mean".
std::vector<std::string_view> similar_keys(std::string_view key);

std::vector<std::string_view> split_choices(std::string_view choices);

std::string_view type_name(const ParamSpec& p);

// Human-readable valid range or set of values ("1 to 1024", "vfc, vfcts or oc").
std::string valid_values(const ParamSpec& p);

// The parameters as a Markdown table (docs/configuration.md's).
std::string markdown_table();

// Everything known about one key, for `warpengine-sim config explain KEY`.
std::string explain(const ParamSpec& p);

}  // namespace we::config
