// `warpengine-sim render`: one frame by the golden renderer, the kernels without the architecture,
// from the reference images of the camera's cell; written as EXR and PNG and measured against the
// ray-cast ground truth (with --truth, against a photograph of the view; with --no-truth, unmeasured).
#include <fmt/format.h>

#include <chrono>
#include <memory>

#include "host/host_model.hpp"
#include "model/config/quoting.hpp"
#include "model/ibrw/render.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/png_image.hpp"
#include "scenes/scene.hpp"
#include "testbench/cli/app.hpp"
#include "testbench/cli/run_folder.hpp"
#include "testbench/cli/truth.hpp"

namespace we::cli {

namespace {

struct RenderOptions {
  ConfigOptions config;
  std::string scene, path, truth, out = "runs/render";
  int frame = 0;
  PoseOptions pose;
  bool no_truth = false;
};

// The output camera: the pose given, else the path's frame.
ibrw::Camera render_camera(const RenderOptions& opts, const config::Config& cfg, const scenes::Scene& scene) {
  if (opts.pose.given()) {
    const scenes::Pose pose = opts.pose.pose();
    return host::output_camera(cfg, ibrw::Camera(1, 1, {}, pose.rotation, pose.eye));
  }
  const auto path = scene.path_cameras(cfg.text("scene.path"), cfg.real("output.rate"));
  if (opts.frame >= static_cast<int>(path.size()))
    throw std::invalid_argument(
        fmt::format("--frame {}: path '{}' has frames 0 to {}", opts.frame, cfg.text("scene.path"), path.size() - 1));
  return host::output_camera(cfg, path[static_cast<std::size_t>(opts.frame)]);
}

// What the frame's figures say of its quality, against the truth it had.
std::string quality_line(const FrameTruth& truth, const ImageFigures& fig, const config::Config& cfg) {
  const std::string holes = fmt::format("holes {:.4f} of the pixels", *fig.hole_fraction);
  if (truth.ray_cast())
    return fmt::format(
        "PSNR {:.2f} dB, SSIM {:.4f}, {} (against the ray-cast truth, {}x{} rays a pixel); over "
        "the pixels covered PSNR {:.2f} dB, SSIM {:.4f}",
        *fig.psnr_db, *fig.ssim, holes, cfg.integer("warpbuffer.supersampling"),
        cfg.integer("warpbuffer.supersampling"), *fig.psnr_covered_db, *fig.ssim_covered);
  if (truth.enabled())
    return fmt::format(
        "PSNR {:.2f} dB, SSIM {:.4f} against {}; over the {:.4f} of the pixels covered PSNR {:.2f} "
        "dB, SSIM {:.4f}",
        *fig.psnr_db, *fig.ssim, config::shown(truth.what(), config::kShownPath), *fig.covered_fraction,
        *fig.psnr_covered_db, *fig.ssim_covered);
  return holes;
}

void run_render(const RenderOptions& opts, const Invocation& invocation) {
  RunFolder folder(opts.out);
  ConfigOptions co = opts.config;
  if (!opts.scene.empty()) co.sets.insert(co.sets.begin(), "scene.name=" + opts.scene);
  if (!opts.path.empty()) co.sets.insert(co.sets.begin(), "scene.path=" + opts.path);
  const config::Config cfg = co.resolve();
  const scenes::Scene scene = open_scene(cfg);
  // Checked before the frame is rendered: a scene with no truth, a --truth that is not there.
  const FrameTruth truth(cfg, scene, opts.no_truth, opts.truth, !opts.pose.given(),
                         static_cast<std::size_t>(opts.frame), 1);
  const ibrw::Camera camera = render_camera(opts, cfg, scene);

  std::vector<std::shared_ptr<const ibrw::DepthImage>> held;
  std::vector<const ibrw::DepthImage*> refs;
  for (std::size_t i : scene.images_for(camera.center())) {
    held.push_back(scene.image(i));
    refs.push_back(held.back().get());
  }
  const ibrw::RenderResult r = ibrw::render_golden(refs, camera, host::render_params(cfg));
  scenes::write_color_image(folder.path("render.exr").string(), camera, r.image);
  scenes::write_png(folder.path("render.png").string(), r.image);
  ibrw::Image truth_image;
  const ImageFigures fig = truth.judge(static_cast<std::size_t>(opts.frame), camera, r.image, r.holes, &truth_image);
  if (truth.ray_cast()) scenes::write_png(folder.path("truth.png").string(), truth_image);
  const std::string text = fmt::format(
      "{} {} reference images, {} reconstruction, {}x{}\n"
      "  {}\n"
      "  {} primitives, {} bin entries, {} samples, {} subsamples, n = {:.2f} subsamples a sample\n",
      cfg.text("scene.name"), refs.size(), cfg.choice("reconstruction.method"), camera.width(), camera.height(),
      quality_line(truth, fig, cfg), r.stats.primitives, r.stats.bin_entries, r.stats.samples, r.stats.subsamples,
      r.stats.n);
  folder.write("render.txt", text);
  fmt::print("{}", text);
  fmt::print("outputs: {}\n", finish(folder, cfg, invocation.command_line, invocation.start).string());
}

}  // namespace

void add_render_command(CLI::App& app, int argc, char** argv) {
  auto [cmd, opts] = add_config_command<RenderOptions>(
      app, "render", "render one frame with the golden renderer (no architecture) and compare it with the ground truth",
      argc, argv, run_render);
  cmd->add_option("--scene", opts->scene, "the scene (sets scene.name)");
  cmd->add_option("--path", opts->path, "the camera path (sets scene.path)");
  cmd->add_option("--frame", opts->frame, "frame of the path, from 0")->check(CLI::NonNegativeNumber);
  add_pose_options(*cmd, opts->pose);
  auto* no_truth = cmd->add_flag("--no-truth", opts->no_truth,
                                 "no ground truth (an image-only scene): write the "
                                 "frame, print what it can without PSNR and SSIM");
  cmd->add_option("--truth", opts->truth,
                  "compare with this image of the view (PNG, JPEG or EXR; a photograph) instead "
                  "of the ray-cast truth: PSNR and SSIM over all pixels and over those covered")
      ->excludes(no_truth);
  cmd->add_option("-o,--out", opts->out,
                  "output folder (render.exr, render.png, truth.png, config.yaml, manifest.json)")
      ->capture_default_str();
}

}  // namespace we::cli
