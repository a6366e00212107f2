// -o never destroys what the program did not write, and a fault leaves nothing behind: every
// command with an output folder, run as a user runs it, against real files, folders, symlinks,
// FIFOs and devices made here, and against SIGTERM, SIGHUP, a second SIGINT and kill -9.
#include <sys/stat.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <string>

#include "common/process.hpp"

using namespace we::test;
namespace fs = std::filesystem;

namespace {

// Every command that takes -o, small enough to finish in a second or two.
const std::vector<std::string> kCommands = {
    " run --set scene.name=box --set scene.scale=0.1 --set output.resolution=160x108 --set sim.frames=2 --no-truth",
    " render --scene box --set scene.scale=0.1 --set output.resolution=160x108",
    " host --set scene.name=box --set scene.scale=0.1 --set output.resolution=160x108 --set sim.frames=2",
    " cost",
    " scene generate box --scale 0.1",
    " scene truth box --scale 0.1",
};

// Runs `command -o out` with a cache of its own (so "before any work" can be seen: nothing cached).
ProcessResult run_into(const TempDir& dir, const std::string& command, const std::string& out) {
  return run_process("WARPENGINE_CACHE=" + (dir.path / "cache").string() + " " + sim + command + " -o '" + out + "'");
}

void check_refused(const ProcessResult& r, const std::string& path, const std::string& why) {
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("-o " + path + ": ") && Catch::Contains(why));
}

// An earlier run folder at `out`, and what it holds.
std::map<std::string, std::string> earlier_run(const TempDir& dir, const fs::path& out) {
  const auto r = run_into(dir, kCommands[0], out.string());
  REQUIRE(r.exit_code == 0);
  return results_of(out);
}

// The town's long path into `out`, so a run is still going when a signal comes (Spawned execs
// directly: the environment goes through env(1)).
std::string long_run(const TempDir& dir, const fs::path& out) {
  return "/usr/bin/env WARPENGINE_CACHE=" + (dir.path / "cache").string() + " " + sim +
         " run --set scene.name=town --set scene.scale=0.03 --set output.resolution=160x108"
         " --set sim.trace=false --no-truth -o " +
         out.string();
}

// The long run into `out`, sent `signals` once it shows progress (SIGKILL if it never does).
struct Stopped {
  bool progressed;
  int status;
  std::string err;
};
Stopped stop_long_run(const TempDir& dir, const fs::path& out, std::initializer_list<int> signals) {
  Spawned run(long_run(dir, out), dir.path / "err.txt");
  const bool progressed = run.wait_for(": frame ");
  if (!progressed) run.signal(SIGKILL);
  for (const int sig : signals)
    if (progressed) run.signal(sig);
  const int status = run.wait();
  return {progressed, status, run.err()};
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

// The long run stopped by `signals` must leave the earlier run in `out` as it was and no staging
// folder behind; returns its wait status.
int stopped_status(const TempDir& dir, const fs::path& out, const std::map<std::string, std::string>& earlier,
                   std::initializer_list<int> signals) {
  const Stopped r = stop_long_run(dir, out, signals);
  INFO(r.err);
  REQUIRE(r.progressed);
  CHECK(results_of(out) == earlier);
  CHECK(names_in(dir.path) == std::set<std::string>{"cache", "err.txt", "run"});
  return r.status;
}

}  // namespace

TEST_CASE("outputs: a folder the program did not write is refused before any work, by every command",
          "[reliability][outputs]") {
  for (const auto& cmd : kCommands) {
    DYNAMIC_SECTION(cmd) {
      TempDir dir;
      const auto u = dir.path / "u";
      fs::create_directories(u / "s");
      std::ofstream(u / "s" / "a") << "precious";
      check_refused(run_into(dir, cmd, u.string()), u.string(), "did not write");
      CHECK(slurp(u / "s" / "a") == "precious");
      CHECK(names_in(dir.path) == std::set<std::string>{"u"});  // no staging folder, no cache: no work done
    }
  }
}

