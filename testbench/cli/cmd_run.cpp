// `warpengine-sim run`: the main job. The host plans each frame of the scene's path, the engine
// simulates it, and the run folder gets the frames, stats.csv, summary.json, trace.vcd (or .fst), the
// resolved config and the manifest.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <future>
#include <memory>

#include "host/frame_renderer.hpp"
#include "host/host_model.hpp"
#include "model/engine/warp_engine.hpp"
#include "scenes/scene.hpp"
#include "testbench/cli/app.hpp"
#include "testbench/cli/fidelity_auto.hpp"
#include "testbench/cli/frame_writer.hpp"
#include "testbench/cli/run_folder.hpp"
#include "testbench/cli/run_memory.hpp"
#include "testbench/cli/run_stats.hpp"
#include "testbench/cli/trace_file.hpp"
#include "testbench/cli/truth.hpp"
#include "testbench/harness/subsample_spreads.hpp"

namespace we::cli {
namespace {

// Frames of the path, planned by the host one at a time as the engine asks for them; a finished
// frame is compared with ground truth, and its image handed to the writer, before the next is
// planned. At the image detail the host's plan renders every region of the frame whole on
// sim.threads workers (the counts come from that render: FrameRenderer), and the quadrants of the
// regions split allocation cuts render from when the frame is handed out until it is done, while
// the engine simulates its timing. The host plans the next frame on a thread of its own meanwhile,
// when it is in the same cell (so memory holds one cell's images): frames are planned in path
// order either way, so the plans are the same.
class PathSource final : public contract::FrameSource {
 public:
  PathSource(const config::Config& cfg, const scenes::Scene& scene, std::vector<ibrw::Camera> cameras,
             const RunFolder& folder, const FrameTruth& truth)
      : cfg_(cfg),
        scene_(scene),
        cameras_(std::move(cameras)),
        folder_(folder),
        host_(cfg, scene),
        detail_(cfg.choice("sim.detail")),
        truth_(truth),
        threads_(host::worker_threads(cfg)),
        start_(std::chrono::steady_clock::now()) {
    // At `at` the sample processors' loads follow the frame's real subsamples where the detail
    // warps tiles, counted from the warps it makes anyway: at the image detail as the workers
    // render, at counts by the host's counting warps (only at `at`: lt and analytic do not model
    // the sample processors' queues, so they are not counted there).
    if (cfg.choice("sim.fidelity") == "at") {
      if (detail_ == "image") rendered_spread_ = std::make_unique<harness::RenderedSpread>();
      if (detail_ == "counts") warped_spread_ = std::make_unique<harness::HostFrameSpread>(cfg);
    }
  }

  // An error or a SIGINT ends the path early: no more frames, and finish() says why. (An
  // exception must not cross the SystemC kernel, which would turn it into a multi-line report.)
  const contract::FrameJob* next() override {
    if (next_ >= cameras_.size() || failure_ || interrupted()) return nullptr;
    try {
      current_.renderer.reset();  // before the frame it renders
      current_ = ahead_.valid() ? ahead_.get() : plan(next_);
      ++next_;
      if (next_ < cameras_.size() && same_cell(next_ - 1, next_))
        ahead_ = std::async(std::launch::async, [this, k = next_] { return plan(k); });
      if (warped_spread_) warped_spread_->set_frame(*current_.frame);
      if (current_.renderer) {
        current_.renderer->start(*current_.frame);
        if (rendered_spread_) rendered_spread_->set_frame(*current_.renderer, *current_.loads);
      }
      return &current_.frame->job;
    } catch (...) {
      failure_ = std::current_exception();
      return nullptr;
    }
  }

  void done(const contract::FrameJob& job, double) override {
    try {
      record(job);
    } catch (...) {
      if (!failure_) failure_ = std::current_exception();
    }
  }

  // Waits for the frames' files; rethrows the error that ended the path, or throws Interrupted
  // when a SIGINT did.
  void finish() {
    if (shown_ && records_.size() < cameras_.size()) std::fprintf(stderr, "\n");  // end the progress line
    if (failure_) std::rethrow_exception(failure_);
    writer_.finish();
    if (records_.size() < cameras_.size())
      throw Interrupted(
          fmt::format("{} of {} frames done, {} not simulated; {} not written ({}), its temporary "
                      "folder removed",
                      records_.size(), cameras_.size(), cameras_.size() - records_.size(), folder_.target().string(),
                      std::filesystem::exists(folder_.target()) ? "the earlier run there is untouched"
                                                                : "there was no earlier run there"));
  }

