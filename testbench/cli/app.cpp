// Top of the command line: builds the subcommands and turns every user error into one line, exit 2.
#include "testbench/cli/app.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>

#include "host/host_model.hpp"
#include "model/config/derived.hpp"
#include "model/config/quoting.hpp"
#include "scenes/yaml_reader.hpp"
#include "testbench/cli/build_info.hpp"
#include "testbench/cli/run_folder.hpp"

namespace we::cli {

config::Config ConfigOptions::resolve() const {
  config::Config c = path.empty() ? config::Config() : config::Config::load(path);
  for (const auto& s : sets) c.set(s);
  for (const auto& o : options) c.set("scene.options." + o);
  c.validate();
  return c;
}

void add_config_options(CLI::App& cmd, ConfigOptions& opts) {
  cmd.add_option("-c,--config", opts.path, "architecture config (YAML); default: the paper's defaults");
  cmd.add_option("--set", opts.sets, "override one key, KEY=VALUE (repeatable), e.g. --set ring.bandwidth='16 Gb/s'")
      ->take_all();
  cmd.add_option("--option", opts.options,
                 "a scene option, KEY=NUMBER (repeatable; sets scene.options.KEY), e.g. --option y_up=1")
      ->take_all();
}

CLI::App* add_config_command(CLI::App& app, const std::string& name, const std::string& description,
                             ConfigOptions& opts) {
  auto* cmd = app.add_subcommand(name, description);
  add_config_options(*cmd, opts);
  return cmd;
}

void OptionalOutput::open(std::optional<RunFolder>& folder) const {
  if (option->count()) folder.emplace(dir);
}

void add_optional_output(CLI::App& cmd, OptionalOutput& out, const std::string& description) {
  out.option = cmd.add_option("-o,--out", out.dir, description);
}

void add_pose_options(CLI::App& cmd, PoseOptions& opts) {
  auto* eye =
      cmd.add_option("--eye", opts.eye, "a camera given directly: its centre X,Y,Z (with --target or --rotation)")
          ->delimiter(',')
          ->expected(3);
  auto* target = cmd.add_option("--target", opts.target, "... the point it looks at, X,Y,Z")
                     ->delimiter(',')
                     ->expected(3)
                     ->needs(eye);
  cmd.add_option("--up", opts.up,
                 "... the direction up in its image, X,Y,Z (default 0,0,1; an OpenCV camera looking "
                 "down +z: 0,-1,0)")
      ->delimiter(',')
      ->expected(3)
      ->needs(target);
  auto* rotation = cmd.add_option("--rotation", opts.rotation,
                                  "... or its whole rotation, 9 numbers by rows, world to "
                                  "camera (rows: camera x right, y down, z forward)")
                       ->delimiter(',')
                       ->expected(9)
                       ->needs(eye)
                       ->excludes(target);
  target->excludes(rotation);
}

scenes::Pose PoseOptions::pose() const {
  const glm::dvec3 c{eye.at(0), eye.at(1), eye.at(2)};
  if (!rotation.empty()) {
    const glm::dmat3 r = scenes::matrix_by_rows(rotation, 3);
    if (const auto why = scenes::rotation_defect(r, 1e-6); !why.empty())
      throw std::invalid_argument(
          fmt::format("--rotation: not a rotation ({}); expected 9 numbers, the rows of an "
                      "orthonormal matrix of determinant 1",
                      why));
    return {c, r};
  }
  if (target.empty()) throw std::invalid_argument("--eye: expected --target (and --up) or --rotation with it");
  const glm::dvec3 t{target[0], target[1], target[2]}, u{up.at(0), up.at(1), up.at(2)};
  const auto r = ibrw::look_at_rotation(t - c, u);
  if (!r)
    throw std::invalid_argument(fmt::format("the camera --eye {:g},{:g},{:g} --target {:g},{:g},{:g}: {}", c.x, c.y,
                                            c.z, t.x, t.y, t.z, ibrw::look_at_defect(t - c, u)));
  return {c, *r};
}

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
volatile std::sig_atomic_t g_graceful = 0;  // an InterruptScope lives

void say(const char* s) { [[maybe_unused]] const auto n = ::write(2, s, std::strlen(s)); }

// SIGTERM (what Slurm sends at a time-out), SIGHUP, and SIGINT outside an InterruptScope or a
// second time: the staging folder is removed (async-signal-safe), then the signal's default action
// ends the process. A first SIGINT inside a scope only asks the work to stop.
// 0: no handler has started removing the staging folder; 1: one is removing it; 2: it is removed.
// A lock-free atomic, so its use in a handler is async-signal-safe.
std::atomic<int> g_cleanup{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  if (sig == SIGINT && g_graceful && !g_interrupted) {
    g_interrupted = 1;
    return;
  }
  int none = 0;
  if (g_cleanup.compare_exchange_strong(none, 1)) {
    if (const char* target = remove_staging_in_signal_handler()) {
      say(sig == SIGTERM  ? "\nwarpengine-sim: terminated (SIGTERM): "
          : sig == SIGHUP ? "\nwarpengine-sim: hung up (SIGHUP): "
                          : "\nwarpengine-sim: interrupted again (SIGINT): ");
      say(target);
      say(" not written, its temporary folder removed\n");
    }
    g_cleanup.store(2);
  } else {
    // A second signal, taken by another thread while the first handler still removes the folder:
    // the process ends only once that is done (this thread's own handler cannot be the one waited
    // for: the handler runs with the three signals blocked).
    const timespec a_millisecond{0, 1000000};
    while (g_cleanup.load() == 1) ::nanosleep(&a_millisecond, nullptr);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&sa.sa_mask, sig);  // no handler interrupts its own thread's
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}
}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted = 0;
  g_graceful = 1;
}

