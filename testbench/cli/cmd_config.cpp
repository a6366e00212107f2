// `warpengine-sim config list | explain | dump | check | docs`: the parameter table, for people.
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "testbench/cli/app.hpp"

namespace we::cli {

void add_config_commands(CLI::App& app) {
  auto* config = app.add_subcommand("config", "inspect and check architecture configs");
  config->require_subcommand(1);

  config->add_subcommand("list", "every key with its default and unit")->callback([] {
    for (const auto& p : config::param_table())
      fmt::print("{:<38} {:<12} {}\n", p.key, p.default_value, p.description);
  });

  auto key = std::make_shared<std::string>();
  auto* explain = config->add_subcommand("explain", "all that is known of one key: meaning, type, default, range");
  explain->add_option("key", *key, "the key, e.g. ring.bandwidth")->required();
  explain->callback([key] {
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
  auto* check = config->add_subcommand("check", "validate a config; exit 2 with the first error");
  add_config_options(*check, *check_opts);
  check->callback([check_opts] {
    check_opts->resolve();
    const std::size_t sets = check_opts->sets.size();
    // Says what was checked, so a --set that did not reach the check cannot pass for one that did.
    fmt::print("{}{}: ok\n", check_opts->path.empty() ? "defaults" : check_opts->path,
               sets == 0 ? "" : fmt::format(" with {} --set override{}", sets, sets == 1 ? "" : "s"));
  });

  config->add_subcommand("docs", "the parameter table in Markdown (as in the README)")->callback([] {
    fmt::print("{}", config::markdown_table());
  });
}

}  // namespace we::cli
