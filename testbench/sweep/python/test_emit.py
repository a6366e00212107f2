"""scripts/sweep --emit slurm without a cluster: the script's options, its relative paths, its stages
run by hand, and the errors. (test_slurm.py runs it on a real Slurm cluster.)

    WARPENGINE_SIM=build/default/testbench/warpengine-sim /usr/bin/python3 test_emit.py -v
"""
import os
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SIM = os.environ.get("WARPENGINE_SIM", "")
SWEEP = """name: emitted
set:
  scene.name: box
  scene.scale: 0.1
  output.resolution: 160x108
  sim.frames: 1
  sim.trace: false
axes:
  nodes: [1, 2]
run_args: [--no-truth]
"""


@unittest.skipUnless(SIM and os.access(SIM, os.X_OK), "WARPENGINE_SIM is not the simulator (CTest sets it)")
class Emit(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="weexp-emit-")
        self.addCleanup(shutil.rmtree, self.tmp)
        os.makedirs(os.path.join(self.tmp, "study", "configs"))
        with open(os.path.join(self.tmp, "study", "configs", "s.yaml"), "w") as f:
            f.write(SWEEP)

    def sweep(self, *args, cwd=None):
        return subprocess.run([os.path.join(ROOT, "scripts", "sweep")] + list(args), capture_output=True, text=True,
                              cwd=cwd or os.path.join(self.tmp, "study"), env=dict(os.environ, WARPENGINE_SIM=SIM))

    def script(self, out="res"):
        with open(os.path.join(self.tmp, "study", out, "sweep.slurm")) as f:
            return f.read()

    def test_options_become_sbatch_lines(self):
        r = self.sweep("configs/s.yaml", "--out", "res", "--emit", "slurm", "--time", "0:30:00", "--mem", "4G",
                       "--cpus-per-task", "4", "--max-running", "3", "--partition", "short", "--account", "arch",
                       "--sbatch=--qos=long", "--sbatch=--mail-type=END")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("submit: cd " + os.path.join(self.tmp, "study") + " && sbatch res/sweep.slurm", r.stdout)
        job = self.script()
        for line in ("#SBATCH --job-name=we-emitted", "#SBATCH --time=0:30:00", "#SBATCH --mem=4G",
                     "#SBATCH --cpus-per-task=4", "#SBATCH --partition=short", "#SBATCH --account=arch",
                     "#SBATCH --qos=long", "#SBATCH --mail-type=END", "#SBATCH --output=res/logs/slurm-%j.log"):
            self.assertIn(line + "\n", job)
        self.assertIn("--array=0-1%3 ", job)
        self.assertEqual(job.count('--set "sim.threads=$threads"'), 2)
        self.assertIn(" configs/s.yaml --out \"$out\" --merge \"$out\"", job)

    def test_stages_by_hand_from_the_submit_folder(self):
        self.assertEqual(self.sweep("configs/s.yaml", "--out", "res", "--emit", "slurm").returncode, 0)
        study = os.path.join(self.tmp, "study")
        env = dict(os.environ, WARPENGINE_SIM=SIM, WARPENGINE_CACHE=os.path.join(self.tmp, "cache"),
                   SLURM_CPUS_PER_TASK="2")
        env.pop("SLURM_SUBMIT_DIR", None)
        r = subprocess.run(["bash", "res/sweep.slurm", "scenes-only"], cwd=study, env=env, capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("box: 1 images ready", r.stdout)
        for k in ("0", "1"):
            r = subprocess.run(["bash", "res/sweep.slurm", "point"], cwd=study, env=dict(env, SLURM_ARRAY_TASK_ID=k),
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
        runs = os.path.join(study, "res", "runs")
        with open(os.path.join(runs, sorted(os.listdir(runs))[0], "config.yaml")) as f:
            self.assertRegex(f.read(), r"\n  threads: 2\b")  # SLURM_CPUS_PER_TASK
        r = subprocess.run(["bash", "res/sweep.slurm", "merge"], cwd=study, env=env, capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2/2 points finished", r.stdout)
        # The folder moved as a whole (another machine's checkout): the script still works there.
        moved = os.path.join(self.tmp, "moved")
        shutil.move(study, moved)
        r = subprocess.run(["bash", "res/sweep.slurm", "point"], cwd=moved, env=dict(env, SLURM_ARRAY_TASK_ID="1"),
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        # Submitted from elsewhere: one line saying where from.
        r = subprocess.run(["bash", os.path.join(moved, "res", "sweep.slurm"), "point"], cwd=self.tmp,
                           env=dict(env, SLURM_ARRAY_TASK_ID="1"), capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("points.json: not found: submit from the folder the paths are relative to", r.stderr)
        r = subprocess.run(["bash", os.path.join(moved, "res", "sweep.slurm"), "point"], cwd=self.tmp,
                           env=dict(env, SLURM_ARRAY_TASK_ID="1", WE_SUBMIT_DIR=moved), capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_a_sweep_that_sets_threads_keeps_them(self):
        r = self.sweep("configs/s.yaml", "--out", "res", "--emit", "slurm", "--set", "sim.threads=1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn('"sim.threads=$threads"', self.script())

    def test_submit_dir_and_absolute_paths(self):
        elsewhere = os.path.join(self.tmp, "elsewhere")
        os.makedirs(elsewhere)
        r = self.sweep("configs/s.yaml", "--out", os.path.join(elsewhere, "res"), "--emit", "slurm",
                       "--submit-dir", elsewhere)
        self.assertEqual(r.returncode, 0, r.stderr)
        job = self.script(os.path.join(elsewhere, "res"))
        self.assertIn("\nout=res\n", job)
        self.assertIn(" " + os.path.join(self.tmp, "study", "configs", "s.yaml") + " --out", job)  # outside: absolute

    def test_bad_options_are_one_line_and_nothing_written(self):
        for args, want in ((["--time", "soon"], "--time 'soon': expected Slurm's time limit"),
                           (["--mem", "4 GB"], "--mem '4 GB': expected memory a task"),
                           (["--partition", "a b"], "--partition 'a b': expected a partition name"),
                           (["--cpus-per-task", "0"], "--cpus-per-task 0: expected a positive number"),
                           (["--max-running", "0"], "--max-running 0: expected a positive number"),
                           (["--sbatch=qos"], "--sbatch 'qos': expected one sbatch option")):
            r = self.sweep("configs/s.yaml", "--out", "bad", "--emit", "slurm", *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(want, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.tmp, "study", "bad")))
        r = self.sweep("configs/s.yaml", "--out", "bad", "--time", "10")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--time: only with --emit slurm", r.stderr)


if __name__ == "__main__":
    unittest.main()
