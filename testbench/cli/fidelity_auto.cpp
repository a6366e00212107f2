// Calibration runs of `sim.fidelity: auto` and the choice among them.
#include "testbench/cli/fidelity_auto.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testbench/cli/run_folder.hpp"

extern char** environ;

namespace we::cli {
namespace fs = std::filesystem;
namespace {

// Runs `argv`, its output into `log`; returns the exit code (-1 if it did not exit).
int spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&io, 1, 2);
  posix_spawn_file_actions_addopen(&io, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &io, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string last_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line, last;
  while (std::getline(in, line, '\n')) {
    const auto cr = line.find_last_of('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

// The frame_time_ms column of a run folder's stats.csv.
std::vector<double> frame_times_ms(const fs::path& stats) {
  std::ifstream in(stats);
  std::string line;
  std::getline(in, line);
  std::vector<double> t;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string frame, ms;
    std::getline(row, frame, ',');
    std::getline(row, ms, ',');
    t.push_back(std::stod(ms));
  }
  return t;
}

// A temporary folder, removed with everything in it.
struct Scratch {
  fs::path path;
  Scratch() {
    std::string tmpl = (fs::temp_directory_path() / "warpengine-auto-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("sim.fidelity auto: cannot create a temporary folder");
    path = tmpl;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

std::size_t cheapest_within(const std::vector<std::pair<std::string, double>>& errors, double bound_pct) {
  for (std::size_t i = 0; i < errors.size(); ++i)
    if (errors[i].second <= bound_pct) return i;
  return errors.size() - 1;
}

std::string FidelityChoice::manifest_fields(double bound_pct) const {
  std::string all;
  for (const auto& [name, err] : errors) all += fmt::format("{}\"{}\": {:.6f}", all.empty() ? "" : ", ", name, err);
  return fmt::format(
      "  \"fidelity_auto_choice\": {},\n  \"fidelity_auto_error_pct\": {:.6f},\n  \"fidelity_auto_bound_pct\": {:.6f},\n"
      "  \"fidelity_auto_calibration_frames\": {},\n  \"fidelity_auto_errors_pct\": {{{}}},\n"
      "  \"fidelity_auto_calibration_s\": {:.3f},\n",
      json_quote(fidelity), error_pct, bound_pct, frames, all, wall_s);
}

FidelityChoice choose_fidelity(const config::Config& cfg, const std::string& exe) {
  const auto start = std::chrono::steady_clock::now();
  const long long path_frames = cfg.integer("sim.frames");
  const int frames = path_frames == 0 ? kCalibrationFrames : static_cast<int>(std::min<long long>(kCalibrationFrames, path_frames));
  const std::string detail = cfg.choice("sim.detail") == "image" ? "counts" : cfg.choice("sim.detail");
  Scratch tmp;
  const fs::path config = tmp.path / "config.yaml";
  std::ofstream(config) << cfg.to_yaml();

  const std::vector<std::string> order = {"analytic", "lt", "at"};  // cheapest first
  std::vector<std::vector<double>> times;
  for (const auto& f : order) {
    const fs::path out = tmp.path / f;
    const fs::path log = tmp.path / (f + ".log");
    const int rc = spawn({exe, "run", "--config", config.string(), "--set", "sim.fidelity=" + f, "--set",
                          fmt::format("sim.frames={}", frames), "--set", "sim.detail=" + detail, "--set", "sim.trace=false",
                          "--no-truth", "-o", out.string()},
                         log);
    if (rc != 0)
      throw std::runtime_error(fmt::format("sim.fidelity auto: the {} calibration run failed (exit {}): {}", f, rc, last_line(log)));
    times.push_back(frame_times_ms(out / "stats.csv"));
  }
  FidelityChoice c;
  const auto& ref = times.back();
  c.frames = static_cast<int>(ref.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    double worst = 0;
    for (std::size_t k = 0; k < ref.size() && k < times[i].size(); ++k)
      if (ref[k] > 0) worst = std::max(worst, 100 * std::abs(times[i][k] - ref[k]) / ref[k]);
    c.errors.emplace_back(order[i], worst);
  }
  const std::size_t pick = cheapest_within(c.errors, cfg.real("sim.auto_bound"));
  c.fidelity = c.errors[pick].first;
  c.error_pct = c.errors[pick].second;
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
}

}  // namespace we::cli
