// `warpengine-sim scene list | info | generate | truth`: the built-in scenes and scene files, their
// images made and cached, and ground-truth views of any camera.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>

#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/png_image.hpp"
#include "scenes/scene.hpp"
#include "testbench/cli/app.hpp"
#include "testbench/cli/run_folder.hpp"

namespace we::cli {
namespace {

// Which scene: a generator name or a scene file, with the generator's scale and options.
struct SceneOptions {
  std::string scene;
  double scale = 1;
  std::vector<std::string> options;  // KEY=VALUE

  scenes::Scene open() const {
    std::map<std::string, double> opts;
    for (const auto& o : options) {
      const auto eq = o.find('=');
      double v = 0;
      std::size_t used = 0;
      try {
        if (eq != std::string::npos) v = std::stod(o.substr(eq + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (eq == std::string::npos || eq == 0 || used == 0 || eq + 1 + used != o.size())
        throw scenes::SceneError(fmt::format("--option {}: expected KEY=NUMBER, e.g. --option blocks=3", o));
      opts[o.substr(0, eq)] = v;
    }
    return scenes::Scene::open(scene, scale, opts);
  }
};

void add_scene_options(CLI::App& cmd, SceneOptions& o) {
  cmd.add_option("scene", o.scene, "a built-in scene (`warpengine-sim scene list`) or a scene file (YAML)")->required();
  cmd.add_option("-s,--scale", o.scale, "reference-image resolution factor of a built-in scene (1: the output's rate)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--option", o.options, "a generator option, KEY=NUMBER (repeatable), e.g. --option blocks=3")
      ->take_all();
}

// Progress on stderr, but only for work that has already taken two seconds.
class Progress {
 public:
  explicit Progress(std::string what) : what_(std::move(what)), start_(std::chrono::steady_clock::now()) {}
  ~Progress() {
    if (shown_ && !ended_) std::fputc('\n', stderr);
  }
  void operator()(std::size_t done, std::size_t total) {
    const double s = seconds();
    if (s < 2 && done < total) return;
    if (!shown_ && done == total && s < 2) return;
    shown_ = true;
    fmt::print(stderr, "\r{}: {}/{} ({:.0f}%), {:.1f} s", what_, done, total,
               100.0 * done / std::max<std::size_t>(total, 1), s);
    if (done == total) std::fputc('\n', stderr), ended_ = true;  // before the result goes to stdout
    std::fflush(stderr);
  }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::string what_;
  std::chrono::steady_clock::time_point start_;
  bool shown_ = false, ended_ = false;
};

// The images of the cells a path visits (every image when the scene has no cells).
std::vector<std::size_t> images_of_path(const scenes::Scene& s, const std::string& path) {
  std::set<std::size_t> wanted;
  if (s.desc().cells.empty()) {
    for (std::size_t i = 0; i < s.image_count(); ++i) wanted.insert(i);
  } else {
    for (auto c : s.cells_visited(path))
      for (auto i : s.cell(c).images) wanted.insert(i);
  }
  return {wanted.begin(), wanted.end()};
}

void info(const scenes::Scene& s) {
  const auto& d = s.desc();
  fmt::print("scene {} ({})\n", d.name, d.origin);
  if (d.generator) fmt::print("generator {} at scale {}\n", d.generator->name, d.generator->scale);
  fmt::print("output {}x{}, {} deg horizontal field of view\n", d.width, d.height, d.fov_deg);
  std::set<std::string> groups;
  std::size_t cached = 0, samples = 0;
  for (std::size_t i = 0; i < s.image_count(); ++i) {
    groups.insert(d.images[i].group);
    cached += s.cached(i) || !d.images[i].file.empty();
    const auto c = s.image_camera(i);
    samples += static_cast<std::size_t>(c.width()) * c.height();
  }
  fmt::print("images {} ({} cameras or panoramas), {:.1f} Msamples, {} ready (cached or files)\n", s.image_count(),
             groups.size(), samples / 1e6, cached);
  fmt::print("cells {}\n", d.cells.size());
  for (const auto& c : d.cells)
    fmt::print("  {:<10} [{}, {}, {}] to [{}, {}, {}], {} images\n", c.name, c.lo.x, c.lo.y, c.lo.z, c.hi.x, c.hi.y,
               c.hi.z, c.images.size());
  fmt::print("paths {}\n", d.paths.size());
  for (const auto& p : d.paths) {
    const auto frames = s.path_cameras(p.name);
    fmt::print("  {:<10} {}, {:.2f} s, {} frames at 30 Hz, visits {} cells, needs {} images\n", p.name,
               p.kind == scenes::CameraPath::Kind::rotation ? fmt::format("rotation at {} deg/s", p.rate_deg_s)
                                                            : fmt::format("{} keyframes", p.keyframes.size()),
               p.duration(), frames.size(), s.cells_visited(p.name).size(), images_of_path(s, p.name).size());
  }
}

// The subcommands of `scene`, each with its options and what it runs.
void add_list_command(CLI::App& scene) {
  scene.add_subcommand("list", "the built-in scenes and their options")->callback([] {
    for (const auto& g : scenes::generator_list()) {
      std::string opts;
      for (const auto& [k, v] : g.options) opts += fmt::format(" {}={}", k, v);
      fmt::print("{:<11} {}{}\n", g.name, g.description, opts.empty() ? "" : fmt::format(" (options:{})", opts));
    }
  });
}

void add_info_command(CLI::App& scene) {
  auto info_opts = std::make_shared<SceneOptions>();
  auto* info_cmd = scene.add_subcommand("info", "a scene's images, cells and paths, and what is already cached");
  add_scene_options(*info_cmd, *info_opts);
  info_cmd->callback([info_opts] { info(info_opts->open()); });
}

struct GenerateOptions {
  SceneOptions scene;
  std::string path = "typ";
  bool all = false;
  bool previews = false;
  OptionalOutput out;
};

void add_generate_command(CLI::App& scene, int argc, char** argv) {
  auto gen = std::make_shared<GenerateOptions>();
  auto* gen_cmd = scene.add_subcommand("generate", "make (or find in the cache) the images of the cells a path visits");
  add_scene_options(*gen_cmd, gen->scene);
  gen_cmd->add_option("-p,--path", gen->path, "the path whose cells to generate (default typ)");
  gen_cmd->add_flag("--all", gen->all, "every image of the scene, not only a path's");
  add_optional_output(*gen_cmd, gen->out, "also write a self-contained scene folder: scene.yaml and images/*.exr");
  gen_cmd->add_flag("--previews", gen->previews, "with --out, a PNG preview beside each image");
  gen_cmd->callback([gen, argc, argv] {
    const auto start = std::chrono::steady_clock::now();
    std::optional<RunFolder> folder;
    gen->out.open(folder);
    const auto s = gen->scene.open();
    std::vector<std::size_t> wanted;
    if (gen->all) {
      for (std::size_t i = 0; i < s.image_count(); ++i) wanted.push_back(i);
    } else {
      wanted = images_of_path(s, gen->path);
    }
    Progress progress(fmt::format("generating {} images of {}", wanted.size(), s.name()));
    s.generate(wanted, [&](std::size_t done, std::size_t total) { progress(done, total); });
    const double secs = progress.seconds();
    // What the path's images hold in the cache: the disk a study of this scene, scale and path needs.
    std::uintmax_t bytes = 0;
    for (std::size_t i : wanted)
      if (s.cached(i)) bytes += std::filesystem::file_size(s.cache_path(i));
    fmt::print("{}: {} images ready in {:.1f} s, {:.1f} MiB in the cache {}\n", s.name(), wanted.size(), secs,
               bytes / 1048576.0, scenes::scene_cache_dir().string());
    if (!folder) return;
    scenes::SceneDesc d = s.desc();
    const std::string base = folder->path("scene.yaml").parent_path().string();
    for (auto i : wanted) {
      auto& spec = d.images[i];
      const std::string file = folder->path("images/" + spec.name + ".exr").string();
      const auto img = s.image(i);
      scenes::write_depth_image(file, *img);
      if (gen->previews) scenes::write_png(folder->path("images/" + spec.name + ".png").string(), img->color);
      spec.file = file;
    }
    folder->write("scene.yaml", scenes::to_yaml(d, base));
    // Image files are written relative to the folder, so the scene reads the same once it is moved.
    fmt::print(stderr, "warpengine-sim: wrote {}\n", finish(*folder, command_line(argc, argv), start).string());
  });
}

struct TruthOptions {
  SceneOptions scene;
  std::string path = "typ";
  int frame = 0;
  int samples = 1;
  bool all_frames = false;
  PoseOptions pose;
  std::string out;
};

void add_truth_command(CLI::App& scene, int argc, char** argv) {
  auto truth = std::make_shared<TruthOptions>();
  auto* truth_cmd = scene.add_subcommand("truth", "ground truth: the true image of a camera, ray cast, as EXR and PNG");
  add_scene_options(*truth_cmd, truth->scene);
  truth_cmd->add_option("-p,--path", truth->path, "the path whose frame to render (default typ)");
  truth_cmd->add_option("-f,--frame", truth->frame, "the frame of the path (30 Hz, from 0)")
      ->check(CLI::NonNegativeNumber);
  truth_cmd
      ->add_option("--supersample", truth->samples,
                   "N x N rays a pixel for colour (antialiasing); depth from the centre ray")
      ->check(CLI::Range(1, 16));
  truth_cmd->add_flag("--all-frames", truth->all_frames, "every frame of the path, as frames/NNNN.exr and .png");
  add_pose_options(*truth_cmd, truth->pose);
  truth_cmd->add_option("-o,--out", truth->out, "output folder (truth.exr, truth.png, or frames/)")->required();
  truth_cmd->callback([truth, argc, argv] {
    const auto start = std::chrono::steady_clock::now();
    RunFolder folder(truth->out);
    const auto s = truth->scene.open();
    std::vector<ibrw::Camera> cams;
    if (truth->pose.given()) {
      cams.push_back(s.desc().output_camera(truth->pose.pose()));
    } else {
      const auto frames = s.path_cameras(truth->path);
      if (truth->all_frames) {
        cams = frames;
      } else {
        if (static_cast<std::size_t>(truth->frame) >= frames.size())
          throw scenes::SceneError(
              fmt::format("--frame {}: the path {} has frames 0 to {}", truth->frame, truth->path, frames.size() - 1));
        cams.push_back(frames[truth->frame]);
      }
    }
    Progress progress(fmt::format("ground truth of {}", s.name()));
    for (std::size_t k = 0; k < cams.size(); ++k) {
      const auto img = s.ground_truth(cams[k], truth->samples);
      const std::string stem = cams.size() == 1 && !truth->all_frames ? "truth" : fmt::format("frames/{:04d}", k);
      scenes::write_depth_image(folder.path(stem + ".exr").string(), img);
      scenes::write_png(folder.path(stem + ".png").string(), img.color);
      progress(k + 1, cams.size());
    }
    fmt::print(stderr, "warpengine-sim: wrote {}\n", finish(folder, command_line(argc, argv), start).string());
  });
}

}  // namespace

void add_scene_commands(CLI::App& app, int argc, char** argv) {
  auto* scene = app.add_subcommand("scene", "built-in scenes and scene files: list, inspect, generate, ground truth");
  scene->require_subcommand(1);
  add_list_command(*scene);
  add_info_command(*scene);
  add_generate_command(*scene, argc, argv);
  add_truth_command(*scene, argc, argv);
}

}  // namespace we::cli
