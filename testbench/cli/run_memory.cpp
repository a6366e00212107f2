// The run's memory estimate and its refusal.
#include "testbench/cli/run_memory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "testbench/cli/frame_writer.hpp"

namespace we::cli {

MemoryEstimate estimate_run_memory(const config::Config& cfg, const scenes::Scene& scene,
                                   const std::vector<ibrw::Camera>& cameras, bool truth) {
  MemoryEstimate m;
  // The host holds the images of the frame's cell while it plans it: the busiest frame's set.
  std::map<std::size_t, double> image_bytes;  // by image, each camera read once
  for (const auto& cam : cameras) {
    double frame = 0;
    for (std::size_t i : scene.images_for(cam.center())) {
      auto it = image_bytes.find(i);
      if (it == image_bytes.end()) {
        const ibrw::Camera c = scene.image_camera(i);
        it = image_bytes.emplace(i, 16.0 * c.width() * c.height()).first;
      }
      frame += it->second;
    }
    m.images = std::max(m.images, frame);
  }
  if (cfg.choice("sim.detail") != "image") return m;  // no pixels made: no warpbuffers, no frames
  const auto out = cfg.resolution("output.resolution");
  const double rw = static_cast<double>(cfg.integer("region.width")), rh = static_cast<double>(cfg.integer("region.height"));
  const double regions = std::ceil(out.width / rw) * std::ceil(out.height / rh);
  const double ss = static_cast<double>(cfg.integer("warpbuffer.supersampling"));
  m.warpbuffers = std::min(static_cast<double>(cfg.integer("nodes")), regions) * rw * rh * ss * ss * 8.0;
  // Colour (12 B) and holes (1 B) of two frames (the one simulated and the one planned ahead),
  // the writer's copies of the colour (FrameWriter::kQueued waiting and one being written), PNG
  // (3 B) and EXR (6 B), and the truth's colour and depth (16 B).
  m.frames = static_cast<double>(out.width) * out.height *
             (2 * 13.0 + 12.0 * static_cast<double>(FrameWriter::kQueued + 1) + 9.0 + (truth ? 16.0 : 0.0));
  return m;
}

std::optional<double> available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return std::nullopt;
}

void refuse_if_too_big(const MemoryEstimate& need, std::optional<double> available) {
  if (!available || need.total() <= *available) return;
  const auto gb = [](double b) { return b / 1e9; };
  throw std::runtime_error(fmt::format(
      "the run needs about {:.1f} GB (reference images {:.1f} GB, warpbuffers {:.1f} GB, frames {:.1f} GB) but "
      "only {:.1f} GB is available (MemAvailable); expected a smaller output.resolution, scene.scale, "
      "region or warpbuffer.supersampling",
      gb(need.total()), gb(need.images), gb(need.warpbuffers), gb(need.frames), gb(*available)));
}

}  // namespace we::cli
