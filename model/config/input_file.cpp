// Regular files only: the type of an input file, looked at without opening it.
#include "model/config/input_file.hpp"

#include <filesystem>
#include <system_error>

namespace we::config {

std::string regular_file_problem(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  const char* kind = nullptr;
  switch (s.type()) {
    case fs::file_type::regular:
      return {};
    case fs::file_type::not_found:
      return "no such file";
    case fs::file_type::directory:
      kind = "a folder";
      break;
    case fs::file_type::fifo:
      kind = "a FIFO (named pipe)";
      break;
    case fs::file_type::character:
      kind = "a character device";
      break;
    case fs::file_type::block:
      kind = "a block device";
      break;
    case fs::file_type::socket:
      kind = "a socket";
      break;
    default:
      return "cannot look at the file: " + (ec ? ec.message() : std::string("unknown file type"));
  }
  return std::string("is ") + kind + ", not a regular file; expected a regular file";
}

}  // namespace we::config
