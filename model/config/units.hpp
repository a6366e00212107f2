// Physical quantities in config values: "300 MHz", "533 MB/s", "8 Gb/s", "10 ns", "256 Mbit".
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace we::config {

// What a quantity measures; values are held in the base unit named here.
enum class Dimension {
  none,       // a plain number
  frequency,  // Hz
  bandwidth,  // bytes per second
  time,       // seconds
  size,       // bytes
  angle,      // degrees
};

std::string_view base_unit(Dimension d);
std::string_view dimension_name(Dimension d);

// Parses "<number> [unit]" for the dimension. A bare number is taken in the base unit (scene files
// allow it; Config refuses it for its keys, so `16` is never silently 16 B/s).
// Returns nullopt and sets `why` when the text is not such a quantity.
std::optional<double> parse_quantity(std::string_view text, Dimension d, std::string& why);

// The value written in the given unit of its dimension ("8 Gb/s", "300 MHz", "256 Mbit").
std::string format_quantity(double value, Dimension d, std::string_view unit);

// The value in `unit` (the base unit where it has no such unit) with the fewest digits that
// parse_quantity reads back to the same double: what a dumped config writes.
std::string format_exact(double value, Dimension d, std::string_view unit);

// Whether `unit` names a unit of dimension d.
bool is_unit(Dimension d, std::string_view unit);

// The units of d, then the other spellings accepted: "Hz, kHz, MHz, GHz", "b/s, ...; Gbps, ... accepted".
std::string unit_names(Dimension d);

// Which of d's units have decimal and which binary prefixes ("" where none has a prefix).
std::string prefix_names(Dimension d);

// What a value of d must look like: "a bandwidth such as 16 Gb/s (units: ...)".
std::string expected_quantity(Dimension d, double example, std::string_view unit);

}  // namespace we::config