  std::vector<FrameRecord>& records() { return records_; }
  // When the first frame was done (its image made and judged): the run's start-up ends there.
  std::chrono::steady_clock::time_point first_done() const { return first_done_; }
  model::SubsampleSpread* spread() {
    if (rendered_spread_) return rendered_spread_.get();
    return warped_spread_.get();
  }

 private:
  // A planned frame and, at the image detail, its renderer (its first pass done) and the loads it
  // counts at `at`.
  struct Planned {
    std::unique_ptr<host::HostFrame> frame;
    std::unique_ptr<harness::RenderedLoads> loads;
    std::unique_ptr<host::FrameRenderer> renderer;  // destroyed (its workers joined) before what it uses
  };
  Planned plan(std::size_t k) {
    Planned p;
    if (detail_ == "image") {
      if (rendered_spread_) p.loads = std::make_unique<harness::RenderedLoads>(cfg_);
      p.renderer = std::make_unique<host::FrameRenderer>(cfg_, threads_, p.loads.get());
    }
    const host::PlanDetail detail =
        p.renderer               ? host::PlanDetail::rendered(*p.renderer)
        : detail_ == "predicted" ? host::PlanDetail::predicted()
                                 : host::PlanDetail::counted(warped_spread_ ? &warped_spread_->banks() : nullptr);
    p.frame = std::make_unique<host::HostFrame>(host_.plan(cameras_[k], static_cast<int>(k), detail));
    return p;
  }
  bool same_cell(std::size_t a, std::size_t b) const {
    return scene_.images_for(cameras_[a].center()) == scene_.images_for(cameras_[b].center());
  }

  void record(const contract::FrameJob& job) {
    FrameRecord r;
    r.host = current_.frame->figures;
    if (host::FrameRenderer* renderer = current_.renderer.get()) {
      renderer->finish();
      const std::string base = fmt::format("frames/{:04d}", job.frame);
      writer_.add(folder_.path(base + ".png").string(), folder_.path(base + ".exr").string(), current_.frame->camera,
                  renderer->image());
      r.image = truth_.judge(static_cast<std::size_t>(job.frame), current_.frame->camera, renderer->image(),
                             renderer->holes());
    }
    if (records_.empty()) first_done_ = std::chrono::steady_clock::now();
    records_.push_back(r);
    progress();
  }

  void progress() {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (s < 2 && next_ < cameras_.size()) return;
    shown_ = true;
    const double eta = s / double(next_) * double(cameras_.size() - next_);
    std::fprintf(stderr, "\rwarpengine-sim: frame %zu/%zu, %.1f s, about %.0f s left   ", next_, cameras_.size(), s,
                 eta);
    if (next_ == cameras_.size()) std::fprintf(stderr, "\n");
  }

