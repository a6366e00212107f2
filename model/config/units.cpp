// Unit tables and parsing for config quantities; decimal prefixes are SI, binary ones are IEC (and
// the memory-chip Kbit, Mbit, Gbit).
#include "model/config/units.hpp"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "model/config/quoting.hpp"

namespace we::config {
namespace {

enum class Prefix { none, decimal, binary };

// A unit's name, held in the table itself so that a prefix and a base unit can be joined at compile
// time (a name longer than it holds does not compile).
class Name {
 public:
  constexpr Name() = default;
  constexpr Name(const char* name) : Name("", name) {}  // a unit without a prefix
  constexpr Name(std::string_view prefix, std::string_view base) {
    for (char c : prefix) chars_[size_++] = c;
    for (char c : base) chars_[size_++] = c;
  }
  constexpr std::string_view view() const { return {chars_.data(), size_}; }

 private:
  std::array<char, 8> chars_{};
  std::size_t size_ = 0;
};

struct Unit {
  Name name;
  double scale = 0;  // base units per one of these
  Prefix prefix = Prefix::none;
  bool alias = false;  // another accepted spelling, listed after the units themselves
};

// A prefix's symbol, the factor it multiplies by and which kind it is.
struct Multiple {
  std::string_view symbol;
  double factor;
  Prefix prefix;
};

constexpr double kilo = 1e3, mega = 1e6, giga = 1e9;
constexpr double kibi = 1024, mebi = kibi * kibi, gibi = mebi * kibi;

constexpr std::array<Multiple, 3> si{
    {{"k", kilo, Prefix::decimal}, {"M", mega, Prefix::decimal}, {"G", giga, Prefix::decimal}}};
constexpr std::array<Multiple, 4> si_fractions{{{"m", 1e-3, Prefix::decimal},
                                                {"u", 1e-6, Prefix::decimal},
                                                {"n", 1e-9, Prefix::decimal},
                                                {"p", 1e-12, Prefix::decimal}}};
constexpr std::array<Multiple, 3> iec{
    {{"Ki", kibi, Prefix::binary}, {"Mi", mebi, Prefix::binary}, {"Gi", gibi, Prefix::binary}}};
// The memory chips' K, M and G: powers of 1024.
constexpr std::array<Multiple, 3> memory{
    {{"K", kibi, Prefix::binary}, {"M", mebi, Prefix::binary}, {"G", gibi, Prefix::binary}}};
// A capital K for kilo, as people also write it.
constexpr std::array<Multiple, 1> capital_kilo{{{"K", kilo, Prefix::decimal}}};

// `base` (worth `scale` base units of its dimension) with each of `multiples` before it.
template <std::size_t M>
constexpr std::array<Unit, M> prefixed(std::string_view base, double scale, const std::array<Multiple, M>& multiples,
                                       bool alias = false) {
  std::array<Unit, M> units{};
  for (std::size_t i = 0; i < M; ++i)
    units[i] = Unit{Name(multiples[i].symbol, base), scale * multiples[i].factor, multiples[i].prefix, alias};
  return units;
}

// The units of `parts`, in order: one dimension's table.
template <std::size_t... N>
constexpr std::array<Unit, (N + ...)> table(const std::array<Unit, N>&... parts) {
  std::array<Unit, (N + ...)> units{};
  std::size_t next = 0;
  const auto append = [&units, &next](const auto& part) {
    for (const Unit& u : part) units[next++] = u;
  };
  (append(parts), ...);
  return units;
}

// `base` itself, then prefixed by each of `multiples`.
template <std::size_t M>
constexpr std::array<Unit, M + 1> family(std::string_view base, double scale, const std::array<Multiple, M>& multiples,
                                         bool alias = false) {
  return table(std::array{Unit{Name("", base), scale, Prefix::none, alias}}, prefixed(base, scale, multiples, alias));
}

constexpr double byte = 1;
constexpr double bit = byte / 8;

constexpr auto frequency_units = family("Hz", 1, si);
// Bytes and bits per second; 'B' is a byte, 'b' a bit, as in the paper (533 MB/s, 8 Gb/s). The
// "ps" spellings are the datasheets' (Gbps: gigabits, GBps: gigabytes).
constexpr auto bandwidth_units =
    table(family("b/s", bit, si), family("B/s", byte, si), prefixed("B/s", byte, iec),
          prefixed("b/s", bit, capital_kilo, true), prefixed("B/s", byte, capital_kilo, true),
          family("bps", bit, si, true), prefixed("Bps", byte, si, true));
constexpr auto time_units = family("s", 1, si_fractions);
// Kbit, Mbit and Gbit are binary, as memory chips are sized (a 256 Mbit SDRAM holds 2^28 bits);
// Kibit, Mibit and Gibit say so explicitly.
constexpr auto size_units = table(family("B", byte, si), prefixed("B", byte, iec), family("bit", bit, memory),
                                  prefixed("B", byte, capital_kilo, true), prefixed("bit", bit, iec, true));
constexpr std::array angle_units{Unit{"deg", 1}, Unit{"rad", 57.29577951308232},
                                 Unit{"degrees", 1, Prefix::none, true}};

template <std::size_t N>
std::optional<double> scale_of(const std::array<Unit, N>& units, std::string_view name) {
  for (const auto& u : units)
    if (u.name.view() == name) return u.scale;
  return std::nullopt;
}

// The names of `units` that pass `keep`, comma-separated.
template <std::size_t N, typename Keep>
std::string names_of(const std::array<Unit, N>& units, Keep keep) {
  std::string s;
  for (const auto& u : units) {
    if (!keep(u)) continue;
    if (!s.empty()) s += ", ";
    s += u.name.view();
  }
  return s;
}

// Calls f with the unit table of d (none has an empty one).
template <typename F>
auto with_units(Dimension d, F f) {
  switch (d) {
    case Dimension::frequency:
      return f(frequency_units);
    case Dimension::bandwidth:
      return f(bandwidth_units);
    case Dimension::time:
      return f(time_units);
    case Dimension::size:
      return f(size_units);
    case Dimension::angle:
      return f(angle_units);
    case Dimension::none:
      break;
  }
  return f(std::array<Unit, 0>{});
}

std::optional<double> unit_scale(Dimension d, std::string_view name) {
  return with_units(d, [&](const auto& units) { return scale_of(units, name); });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view base_unit(Dimension d) {
  switch (d) {
    case Dimension::none:
      return "";
    case Dimension::frequency:
      return "Hz";
    case Dimension::bandwidth:
      return "B/s";
    case Dimension::time:
      return "s";
    case Dimension::size:
      return "B";
    case Dimension::angle:
      return "deg";
  }
  return "";
}

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::none:
      return "number";
    case Dimension::frequency:
      return "frequency";
    case Dimension::bandwidth:
      return "bandwidth";
    case Dimension::time:
      return "time";
    case Dimension::size:
      return "size";
    case Dimension::angle:
      return "angle";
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
  const std::string_view unit =
      trim(std::string_view(end, static_cast<std::size_t>(s.c_str() + s.size() - end)));  // past a NUL too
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
    // The fewest significant digits, written as a person would ("70", not %g's "7e+01").
    const std::string g = fmt::format("{:.{}g}", value / scale.value_or(1), digits);
    const std::string n = fmt::format("{}", std::strtod(g.c_str(), nullptr));
    if (std::strtod(n.c_str(), nullptr) * scale.value_or(1) == value) return n + suffix;
  }
  return fmt::format("{:.17g}{}", value,
                     d == Dimension::none ? "" : fmt::format(" {}", base_unit(d)));  // always reads back
}

bool is_unit(Dimension d, std::string_view unit) { return unit_scale(d, unit).has_value(); }

std::string unit_names(Dimension d) {
  return with_units(d, [](const auto& units) {
    const std::string aliases = names_of(units, [](const Unit& u) { return u.alias; });
    const std::string names = names_of(units, [](const Unit& u) { return !u.alias; });
    return aliases.empty() ? names : names + "; " + aliases + " accepted";
  });
}

std::string prefix_names(Dimension d) {
  return with_units(d, [](const auto& units) {
    const std::string decimal = names_of(units, [](const Unit& u) { return u.prefix == Prefix::decimal; });
    const std::string binary = names_of(units, [](const Unit& u) { return u.prefix == Prefix::binary; });
    std::string s;
    if (!decimal.empty()) s += fmt::format("decimal (powers of 1000): {}", decimal);
    if (!binary.empty()) s += fmt::format("{}binary (powers of 1024): {}", s.empty() ? "" : "; ", binary);
    return s;
  });
}

std::string expected_quantity(Dimension d, double example, std::string_view unit) {
  const std::string_view name = dimension_name(d);
  return fmt::format("{} {} such as {:g} {} (units: {})", name.front() == 'a' ? "an" : "a", name, example, unit,
                     unit_names(d));
}

}  // namespace we::config
