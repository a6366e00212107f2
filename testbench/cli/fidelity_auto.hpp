// `sim.fidelity: auto`: the cheapest engine fidelity whose frame times on a few calibration frames
// stay within `sim.auto_bound` percent of the contended (`at`) model's. A SystemC kernel cannot be
// elaborated twice in one process, so each calibration is a child `warpengine-sim run` of the same
// executable on the run's resolved config, at counts detail (image detail times frames the same).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/config/config.hpp"

namespace we::cli {

// Frames of the path each fidelity is calibrated on (fewer when the run has fewer).
constexpr int kCalibrationFrames = 3;

struct FidelityChoice {
  std::string fidelity;  // analytic, lt or at
  double error_pct = 0;  // its largest frame-time error against at over the calibration frames, %
  int frames = 0;        // calibration frames
  std::vector<std::pair<std::string, double>> errors;  // every fidelity's error, cheapest first
  double wall_s = 0;                                   // time the calibration took

  // The manifest's fields ("fidelity_auto_...").
  nlohmann::ordered_json manifest_fields(double bound_pct) const;
};

// Picks the fidelity for `cfg` (whose sim.fidelity is auto), running this executable (`exe`) on the
// first calibration frames at analytic, lt and at. Throws std::runtime_error if a calibration fails.
FidelityChoice choose_fidelity(const config::Config& cfg, const std::string& exe);

// The choice among measured errors: the first (cheapest) within `bound_pct`, else the last.
std::size_t cheapest_within(const std::vector<std::pair<std::string, double>>& errors, double bound_pct);

}  // namespace we::cli
