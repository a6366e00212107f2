// The check every reader makes before it opens an input file: a FIFO blocks the open (or the read)
// until something writes to it, a device streams forever, so only a regular file is read. Here, on
// the lowest floor, so the config reader and the scene readers (scenes/input_file.hpp) share it.
// (Its body is in the .cpp: <filesystem> here would bring std::quoted to every includer by ADL.)
#pragma once

#include <string>

namespace we::config {

// What keeps `path` from being read as an input file ("no such file", "is a FIFO (named pipe), not
// a regular file; expected a regular file", ...), or empty when it is a regular file. Looks at the
// file's type only (stat, through symbolic links): it never opens the file.
std::string regular_file_problem(const std::string& path);

}  // namespace we::config
