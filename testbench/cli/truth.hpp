// What a rendered frame is judged against (the ray-cast ground truth, a photograph of the view,
// the photographs a path carries, or nothing), and the figures it gets: PSNR and SSIM over all
// pixels and over the pixels the warp covered, and the covered fraction. `render` and `run` share it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/config/config.hpp"
#include "model/ibrw/camera.hpp"
#include "model/ibrw/image.hpp"
#include "scenes/scene.hpp"
#include "testbench/cli/run_stats.hpp"

namespace we::cli {

class FrameTruth {
 public:
  // For frames first .. first + count - 1 of the config's path (`path_frames` false: one camera
  // given directly). `no_truth`: none. `spec` empty: the ray-cast ground truth, or, for a scene of
  // images only, the photographs of the path's keyframes (`photo:`, a TUM sequence's held-out
  // frames), every frame falling on one; otherwise an image of the view (PNG, JPEG or EXR) for a single frame, or, for
  // `frames` frames of a path, a pattern with {frame} (or {frame:0N}, zero-padded to N digits) or a
  // folder whose images, sorted by name, are the frames'. Checked up front, before any frame is
  // made: throws std::invalid_argument naming the option, the file or the path for a scene with no
  // truth (expected --no-truth or --truth), a missing image, or too few.
  FrameTruth(const config::Config& cfg, const scenes::Scene& scene, bool no_truth, const std::string& spec,
             bool path_frames, std::size_t first, std::size_t count);

  bool enabled() const { return kind_ != Kind::none; }
  bool ray_cast() const { return kind_ == Kind::ray_cast; }
  // For summaries: "ray cast", "none", the path's photographs, or the spec.
  std::string what() const;

  // The figures of frame `frame` (its camera, image and holes); the hole fraction always, the rest
  // when enabled. `truth_image`, when given and enabled, gets the image compared with. Throws
  // std::invalid_argument for a photograph not the frame's size, SceneError for one that cannot be read.
  ImageFigures judge(std::size_t frame, const ibrw::Camera& camera, const ibrw::Image& image,
                     const std::vector<std::uint8_t>& holes, ibrw::Image* truth_image = nullptr) const;

 private:
  enum class Kind { none, ray_cast, photos };
  Kind kind_ = Kind::none;
  std::string spec_, option_;  // option_: "--truth", or the path that carries the photographs
  std::size_t first_ = 0;
  std::vector<std::string> files_;  // a photo a frame, from frame first_
  const scenes::Scene* scene_ = nullptr;
  int supersampling_ = 1;
};

}  // namespace we::cli