InterruptScope::~InterruptScope() { g_graceful = 0; }

bool interrupted() { return g_interrupted != 0; }

scenes::OutputView output_view(const config::Config& cfg) {
  const auto res = cfg.resolution("output.resolution");
  scenes::OutputView v{res.width, res.height, cfg.real("output.fov")};
  if (const auto k = config::output_intrinsics(cfg)) v.fov_deg = 2 * std::atan(0.5 * res.width / (*k)[0]) * 180 / M_PI;
  return v;
}

scenes::Scene open_scene(const config::Config& cfg) {
  // A mesh's built-in layout plans for the run's output camera, not the scene's default one.
  scenes::Scene scene =
      scenes::Scene::open(cfg.text("scene.name"), cfg.real("scene.scale"), cfg.scene_options(), output_view(cfg));
  scene.set_threads(host::worker_threads(cfg));
  return scene;
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.find_first_of(" \t'\"") != std::string::npos) a = "'" + a + "'";
    s += (i ? " " : "") + a;
  }
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{
      "warpengine-sim: a SystemC/TLM model of the WarpEngine, a sort-first parallel architecture for "
      "image-based rendering by warping"};
  app.require_subcommand(1);
  const auto& b = build_info();
  app.set_version_flag("--version",
                       fmt::format("warpengine-sim {} ({}), SystemC {}, {} C++{}, {}", b.version, b.git_revision,
                                   b.systemc_version, b.compiler, b.cxx_standard, b.build_type));
  // What a run's manifest records of the build, for a sweep to tell its own runs from another build's.
  app.add_subcommand("build-info", "the build as JSON: version, git revision, sim_hash (the executable's content hash)")
      ->callback([] { fmt::print("{}", json_text(build_json())); });
  add_config_commands(app);
  add_cost_command(app, argc, argv);
  add_scene_commands(app, argc, argv);
  add_run_command(app, argc, argv);
  add_stats_command(app);
  add_host_command(app, argc, argv);
  add_render_command(app, argc, argv);
  install_signal_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "warpengine-sim: error: %s (see --help)\n", e.what());
    return kExitUserError;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "warpengine-sim: interrupted: %s\n", e.what());
    return kExitInterrupted;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "warpengine-sim: error: %s\n", e.what());
    return kExitUserError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warpengine-sim: error: %s\n", e.what());
    return kExitUserError;
  }
  return 0;
}

}  // namespace we::cli
