// bench_peer: the golden renderer against the llvmpipe peer, frame for frame, in one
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

// The command line's choices.
struct Options {
  std::string config_path, out;
  std::vector<std::string> sets;
  int frames = 5, stride = 30, repeat = 3;
  std::string supersampling = "x2";
  bool edge_rule = false, golden_only = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("-c,--config", o.config_path, "architecture config (YAML); default: the paper's defaults");
  app.add_option("--set", o.sets, "override one key, KEY=VALUE (repeatable)")->take_all();
  app.add_option("--frames", o.frames, "frames to measure")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--stride", o.stride, "path frames between measured frames (frames 0, K, 2K, ...)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--repeat", o.repeat, "timed renders of each frame by each renderer (median kept)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--supersampling", o.supersampling,
                 "llvmpipe's supersampling: x2 (twice the width and height, box-filtered down), msaa4, or both")
      ->check(CLI::IsMember({"x2", "msaa4", "both"}))
      ->capture_default_str();
  app.add_flag("--edge-rule", o.edge_rule,
               "also x2_edges: x2 with a geometry shader dropping triangles whose warped edge exceeds "
               "max_edge_locations (the kernels' per-frame rule), to see how much of the image difference it is");
  app.add_flag("--golden-only", o.golden_only,
               "time the golden renderer alone, without llvmpipe (no OpenGL needed): the same frames, warm-up "
               "and medians");
  app.add_option("-o,--out", o.out, "output folder (peer.json, peer.md, PNGs)")->required();
}

// What every frame is measured with: the config, its scene and path, the frames chosen from it,
// the render parameters and the peer with its modes (none at --golden-only).
struct Bench {
  Options o;
  int threads = 0;
  we::config::Config cfg;
  std::optional<we::scenes::Scene> scene;
  std::vector<we::ibrw::Camera> path;
  std::vector<int> chosen;
  we::ibrw::RenderParams rp;
  we::config::Resolution res;
  std::optional<we::peer::GlPeer> peer;
  std::string renderer;
  std::vector<PeerMode> modes;
};

void open_scene_and_frames(Bench& b) {
  const Options& o = b.o;
  b.cfg = o.config_path.empty() ? we::config::Config() : we::config::Config::load(o.config_path);
  for (const auto& s : o.sets) b.cfg.set(s);
  b.cfg.set("sim.frames=0");  // the whole path; --frames and --stride choose from it
  b.cfg.validate();
  b.scene.emplace(we::scenes::Scene::open(b.cfg.text("scene.name"), b.cfg.real("scene.scale")));
  b.path = we::host::output_path(b.cfg, *b.scene);
  for (int k = 0; k < o.frames && std::size_t(k) * o.stride < b.path.size(); ++k) b.chosen.push_back(k * o.stride);
  if (int(b.chosen.size()) < o.frames)
    throw std::invalid_argument(fmt::format("--frames {} --stride {}: path '{}' has only {} frames", o.frames, o.stride,
                                            b.cfg.text("scene.path"), b.path.size()));
}

void open_peer(Bench& b) {
  b.rp = we::host::render_params(b.cfg);
  b.rp.threads = b.threads;
  b.res = b.cfg.resolution("output.resolution");
  if (!b.o.golden_only) b.peer.emplace(b.res.width, b.res.height, b.rp.kernel);
  b.renderer = b.peer ? b.peer->renderer() : "none (--golden-only)";
  std::filesystem::create_directories(b.o.out);
  if (b.peer) {
    if (b.o.supersampling != "msaa4") b.modes.push_back({"x2", we::peer::Supersampling::x2});
    if (b.o.supersampling != "x2") b.modes.push_back({"msaa4", we::peer::Supersampling::msaa4});
    if (b.o.edge_rule) b.modes.push_back({"x2_edges", we::peer::Supersampling::x2, true});
  }
}

// The reference images of the frame's cell, as both renderers hold them: loaded, uploaded to the
// peer and prepared for the golden renderer once a cell, untimed.
struct HeldCell {
  std::vector<std::size_t> loaded;  // scene images the peer holds, in handle order
  std::vector<std::shared_ptr<const we::ibrw::DepthImage>> held;
  std::vector<int> handles;
  std::vector<we::ibrw::ReferenceTiles> prepared;  // the golden renderer's retained tiles of the held images
  double prepare_s = 0;

  // Whether the camera is in a new cell (its images then loaded).
  bool hold_for(Bench& b, const we::ibrw::Camera& camera) {
    const std::vector<std::size_t> ids = b.scene->images_for(camera.center());
    if (ids == loaded) return false;
    if (b.peer) b.peer->clear_images();
    held.clear();
    handles.clear();
    for (std::size_t i : ids) {
      held.push_back(b.scene->image(i));
      if (b.peer) handles.push_back(b.peer->add_image(*held.back()));
    }
    loaded = ids;
    // The golden renderer's retained mode, as the peer builds its meshes once an image: every
    // tile's frustum (or segment's frustum and mask) once a cell, on the render's threads.
    std::vector<const we::ibrw::DepthImage*> images;
    for (const auto& h : held) images.push_back(h.get());
    prepared.clear();
    prepare_s = timed([&] { prepared = we::ibrw::prepare_references(images, b.rp); }).cpu;
    return true;
  }
};

