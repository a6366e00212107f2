// The warpengine-sim command line as a user meets it: help, version, config commands, cost, errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "common/process.hpp"
#include "testbench/cli/run_folder.hpp"
#include "testbench/cli/run_stats.hpp"

using we::test::lines;
using we::test::run_process;
using we::test::TempDir;

namespace {
const std::string sim = WE_SIM_EXE;

}  // namespace

TEST_CASE("cli: --help lists the subcommands, --version names SystemC", "[cli]") {
  auto r = run_process(sim + " --help");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("config") && Catch::Contains("cost"));
  r = run_process(sim + " --version");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("SystemC 2.3.4") && Catch::Contains("C++17"));
}

TEST_CASE("cli: build-info names the revision and the executable's content hash, as manifests do", "[cli]") {
  const auto r = run_process(sim + " build-info");
  REQUIRE(r.exit_code == 0);
  std::ifstream exe(sim, std::ios::binary);
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 of the file, computed apart from the simulator
  for (char c; exe.get(c);) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  CHECK_THAT(r.out, Catch::Contains(fmt::format("\"sim_hash\": \"{:016x}\"", h)) && Catch::Contains("\"git_revision\": \"") &&
                        Catch::StartsWith("{\n") && Catch::EndsWith("}\n"));
  const auto m = we::cli::manifest_json("test", 0);
  CHECK_THAT(m, Catch::Contains("\"sim_hash\": \""));
}

TEST_CASE("cli: no or an unknown subcommand is a usage error, exit 2", "[cli][errors]") {
  auto r = run_process(sim);
  CHECK(r.exit_code == 2);
  r = run_process(sim + " frobnicate");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
}

TEST_CASE("cli: config explain, list, dump and check", "[cli][config]") {
  auto r = run_process(sim + " config explain ring.bandwidth");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("8 Gb/s") && Catch::Contains("bandwidth"));
  r = run_process(sim + " config explain ring.bandwith");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("did you mean ring.bandwidth"));
  r = run_process(sim + " config list");
  CHECK_THAT(r.out, Catch::Contains("warp_array.clock"));
  r = run_process(sim + " config dump --set nodes=9 --set 'ring.bandwidth=64 Gb/s'");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("nodes: 9") && Catch::Contains("bandwidth: 64 Gb/s"));
  r = run_process(sim + " config check --config configs/warpengine.yaml");
  CHECK(r.exit_code == 0);
  r = run_process(sim + " config explain tile_cache.capacity");
  CHECK_THAT(r.out, Catch::Contains("prefixes: decimal (powers of 1000): kB") && Catch::Contains("binary (powers of 1024): KiB"));
}

TEST_CASE("cli: config check checks the --set overrides it is given", "[cli][config][errors]") {
  auto r = run_process(sim + " config check --set ring.bandwidth=16");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("--set ring.bandwidth=16: ring.bandwidth: 16 has no unit; expected a bandwidth such as 16 Gb/s"));
  r = run_process(sim + " config check --set 'ring.bandwidth=16 Gbps' --set nodes=8");
  CHECK(r.exit_code == 0);
  CHECK(r.out == "defaults with 2 --set overrides: ok\n");
}

TEST_CASE("cli: a bad config is one line naming file, line and key, exit 2", "[cli][errors]") {
  TempDir dir;
  const auto path = (dir.path / "bad.yaml").string();
  {
    std::ofstream f(path);
    f << "nodes: 4\nring:\n  bandwith: 8 Gb/s\n";
  }
  auto r = run_process(sim + " config check --config " + path);
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains(path + ":3: ring.bandwith: unknown key"));
  r = run_process(sim + " cost --set nodes=0");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("nodes: 0 is out of range"));
  r = run_process(sim + " cost --config " + (dir.path / "missing.yaml").string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("missing.yaml: cannot open"));
}

TEST_CASE("cli: cost prints the paper's closed forms and writes a complete folder", "[cli][cost]") {
  TempDir dir;
  const auto out = dir.path / "cost";
  auto r = run_process(sim + " cost --set nodes=32 --out " + out.string());
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("MWarps/s") && Catch::Contains("AGP 2x") && Catch::Contains("fps"));
  for (const char* f : {"cost.txt", "cost.json", "config.yaml", "manifest.json"}) {
    INFO(f);
    CHECK(std::filesystem::exists(out / f));
  }
  CHECK_THAT(we::test::slurp(out / "config.yaml"), Catch::Contains("nodes: 32"));
  const auto manifest = we::test::slurp(out / "manifest.json");
  CHECK_THAT(manifest, Catch::Contains("\"systemc_version\": \"2.3.4") && Catch::Contains("--set nodes=32"));
  // Only the committed folder remains: no staging folder beside it.
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) entries += e.is_directory();
  CHECK(entries == 1);
  // The written config reproduces the run.
  r = run_process(sim + " cost --json --config " + (out / "config.yaml").string());
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"nodes\": 32"));
}

TEST_CASE("cli: a failing run leaves an earlier output folder untouched", "[cli][errors]") {
  TempDir dir;
  const auto out = dir.path / "cost";
  REQUIRE(run_process(sim + " cost --out " + out.string()).exit_code == 0);
  const auto before = we::test::slurp(out / "config.yaml");
  CHECK(run_process(sim + " cost --set nodes=-3 --out " + out.string()).exit_code == 2);
  CHECK(we::test::slurp(out / "config.yaml") == before);
}

TEST_CASE("bootstrap: a wrong tarball, a missing compiler or prefix is refused in one line", "[cli][bootstrap]") {
  TempDir dir;
  const std::string env = "WARPENGINE_SKIP_APT=1 WARPENGINE_CACHE=" + dir.path.string() + " ";
  auto r = run_process(env + "WARPENGINE_SYSTEMC_TARBALL=/etc/hostname scripts/bootstrap");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("error: checksum mismatch for /etc/hostname"));
  r = run_process(env + "CXX=no-such-compiler scripts/bootstrap");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("error: no C++ compiler 'no-such-compiler'"));
  r = run_process(env + "WARPENGINE_SYSTEMC_PREFIX=/nonexistent scripts/bootstrap");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("has no lib/cmake/SystemCLanguage"));
}

TEST_CASE("cli: summary.json is JSON whatever the scene's name and however undefined a figure", "[cli][outputs]") {
  we::config::Config cfg;
  cfg.set("scene.name=my \"best\" scene\\v2.yaml");
  we::cli::RunSummary s;
  s.frames = 2;
  s.mean_imbalance_time = std::numeric_limits<double>::infinity();  // a node without work
  s.mean_imbalance_tiles = std::numeric_limits<double>::quiet_NaN();
  const std::string json = we::cli::summary_json(s, cfg);
  CHECK_THAT(json, Catch::Contains("\"scene\": \"my \\\"best\\\" scene\\\\v2.yaml\"") &&
                       Catch::Contains("\"mean_imbalance_time\": null") && Catch::Contains("\"mean_imbalance_tiles\": null"));
  TempDir d;
  std::ofstream(d.path / "summary.json") << json;
  // An independent parser: Python's, strict (no NaN or Infinity).
  const auto r = run_process("python3 -c 'import json,sys; json.load(open(sys.argv[1]), parse_constant=lambda c: 1/0)' " +
                             (d.path / "summary.json").string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
}
