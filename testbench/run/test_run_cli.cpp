// `warpengine-sim run` as a user meets it: the run folder, its files, determinism, bad input.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/process.hpp"

using namespace we::test;

namespace {
// Runs the small box with `more` arguments into DIR/run, which must succeed; what it printed.
ProcessResult run_small(const TempDir& dir, const std::string& more = "") {
  const auto r = run_process(sim + " run" + small_box + more + " -o " + (dir.path / "run").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return r;
}
}  // namespace

TEST_CASE("run cli: writes frames, stats, summary, trace, config and manifest", "[run][cli]") {
  TempDir dir;
  const auto out = dir.path / "run";
  const auto r = run_small(dir);
  CHECK_THAT(r.out, Catch::Contains("sustained fps") && Catch::Contains("overlap factor"));
  for (const char* f : {"frames/0000.png", "frames/0002.png", "frames/0002.exr", "stats.csv", "summary.json",
                        "trace.vcd", "config.yaml", "manifest.json"}) {
    INFO(f);
    CHECK(std::filesystem::exists(out / f));
  }
  CHECK(lines(slurp(out / "stats.csv")) == 4);  // header and three frames
  CHECK_THAT(slurp(out / "summary.json"), Catch::Contains("\"sustained_fps_paper\""));
  CHECK_THAT(slurp(out / "config.yaml"), Catch::Contains("name: box"));
}

// A figure the run did not measure is an empty cell and null, never -1 (which an average would count).
TEST_CASE("run cli: figures not measured are empty in stats.csv and null in summary.json", "[run][cli][outputs]") {
  TempDir dir;
  const auto out = dir.path / "run";
  const auto r = run_small(dir, " --set sim.detail=predicted --set sim.trace=false");
  const std::string stats = slurp(out / "stats.csv");
  std::istringstream in(stats);
  std::string header, row;
  std::getline(in, header);
  std::vector<std::string> names;
  std::istringstream h(header);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  int rows = 0;
  while (std::getline(in, row)) {
    ++rows;
    std::vector<std::string> cells;
    std::istringstream l(row + ",");  // a trailing empty cell is a cell
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() == names.size());
    for (std::size_t k = 0; k < names.size(); ++k) {
      INFO(names[k]);
      const bool measured = names[k] != "error_pct" && names[k] != "psnr_dB" && names[k] != "ssim" &&
                            names[k] != "hole_fraction" && names[k] != "psnr_covered_dB" &&
                            names[k] != "ssim_covered" && names[k] != "covered_fraction";
      CHECK(cells[k].empty() == !measured);
      CHECK(cells[k] != "-1");
    }
  }
  CHECK(rows == 3);
  const std::string summary = slurp(out / "summary.json");
  CHECK_THAT(summary, Catch::Contains("\"mean_error_pct\": null") && Catch::Contains("\"mean_psnr_dB\": null") &&
                          Catch::Contains("\"mean_ssim\": null") && !Catch::Contains("-1"));
  CHECK_THAT(r.out, Catch::Contains("n/a %"));
}

TEST_CASE("run cli: the same config gives the same stats and frames, byte for byte", "[run][cli][determinism]") {
  TempDir dir;
  const auto a = dir.path / "a", b = dir.path / "b";
  REQUIRE(run_process(sim + " run" + small_box + " --set sim.fidelity=at -o " + a.string()).exit_code == 0);
  REQUIRE(run_process(sim + " run --config " + (a / "config.yaml").string() + " -o " + b.string()).exit_code == 0);
  CHECK(slurp(a / "stats.csv") == slurp(b / "stats.csv"));
  CHECK(slurp(a / "frames/0001.png") == slurp(b / "frames/0001.png"));
  CHECK(slurp(a / "trace.vcd").size() > 0);
}