// The timings of one frame's renders after the warm-up, and the last render's images.
struct FrameTimings {
  std::vector<double> golden_wall, golden_cpu, golden_faults;
  std::vector<std::vector<double>> peer_wall, peer_cpu, peer_faults;
  we::ibrw::RenderResult golden;
  std::vector<we::ibrw::Image> peer_image;
};

FrameTimings time_renders(Bench& b, const std::vector<const we::ibrw::ReferenceTiles*>& refs, const HeldCell& cell,
                          const we::ibrw::Camera& camera, FrameResult& r) {
  const std::size_t nm = b.modes.size();
  FrameTimings t;
  t.peer_wall.resize(nm), t.peer_cpu.resize(nm), t.peer_faults.resize(nm), t.peer_image.resize(nm);
  for (int rep = 0; rep <= b.o.repeat; ++rep) {  // rep 0 warms both up (llvmpipe compiles its shaders)
    const Timing g = timed([&] { t.golden = we::ibrw::render_golden(refs, camera, b.rp); });
    if (rep) t.golden_wall.push_back(g.wall), t.golden_cpu.push_back(g.cpu), t.golden_faults.push_back(g.faults);
    for (std::size_t m = 0; m < nm; ++m) {
      const Timing p =
          timed([&] { r.peer = b.peer->render(cell.handles, camera, b.modes[m].ss, b.modes[m].edge_rule); });
      if (rep) t.peer_wall[m].push_back(p.wall), t.peer_cpu[m].push_back(p.cpu), t.peer_faults[m].push_back(p.faults);
      if (rep == b.o.repeat) t.peer_image[m] = b.peer->read();
    }
  }
  return t;
}

// One chosen frame by both renderers: timed, its images written and compared; a line on stderr.
FrameResult measure_frame(Bench& b, HeldCell& cell, int f) {
  const we::ibrw::Camera& camera = b.path[std::size_t(f)];
  const bool new_cell = cell.hold_for(b, camera);
  std::vector<const we::ibrw::ReferenceTiles*> refs;
  for (const auto& p : cell.prepared) refs.push_back(&p);

  FrameResult r;
  r.frame = f;
  r.images = refs.size();
  r.prepare_s = cell.prepare_s;
  r.new_cell = new_cell;
  for (const auto& p : cell.prepared) r.prepared += std::int64_t(p.primitives().size());
  const FrameTimings t = time_renders(b, refs, cell, camera, r);
  r.golden_s = median(t.golden_wall);
  r.golden_cpu_s = median(t.golden_cpu);
  r.golden_faults = median(t.golden_faults);
  r.golden = t.golden.stats;
  we::scenes::write_png((std::filesystem::path(b.o.out) / fmt::format("frame{:04d}-golden.png", f)).string(),
                        t.golden.image);
  std::string line = fmt::format("bench_peer: frame {}: golden {:.1f} ms", f, 1e3 * r.golden_s);
  for (std::size_t m = 0; m < b.modes.size(); ++m) {
    ModeResult mr;
    mr.wall_s = median(t.peer_wall[m]);
    mr.cpu_s = median(t.peer_cpu[m]);
    mr.faults = median(t.peer_faults[m]);
    mr.psnr_db = we::ibrw::psnr(t.golden.image, t.peer_image[m]);
    mr.ssim = we::ibrw::ssim(t.golden.image, t.peer_image[m]);
    we::scenes::write_png(
        (std::filesystem::path(b.o.out) / fmt::format("frame{:04d}-llvmpipe-{}.png", f, b.modes[m].name)).string(),
        t.peer_image[m]);
    line += fmt::format(", llvmpipe {} {:.1f} ms", b.modes[m].name, 1e3 * mr.wall_s);
    r.modes.push_back(mr);
  }
  std::cerr << line << "\n";
  return r;
}

// peer.json: every figure of every frame.
std::string peer_json(const Bench& b, const std::vector<FrameResult>& results) {
  std::string json = "{\n";
  json += fmt::format("  \"renderer\": {},\n  \"LP_NUM_THREADS\": {},\n  \"GLIBC_TUNABLES\": {},\n", quoted(b.renderer),
                      quoted(env_or("LP_NUM_THREADS", "")), quoted(env_or("GLIBC_TUNABLES", "")));
  json += fmt::format("  \"scene\": {},\n  \"path\": {},\n  \"scale\": {},\n  \"width\": {},\n  \"height\": {},\n",
                      quoted(b.cfg.text("scene.name")), quoted(b.cfg.text("scene.path")), b.cfg.real("scene.scale"),
                      b.res.width, b.res.height);
  json += fmt::format("  \"golden_threads\": {},\n  \"repeat\": {},\n  \"frames\": [\n", b.threads, b.o.repeat);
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
    for (std::size_t m = 0; m < b.modes.size(); ++m) {
      const ModeResult& mr = r.modes[m];
      json += fmt::format(
          ", \"llvmpipe_{0}_s\": {1:.6f}, \"llvmpipe_{0}_cpu_s\": {2:.6f}, \"ratio_{0}\": {3:.6f}, \"ratio_{0}_cpu\": "
          "{4:.6f}, "
          "\"psnr_{0}_db\": {5:.3f}, \"ssim_{0}\": {6:.5f}, \"llvmpipe_{0}_page_faults\": {7:.0f}",
          b.modes[m].name, mr.wall_s, mr.cpu_s, r.golden_s / mr.wall_s, r.golden_cpu_s / mr.cpu_s, mr.psnr_db, mr.ssim,
          mr.faults);
    }
    json += k + 1 < results.size() ? "},\n" : "}\n";
  }
  return json + "  ]\n}\n";
}

