// One YAML document as the config and scene readers take it, with what yaml-cpp lets through
// silently refused: a NUL byte, a second document (yaml-cpp's Load reads the first and drops the
// rest), a key given twice in one map (yaml-cpp keeps both; a reader would take one of them), and
// aliases that expand past the file's own size.
#pragma once

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

namespace we::config {

// "origin:line: [key: ]what"; each reader rethrows it as its own error.
class YamlInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The document in `text` (a null node for an empty text); `origin` names it in errors.
YAML::Node load_document(const std::string& text, const std::string& origin);

}  // namespace we::config
