// Runs a command line in a shell, as a user would, and captures what it printed and its exit code.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace we::test {

#ifdef WE_SIM_EXE
// The simulator the build made, as the command-line tests run it.
inline const std::string sim = WE_SIM_EXE;

#ifdef WE_SOURCE_DIR
// The command line of one of scripts/ (sweep, report) as a user runs it, on `simulator`: by default
// the one the build made.
inline std::string script(const std::string& name, const std::string& simulator = sim) {
  return "WARPENGINE_SIM=" + simulator + " " + WE_SOURCE_DIR + "/scripts/" + name;
}
#endif
#endif

// The small box most command-line tests run: two nodes, three frames of 160x108, seconds a run.
inline const std::string small_box =
    " --set scene.name=box --set scene.scale=0.1 --set output.resolution=160x108 --set nodes=2"
    " --set sim.frames=3";

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Lines in what a command printed: an error is one line.
inline std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

inline ProcessResult run_process(const std::string& command) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto out = dir / ("we-test-" + std::to_string(::getpid()) + ".out");
  const auto err = dir / ("we-test-" + std::to_string(::getpid()) + ".err");
  const int status = std::system((command + " >" + out.string() + " 2>" + err.string() + " </dev/null").c_str());
  ProcessResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// A fresh, empty folder under the temp directory, removed when this goes out of scope.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char tmpl[] = "/tmp/we-test-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

// The files of a run folder that must not change between equal runs: all but config.yaml (it
// names the --set that differ) and manifest.json (wall time, command line), with the VCD's date
// left out.
inline std::map<std::string, std::string> results_of(const std::filesystem::path& run) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(run)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = std::filesystem::relative(e.path(), run).string();
    if (rel == "config.yaml" || rel == "manifest.json") continue;
    std::string bytes = slurp(e.path());
    if (rel == "trace.vcd") {
      const auto d = bytes.find("$date"), end = bytes.find("$end", d);
      if (d != std::string::npos && end != std::string::npos) bytes.erase(d, end - d);
    }
    out[rel] = bytes;
  }
  return out;
}

// A command started in the background (split at spaces, none of ours quotes one), its stderr
// going to a file, so a test can wait for what it prints and send it signals.
struct Spawned {
  pid_t pid = -1;
  std::filesystem::path err_file;

  Spawned(const std::string& command, std::filesystem::path err) : err_file(std::move(err)) {
    std::istringstream in(command);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    pid = ::fork();
    if (pid != 0) return;
    const int fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(fd, 2);
    ::dup2(null, 1);
    ::dup2(null, 0);
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ~Spawned() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      wait();
    }
  }

  std::string err() const { return slurp(err_file); }

  // Waits (at most `seconds`) until stderr holds `text`.
  bool wait_for(const std::string& text, int seconds = 120) const {
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::seconds(seconds)) {
      if (err().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }

  void signal(int sig) const { ::kill(pid, sig); }

  // Waits for the process to end; returns its wait status.
  int wait() {
    int status = 0;
    ::waitpid(pid, &status, 0);
    pid = -1;
    return status;
  }
};

}  // namespace we::test
