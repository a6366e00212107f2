// Run folders appear whole or not at all.
#include <catch2/catch.hpp>

#include "common/process.hpp"
#include "testbench/cli/run_folder.hpp"

using we::cli::RunFolder;
using we::test::slurp;
using we::test::TempDir;

TEST_CASE("run folder: nothing is visible until commit, and an abandoned run leaves nothing", "[cli][run_folder]") {
  TempDir dir;
  const auto target = dir.path / "run";
  {
    RunFolder f(target);
    f.write("stats.csv", "a\n");
    CHECK_FALSE(std::filesystem::exists(target));
  }  // abandoned: not committed
  CHECK_FALSE(std::filesystem::exists(target));
  CHECK(std::filesystem::is_empty(dir.path));
}

TEST_CASE("run folder: commit replaces an earlier run whole", "[cli][run_folder]") {
  TempDir dir;
  const auto target = dir.path / "run";
  {
    RunFolder f(target);
    f.write("old.txt", "old");
    f.write("frames/0000.txt", "x");
    f.commit();
  }
  {
    RunFolder f(target);
    f.write("new.txt", "new");
    CHECK(slurp(target / "old.txt") == "old");  // the earlier run stays until the new one is whole
    f.commit();
  }
  CHECK(slurp(target / "new.txt") == "new");
  CHECK_FALSE(std::filesystem::exists(target / "old.txt"));
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("run folder: the manifest is JSON with the build's facts", "[cli][run_folder]") {
  const auto m = we::cli::manifest_json("warpengine-sim cost --set \"x\"", 1.5);
  CHECK_THAT(m, Catch::Contains("\"git_revision\"") && Catch::Contains("\"wall_time_s\": 1.500"));
  CHECK_THAT(m, Catch::Contains("cost --set \\\"x\\\""));
}
