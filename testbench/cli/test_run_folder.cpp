// Run folders appear whole or not at all, and replace only what this program wrote.
#include <catch2/catch.hpp>
#include <fstream>

#include "common/process.hpp"
#include "testbench/cli/run_folder.hpp"

using we::cli::RunFolder;
using namespace we::test;  // the helpers of common/process.hpp
namespace fs = std::filesystem;

namespace {
void write_manifest(const RunFolder& f) { f.write("manifest.json", we::cli::manifest_json("test", 0)); }
}  // namespace

TEST_CASE("run folder: nothing is visible until commit, and an abandoned run leaves nothing", "[cli][run_folder]") {
  TempDir dir;
  const auto target = dir.path / "run";
  {
    RunFolder f(target.string());
    f.write("stats.csv", "a\n");
    CHECK_FALSE(fs::exists(target));
  }  // abandoned: not committed
  CHECK_FALSE(fs::exists(target));
  CHECK(fs::is_empty(dir.path));
}

TEST_CASE("run folder: commit replaces an earlier run whole", "[cli][run_folder]") {
  TempDir dir;
  const auto target = dir.path / "run";
  {
    RunFolder f(target.string());
    f.write("old.txt", "old");
    f.write("frames/0000.txt", "x");
    write_manifest(f);
    f.commit();
  }
  {
    RunFolder f(target.string());
    f.write("new.txt", "new");
    CHECK(slurp(target / "old.txt") == "old");  // the earlier run stays until the new one is whole
    write_manifest(f);
    f.commit();
  }
  CHECK(slurp(target / "new.txt") == "new");
  CHECK_FALSE(fs::exists(target / "old.txt"));
  CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 1);
}

TEST_CASE("run folder: a folder without our manifest is never committed over", "[cli][run_folder]") {
  TempDir dir;
  const auto target = dir.path / "run";
  RunFolder f(target.string());
  f.write("stats.csv", "a\n");
  CHECK_THROWS_AS(f.commit(), std::logic_error);  // no manifest: it would not be recognised as ours again
  write_manifest(f);
  // Something the program did not write appears at the path while the run goes on.
  fs::create_directories(target);
  std::ofstream(target / "precious") << "mine";
  CHECK_THROWS_AS(f.commit(), we::cli::OutputRefused);
  CHECK(slurp(target / "precious") == "mine");
}

TEST_CASE("run folder: the manifest is JSON with the build's facts", "[cli][run_folder]") {
  const auto m = we::cli::manifest_json("warpengine-sim cost --set \"x\"", 1.5004, {{"first_frame_wall_s", 0.25}});
  CHECK_THAT(m, Catch::Contains("\"git_revision\"") && Catch::Contains("cost --set \\\"x\\\""));
  const auto j = nlohmann::ordered_json::parse(m);
  CHECK(j["program"] == "warpengine-sim");
  CHECK(j["wall_time_s"] == 1.5);  // to the ms
  CHECK(j["first_frame_wall_s"] == 0.25);
  CHECK(j.back() == 1.5);  // the extra fields before the wall time
  // A command line that is not UTF-8 (a path) is written, with U+FFFD.
  CHECK_NOTHROW(nlohmann::json::parse(we::cli::manifest_json("run -o \xff", 0)));
}