TEST_CASE("run cli: every fidelity and detail runs and analytic writes no trace", "[run][cli]") {
  TempDir dir;
  for (const char* fd : {"analytic predicted", "lt counts", "at image"}) {
    const std::string f(fd);
    const auto out = dir.path / f.substr(0, f.find(' '));
    const auto r = run_process(sim + " run" + small_box + " --set sim.fidelity=" + f.substr(0, f.find(' ')) +
                               " --set sim.detail=" + f.substr(f.find(' ') + 1) + " -o " + out.string());
    INFO(fd << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(std::filesystem::exists(out / "stats.csv"));
  }
  CHECK_FALSE(std::filesystem::exists(dir.path / "analytic" / "trace.vcd"));
  CHECK_FALSE(std::filesystem::exists(dir.path / "analytic" / "frames"));
}

namespace {
// A VCD's signals ("SystemC.warpengine.node_0.state 32", sorted) and its times, what a viewer shows of it.
std::pair<std::vector<std::string>, std::vector<std::string>> vcd_contents(const std::string& vcd) {
  std::vector<std::string> scopes, signals, times;
  std::istringstream in(vcd);
  for (std::string word; in >> word;) {
    if (word == "$scope") {
      std::string kind, name;
      in >> kind >> name;
      scopes.push_back(name);
    } else if (word == "$upscope") {
      if (!scopes.empty()) scopes.pop_back();
    } else if (word == "$var") {
      std::string type, width, id, name, path;
      in >> type >> width >> id >> name;
      for (const auto& sc : scopes) path += sc + ".";
      signals.push_back(path + name + " " + width);
    } else if (word.size() > 1 && word[0] == '#' && word.find_first_not_of("0123456789", 1) == std::string::npos) {
      times.push_back(word);  // not a signal named # (a value change "b10 #")
    }
  }
  std::sort(signals.begin(), signals.end());
  return {signals, times};
}
}  // namespace

// Hidden from the default run: CTest runs it as run_cli_fst, skipped when it prints "skipped:".
TEST_CASE("run cli: sim.trace_format fst writes trace.fst, the VCD's signals, and trace.gtkw opens it",
          "[.fst][run][cli][trace]") {
  TempDir dir;
  const auto vcd = dir.path / "vcd", fst = dir.path / "fst";
  // Without vcd2fst: one line naming it and the package, before any work, and no run folder.
  auto r =
      run_process("PATH=/nonexistent " + sim + " run" + small_box + " --set sim.trace_format=fst -o " + fst.string());
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("sim.trace_format: fst needs vcd2fst") && Catch::Contains("gtkwave"));
  CHECK_FALSE(std::filesystem::exists(fst));
  if (run_process("command -v vcd2fst && command -v fst2vcd").exit_code != 0) {
    std::printf("skipped: vcd2fst or fst2vcd is not on PATH (Debian's gtkwave package)\n");
    return;
  }
  const std::string at = " --set sim.fidelity=at";
  REQUIRE(run_process(sim + " run" + small_box + at + " -o " + vcd.string()).exit_code == 0);
  r = run_process(sim + " run" + small_box + at + " --set sim.trace_format=fst -o " + fst.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(fst / "trace.vcd"));
  std::vector<std::string> left;  // nothing of the conversion stays behind
  for (const auto& e : std::filesystem::directory_iterator(fst))
    if (e.path().filename().string().rfind("trace", 0) == 0) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  CHECK(left == std::vector<std::string>{"trace.fst", "trace.gtkw", "trace_states.txt"});
  CHECK(slurp(fst / "trace.fst").size() < slurp(vcd / "trace.vcd").size());
  // fst2vcd gives back the VCD's signals at the VCD's times.
  r = run_process("fst2vcd " + (fst / "trace.fst").string());
  REQUIRE(r.exit_code == 0);
  const auto back = vcd_contents(r.out), original = vcd_contents(slurp(vcd / "trace.vcd"));
  CHECK(back.first.size() > 10);
  CHECK(back.first == original.first);
  CHECK(back.second == original.second);
  // The save file is the VCD run's but for the file it opens.
  std::string gtkw = slurp(vcd / "trace.gtkw");
  gtkw.replace(gtkw.find("[dumpfile] \"trace.vcd\""), 22, "[dumpfile] \"trace.fst\"");
  CHECK(slurp(fst / "trace.gtkw") == gtkw);
  CHECK(slurp(fst / "stats.csv") == slurp(vcd / "stats.csv"));
}

