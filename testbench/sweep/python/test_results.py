"""weexp.results.load: a sweep's tables back for analysis, and weexp as an installed package.

Runs without a build (`PYTHONPATH=scripts python3 -m unittest discover -s testbench/sweep/python`);
with WARPENGINE_SIM set (CTest sets it) also on a real two-point sweep.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))

from weexp import results  # noqa: E402


def fixture(folder, name="tiny"):
    """A result folder as scripts/sweep writes it: two finished points, one failed."""
    os.makedirs(folder)
    rows = [
        {"point": "0a1", "label": "nodes=4", "status": "ok", "error": "", "sustained_fps_modeled": 25.7,
         "mean_psnr_dB": None, "git_revision": "0123abc", "sim_hash": "0000000000000123",
         "cfg.nodes": 4, "cfg.ring.bandwidth": "8 Gb/s", "cfg.ring.bandwidth[B/s]": 1e9,
         "cfg.host.mode": "vfc", "cfg.sim.trace": "false"},
        {"point": "0b2", "label": "nodes=8", "status": "ok", "error": "", "sustained_fps_modeled": 37.5,
         "mean_psnr_dB": 31.5, "git_revision": "0123abc", "sim_hash": "0000000000000123",
         "cfg.nodes": 8, "cfg.ring.bandwidth": "16 Gb/s", "cfg.ring.bandwidth[B/s]": 2e9,
         "cfg.host.mode": "vfcts", "cfg.sim.trace": "true"},
        results.failed_row("0c3", "nodes=99", [("nodes", "99")], "nodes: expected 1 to 64"),
    ]
    frames = {"0a1": [{"frame": "0", "frame_time_ms": "38.9", "error_pct": ""},
                      {"frame": "1", "frame_time_ms": "39.1", "error_pct": "1.5"}],
              "0b2": [{"frame": "0", "frame_time_ms": "26.6", "error_pct": "0.5"}]}
    results.write_tables(folder, rows, frames)
    with open(os.path.join(folder, "points.json"), "w") as f:
        json.dump({"name": name, "points": []}, f)
    with open(os.path.join(folder, "figures.json"), "w") as f:
        json.dump({"summary": [{"name": "sustained_fps_modeled", "unit": "fps", "description": "..."}]}, f)


class Load(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="weexp-test-")
        self.out = os.path.join(self.tmp, "out")
        fixture(self.out)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_points_frames_and_config_in_si(self):
        t = results.load(self.out)
        self.assertEqual(t.name, "tiny")
        self.assertEqual([r["point"] for r in t.points], ["0a1", "0b2", "0c3"])
        self.assertEqual([r["status"] for r in t.points], ["ok", "ok", "failed"])
        self.assertEqual(t.points[0]["sustained_fps_modeled"], 25.7)
        # Hashes stay text, their leading zeros kept; a figure not measured is None, never -1.
        self.assertEqual(t.points[0]["sim_hash"], "0000000000000123")
        self.assertIsNone(t.points[0]["mean_psnr_dB"])
        self.assertEqual(len(t.frames), 3)
        self.assertEqual([f["point"] for f in t.frames], ["0a1", "0a1", "0b2"])
        self.assertIsNone(t.frames[0]["error_pct"])
        self.assertEqual(t.frames[1]["error_pct"], 1.5)
        self.assertEqual([f["frame"] for f in t.frames_of("0a1")], [0, 1])
        self.assertEqual(sorted(t.frames_by_point()), ["0a1", "0b2"])
        # Config: finished points only, a quantity in its SI base unit, the rest as read.
        self.assertEqual(sorted(t.config), ["0a1", "0b2"])
        self.assertEqual(t.config["0a1"], {"nodes": 4, "ring.bandwidth": 1e9, "host.mode": "vfc", "sim.trace": False})
        self.assertEqual(t.config["0b2"]["ring.bandwidth"], 2e9)
        self.assertIs(t.config["0b2"]["sim.trace"], True)
        self.assertEqual(t.units, {"ring.bandwidth": "B/s"})
        self.assertEqual(t.figures["sustained_fps_modeled"], "fps")
        self.assertEqual(t.figures["wall_time_s"], "s")
        self.assertEqual(sorted(t.tables), ["frames", "points"])
        self.assertIn("3 points, 3 frames", repr(t))

    def test_a_folder_without_results_is_an_error(self):
        with self.assertRaisesRegex(FileNotFoundError, "expected a sweep result folder"):
            results.load(self.tmp)

    def test_load_all_puts_a_sweep_run_in_parts_together(self):
        other = os.path.join(self.tmp, "other")
        fixture(other)
        part = os.path.join(self.tmp, "part")
        fixture(part, name="another")
        got = results.load_all([self.out, other, part, self.tmp])
        self.assertEqual(sorted(got), ["another", "tiny"])
        self.assertEqual(len(got["tiny"].points), 6)
        self.assertEqual(len(got["tiny"].frames), 6)
        self.assertEqual(got["tiny"].folders, [self.out, other])

    def test_to_pandas(self):
        try:
            import pandas  # noqa: F401
        except ImportError:
            self.skipTest("pandas is not installed (Tables.to_pandas is optional)")
        d = results.load(self.out).to_pandas()
        self.assertEqual(len(d["points"]), 3)
        self.assertEqual(d["config"].loc["0b2", "ring.bandwidth"], 2e9)


@unittest.skipUnless(os.environ.get("WARPENGINE_SIM"), "WARPENGINE_SIM is not set (CTest sets it to the build's simulator)")
class LoadARealSweep(unittest.TestCase):
    def test_two_points(self):
        with tempfile.TemporaryDirectory(prefix="weexp-test-") as tmp:
            sweep = os.path.join(tmp, "bw.yaml")
            with open(sweep, "w") as f:
                f.write("name: bw\nset:\n  scene.name: box\n  scene.scale: 0.1\n  output.resolution: 160x108\n"
                        "  sim.frames: 2\n  sim.trace: false\naxes:\n  ring.bandwidth: [8 Gb/s, 16 Gb/s]\n"
                        "run_args: [--no-truth]\n")
            out = os.path.join(tmp, "out")
            r = subprocess.run([os.path.join(ROOT, "scripts", "sweep"), sweep, "-j", "1", "--out", out],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            t = results.load(out)
            self.assertEqual(t.name, "bw")
            self.assertEqual(len(t.points), 2)
            self.assertEqual(len(t.frames), 4)
            # A row a node (default 4) and a link (AGP, 6 ring links, 4 ports) a frame, numbers as numbers.
            self.assertEqual(len(t.nodes), 2 * 2 * 4)
            self.assertEqual(len(t.links), 2 * 2 * 11)
            self.assertTrue(all(isinstance(r["busy_ms"], float) for r in t.links))
            self.assertEqual({r["link"] for r in t.links if r["link"].startswith("ring.")}, {
                "ring.host_to_node_0", "ring.node_0_to_node_1", "ring.node_1_to_node_2", "ring.node_2_to_node_3",
                "ring.node_3_to_frame_buffer", "ring.frame_buffer_to_host"})
            self.assertTrue(all(r["queue_high_water"] is None for r in t.links))  # lt queues nothing
            self.assertEqual(sorted(c["ring.bandwidth"] for c in t.config.values()), [1e9, 2e9])
            self.assertEqual(t.units["ring.bandwidth"], "B/s")
            self.assertTrue(all(isinstance(c["nodes"], int) for c in t.config.values()))
            self.assertTrue(all(r["sustained_fps_modeled"] > 0 for r in t.points))
            self.assertEqual(t.figures.get("sustained_fps_modeled"), "frames/s")
            # Start-up apart from a frame's cost: the rest of the wall time is the second frame's.
            for p in t.points:
                self.assertGreater(p["startup_s"], 0)
                self.assertAlmostEqual(p["wall_per_frame_beyond_startup_s"], p["wall_time_s"] - p["startup_s"], 6)
            self.assertEqual(t.figures["wall_per_frame_beyond_startup_s"], "s")


class StartUp(unittest.TestCase):
    """Start-up apart from a frame's cost, as scripts/bench parts them, in the tables and the report."""

    def test_beyond_startup_from_the_manifest(self):
        self.assertEqual(results.beyond_startup({"wall_time_s": 3.0, "first_frame_wall_s": 1.0}, 5), (1.0, 0.5))
        self.assertEqual(results.beyond_startup({"wall_time_s": 1.2, "first_frame_wall_s": 1.0}, 1), (1.0, None))
        self.assertEqual(results.beyond_startup({"wall_time_s": 3.0}, 5), (None, None))  # an older run's manifest

    def test_speed_against_accuracy_charts_the_cost_beyond_startup(self):
        from weexp import anysweep

        class Rep:
            def __init__(self):
                self.md, self.plots = [], []

            def plot(self, fig, name, caption):
                self.plots.append((name, caption, fig.axes[0].get_xlabel(), fig.axes[0].collections))

        def point(pid, fid, startup, beyond, whole):
            return {"point": pid, "label": f"sim.fidelity={fid}", "status": "ok", "cfg.sim.fidelity": fid,
                    "cfg.sim.detail": "counts", "startup_s": startup, "wall_per_frame_beyond_startup_s": beyond,
                    "wall_per_frame_s": whole}
        # lt starts up in 2 s and then costs 0.01 s a frame; at costs 0.5 s a frame; an older lt run has
        # no start-up recorded, so its whole wall time a frame stands in, marked.
        rows = [point("a", "lt", 2.0, 0.01, 0.21), point("b", "at", 2.0, 0.5, 0.7), point("c", "analytic", None, None, 0.3)]
        frames = {"a": [{"frame_time_ms": 11.0}], "b": [{"frame_time_ms": 10.0}], "c": [{"frame_time_ms": 12.0}]}
        rep = Rep()
        anysweep.speed_accuracy(rep, "dial", rows, frames)
        md = "".join(rep.md)
        self.assertIn("| fidelity | detail | start-up s | wall s a frame beyond start-up | frame-time error % | "
                      "reference |", md)
        self.assertIn("| lt | counts | 2 | 0.01 | 10 |  |", md)
        self.assertIn("| at | counts | 2 | 0.5 | 0 | yes |", md)
        self.assertIn("| analytic | counts | n/a | 0.3* | 20 |  |", md)
        self.assertIn("beyond start-up", md)
        [(name, caption, xlabel, dots)] = rep.plots
        self.assertEqual(name, "dial_speed_vs_accuracy.png")
        self.assertEqual(xlabel, "simulation wall time a frame beyond start-up (s)")
        xs = sorted(float(c.get_offsets()[0][0]) for c in dots if len(c.get_offsets()))
        self.assertEqual(xs, [0.01, 0.3, 0.5])


