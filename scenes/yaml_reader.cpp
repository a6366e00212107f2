// Loading YAML documents with syntax errors located by file and line.
#include "scenes/yaml_reader.hpp"

#include <fstream>
#include <sstream>

#include "model/config/input_file.hpp"
#include "model/config/yaml_input.hpp"

namespace we::scenes {

YAML::Node load_yaml(const std::string& text, const std::string& origin) {
  try {
    return config::load_document(text, origin);
  } catch (const config::YamlInputError& e) {
    throw SceneError(e.what());
  }
}

YAML::Node load_yaml_file(const std::string& path, const char* what) {
  if (const std::string problem = config::regular_file_problem(path); !problem.empty())
    throw SceneError(fmt::format("{}: cannot open {}: {}", config::shown(path, config::kShownPath), what, problem));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(fmt::format("{}: cannot open {}", config::shown(path, config::kShownPath), what));
  std::ostringstream text;
  text << in.rdbuf();
  return load_yaml(text.str(), path);
}

}  // namespace we::scenes
