// The stability suite (CTest label `stability`): each case drives a method into the regime where it
// breaks, asserts the simulator stays well defined (exit 0, no crash or deadlock, every output there,
// every figure finite) and records how badly the method did in WE_STABILITY_DIR/<case>.json, which
// scripts/report turns into its "where methods fail" section. Small scenes: the label takes well
// under a minute; the large versions are benchmarks.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

#include "common/process.hpp"

using we::test::run_process;
using we::test::sim;
using we::test::slurp;
using we::test::TempDir;
namespace fs = std::filesystem;

namespace {
const std::string scenes = WE_STABILITY_SCENES;
// Small everywhere: a 320x216 output in 64x64 regions (5x4 of them over 4 nodes).
const std::string small =
    " --set output.resolution=320x216 --set region.width=64 --set region.height=64"
    " --set sim.trace=false --set nodes=4";

// Every number of summary.json, by key.
std::map<std::string, double> summary(const fs::path& run) {
  std::map<std::string, double> m;
  const std::string s = slurp(run / "summary.json");
  const std::regex num("\"([a-zA-Z_]+)\": (-?[0-9.eE+-]+|nan|-nan|inf|-inf)");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), num); it != std::sregex_iterator(); ++it)
    m[(*it)[1]] = std::stod((*it)[2]);
  return m;
}

// One column of stats.csv.
std::vector<double> column(const fs::path& run, const std::string& name) {
  std::istringstream in(slurp(run / "stats.csv"));
  std::string line, cell;
  std::getline(in, line);
  std::istringstream head(line);
  int idx = -1;
  for (int i = 0; std::getline(head, cell, ','); ++i)
    if (cell == name) idx = i;
  REQUIRE(idx >= 0);
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (int i = 0; std::getline(row, cell, ','); ++i)
      if (i == idx) v.push_back(std::stod(cell));
  }
  return v;
}

// Runs `args` into `out`; checks it ran to completion with complete, finite outputs; returns the summary.
std::map<std::string, double> run_well_defined(const fs::path& out, const std::string& args, int frames) {
  const auto r = run_process(sim + " run" + small + args + " -o " + out.string());
  INFO(args << "\n" << r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"stats.csv", "summary.json", "config.yaml", "manifest.json"}) {
    INFO(f);
    REQUIRE(fs::exists(out / f));
  }
  const std::string stats = slurp(out / "stats.csv");
  CHECK(we::test::lines(stats) == static_cast<std::size_t>(frames) + 1);
  CHECK(stats.find("nan") == std::string::npos);
  CHECK(stats.find("inf") == std::string::npos);
  const auto s = summary(out);
  CHECK(s.size() > 10);
  for (const auto& [k, v] : s) {
    INFO(k);
    CHECK(std::isfinite(v));
  }
  CHECK(s.at("sustained_fps_modeled") > 0);
  return s;
}

// WE_STABILITY_DIR/<name>.json: what the case measured, figure by figure, and a sentence on it.
void record(const std::string& name, const std::string& what,
            const std::vector<std::pair<std::string, double>>& figures) {
  fs::create_directories(WE_STABILITY_DIR);
  std::ostringstream j;
  j << "{\n  \"case\": \"" << name << "\",\n  \"what\": \"" << what << "\",\n  \"figures\": {";
  for (std::size_t i = 0; i < figures.size(); ++i)
    j << (i ? ",\n    " : "\n    ") << '"' << figures[i].first << "\": " << figures[i].second;
  j << "\n  }\n}\n";
  const fs::path p = fs::path(WE_STABILITY_DIR) / (name + ".json");
  const fs::path tmp = fs::path(WE_STABILITY_DIR) / (name + ".json.partial");
  std::ofstream(tmp) << j.str();
  fs::rename(tmp, p);
}

double max_of(const std::vector<double>& v) { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }
}  // namespace

TEST_CASE("stability: vfc on the helicopter, whose top image's tiles straddle it and the ground", "[stability]") {
  TempDir d;
  const std::string base =
      " --set scene.name=helicopter --set scene.scale=0.5 --set sim.frames=2 --set sim.detail=counts"
      " --set sim.fidelity=analytic --no-truth";
  const auto vfc = run_well_defined(d.path / "vfc", base + " --set host.mode=vfc", 2);
  const auto ts = run_well_defined(d.path / "vfcts", base + " --set host.mode=vfcts", 2);
  CHECK(vfc.at("mean_error_pct") >= 0);
  CHECK(vfc.at("mean_error_pct") <= 100);
  record("vfc_helicopter", "bin entries warped for nothing (error) and overlap, vfc against vfcts, on the helicopter",
         {{"vfc_error_pct", vfc.at("mean_error_pct")},
          {"vfcts_error_pct", ts.at("mean_error_pct")},
          {"vfc_overlap", vfc.at("mean_overlap")},
          {"vfcts_overlap", ts.at("mean_overlap")}});
}

