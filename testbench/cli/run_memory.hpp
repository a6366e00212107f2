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
  double total() const { return images + warpbuffers + frames; }
};

MemoryEstimate estimate_run_memory(const config::Config& cfg, const scenes::Scene& scene,
                                   const std::vector<ibrw::Camera>& cameras, bool truth);

// MemAvailable of /proc/meminfo in bytes, or nothing where the system does not say.
std::optional<double> available_memory();

// Throws std::runtime_error, one line with the estimate, when it exceeds the available memory.
void refuse_if_too_big(const MemoryEstimate& need, std::optional<double> available);

}  // namespace we::cli
