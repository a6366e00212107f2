// scripts/sweep and scripts/report as a user meets them, on a unit scene: a sweep's points and
// results table, resuming skips finished points (but reruns another build's), a killed sweep loses
// only its running points, a bad sweep file (a non-finite or endless range, an alias, a name outside
// results/, a point twice) is one line with file:line and nothing written, a Slurm array and merged
// folders, the report's tables.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/process.hpp"

using namespace we::test;  // the helpers of common/process.hpp
namespace fs = std::filesystem;

namespace {
const std::string sweep = we::test::script("sweep");
const std::string report = we::test::script("report");

// A sweep of the box at a small size, `frames` frames a point: `more_set` lines appended to its set, then its axes.
fs::path write_box_sweep(const fs::path& dir, const std::string& name, int frames, const std::string& more_set,
                         const std::string& axes) {
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "name: " << name
                   << "\nset:\n  scene.name: box\n  scene.scale: 0.1\n  output.resolution: 160x108\n"
                   << "  sim.frames: " << frames << "\n  sim.trace: false\n"
                   << more_set << "axes:\n"
                   << axes << "run_args: [--no-truth]\n";
  return p;
}

// A sweep of the box: 2 frames, nodes 1 to 3 (a range) x two modes.
fs::path write_sweep(const fs::path& dir, const std::string& name, int frames = 2,
                     const std::string& modes = "[vfc, vfcts]") {
  return write_box_sweep(dir, name, frames, "", "  nodes: {from: 1, to: 3, step: 1}\n  host.mode: " + modes + "\n");
}

int complete_runs(const fs::path& runs) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(runs))
    if (e.path().filename().string().find('.') == std::string::npos && fs::exists(e.path() / "manifest.json")) ++n;
  return n;
}
}  // namespace

