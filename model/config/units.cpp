// Unit tables and parsing for config quantities; decimal prefixes are SI, binary ones are IEC.
#include "model/config/units.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "model/config/quoting.hpp"

namespace we::config {
namespace {

struct Unit {
  std::string_view name;
  double scale;  // base units per one of these
};

constexpr std::array frequency_units{Unit{"Hz", 1}, Unit{"kHz", 1e3}, Unit{"MHz", 1e6}, Unit{"GHz", 1e9}};
// Bytes and bits per second; 'B' is a byte, 'b' a bit, as in the paper (533 MB/s, 8 Gb/s).
constexpr std::array bandwidth_units{
    Unit{"B/s", 1},          Unit{"kB/s", 1e3},       Unit{"KB/s", 1e3},     Unit{"MB/s", 1e6},
    Unit{"GB/s", 1e9},       Unit{"KiB/s", 1024.0},   Unit{"MiB/s", 1048576.0},
    Unit{"GiB/s", 1073741824.0}, Unit{"b/s", 0.125}, Unit{"kb/s", 125},     Unit{"Kb/s", 125},
    Unit{"Mb/s", 125e3},     Unit{"Gb/s", 125e6}};
constexpr std::array time_units{Unit{"s", 1},     Unit{"ms", 1e-3}, Unit{"us", 1e-6},
                                Unit{"ns", 1e-9}, Unit{"ps", 1e-12}};
constexpr std::array size_units{Unit{"B", 1},         Unit{"KB", 1e3},        Unit{"kB", 1e3},
                                Unit{"MB", 1e6},       Unit{"GB", 1e9},        Unit{"KiB", 1024.0},
                                Unit{"MiB", 1048576.0}, Unit{"GiB", 1073741824.0}, Unit{"bit", 0.125},
                                Unit{"Kbit", 128},     Unit{"Mbit", 131072},   Unit{"Gbit", 134217728}};
constexpr std::array angle_units{Unit{"deg", 1}, Unit{"degrees", 1}, Unit{"rad", 57.29577951308232}};

template <std::size_t N>
std::optional<double> scale_of(const std::array<Unit, N>& units, std::string_view name) {
  for (const auto& u : units)
    if (u.name == name) return u.scale;
  return std::nullopt;
}

template <std::size_t N>
std::string names_of(const std::array<Unit, N>& units) {
  std::string s;
  for (const auto& u : units) {
    if (!s.empty()) s += ", ";
    s += u.name;
  }
  return s;
}

std::optional<double> unit_scale(Dimension d, std::string_view name) {
  switch (d) {
    case Dimension::none: return std::nullopt;
    case Dimension::frequency: return scale_of(frequency_units, name);
    case Dimension::bandwidth: return scale_of(bandwidth_units, name);
    case Dimension::time: return scale_of(time_units, name);
    case Dimension::size: return scale_of(size_units, name);
    case Dimension::angle: return scale_of(angle_units, name);
  }
  return std::nullopt;
}

std::string unit_names(Dimension d) {
  switch (d) {
    case Dimension::none: return "no unit";
    case Dimension::frequency: return names_of(frequency_units);
    case Dimension::bandwidth: return names_of(bandwidth_units);
    case Dimension::time: return names_of(time_units);
    case Dimension::size: return names_of(size_units);
    case Dimension::angle: return names_of(angle_units);
  }
  return {};
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view base_unit(Dimension d) {
  switch (d) {
    case Dimension::none: return "";
    case Dimension::frequency: return "Hz";
    case Dimension::bandwidth: return "B/s";
    case Dimension::time: return "s";
    case Dimension::size: return "B";
    case Dimension::angle: return "deg";
  }
  return "";
}

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::none: return "number";
    case Dimension::frequency: return "frequency";
    case Dimension::bandwidth: return "bandwidth";
    case Dimension::time: return "time";
    case Dimension::size: return "size";
    case Dimension::angle: return "angle";
  }
  return "";
}

std::optional<double> parse_quantity(std::string_view text, Dimension d, std::string& why) {
  const std::string s(trim(text));
  if (s.empty()) {
    why = "an empty value";
    return std::nullopt;
  }
  const char* begin = s.c_str();
  char* end = nullptr;
  const double number = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(number)) {
    why = fmt::format("{} is not a number{}", quoted(s), d == Dimension::none ? "" : " with a unit");
    return std::nullopt;
  }
  const std::string_view unit = trim(std::string_view(end, static_cast<std::size_t>(s.c_str() + s.size() - end)));  // past a NUL too
  if (unit.empty()) return number;  // a bare number is in the base unit
  if (d == Dimension::none) {
    why = fmt::format("{} has a unit ({}) but this key takes a plain number", quoted(s), quoted(unit));
    return std::nullopt;
  }
  if (auto scale = unit_scale(d, unit)) return number * *scale;
  why = fmt::format("{} is not a {} unit (expected one of: {})", quoted(unit), dimension_name(d), unit_names(d));
  return std::nullopt;
}

std::string format_quantity(double value, Dimension d, std::string_view unit) {
  if (d == Dimension::none || unit.empty()) return fmt::format("{:.10g}", value);
  const auto scale = unit_scale(d, unit);
  if (!scale) return fmt::format("{:.10g} {}", value, base_unit(d));
  return fmt::format("{:.10g} {}", value / *scale, unit);
}

std::string format_exact(double value, Dimension d, std::string_view unit) {
  const auto scale = d == Dimension::none ? std::optional<double>(1) : unit_scale(d, unit);
  const std::string suffix = d == Dimension::none ? "" : fmt::format(" {}", scale ? unit : base_unit(d));
  for (int digits = 1; digits <= 17; ++digits) {
    const std::string n = fmt::format("{:.{}g}", value / scale.value_or(1), digits);
    if (std::strtod(n.c_str(), nullptr) * scale.value_or(1) == value) return n + suffix;
  }
  return fmt::format("{:.17g}{}", value, d == Dimension::none ? "" : fmt::format(" {}", base_unit(d)));  // always reads back
}

bool is_unit(Dimension d, std::string_view unit) { return unit_scale(d, unit).has_value(); }

}  // namespace we::config