TEST_CASE(
    "outputs: a file, a FIFO, a device, a dangling symlink, a symlink to a file or to a folder not ours are refused "
    "and left as they were",
    "[reliability][outputs]") {
  for (const auto& cmd : {kCommands[0], kCommands[3], kCommands[4]}) {
    DYNAMIC_SECTION(cmd) {
      TempDir dir;
      const auto file = dir.path / "f";
      std::ofstream(file) << "x";
      check_refused(run_into(dir, cmd, file.string()), file.string(), "is a file");
      CHECK(slurp(file) == "x");

      const auto fifo = dir.path / "fifo";
      REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
      check_refused(run_into(dir, cmd, fifo.string()), fifo.string(), "is a FIFO");
      CHECK(fs::is_fifo(fifo));

      const auto dangling = dir.path / "dangling";
      fs::create_symlink(dir.path / "nowhere", dangling);
      check_refused(run_into(dir, cmd, dangling.string()), dangling.string(), "is a dangling symlink");
      CHECK(fs::is_symlink(dangling));
      CHECK_FALSE(fs::exists(dir.path / "nowhere"));

      const auto foreign = dir.path / "foreign";
      fs::create_directories(foreign);
      std::ofstream(foreign / "a") << "mine";
      const auto to_foreign = dir.path / "to_foreign";
      fs::create_symlink(foreign, to_foreign);
      check_refused(run_into(dir, cmd, to_foreign.string()), to_foreign.string(),
                    "is a symlink to " + foreign.string() + ", which is a folder that warpengine-sim did not write");
      CHECK(slurp(foreign / "a") == "mine");

      const auto to_file = dir.path / "to_file";
      fs::create_symlink(file, to_file);
      check_refused(run_into(dir, cmd, to_file.string()), to_file.string(), "is a symlink to");
      CHECK(slurp(file) == "x");
    }
  }
  // /dev/null: as root a rename would have put a folder where the device node was.
  const auto r = run_process(sim + " cost -o /dev/null");
  check_refused(r, "/dev/null", "is a character device");
  struct stat st {};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE(
    "outputs: an empty path, the root, the home folder, the current folder, a file as parent, an unwritable "
    "parent are refused up front",
    "[reliability][outputs]") {
  TempDir dir;
  check_refused(run_process(sim + " cost -o ''"), "''", "expected a folder path");
  check_refused(run_process(sim + " cost -o /"), "/", "is the root folder");
  const auto home = dir.path / "home";
  fs::create_directories(home);
  const auto h = run_process("HOME=" + home.string() + " " + sim + " cost -o " + home.string());
  check_refused(h, home.string(), "is the home folder");
  CHECK(fs::is_empty(home));  // even an empty home is never replaced
  const auto inside = dir.path / "run" / "deeper";
  fs::create_directories(inside);
  std::ofstream(dir.path / "run" / "manifest.json") << R"({"program": "warpengine-sim"})";
  const auto c = run_process("cd " + inside.string() + " && " + sim + " cost -o ../");
  check_refused(c, (dir.path / "run").string(), "holds the current folder");
  const auto file = dir.path / "f";
  std::ofstream(file) << "x";
  check_refused(run_process(sim + " cost -o " + (file / "out").string()), (file / "out").string(),
                "is a file, not a folder");
  // /proc takes no new folders, even from root: the run fails at once, not after its work.
  const auto r = run_process(sim + " run --set scene.name=box --set scene.scale=0.1 --no-truth -o /proc/we-test/run");
  check_refused(r, "/proc/we-test/run", "cannot create");
}

TEST_CASE("outputs: an earlier output folder is replaced whole, also through a symlink, which stays",
          "[reliability][outputs]") {
  TempDir dir;
  const auto out = dir.path / "run";
  for (int k = 0; k < 2; ++k) {
    const auto r = run_into(dir, kCommands[0], out.string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
  }
  const auto link = dir.path / "latest";
  fs::create_symlink(out, link);
  const auto r = run_into(dir, kCommands[3], link.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::is_symlink(link));
  CHECK(fs::exists(out / "cost.json"));
  CHECK_FALSE(fs::exists(out / "stats.csv"));
  CHECK(names_in(dir.path) == std::set<std::string>{"cache", "latest", "run"});
}

TEST_CASE("outputs: SIGTERM, SIGHUP and a second SIGINT remove the staging folder and keep the earlier run intact",
          "[reliability][outputs][interrupt]") {
  TempDir dir;
  const auto out = dir.path / "run";
  const auto earlier = earlier_run(dir, out);
  REQUIRE(earlier.count("stats.csv") == 1);
  for (const int sig : {SIGTERM, SIGHUP, SIGINT}) {
    DYNAMIC_SECTION("signal " << sig) {
      // Two SIGINTs: the first asks for a stop after the frame in flight, the second ends the run now.
      const int status = sig == SIGINT ? stopped_status(dir, out, earlier, {SIGINT, SIGINT})
                                       : stopped_status(dir, out, earlier, {sig});
      // Stopped by the signal itself (so a batch system sees it), or at 130 when the two SIGINTs
      // came before the first was acted on.
      CHECK((WIFSIGNALED(status) ? WTERMSIG(status) == sig : WEXITSTATUS(status) == 130));
    }
  }
}

TEST_CASE("outputs: two SIGTERMs at once still remove the staging folder before the run ends",
          "[reliability][outputs][interrupt]") {
  // A batch system may signal twice (its time-out, then its kill wait); a second handler taken by
  // another thread waits for the first one's removal instead of ending the process under it.
  TempDir dir;
  const auto out = dir.path / "run";
  const auto earlier = earlier_run(dir, out);
  const int status = stopped_status(dir, out, earlier, {SIGTERM, SIGTERM});
  CHECK((WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM));
}

TEST_CASE("outputs: a staging folder left by a killed run is removed by the next run into the same folder",
          "[reliability][outputs]") {
  TempDir dir;
  const auto out = dir.path / "run";
  const auto earlier = earlier_run(dir, out);
  REQUIRE(stop_long_run(dir, out, {SIGKILL}).progressed);  // as a power loss would: no handler runs
  CHECK(results_of(out) == earlier);
  CHECK(names_in(dir.path).size() == 5);  // cache, err.txt, run, run.partial-PID and its .owner
  // A folder merely named like a staging folder, without an owner file, is someone else's.
  fs::create_directories(dir.path / "mine.partial-1");
  std::ofstream(dir.path / "mine.partial-1" / "a") << "mine";
  REQUIRE(run_into(dir, kCommands[3], (dir.path / "other").string()).exit_code == 0);
  CHECK(names_in(dir.path) == std::set<std::string>{"cache", "err.txt", "mine.partial-1", "other", "run"});
  CHECK(results_of(out) == earlier);
}

TEST_CASE("outputs: scripts/sweep and scripts/report refuse an --out folder they did not write, before any run",
          "[reliability][outputs]") {
  TempDir dir;
  const auto u = dir.path / "u";
  fs::create_directories(u);
  std::ofstream(u / "notes.txt") << "mine";
  const auto sweep_file = dir.path / "s.yaml";
  std::ofstream(sweep_file)
      << "name: s\nset:\n  scene.name: box\n  scene.scale: 0.1\n  sim.frames: 1\naxes:\n  nodes: [1, 2]\n";
  const auto s = run_process(script("sweep") + " " + sweep_file.string() + " --out " + u.string());
  INFO(s.err);
  CHECK(s.exit_code == 2);
  CHECK(lines(s.err) == 1);
  CHECK_THAT(s.err, Catch::Contains("--out " + u.string() + ": is a folder that is not a sweep's result folder"));
  const auto file = dir.path / "f";
  std::ofstream(file) << "x";
  const auto r = run_process(script("report") + " --no-frames --stability --out " + file.string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("--out " + file.string() + ": is not a folder"));
  CHECK(names_in(u) == std::set<std::string>{"notes.txt"});
  CHECK(slurp(file) == "x");
}