  const config::Config& cfg_;
  const scenes::Scene& scene_;
  std::vector<ibrw::Camera> cameras_;
  const RunFolder& folder_;
  host::HostModel host_;
  std::string detail_;
  const FrameTruth& truth_;
  int threads_;
  std::chrono::steady_clock::time_point start_, first_done_;
  std::size_t next_ = 0;
  std::unique_ptr<harness::RenderedSpread> rendered_spread_;
  std::unique_ptr<harness::HostFrameSpread> warped_spread_;
  FrameWriter writer_;
  Planned current_;  // the frame the engine has
  std::vector<FrameRecord> records_;
  std::exception_ptr failure_;
  bool shown_ = false;          // a progress line is on stderr
  std::future<Planned> ahead_;  // frame next_, being planned; joined first when destroyed
};

}  // namespace

void add_stats_command(CLI::App& app) {
  auto* stats = app.add_subcommand("stats", "the figures a run writes");
  stats->require_subcommand(1);
  auto json = std::make_shared<bool>(false);
  auto* docs = stats->add_subcommand("docs",
                                     "every figure of stats.csv and summary.json with its unit and definition, "
                                     "in Markdown (as in docs/outputs.md)");
  docs->add_flag("--json", *json, "as JSON instead: {\"frame\": [{name, unit, description}...], \"summary\": [...]}");
  docs->callback([json] { fmt::print("{}", *json ? figures_json() : figures_markdown()); });
}

namespace {

struct RunOptions {
  ConfigOptions config;
  std::string out = "runs/latest";
  std::string truth;
  bool no_truth = false;
};

// sim.fidelity auto: calibrate, then run at the choice; config.yaml keeps `auto`, the manifest the choice.
config::Config run_fidelity(const config::Config& asked, nlohmann::ordered_json& manifest_extra) {
  config::Config cfg = asked;
  if (asked.choice("sim.fidelity") != "auto") return cfg;
  const FidelityChoice c = choose_fidelity(asked, std::filesystem::read_symlink("/proc/self/exe").string());
  cfg.set("sim.fidelity=" + c.fidelity);
  manifest_extra = c.manifest_fields(asked.real("sim.auto_bound"));
  fmt::print(stderr, "warpengine-sim: sim.fidelity auto chose {} ({:.3f}% frame-time error against at on {} frames)\n",
             c.fidelity, c.error_pct, c.frames);
  return cfg;
}

void write_run_tables(RunFolder& folder, const std::vector<FrameRecord>& records, const RunSummary& summary,
                      const config::Config& cfg) {
  folder.write("stats.csv", stats_csv(records));
  folder.write("nodes.csv", nodes_csv(records));
  folder.write("links.csv", links_csv(records));
  folder.write("summary.json", summary_json(summary, cfg));
}

void run_path(const RunOptions& opts, const Invocation& invocation) {
  RunFolder folder(opts.out);
  const config::Config asked = opts.config.resolve();
  const std::string vcd2fst = trace_converter(asked);  // before any work: sim.trace_format fst needs it
  const scenes::Scene scene = open_scene(asked);
  if (!opts.truth.empty() && asked.choice("sim.detail") != "image")
    throw std::invalid_argument(
        fmt::format("--truth: sim.detail is {}, which renders no frames to judge; expected "
                    "sim.detail: image",
                    asked.choice("sim.detail")));
  const std::size_t frames = host::output_frames(asked, scene);
  // Checked before any frame is made; only the image detail renders frames to judge.
  const FrameTruth truth(asked, scene, opts.no_truth || asked.choice("sim.detail") != "image", opts.truth, true, 0,
                         frames);
  refuse_if_too_big(estimate_path_memory(asked, frames), available_memory());
  const std::vector<ibrw::Camera> cameras = host::output_path(asked, scene);
  refuse_if_too_big(estimate_run_memory(asked, scene, cameras, truth.ray_cast()), available_memory());
  nlohmann::ordered_json manifest_extra = nlohmann::ordered_json::object();
  const config::Config cfg = run_fidelity(asked, manifest_extra);

  const InterruptScope sigint;
  PathSource source(cfg, scene, cameras, folder, truth);
  const bool trace = cfg.flag("sim.trace") && cfg.choice("sim.fidelity") != "analytic";
  const auto engine =
      model::simulate(cfg, source, trace ? folder.path("trace").string() : std::string(), source.spread());
  source.finish();
  if (trace && !vcd2fst.empty()) convert_trace(folder.path("trace"), vcd2fst);
  auto& records = source.records();
  for (std::size_t i = 0; i < records.size() && i < engine.size(); ++i) records[i].engine = engine[i];

  const RunSummary summary = summarize(records, truth.what());
  write_run_tables(folder, records, summary, cfg);
  // Start-up apart from a frame's cost, as scripts/bench parts them: opening the scene, loading its
  // images and the first frame take this long; the frames after it take the rest of the wall time.
  if (!records.empty())
    manifest_extra["first_frame_wall_s"] =
        std::round(std::chrono::duration<double>(source.first_done() - invocation.start).count() * 1e3) / 1e3;
  const auto& where = finish(folder, asked, invocation.command_line, invocation.start, manifest_extra);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - invocation.start).count();
  fmt::print("{}", summary_table(summary, cfg));
  fmt::print("  {:<44} {:>12.1f} s ({:.3f} s a frame)\n", "wall time", wall,
             records.empty() ? 0.0 : wall / double(records.size()));
  fmt::print("outputs: {}\n", where.string());
}

}  // namespace

void add_run_command(CLI::App& app, int argc, char** argv) {
  auto [cmd, opts] = add_config_command<RunOptions>(
      app, "run",
      "simulate the scene's path through the WarpEngine and write a run folder "
      "(frames, stats.csv, nodes.csv, links.csv, summary.json, trace.vcd or .fst, config.yaml, manifest.json)",
      argc, argv, run_path);
  cmd->add_option("-o,--out", opts->out, "the run folder (replaced whole when the run completes)")
      ->capture_default_str();
  auto* no_truth = cmd->add_flag("--no-truth", opts->no_truth,
                                 "no truth (an image-only scene): write the frames, "
                                 "every figure but PSNR and SSIM");
  cmd->add_option("--truth", opts->truth,
                  "judge each frame by a photograph of its view instead of the ray-cast truth: "
                  "a pattern with {frame} (or {frame:04}), or a folder whose images sorted by "
                  "name are the frames' (PNG, JPEG or EXR); PSNR and SSIM over all pixels and "
                  "over those covered")
      ->excludes(no_truth);
}

}  // namespace we::cli
