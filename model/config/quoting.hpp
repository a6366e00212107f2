// User text inside a one-line error message: whatever an input holds (a NUL, a newline, 50 MB), the
// message stays one readable line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace we::config {

// How much of a key or value a message shows, and of a file name (PATH_MAX: one that can be opened is
// never cut).
inline constexpr std::size_t kShownText = 80;
inline constexpr std::size_t kShownPath = 4096;

// `text` in single quotes, backslash, quote and control characters (NUL, newline, escape, ...)
// escaped, cut past `keep` bytes with an ellipsis and the whole length: 'abc...' (52428800 bytes).
std::string quoted(std::string_view text, std::size_t keep = kShownText);

// `text` itself where it can neither split nor flood a line (printable, at most `keep` bytes), as
// quoted() otherwise: for what messages show bare, keys and file names.
std::string shown(std::string_view text, std::size_t keep = kShownText);

}  // namespace we::config
