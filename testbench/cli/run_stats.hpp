// A run's figures: one row a frame (stats.csv), the path's summary (summary.json) and the short
// table `warpengine-sim run` prints. One table of figures (name, unit, description, how each is
// computed) drives all three and the docs page that describes them (`warpengine-sim stats docs`,
// docs/outputs.md; a test checks the page is the generated one).
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "host/host_model.hpp"
#include "model/config/config.hpp"
#include "model/engine/engine_stats.hpp"

namespace we::cli {

// What the image detail measured of a frame against its truth (empty: not measured): over all
// pixels, and over the pixels the warp covered (the holes before filling left out).
struct ImageFigures {
  std::optional<double> psnr_db, ssim, hole_fraction;
  std::optional<double> psnr_covered_db, ssim_covered, covered_fraction;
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

struct RunSummary {
  std::size_t frames = 0;
  double sustained_fps_paper = 0;    // 1 / busiest node's warp-array time in the worst frame
  double sustained_fps_modeled = 0;  // 1 / longest frame time, every modeled bottleneck included
  int worst_frame = 0;
  std::string worst_bottleneck;
  double mean_overlap = 0, mean_selected_tiles = 0, mean_tiles_per_pixel = 0;
  std::optional<double> mean_error_percent;  // none at the predicted detail
  double mean_imbalance_tiles = 0, mean_imbalance_time = 0;
  double mean_host_tiles = 0, max_host_tiles = 0, mean_peer_tiles = 0, max_peer_tiles = 0;
  double mean_n = 0;
  std::optional<double> mean_psnr_db, min_psnr_db, mean_ssim;  // none without ground truth
  std::optional<double> mean_psnr_covered_db, mean_ssim_covered, mean_covered_fraction;
  std::string truth = "none";  // what the frames were judged against (FrameTruth::what)
};

// A figure's value: undefined (not measured: empty in stats.csv, null in summary.json, n/a in the
// printed summary), a number, or a text. A number without a finite value (an imbalance over an idle
// node) is written as such in stats.csv (inf) and as null in summary.json, which has no infinity.
using FigureValue = std::variant<std::monostate, double, std::string>;

// What every output and the docs say of a figure.
struct Figure {
  const char* name;         // stats.csv column, summary.json key
  const char* unit;         // "" for a name, an index or a count without a unit of its own
  const char* description;  // what it is, one sentence or two (the docs' column)
  int decimals;             // digits after the point in stats.csv and the printed summary; 0: an integer
};

struct FrameFigure : Figure {
  FigureValue (*value)(const FrameRecord&);
};

struct SummaryFigure : Figure {
  const char* label;  // the printed summary's row, or nullptr: in summary.json only
  FigureValue (*value)(const RunSummary&, const config::Config&);
};

// A figure of one node (nodes.csv) or one resource that moves bytes (links.csv) in a frame.
struct RowFigure : Figure {
  FigureValue (*value)(const model::FrameStats&, std::size_t row);
};

// The figures, in the order of stats.csv's, nodes.csv's and links.csv's columns and summary.json's keys.
const std::vector<FrameFigure>& frame_figures();
const std::vector<SummaryFigure>& summary_figures();
const std::vector<RowFigure>& node_figures();
const std::vector<RowFigure>& link_figures();

std::string stats_csv(const std::vector<FrameRecord>& frames);
// A row a node (a link) a frame.
std::string nodes_csv(const std::vector<FrameRecord>& frames);
std::string links_csv(const std::vector<FrameRecord>& frames);
RunSummary summarize(const std::vector<FrameRecord>& frames, const std::string& truth = "none");
std::string summary_json(const RunSummary& s, const config::Config& cfg);
std::string summary_table(const RunSummary& s, const config::Config& cfg);

// The tables of docs/outputs.md (stats.csv's, nodes.csv's and links.csv's columns, summary.json's keys), in Markdown.
std::string figures_markdown();
// The same as JSON, for scripts: {"frame": [{"name", "unit", "description"}...], "summary": [...]}.
std::string figures_json();

}  // namespace we::cli