@unittest.skipUnless(os.path.isfile("/usr/bin/python3"), "no /usr/bin/python3")
class Installed(unittest.TestCase):
    """`pip install -e .` offline, into a venv seeing Debian's packages, as pyproject.toml says."""

    def test_pip_install_editable_offline(self):
        with tempfile.TemporaryDirectory(prefix="weexp-venv-") as tmp:
            venv = os.path.join(tmp, "venv")
            r = subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv],
                               capture_output=True, text=True)
            if r.returncode != 0:
                self.skipTest(f"no venv with pip (Debian's python3-venv): {r.stderr.strip().splitlines()[-1:]}")
            r = subprocess.run([os.path.join(venv, "bin", "pip"), "install", "-q", "--no-build-isolation", "--no-index",
                                "-e", ROOT], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            out = os.path.join(tmp, "out")
            fixture(out)
            code = ("import sys, weexp.results as w; t = w.load(sys.argv[1]); "
                    "print(w.__file__, t.name, len(t.points), t.config['0a1']['ring.bandwidth'])")
            r = subprocess.run([os.path.join(venv, "bin", "python"), "-c", code, out], capture_output=True, text=True,
                               cwd=tmp, env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stdout.split()[1:], ["tiny", "3", "1000000000.0"])
            self.assertEqual(r.stdout.split()[0], os.path.join(ROOT, "scripts", "weexp", "results.py"))


if __name__ == "__main__":
    unittest.main()
