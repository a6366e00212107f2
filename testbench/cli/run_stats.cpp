// Per-frame rows, the path's summary, and their text forms.
#include "testbench/cli/run_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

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

// "-1" stands for "not measured" in the CSV, "n/a" in the table.
std::string opt(double v, const char* f) { return v < 0 ? std::string("n/a") : fmt::format(fmt::runtime(f), v); }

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

// A wait of the frame's critical node, seconds (0 for an empty frame).
double critical_wait(const model::FrameStats& f, double model::NodeFrameStats::*wait) {
  return f.critical_node < 0 ? 0.0 : f.nodes[static_cast<std::size_t>(f.critical_node)].*wait;
}

std::string stats_csv(const std::vector<FrameRecord>& frames) {
  std::string s =
      "frame,frame_time_ms,fps,busiest_warp_ms,selected_tiles,selected_primitives,tiles_per_pixel,binned,"
      "overlap,error_pct,host_tiles,peer_tiles,cache_hits,samples,subsamples,n,imbalance_tiles,imbalance_time,"
      "agp_MB,agp_util_pct,ring_MB,ring_busiest_util_pct,predicted_imbalance,bottleneck,psnr_dB,ssim,"
      "hole_fraction,bank_stall_ms,critical_node,critical_wait_host_ms,critical_wait_peer_ms\n";
  for (const auto& r : frames) {
    const auto& e = r.engine;
    const auto& h = r.host;
    const double t = e.frame_time_s;
    s += fmt::format("{},{:.6f},{:.4f},{:.6f},{},{},{:.6f},{},{:.6f},{:.4f},{},{},{},{},{},{:.4f},{:.6f},{:.6f},{:.6f},"
                     "{:.3f},{:.6f},{:.3f},{:.6f},{},{:.4f},{:.6f},{:.6f},{:.6f},{},{:.6f},{:.6f}\n",
                     e.frame, t * 1e3, t > 0 ? 1 / t : 0.0, busiest_warp_s(e) * 1e3, h.selected_tiles,
                     h.selected_primitives, h.tiles_per_pixel, h.binned, h.overlap, h.error_percent, e.host_tiles,
                     e.peer_tiles, h.cache_hits, h.samples, h.subsamples,
                     h.samples ? double(h.subsamples) / double(h.samples) : 0.0, imbalance_by_tiles(e),
                     imbalance_by_time(e), double(e.agp_bytes) / 1e6, t > 0 ? 100 * e.agp_busy_s / t : 0.0,
                     double(e.ring_bytes) / 1e6, t > 0 ? 100 * e.ring_busiest_link_s / t : 0.0, h.predicted_imbalance,
                     e.bottleneck, r.image.psnr_db, r.image.ssim, r.image.hole_fraction, longest_bank_stall_s(e) * 1e3,
                     e.critical_node, critical_wait(e, &model::NodeFrameStats::stall_host_s) * 1e3,
                     critical_wait(e, &model::NodeFrameStats::stall_peer_s) * 1e3);
  }
  return s;
}

