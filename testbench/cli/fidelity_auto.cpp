// Calibration runs of `sim.fidelity: auto` and the choice among them.
#include "testbench/cli/fidelity_auto.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "testbench/cli/run_folder.hpp"
#include "testbench/cli/spawn.hpp"

namespace we::cli {
namespace fs = std::filesystem;
namespace {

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

nlohmann::ordered_json FidelityChoice::manifest_fields(double bound_pct) const {
  const auto rounded = [](double x, double unit) { return std::round(x / unit) * unit; };
  nlohmann::ordered_json all = nlohmann::ordered_json::object();
  for (const auto& [name, err] : errors) all[name] = rounded(err, 1e-6);
  return {{"fidelity_auto_choice", fidelity},
          {"fidelity_auto_error_pct", rounded(error_pct, 1e-6)},
          {"fidelity_auto_bound_pct", rounded(bound_pct, 1e-6)},
          {"fidelity_auto_calibration_frames", frames},
          {"fidelity_auto_errors_pct", all},
          {"fidelity_auto_calibration_s", rounded(wall_s, 1e-3)}};
}

FidelityChoice choose_fidelity(const config::Config& cfg, const std::string& exe) {
  const auto start = std::chrono::steady_clock::now();
  const long long path_frames = cfg.integer("sim.frames");
  const int frames =
      path_frames == 0 ? kCalibrationFrames : static_cast<int>(std::min<long long>(kCalibrationFrames, path_frames));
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
                          fmt::format("sim.frames={}", frames), "--set", "sim.detail=" + detail, "--set",
                          "sim.trace=false", "--no-truth", "-o", out.string()},
                         log);
    if (rc != 0)
      throw std::runtime_error(
          fmt::format("sim.fidelity auto: the {} calibration run failed (exit {}): {}", f, rc, last_line(log)));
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
