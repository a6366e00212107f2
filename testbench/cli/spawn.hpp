// Child programs of the command line: the calibration runs of sim.fidelity auto, vcd2fst.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace we::cli {

// Runs `argv` (argv[0] a path), stdin from /dev/null, stdout and stderr into `log`; returns the
// exit code (-1 if it could not start or did not exit).
int spawn(const std::vector<std::string>& argv, const std::filesystem::path& log);

// The last non-empty line of a log (after its last carriage return: a progress line's end).
std::string last_line(const std::filesystem::path& log);

// The executable `name` on PATH, or "" when there is none.
std::string find_on_path(const std::string& name);

}  // namespace we::cli
