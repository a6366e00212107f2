// The warpengine-sim command line as a user meets it: help, version, config commands, cost, errors.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/process.hpp"
#include "testbench/cli/run_folder.hpp"
#include "testbench/cli/run_stats.hpp"

using namespace we::test;  // the helpers of common/process.hpp

namespace {
// Runs the simulator with `args`, which must succeed and print each of `texts`.
void check_prints(const std::string& args, const std::vector<std::string>& texts) {
  const auto r = run_process(sim + args);
  INFO(args << "\n" << r.err);
  CHECK(r.exit_code == 0);
  for (const auto& t : texts) CHECK_THAT(r.out, Catch::Contains(t));
}
}  // namespace

TEST_CASE("cli: --help lists the subcommands, --version names SystemC", "[cli]") {
  check_prints(" --help", {"config", "cost"});
  check_prints(" --version", {"SystemC 2.3.4", "C++17"});
}

TEST_CASE("cli: build-info names the revision and the executable's content hash, as manifests do", "[cli]") {
  const auto r = run_process(sim + " build-info");
  REQUIRE(r.exit_code == 0);
  std::ifstream exe(sim, std::ios::binary);
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 of the file, computed apart from the simulator
  for (char c; exe.get(c);) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  CHECK_THAT(r.out, Catch::Contains(fmt::format("\"sim_hash\": \"{:016x}\"", h)) &&
                        Catch::Contains("\"git_revision\": \"") && Catch::StartsWith("{\n") && Catch::EndsWith("}\n"));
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
  check_prints(" config explain ring.bandwidth", {"8 Gb/s", "bandwidth"});
  const auto r = run_process(sim + " config explain ring.bandwith");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("did you mean ring.bandwidth"));
  check_prints(" config list", {"warp_array.clock"});
  check_prints(" config dump --set nodes=9 --set 'ring.bandwidth=64 Gb/s'", {"nodes: 9", "bandwidth: 64 Gb/s"});
  check_prints(" config check --config configs/warpengine.yaml", {});
  check_prints(" config explain tile_cache.capacity",
               {"prefixes: decimal (powers of 1000): kB", "binary (powers of 1024): KiB"});
}

TEST_CASE("cli: config check checks the --set overrides it is given", "[cli][config][errors]") {
  auto r = run_process(sim + " config check --set ring.bandwidth=16");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(
      r.err,
      Catch::Contains("--set ring.bandwidth=16: ring.bandwidth: 16 has no unit; expected a bandwidth such as 16 Gb/s"));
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
                       Catch::Contains("\"mean_imbalance_time\": null") &&
                       Catch::Contains("\"mean_imbalance_tiles\": null"));
  // Not measured (no ground truth, the predicted detail): null, never -1.
  CHECK_THAT(json, Catch::Contains("\"mean_psnr_dB\": null") && Catch::Contains("\"mean_error_pct\": null") &&
                       Catch::Contains("\"nodes\": 4,") && !Catch::Contains("-1"));
  TempDir d;
  std::ofstream(d.path / "summary.json") << json;
  // An independent parser: Python's, strict (no NaN or Infinity).
  const auto r =
      run_process("python3 -c 'import json,sys; json.load(open(sys.argv[1]), parse_constant=lambda c: 1/0)' " +
                  (d.path / "summary.json").string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
}

