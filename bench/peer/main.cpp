// bench_peer: the golden renderer against the llvmpipe peer (issue 8), frame for frame, in one
// process. For each chosen frame of the config's scene.path: the golden renderer (render_golden,
// every core) and the llvmpipe peer (gl_peer.hpp; --supersampling x2, msaa4 or both) draw it from
// the same reference images (Scene::images_for the frame's camera) and the same tile selection; each
// is timed (wall, process CPU, minor page faults) over --repeat renders after one untimed warm-up,
// interleaved, and the median is kept. The peer's image is compared with ours (PSNR, SSIM), so the
// two are known to draw the same thing. Loading the images, uploading the meshes and preparing the
// golden renderer's tiles (retained mode, ibrw::prepare_references) happen once a cell, untimed.
//
//   bench_peer [-c FILE] [--set KEY=VALUE]... [--frames N] [--stride K] [--repeat R]
//              [--supersampling x2|msaa4|both] [--edge-rule] [--golden-only] -o DIR
//
// --golden-only times the golden renderer alone (no OpenGL): scripts/bench's per-frame reference
// for the whole runs' lt + image and at + image, on the same frames.
//
// Writes DIR/peer.json and DIR/peer.md (atomically) and a PNG of each frame by each renderer, and
// prints peer.md. Bad input: one line on stderr, exit code 2; no llvmpipe: exit code 1.
#include <fmt/format.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/peer/gl_peer.hpp"
#include "host/host_model.hpp"
#include "model/config/config.hpp"
#include "model/ibrw/metrics.hpp"
#include "model/ibrw/render.hpp"
#include "model/ibrw/threads.hpp"
#include "scenes/atomic_file.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/png_image.hpp"
#include "scenes/scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The whole process's (every thread: ours and llvmpipe's) CPU time, user + system, in seconds, and
// its minor page faults (pages touched for the first time since they were mapped).
struct Usage {
  double cpu = 0, faults = 0;
};
Usage usage() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return {double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec),
          double(u.ru_minflt)};
}

