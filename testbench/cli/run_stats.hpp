// A run's figures: one row a frame (stats.csv), the path's summary (summary.json) and the short
// table `warpengine-sim run` prints. Every figure's unit and definition is in the README.
#pragma once

#include <string>
#include <vector>

#include "host/host_model.hpp"
#include "model/config/config.hpp"
#include "model/engine/engine_stats.hpp"

namespace we::cli {

// What the image detail measured of a frame against ground truth (negative: not measured).
struct ImageFigures {
  double psnr_db = -1, ssim = -1, hole_fraction = -1;
};

struct FrameRecord {
  host::HostFigures host;
  model::FrameStats engine;
  ImageFigures image;
};

// Busiest / least busy node, over the nodes with at least one region (spare nodes idle by design).
double imbalance_by_tiles(const model::FrameStats& f);
double imbalance_by_time(const model::FrameStats& f);
// The longest any node's warp array waited for busy sample processors in the frame, seconds (at only).
double longest_bank_stall_s(const model::FrameStats& f);
// The busiest node's warp-array time in the frame, seconds.
double busiest_warp_s(const model::FrameStats& f);

std::string stats_csv(const std::vector<FrameRecord>& frames);

struct RunSummary {
  std::size_t frames = 0;
  double sustained_fps_paper = 0;    // 1 / busiest node's warp-array time in the worst frame
  double sustained_fps_modeled = 0;  // 1 / longest frame time, every modeled bottleneck included
  int worst_frame = 0;
  std::string worst_bottleneck;
  double mean_overlap = 0, mean_error_percent = -1, mean_selected_tiles = 0, mean_tiles_per_pixel = 0;
  double mean_imbalance_tiles = 0, mean_imbalance_time = 0;
  double mean_host_tiles = 0, max_host_tiles = 0, mean_peer_tiles = 0, max_peer_tiles = 0;
  double mean_n = 0;
  double mean_psnr_db = -1, min_psnr_db = -1, mean_ssim = -1;
};

RunSummary summarize(const std::vector<FrameRecord>& frames);
std::string summary_json(const RunSummary& s, const config::Config& cfg);
std::string summary_table(const RunSummary& s, const config::Config& cfg);

}  // namespace we::cli