TEST_CASE("run cli: an unknown scene or path is one line, exit 2, and no run folder", "[run][cli][errors]") {
  TempDir dir;
  const auto out = dir.path / "run";
  auto r = run_process(sim + " run --set scene.name=nowhere -o " + out.string());
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_FALSE(std::filesystem::exists(out));
  r = run_process(sim + " run" + small_box + " --set scene.path=zigzag -o " + out.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("zigzag"));
  CHECK(std::filesystem::is_empty(dir.path));
}

TEST_CASE("host cli: the efficiency and communication tables for each mode", "[host][cli]") {
  TempDir dir;
  const auto out = dir.path / "host";
  auto r = run_process(sim + " host" + small_box + " --modes vfc,vfcts -o " + out.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Efficiency") && Catch::Contains("Communication") && Catch::Contains("vfcts"));
  CHECK(lines(slurp(out / "host.csv")) == 1 + 2 * 3);  // header, two modes of three frames
  r = run_process(sim + " host" + small_box + " --modes vfc,occlusion");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("host.mode: 'occlusion' is not one of the choices"));
}

TEST_CASE("render cli: one golden frame with its quality figures, forward beating splat", "[render][cli]") {
  TempDir dir;
  const std::string opts = " --scene step --set scene.scale=0.2 --set output.resolution=160x108 --frame 10";
  auto r = run_process(sim + " render" + opts + " -o " + (dir.path / "fwd").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"render.exr", "render.png", "truth.png", "render.txt", "manifest.json"}) {
    INFO(f);
    CHECK(std::filesystem::exists(dir.path / "fwd" / f));
  }
  CHECK_THAT(r.out, Catch::Contains("PSNR") && Catch::Contains("n = "));
  auto psnr = [](const std::string& out) { return std::stod(out.substr(out.find("PSNR ") + 5)); };
  const auto s =
      run_process(sim + " render" + opts + " --set reconstruction.method=splat -o " + (dir.path / "splat").string());
  REQUIRE(s.exit_code == 0);
  CHECK(psnr(r.out) > psnr(s.out));
  r = run_process(sim + " render --scene step --set scene.scale=0.2 --frame 100000");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("--frame 100000"));
}

