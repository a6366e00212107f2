// `warpengine-sim host`: the host alone along a path, no engine: the paper's section 3.1 table
// (selected tiles, overlap, error) and appendix 1's communication table, for each selection mode.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <sstream>

#include "host/host_model.hpp"
#include "scenes/scene.hpp"
#include "testbench/cli/app.hpp"
#include "testbench/cli/run_folder.hpp"

namespace we::cli {
namespace {

struct ModeFigures {
  std::string mode;
  double selected = 0, tiles_per_pixel = 0, overlap = 0, error = 0;
  double host_mean = 0, host_max = 0, peer_mean = 0, peer_max = 0;
};

struct HostOptions {
  ConfigOptions config;
  std::vector<std::string> modes = {"vfc", "vfcts", "oc"};
  OptionalOutput out;
};

// A line on stderr once the frames take more than 2 s, rewritten frame by frame.
struct Progress {
  std::chrono::steady_clock::time_point start;
  std::size_t total = 0, done = 0;
  void frame(const std::string& mode) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (s > 2) std::fprintf(stderr, "\rwarpengine-sim: %s frame %zu/%zu, %.0f s  ", mode.c_str(), ++done, total, s);
  }
};

// The host in mode `m` along the path: a row of host.csv a frame, and the means and maxima.
ModeFigures plan_path(const config::Config& base, const scenes::Scene& scene, const std::vector<ibrw::Camera>& cameras,
                      const std::string& m, std::string& csv, Progress& progress) {
  config::Config cfg = base;
  cfg.set("host.mode=" + m);
  host::HostModel host(cfg, scene);
  ModeFigures f;
  f.mode = m;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const host::HostFigures h = host.plan(cameras[k], static_cast<int>(k), host::PlanDetail::counted()).figures;
    csv +=
        fmt::format("{},{},{},{},{:.6f},{},{:.6f},{:.4f},{},{},{}\n", m, k, h.selected_tiles, h.selected_primitives,
                    h.tiles_per_pixel, h.binned, h.overlap, h.error_percent, h.host_tiles, h.peer_tiles, h.cache_hits);
    f.selected += double(h.selected_tiles);
    f.tiles_per_pixel += h.tiles_per_pixel;
    f.overlap += h.overlap;
    f.error += h.error_percent;
    f.host_mean += double(h.host_tiles);
    f.peer_mean += double(h.peer_tiles);
    f.host_max = std::max(f.host_max, double(h.host_tiles));
    f.peer_max = std::max(f.peer_max, double(h.peer_tiles));
    progress.frame(m);
  }
  const double n = cameras.empty() ? 1.0 : double(cameras.size());
  f.selected /= n, f.tiles_per_pixel /= n, f.overlap /= n, f.error /= n, f.host_mean /= n, f.peer_mean /= n;
  return f;
}

// The efficiency and communication tables, after a line saying what was run.
std::string host_tables(const config::Config& base, std::size_t frames, const std::vector<ModeFigures>& table) {
  std::string text =
      fmt::format("{} along '{}', {} frames, {}x{} output, {}x{}-pixel regions, {} nodes ({} allocation)\n\n",
                  base.text("scene.name"), base.text("scene.path"), frames, base.resolution("output.resolution").width,
                  base.resolution("output.resolution").height, base.integer("region.width"),
                  base.integer("region.height"), base.integer("nodes"), base.choice("host.allocation"));
  text += "Efficiency (paper 3.1; means over the path)\n";
  text +=
      fmt::format("  {:<8} {:>12} {:>14} {:>9} {:>10}\n", "mode", "sel. tiles", "tiles/pixel", "overlap", "error %");
  for (const auto& f : table)
    text += fmt::format("  {:<8} {:>12.0f} {:>14.4f} {:>9.3f} {:>10.2f}\n", f.mode, f.selected, f.tiles_per_pixel,
                        f.overlap, f.error);
  text += fmt::format("\nCommunication (paper appendix 1; tiles a frame, {} cache policy)\n",
                      base.choice("host.cache_policy"));
  text +=
      fmt::format("  {:<8} {:>10} {:>10} {:>11} {:>11}\n", "mode", "host avg", "host max", "nodes avg", "nodes max");
  for (const auto& f : table)
    text += fmt::format("  {:<8} {:>10.0f} {:>10.0f} {:>11.0f} {:>11.0f}\n", f.mode, f.host_mean, f.host_max,
                        f.peer_mean, f.peer_max);
  return text;
}

void run_host(const HostOptions& opts, const Invocation& invocation) {
  std::optional<RunFolder> folder;
  opts.out.open(folder);
  const config::Config base = opts.config.resolve();
  for (const auto& m : opts.modes) {
    config::Config probe = base;
    probe.set("host.mode=" + m);  // an unknown mode is the config's usual one-line error
  }
  const scenes::Scene scene = open_scene(base);
  const std::vector<ibrw::Camera> cameras = host::output_path(base, scene);

  std::string csv =
      "mode,frame,selected_tiles,selected_primitives,tiles_per_pixel,binned,overlap,error_pct,host_tiles,"
      "peer_tiles,cache_hits\n";
  std::vector<ModeFigures> table;
  Progress progress{invocation.start, cameras.size() * opts.modes.size()};
  for (const auto& m : opts.modes) table.push_back(plan_path(base, scene, cameras, m, csv, progress));
  if (progress.done) std::fprintf(stderr, "\n");

  const std::string text = host_tables(base, cameras.size(), table);
  fmt::print("{}", text);
  if (!folder) return;
  folder->write("host.txt", text);
  folder->write("host.csv", csv);
  fmt::print(stderr, "warpengine-sim: wrote {}\n",
             finish(*folder, base, invocation.command_line, invocation.start).string());
}

}  // namespace

void add_host_command(CLI::App& app, int argc, char** argv) {
  auto [cmd, opts] = add_config_command<HostOptions>(app, "host",
                                                     "the host alone along the scene's path: the paper's efficiency "
                                                     "table (section 3.1) and communication table (appendix 1) for "
                                                     "each selection mode",
                                                     argc, argv, run_host);
  cmd->add_option("--modes", opts->modes, "selection modes to compare")->delimiter(',')->capture_default_str();
  add_optional_output(*cmd, opts->out, "also write host.csv (a row a frame and mode), config.yaml, manifest.json here");
}

}  // namespace we::cli
