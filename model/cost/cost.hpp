// The paper's closed forms (sections 1.2, 3.2, 3.3): what warping costs, what each link carries in a
// frame, and the frame rate the warp-array cycle model allows. Pure functions of the config.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/config/config.hpp"

namespace we::cost {

// An output format as the paper's section 1.2 tables quote it: megapixels rounded (VGA "0.3 Mpix").
struct OutputFormat {
  const char* name;
  int width;
  int height;
  double paper_mpix;
};
const std::vector<OutputFormat>& output_formats();

// Samples warped a second: pixels x samples_per_pixel x frame rate.
double warps_per_second(double pixels, double samples_per_pixel, double rate_hz);

// Warpbuffer bytes a second: warps/s x subsamples a sample x bytes accessed a subsample.
double warpbuffer_bytes_per_second(double pixels, double samples_per_pixel, double subsamples_per_sample,
                                   double access_bytes, double rate_hz);

// Tiles a link moves in one frame: usable bandwidth / (tile bytes x frame rate).
double tiles_per_frame(double bandwidth_bytes_per_s, double tile_bytes, double rate_hz);

// Warp-array cycles for a tile of n subsamples a sample on average: warp_cycles + n x output_cycles
// (paper 3.3); a given tile's, which the engine and the host use, is contract::TileCycles.
double tile_cycles(double subsamples_per_sample, double warp_cycles, double output_cycles);

// Frames a second when `tiles` tiles of `cycles_per_tile` are shared perfectly over `nodes` nodes.
double ideal_frame_rate(double tiles, double cycles_per_tile, int nodes, double clock_hz);

struct LinkBudget {
  std::string link;
  double bandwidth_bytes_per_s;  // usable by tiles
  double tiles_at_30_hz;
  double tiles_at_60_hz;
  double tiles_at_rate;  // at the config's output.rate
};

struct CostReport {
  struct Warping {
    std::string format;
    double paper_mpix, exact_mpix;
    double mwarps_30, mwarps_60;              // paper's megapixels
    double gbytes_30, gbytes_60;              // paper's megapixels, 16 subsamples a sample
    double exact_mwarps_30, exact_gbytes_30;  // the format's exact pixel count
  };
  std::vector<Warping> warping;
  std::vector<LinkBudget> links;
  double tile_bytes = 0;
  double rate_hz = 0;
  double cycles_per_tile = 0;  // at warp_array.subsamples
  double subsamples_per_sample = 0;
  double clock_hz = 0;
  double tiles = 0;  // the workload the frame-rate rows are for
  struct FrameRate {
    int nodes;
    double fps;
  };
  std::vector<FrameRate> frame_rates;
};

// Everything `warpengine-sim cost` prints, for a workload of `tiles` tiles a frame.
CostReport cost_report(const config::Config& cfg, double tiles);

std::string to_text(const CostReport& r);
// As JSON (cost.json); a figure that is not finite is null.
nlohmann::ordered_json to_json(const CostReport& r);

}  // namespace we::cost