TEST_CASE("stability: a camera inside the frustum of the tiles it sees, close to their samples", "[stability]") {
  TempDir d;
  const auto s = run_well_defined(d.path / "run",
                                  " --set scene.name=" + scenes +
                                      "/box_inside.yaml --set sim.frames=4"
                                      " --set sim.fidelity=analytic",
                                  4);
  const auto holes = column(d.path / "run", "hole_fraction");
  for (double h : holes) CHECK((h >= 0 && h <= 1));
  CHECK(s.at("min_psnr_dB") > 0);
  record("camera_inside_tile_frustum", "image quality as the camera flies into the tiles' frusta (magnified samples)",
         {{"mean_psnr_dB", s.at("mean_psnr_dB")},
          {"min_psnr_dB", s.at("min_psnr_dB")},
          {"max_hole_fraction", max_of(holes)},
          {"mean_overlap", s.at("mean_overlap")}});
}

TEST_CASE("stability: the rot path, 90 degrees a second, against typ", "[stability]") {
  TempDir d;
  const std::string base =
      " --set scene.name=town --set scene.scale=0.25 --set sim.frames=6 --set sim.detail=predicted"
      " --set sim.fidelity=analytic --no-truth";
  const auto rot = run_well_defined(d.path / "rot", base + " --set scene.path=rot", 6);
  const auto typ = run_well_defined(d.path / "typ", base + " --set scene.path=typ", 6);
  // Turning sweeps the tiles across the screen's regions, so more of them change node each frame
  // than on the walk (measured: 512 against 292 a frame).
  CHECK(rot.at("mean_peer_tiles") > 1.2 * typ.at("mean_peer_tiles"));
  record("rot_path", "node-to-node and host tiles a frame while turning at 90 deg/s, against the typ walk",
         {{"rot_mean_peer_tiles", rot.at("mean_peer_tiles")},
          {"typ_mean_peer_tiles", typ.at("mean_peer_tiles")},
          {"rot_max_host_tiles", rot.at("max_host_tiles")},
          {"typ_max_host_tiles", typ.at("max_host_tiles")}});
}

TEST_CASE("stability: a cell transition replaces half of the reference images at once", "[stability]") {
  TempDir d;
  const auto s = run_well_defined(d.path / "run",
                                  " --set scene.name=" + scenes +
                                      "/town_transition.yaml"
                                      " --set sim.frames=7 --set sim.detail=predicted --set sim.fidelity=at --no-truth",
                                  7);
  const auto host = column(d.path / "run", "host_tiles");
  REQUIRE(host.size() == 7);
  // After the first frame, the frame crossing x = 35 downloads the most from the host.
  double steady = 0;
  for (std::size_t k = 1; k < host.size(); ++k) steady = std::max(steady, std::min(host[k], host[k - 1]));
  const double peak = max_of(std::vector<double>(host.begin() + 1, host.end()));
  CHECK(peak > steady);
  record("cell_transition", "host tiles in the transition frame against the steady frames around it",
         {{"transition_host_tiles", peak},
          {"steady_host_tiles_max", steady},
          {"max_frame_time_ms", max_of(column(d.path / "run", "frame_time_ms"))}});
}

TEST_CASE("stability: greedy allocation every frame moves regions and storms the ring", "[stability]") {
  TempDir d;
  const std::string base =
      " --set scene.name=town --set scene.scale=0.25 --set sim.frames=6 --set sim.detail=predicted"
      " --set sim.fidelity=at --set nodes=8 --no-truth";
  const auto greedy = run_well_defined(d.path / "greedy", base + " --set host.allocation=greedy", 6);
  const auto stat = run_well_defined(d.path / "static", base + " --set host.allocation=static", 6);
  // Greedy reallocation every frame balances the nodes better and moves regions, so more tiles go
  // node to node (measured: imbalance 2.18 against 4.80, 445 against 378 peer tiles a frame).
  CHECK(greedy.at("mean_peer_tiles") > stat.at("mean_peer_tiles"));
  CHECK(greedy.at("mean_imbalance_time") < stat.at("mean_imbalance_time"));
  record("greedy_storm", "node-to-node tiles a frame, greedy every frame against static interleaving (8 nodes)",
         {{"greedy_mean_peer_tiles", greedy.at("mean_peer_tiles")},
          {"greedy_max_peer_tiles", greedy.at("max_peer_tiles")},
          {"static_mean_peer_tiles", stat.at("mean_peer_tiles")},
          {"static_max_peer_tiles", stat.at("max_peer_tiles")},
          {"greedy_imbalance_time", greedy.at("mean_imbalance_time")},
          {"static_imbalance_time", stat.at("mean_imbalance_time")}});
}

