// `warpengine-sim run` under stress: the same answer every time and at any thread count, an
// interrupted run that leaves the earlier results alone, and a run too big for the machine
// refused before it starts.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include "common/process.hpp"

using namespace we::test;
namespace fs = std::filesystem;

TEST_CASE("determinism: twice, and at 1 and 2 worker threads, every result is the same byte for byte",
          "[reliability][determinism]") {
  TempDir dir;
  // The town: many images and cells, so tile selection, allocation and ray casting all take part.
  const std::string args =
      " run --set scene.name=town --set scene.scale=0.03 --set output.resolution=160x108"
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
  const std::string small =
      " run --set scene.name=box --set scene.scale=0.1 --set output.resolution=160x108"
      " --set nodes=2 --set sim.frames=2 -o " +
      out.string();
  REQUIRE(run_process(sim + small).exit_code == 0);
  const auto earlier = results_of(out);
  REQUIRE(earlier.count("stats.csv") == 1);

  // A long path (the town's, hundreds of frames) into the same folder, interrupted once it shows progress.
  Spawned run(sim +
                  " run --set scene.name=town --set scene.scale=0.03 --set output.resolution=160x108"
                  " --set sim.trace=false --no-truth -o " +
                  out.string(),
              dir.path / "err.txt");
  const bool progressed = run.wait_for(": frame ");
  run.signal(progressed ? SIGINT : SIGKILL);
  const int status = run.wait();
  const std::string err = run.err();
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
  const auto r = run_process(sim +
                             " run --set output.resolution=16384x16384 --set region.width=4096"
                             " --set region.height=4096 --set warpbuffer.supersampling=4 --set nodes=16 -o " +
                             out.string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("the run needs about ") && Catch::Contains("warpbuffers 34.4 GB") &&
                        Catch::Contains(" GB is available ("));
  CHECK(fs::is_empty(dir.path));
}

TEST_CASE("memory: a run that fits the machine but not the process's address-space limit is refused naming RLIMIT_AS",
          "[reliability][memory]") {
  TempDir dir;
  // About 4.4 GB (a 2.1 GB warpbuffer, 1.5 GB of frames, the images): under the free memory, over 2 GB.
  const auto r =
      run_process("ulimit -v 2000000 && " + sim +
                  " run --set output.resolution=4096x4096 --set region.width=4096"
                  " --set region.height=4096 --set warpbuffer.supersampling=4 --set nodes=1 --set sim.frames=1"
                  " -o " +
                  (dir.path / "run").string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("the run needs about 4.") && Catch::Contains("is available (RLIMIT_AS)"));
  CHECK(fs::is_empty(dir.path));
}

TEST_CASE("paths: a keyframe a billion seconds away makes only the frames simulated, and one past counting is refused",
          "[reliability][paths]") {
  TempDir dir;
  const auto scene = [&](const std::string& t) {
    const auto p = dir.path / ("far_" + std::to_string(t.size()) + ".yaml");
    std::ofstream(p) << "name: far\ngenerator: {name: box, scale: 0.1}\npaths:\n  - name: typ\n    keyframes:\n"
                        "      - {t: 0 s, eye: [0, -3, 0.5], target: [0, 0, 0.5]}\n"
                        "      - {t: "
                     << t << " s, eye: [0, -2, 0.5], target: [0, 0, 0.5]}\n";
    return p.string();
  };
  const std::string run =
      sim + " run --set output.resolution=160x108 --set sim.trace=false --no-truth --set scene.name=";
  // 3e10 frames in all, two simulated: the run makes two cameras, not 3e10 (it runs in a 4 GB address space).
  const auto two = run_process("ulimit -v 4000000 && " + run + scene("1e9") + " --set sim.frames=2 -o " +
                               (dir.path / "two").string());
  INFO(two.err);
  REQUIRE(two.exit_code == 0);
  CHECK(lines(slurp(dir.path / "two" / "stats.csv")) == 3);  // the header and two frames
  // Every frame of it: refused up front by the memory estimate of the path itself.
  const auto all = run_process(run + scene("1e9") + " -o " + (dir.path / "all").string());
  INFO(all.err);
  CHECK(all.exit_code == 2);
  CHECK(lines(all.err) == 1);
  CHECK_THAT(all.err, Catch::Contains("the run needs about ") && Catch::Contains("path "));
  // A path too long to count its frames is refused, not run as 0 frames.
  const auto far = run_process(run + scene("1e300") + " --set sim.frames=2 -o " + (dir.path / "far").string());
  INFO(far.err);
  CHECK(far.exit_code == 2);
  CHECK(lines(far.err) == 1);
  CHECK_THAT(far.err,
             Catch::Contains("path 'typ': lasts 1e+300 s") && Catch::Contains("expected at most 1e+12 frames"));
  CHECK_FALSE(fs::exists(dir.path / "far"));
  CHECK_FALSE(fs::exists(dir.path / "all"));
}
