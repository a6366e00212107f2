// `warpengine-sim config list | explain | dump | check | values | docs`: the parameter table, for
// people, and the checks and columns a sweep asks of many configs at once.
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "testbench/cli/app.hpp"
#include "testbench/cli/run_folder.hpp"

namespace we::cli {
namespace {

using nlohmann::ordered_json;

// A resolved config as a sweep's table has it: every key's value, a quantity's in its base unit
// under "KEY[unit]" beside its text form under "KEY", and each scene option set.
ordered_json config_columns(const config::Config& c) {
  ordered_json j = ordered_json::object();
  for (const auto& p : config::param_table()) {
    const std::string key(p.key);
    switch (p.type) {
      case config::ParamType::integer:
        j[key] = c.integer(key);
        break;
      case config::ParamType::boolean:
        j[key] = c.flag(key);
        break;
      case config::ParamType::real:
        if (p.dim != config::Dimension::none) {
          j[fmt::format("{}[{}]", key, config::base_unit(p.dim))] = c.real(key);
          j[key] = c.value_text(key);
        } else {
          j[key] = c.real(key);
        }
        break;
      default:
        j[key] = c.value_text(key);
    }
  }
  for (const auto& [name, v] : c.scene_options()) j["scene.options." + name] = v;  // the table's KEY
  return j;
}

// `config check --each FILE`: every point of a sweep (a JSON list of {point, config, set}) checked
// before any runs; the first bad one is one line naming it, and the config's error names the key.
void check_each(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(fmt::format("--each {}: cannot open", file));
  ordered_json points;
  try {
    points = ordered_json::parse(in);
  } catch (const ordered_json::exception& e) {
    throw std::invalid_argument(fmt::format("--each {}: expected a JSON list of points ({})", file, e.what()));
  }
  if (!points.is_array()) throw std::invalid_argument(fmt::format("--each {}: expected a JSON list of points", file));
  for (const auto& p : points) {
    ConfigOptions o;
    o.path = p.value("config", std::string());
    o.sets = p.value("set", std::vector<std::string>());
    try {
      o.resolve();
    } catch (const std::exception& e) {
      throw config::ConfigError(fmt::format("point '{}': {}", p.value("point", std::string("?")), e.what()));
    }
  }
  fmt::print("{} points: ok\n", points.size());
}

}  // namespace

void add_config_commands(CLI::App& app) {
  auto* config = app.add_subcommand("config", "inspect and check architecture configs");
  config->require_subcommand(1);

  config->add_subcommand("list", "every key with its default and unit")->callback([] {
    for (const auto& p : config::param_table()) {
      fmt::print("{:<38} {:<12} {}\n", p.key, p.default_value, p.description);
      if (p.key == "scene.scale")
        fmt::print("{:<38} {:<12} {}\n", "scene.options.KEY", "(none)", "an option of the scene (--option KEY=NUMBER)");
    }
  });

  auto key = std::make_shared<std::string>();
  auto* explain = config->add_subcommand("explain", "all that is known of one key: meaning, type, default, range");
  explain->add_option("key", *key, "the key, e.g. ring.bandwidth")->required();
  explain->callback([key] {
    if (key->rfind("scene.options.", 0) == 0) {  // a family of keys, not in the table
      fmt::print(
          "{}\n  an option of the scene (scene.name): a generator's, a mesh's or a sequence's; each scene "
          "checks its own (scenes/README.md)\n  type:    number\n  default: (none: the scene's own)\n  also:    "
          "--option {}=NUMBER\n",
          *key, key->substr(14));
      return;
    }
    const auto* p = config::find_param(*key);
    if (!p) {
      config::Config probe;
      probe.set(*key + "=");  // throws the unknown-key error with its suggestions
    }
    fmt::print("{}", config::explain(*p));
  });

  auto dump_opts = std::make_shared<ConfigOptions>();
  auto* dump = config->add_subcommand("dump", "the fully resolved config as YAML (defaults, file, then --set)");
  add_config_options(*dump, *dump_opts);
  dump->callback([dump_opts] { fmt::print("{}", dump_opts->resolve().to_yaml()); });

  auto check_opts = std::make_shared<ConfigOptions>();
  auto each = std::make_shared<std::string>();
  auto* check = config->add_subcommand("check", "validate a config; exit 2 with the first error");
  add_config_options(*check, *check_opts);
  check->add_option("--each", *each,
                    "check every point of a JSON list [{point, config, set: [KEY=VALUE...]}] instead "
                    "(what scripts/sweep does before running any)");
  check->callback([check_opts, each] {
    if (!each->empty()) return check_each(*each);
    check_opts->resolve();
    const std::size_t sets = check_opts->sets.size();
    // Says what was checked, so a --set that did not reach the check cannot pass for one that did.
    fmt::print("{}{}: ok\n", check_opts->path.empty() ? "defaults" : check_opts->path,
               sets == 0 ? "" : fmt::format(" with {} --set override{}", sets, sets == 1 ? "" : "s"));
  });

  auto files = std::make_shared<std::vector<std::string>>();
  auto* values = config->add_subcommand("values",
                                        "each config file's resolved values as a JSON line: a quantity "
                                        "in its base unit as \"KEY[unit]\" and as text as \"KEY\"");
  values->add_option("files", *files, "config files (a run folder's config.yaml)")->required();
  values->callback([files] {
    for (const auto& f : *files) fmt::print("{}", json_text(config_columns(config::Config::load(f)), -1));
  });

  config->add_subcommand("docs", "the parameter table in Markdown (as in docs/configuration.md)")->callback([] {
    fmt::print("{}", config::markdown_table());
  });
}

}  // namespace we::cli