TEST_CASE("stability: lt on a saturated ring against at", "[stability]") {
  TempDir d;
  const std::string base =
      " --set scene.name=town --set scene.scale=0.25 --set sim.frames=3 --set sim.detail=predicted"
      " --set 'ring.bandwidth=0.05 Gb/s' --set host.allocation=greedy --no-truth";
  run_well_defined(d.path / "lt", base + " --set sim.fidelity=lt", 3);
  run_well_defined(d.path / "at", base + " --set sim.fidelity=at", 3);
  const auto lt = column(d.path / "lt", "frame_time_ms"), at = column(d.path / "at", "frame_time_ms");
  const auto util = column(d.path / "at", "ring_busiest_util_pct");
  double worst = 0;
  for (std::size_t k = 0; k < lt.size(); ++k) {
    CHECK(at[k] >= lt[k] * (1 - 1e-9));  // contention only delays
    worst = std::max(worst, 100 * (at[k] - lt[k]) / at[k]);
  }
  // lt fails here by a stated amount: it charges each link by bandwidth, a quantum at a time, and
  // is bounded by the busiest link's work (its roofline), but is blind to the order the queues and
  // the depth-limited stops impose, so it is short of at, most in the cold first frame (measured:
  // 23.5%, at's longest frame 905 ms).
  CHECK(worst > 5);
  record("lt_saturated_ring", "lt's frame-time error against at when the ring saturates (0.05 Gb/s links, greedy)",
         {{"lt_worst_error_pct", worst},
          {"at_ring_busiest_util_pct_max", max_of(util)},
          {"at_max_frame_time_ms", max_of(at)}});
}

TEST_CASE("stability: a tile cache too small for a region's bin", "[stability]") {
  TempDir d;
  const std::string base =
      " --set scene.name=town --set scene.scale=0.25 --set sim.frames=3 --set sim.detail=predicted"
      " --set sim.fidelity=at --set host.cache_policy=lru --no-truth";
  const auto tiny = run_well_defined(d.path / "tiny", base + " --set 'tile_cache.capacity=0.25 Mbit'", 3);
  const auto big = run_well_defined(d.path / "big", base, 3);
  CHECK(tiny.at("mean_host_tiles") + tiny.at("mean_peer_tiles") >=
        big.at("mean_host_tiles") + big.at("mean_peer_tiles"));
  record("tile_cache_too_small", "tiles moved a frame with a 16-tile LRU tile cache against the paper's 16 Ktiles",
         {{"tiny_mean_host_tiles", tiny.at("mean_host_tiles")},
          {"tiny_mean_peer_tiles", tiny.at("mean_peer_tiles")},
          {"big_mean_host_tiles", big.at("mean_host_tiles")},
          {"big_mean_peer_tiles", big.at("mean_peer_tiles")},
          {"tiny_sustained_fps_modeled", tiny.at("sustained_fps_modeled")},
          {"big_sustained_fps_modeled", big.at("sustained_fps_modeled")}});
}

TEST_CASE("stability: noisy range-finder depth in the reading room", "[stability]") {
  TempDir d;
  const std::string base = " --set scene.scale=0.5 --set sim.frames=2 --set sim.fidelity=analytic";
  const auto noisy = run_well_defined(d.path / "noisy", base + " --set scene.name=" + scenes + "/room_noisy.yaml", 2);
  const auto clean = run_well_defined(d.path / "clean", base + " --set scene.name=room", 2);
  CHECK(noisy.at("mean_psnr_dB") > 0);
  record("noisy_depth", "image quality, error and overlap with 5 cm depth noise against clean depth (room)",
         {{"noisy_mean_psnr_dB", noisy.at("mean_psnr_dB")},
          {"clean_mean_psnr_dB", clean.at("mean_psnr_dB")},
          {"noisy_error_pct", noisy.at("mean_error_pct")},
          {"clean_error_pct", clean.at("mean_error_pct")},
          {"noisy_overlap", noisy.at("mean_overlap")},
          {"clean_overlap", clean.at("mean_overlap")}});
}
