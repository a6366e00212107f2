// The warpengine-sim command line: subcommands, shared config options, and the error convention
// (a user error is one line on stderr and exit code 2).
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

// --config FILE, --set KEY=VALUE and --option KEY=NUMBER, as every command that reads a config takes them.
struct ConfigOptions {
  std::string path;                  // empty: the built-in defaults (configs/warpengine.yaml)
  std::vector<std::string> sets;     // applied in order, after the file
  std::vector<std::string> options;  // --option KEY=NUMBER: scene.options.KEY, after the sets
  config::Config resolve() const;    // throws config::ConfigError
};
void add_config_options(CLI::App& cmd, ConfigOptions& opts);
// A subcommand of `app` that reads a config: `name`, its help and the config options.
CLI::App* add_config_command(CLI::App& app, const std::string& name, const std::string& description,
                             ConfigOptions& opts);
// The command line as typed, for manifests.
std::string command_line(int argc, char** argv);
// A command as it was invoked, for its run folder's manifest: the command line as typed and when
// the command began.
struct Invocation {
  std::string command_line;
  std::chrono::steady_clock::time_point start;
};
// The same with its options, a new Options (the config options its member `config`) that the
// command keeps, and run(options, invocation) when it is chosen. Returns both, for the options of
// the command's own.
template <class Options, class Run>
std::pair<CLI::App*, Options*> add_config_command(CLI::App& app, const std::string& name,
                                                  const std::string& description, int argc, char** argv, Run run) {
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = add_config_command(app, name, description, opts->config);
  cmd->callback([opts, argc, argv, run] {
    run(*opts, Invocation{command_line(argc, argv), std::chrono::steady_clock::now()});
  });
  return {cmd, opts.get()};
}

class RunFolder;

// -o,--out DIR of a command that prints its results and writes them into a folder only when asked.
struct OptionalOutput {
  std::string dir;
  const CLI::Option* option = nullptr;  // set by add_optional_output
  // Opens the folder when -o was given, even empty (then refused as RunFolder refuses a path):
  // before any work, so a bad -o costs nothing.
  void open(std::optional<RunFolder>& folder) const;
};
void add_optional_output(CLI::App& cmd, OptionalOutput& out, const std::string& description);

// A camera given on the command line: --eye X,Y,Z with --target X,Y,Z (and --up X,Y,Z, +z by
// default) or --rotation (9 numbers by rows, world to camera: rows the camera's x right, y down, z
// forward), as `render` and `scene truth` take it.
struct PoseOptions {
  std::vector<double> eye, target, up{0, 0, 1}, rotation;
  bool given() const { return !eye.empty(); }
  // Throws std::invalid_argument, one line naming the options, for a rotation that is not one or an
  // up along the view (no roll follows from it: refused, never rolled silently).
  scenes::Pose pose() const;
};
void add_pose_options(CLI::App& cmd, PoseOptions& opts);

// The run's output camera (output.resolution, and output.fov or output.intrinsics' fx) as a mesh
// layout plans for it.
scenes::OutputView output_view(const config::Config& cfg);
// The config's scene (scene.name at scene.scale), ray casting on host::worker_threads(cfg) threads;
// a mesh's built-in layout planned for output_view(cfg).
scenes::Scene open_scene(const config::Config& cfg);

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
