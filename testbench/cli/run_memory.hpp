// Refusing a run that cannot fit: before any image is made or read, the run's peak memory is
// estimated from the config and the scene's cameras, and compared with what the machine has free.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/config/config.hpp"
#include "model/ibrw/camera.hpp"
#include "scenes/scene.hpp"

namespace we::cli {

// Bytes a run holds at its peak, by what holds them (a lower bound: the largest parts only).
struct MemoryEstimate {
  double images = 0;       // reference images of the busiest frame (colour and depth, 16 B a sample)
  double warpbuffers = 0;  // one region warpbuffer a busy node (8 B a location, supersampled)
  double frames = 0;       // the frame, its holes, its PNG and EXR bytes, and the ground truth (38 B a pixel)
  double path = 0;         // every frame's camera and figures, held until the run's files are written
  double total() const { return images + warpbuffers + frames + path; }
};

// The path's part alone: checked before the cameras are made, so a path of billions of frames is
// refused instead of allocated.
MemoryEstimate estimate_path_memory(const config::Config& cfg, std::size_t frames);

MemoryEstimate estimate_run_memory(const config::Config& cfg, const scenes::Scene& scene,
                                   const std::vector<ibrw::Camera>& cameras, bool truth);

// The memory this process may still take, in bytes, and what bounds it: the least of the machine's
// MemAvailable (/proc/meminfo), the cgroup's memory.max less its memory.current (a container or a
// Slurm job) and RLIMIT_AS less the address space in use (ulimit -v). Nothing where none is known.
struct Available {
  double bytes = 0;
  std::string bound;  // "MemAvailable", "cgroup memory.max" or "RLIMIT_AS"
};
std::optional<Available> available_memory();

// Throws std::runtime_error, one line with the estimate, when it exceeds the available memory.
void refuse_if_too_big(const MemoryEstimate& need, const std::optional<Available>& available);

}  // namespace we::cli
