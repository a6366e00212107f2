// The table of a run's figures, and the outputs it drives: stats.csv, summary.json, the printed
// summary and the docs' tables.
#include "testbench/cli/run_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "testbench/cli/run_folder.hpp"

namespace we::cli {
namespace {

// Busiest / least busy of `value` over nodes with work; 1 when no node has work.
template <typename F>
double ratio(const model::FrameStats& f, F value) {
  double hi = 0, lo = std::numeric_limits<double>::infinity();
  for (const auto& n : f.nodes) {
    if (n.regions == 0) continue;
    hi = std::max(hi, value(n));
    lo = std::min(lo, value(n));
  }
  if (hi == 0 || !std::isfinite(lo)) return 1.0;
  return lo == 0 ? std::numeric_limits<double>::infinity() : hi / lo;
}

FigureValue maybe(const std::optional<double>& v) { return v ? FigureValue(*v) : FigureValue(); }
FigureValue count(std::uint64_t v) { return static_cast<double>(v); }
// A share of the frame's time, %; undefined for a frame that took no time.
FigureValue percent_of_frame(double busy_s, const model::FrameStats& e) {
  return e.frame_time_s > 0 ? FigureValue(100 * busy_s / e.frame_time_s) : FigureValue();
}
// A wait of the frame's critical node, ms; undefined in an empty frame (no critical node).
FigureValue critical_wait_ms(const model::FrameStats& f, double model::NodeFrameStats::*wait) {
  if (f.critical_node < 0) return {};
  return f.nodes[static_cast<std::size_t>(f.critical_node)].*wait * 1e3;
}

// A value as text: stats.csv's cell (empty when undefined or NaN) or the printed summary's (n/a).
std::string shown(const FigureValue& v, int decimals, const char* undefined) {
  if (const auto* d = std::get_if<double>(&v)) return std::isnan(*d) ? undefined : fmt::format("{:.{}f}", *d, decimals);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return undefined;
}

// The groups of a table, in order, as one table.
template <typename T>
std::vector<T> joined(std::initializer_list<std::vector<T>> groups) {
  std::vector<T> all;
  for (const auto& g : groups) all.insert(all.end(), g.begin(), g.end());
  return all;
}

std::string markdown_rows(const std::vector<const Figure*>& figures) {
  std::string s = "| figure | unit | definition |\n|---|---|---|\n";
  for (const Figure* f : figures)
    s += fmt::format("| `{}` | {} | {} |\n", f->name, *f->unit ? f->unit : "", f->description);
  return s;
}

}  // namespace

double imbalance_by_tiles(const model::FrameStats& f) {
  return ratio(f, [](const model::NodeFrameStats& n) { return static_cast<double>(n.tiles); });
}
double imbalance_by_time(const model::FrameStats& f) {
  return ratio(f, [](const model::NodeFrameStats& n) { return n.warp_s; });
}
double longest_bank_stall_s(const model::FrameStats& f) {
  double m = 0;
  for (const auto& n : f.nodes) m = std::max(m, n.stall_bank_s);
  return m;
}
double busiest_warp_s(const model::FrameStats& f) {
  double m = 0;
  for (const auto& n : f.nodes) m = std::max(m, n.warp_s);
  return m;
}

namespace {

// The frame and how long it took.
std::vector<FrameFigure> frame_time_figures() {
  using R = const FrameRecord&;
  return {
      {{"frame", "", "the frame's index along the path, from 0", 0},
       [](R r) -> FigureValue { return double(r.engine.frame); }},
      {{"frame_time_ms", "ms",
        "simulated time from the frame's start to the frame buffer's swap (every region's pixels in); "
        "the next frame starts then",
        6},
       [](R r) -> FigureValue { return r.engine.frame_time_s * 1e3; }},
      {{"fps", "frames/s", "1 / frame time", 4},
       [](R r) { return r.engine.frame_time_s > 0 ? FigureValue(1 / r.engine.frame_time_s) : FigureValue(); }},
      {{"busiest_warp_ms", "ms", "warp-array time of the busiest node: the paper's measure of a frame (section 3.3)",
        6},
       [](R r) -> FigureValue { return busiest_warp_s(r.engine) * 1e3; }},
  };
}

// The host's selection and binning (section 3.1).
std::vector<FrameFigure> selection_figures() {
  using R = const FrameRecord&;
  return {
      {{"selected_tiles", "tiles",
        "distinct reference-image tiles with a selected tile or segment (\"Sel. Tiles\", "
        "section 3.1)",
        0},
       [](R r) { return count(r.host.selected_tiles); }},
      {{"selected_primitives", "tiles or segments",
        "what was selected and binned: tiles (`vfc`) or tile segments "
        "(`vfcts`, `oc`)",
        0},
       [](R r) { return count(r.host.selected_primitives); }},
      {{"tiles_per_pixel", "tiles/pixel", "selected tiles / output pixels", 6},
       [](R r) -> FigureValue { return r.host.tiles_per_pixel; }},
      {{"binned", "bin entries", "primitives in all region bins, counting a primitive once a region", 0},
       [](R r) { return count(r.host.binned); }},
      {{"overlap", "ratio", "binned / selected primitives: the overlap factor (section 3.1)", 6},
       [](R r) -> FigureValue { return r.host.overlap; }},
      {{"error_pct", "%",
        "bin entries where none of the primitive's samples warps into the region / all bin entries "
        "(section 3.1); measured by warping, so undefined at `sim.detail: predicted`",
        4},
       [](R r) { return r.host.error_percent < 0 ? FigureValue() : FigureValue(r.host.error_percent); }},
  };
}

// Where the tiles came from, and the samples they hold.
std::vector<FrameFigure> tile_and_sample_figures() {
  using R = const FrameRecord&;
  return {
      {{"host_tiles", "tiles", "tiles sent by the host over AGP (appendix 1)", 0},
       [](R r) { return count(r.engine.host_tiles); }},
      {{"peer_tiles", "tiles", "tiles forwarded node to node over the ring (appendix 1)", 0},
       [](R r) { return count(r.engine.peer_tiles); }},
      {{"cache_hits", "tiles", "tiles found in the node's own tile cache", 0},
       [](R r) { return count(r.host.cache_hits); }},
      {{"samples", "samples", "samples of the selected primitives", 0},
       [](R r) { return count(static_cast<std::uint64_t>(r.host.samples)); }},
      {{"subsamples", "subsamples", "subsamples the selected primitives generate", 0},
       [](R r) { return count(static_cast<std::uint64_t>(r.host.subsamples)); }},
      {{"n", "subsamples/sample", "subsamples / samples: the cycle model's n; undefined in a frame without samples", 4},
       [](R r) {
         return r.host.samples ? FigureValue(double(r.host.subsamples) / double(r.host.samples)) : FigureValue();
       }},
  };
}

// Load balance, and the links' traffic.
std::vector<FrameFigure> balance_and_traffic_figures() {
  using R = const FrameRecord&;
  return {
      {{"imbalance_tiles", "ratio",
        "busiest / least busy node by tiles warped, over nodes with at least one region "
        "(section 3.3); inf when one of them warped none",
        6},
       [](R r) -> FigureValue { return imbalance_by_tiles(r.engine); }},
      {{"imbalance_time", "ratio",
        "busiest / least busy node by warp-array time, over nodes with at least one region "
        "(section 3.3)",
        6},
       [](R r) -> FigureValue { return imbalance_by_time(r.engine); }},
      {{"agp_MB", "10^6 B", "bytes over AGP", 6}, [](R r) -> FigureValue { return double(r.engine.agp_bytes) / 1e6; }},
      {{"agp_util_pct", "%", "AGP's busy time / frame time", 3},
       [](R r) { return percent_of_frame(r.engine.agp_busy_s, r.engine); }},
      {{"ring_MB", "10^6 B", "bytes over all ring links (a byte counts once a hop)", 6},
       [](R r) -> FigureValue { return double(r.engine.ring_bytes) / 1e6; }},
      {{"ring_busiest_util_pct", "%", "the busiest ring link's busy time / frame time", 3},
       [](R r) { return percent_of_frame(r.engine.ring_busiest_link_s, r.engine); }},
      {{"predicted_imbalance", "ratio", "busiest / least busy node by the allocator's predicted cycles", 6},
       [](R r) -> FigureValue { return r.host.predicted_imbalance; }},
      {{"bottleneck", "",
        "what the frame waited on: the cause the critical node (the last to hand over its last region) "
        "spent the most time on: `node_K.warp_array` (warping and outputting), `host_tiles` (waiting "
        "for tiles from the host), `peer_tiles` (waiting for tiles a peer forwards), `node_K.tile_cache` "
        "(its port), `node_K.region_accumulator` (a busy sample processor, modelled at `at` only), "
        "`node_K.reconstruction_buffer` (a full double buffer, or the last region's filtering and "
        "pixels), `ring` (at `at`: the ring not taking a region's pixels from the node's stop); at "
        "`analytic`, where a resource's busy time exceeds the closed-form frame (its "
        "roofline), that resource: `agp`, `ring`, `node_K.tile_cache` or `node_K.reconstruction_buffer`",
        0},
       [](R r) -> FigureValue { return r.engine.bottleneck; }},
  };
}

// The frame against its truth.
std::vector<FrameFigure> image_figures() {
  using R = const FrameRecord&;
  return {
      {{"psnr_dB", "dB",
        "PSNR of the frame against its truth over all pixels: the ray-cast ground truth (2x2 rays "
        "a pixel), or the photograph of the view (`run --truth`, or the path's, a TUM sequence's "
        "held-out frame); undefined when not rendered or without truth",
        4},
       [](R r) { return maybe(r.image.psnr_db); }},
      {{"ssim", "ratio", "SSIM of the frame against its truth over all pixels; undefined as PSNR is", 6},
       [](R r) { return maybe(r.image.ssim); }},
      {{"hole_fraction", "ratio", "pixels reconstruction found empty / all pixels; undefined when not rendered", 6},
       [](R r) { return maybe(r.image.hole_fraction); }},
      {{"psnr_covered_dB", "dB",
        "PSNR against the truth over the pixels the warp covered (holes, before filling, "
        "left out); undefined as PSNR is, or when every pixel is a hole",
        4},
       [](R r) { return maybe(r.image.psnr_covered_db); }},
      {{"ssim_covered", "ratio", "SSIM over the windows centred on covered pixels; undefined as `psnr_covered_dB` is",
        6},
       [](R r) { return maybe(r.image.ssim_covered); }},
      {{"covered_fraction", "ratio",
        "pixels the warp covered / all pixels (1 - `hole_fraction`); given with the "
        "truth's figures",
        6},
       [](R r) { return maybe(r.image.covered_fraction); }},
  };
}

// What the nodes, and the critical one, waited for.
std::vector<FrameFigure> stall_figures() {
  using R = const FrameRecord&;
  return {
      {{"bank_stall_ms", "ms",
        "the longest any node's warp array waited in the frame for busy sample processors (bank "
        "contention; 0 except at `at`)",
        6},
       [](R r) -> FigureValue { return longest_bank_stall_s(r.engine) * 1e3; }},
      {{"critical_node", "", "the critical node's index (as for `bottleneck`); undefined in an empty frame", 0},
       [](R r) { return r.engine.critical_node < 0 ? FigureValue() : FigureValue(double(r.engine.critical_node)); }},
      {{"critical_wait_host_ms", "ms",
        "how long the critical node waited for tiles from the host; undefined in an "
        "empty frame",
        6},
       [](R r) { return critical_wait_ms(r.engine, &model::NodeFrameStats::stall_host_s); }},
      {{"critical_wait_peer_ms", "ms",
        "how long the critical node waited for tiles from peers; undefined in an empty "
        "frame",
        6},
       [](R r) { return critical_wait_ms(r.engine, &model::NodeFrameStats::stall_peer_s); }},
  };
}

}  // namespace

const std::vector<FrameFigure>& frame_figures() {
  static const std::vector<FrameFigure> table =
      joined<FrameFigure>({frame_time_figures(), selection_figures(), tile_and_sample_figures(),
                           balance_and_traffic_figures(), image_figures(), stall_figures()});
  return table;
}

namespace {

// What was run.
std::vector<SummaryFigure> run_figures() {
  using S = const RunSummary&;
  using C = const config::Config&;
  return {
      {{"scene", "", "`scene.name`", 0}, nullptr, [](S, C c) -> FigureValue { return c.text("scene.name"); }},
      {{"path", "", "`scene.path`", 0}, nullptr, [](S, C c) -> FigureValue { return c.text("scene.path"); }},
      {{"nodes", "", "`nodes`", 0}, nullptr, [](S, C c) -> FigureValue { return double(c.integer("nodes")); }},
      {{"host_mode", "", "`host.mode`", 0}, nullptr, [](S, C c) -> FigureValue { return c.choice("host.mode"); }},
      {{"fidelity", "", "`sim.fidelity` the run simulated at (at `auto`, the fidelity chosen)", 0},
       nullptr,
       [](S, C c) -> FigureValue { return c.choice("sim.fidelity"); }},
      {{"detail", "", "`sim.detail`", 0}, nullptr, [](S, C c) -> FigureValue { return c.choice("sim.detail"); }},
      {{"frames", "frames", "frames simulated", 0}, nullptr, [](S s, C) -> FigureValue { return double(s.frames); }},
  };
}

// How fast the path ran, and its worst frame.
std::vector<SummaryFigure> speed_figures() {
  using S = const RunSummary&;
  using C = const config::Config&;
  return {
      {{"sustained_fps_paper", "frames/s",
        "the path's sustained fps as the paper gives it: 1 / the busiest node's "
        "warp-array time in the worst frame (section 3.3)",
        1},
       "sustained fps (paper: busiest warp array)",
       [](S s, C) { return s.sustained_fps_paper > 0 ? FigureValue(s.sustained_fps_paper) : FigureValue(); }},
      {{"sustained_fps_modeled", "frames/s",
        "the sustained fps with every modeled bottleneck: 1 / the longest frame time", 1},
       "sustained fps (every modeled bottleneck)",
       [](S s, C) { return s.sustained_fps_modeled > 0 ? FigureValue(s.sustained_fps_modeled) : FigureValue(); }},
      {{"worst_frame", "", "the frame with the longest frame time", 0},
       "worst frame",
       [](S s, C) { return s.frames ? FigureValue(double(s.worst_frame)) : FigureValue(); }},
      {{"worst_frame_bottleneck", "", "that frame's `bottleneck`", 0},
       "worst frame's bottleneck",
       [](S s, C) { return s.frames ? FigureValue(s.worst_bottleneck) : FigureValue(); }},
  };
}

// The frames' work and traffic, over the path.
std::vector<SummaryFigure> work_figures() {
  using S = const RunSummary&;
  using C = const config::Config&;
  return {
      {{"mean_selected_tiles", "tiles", "`selected_tiles`, mean over frames", 0},
       "selected tiles a frame (mean)",
       [](S s, C) -> FigureValue { return s.mean_selected_tiles; }},
      {{"mean_tiles_per_pixel", "tiles/pixel", "`tiles_per_pixel`, mean over frames", 4},
       "tiles a pixel (mean)",
       [](S s, C) -> FigureValue { return s.mean_tiles_per_pixel; }},
      {{"mean_overlap", "ratio", "`overlap`, mean over frames", 3},
       "overlap factor (mean)",
       [](S s, C) -> FigureValue { return s.mean_overlap; }},
      {{"mean_error_pct", "%", "`error_pct`, mean over frames; undefined at `sim.detail: predicted`", 2},
       "error, % of bin entries (mean)",
       [](S s, C) { return maybe(s.mean_error_percent); }},
      {{"mean_imbalance_tiles", "ratio", "`imbalance_tiles`, mean over frames", 2},
       "load imbalance by tiles (mean)",
       [](S s, C) -> FigureValue { return s.mean_imbalance_tiles; }},
      {{"mean_imbalance_time", "ratio", "`imbalance_time`, mean over frames", 2},
       "load imbalance by time (mean)",
       [](S s, C) -> FigureValue { return s.mean_imbalance_time; }},
      {{"mean_host_tiles", "tiles", "`host_tiles`, mean over frames", 0},
       "host-to-engine tiles a frame (mean)",
       [](S s, C) -> FigureValue { return s.mean_host_tiles; }},
      {{"max_host_tiles", "tiles", "`host_tiles`, max over frames", 0},
       "host-to-engine tiles a frame (max)",
       [](S s, C) -> FigureValue { return s.max_host_tiles; }},
      {{"mean_peer_tiles", "tiles", "`peer_tiles`, mean over frames", 0},
       "node-to-node tiles a frame (mean)",
       [](S s, C) -> FigureValue { return s.mean_peer_tiles; }},
      {{"max_peer_tiles", "tiles", "`peer_tiles`, max over frames", 0},
       "node-to-node tiles a frame (max)",
       [](S s, C) -> FigureValue { return s.max_peer_tiles; }},
      {{"mean_n", "subsamples/sample", "`n`, mean over frames", 2},
       "subsamples a sample (n, mean)",
       [](S s, C) -> FigureValue { return s.mean_n; }},
  };
}

// The frames' quality, over the path.
std::vector<SummaryFigure> quality_figures() {
  using S = const RunSummary&;
  using C = const config::Config&;
  return {
      {{"mean_psnr_dB", "dB", "`psnr_dB`, mean over the frames that have it; undefined without ground truth", 2},
       "PSNR against ground truth (mean)",
       [](S s, C) { return maybe(s.mean_psnr_db); }},
      {{"min_psnr_dB", "dB", "`psnr_dB`, min over the frames that have it", 2},
       "PSNR against ground truth (min)",
       [](S s, C) { return maybe(s.min_psnr_db); }},
      {{"mean_ssim", "ratio", "`ssim`, mean over the frames that have it", 4},
       "SSIM against ground truth (mean)",
       [](S s, C) { return maybe(s.mean_ssim); }},
      {{"truth", "",
        "what the frames were judged against: `ray cast`, `none`, the `--truth` pattern or folder, or "
        "the path's photographs",
        0},
       nullptr,
       [](S s, C) -> FigureValue { return s.truth; }},
      {{"mean_psnr_covered_dB", "dB", "`psnr_covered_dB`, mean over the frames that have it", 2},
       "PSNR over covered pixels (mean)",
       [](S s, C) { return maybe(s.mean_psnr_covered_db); }},
      {{"mean_ssim_covered", "ratio", "`ssim_covered`, mean over the frames that have it", 4},
       "SSIM over covered pixels (mean)",
       [](S s, C) { return maybe(s.mean_ssim_covered); }},
      {{"mean_covered_fraction", "ratio", "`covered_fraction`, mean over the frames that have it", 4},
       "covered fraction of the pixels (mean)",
       [](S s, C) { return maybe(s.mean_covered_fraction); }},
  };
}

}  // namespace

const std::vector<SummaryFigure>& summary_figures() {
  static const std::vector<SummaryFigure> table =
      joined<SummaryFigure>({run_figures(), speed_figures(), work_figures(), quality_figures()});
  return table;
}

const std::vector<RowFigure>& node_figures() {
  using F = const model::FrameStats&;
  using I = std::size_t;
  static const auto ms = [](F f, I n, double model::NodeFrameStats::*v) -> FigureValue { return f.nodes[n].*v * 1e3; };
  static const std::vector<RowFigure> table = {
      {{"frame", "", "the frame's index along the path, from 0", 0},
       [](F f, I) -> FigureValue { return double(f.frame); }},
      {{"node", "", "the node's index, from 0", 0}, [](F, I n) -> FigureValue { return double(n); }},
      {{"regions", "region jobs", "region jobs the node rendered (a quadrant job counts one)", 0},
       [](F f, I n) { return count(f.nodes[n].regions); }},
      {{"tiles", "tiles", "tiles warped (a tile in two regions counts twice)", 0},
       [](F f, I n) { return count(f.nodes[n].tiles); }},
      {{"subsamples", "subsamples", "subsamples the warp array output", 0},
       [](F f, I n) { return count(f.nodes[n].subsamples); }},
      {{"warp_ms", "ms", "warp-array time: warping and outputting, the cycle model (section 3.3)", 6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::warp_s); }},
      {{"wait_host_ms", "ms", "time the warp array waited for a tile from the host (AGP and the ring)", 6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::stall_host_s); }},
      {{"wait_peer_ms", "ms", "time it waited for a tile a peer forwards (the peer's tile cache and the ring)", 6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::stall_peer_s); }},
      {{"wait_cache_ms", "ms", "time it waited for its own tile-cache port (loads with `tile_cache.warp_reads`)", 6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::stall_cache_s); }},
      {{"wait_sample_processor_ms", "ms",
        "time it waited for a sample processor's full queue, or at a region's end "
        "for their backlog (`at`)",
        6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::stall_bank_s); }},
      {{"wait_reconstruction_ms", "ms",
        "time a finished region waited for the reconstruction buffer (the double "
        "buffer full)",
        6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::stall_buffer_s); }},
      {{"wait_ring_ms", "ms",
        "time a finished region waited for the ring to take the last region's pixels from the node's "
        "stop (`at`)",
        6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::stall_ring_s); }},
      {{"finish_ms", "ms", "from the frame's start to its last region's hand-over to the reconstruction buffer", 6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::finish_s); }},
      {{"tile_cache_busy_ms", "ms", "its tile-cache port's busy time: writes, forward reads and loads", 6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::tile_cache_busy_s); }},
      {{"reconstruction_busy_ms", "ms", "its reconstruction buffer's filtering time", 6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::reconstruction_busy_s); }},
      {{"sample_processor_busy_ms", "ms",
        "its busiest sample processor's busy time resolving subsamples (`at`; 0 "
        "where they are not modelled)",
        6},
       [](F f, I n) { return ms(f, n, &model::NodeFrameStats::sample_processor_busy_s); }},
  };
  return table;
}

