// The run's memory estimate and its refusal.
#include "testbench/cli/run_memory.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "testbench/cli/frame_writer.hpp"
#include "testbench/cli/run_stats.hpp"

namespace we::cli {

MemoryEstimate estimate_path_memory(const config::Config& cfg, std::size_t frames) {
  MemoryEstimate m;
  // A frame's camera and record (its per-node figures) and about a stats.csv row of text.
  const double per_frame = sizeof(ibrw::Camera) + sizeof(FrameRecord) +
                           static_cast<double>(cfg.integer("nodes")) * sizeof(model::NodeFrameStats) + 512.0;
  m.path = static_cast<double>(frames) * per_frame;
  return m;
}

MemoryEstimate estimate_run_memory(const config::Config& cfg, const scenes::Scene& scene,
                                   const std::vector<ibrw::Camera>& cameras, bool truth) {
  MemoryEstimate m = estimate_path_memory(cfg, cameras.size());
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
  const double rw = static_cast<double>(cfg.integer("region.width")),
               rh = static_cast<double>(cfg.integer("region.height"));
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

std::optional<Available> available_memory() {
  std::optional<Available> least;
  const auto bound = [&](double bytes, const char* what) {
    if (!least || bytes < least->bytes) least = Available{std::max(bytes, 0.0), what};
  };
  std::ifstream meminfo("/proc/meminfo");
  std::string key, unit;
  double kb = 0;
  while (meminfo >> key >> kb >> unit)
    if (key == "MemAvailable:") bound(kb * 1024.0, "MemAvailable");
  // cgroup v2: this process's group is the one line of /proc/self/cgroup, "0::/PATH".
  std::ifstream group("/proc/self/cgroup");
  for (std::string line; std::getline(group, line);) {
    if (line.rfind("0::", 0) != 0) continue;
    const std::string dir = "/sys/fs/cgroup" + line.substr(3);
    std::ifstream max_in(dir + "/memory.max"), current_in(dir + "/memory.current");
    double max = 0, current = 0;
    if (max_in >> max && current_in >> current) bound(max - current, "cgroup memory.max");  // "max" reads as no number
  }
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    std::ifstream status("/proc/self/status");
    double vm_kb = 0;
    for (std::string line; std::getline(status, line);)
      if (line.rfind("VmSize:", 0) == 0) vm_kb = std::stod(line.substr(7));
    bound(static_cast<double>(as.rlim_cur) - vm_kb * 1024.0, "RLIMIT_AS");
  }
  return least;
}

void refuse_if_too_big(const MemoryEstimate& need, const std::optional<Available>& available) {
  if (!available || need.total() <= available->bytes) return;
  const auto gb = [](double b) { return b / 1e9; };
  throw std::runtime_error(fmt::format(
      "the run needs about {:.1f} GB (reference images {:.1f} GB, warpbuffers {:.1f} GB, frames {:.1f} GB, path "
      "{:.1f} GB) but only {:.1f} GB is available ({}); expected a smaller output.resolution, scene.scale, region, "
      "warpbuffer.supersampling or sim.frames",
      gb(need.total()), gb(need.images), gb(need.warpbuffers), gb(need.frames), gb(need.path), gb(available->bytes),
      available->bound));
}

}  // namespace we::cli