TEST_CASE("sweep: runs every point and tabulates figures beside the resolved config", "[sweep]") {
  TempDir d;
  const auto f = write_sweep(d.path, "tiny");
  const auto out = d.path / "out";
  const auto r = run_process(sweep + " " + f.string() + " -j 2 --out " + out.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(complete_runs(out / "runs") == 6);
  const std::string csv = slurp(out / "results.csv");
  CHECK(lines(csv) == 7);  // header and six points
  CHECK_THAT(csv, Catch::Contains("sustained_fps_modeled") && Catch::Contains("cfg.nodes") &&
                      Catch::Contains("cfg.ring.bandwidth") && Catch::Contains("nodes=3 host.mode=vfcts"));
  const auto q = run_process("sqlite3 " + (out / "results.sqlite").string() +
                             " 'SELECT COUNT(*), MAX(\"cfg.nodes\") FROM points; SELECT COUNT(*) FROM frames;'");
  if (q.exit_code == 0) CHECK(q.out == "6|3\n12\n");
  // Resumed: every point is finished, none runs again.
  const std::string manifest = slurp(fs::directory_iterator(out / "runs")->path() / "manifest.json");
  const auto again = run_process(sweep + " " + f.string() + " --out " + out.string());
  CHECK(again.exit_code == 0);
  CHECK_THAT(again.err, Catch::Contains("6 finished already, 0 to run"));
  CHECK(slurp(fs::directory_iterator(out / "runs")->path() / "manifest.json") == manifest);
}

TEST_CASE("sweep: a point finished by another build is rerun, or kept with --keep-stale", "[sweep]") {
  TempDir d;
  const auto f = write_sweep(d.path, "stale", 2, "[vfc]");
  const auto out = d.path / "out";
  REQUIRE(run_process(sweep + " " + f.string() + " --out " + out.string()).exit_code == 0);
  const auto build = run_process(std::string(WE_SIM_EXE) + " build-info");
  REQUIRE(build.exit_code == 0);
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(out / "runs")) runs.push_back(e.path());
  std::sort(runs.begin(), runs.end());
  REQUIRE(runs.size() == 3);
  // One point "made" by another revision, one by another binary of this revision.
  const auto edit = [&](const fs::path& run, const std::string& field, const std::string& value) {
    REQUIRE(run_process("sed -i 's/\"" + field + "\": \"[^\"]*\"/\"" + field + "\": \"" + value + "\"/' " +
                        (run / "manifest.json").string())
                .exit_code == 0);
    REQUIRE_THAT(slurp(run / "manifest.json"), Catch::Contains("\"" + field + "\": \"" + value + "\""));
  };
  const auto make_stale = [&] {
    edit(runs[0], "git_revision", "0123456789ab");
    edit(runs[1], "sim_hash", "0000000000000123");
  };
  make_stale();
  auto r = run_process(sweep + " " + f.string() + " --keep-stale --out " + out.string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains(
                        "3 points, 1 finished already, 2 finished by another build, kept (--keep-stale), 0 to run"));
  std::string csv = slurp(out / "results.csv");
  CHECK_THAT(csv, Catch::Contains("git_revision") && Catch::Contains("sim_hash") && Catch::Contains("0123456789ab") &&
                      Catch::Contains("0000000000000123"));
  // A hash of digits only is still text in results.sqlite, its leading zeros kept.
  const auto q = run_process("sqlite3 " + (out / "results.sqlite").string() +
                             " \"SELECT typeof(sim_hash), sim_hash FROM points WHERE sim_hash LIKE '0000%';\"");
  if (q.exit_code == 0) CHECK(q.out == "text|0000000000000123\n");
  // Without --keep-stale both run again, into folders of this build.
  r = run_process(sweep + " " + f.string() + " --out " + out.string());
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("3 points, 1 finished already, 2 finished by another build, rerun, 2 to run"));
  CHECK(complete_runs(out / "runs") == 3);
  for (const auto& run : runs) {
    const std::string m = slurp(run / "manifest.json");
    const auto from = m.find("\"git_revision\""), to = m.find("\"systemc_version\"");  // the revision and sim_hash
    CHECK_THAT(build.out, Catch::Contains(m.substr(from, to - from)));
  }
  csv = slurp(out / "results.csv");
  CHECK_THAT(csv, !Catch::Contains("0123456789ab") && !Catch::Contains("0000000000000123"));
  r = run_process(sweep + " " + f.string() + " --out " + out.string());
  CHECK_THAT(r.err, Catch::Contains("3 points, 3 finished already, 0 to run"));
  // A Slurm array task likewise reruns only another build's point, unless emitted with --keep-stale.
  const auto slurm_tasks = [&](const std::string& more) {
    REQUIRE(run_process(sweep + " " + f.string() + " --emit slurm --out " + out.string() + more).exit_code == 0);
    for (int k = 0; k < 3; ++k)
      CHECK(
          run_process("SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " bash " + (out / "sweep.slurm").string() + " point")
              .exit_code == 0);
  };
  const std::string fresh = slurp(runs[1] / "manifest.json");
  edit(runs[0], "git_revision", "0123456789ab");
  slurm_tasks(" --keep-stale");
  CHECK_THAT(slurp(runs[0] / "manifest.json"), Catch::Contains("0123456789ab"));
  slurm_tasks("");
  CHECK_THAT(slurp(runs[0] / "manifest.json"), !Catch::Contains("0123456789ab"));
  CHECK(slurp(runs[1] / "manifest.json") == fresh);
  // A stale point whose rerun fails is a failed point: the other build's figures are not kept as its.
  edit(runs[2], "git_revision", "0123456789ab");
  const fs::path broken = d.path / "broken-sim";
  std::ofstream(broken) << "#!/bin/sh\n[ \"$1\" = run ] && { echo 'simulated failure' >&2; exit 1; }\nexec "
                        << WE_SIM_EXE << " \"$@\"\n";
  fs::permissions(broken, fs::perms::owner_all);
  r = run_process(we::test::script("sweep", broken.string()) + " " + f.string() + " --out " + out.string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err,
             Catch::Contains("1 finished by another build, rerun, 1 to run") && Catch::Contains("simulated failure"));
  CHECK_FALSE(fs::exists(runs[2]));
  csv = slurp(out / "results.csv");
  CHECK_THAT(csv, Catch::Contains(",failed,") && !Catch::Contains("0123456789ab"));
}

