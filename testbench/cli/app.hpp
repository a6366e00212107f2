// The warpengine-sim command line: subcommands, shared config options, and the error convention
// (a user error is one line on stderr and exit code 2).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "model/config/config.hpp"

namespace we::cli {

constexpr int kExitUserError = 2;

// --config FILE and --set KEY=VALUE, as every command that reads a config takes them.
struct ConfigOptions {
  std::string path;               // empty: the built-in defaults (configs/warpengine.yaml)
  std::vector<std::string> sets;  // applied in order, after the file
  config::Config resolve() const; // throws config::ConfigError
};
void add_config_options(CLI::App& cmd, ConfigOptions& opts);

// The command line as typed, for manifests.
std::string command_line(int argc, char** argv);

void add_config_commands(CLI::App& app);
void add_cost_command(CLI::App& app, int argc, char** argv);
void add_scene_commands(CLI::App& app);
void add_run_command(CLI::App& app, int argc, char** argv);
void add_host_command(CLI::App& app, int argc, char** argv);
void add_render_command(CLI::App& app, int argc, char** argv);

// Parses and runs; returns the process exit code.
int run(int argc, char** argv);

}  // namespace we::cli
