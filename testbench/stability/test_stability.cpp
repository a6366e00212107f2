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

using namespace we::test;  // the helpers of common/process.hpp
namespace fs = std::filesystem;

namespace {
const std::string scenes = WE_STABILITY_SCENES;
// Small everywhere: a 320x216 output in 64x64 regions (5x4 of them over 4 nodes).
const std::string small =
    " --set output.resolution=320x216 --set region.width=64 --set region.height=64"
    " --set sim.trace=false --set nodes=4";
// The cases on tiles and links: the town at a quarter of its size, subsamples predicted, no truth.
const std::string town = " --set scene.name=town --set scene.scale=0.25 --set sim.detail=predicted --no-truth";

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

using Figures = std::vector<std::pair<std::string, double>>;

// WE_STABILITY_DIR/<name>.json: what the case measured, figure by figure, and a sentence on it.
void record(const std::string& name, const std::string& what, const Figures& figures) {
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

// One run of a case: its name (its folder, and the prefix of its figures) and its summary.
struct Run {
  std::string name;
  std::map<std::string, double> summary;
  double at(const std::string& key) const { return summary.at(key); }
};

// A figure a case records of its runs, "<run>_<name>": the summary's `key`, by default the name.
struct Figure {
  std::string name, key;
  Figure(const char* same) : name(same), key(same) {}  // implicit: a plain key names its own figure
  explicit Figure(std::string n, std::string k) : name(std::move(n)), key(std::move(k)) {}
};

// The figures of each run in turn (run by run), or of each figure in turn (figure by figure).
Figures by_run(std::initializer_list<Run> runs, std::initializer_list<Figure> figures) {
  Figures out;
  for (const Run& r : runs)
    for (const Figure& f : figures) out.emplace_back(r.name + "_" + f.name, r.at(f.key));
  return out;
}
Figures by_figure(std::initializer_list<Run> runs, std::initializer_list<Figure> figures) {
  Figures out;
  for (const Figure& f : figures)
    for (const Run& r : runs) out.emplace_back(r.name + "_" + f.name, r.at(f.key));
  return out;
}
// The figures of `parts`, in order.
Figures join(std::initializer_list<Figures> parts) {
  Figures out;
  for (const Figures& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// The runs of one case, each into its own folder of a temp dir: `frames` frames, the case's
// settings, then the run's own.
class Case {
 public:
  Case(int frames, const std::string& settings)
      : settings_(" --set sim.frames=" + std::to_string(frames) + settings), frames_(frames) {}
  Run run(const std::string& name, const std::string& more = "") const {
    return {name, run_well_defined(dir_.path / name, settings_ + more, frames_)};
  }
  // One column of a run's stats.csv.
  std::vector<double> column(const std::string& run, const std::string& name) const {
    return ::column(dir_.path / run, name);
  }

 private:
  TempDir dir_;
  std::string settings_;
  int frames_;
};
}  // namespace

TEST_CASE("stability: vfc on the helicopter, whose top image's tiles straddle it and the ground", "[stability]") {
  const Case c(2,
               " --set scene.name=helicopter --set scene.scale=0.5 --set sim.detail=counts --set sim.fidelity=analytic"
               " --no-truth");
  const Run vfc = c.run("vfc", " --set host.mode=vfc"), ts = c.run("vfcts", " --set host.mode=vfcts");
  CHECK(vfc.at("mean_error_pct") >= 0);
  CHECK(vfc.at("mean_error_pct") <= 100);
  record("vfc_helicopter", "bin entries warped for nothing (error) and overlap, vfc against vfcts, on the helicopter",
         by_figure({vfc, ts}, {Figure("error_pct", "mean_error_pct"), Figure("overlap", "mean_overlap")}));
}

TEST_CASE("stability: a camera inside the frustum of the tiles it sees, close to their samples", "[stability]") {
  const Case c(4, " --set scene.name=" + scenes + "/box_inside.yaml --set sim.fidelity=analytic");
  const Run s = c.run("run");
  const auto holes = c.column("run", "hole_fraction");
  for (double h : holes) CHECK((h >= 0 && h <= 1));
  CHECK(s.at("min_psnr_dB") > 0);
  record("camera_inside_tile_frustum", "image quality as the camera flies into the tiles' frusta (magnified samples)",
         {{"mean_psnr_dB", s.at("mean_psnr_dB")},
          {"min_psnr_dB", s.at("min_psnr_dB")},
          {"max_hole_fraction", max_of(holes)},
          {"mean_overlap", s.at("mean_overlap")}});
}

TEST_CASE("stability: the rot path, 90 degrees a second, against typ", "[stability]") {
  const Case c(6, town + " --set sim.fidelity=analytic");
  const Run rot = c.run("rot", " --set scene.path=rot"), typ = c.run("typ", " --set scene.path=typ");
  // Turning sweeps the tiles across the screen's regions, so more of them change node each frame
  // than on the walk (measured: 512 against 292 a frame).
  CHECK(rot.at("mean_peer_tiles") > 1.2 * typ.at("mean_peer_tiles"));
  record("rot_path", "node-to-node and host tiles a frame while turning at 90 deg/s, against the typ walk",
         by_figure({rot, typ}, {"mean_peer_tiles", "max_host_tiles"}));
}

TEST_CASE("stability: a cell transition replaces half of the reference images at once", "[stability]") {
  const Case c(7, " --set scene.name=" + scenes +
                      "/town_transition.yaml --set sim.detail=predicted --set sim.fidelity=at"
                      " --no-truth");
  c.run("run");
  const auto host = c.column("run", "host_tiles");
  REQUIRE(host.size() == 7);
  // After the first frame, the frame crossing x = 35 downloads the most from the host.
  double steady = 0;
  for (std::size_t k = 1; k < host.size(); ++k) steady = std::max(steady, std::min(host[k], host[k - 1]));
  const double peak = max_of(std::vector<double>(host.begin() + 1, host.end()));
  CHECK(peak > steady);
  record("cell_transition", "host tiles in the transition frame against the steady frames around it",
         {{"transition_host_tiles", peak},
          {"steady_host_tiles_max", steady},
          {"max_frame_time_ms", max_of(c.column("run", "frame_time_ms"))}});
}

TEST_CASE("stability: greedy allocation every frame moves regions and storms the ring", "[stability]") {
  const Case c(6, town + " --set sim.fidelity=at --set nodes=8");
  const Run greedy = c.run("greedy", " --set host.allocation=greedy");
  const Run stat = c.run("static", " --set host.allocation=static");
  // Greedy reallocation every frame balances the nodes better and moves regions, so more tiles go
  // node to node (measured: imbalance 2.18 against 4.80, 445 against 378 peer tiles a frame).
  CHECK(greedy.at("mean_peer_tiles") > stat.at("mean_peer_tiles"));
  CHECK(greedy.at("mean_imbalance_time") < stat.at("mean_imbalance_time"));
  record("greedy_storm", "node-to-node tiles a frame, greedy every frame against static interleaving (8 nodes)",
         join({by_run({greedy, stat}, {"mean_peer_tiles", "max_peer_tiles"}),
               by_figure({greedy, stat}, {Figure("imbalance_time", "mean_imbalance_time")})}));
}

TEST_CASE("stability: lt on a saturated ring against at", "[stability]") {
  const Case c(3, town + " --set 'ring.bandwidth=0.05 Gb/s' --set host.allocation=greedy");
  c.run("lt", " --set sim.fidelity=lt");
  c.run("at", " --set sim.fidelity=at");
  const auto lt = c.column("lt", "frame_time_ms"), at = c.column("at", "frame_time_ms");
  const auto util = c.column("at", "ring_busiest_util_pct");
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
  const Case c(3, town + " --set sim.fidelity=at --set host.cache_policy=lru");
  const Run tiny = c.run("tiny", " --set 'tile_cache.capacity=0.25 Mbit'"), big = c.run("big");
  CHECK(tiny.at("mean_host_tiles") + tiny.at("mean_peer_tiles") >=
        big.at("mean_host_tiles") + big.at("mean_peer_tiles"));
  record("tile_cache_too_small", "tiles moved a frame with a 16-tile LRU tile cache against the paper's 16 Ktiles",
         join({by_run({tiny, big}, {"mean_host_tiles", "mean_peer_tiles"}),
               by_figure({tiny, big}, {"sustained_fps_modeled"})}));
}

TEST_CASE("stability: noisy range-finder depth in the reading room", "[stability]") {
  const Case c(2, " --set scene.scale=0.5 --set sim.fidelity=analytic");
  const Run noisy = c.run("noisy", " --set scene.name=" + scenes + "/room_noisy.yaml");
  const Run clean = c.run("clean", " --set scene.name=room");
  CHECK(noisy.at("mean_psnr_dB") > 0);
  record("noisy_depth", "image quality, error and overlap with 5 cm depth noise against clean depth (room)",
         by_figure({noisy, clean},
                   {"mean_psnr_dB", Figure("error_pct", "mean_error_pct"), Figure("overlap", "mean_overlap")}));
}
