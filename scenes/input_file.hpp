// The scene readers' check before they open an input file (config::regular_file_problem), as a
// SceneError.
#pragma once

#include <string>

#include "model/config/input_file.hpp"
#include "scenes/error.hpp"

namespace we::scenes {

// Throws SceneError "path: <regular_file_problem>" unless `path` is a regular file.
inline void require_regular_file(const std::string& path) {
  if (std::string what = config::regular_file_problem(path); !what.empty()) throw SceneError(path + ": " + what);
}

}  // namespace we::scenes