RunSummary summarize(const std::vector<FrameRecord>& frames) {
  RunSummary s;
  s.frames = frames.size();
  if (frames.empty()) return s;
  double worst_warp = 0, worst_time = 0, psnr_sum = 0, ssim_sum = 0, err_sum = 0;
  std::size_t images = 0, errors = 0;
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
    if (r.image.psnr_db >= 0) {
      psnr_sum += r.image.psnr_db;
      ssim_sum += r.image.ssim;
      s.min_psnr_db = images == 0 ? r.image.psnr_db : std::min(s.min_psnr_db, r.image.psnr_db);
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
  s.sustained_fps_paper = worst_warp > 0 ? 1 / worst_warp : 0;
  s.sustained_fps_modeled = worst_time > 0 ? 1 / worst_time : 0;
  return s;
}

std::string summary_json(const RunSummary& s, const config::Config& cfg) {
  // Written key by key: text through json_quote (a scene path may hold quotes), numbers with their
  // decimals, and a figure without a finite value (an imbalance over an idle node) as null.
  std::vector<std::pair<std::string, std::string>> fields;
  const auto text = [&](const char* key, const std::string& v) { fields.emplace_back(key, json_quote(v)); };
  const auto number = [&](const char* key, double v, int decimals) {
    fields.emplace_back(key, std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("null"));
  };
  text("scene", cfg.text("scene.name"));
  text("path", cfg.text("scene.path"));
  number("nodes", double(cfg.integer("nodes")), 0);
  text("host_mode", cfg.choice("host.mode"));
  text("fidelity", cfg.choice("sim.fidelity"));
  text("detail", cfg.choice("sim.detail"));
  number("frames", double(s.frames), 0);
  number("sustained_fps_paper", s.sustained_fps_paper, 4);
  number("sustained_fps_modeled", s.sustained_fps_modeled, 4);
  number("worst_frame", s.worst_frame, 0);
  text("worst_frame_bottleneck", s.worst_bottleneck);
  number("mean_selected_tiles", s.mean_selected_tiles, 2);
  number("mean_tiles_per_pixel", s.mean_tiles_per_pixel, 6);
  number("mean_overlap", s.mean_overlap, 6);
  number("mean_error_pct", s.mean_error_percent, 4);
  number("mean_imbalance_tiles", s.mean_imbalance_tiles, 6);
  number("mean_imbalance_time", s.mean_imbalance_time, 6);
  number("mean_host_tiles", s.mean_host_tiles, 2);
  number("max_host_tiles", s.max_host_tiles, 0);
  number("mean_peer_tiles", s.mean_peer_tiles, 2);
  number("max_peer_tiles", s.max_peer_tiles, 0);
  number("mean_n", s.mean_n, 4);
  number("mean_psnr_dB", s.mean_psnr_db, 4);
  number("min_psnr_dB", s.min_psnr_db, 4);
  number("mean_ssim", s.mean_ssim, 6);
  std::string out = "{\n";
  for (std::size_t i = 0; i < fields.size(); ++i)
    out += fmt::format("  \"{}\": {}{}\n", fields[i].first, fields[i].second, i + 1 < fields.size() ? "," : "");
  return out + "}\n";
}

std::string summary_table(const RunSummary& s, const config::Config& cfg) {
  std::string t = fmt::format("{} along '{}', {} frames, {} nodes, {} selection, {} fidelity, {} detail\n",
                              cfg.text("scene.name"), cfg.text("scene.path"), s.frames, cfg.integer("nodes"),
                              cfg.choice("host.mode"), cfg.choice("sim.fidelity"), cfg.choice("sim.detail"));
  auto row = [&](const char* what, const std::string& value, const char* unit) {
    t += fmt::format("  {:<44} {:>12} {}\n", what, value, unit);
  };
  row("sustained fps (paper: busiest warp array)", fmt::format("{:.1f}", s.sustained_fps_paper), "frames/s");
  row("sustained fps (every modeled bottleneck)", fmt::format("{:.1f}", s.sustained_fps_modeled), "frames/s");
  row("worst frame / its bottleneck", fmt::format("{} / {}", s.worst_frame, s.worst_bottleneck), "");
  row("selected tiles a frame", fmt::format("{:.0f}", s.mean_selected_tiles), "tiles");
  row("overlap factor", fmt::format("{:.3f}", s.mean_overlap), "bin entries / distinct primitives");
  row("error", opt(s.mean_error_percent, "{:.2f}"), "% of bin entries");
  row("load imbalance by tiles / by time", fmt::format("{:.2f} / {:.2f}", s.mean_imbalance_tiles, s.mean_imbalance_time),
      "busiest / least busy node");
  row("host-to-engine tiles, mean / max", fmt::format("{:.0f} / {:.0f}", s.mean_host_tiles, s.max_host_tiles), "tiles a frame");
  row("node-to-node tiles, mean / max", fmt::format("{:.0f} / {:.0f}", s.mean_peer_tiles, s.max_peer_tiles), "tiles a frame");
  row("subsamples a sample (n)", fmt::format("{:.2f}", s.mean_n), "");
  row("PSNR mean / min against ground truth", s.mean_psnr_db < 0 ? std::string("n/a")
                                                                 : fmt::format("{:.2f} / {:.2f}", s.mean_psnr_db, s.min_psnr_db),
      "dB");
  return t;
}

}  // namespace we::cli
