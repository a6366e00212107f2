// A run's output folder, written atomically: everything goes into a staging folder beside the
// target, which replaces the target only when the run completes. An interrupted or failed run
// leaves the earlier folder untouched and no half-written results.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>

#include "model/config/config.hpp"

namespace we::cli {

class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path target);
  ~RunFolder();  // removes the staging folder unless committed
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // A path inside the staging folder (parent folders created).
  std::filesystem::path path(const std::string& relative) const;

  // Writes `content` to a file of the staging folder.
  void write(const std::string& relative, const std::string& content) const;

  // Puts the staging folder in the target's place. Returns the target.
  const std::filesystem::path& commit();

  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// The manifest beside every result: program, version, git revision, SystemC, compiler, command
// line, start time (UTC) and wall time in seconds, as JSON. `extra` holds more fields, each a
// `  "key": value,\n` line (what `sim.fidelity: auto` chose).
std::string manifest_json(const std::string& command_line, double wall_time_s, const std::string& extra = {});

// Writes config.yaml (the resolved config) and manifest.json (wall time from `start`) into the
// folder, and commits it. Returns the target.
const std::filesystem::path& finish(RunFolder& folder, const config::Config& cfg, const std::string& command_line,
                                    std::chrono::steady_clock::time_point start, const std::string& manifest_extra = {});

// JSON string literal for `s`.
std::string json_quote(const std::string& s);

}  // namespace we::cli
