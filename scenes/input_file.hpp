// The check every reader makes before it opens an input file: a FIFO blocks the open (or the read)
// until something writes to it, a device streams forever, so only a regular file is read. Header
// only, with no error type of its own, so that readers outside scenes/ (model/config) can use it.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include "scenes/error.hpp"

namespace we::scenes {

// What keeps `path` from being read as an input file ("no such file", "is a FIFO (named pipe), not
// a regular file; expected a regular file", ...), or empty when it is a regular file. Looks at the
// file's type only (stat, through symbolic links): it never opens the file.
inline std::string regular_file_problem(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  const char* kind = nullptr;
  switch (s.type()) {
    case fs::file_type::regular: return {};
    case fs::file_type::not_found: return "no such file";
    case fs::file_type::directory: kind = "a folder"; break;
    case fs::file_type::fifo: kind = "a FIFO (named pipe)"; break;
    case fs::file_type::character: kind = "a character device"; break;
    case fs::file_type::block: kind = "a block device"; break;
    case fs::file_type::socket: kind = "a socket"; break;
    default: return "cannot look at the file: " + (ec ? ec.message() : std::string("unknown file type"));
  }
  return std::string("is ") + kind + ", not a regular file; expected a regular file";
}

// Throws SceneError "path: <regular_file_problem>" unless `path` is a regular file.
inline void require_regular_file(const std::string& path) {
  if (std::string what = regular_file_problem(path); !what.empty()) throw SceneError(path + ": " + what);
}

}  // namespace we::scenes
