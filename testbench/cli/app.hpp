// The warpengine-sim command line: subcommands, shared config options, and the error convention
// (a user error is one line on stderr and exit code 2).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "model/config/config.hpp"
#include "scenes/scene.hpp"

namespace we::cli {

constexpr int kExitUserError = 2;
constexpr int kExitInterrupted = 130;  // the shell's 128 + SIGINT

// A run stopped by SIGINT; what() says what it did not finish. run() prints it and exits 130.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// While one lives, the first SIGINT only asks the work to stop at its next check (interrupted());
// a second, like SIGTERM and SIGHUP at any time, removes the staging folder and ends the process.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};
bool interrupted();

// --config FILE and --set KEY=VALUE, as every command that reads a config takes them.
struct ConfigOptions {
  std::string path;               // empty: the built-in defaults (configs/warpengine.yaml)
  std::vector<std::string> sets;  // applied in order, after the file
  config::Config resolve() const; // throws config::ConfigError
};
void add_config_options(CLI::App& cmd, ConfigOptions& opts);

// The config's scene (scene.name at scene.scale), ray casting on host::worker_threads(cfg) threads.
scenes::Scene open_scene(const config::Config& cfg);
// Refuses up front to judge frames of a scene that has no ground truth (images only: RGB-D frames,
// EXR files), rather than after rendering them; `--no-truth` renders it.
void require_ground_truth(const scenes::Scene& scene, const config::Config& cfg);

// The command line as typed, for manifests.
std::string command_line(int argc, char** argv);

void add_config_commands(CLI::App& app);
void add_cost_command(CLI::App& app, int argc, char** argv);
void add_scene_commands(CLI::App& app, int argc, char** argv);
void add_run_command(CLI::App& app, int argc, char** argv);
void add_stats_command(CLI::App& app);
void add_host_command(CLI::App& app, int argc, char** argv);
void add_render_command(CLI::App& app, int argc, char** argv);

// Parses and runs; returns the process exit code.
int run(int argc, char** argv);

}  // namespace we::cli