const std::vector<RowFigure>& link_figures() {
  using F = const model::FrameStats&;
  using I = std::size_t;
  static const std::vector<RowFigure> table = {
      {{"frame", "", "the frame's index along the path, from 0", 0},
       [](F f, I) -> FigureValue { return double(f.frame); }},
      {{"link", "",
        "`agp`, a ring link by the stops it joins (`ring.host_to_node_0`, ...), or a node's tile-cache port "
        "(`node_0.tile_cache`)",
        0},
       [](F f, I k) -> FigureValue { return f.links[k].name; }},
      {{"busy_ms", "ms", "time it moved bytes", 6}, [](F f, I k) -> FigureValue { return f.links[k].busy_s * 1e3; }},
      {{"util_pct", "%", "busy time / frame time", 3}, [](F f, I k) { return percent_of_frame(f.links[k].busy_s, f); }},
      {{"MB", "10^6 B", "bytes it moved (at a port: written and read)", 6},
       [](F f, I k) -> FigureValue { return double(f.links[k].bytes) / 1e6; }},
      {{"transfers", "transfers", "messages (at a port: accesses) it served", 0},
       [](F f, I k) { return count(f.links[k].transfers); }},
      {{"queue_high_water", "messages",
        "the most messages (at a port: requests) waiting for it at once, those on their "
        "way in included; `at` only, empty elsewhere. Within an instant's decision round the "
        "resources decide in a fixed order (the last made first) and the count follows it: a "
        "message that arrives and one that leaves in one round may or may not count together",
        0},
       [](F f, I k) {
         const auto& q = f.links[k].queue_high_water;
         return q ? count(*q) : FigureValue();
       }},
  };
  return table;
}

