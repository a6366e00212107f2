"""The paper's experiments: sweep files' `full` (the paper's size), scripts/paper (one run for a
simulation several sweeps share), and the paper's qualitative claims (weexp/claims.py) asserted at
the quick scale.

    WARPENGINE_SIM=build/default/testbench/warpengine-sim /usr/bin/python3 test_paper.py -v
"""
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from weexp import claims, results  # noqa: E402
from weexp.sweepfile import Sweep, SweepError  # noqa: E402

SIM = os.environ.get("WARPENGINE_SIM", "")
has_sim = unittest.skipUnless(SIM and os.access(SIM, os.X_OK), "WARPENGINE_SIM is not the simulator (CTest sets it)")

SWEEP = """name: s
set:
  scene.name: box
  sim.frames: 2
axes:
  nodes: [1, 2]
zip:
  - {output.resolution: [VGA, HDTV], scene.scale: [0.25, 0.25]}
full:
  sim.frames: 0
  scene.scale: [1, 2.7778]
"""


class Full(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="weexp-full-")
        self.addCleanup(shutil.rmtree, self.tmp)

    def sweep(self, text, **kw):
        path = os.path.join(self.tmp, "s.yaml")
        with open(path, "w") as f:
            f.write(text)
        return Sweep(path, **kw)

    def test_full_replaces_set_values_and_axis_values(self):
        quick, full = self.sweep(SWEEP), self.sweep(SWEEP, full=True)
        self.assertEqual([dict(p.overrides)["scene.scale"] for p in quick.points], ["0.25", "0.25"] * 2)
        self.assertEqual([dict(p.overrides)["scene.scale"] for p in full.points], ["1", "2.7778"] * 2)
        self.assertEqual({dict(p.overrides)["sim.frames"] for p in quick.points}, {"2"})
        self.assertEqual({dict(p.overrides)["sim.frames"] for p in full.points}, {"0"})
        self.assertFalse({p.id for p in quick.points} & {p.id for p in full.points})

    def test_set_on_the_command_line_still_comes_last(self):
        full = self.sweep(SWEEP, full=True, extra_sets=["sim.frames=3"])
        self.assertEqual({dict(p.overrides)["sim.frames"] for p in full.points}, {"3"})

    def test_a_scene_option_is_a_key_and_an_axis(self):
        # `config list` names the family scene.options.KEY: any option name is a key, nothing else is.
        keys = {"scene.name", "nodes", "scene.options.KEY"}
        sw = self.sweep("set: {scene.name: town}\naxes:\n  scene.options.cell_blocks: [1, 2]\n", config_keys=keys)
        self.assertEqual([dict(p.overrides)["scene.options.cell_blocks"] for p in sw.points], ["1", "2"])
        for bad in ("scene.optionsx.cell_blocks", "scene.options", "scene.cell_blocks"):
            with self.subTest(key=bad), self.assertRaises(SweepError) as e:
                self.sweep(f"axes:\n  {bad}: [1, 2]\n", config_keys=keys)
            self.assertIn("expected a config key", str(e.exception))

    def test_bad_full_entries_name_file_line_and_key(self):
        cases = [
            ("full:\n  nodes: 4\n", "s.yaml:10: full.nodes: expected a list of values (an axis moves this key)"),
            ("full:\n  sim.frames: [1, 2]\n", "s.yaml:10: full.sim.frames: expected a single value"),
            ("full:\n  scene.scale: [1]\n", "s.yaml:10: full.scene.scale: expected as many values as the other keys"),
        ]
        base = SWEEP[:SWEEP.index("full:")]
        for extra, want in cases:
            with self.subTest(extra=extra):
                with self.assertRaises(SweepError) as e:
                    self.sweep(base + extra)  # checked without --full too
                self.assertIn(want, str(e.exception))
        with self.assertRaises(SweepError) as e:
            self.sweep(base, full=True)
        self.assertIn("full: expected a 'full' mapping", str(e.exception))

    def test_every_paper_sweep_has_its_full_size(self):
        files = sorted(glob.glob(os.path.join(ROOT, "configs", "paper", "*.yaml")))
        self.assertEqual(len(files), 17)
        for f in files:
            with self.subTest(sweep=os.path.basename(f)):
                quick, full = Sweep(f), Sweep(f, full=True)
                scales = {float(dict(p.overrides).get("scene.scale", 1)) for p in full.points}
                self.assertGreaterEqual(max(scales), 1.0)  # the paper's sampling rate among its points
                self.assertNotEqual([p.overrides for p in quick.points], [p.overrides for p in full.points])


