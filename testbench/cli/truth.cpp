// A frame's truth and its figures, for `render` and `run` alike.
#include "testbench/cli/truth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "model/config/quoting.hpp"
#include "model/ibrw/metrics.hpp"
#include "scenes/import.hpp"

namespace we::cli {
namespace fs = std::filesystem;
namespace {

std::string shown_path(const std::string& p) { return config::shown(p, config::kShownPath); }

// The file of frame k in a pattern with {frame} or {frame:0N}; the pattern itself when it has neither.
std::string frame_file(const std::string& pattern, std::size_t k) {
  const auto at = pattern.find("{frame");
  if (at == std::string::npos) return pattern;
  const auto end = pattern.find('}', at);
  const std::string field = pattern.substr(at, end == std::string::npos ? std::string::npos : end - at + 1);
  std::string number = std::to_string(k);
  if (field != "{frame}") {
    const std::string width = field.size() > 9 ? field.substr(8, field.size() - 9) : "";  // {frame:0N}: N
    if (field.rfind("{frame:0", 0) != 0 || width.empty() || width.size() > 2 ||
        !std::all_of(width.begin(), width.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw std::invalid_argument(fmt::format("--truth {}: {} is not a frame field; expected {{frame}} or {{frame:0N}}",
                                              shown_path(pattern), config::quoted(field)));
    const std::size_t w = std::stoul(width);
    if (number.size() < w) number.insert(0, w - number.size(), '0');
  }
  return pattern.substr(0, at) + number + pattern.substr(at + field.size());
}

bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".exr";
}

}  // namespace

FrameTruth::FrameTruth(const config::Config& cfg, const scenes::Scene& scene, bool no_truth, const std::string& spec,
                       bool path_frames, std::size_t first, std::size_t count)
    : spec_(spec),
      first_(first),
      scene_(&scene),
      supersampling_(static_cast<int>(cfg.integer("warpbuffer.supersampling"))) {
  if (no_truth) return;
  if (!spec.empty()) {
    kind_ = Kind::photos;
    option_ = "--truth " + shown_path(spec);
    std::error_code ec;
    if (fs::is_directory(spec, ec)) {
      std::vector<std::string> all;
      for (const auto& e : fs::directory_iterator(spec, ec))
        if (e.is_regular_file(ec) && is_image(e.path())) all.push_back(e.path().string());
      std::sort(all.begin(), all.end());
      if (all.size() < first + count)
        throw std::invalid_argument(
            fmt::format("{}: {} images (.png, .jpg, .exr); expected one a frame, frames {} to {}", option_, all.size(),
                        first, first + count - 1));
      // Frame k is the folder's k-th image.
      files_.assign(all.begin() + static_cast<std::ptrdiff_t>(first),
                    all.begin() + static_cast<std::ptrdiff_t>(first + count));
    } else {
      if (count > 1 && spec.find("{frame") == std::string::npos)
        throw std::invalid_argument(
            fmt::format("{}: one image for {} frames; expected a pattern with {{frame}} or a "
                        "folder, an image a frame",
                        option_, count));
      for (std::size_t k = first; k < first + count; ++k) {
        files_.push_back(frame_file(spec, k));
        if (!fs::is_regular_file(files_.back(), ec))
          throw std::invalid_argument(
              fmt::format("{}: {}: no such image (frame {}); expected a PNG, JPEG or EXR "
                          "file",
                          option_, shown_path(files_.back()), k));
      }
    }
    return;
  }
  if (scene.has_geometry()) {
    kind_ = Kind::ray_cast;
    return;
  }
  // An image-only scene: its path's photographs, when every frame asked for falls on one.
  const auto no_truth_here = [&](const std::string& why) {
    return std::invalid_argument(
        fmt::format("scene.name: {}: no geometry, so no ground truth (the scene is images "
                    "only){}; expected --no-truth or --truth",
                    shown_path(cfg.text("scene.name")), why));
  };
  if (!path_frames) throw no_truth_here("");
  const scenes::CameraPath& path = scene.path(cfg.text("scene.path"));
  const bool photos = path.kind == scenes::CameraPath::Kind::keyframes &&
                      std::all_of(path.keyframes.begin(), path.keyframes.end(),
                                  [](const scenes::Keyframe& k) { return !k.photo.empty(); });
  if (!photos) throw no_truth_here("");
  const double rate = cfg.real("output.rate");
  for (std::size_t k = first; k < first + count; ++k) {
    const double t = path.keyframes.front().t + static_cast<double>(k) / rate;
    const auto kf = std::find_if(path.keyframes.begin(), path.keyframes.end(),
                                 [&](const scenes::Keyframe& f) { return std::abs(f.t - t) < 1e-6; });
    if (kf == path.keyframes.end())
      throw no_truth_here(
          fmt::format(" and frame {} of path '{}' at {:g} Hz falls between its photographs", k, path.name, rate));
    files_.push_back(kf->photo);
  }
  kind_ = Kind::photos;
  option_ = fmt::format("path '{}'", path.name);
}

std::string FrameTruth::what() const {
  switch (kind_) {
    case Kind::none:
      return "none";
    case Kind::ray_cast:
      return "ray cast";
    case Kind::photos:
      return option_.rfind("--truth ", 0) == 0 ? spec_ : "the photographs of " + option_;
  }
  return {};
}

ImageFigures FrameTruth::judge(std::size_t frame, const ibrw::Camera& camera, const ibrw::Image& image,
                               const std::vector<std::uint8_t>& holes, ibrw::Image* truth_image) const {
  ImageFigures f;
  f.hole_fraction = ibrw::hole_fraction(holes);
  if (kind_ == Kind::none) return f;
  ibrw::Image truth;
  if (kind_ == Kind::ray_cast) {
    // Supersampled like the warpbuffer, so an aliased truth does not count against a filtered frame.
    truth = scene_->ground_truth(camera, supersampling_).color;
  } else {
    const std::string& file = files_.at(frame - first_);
    truth = scenes::read_photo(file);
    if (truth.width != camera.width() || truth.height != camera.height())
      throw std::invalid_argument(fmt::format("{}: {}{}x{} pixels; expected the frame's {}x{}", option_,
                                              file == spec_ ? "" : shown_path(file) + ": ", truth.width, truth.height,
                                              camera.width(), camera.height()));
  }
  f.psnr_db = ibrw::psnr(image, truth);
  f.ssim = ibrw::ssim(image, truth);
  f.covered_fraction = 1 - *f.hole_fraction;
  f.psnr_covered_db = ibrw::psnr(image, truth, &holes);
  f.ssim_covered = ibrw::ssim(image, truth, &holes);
  if (truth_image) *truth_image = std::move(truth);
  return f;
}

}  // namespace we::cli
