// `warpengine-sim cost`: the paper's closed forms evaluated for a config, printed and optionally saved.
#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "model/cost/cost.hpp"
#include "testbench/cli/app.hpp"
#include "testbench/cli/run_folder.hpp"

namespace we::cli {

namespace {

struct CostOptions {
  ConfigOptions config;
  double tiles = 22000;
  bool json = false;
  OptionalOutput out;
};

void run_cost(const CostOptions& opts, const Invocation& invocation) {
  std::optional<RunFolder> folder;
  opts.out.open(folder);
  const config::Config cfg = opts.config.resolve();
  const auto report = cost::cost_report(cfg, opts.tiles);
  const std::string text = cost::to_text(report);
  const std::string json = json_text(cost::to_json(report));
  fmt::print("{}", opts.json ? json : text);
  if (!folder) return;
  folder->write("cost.txt", text);
  folder->write("cost.json", json);
  fmt::print(stderr, "warpengine-sim: wrote {}\n",
             finish(*folder, cfg, invocation.command_line, invocation.start).string());
}

}  // namespace

void add_cost_command(CLI::App& app, int argc, char** argv) {
  auto [cmd, opts] = add_config_command<CostOptions>(app, "cost",
                                                     "the paper's closed forms for a config: warp rate, warpbuffer "
                                                     "bandwidth, tiles a frame each link carries, ideal frame rate",
                                                     argc, argv, run_cost);
  cmd->add_option("--tiles", opts->tiles, "tiles a frame for the frame-rate rows (the paper's OC HDTV Eurotown: 22000)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", opts->json, "print JSON instead of the tables");
  add_optional_output(*cmd, opts->out, "also write cost.json, cost.txt, config.yaml and manifest.json here");
}

}  // namespace we::cli