TEST_CASE("cli: one table of figures makes stats.csv, summary.json, the printed summary and docs/outputs.md",
          "[cli][outputs][docs]") {
  const auto& frame = we::cli::frame_figures();
  const auto& summary = we::cli::summary_figures();
  std::vector<std::string> names;
  for (const auto& f : frame) names.emplace_back(f.name);
  for (const auto& f : summary) names.emplace_back(f.name);
  CHECK(frame.size() == 34);
  // stats.csv's header is the frame figures' names in order.
  std::string header;
  for (std::size_t i = 0; i < frame.size(); ++i) header += (i ? "," : "") + std::string(frame[i].name);
  CHECK(we::cli::stats_csv({}) == header + "\n");
  // summary.json's keys are the summary figures' names in order; the printed summary has a row for
  // every figure with a label, with its unit.
  we::config::Config cfg;
  we::cli::FrameRecord r;
  r.engine.frame_time_s = 0.01;
  r.engine.critical_node = -1;
  const auto s = we::cli::summarize({r});
  const auto json = nlohmann::ordered_json::parse(we::cli::summary_json(s, cfg));
  std::vector<std::string> keys;
  for (const auto& [k, v] : json.items()) keys.push_back(k);
  REQUIRE(keys.size() == summary.size());
  for (std::size_t i = 0; i < summary.size(); ++i) CHECK(keys[i] == summary[i].name);
  const std::string printed = we::cli::summary_table(s, cfg);
  for (const auto& f : summary)
    if (f.label) {
      INFO(f.name);
      CHECK_THAT(printed, Catch::Contains(f.label));
    }
  CHECK_THAT(printed, Catch::Contains("n/a dB"));  // no ground truth: not a number
  // An empty frame's critical node and waits are empty cells, not -1.
  CHECK_THAT(we::cli::stats_csv({r}), Catch::EndsWith(",0.000000,,,\n"));
  // Every figure is described, once; the docs page holds the generated tables (scripts/docs writes them).
  for (const auto& f : frame) CHECK(std::string(f.description).size() > 5);
  for (const auto& f : summary) CHECK(std::string(f.description).size() > 5);
  std::sort(names.begin(), names.end());
  CHECK(std::adjacent_find(names.begin(), names.end()) == names.end());
  std::ifstream in("docs/outputs.md");
  REQUIRE(in);
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(docs, Catch::Contains(we::cli::figures_markdown()));
  const auto cmd = run_process(sim + " stats docs");
  CHECK(cmd.exit_code == 0);
  CHECK(cmd.out == we::cli::figures_markdown());
  // And as JSON, for the sweep's figures.json (the report's axis labels).
  const auto j = nlohmann::json::parse(run_process(sim + " stats docs --json").out);
  REQUIRE(j["frame"].size() == frame.size());
  REQUIRE(j["summary"].size() == summary.size());
  CHECK(j["frame"][1]["name"] == "frame_time_ms");
  CHECK(j["frame"][1]["unit"] == "ms");
  CHECK(j["summary"][7]["name"] == summary[7].name);
}

TEST_CASE("cli: config check --each checks a sweep's points; config values gives SI columns", "[cli][config]") {
  TempDir d;
  std::ofstream(d.path / "points.json") << R"([{"point": "nodes=2", "config": "", "set": ["nodes=2"]},
    {"point": "nodes=4 ring.bandwidth=16", "config": "", "set": ["nodes=4", "ring.bandwidth=16"]}])";
  auto r = run_process(sim + " config check --each " + (d.path / "points.json").string());
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err,
             Catch::Contains("point 'nodes=4 ring.bandwidth=16': --set ring.bandwidth=16: ring.bandwidth: 16 has "
                             "no unit"));
  std::ofstream(d.path / "points.json") << R"([{"point": "nodes=2", "set": ["nodes=2"]}])";
  r = run_process(sim + " config check --each " + (d.path / "points.json").string());
  CHECK(r.exit_code == 0);
  CHECK(r.out == "1 points: ok\n");
  std::ofstream(d.path / "c.yaml") << "ring:\n  bandwidth: 16 Gb/s\nnodes: 8\n";
  r = run_process(sim + " config values " + (d.path / "c.yaml").string());
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["ring.bandwidth[B/s]"].get<double>() == Approx(2e9));
  CHECK(j["ring.bandwidth"] == "16 Gb/s");
  CHECK(j["nodes"] == 8);
  CHECK(j["agp.latency[s]"].get<double>() == Approx(1e-6));
  CHECK(j["sim.trace"] == true);
  CHECK(j["host.mode"] == "vfc");
  CHECK(j.find("scene.options.blocks") == j.end());  // only the options set
  // A scene option is a column too: two configs apart only by one are two points of a sweep.
  std::ofstream(d.path / "o.yaml") << "scene:\n  name: town\n  options:\n    cell_blocks: 2\n";
  r = run_process(sim + " config values " + (d.path / "o.yaml").string());
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.out)["scene.options.cell_blocks"].get<double>() == 2);
}

TEST_CASE("cli: the README stays short, and every page and picture it links is there", "[cli][docs]") {
  std::ifstream in("README.md");
  REQUIRE(in);
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(lines(readme) < 150);
  // Markdown links and images: ](path), the ones inside the repository.
  int links = 0;
  for (std::size_t at = readme.find("]("); at != std::string::npos; at = readme.find("](", at + 2)) {
    const std::string target = readme.substr(at + 2, readme.find(')', at) - at - 2);
    if (target.rfind("http", 0) == 0) continue;
    INFO(target);
    CHECK(std::filesystem::exists(target));
    ++links;
  }
  CHECK(links >= 10);
  CHECK_THAT(readme, Catch::Contains("docs/architecture.svg") && Catch::Contains("docs/first-what-if.png") &&
                         Catch::Contains("scripts/demo ") && Catch::Contains("scripts/test ") &&
                         Catch::Contains("Sort-First Parallelism for Image-Based Rendering"));
  CHECK(std::filesystem::exists("LICENSE"));
}