TEST_CASE("sweep: a killed sweep keeps its finished points and resumes with the rest", "[sweep]") {
  TempDir d;
  const auto f = write_sweep(d.path, "slow", 8);
  const auto out = d.path / "out";
  // Kill the sweep (SIGTERM) as soon as its first point is in place.
  const auto r = run_process(sweep + " " + f.string() + " -j 1 --out " + out.string() + " & pid=$!; " + "until ls " +
                             (out / "runs").string() +
                             " 2>/dev/null | grep -qv partial; do sleep 0.05; done; "
                             "kill -TERM $pid; wait $pid; echo rc=$?");
  CHECK_THAT(r.out, Catch::Contains("rc=130"));
  const int kept = complete_runs(out / "runs");
  REQUIRE(kept >= 1);
  REQUIRE(kept < 6);
  const auto again = run_process(sweep + " " + f.string() + " -j 2 --out " + out.string());
  INFO(again.err);
  CHECK(again.exit_code == 0);
  CHECK_THAT(again.err,
             Catch::Contains(std::to_string(kept) + " finished already, " + std::to_string(6 - kept) + " to run"));
  CHECK(complete_runs(out / "runs") == 6);
  for (const auto& e : fs::directory_iterator(out / "runs"))
    CHECK(e.path().filename().string().find("partial") == std::string::npos);
}

TEST_CASE("sweep: a failing point is reported as failed and the others run", "[sweep]") {
  TempDir d;
  // A valid config whose run fails: the box has no such path (found when the point runs).
  const auto f =
      write_box_sweep(d.path, "mixed", 2, "", "  nodes: {from: 1, to: 3, step: 1}\n  scene.path: [typ, nowhere]\n");
  const auto out = d.path / "out";
  const auto r = run_process(sweep + " " + f.string() + " --out " + out.string());
  CHECK(r.exit_code == 1);
  CHECK(complete_runs(out / "runs") == 3);
  const std::string csv = slurp(out / "results.csv");
  CHECK(lines(csv) == 7);
  CHECK_THAT(csv, Catch::Contains(",failed,") && Catch::Contains("nowhere"));
  CHECK_THAT(r.err, Catch::Contains("failed: nodes=1 scene.path=nowhere"));
}