// peer.md: what was measured and how, then the table, then the cells' preparation.
std::string peer_md(const Bench& b, const std::vector<FrameResult>& results) {
  std::string md = fmt::format(
      "Golden renderer ({} threads) against llvmpipe ({}; LP_NUM_THREADS={}, GLIBC_TUNABLES={}), {} along {} at "
      "{}x{}, scene.scale {}: median of {} timed renders a frame after a warm-up. Wall: milliseconds from the call to "
      "its image (llvmpipe: through glFinish); CPU: the process's user + system CPU milliseconds meanwhile (every "
      "thread); page faults: the process's minor page faults meanwhile (memory touched afresh). ratio = golden time / "
      "llvmpipe time (target: at most 1/6 = 0.167, the golden renderer at least 6x "
      "faster). PSNR (dB) and SSIM of llvmpipe's image against the golden renderer's. tiles: primitives the golden "
      "renderer selected / tiles llvmpipe drew (the same rule: equal when both select alike).\n\n",
      b.threads, b.renderer, env_or("LP_NUM_THREADS", "unset"), env_or("GLIBC_TUNABLES", "unset"),
      b.cfg.text("scene.name"), b.cfg.text("scene.path"), b.res.width, b.res.height, b.cfg.real("scene.scale"),
      b.o.repeat);
  std::string head = "| frame | images | golden wall (ms) | golden CPU (ms) | golden page faults |",
              rule = "|---|---|---|---|---|";
  for (const PeerMode& m : b.modes) {
    head += fmt::format(
        " llvmpipe {0} wall (ms) | ratio {0} wall | llvmpipe {0} CPU (ms) | ratio {0} CPU | llvmpipe {0} "
        "page faults | PSNR {0} (dB) | SSIM {0} |",
        m.name);
    rule += "---|---|---|---|---|---|---|";
  }
  md += head + " target | tiles golden / llvmpipe | llvmpipe triangles |\n" + rule + "---|---|---|\n";
  for (const FrameResult& r : results) {
    md += fmt::format("| {} | {} | {:.1f} | {:.1f} | {:.0f} |", r.frame, r.images, 1e3 * r.golden_s,
                      1e3 * r.golden_cpu_s, r.golden_faults);
    for (const ModeResult& mr : r.modes)
      md += fmt::format(" {:.1f} | {:.3f} | {:.1f} | {:.3f} | {:.0f} | {:.2f} | {:.4f} |", 1e3 * mr.wall_s,
                        r.golden_s / mr.wall_s, 1e3 * mr.cpu_s, r.golden_cpu_s / mr.cpu_s, mr.faults, mr.psnr_db,
                        mr.ssim);
    md += fmt::format(" ≤ 0.167 | {} / {} | {} |\n", r.golden.primitives, r.peer.tiles, r.peer.triangles);
  }
  md +=
      "\nCPU time of preparing the frame's reference images for the golden renderer (every tile's frustum, or "
      "segment's frustum and mask; once a cell, untimed in the frames, as llvmpipe's meshes are built once an image), "
      "at the first measured frame of each cell:";
  std::string sep = " ";
  for (const FrameResult& r : results)
    if (r.new_cell)
      md += fmt::format("{}frame {} {:.1f} ms ({} primitives)", std::exchange(sep, ", "), r.frame, 1e3 * r.prepare_s,
                        r.prepared);
  return md + ".\n";
}

int run(int argc, char** argv) {
  Bench b;
  b.threads = we::ibrw::available_cores();
  CLI::App app{
      "bench_peer: the golden renderer against Mesa's llvmpipe drawing the same reference images as "
      "triangle meshes, frame for frame"};
  add_options(app, b.o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  open_scene_and_frames(b);
  open_peer(b);
  std::vector<FrameResult> results;
  HeldCell cell;
  for (int f : b.chosen) results.push_back(measure_frame(b, cell, f));
  const std::string md = peer_md(b, results);
  we::scenes::write_file_atomically(std::filesystem::path(b.o.out) / "peer.json", peer_json(b, results));
  we::scenes::write_file_atomically(std::filesystem::path(b.o.out) / "peer.md", md);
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
