// `warpengine-sim run` under stress: the same answer every time and at any thread count, an
// interrupted run that leaves the earlier results alone, and a run too big for the machine
// refused before it starts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/process.hpp"

using namespace we::test;
namespace fs = std::filesystem;

namespace {

const std::string sim = WE_SIM_EXE;

// The files of a run folder that must not change between equal runs: all but config.yaml (it
// names the --set that differ) and manifest.json (wall time, command line), with the VCD's date
// left out.
std::map<std::string, std::string> results_of(const fs::path& run) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), run).string();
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

// The command line split at spaces (none of ours quotes one).
std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

}  // namespace

TEST_CASE("determinism: twice, and at 1 and 2 worker threads, every result is the same byte for byte",
          "[reliability][determinism]") {
  TempDir dir;
  // The town: many images and cells, so tile selection, allocation and ray casting all take part.
  const std::string args = " run --set scene.name=town --set scene.scale=0.03 --set output.resolution=160x108"
                           " --set sim.frames=4 --set sim.fidelity=at --set host.allocation=greedy";
  // Each thread count ray casts into a cache of its own, so the images really are made at that count;
  // the second run at one thread reads them from its cache.
  const auto run = [&](int threads, const std::string& cache, const std::string& out) {
    const auto r = run_process("WARPENGINE_CACHE=" + (dir.path / cache).string() + " " + sim + args +
                               " --set sim.threads=" + std::to_string(threads) + " -o " + (dir.path / out).string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return results_of(dir.path / out);
  };
  const auto one = run(1, "cache1", "one");
  const auto again = run(1, "cache1", "again");
  const auto two = run(2, "cache2", "two");
  REQUIRE(one.count("stats.csv") == 1);
  REQUIRE(one.count("summary.json") == 1);
  REQUIRE(one.count("frames/0003.png") == 1);
  REQUIRE(one.count("frames/0003.exr") == 1);
  REQUIRE(one.count("trace.vcd") == 1);
  for (const auto* other : {&again, &two}) {
    REQUIRE(other->size() == one.size());
    for (const auto& [file, bytes] : one) {
      INFO(file);
      CHECK(other->at(file) == bytes);
    }
  }
}

TEST_CASE("interrupt: SIGINT keeps the earlier run folder, removes the temporary one, says what is left, exits 130",
          "[reliability][interrupt]") {
  TempDir dir;
  const auto out = dir.path / "run";
  const std::string small = " run --set scene.name=box --set scene.scale=0.1 --set output.resolution=160x108"
                            " --set nodes=2 --set sim.frames=2 -o " + out.string();
  REQUIRE(run_process(sim + small).exit_code == 0);
  const auto earlier = results_of(out);
  REQUIRE(earlier.count("stats.csv") == 1);

  // A long path (the town's, hundreds of frames) into the same folder, interrupted once it shows progress.
  const auto err_file = dir.path / "err.txt";
  const auto argv_words = words(sim + " run --set scene.name=town --set scene.scale=0.03 --set output.resolution=160x108"
                                      " --set sim.trace=false --no-truth -o " + out.string());
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(fd, 2);
    ::dup2(null, 1);
    ::dup2(null, 0);
    std::vector<char*> argv;
    for (const auto& w : argv_words) argv.push_back(const_cast<char*>(w.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  bool progressed = false;
  while (!progressed && std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    progressed = slurp(err_file).find(": frame ") != std::string::npos;
  }
  ::kill(pid, progressed ? SIGINT : SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string err = slurp(err_file);
  INFO(err);
  REQUIRE(progressed);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK_THAT(err, Catch::Contains("warpengine-sim: interrupted: ") && Catch::Contains(" frames done, ") &&
                      Catch::Contains(out.string() + " not written"));
  CHECK(results_of(out) == earlier);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.path)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  CHECK(left == std::vector<std::string>{"err.txt", "run"});  // no run.partial-*
}

TEST_CASE("memory: a run bigger than the machine is refused with the estimate before anything is made",
          "[reliability][memory]") {
  TempDir dir;
  const auto out = dir.path / "run";
  // 16384 x 16384 pixels in 4096 x 4096 regions at 4 x 4 supersampling: 16 warpbuffers of 2.1 GB.
  const auto r = run_process(sim + " run --set output.resolution=16384x16384 --set region.width=4096"
                                   " --set region.height=4096 --set warpbuffer.supersampling=4 --set nodes=16 -o " +
                             out.string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("the run needs about ") && Catch::Contains("warpbuffers 34.4 GB") &&
                        Catch::Contains("(MemAvailable)"));
  CHECK(fs::is_empty(dir.path));
}