TEST_CASE("sweep: every point's config is checked before any runs", "[sweep][errors]") {
  TempDir d;
  const auto out = d.path / "out";
  // The fourth point's bandwidth has no unit: one line naming the point and the key, nothing run or written.
  const auto f = d.path / "bad.yaml";
  std::ofstream(f)
      << "set:\n  scene.name: box\n  sim.frames: 1\naxes:\n  nodes: [1, 2]\n  ring.bandwidth: [8 Gb/s, 16]\n";
  for (const std::string mode : {"", " --emit slurm"}) {
    const auto r = run_process(sweep + " " + f.string() + mode + " --out " + out.string());
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains("point 'nodes=1 ring.bandwidth=16'") &&
                          Catch::Contains("ring.bandwidth: 16 has no unit") && Catch::Contains("nothing run"));
    CHECK_FALSE(fs::exists(out));
  }
  // A key that fails the config's cross-field checks is found there too.
  std::ofstream(f) << "set:\n  scene.name: box\naxes:\n  region.width: [128, 100]\n";
  const auto r = run_process(sweep + " " + f.string() + " --out " + out.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("point 'region.width=100'") && Catch::Contains("region.width"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("sweep: results carry SI cfg columns beside the text, and empty cells for figures not measured",
          "[sweep][results]") {
  TempDir d;
  const auto f =
      write_box_sweep(d.path, "units", 2, "  sim.detail: predicted\n", "  ring.bandwidth: [8 Gb/s, 2 GB/s]\n");
  const auto out = d.path / "out";
  const auto r = run_process(sweep + " " + f.string() + " --out " + out.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string csv = slurp(out / "results.csv");
  CHECK_THAT(csv, Catch::Contains("cfg.ring.bandwidth,cfg.ring.bandwidth[B/s]") &&
                      Catch::Contains("cfg.agp.latency[s]") && Catch::Contains(",8 Gb/s,1000000000.0") &&
                      Catch::Contains(",16 Gb/s,2000000000.0") && !Catch::Contains(",-1"));
  const auto q = run_process(
      "sqlite3 " + (out / "results.sqlite").string() +
      " 'SELECT typeof(\"cfg.ring.bandwidth[B/s]\"), typeof(mean_error_pct), typeof(mean_psnr_dB) FROM points"
      " LIMIT 1; SELECT COUNT(*), COUNT(error_pct), AVG(frame_time_ms) > 0 FROM frames;'");
  if (q.exit_code == 0) CHECK(q.out == "real|null|null\n4|0|1\n");
  // Every figure's unit beside the tables, for plots' labels.
  CHECK_THAT(slurp(out / "figures.json"), Catch::Contains("\"sustained_fps_modeled\"") && Catch::Contains("frames/s") &&
                                              Catch::Contains("\"wall_per_frame_s\""));
  // The Python reader gives None, never -1.
  const auto py =
      run_process("cd " + std::string(WE_SOURCE_DIR) +
                  "/scripts && /usr/bin/python3 -c 'import sys; "
                  "from weexp import results; t = results.load(sys.argv[1]); "
                  "print(t.points[0][\"mean_error_pct\"], t.frames_of(t.points[0][\"point\"])[0][\"psnr_dB\"])' " +
                  out.string());
  INFO(py.err);
  CHECK(py.out == "None None\n");
}

TEST_CASE("sweep: a bad sweep file is one line naming file, line and key, exit 2", "[sweep][errors]") {
  TempDir d;
  const auto f = d.path / "bad.yaml";
  for (const auto& [text, want] : std::vector<std::pair<std::string, std::string>>{
           {"set:\n  sim.frames: 2\naxes:\n  nodez: [1, 2]\n", "bad.yaml:4: nodez: expected a config key"},
           {"axes:\n  nodes: {from: 1, to: 3}\n", "bad.yaml:2: nodes: expected a list of values or a range"},
           {"axes:\n  nodes: []\n", "bad.yaml:2: nodes: expected a non-empty list"},
           {"axis:\n  nodes: [1]\n", "bad.yaml:1: axis: expected one of"},
           {"zip:\n  - {nodes: [1, 2], host.mode: [vfc]}\n", "bad.yaml:2: zip: expected lists of equal length"},
           {"axes: [1, 2\n", "bad.yaml:2: sweep file: expected YAML"},
           {"axes:\n  nodes: [1]\n---\naxes:\n  nodes: [2]\n",
            "bad.yaml:3: sweep file: expected YAML (but found another document)"},
           // Non-finite ranges, which used to end in a traceback.
           {"axes:\n  nodes: {from: .nan, to: 3, step: 1}\n",
            "bad.yaml:2: nodes.from: nan is not finite; expected a finite number"},
           {"axes:\n  nodes: {from: 1, to: .inf, step: 1}\n", "bad.yaml:2: nodes.to: inf is not finite"},
           {"axes:\n  nodes: {from: 1, to: 3, step: .nan}\n", "bad.yaml:2: nodes.step: nan is not finite"},
           {"set:\n  scene.name: caf\xe9\naxes:\n  nodes: [1]\n",
            "bad.yaml:2: sweep file: byte 0xe9 is not UTF-8; expected UTF-8 text"},
           // An alias bomb: 9^3 copies here, a billion with a few more lines.
           {"set:\n  a: &a [x, x, x, x, x, x, x, x, x]\n  b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
            "  c: [*b, *b, *b, *b, *b, *b, *b, *b, *b]\naxes:\n  nodes: [1]\n",
            "bad.yaml:3: set.b: YAML alias *a; expected values written out"},
           // Sweeps that would never end: refused before a list of points is made.
           {"axes:\n  nodes: {from: 1, to: 10000000, step: 1}\n",
            "bad.yaml:2: nodes: 1e+07 points; expected at most 10000 points"},
           {"axes:\n  output.fov: {from: 1 deg, to: 2 deg, step: 1e-300 deg}\n",
            "bad.yaml:2: output.fov: 1e+300 points; expected at most 10000"},
           // A quantity's range is in one unit.
           {"axes:\n  ring.bandwidth: {from: 8 Gb/s, to: 64 MB/s, step: 8 Gb/s}\n",
            "bad.yaml:2: ring.bandwidth: units 'Gb/s', 'MB/s', 'Gb/s'; expected from, to and step in one unit"},
           {"axes:\n  ring.bandwidth: {from: 8 Gb/s, to: 64 Gb/s, step: fast}\n",
            "bad.yaml:2: ring.bandwidth.step: expected a number, or a number with a unit (8 Gb/s)"},
           {"axes:\n  nodes: {from: 1, to: 200, step: 1}\n  tile.size: {from: 1, to: 100, step: 1}\n",
            "bad.yaml:1: axes: 20000 points in all; expected at most 10000 points"},
           // Names that would put the results outside results/.
           {"name: ../x\naxes:\n  nodes: [1]\n", "bad.yaml:1: name: '../x' is not one folder; expected a folder name"},
           {"name: /tmp/x\naxes:\n  nodes: [1]\n", "bad.yaml:1: name: '/tmp/x' is not one folder"},
           {"name: a/b\naxes:\n  nodes: [1]\n", "bad.yaml:1: name: 'a/b' is not one folder"},
           // The same point twice, and a key twice.
           {"axes:\n  nodes: [1, 2, 1]\n",
            "bad.yaml:2: nodes: values 1 and 3 are the same point (nodes=1); expected distinct values"},
           {"zip:\n  - {nodes: [1, 1], host.mode: [vfc, vfc]}\n",
            "bad.yaml:2: nodes: values 1 and 2 are the same point (nodes=1 host.mode=vfc)"},
           {"axes:\n  nodes: [1]\n  nodes: [2]\n",
            "bad.yaml:3: nodes: given a second time (first at line 2); expected each key once"},
           {"set:\n  ring.bandwidth: 8 Gb/s\n  ring:\n    bandwidth: 16 Gb/s\naxes:\n  nodes: [1]\n",
            "bad.yaml:4: ring.bandwidth: given a second time (first at line 2)"}}) {
    std::ofstream(f, std::ios::binary) << text;
    const auto r = run_process(sweep + " " + f.string() + " --out " + (d.path / "out").string());
    INFO(text);
    CHECK(r.exit_code == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains(want));
    CHECK_THAT(r.err, !Catch::Contains("Traceback"));
    CHECK_FALSE(fs::exists(d.path / "out"));
  }
}

TEST_CASE("sweep: a Slurm job array of the points, and merging two machines' folders", "[sweep]") {
  TempDir d;
  const auto f = write_sweep(d.path, "split");
  const auto a = d.path / "a", b = d.path / "b", all = d.path / "all";
  auto r = run_process(sweep + " " + f.string() + " --emit slurm --out " + a.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string job = slurp(a / "sweep.slurm");
  CHECK_THAT(job, Catch::Contains("--array=0-5 ") && Catch::Contains("SLURM_ARRAY_TASK_ID") &&
                      Catch::Contains("#SBATCH --cpus-per-task=1\n") && Catch::Contains("out=" + a.string() + "\n"));
  CHECK(complete_runs(a / "runs") == 0);
  // Two "machines" run the array's tasks 0-2 and 3-5; a merge puts them together.
  for (int k = 0; k < 6; ++k) {
    const auto dir = k < 3 ? a : b;
    fs::create_directories(dir / "runs");
    fs::create_directories(dir / "logs");
    if (!fs::exists(dir / "points.json")) fs::copy_file(a / "points.json", dir / "points.json");
    r = run_process("sed 's|^out=.*|out=" + dir.string() + "|' " + (a / "sweep.slurm").string() + " > " +
                    (dir / "task.sh").string() + " && SLURM_ARRAY_TASK_ID=" + std::to_string(k) +
                    " WARPENGINE_SIM=" + WE_SIM_EXE + " bash " + (dir / "task.sh").string() + " point");
    CHECK(r.exit_code == 0);
  }
  CHECK(complete_runs(a / "runs") == 3);
  CHECK(complete_runs(b / "runs") == 3);
  r = run_process(sweep + " " + f.string() + " --merge " + a.string() + " " + b.string() + " --out " + all.string());
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("merged 6 run folders; 6/6 points finished"));
  CHECK(lines(slurp(all / "results.csv")) == 7);
}

TEST_CASE("report: the paper's tables beside a paper sweep's results, and only that sweep's", "[sweep][report]") {
  TempDir d;
  const auto f = write_sweep(d.path, "regions");
  const auto out = d.path / "out";
  REQUIRE(run_process(sweep + " " + f.string() + " --out " + out.string()).exit_code == 0);
  const auto r =
      run_process(report + " " + out.string() + " --out " + (d.path / "report").string() + " --no-frames --stability");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string md = slurp(d.path / "report" / "REPORT.md");
  // The sweep's own section, then the paper's section of its name; none for the sweeps not run.
  CHECK_THAT(md, Catch::Contains("## Sweep `regions`: 6 points over `nodes`, `host.mode`") &&
                     Catch::Contains("## Region size") && Catch::Contains("overlap_vs_region.png"));
  CHECK_THAT(md, !Catch::Contains("Not run") && !Catch::Contains("17056") && !Catch::Contains("Efficiency") &&
                     !Catch::Contains("stability suite"));
  CHECK(fs::file_size(d.path / "report" / "overlap_vs_region.png") > 1000);
  CHECK(run_process(report + " " + (d.path / "nothing").string()).exit_code == 2);
}

TEST_CASE("report: any sweep's metrics against its axes, and speed against accuracy where it swept fidelity",
          "[sweep][report]") {
  TempDir d;
  // A user's own 4-point sweep: nodes x ring bandwidth; and fidelity x detail.
  const auto what_if =
      write_box_sweep(d.path, "what_if", 2, "", "  nodes: [2, 4]\n  ring.bandwidth: [1 Gb/s, 8 Gb/s]\n");
  const auto dial =
      write_box_sweep(d.path, "dial", 2, "", "  sim.fidelity: [lt, at]\n  sim.detail: [predicted, counts]\n");
  for (const auto& f : {what_if, dial})
    REQUIRE(run_process(sweep + " " + f.string() + " --out " + (d.path / f.stem()).string()).exit_code == 0);
  const auto rep = d.path / "report";
  const auto r = run_process(report + " " + (d.path / "what_if").string() + " " + (d.path / "dial").string() +
                             " --out " + rep.string() +
                             " --metric sustained_fps_modeled --metric frames.ring_busiest_util_pct"
                             " --metric mean_psnr_dB --no-frames --stability");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string md = slurp(rep / "REPORT.md");
  INFO(md);
  // A table of every point with the metrics asked for, labelled with their units.
  CHECK_THAT(md, Catch::Contains("## Sweep `what_if`: 4 points over `nodes`, `ring.bandwidth`") &&
                     Catch::Contains("| nodes | ring.bandwidth | sustained_fps_modeled (frames/s) | "
                                     "frames.ring_busiest_util_pct (%) | status |") &&
                     Catch::Contains("| 4 | 8 Gb/s | ") &&
                     Catch::Contains("Not measured in this sweep: `mean_psnr_dB`"));
  // A plot a swept axis, and the speed-against-accuracy chart for the sweep of fidelity and detail only.
  for (const char* png : {"what_if_vs_nodes.png", "what_if_vs_ring.bandwidth.png", "dial_vs_sim.fidelity.png",
                          "dial_speed_vs_accuracy.png"}) {
    INFO(png);
    CHECK(fs::file_size(rep / png) > 10000);
  }
  CHECK_FALSE(fs::exists(rep / "what_if_speed_vs_accuracy.png"));
  CHECK_THAT(md, Catch::Contains("### Sweep `dial`: the simulator's speed against its accuracy") &&
                     Catch::Contains("| at | counts | ") && !Catch::Contains("Not run") && !Catch::Contains("paper |"));
  // Readable axes: a metric over 0.007 dB has plain tick labels, no offset ("+2.54e1"), and a flat span.
  const auto py = run_process(
      "cd " + std::string(WE_SOURCE_DIR) +
      "/scripts && /usr/bin/python3 -c 'from weexp import anysweep; "
      "import matplotlib.pyplot as plt; fig, ax = plt.subplots(); ax.plot([1, 2], [25.400, 25.407]); "
      "anysweep.readable_y(ax, [25.400, 25.407]); fig.canvas.draw(); lo, hi = ax.get_ylim(); "
      "print(repr(ax.yaxis.get_offset_text().get_text()), hi - lo > 0.5, ax.get_yticklabels()[1].get_text())'");
  INFO(py.err);
  CHECK_THAT(py.out, Catch::StartsWith("'' True 25"));
}

TEST_CASE("sweep: zip groups move together, combine: zip zips every axis, --set overrides every point", "[sweep]") {
  TempDir d;
  const auto f = d.path / "z.yaml";
  const auto points = [&](const std::string& text, const std::string& more = "") {
    std::ofstream(f) << text;
    const auto r = run_process(sweep + " " + f.string() + " --emit slurm --out " + (d.path / "out").string() + more);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    return slurp(d.path / "out" / "points.json");
  };
  // A product of one axis (2 values) and one zip group (3 pairs): 6 points.
  std::string p = points(
      "axes:\n  host.mode: [vfc, vfcts]\nzip:\n  - {region.width: [128, 128, 64], region.height: [128, 64, 64]}\n");
  CHECK_THAT(p, Catch::Contains("host.mode=vfcts region.width=64 region.height=64"));
  CHECK(std::count(p.begin(), p.end(), '{') == 7);  // the file and six points
  // combine: zip: 3 points, the i-th value of every axis together.
  p = points("combine: zip\naxes:\n  nodes: [1, 2, 3]\n  scene.path: [typ, rot, typ]\n", " --set sim.frames=2");
  CHECK(std::count(p.begin(), p.end(), '{') == 4);
  CHECK_THAT(p, Catch::Contains("\"label\": \"nodes=2 scene.path=rot\"") && Catch::Contains("sim.frames=2"));
  // A range of a quantity keeps its unit on every value: a bare number would be refused by the run.
  p = points(
      "axes:\n  ring.bandwidth: {from: 8 Gb/s, to: 24 Gb/s, step: 8 Gb/s}\n  agp.latency: {from: 0.5 us, to: 1 us, "
      "step: 0.5 us}\n");
  CHECK_THAT(p, Catch::Contains("\"ring.bandwidth=8 Gb/s agp.latency=0.5 us\"") &&
                    Catch::Contains("\"ring.bandwidth=24 Gb/s agp.latency=1.0 us\""));
}

TEST_CASE("sweep: the README's first what-if is a valid sweep of 4 points", "[sweep][docs]") {
  TempDir d;
  const auto r = run_process(sweep + " " + WE_SOURCE_DIR + "/configs/examples/what_if.yaml --emit slurm --out " +
                             (d.path / "out").string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("sweep: 4 points"));
  CHECK_THAT(slurp(d.path / "out" / "points.json"), Catch::Contains("nodes=8 ring.bandwidth=1 Gb/s"));
}
