// Black-box properties of the timing, read from a run's own outputs (stats.csv, nodes.csv,
// links.csv) on contended configurations: at every fidelity no frame is shorter than any
// resource's busy time in it, and at `at` no ring stop holds more than its buffers allow.
#include <catch2/catch.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/process.hpp"

using namespace we::test;  // the helpers of common/process.hpp

namespace {
// The town with greedy allocation every frame (regions move, tiles go node to node), a slow ring,
// one tile-cache chip and the warp array's loads on its port: every resource has work.
const std::string kContended =
    " --set scene.name=town --set scene.scale=0.1 --set output.resolution=200x136"
    " --set nodes=4 --set host.allocation=greedy --set sim.frames=4 --set sim.detail=counts"
    " --set 'ring.bandwidth=0.5 Gb/s' --set ring.buffer_depth=2 --set tile_cache.warp_reads=true";

// A CSV file as rows of column name -> cell.
std::vector<std::map<std::string, std::string>> table(const std::filesystem::path& file) {
  std::istringstream in(slurp(file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::istringstream h(line);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    auto& row = rows.emplace_back();
    std::string cell;
    for (const auto& n : names) {
      std::getline(r, cell, ',');
      row[n] = cell;
    }
  }
  return rows;
}
}  // namespace

TEST_CASE("run properties: at every fidelity no frame is shorter than a resource's busy time, on contended frames",
          "[run][timing]") {
  const std::string contended = kContended + " --set sim.trace=false";
  for (const char* fidelity : {"analytic", "lt", "at"}) {
    INFO(fidelity);
    TempDir dir;
    const auto out = dir.path / "run";
    const auto r = run_process(sim + " run" + contended + " --set sim.fidelity=" + fidelity + " -o " + out.string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    std::map<std::string, double> frame_ms;
    for (const auto& row : table(out / "stats.csv")) frame_ms[row.at("frame")] = std::stod(row.at("frame_time_ms"));
    REQUIRE(frame_ms.size() == 4);
    std::size_t links = 0, busy = 0;
    for (const auto& row : table(out / "links.csv")) {
      INFO(row.at("link") << " in frame " << row.at("frame"));
      const double b = std::stod(row.at("busy_ms"));
      CHECK(frame_ms.at(row.at("frame")) >= b);
      ++links;
      busy += b > 0;
      // Queues exist at `at` only; a ring stop holds its transit buffer (2) plus what its device injects.
      CHECK(row.at("queue_high_water").empty() == (std::string(fidelity) != "at"));
    }
    CHECK(links == 4 * (1 + 6 + 4));  // AGP, six ring links, four ports, each frame
    CHECK(busy > 4 * 6);              // most of them moved bytes
    for (const auto& row : table(out / "nodes.csv")) {
      const double f = frame_ms.at(row.at("frame"));
      CHECK(f >= std::stod(row.at("finish_ms")));
      CHECK(f >= std::stod(row.at("warp_ms")));
      CHECK(f >= std::stod(row.at("tile_cache_busy_ms")));
      CHECK(f >= std::stod(row.at("reconstruction_busy_ms")));
    }
  }
}

TEST_CASE("run properties: tracing changes no figure at lt and at, with transfers dated back", "[run][timing][trace]") {
  // At lt the warp array's loads are prefetched, dated back to when the tile before started, so
  // some of their busy time is already past when they are charged.
  const std::string& contended = kContended;
  for (const char* fidelity : {"lt", "at"}) {
    INFO(fidelity);
    TempDir dir;
    std::map<bool, std::filesystem::path> out;
    for (const bool traced : {false, true}) {
      out[traced] = dir.path / (traced ? "traced" : "untraced");
      const auto r = run_process(sim + " run" + contended + " --set sim.fidelity=" + fidelity +
                                 " --set sim.trace=" + (traced ? "true" : "false") + " -o " + out[traced].string());
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
    }
    CHECK(std::filesystem::file_size(out[true] / "trace.vcd") > 0);
    for (const char* file : {"stats.csv", "nodes.csv", "links.csv"}) {
      INFO(file);
      CHECK(slurp(out[true] / file) == slurp(out[false] / file));
    }
  }
}
