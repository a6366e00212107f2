// Closed forms of the paper, and their table for `warpengine-sim cost`.
#include "model/cost/cost.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "model/config/derived.hpp"

namespace we::cost {

// The paper's 1.2 tables assume 2 samples a pixel and, for bandwidth, 16 subsamples a sample.
constexpr double kSamplesPerPixel = 2;
constexpr double kTableSubsamples = 16;

const std::vector<OutputFormat>& output_formats() {
  static const std::vector<OutputFormat> formats = {
      {"VGA", 720, 486, 0.3}, {"XVGA", 1280, 1024, 1.0}, {"HDTV", 2000, 1000, 2.0}};
  return formats;
}

double warps_per_second(double pixels, double samples_per_pixel, double rate_hz) {
  return pixels * samples_per_pixel * rate_hz;
}

double warpbuffer_bytes_per_second(double pixels, double samples_per_pixel, double subsamples_per_sample,
                                   double access_bytes, double rate_hz) {
  return warps_per_second(pixels, samples_per_pixel, rate_hz) * subsamples_per_sample * access_bytes;
}

double tiles_per_frame(double bandwidth_bytes_per_s, double tile_bytes, double rate_hz) {
  return bandwidth_bytes_per_s / (tile_bytes * rate_hz);
}

double tile_cycles(double subsamples_per_sample, double warp_cycles, double output_cycles) {
  return warp_cycles + subsamples_per_sample * output_cycles;
}

double ideal_frame_rate(double tiles, double cycles_per_tile, int nodes, double clock_hz) {
  return clock_hz / (tiles * cycles_per_tile / nodes);
}

CostReport cost_report(const config::Config& cfg, double tiles) {
  CostReport r;
  const double access = cfg.real("warpbuffer.access_bytes");
  for (const auto& f : output_formats()) {
    const double exact = static_cast<double>(f.width) * f.height;
    const double paper = f.paper_mpix * 1e6;
    r.warping.push_back({f.name, f.paper_mpix, exact / 1e6, warps_per_second(paper, kSamplesPerPixel, 30) / 1e6,
                         warps_per_second(paper, kSamplesPerPixel, 60) / 1e6,
                         warpbuffer_bytes_per_second(paper, kSamplesPerPixel, kTableSubsamples, access, 30) / 1e9,
                         warpbuffer_bytes_per_second(paper, kSamplesPerPixel, kTableSubsamples, access, 60) / 1e9,
                         warps_per_second(exact, kSamplesPerPixel, 30) / 1e6,
                         warpbuffer_bytes_per_second(exact, kSamplesPerPixel, kTableSubsamples, access, 30) / 1e9});
  }

  r.tile_bytes = config::tile_bytes(cfg);
  r.rate_hz = cfg.real("output.rate");
  auto link = [&](std::string name, double bw) {
    r.links.push_back({std::move(name), bw, tiles_per_frame(bw, r.tile_bytes, 30),
                       tiles_per_frame(bw, r.tile_bytes, 60), tiles_per_frame(bw, r.tile_bytes, r.rate_hz)});
  };
  link("AGP (config)", cfg.real("agp.bandwidth"));
  link("AGP 2x", 533e6);
  link("AGP 4x", 1066e6);
  const double chips = static_cast<double>(cfg.integer("tile_cache.chips"));
  link(fmt::format("tile cache ({} chip{}, {:g}% for tiles)", chips, chips > 1 ? "s" : "",
                   100 * (1 - cfg.real("tile_cache.instruction_share"))),
       config::tile_cache_tile_bandwidth(cfg));
  link("ring link (config)", cfg.real("ring.bandwidth"));
  link("ring 8 Gb/s", 1e9);
  link("ring 64 Gb/s", 8e9);

  r.subsamples_per_sample = cfg.real("warp_array.subsamples");
  r.cycles_per_tile = tile_cycles(r.subsamples_per_sample, static_cast<double>(cfg.integer("warp_array.warp_cycles")),
                                  static_cast<double>(cfg.integer("warp_array.output_cycles")));
  r.clock_hz = cfg.real("warp_array.clock");
  r.tiles = tiles;
  std::vector<int> nodes = {4, 9, 16, 32};
  const int configured = static_cast<int>(cfg.integer("nodes"));
  if (std::find(nodes.begin(), nodes.end(), configured) == nodes.end()) nodes.push_back(configured);
  std::sort(nodes.begin(), nodes.end());
  for (int n : nodes) r.frame_rates.push_back({n, ideal_frame_rate(tiles, r.cycles_per_tile, n, r.clock_hz)});
  return r;
}

std::string to_text(const CostReport& r) {
  std::string s =
      "Warping cost (paper 1.2: 2 samples a pixel; 16 subsamples a sample at the configured bytes an access)\n";
  s +=
      fmt::format("  {:<6} {:>10} {:>10} {:>12} {:>12} {:>10} {:>10}   {:>14} {:>13}\n", "format", "Mpix", "exact Mpix",
                  "MWarps/s@30", "MWarps/s@60", "GB/s@30", "GB/s@60", "exact MWarps@30", "exact GB/s@30");
  for (const auto& w : r.warping)
    s += fmt::format("  {:<6} {:>10.1f} {:>10.3f} {:>12.1f} {:>12.1f} {:>10.2f} {:>10.2f}   {:>14.1f} {:>13.2f}\n",
                     w.format, w.paper_mpix, w.exact_mpix, w.mwarps_30, w.mwarps_60, w.gbytes_30, w.gbytes_60,
                     w.exact_mwarps_30, w.exact_gbytes_30);
  s += fmt::format("\nTiles a frame each link carries (paper 3.2; a tile is {:g} B; Ktiles = 1024 tiles)\n",
                   r.tile_bytes);
  s += fmt::format("  {:<36} {:>12} {:>13} {:>13} {:>13}\n", "link", "MB/s", "Ktiles@30Hz", "Ktiles@60Hz",
                   fmt::format("Ktiles@{:g}Hz", r.rate_hz));
  for (const auto& l : r.links)
    s += fmt::format("  {:<36} {:>12.1f} {:>13.2f} {:>13.2f} {:>13.2f}\n", l.link, l.bandwidth_bytes_per_s / 1e6,
                     l.tiles_at_30_hz / 1024, l.tiles_at_60_hz / 1024, l.tiles_at_rate / 1024);
  s += fmt::format(
      "\nFrame rate of the warp-array cycle model (paper 3.3): {:g} tiles at {:g} cycles a tile (n = {:g}), "
      "{:g} MHz, perfect balance\n",
      r.tiles, r.cycles_per_tile, r.subsamples_per_sample, r.clock_hz / 1e6);
  s += fmt::format("  {:>6} {:>10}\n", "nodes", "fps");
  for (const auto& f : r.frame_rates) s += fmt::format("  {:>6} {:>10.1f}\n", f.nodes, f.fps);
  return s;
}

nlohmann::ordered_json to_json(const CostReport& r) {
  using nlohmann::ordered_json;
  ordered_json warping = ordered_json::array(), links = ordered_json::array(), rates = ordered_json::array();
  for (const auto& w : r.warping)
    warping.push_back({{"format", w.format},
                       {"paper_mpix", w.paper_mpix},
                       {"exact_mpix", w.exact_mpix},
                       {"mwarps_per_s_30hz", w.mwarps_30},
                       {"mwarps_per_s_60hz", w.mwarps_60},
                       {"warpbuffer_gb_per_s_30hz", w.gbytes_30},
                       {"warpbuffer_gb_per_s_60hz", w.gbytes_60}});
  for (const auto& l : r.links)
    links.push_back({{"link", l.link},
                     {"bandwidth_bytes_per_s", l.bandwidth_bytes_per_s},
                     {"tiles_per_frame_30hz", l.tiles_at_30_hz},
                     {"tiles_per_frame_60hz", l.tiles_at_60_hz},
                     {"tiles_per_frame_at_rate", l.tiles_at_rate}});
  for (const auto& f : r.frame_rates) rates.push_back({{"nodes", f.nodes}, {"fps", f.fps}});
  return {{"warping", warping},
          {"tile_bytes", r.tile_bytes},
          {"links", links},
          {"rate_hz", r.rate_hz},
          {"cycles_per_tile", r.cycles_per_tile},
          {"subsamples_per_sample", r.subsamples_per_sample},
          {"clock_hz", r.clock_hz},
          {"tiles", r.tiles},
          {"frame_rates", rates}};
}

}  // namespace we::cost