// One timed render: wall and CPU seconds, minor page faults.
struct Timing {
  double wall = 0, cpu = 0, faults = 0;
};
template <class F>
Timing timed(F&& f) {
  const auto t = Clock::now();
  const Usage u = usage();
  f();
  const Usage v = usage();
  return {seconds_since(t), v.cpu - u.cpu, v.faults - u.faults};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

// JSON string escaping for the few free texts (renderer name, environment).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

struct PeerMode {
  std::string name;
  we::peer::Supersampling ss;
  bool edge_rule = false;
};

struct ModeResult {
  double wall_s = 0, cpu_s = 0, faults = 0;  // medians
  double psnr_db = 0, ssim = 0;              // against the golden renderer's image
};

struct FrameResult {
  int frame = 0;
  std::size_t images = 0;
  double golden_s = 0, golden_cpu_s = 0, golden_faults = 0;  // medians
  double prepare_s = 0;       // CPU seconds: prepare_references of the frame's cell (once a cell, untimed a frame)
  std::int64_t prepared = 0;  // primitives prepared (tiles or segments with a non-empty frustum)
  bool new_cell = false;      // the first measured frame of its cell (prepare_s was measured here)
  we::ibrw::RenderStats golden;
  std::vector<ModeResult> modes;
  we::peer::PeerFrameStats peer;
};

int run(int argc, char** argv) {
  std::string config_path, out;
  std::vector<std::string> sets;
  int frames = 5, stride = 30, repeat = 3;
  std::string supersampling = "x2";
  bool edge_rule = false, golden_only = false;
  const int threads = we::ibrw::available_cores();
  CLI::App app{
      "bench_peer: the golden renderer against Mesa's llvmpipe drawing the same reference images as "
      "triangle meshes, frame for frame"};
  app.add_option("-c,--config", config_path, "architecture config (YAML); default: the paper's defaults");
  app.add_option("--set", sets, "override one key, KEY=VALUE (repeatable)")->take_all();
  app.add_option("--frames", frames, "frames to measure")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--stride", stride, "path frames between measured frames (frames 0, K, 2K, ...)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--repeat", repeat, "timed renders of each frame by each renderer (median kept)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--supersampling", supersampling,
                 "llvmpipe's supersampling: x2 (twice the width and height, box-filtered down), msaa4, or both")
      ->check(CLI::IsMember({"x2", "msaa4", "both"}))
      ->capture_default_str();
  app.add_flag("--edge-rule", edge_rule,
               "also x2_edges: x2 with a geometry shader dropping triangles whose warped edge exceeds "
               "max_edge_locations (the kernels' per-frame rule), to see how much of the image difference it is");
  app.add_flag("--golden-only", golden_only,
               "time the golden renderer alone, without llvmpipe (no OpenGL needed): the same frames, warm-up "
               "and medians");
  app.add_option("-o,--out", out, "output folder (peer.json, peer.md, PNGs)")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  we::config::Config cfg = config_path.empty() ? we::config::Config() : we::config::Config::load(config_path);
  for (const auto& s : sets) cfg.set(s);
  cfg.set("sim.frames=0");  // the whole path; --frames and --stride choose from it
  cfg.validate();
  const we::scenes::Scene scene = we::scenes::Scene::open(cfg.text("scene.name"), cfg.real("scene.scale"));
  const std::vector<we::ibrw::Camera> path = we::host::output_path(cfg, scene);
  std::vector<int> chosen;
  for (int k = 0; k < frames && std::size_t(k) * stride < path.size(); ++k) chosen.push_back(k * stride);
  if (int(chosen.size()) < frames)
    throw std::invalid_argument(fmt::format("--frames {} --stride {}: path '{}' has only {} frames", frames, stride,
                                            cfg.text("scene.path"), path.size()));

  we::ibrw::RenderParams rp = we::host::render_params(cfg);
  rp.threads = threads;
  const auto res = cfg.resolution("output.resolution");
  std::optional<we::peer::GlPeer> peer;
  if (!golden_only) peer.emplace(res.width, res.height, rp.kernel);
  const std::string renderer = peer ? peer->renderer() : "none (--golden-only)";
  std::filesystem::create_directories(out);
  std::vector<PeerMode> modes;
  if (peer) {
    if (supersampling != "msaa4") modes.push_back({"x2", we::peer::Supersampling::x2});
    if (supersampling != "x2") modes.push_back({"msaa4", we::peer::Supersampling::msaa4});
    if (edge_rule) modes.push_back({"x2_edges", we::peer::Supersampling::x2, true});
  }
  const std::size_t nm = modes.size();

  std::vector<FrameResult> results;
  std::vector<std::size_t> loaded;  // scene images the peer holds, in handle order
  std::vector<std::shared_ptr<const we::ibrw::DepthImage>> held;
  std::vector<int> handles;
  std::vector<we::ibrw::ReferenceTiles> prepared;  // the golden renderer's retained tiles of the held images
  double prepare_s = 0;
  for (int f : chosen) {
    const we::ibrw::Camera& camera = path[std::size_t(f)];
    const std::vector<std::size_t> ids = scene.images_for(camera.center());
    const bool new_cell = ids != loaded;
    if (new_cell) {  // a new cell: load and upload its images (untimed)
      if (peer) peer->clear_images();
      held.clear();
      handles.clear();
      for (std::size_t i : ids) {
        held.push_back(scene.image(i));
        if (peer) handles.push_back(peer->add_image(*held.back()));
      }
      loaded = ids;
      // The golden renderer's retained mode, as the peer builds its meshes once an image: every
      // tile's frustum (or segment's frustum and mask) once a cell, on the render's threads.
      std::vector<const we::ibrw::DepthImage*> images;
      for (const auto& h : held) images.push_back(h.get());
      prepared.clear();
      prepare_s = timed([&] { prepared = we::ibrw::prepare_references(images, rp); }).cpu;
    }
    std::vector<const we::ibrw::ReferenceTiles*> refs;
    for (const auto& p : prepared) refs.push_back(&p);

    FrameResult r;
    r.frame = f;
    r.images = refs.size();
    r.prepare_s = prepare_s;
    r.new_cell = new_cell;
    for (const auto& p : prepared) r.prepared += std::int64_t(p.primitives().size());
    std::vector<double> golden_wall, golden_cpu, golden_faults;
    std::vector<std::vector<double>> peer_wall(nm), peer_cpu(nm), peer_faults(nm);
    we::ibrw::RenderResult golden;
    std::vector<we::ibrw::Image> peer_image(nm);
    for (int rep = 0; rep <= repeat; ++rep) {  // rep 0 warms both up (llvmpipe compiles its shaders)
      const Timing g = timed([&] { golden = we::ibrw::render_golden(refs, camera, rp); });
      if (rep) golden_wall.push_back(g.wall), golden_cpu.push_back(g.cpu), golden_faults.push_back(g.faults);
      for (std::size_t m = 0; m < nm; ++m) {
        const Timing p = timed([&] { r.peer = peer->render(handles, camera, modes[m].ss, modes[m].edge_rule); });
        if (rep) peer_wall[m].push_back(p.wall), peer_cpu[m].push_back(p.cpu), peer_faults[m].push_back(p.faults);
        if (rep == repeat) peer_image[m] = peer->read();
      }
    }
    r.golden_s = median(golden_wall);
    r.golden_cpu_s = median(golden_cpu);
    r.golden_faults = median(golden_faults);
    r.golden = golden.stats;
    we::scenes::write_png((std::filesystem::path(out) / fmt::format("frame{:04d}-golden.png", f)).string(),
                          golden.image);
    std::string line = fmt::format("bench_peer: frame {}: golden {:.1f} ms", f, 1e3 * r.golden_s);
    for (std::size_t m = 0; m < nm; ++m) {
      ModeResult mr;
      mr.wall_s = median(peer_wall[m]);
      mr.cpu_s = median(peer_cpu[m]);
      mr.faults = median(peer_faults[m]);
      mr.psnr_db = we::ibrw::psnr(golden.image, peer_image[m]);
      mr.ssim = we::ibrw::ssim(golden.image, peer_image[m]);
      we::scenes::write_png(
          (std::filesystem::path(out) / fmt::format("frame{:04d}-llvmpipe-{}.png", f, modes[m].name)).string(),
          peer_image[m]);
      line += fmt::format(", llvmpipe {} {:.1f} ms", modes[m].name, 1e3 * mr.wall_s);
      r.modes.push_back(mr);
    }
    results.push_back(r);
    std::cerr << line << "\n";
  }

  // peer.json: every figure of every frame; peer.md: the table.
  std::string json = "{\n";
  json += fmt::format("  \"renderer\": {},\n  \"LP_NUM_THREADS\": {},\n  \"GLIBC_TUNABLES\": {},\n", quoted(renderer),
                      quoted(env_or("LP_NUM_THREADS", "")), quoted(env_or("GLIBC_TUNABLES", "")));
  json += fmt::format("  \"scene\": {},\n  \"path\": {},\n  \"scale\": {},\n  \"width\": {},\n  \"height\": {},\n",
                      quoted(cfg.text("scene.name")), quoted(cfg.text("scene.path")), cfg.real("scene.scale"),
                      res.width, res.height);
  json += fmt::format("  \"golden_threads\": {},\n  \"repeat\": {},\n  \"frames\": [\n", threads, repeat);
  std::string md = fmt::format(
      "Golden renderer ({} threads) against llvmpipe ({}; LP_NUM_THREADS={}, GLIBC_TUNABLES={}), {} along {} at "
      "{}x{}, scene.scale {}: median of {} timed renders a frame after a warm-up. Wall: milliseconds from the call to "
      "its image (llvmpipe: through glFinish); CPU: the process's user + system CPU milliseconds meanwhile (every "
      "thread); page faults: the process's minor page faults meanwhile (memory touched afresh). ratio = golden time / "
      "llvmpipe time (target: at most 1/6 = 0.167, the golden renderer at least 6x "
      "faster). PSNR (dB) and SSIM of llvmpipe's image against the golden renderer's. tiles: primitives the golden "
      "renderer selected / tiles llvmpipe drew (the same rule: equal when both select alike).\n\n",
      threads, renderer, env_or("LP_NUM_THREADS", "unset"), env_or("GLIBC_TUNABLES", "unset"), cfg.text("scene.name"),
      cfg.text("scene.path"), res.width, res.height, cfg.real("scene.scale"), repeat);
  std::string head = "| frame | images | golden wall (ms) | golden CPU (ms) | golden page faults |",
              rule = "|---|---|---|---|---|";
  for (const PeerMode& m : modes) {
    head += fmt::format(
        " llvmpipe {0} wall (ms) | ratio {0} wall | llvmpipe {0} CPU (ms) | ratio {0} CPU | llvmpipe {0} "
        "page faults | PSNR {0} (dB) | SSIM {0} |",
        m.name);
    rule += "---|---|---|---|---|---|---|";
  }
  md += head + " target | tiles golden / llvmpipe | llvmpipe triangles |\n" + rule + "---|---|---|\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const FrameResult& r = results[k];
    json += fmt::format(
        "    {{\"frame\": {}, \"images\": {}, \"golden_s\": {:.6f}, \"golden_cpu_s\": {:.6f}, \"golden_page_faults\": "
        "{:.0f}, "
        "\"prepare_cpu_s\": {:.6f}, \"prepared_primitives\": {}, "
        "\"golden_primitives\": {}, \"golden_samples\": {}, \"golden_subsamples\": {}, \"peer_tiles\": {}, "
        "\"peer_samples\": {}, \"peer_triangles\": {}, \"peer_draw_ranges\": {}",
        r.frame, r.images, r.golden_s, r.golden_cpu_s, r.golden_faults, r.prepare_s, r.prepared, r.golden.primitives,
        r.golden.samples, r.golden.subsamples, r.peer.tiles, r.peer.samples, r.peer.triangles, r.peer.draw_ranges);
    md += fmt::format("| {} | {} | {:.1f} | {:.1f} | {:.0f} |", r.frame, r.images, 1e3 * r.golden_s,
                      1e3 * r.golden_cpu_s, r.golden_faults);
    for (std::size_t m = 0; m < nm; ++m) {
      const ModeResult& mr = r.modes[m];
      json += fmt::format(
          ", \"llvmpipe_{0}_s\": {1:.6f}, \"llvmpipe_{0}_cpu_s\": {2:.6f}, \"ratio_{0}\": {3:.6f}, \"ratio_{0}_cpu\": "
          "{4:.6f}, "
          "\"psnr_{0}_db\": {5:.3f}, \"ssim_{0}\": {6:.5f}, \"llvmpipe_{0}_page_faults\": {7:.0f}",
          modes[m].name, mr.wall_s, mr.cpu_s, r.golden_s / mr.wall_s, r.golden_cpu_s / mr.cpu_s, mr.psnr_db, mr.ssim,
          mr.faults);
      md += fmt::format(" {:.1f} | {:.3f} | {:.1f} | {:.3f} | {:.0f} | {:.2f} | {:.4f} |", 1e3 * mr.wall_s,
                        r.golden_s / mr.wall_s, 1e3 * mr.cpu_s, r.golden_cpu_s / mr.cpu_s, mr.faults, mr.psnr_db,
                        mr.ssim);
    }
    json += k + 1 < results.size() ? "},\n" : "}\n";
    md += fmt::format(" ≤ 0.167 | {} / {} | {} |\n", r.golden.primitives, r.peer.tiles, r.peer.triangles);
  }
  json += "  ]\n}\n";
  md +=
      "\nCPU time of preparing the frame's reference images for the golden renderer (every tile's frustum, or "
      "segment's frustum and mask; once a cell, untimed in the frames, as llvmpipe's meshes are built once an image), "
      "at the first measured frame of each cell:";
  std::string sep = " ";
  for (const FrameResult& r : results)
    if (r.new_cell)
      md += fmt::format("{}frame {} {:.1f} ms ({} primitives)", std::exchange(sep, ", "), r.frame, 1e3 * r.prepare_s,
                        r.prepared);
  md += ".\n";
  we::scenes::write_file_atomically(std::filesystem::path(out) / "peer.json", json);
  we::scenes::write_file_atomically(std::filesystem::path(out) / "peer.md", md);
  std::cout << md;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const we::peer::GlError& e) {
    std::cerr << "bench_peer: error: " << e.what() << "\n";
    return 1;
  } catch (const we::config::ConfigError& e) {  // the user's input: exit code 2
    std::cerr << "bench_peer: error: " << e.what() << "\n";
    return 2;
  } catch (const we::scenes::SceneError& e) {
    std::cerr << "bench_peer: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "bench_peer: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench_peer: error: " << e.what() << "\n";
    return 1;
  }
}