namespace {
// A CSV of `figures`, a row for each (record, index < rows(record)).
template <class Fig, class Rows, class Value>
std::string csv(const std::vector<Fig>& figures, const std::vector<FrameRecord>& frames, Rows rows, Value value) {
  std::string s;
  for (std::size_t i = 0; i < figures.size(); ++i) s += (i ? "," : "") + std::string(figures[i].name);
  s += '\n';
  for (const auto& r : frames)
    for (std::size_t row = 0; row < rows(r); ++row) {
      for (std::size_t i = 0; i < figures.size(); ++i)
        s += (i ? "," : "") + shown(value(figures[i], r, row), figures[i].decimals, "");
      s += '\n';
    }
  return s;
}
}  // namespace

std::string stats_csv(const std::vector<FrameRecord>& frames) {
  return csv(
      frame_figures(), frames, [](const FrameRecord&) { return std::size_t{1}; },
      [](const FrameFigure& f, const FrameRecord& r, std::size_t) { return f.value(r); });
}

std::string nodes_csv(const std::vector<FrameRecord>& frames) {
  return csv(
      node_figures(), frames, [](const FrameRecord& r) { return r.engine.nodes.size(); },
      [](const RowFigure& f, const FrameRecord& r, std::size_t n) { return f.value(r.engine, n); });
}