@has_sim
class PaperCommand(unittest.TestCase):
    def test_refuses_a_folder_it_did_not_write_and_an_unknown_sweep(self):
        tmp = tempfile.mkdtemp(prefix="weexp-paper-")
        self.addCleanup(shutil.rmtree, tmp)
        with open(os.path.join(tmp, "mine.txt"), "w") as f:
            f.write("keep me\n")
        env = dict(os.environ, WARPENGINE_SIM=SIM)
        r = subprocess.run([os.path.join(ROOT, "scripts", "paper"), "--quick", "--out", tmp], capture_output=True,
                           text=True, env=env)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("is a folder that is not a paper's result folder", r.stderr)
        self.assertEqual(sorted(os.listdir(tmp)), ["mine.txt"])
        r = subprocess.run([os.path.join(ROOT, "scripts", "paper"), "--only", "nosuch", "--out",
                            os.path.join(tmp, "new")], capture_output=True, text=True, env=env)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--only nosuch: expected one of", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(tmp, "new")))


# Two paper sweeps sharing one simulation, its config written differently: sweep a sets the scene
# and nodes=4 with --set and leaves host.mode at its default (vfc); sweep b takes the scene from a
# config file, nodes from the defaults (4) and sets host.mode=vfc.
SHARED = {
    "base.yaml": "scene:\n  name: box\noutput:\n  resolution: 160x108\nsim:\n  trace: false\n",
    "paper/a.yaml": "set:\n  scene.name: box\n  scene.scale: 0.1\n  output.resolution: 160x108\n  sim.frames: 1\n"
                    "  sim.trace: false\naxes:\n  nodes: [2, 4]\nrun_args: [--no-truth]\n",
    "paper/b.yaml": "base: ../base.yaml\nset:\n  scene.scale: 0.1\n  sim.frames: 1\naxes:\n  host.mode: [vfc, oc]\n"
                    "run_args: [--no-truth]\n",
}


@has_sim
class SharedSimulation(unittest.TestCase):
    """scripts/paper runs a simulation that points of several sweeps share once, and gives the others its result."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="weexp-shared-")
        self.addCleanup(shutil.rmtree, self.tmp)
        for name, text in SHARED.items():
            os.makedirs(os.path.dirname(os.path.join(self.tmp, "configs", name)), exist_ok=True)
            with open(os.path.join(self.tmp, "configs", name), "w") as f:
                f.write(text)
        self.count, self.sim = os.path.join(self.tmp, "runs-started"), os.path.join(self.tmp, "sim")
        open(self.count, "w").close()
        with open(self.sim, "w") as f:  # the simulator, counting its runs; WE_TEST_FAIL=1 makes every run fail
            f.write(f'#!/bin/sh\nif [ "$1" = run ]; then\n  echo run >> "{self.count}"\n'
                    '  if [ -n "${WE_TEST_FAIL:-}" ]; then echo "made to fail" >&2; exit 3; fi\nfi\n'
                    f'exec "{os.path.abspath(SIM)}" "$@"\n')
        os.chmod(self.sim, 0o755)
        self.out = os.path.join(self.tmp, "out")

    def paper(self, **env):
        r = subprocess.run([sys.executable, "-m", "weexp.reproduce", self.sim, "--quick", "-j", "2", "--out", self.out,
                            "--no-report"], capture_output=True, text=True,
                           env=dict(os.environ, WE_ROOT=self.tmp, PYTHONPATH=os.path.join(ROOT, "scripts"), **env))
        with open(self.count) as f:
            return r, len(f.read().split())

    def point(self, sweep, label):
        """(run folder, log) of the sweep's point of that label."""
        with open(os.path.join(self.out, sweep, "points.json")) as f:
            pid = next(p["id"] for p in json.load(f)["points"] if p["label"] == label)
        return os.path.join(self.out, sweep, "runs", pid), os.path.join(self.out, sweep, "logs", pid)

    def test_one_run_for_both_sweeps_and_none_again(self):
        r, runs = self.paper()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 points, 3 distinct simulations, 0 finished already, 3 to run and 1 to copy", r.stderr)
        self.assertEqual(runs, 3)
        (ran, _), (copied, log) = self.point("a", "nodes=4"), self.point("b", "host.mode=vfc")
        self.assertTrue(results.finished(ran) and results.finished(copied))
        for name in ("stats.csv", "summary.json", "manifest.json"):
            with open(os.path.join(ran, name), "rb") as f, open(os.path.join(copied, name), "rb") as g:
                self.assertEqual(f.read(), g.read(), name)
        self.assertTrue(os.path.samefile(os.path.join(ran, "stats.csv"), os.path.join(copied, "stats.csv")))  # a link
        with open(log + ".log") as f:
            self.assertIn(f"the same simulation as {ran} ", f.read())
        with open(os.path.join(self.out, "costs.json")) as f:
            costs = json.load(f)["quick"]
        walls = [results.read_manifest(d)["wall_time_s"] for d in (self.point("a", "nodes=2")[0], ran,
                                                                  self.point("b", "host.mode=oc")[0])]
        self.assertAlmostEqual(sum(s["point_seconds"] for s in costs["sweeps"].values()), sum(walls))
        self.assertEqual([costs["sweeps"][n]["shared_points"] for n in ("a", "b")], [0, 1])

        r, runs = self.paper()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 finished already, 0 to run and 0 to copy", r.stderr)
        self.assertEqual(runs, 3)
        shutil.rmtree(copied)  # the copy gone: made again from the run that is there
        r, runs = self.paper()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("3 finished already, 0 to run and 1 to copy", r.stderr)
        self.assertEqual(runs, 3)
        self.assertTrue(results.finished(copied))

    def test_a_failed_run_fails_every_point_of_its_simulation(self):
        r, runs = self.paper(WE_TEST_FAIL="1")
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertEqual(runs, 3)
        self.assertIn("; 4 failed;", r.stderr)
        (ran, ran_log), (copied, log) = self.point("a", "nodes=4"), self.point("b", "host.mode=vfc")
        for d, lg in ((ran, ran_log), (copied, log)):
            self.assertFalse(os.path.exists(d))
            with open(lg + ".failed") as f:
                self.assertEqual(json.load(f)["error"], "made to fail")
        with open(log + ".log") as f:
            self.assertIn(f"the same simulation as {ran}, which failed: see {ran_log}.log", f.read())


