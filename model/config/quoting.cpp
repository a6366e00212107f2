// Quoting user text for one-line messages.
#include "model/config/quoting.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace we::config {
namespace {

// Bytes from 0x80 up are UTF-8 and shown as they are.
bool printable(unsigned char c) { return c >= 0x20 && c != 0x7f; }

}  // namespace

std::string quoted(std::string_view text, std::size_t keep) {
  std::size_t n = std::min(text.size(), keep);
  while (n > 0 && n < text.size() && (static_cast<unsigned char>(text[n]) & 0xc0) == 0x80)
    --n;  // not inside a character
  std::string out = "'";
  for (const char ch : text.substr(0, n)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\' || c == '\'')
      out += {'\\', ch};
    else if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (!printable(c))
      out += fmt::format("\\x{:02x}", c);
    else
      out += ch;
  }
  return n == text.size() ? out + "'" : out + fmt::format("...' ({} bytes)", text.size());
}

std::string shown(std::string_view text, std::size_t keep) {
  for (const char c : text)
    if (!printable(static_cast<unsigned char>(c))) return quoted(text, keep);
  return text.size() <= keep ? std::string(text) : quoted(text, keep);
}

}  // namespace we::config
