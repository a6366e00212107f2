// `warpengine-sim render`: one frame by the golden renderer, the kernels without the architecture,
// from the reference images of the camera's cell; written as EXR and PNG and measured against the
// ray-cast ground truth (with --truth, against a photograph of the view; with --no-truth, unmeasured).
#include <chrono>
#include <memory>

#include <fmt/format.h>

#include "host/host_model.hpp"
#include "model/ibrw/metrics.hpp"
#include "model/ibrw/render.hpp"
#include "model/config/quoting.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/import.hpp"
#include "scenes/scene.hpp"
#include "testbench/cli/app.hpp"
#include "testbench/cli/run_folder.hpp"

namespace we::cli {

void add_render_command(CLI::App& app, int argc, char** argv) {
  struct Options {
    ConfigOptions config;
    std::string scene, path, truth, out = "runs/render";
    int frame = 0;
    std::vector<double> eye, target;
    bool no_truth = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("render", "render one frame with the golden renderer (no architecture) and compare "
                                           "it with the ground truth");
  add_config_options(*cmd, opts->config);
  cmd->add_option("--scene", opts->scene, "the scene (sets scene.name)");
  cmd->add_option("--path", opts->path, "the camera path (sets scene.path)");
  cmd->add_option("--frame", opts->frame, "frame of the path, from 0")->check(CLI::NonNegativeNumber);
  auto* eye = cmd->add_option("--eye", opts->eye, "a camera given directly: its centre X,Y,Z")->delimiter(',')->expected(3);
  cmd->add_option("--target", opts->target, "... and the point it looks at X,Y,Z")->delimiter(',')->expected(3)->needs(eye);
  eye->needs("--target");
  auto* no_truth = cmd->add_flag("--no-truth", opts->no_truth, "no ground truth (an image-only scene): write the "
                                                              "frame, print what it can without PSNR and SSIM");
  cmd->add_option("--truth", opts->truth, "compare with this image of the view (PNG, JPEG or EXR; a photograph) instead "
                                          "of the ray-cast truth: PSNR and SSIM over all pixels and over those covered")
      ->excludes(no_truth);
  cmd->add_option("-o,--out", opts->out, "output folder (render.exr, render.png, truth.png, config.yaml, manifest.json)")
      ->capture_default_str();
  cmd->callback([opts, argc, argv] {
    const auto start = std::chrono::steady_clock::now();
    RunFolder folder(opts->out);
    ConfigOptions co = opts->config;
    if (!opts->scene.empty()) co.sets.insert(co.sets.begin(), "scene.name=" + opts->scene);
    if (!opts->path.empty()) co.sets.insert(co.sets.begin(), "scene.path=" + opts->path);
    const config::Config cfg = co.resolve();
    const scenes::Scene scene = open_scene(cfg);
    if (!opts->no_truth && opts->truth.empty()) require_ground_truth(scene, cfg);
    ibrw::Camera camera;
    if (!opts->eye.empty()) {
      const auto res = cfg.resolution("output.resolution");
      camera = ibrw::Camera::look_at(res.width, res.height, cfg.real("output.fov"),
                                     {opts->eye[0], opts->eye[1], opts->eye[2]},
                                     {opts->target[0], opts->target[1], opts->target[2]});
    } else {
      const auto path = scene.path_cameras(cfg.text("scene.path"), cfg.real("output.rate"));
      if (opts->frame >= static_cast<int>(path.size()))
        throw std::invalid_argument(fmt::format("--frame {}: path '{}' has frames 0 to {}", opts->frame,
                                                cfg.text("scene.path"), path.size() - 1));
      camera = host::output_camera(cfg, path[static_cast<std::size_t>(opts->frame)]);
    }

    std::vector<std::shared_ptr<const ibrw::DepthImage>> held;
    std::vector<const ibrw::DepthImage*> refs;
    for (std::size_t i : scene.images_for(camera.center())) {
      held.push_back(scene.image(i));
      refs.push_back(held.back().get());
    }
    ibrw::RenderParams rp;
    rp.kernel = host::kernel_params(cfg);
    rp.region_width = static_cast<int>(cfg.integer("region.width"));
    rp.region_height = static_cast<int>(cfg.integer("region.height"));
    rp.segments = cfg.choice("host.mode") == "vfcts";
    rp.max_segments = static_cast<int>(cfg.integer("host.segments"));
    rp.threads = host::worker_threads(cfg);  // any count gives the same image
    const ibrw::RenderResult r = ibrw::render_golden(refs, camera, rp);
    scenes::write_color_image(folder.path("render.exr").string(), camera, r.image);
    scenes::write_png(folder.path("render.png").string(), r.image);
    std::string quality = fmt::format("holes {:.4f} of the pixels", r.stats.hole_fraction);
    if (!opts->truth.empty()) {
      const ibrw::Image photo = scenes::read_photo(opts->truth);
      if (photo.width != camera.width() || photo.height != camera.height())
        throw std::invalid_argument(fmt::format("--truth {}: {}x{} pixels; expected the frame's {}x{}",
                                                config::shown(opts->truth, config::kShownPath), photo.width,
                                                photo.height, camera.width(), camera.height()));
      quality = fmt::format("PSNR {:.2f} dB, SSIM {:.4f} against {}; over the {:.4f} of the pixels covered PSNR {:.2f} "
                            "dB, SSIM {:.4f}",
                            ibrw::psnr(r.image, photo), ibrw::ssim(r.image, photo),
                            config::shown(opts->truth, config::kShownPath), 1 - r.stats.hole_fraction,
                            ibrw::psnr(r.image, photo, &r.holes), ibrw::ssim(r.image, photo, &r.holes));
    } else if (!opts->no_truth) {
      const int ss = static_cast<int>(cfg.integer("warpbuffer.supersampling"));
      const ibrw::DepthImage truth = scene.ground_truth(camera, ss);
      scenes::write_png(folder.path("truth.png").string(), truth.color);
      quality = fmt::format("PSNR {:.2f} dB, SSIM {:.4f}, {} (against the ray-cast truth, {}x{} rays a pixel)",
                            ibrw::psnr(r.image, truth.color), ibrw::ssim(r.image, truth.color), quality, ss, ss);
    }
    const std::string text = fmt::format(
        "{} {} reference images, {} reconstruction, {}x{}\n"
        "  {}\n"
        "  {} primitives, {} bin entries, {} samples, {} subsamples, n = {:.2f} subsamples a sample\n",
        cfg.text("scene.name"), refs.size(), cfg.choice("reconstruction.method"), camera.width(), camera.height(),
        quality, r.stats.primitives, r.stats.bin_entries, r.stats.samples, r.stats.subsamples, r.stats.n);
    folder.write("render.txt", text);
    fmt::print("{}", text);
    fmt::print("outputs: {}\n", finish(folder, cfg, command_line(argc, argv), start).string());
  });
}

}  // namespace we::cli