// A scene of one EXR image and no geometry (as a user's own depth image is): there is no ground
// truth, so render and run say so up front and, with --no-truth, write their frames.
TEST_CASE("render and run cli: an image-only scene renders with --no-truth", "[render][run][cli][no-truth]") {
  TempDir dir;
  REQUIRE(run_process(sim + " scene truth sphere --eye 0,-3,0 --target 0,0,0 -o " + (dir.path / "ref").string())
              .exit_code == 0);
  std::ofstream(dir.path / "s.yaml") << "name: images_only\noutput: {resolution: 96x64}\n"
                                        "images:\n  - {name: a, file: ref/truth.exr}\n"
                                        "paths:\n  - name: typ\n    keyframes:\n"
                                        "      - {t: 0 s, eye: [0, -3, 0], target: [0, 0, 0]}\n"
                                        "      - {t: 0.1 s, eye: [0.1, -3, 0], target: [0.1, 0, 0]}\n";
  const std::string scene = " --set scene.name=" + (dir.path / "s.yaml").string();
  for (const std::string command : {" render", " run --set sim.frames=2"}) {
    INFO(command);
    const auto refused = run_process(sim + command + scene + " -o " + (dir.path / "refused").string());
    CHECK(refused.exit_code == 2);
    CHECK(lines(refused.err) == 1);
    CHECK_THAT(refused.err,
               Catch::Contains("no geometry, so no ground truth") && Catch::Contains("expected --no-truth"));
    CHECK_FALSE(std::filesystem::exists(dir.path / "refused"));
  }
  const auto out = dir.path / "render";
  auto r = run_process(sim + " render --no-truth --eye 0.1,-3,0 --target 0.1,0,0" + scene + " -o " + out.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(std::filesystem::exists(out / "render.exr"));
  CHECK(std::filesystem::exists(out / "render.png"));
  CHECK_FALSE(std::filesystem::exists(out / "truth.png"));
  CHECK_THAT(r.out, Catch::Contains("holes ") && Catch::Contains("n = ") && !Catch::Contains("PSNR"));
  r = run_process(sim + " run --no-truth --set sim.frames=2 --set sim.trace=false" + scene + " -o " +
                  (dir.path / "run").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(std::filesystem::exists(dir.path / "run/frames/0001.png"));
  const std::string stats = slurp(dir.path / "run/stats.csv");
  CHECK(lines(stats) == 3);
}

namespace {
// The stats.csv cells of the columns not named in `drop`, row by row.
std::vector<std::vector<std::string>> csv_without(const std::string& csv, const std::vector<std::string>& drop) {
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells, kept;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    if (keep.empty())
      for (const auto& c : cells) keep.push_back(std::find(drop.begin(), drop.end(), c) == drop.end());
    for (std::size_t k = 0; k < cells.size() && k < keep.size(); ++k)
      if (keep[k]) kept.push_back(cells[k]);
    rows.push_back(kept);
  }
  return rows;
}
}  // namespace

// The image detail counts a frame from its render (every region rendered whole before allocation)
// where the counts detail warps each primitive to count it: every timing and host figure is the
// same; only the image's own columns are the image detail's alone. Split allocation on small
// regions, so cut regions' quadrants render too; at `at` the sample processors' loads as well.
TEST_CASE("run cli: the image detail's timing and host columns are the counts detail's", "[run][cli][detail]") {
  TempDir dir;
  const std::string town =
      " --set scene.name=town --set scene.scale=0.1 --set output.resolution=200x136 --set nodes=8"
      " --set region.width=64 --set region.height=64 --set host.allocation=split --set sim.frames=3"
      " --set sim.trace=false --no-truth";
  for (const char* fidelity : {"lt", "at"}) {
    const auto counts = dir.path / (std::string(fidelity) + "-counts"),
               image = dir.path / (std::string(fidelity) + "-image");
    const std::string run = sim + " run" + town + " --set sim.fidelity=" + fidelity;
    REQUIRE(run_process(run + " --set sim.detail=counts -o " + counts.string()).exit_code == 0);
    REQUIRE(run_process(run + " --set sim.detail=image -o " + image.string()).exit_code == 0);
    INFO(fidelity);
    const auto a = csv_without(slurp(counts / "stats.csv"), {"psnr_dB", "ssim", "hole_fraction", "psnr_covered_dB",
                                                             "ssim_covered", "covered_fraction"});
    const auto b = csv_without(slurp(image / "stats.csv"), {"psnr_dB", "ssim", "hole_fraction", "psnr_covered_dB",
                                                            "ssim_covered", "covered_fraction"});
    REQUIRE(a.size() == 4);
    CHECK(a.front().size() == 28);  // 31 columns less the three of the image
    CHECK(a == b);
    CHECK(std::filesystem::exists(image / "frames/0002.png"));
    CHECK_FALSE(std::filesystem::exists(counts / "frames"));
  }
}

// At `at` the counts detail's sample-processor loads are counted by the host's counting warps on
// sim.threads threads: one thread and two give the same run, its bank stalls included.
TEST_CASE("run cli: at + counts gives the same run on one thread and on two", "[run][cli][detail][determinism]") {
  TempDir dir;
  const std::string town =
      " --set scene.name=town --set scene.scale=0.1 --set output.resolution=200x136 --set nodes=8"
      " --set region.width=64 --set region.height=64 --set host.allocation=split --set sim.frames=3"
      " --set sim.trace=false --no-truth --set sim.fidelity=at --set sim.detail=counts";
  const auto one = dir.path / "one", two = dir.path / "two";
  REQUIRE(run_process(sim + " run" + town + " --set sim.threads=1 -o " + one.string()).exit_code == 0);
  REQUIRE(run_process(sim + " run" + town + " --set sim.threads=2 -o " + two.string()).exit_code == 0);
  for (const char* file : {"stats.csv", "summary.json", "nodes.csv", "links.csv"}) {
    INFO(file);
    CHECK(slurp(one / file) == slurp(two / file));
  }
  const auto rows = csv_without(slurp(one / "stats.csv"), {});
  REQUIRE(rows.size() == 4);
  const auto stall = std::find(rows[0].begin(), rows[0].end(), "bank_stall_ms") - rows[0].begin();
  REQUIRE(static_cast<std::size_t>(stall) < rows[0].size());
  double stalled = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) stalled += std::stod(rows[r][static_cast<std::size_t>(stall)]);
  CHECK(stalled > 0);  // the loads reach the sample processors' queues
}