std::string links_csv(const std::vector<FrameRecord>& frames) {
  return csv(
      link_figures(), frames, [](const FrameRecord& r) { return r.engine.links.size(); },
      [](const RowFigure& f, const FrameRecord& r, std::size_t k) { return f.value(r.engine, k); });
}

RunSummary summarize(const std::vector<FrameRecord>& frames, const std::string& truth) {
  RunSummary s;
  s.truth = truth;
  s.frames = frames.size();
  if (frames.empty()) return s;
  double worst_warp = 0, worst_time = 0, psnr_sum = 0, ssim_sum = 0, err_sum = 0;
  std::size_t images = 0, errors = 0;
  // Each covered figure over the frames that have it (a frame wholly holes has no covered PSNR).
  struct Mean {
    double sum = 0;
    std::size_t n = 0;
    void add(const std::optional<double>& v) {
      if (v && !std::isnan(*v)) sum += *v, ++n;
    }
    std::optional<double> value() const { return n ? std::optional<double>(sum / double(n)) : std::nullopt; }
  } psnr_covered, ssim_covered, covered;
  for (const auto& r : frames) {
    const double w = busiest_warp_s(r.engine);
    if (w > worst_warp) worst_warp = w;
    if (r.engine.frame_time_s > worst_time) {
      worst_time = r.engine.frame_time_s;
      s.worst_frame = r.engine.frame;
      s.worst_bottleneck = r.engine.bottleneck;
    }
    s.mean_overlap += r.host.overlap;
    s.mean_selected_tiles += double(r.host.selected_tiles);
    s.mean_tiles_per_pixel += r.host.tiles_per_pixel;
    s.mean_imbalance_tiles += imbalance_by_tiles(r.engine);
    s.mean_imbalance_time += imbalance_by_time(r.engine);
    s.mean_host_tiles += double(r.engine.host_tiles);
    s.mean_peer_tiles += double(r.engine.peer_tiles);
    s.max_host_tiles = std::max(s.max_host_tiles, double(r.engine.host_tiles));
    s.max_peer_tiles = std::max(s.max_peer_tiles, double(r.engine.peer_tiles));
    s.mean_n += r.host.samples ? double(r.host.subsamples) / double(r.host.samples) : 0.0;
    if (r.host.error_percent >= 0) err_sum += r.host.error_percent, ++errors;
    psnr_covered.add(r.image.psnr_covered_db);
    ssim_covered.add(r.image.ssim_covered);
    covered.add(r.image.covered_fraction);
    if (r.image.psnr_db) {
      psnr_sum += *r.image.psnr_db;
      ssim_sum += r.image.ssim.value_or(0);
      s.min_psnr_db = images == 0 ? *r.image.psnr_db : std::min(*s.min_psnr_db, *r.image.psnr_db);
      ++images;
    }
  }
  const double n = double(frames.size());
  s.mean_overlap /= n;
  s.mean_selected_tiles /= n;
  s.mean_tiles_per_pixel /= n;
  s.mean_imbalance_tiles /= n;
  s.mean_imbalance_time /= n;
  s.mean_host_tiles /= n;
  s.mean_peer_tiles /= n;
  s.mean_n /= n;
  if (errors) s.mean_error_percent = err_sum / double(errors);
  if (images) s.mean_psnr_db = psnr_sum / double(images), s.mean_ssim = ssim_sum / double(images);
  s.mean_psnr_covered_db = psnr_covered.value();
  s.mean_ssim_covered = ssim_covered.value();
  s.mean_covered_fraction = covered.value();
  s.sustained_fps_paper = worst_warp > 0 ? 1 / worst_warp : 0;
  s.sustained_fps_modeled = worst_time > 0 ? 1 / worst_time : 0;
  return s;
}

