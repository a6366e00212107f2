// A run's output folder, written atomically: everything goes into a staging folder beside the
// target, which replaces the target only when the run completes. An interrupted or failed run
// leaves the earlier folder untouched and no half-written results. Only a path that is free or
// holds an earlier output folder of this program (its manifest.json says so) is ever replaced.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "model/config/config.hpp"

namespace we::cli {

// An -o that would destroy what this program did not write, or cannot be written at all.
class OutputRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The folder `out` names, made absolute, a symlink to an earlier output folder followed. Throws
// OutputRefused, one line naming the path and why, for anything else that stands there (a file,
// a device, a FIFO, a dangling symlink, a non-empty folder without our manifest, the home folder,
// a folder holding the current one) and for an empty path or a parent that is not a folder.
std::filesystem::path checked_output(const std::string& out);

// True when `dir` is an output folder this program wrote (its manifest.json names the program).
bool is_our_output(const std::filesystem::path& dir);

class RunFolder {
 public:
  // Checks the target (checked_output), removes staging folders of runs into the same parent
  // that were killed (their process is gone), and creates this run's staging folder: call it
  // before any work, so a refused or unwritable -o costs nothing.
  explicit RunFolder(const std::string& out);
  ~RunFolder();  // removes the staging folder unless committed
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // A path inside the staging folder (parent folders created).
  std::filesystem::path path(const std::string& relative) const;

  // Writes `content` to a file of the staging folder.
  void write(const std::string& relative, const std::string& content) const;

  // Puts the staging folder in the target's place (manifest.json must be written: it is what
  // marks the folder ours), the earlier folder there checked again and swapped out atomically.
  // Returns the target.
  const std::filesystem::path& commit();

  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Removes the staging folder of the RunFolder alive, if any, with async-signal-safe calls only,
// and returns its target (or nullptr): for a signal handler that ends the process.
const char* remove_staging_in_signal_handler();

// The simulator's content hash: FNV-1a 64 of the executable's bytes, in hex ("unknown" if it cannot
// be read). Two builds of one git revision (a dirty tree, another compiler) differ in it, so a sweep
// can tell which binary made a run. Computed once, when first asked.
const std::string& sim_hash();

// The build as a JSON object (program, version, git revision, sim_hash, SystemC, compiler, C++
// standard, build type): the manifest's first fields and `warpengine-sim build-info`.
nlohmann::ordered_json build_json();

// The manifest beside every result: the build's fields, command line, finish time (UTC), host,
// `extra`'s fields (what `sim.fidelity: auto` chose, the first frame's wall time) and wall time in
// seconds, as JSON text.
std::string manifest_json(const std::string& command_line, double wall_time_s,
                          const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());

// Writes manifest.json (wall time from `start`) into the folder, and commits it. Returns the target.
const std::filesystem::path& finish(RunFolder& folder, const std::string& command_line,
                                    std::chrono::steady_clock::time_point start,
                                    const nlohmann::ordered_json& manifest_extra = nlohmann::ordered_json::object());

// The same, with config.yaml (the resolved config) written first.
const std::filesystem::path& finish(RunFolder& folder, const config::Config& cfg, const std::string& command_line,
                                    std::chrono::steady_clock::time_point start,
                                    const nlohmann::ordered_json& manifest_extra = nlohmann::ordered_json::object());

// A JSON value as the command line writes every one: indented by `indent` (-1: on one line), a
// final newline, bytes that are not UTF-8 replaced with U+FFFD (a path or scene name may hold any).
std::string json_text(const nlohmann::ordered_json& j, int indent = 2);

}  // namespace we::cli
