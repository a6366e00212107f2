// The one error type of scenes/: a bad depth image, scene file or import, named by file (and line).
#pragma once

#include <stdexcept>

namespace we::scenes {

// The message is one line: "file[:line]: [key: ]what is wrong[; expected ...]".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace we::scenes