std::string summary_json(const RunSummary& s, const config::Config& cfg) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& f : summary_figures()) {
    const FigureValue v = f.value(s, cfg);
    if (const auto* d = std::get_if<double>(&v)) {
      if (!std::isfinite(*d))
        j[f.name] = nullptr;  // JSON has no infinity
      else if (f.decimals == 0 && *d == std::round(*d) && std::fabs(*d) < 9e15)
        j[f.name] = static_cast<std::int64_t>(*d);
      else
        j[f.name] = *d;
    } else if (const auto* t = std::get_if<std::string>(&v)) {
      j[f.name] = *t;
    } else {
      j[f.name] = nullptr;
    }
  }
  return json_text(j);  // a name that is not UTF-8 (a scene file's path) is written with U+FFFD, not refused
}

std::string summary_table(const RunSummary& s, const config::Config& cfg) {
  std::string t = fmt::format("{} along '{}', {} frames, {} nodes, {} selection, {} fidelity, {} detail\n",
                              cfg.text("scene.name"), cfg.text("scene.path"), s.frames, cfg.integer("nodes"),
                              cfg.choice("host.mode"), cfg.choice("sim.fidelity"), cfg.choice("sim.detail"));
  for (const auto& f : summary_figures())
    if (f.label)
      t += fmt::format("  {:<44} {:>12}{}{}\n", f.label, shown(f.value(s, cfg), f.decimals, "n/a"), *f.unit ? " " : "",
                       f.unit);
  return t;
}

std::string figures_json() {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  const auto add = [&](const char* scope, const Figure& f) {
    j[scope].push_back({{"name", f.name}, {"unit", f.unit}, {"description", f.description}});
  };
  for (const auto& f : frame_figures()) add("frame", f);
  for (const auto& f : node_figures()) add("node", f);
  for (const auto& f : link_figures()) add("link", f);
  for (const auto& f : summary_figures()) add("summary", f);
  return json_text(j);
}

std::string figures_markdown() {
  std::vector<const Figure*> frame, node, link, summary;
  for (const auto& f : frame_figures()) frame.push_back(&f);
  for (const auto& f : node_figures()) node.push_back(&f);
  for (const auto& f : link_figures()) link.push_back(&f);
  for (const auto& f : summary_figures()) summary.push_back(&f);
  return "### stats.csv: a row a frame\n\n" + markdown_rows(frame) + "\n### nodes.csv: a row a node a frame\n\n" +
         markdown_rows(node) + "\n### links.csv: a row a resource that moves bytes a frame\n\n" + markdown_rows(link) +
         "\n### summary.json and the printed summary: the path\n\n" + markdown_rows(summary);
}

}  // namespace we::cli