# The claims that do not hold at the quick scale (scene.scale 0.25 to 0.5, a few frames), each with
# what was measured; REPORT.md gives the verdicts at full size. A change that makes one hold, or
# breaks another, fails here: update the verdict and say why.
DOES_NOT_HOLD_AT_QUICK = {
    # oc culls 1.96x on the town at scale 0.5 (2.39x at scale 1 over 60 frames): the coincident-tile
    # tolerance decides it (configs/paper/coincidence.yaml: at 0.2, 4.6x over 10 frames at scale 1).
    "oc_town",
    # 1.04x on the Kamov at 0.5, 1.29x at 1 (60 frames); 2.9x with host.oc_coincidence 0.2.
    "oc_kamov",
    # Tiles a pixel 0.0076 / 0.0065 / 0.0089 at VGA / XVGA / HDTV (1.38x) at a quarter of the rate.
    "tiles_resolution",
}


@has_sim
class Claims(unittest.TestCase):
    """The paper's claims at the quick scale: scripts/paper --quick of the sweeps they need, then each verdict."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="weexp-claims-")
        need = sorted({n for _, _, names, _ in claims.CLAIMS for n in names})
        r = subprocess.run([os.path.join(ROOT, "scripts", "paper"), "--quick", "--only", *need, "--out", cls.tmp,
                            "--no-frames"], capture_output=True, text=True, env=dict(os.environ, WARPENGINE_SIM=SIM))
        if r.returncode != 0:
            raise AssertionError(f"scripts/paper --quick failed ({r.returncode}): {r.stderr[-2000:]}")
        cls.data = results.load_all([os.path.join(cls.tmp, n) for n in need])
        with open(os.path.join(cls.tmp, "report", "REPORT.md")) as f:
            cls.report = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_each_claim_has_its_verdict_at_the_quick_scale(self):
        for cid, text, ours, holds in claims.check_all(self.data):
            with self.subTest(claim=cid):
                self.assertIsNotNone(holds, f"{text}: its sweep did not run")
                self.assertEqual(holds, cid not in DOES_NOT_HOLD_AT_QUICK, f"{text}: ours {ours}")

    def test_the_report_lists_the_claims_and_each_tables_largest_difference(self):
        self.assertIn("## The paper's claims", self.report)
        self.assertNotIn("not measured", self.report.split("## The paper's claims")[1].split("##")[0])
        self.assertIn("## Largest differences from the paper", self.report)
        for title in ("Efficiency", "Overlap against resolution", "Greedy allocation"):
            self.assertRegex(self.report, rf"\| {title} \| [0-9.]+ \|")


if __name__ == "__main__":
    unittest.main()
