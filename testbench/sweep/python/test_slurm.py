"""scripts/sweep --emit slurm on a real Slurm cluster: one machine, started and stopped here.

Debian's munge, slurmctld and slurmd (scripts/bootstrap installs them), configured on localhost in a
temporary folder: a munge key made here, munged on a socket of its own, slurmctld and slurmd in the
foreground on free ports, proctrack/linuxproc and task/none (no cgroups, no systemd). A 4-point
sweep goes through the emitted script with sbatch; one point is made slow and is killed by its
time limit (1 minute, Slurm's least), which must leave no staging folder; submitted again, only
that point runs; the merged tables equal a local run's. About 2 minutes, most of it waiting for
the time limit. Skipped (exit code 77, CTest's "skipped") where the Slurm packages are not
installed or not run as root (slurmd runs jobs as their users).

    WARPENGINE_SIM=build/default/testbench/warpengine-sim /usr/bin/python3 test_slurm.py -v
"""
import glob
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))

from weexp import results  # noqa: E402

PROGRAMS = ("mungekey", "munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "scancel", "sinfo")
SEARCH = os.environ.get("PATH", "") + ":/usr/sbin:/sbin"
SIM = os.environ.get("WARPENGINE_SIM", "")
# What a point's tables may differ in between two machines: the wall clock, and sim.threads (the
# tasks run with their CPUs, the local sweep with one thread a core; results do not depend on it).
MAY_DIFFER = {"wall_time_s", "wall_per_frame_s", "startup_s", "wall_per_frame_beyond_startup_s", "cfg.sim.threads"}


def why_not():
    """Why this test cannot run here, or None."""
    missing = [p for p in PROGRAMS if not shutil.which(p, path=SEARCH)]
    if missing:
        return (f"Slurm is not installed (no {', '.join(missing)}): `apt-get install slurmctld slurmd slurm-client "
                "munge`, or scripts/bootstrap")
    if os.geteuid() != 0:
        return "not root: slurmd must run as root to start jobs as their users"
    if not SIM or not os.access(SIM, os.X_OK):
        return "WARPENGINE_SIM is not the simulator (CTest sets it to the build's)"
    return None


def say(line):
    print("  " + line, file=sys.stderr)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """munged, slurmctld and slurmd of one node, 'wenode', in `folder`."""

    def __init__(self, folder):
        self.dir = folder
        self.procs = []
        self.conf = os.path.join(folder, "slurm.conf")
        self.env = dict(os.environ, SLURM_CONF=self.conf, PATH=SEARCH)

    def program(self, name):
        return shutil.which(name, path=SEARCH)

    def start(self):
        d = self.dir
        for sub in ("key", "munge", "state", "spool", "log"):
            os.makedirs(os.path.join(d, sub))
        os.chmod(os.path.join(d, "key"), 0o700)
        key = os.path.join(d, "key", "munge.key")
        subprocess.run([self.program("mungekey"), "--create", "--keyfile", key], check=True)
        sock = os.path.join(d, "munge", "munge.socket")
        self.spawn("munged", [self.program("munged"), "--foreground", "--force", f"--key-file={key}",
                              f"--socket={sock}", f"--log-file={d}/log/munged.log", f"--pid-file={d}/munge/munged.pid",
                              f"--seed-file={d}/munge/munged.seed"])
        self.wait_for(lambda: os.path.exists(sock), "munged's socket")
        cpus = os.cpu_count() or 1
        with open(self.conf, "w") as f:
            f.write(f"""ClusterName=wetest
SlurmctldHost=localhost
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket={sock}
CredType=cred/munge
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
MpiDefault=none
ReturnToService=2
KillWait=5
OverTimeLimit=0
MinJobAge=600
NodeName=wenode NodeHostname=localhost NodeAddr=127.0.0.1 CPUs={cpus} RealMemory=1000 State=UNKNOWN
PartitionName=wetest Nodes=wenode Default=YES MaxTime=INFINITE State=UP
""")
        self.spawn("slurmctld", [self.program("slurmctld"), "-D", "-f", self.conf])
        self.wait_for(lambda: self.run("sinfo", "-h", "-o", "%P").returncode == 0, "slurmctld")
        self.spawn("slurmd", [self.program("slurmd"), "-D", "-N", "wenode", "-f", self.conf])
        self.wait_for(lambda: self.run("sinfo", "-h", "-o", "%T").stdout.strip() == "idle", "the node idle")

    def spawn(self, name, argv):
        with open(os.path.join(self.dir, "log", name + ".out"), "w") as log:
            self.procs.append((name, subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT,
                                                      stdin=subprocess.DEVNULL, env=self.env, cwd=self.dir)))

    def wait_for(self, ready, what, seconds=30):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            for name, p in self.procs:
                if p.poll() is not None:
                    raise RuntimeError(f"{name} ended (exit code {p.returncode}) waiting for {what}:\n{self.logs()}")
            if ready():
                return
            time.sleep(0.3)
        raise RuntimeError(f"{what}: not ready after {seconds} s:\n{self.logs()}")

    def run(self, *argv, **kw):
        return subprocess.run([self.program(argv[0])] + list(argv[1:]), capture_output=True, text=True, env=self.env,
                              **kw)

    def version(self):
        return self.run("sbatch", "--version").stdout.strip()

    def jobs(self):
        return self.run("squeue", "-h", "-o", "%i").stdout.split()

    def wait_idle(self, seconds):
        self.wait_for(lambda: not self.jobs(), "every job ended", seconds)

    def state(self, job):
        """{array task id or job id: JobState} of a job."""
        out = {}
        for line in self.run("scontrol", "show", "job", "-o", str(job)).stdout.splitlines():
            task = re.search(r"ArrayTaskId=(\S+)", line)
            out[task.group(1) if task else job] = re.search(r"JobState=(\S+)", line).group(1)
        return out

    def logs(self):
        text = []
        for f in sorted(glob.glob(os.path.join(self.dir, "log", "*"))):
            with open(f, errors="replace") as fh:
                text.append(f"--- {f}\n" + "".join(fh.readlines()[-15:]))
        return "\n".join(text)

    def stop(self):
        for job in self.jobs():
            self.run("scancel", job)
        for name, p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(15)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


SWEEP = """name: slurmed
set:
  scene.name: box
  scene.scale: 0.1
  output.resolution: 160x108
  sim.frames: 2
  sim.trace: false
axes:
  nodes: [1, 2]
  host.mode: [vfc, vfcts]
run_args: [--no-truth]
"""
# The simulator as the cluster runs it: every call logged; the point nodes=2 host.mode=vfcts made
# slow (its whole rotation at 4000x2000, minutes) while the file SLOW exists.
WRAPPER = """#!/bin/sh
echo "$*" >> {d}/calls.log
if [ "$1" = run ] && [ -e {d}/SLOW ] && printf '%s\\n' "$@" | grep -qx nodes=2 && printf '%s\\n' "$@" | grep -qx host.mode=vfcts
then
  exec {sim} "$@" --set scene.path=rot --set scene.scale=1 --set output.resolution=4000x2000 --set sim.frames=0
fi
exec {sim} "$@"
"""


@unittest.skipIf(why_not(), why_not())
class SlurmArray(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="weexp-slurm-")
        self.cluster = Cluster(os.path.join(self.tmp, "cluster"))
        os.makedirs(self.cluster.dir)
        if not os.environ.get("WE_TEST_KEEP"):  # WE_TEST_KEEP=1 keeps the folder, the cluster's logs
            self.addCleanup(shutil.rmtree, self.tmp, ignore_errors=True)
        self.addCleanup(self.cluster.stop)
        t0 = time.monotonic()
        print(file=sys.stderr)
        try:
            self.cluster.start()
        except (RuntimeError, OSError, subprocess.CalledProcessError) as e:
            # A machine whose container cannot run Slurm's daemons (no root, no cgroups) says so and
            # skips: the sweep's own Slurm tests without a cluster still run (weexp_emit).
            say(f"weexp_slurm: SKIPPED, the one-machine cluster did not start here: {str(e).splitlines()[0]}")
            self.skipTest("the one-machine Slurm cluster did not start")
        say(f"cluster: munged, slurmctld and slurmd ({self.cluster.version()}) on localhost, "
            f"{os.cpu_count()} CPUs, up in {time.monotonic() - t0:.1f} s")

    def sh(self, argv, env=None, **kw):
        return subprocess.run(argv, capture_output=True, text=True, cwd=self.tmp, env=dict(self.cluster.env, **(env or {})),
                              **kw)

    def submit(self, seconds):
        """sbatch res/sweep.slurm from the submit folder, as its header says; waits until every job ended;
        the job ids the first job wrote."""
        env = {"WARPENGINE_SIM": os.path.join(self.tmp, "sim"), "WARPENGINE_CACHE": os.path.join(self.tmp, "cache")}
        r = self.sh([self.cluster.program("sbatch"), "--parsable", "res/sweep.slurm"], env)
        self.assertEqual(r.returncode, 0, r.stderr)
        t0 = time.monotonic()
        self.cluster.wait_idle(seconds)
        with open(os.path.join(self.tmp, "res", "logs", "slurm-jobs")) as f:
            words = f.read().split()
        ids = dict(zip(words[::2], words[1::2]))
        states = ", ".join(f"task {k} {v}" for k, v in sorted(self.cluster.state(ids["points"]).items()))
        say(f"sbatch res/sweep.slurm: scenes job {ids['scenes']}, array {ids['points']} ({states}), "
            f"merge {ids['merge']}: all ended after {time.monotonic() - t0:.0f} s")
        return ids

    def log(self, name):
        with open(os.path.join(self.tmp, "res", "logs", name), errors="replace") as f:
            return f.read()

    def test_array_killed_task_resubmitted_merged_equals_local(self):
        d = self.tmp
        with open(os.path.join(d, "sweep.yaml"), "w") as f:
            f.write(SWEEP)
        with open(os.path.join(d, "sim"), "w") as f:
            f.write(WRAPPER.format(d=d, sim=SIM))
        os.chmod(os.path.join(d, "sim"), 0o755)
        sweep = os.path.join(ROOT, "scripts", "sweep")
        r = self.sh([sweep, "sweep.yaml", "--out", "res", "--emit", "slurm", "--time", "1", "--mem", "200M",
                     "--cpus-per-task", "1", "--max-running", "2", "--partition", "wetest", "--account", "weacct"],
                    {"WARPENGINE_SIM": SIM})
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(f"submit: cd {d} && sbatch res/sweep.slurm", r.stdout)
        with open(os.path.join(d, "res", "sweep.slurm")) as f:
            job = f.read()
        for want in ("#SBATCH --time=1\n", "#SBATCH --mem=200M\n", "#SBATCH --cpus-per-task=1\n", "#SBATCH --partition=wetest\n",
                     "#SBATCH --account=weacct\n", "#SBATCH --output=res/logs/slurm-%j.log\n", "--array=0-3%2",
                     "\nout=res\n", 'sim.threads=$threads', "threads=${SLURM_CPUS_PER_TASK:-1}",
                     "scene generate box --scale 0.1 -p typ", "sweep.yaml --out \"$out\" --merge \"$out\""):
            self.assertIn(want, job)
        # Portable: the submit folder is named only in comments and in the message for a wrong one.
        code = [l for l in job.splitlines() if not l.startswith("#") and "when written" not in l]
        self.assertEqual([l for l in code if d in l], [])

        # First submission: the scenes, then the array; one point outlives its minute.
        open(os.path.join(d, "SLOW"), "w").close()
        ids = self.submit(150)
        self.assertEqual(sorted(ids), ["merge", "points", "scenes"])
        states = self.cluster.state(ids["points"])
        self.assertEqual(states, {"0": "COMPLETED", "1": "COMPLETED", "2": "COMPLETED", "3": "TIMEOUT"}, self.cluster.logs())
        self.assertEqual(self.cluster.state(ids["merge"]), {ids["merge"]: "COMPLETED"})
        killed = self.log(f"slurm-{ids['points']}_3.log")
        self.assertIn("DUE TO TIME LIMIT", killed)
        self.assertEqual(glob.glob(os.path.join(d, "res", "runs", "*.partial-*")), [], killed)
        self.assertIn("terminated (SIGTERM)", killed, os.listdir(os.path.join(d, "res", "runs")))
        lines = killed.replace("\r", "\n").replace("slurmstepd", "\nslurmstepd").splitlines()
        for line in [l for l in lines if "TIME LIMIT" in l] + [l for l in lines[-4:] if l.strip()]:
            say("task 3: " + line.strip())
        self.assertEqual(len(os.listdir(os.path.join(d, "res", "runs"))), 3)
        self.assertIn("3/4 points finished", self.log(f"slurm-{ids['merge']}.log"))
        merged = self.log(f"slurm-{ids['merge']}.log").strip()
        say(f"runs/: 3 point folders, no staging folder; merge: {merged}")
        # The scene cache was filled once, by the first job, before any point ran.
        with open(os.path.join(d, "calls.log")) as f:
            calls = [c for c in f.read().splitlines() if c.startswith(("scene ", "run "))]
        self.assertTrue(calls[0].startswith("scene generate box --scale 0.1 -p typ"), calls)
        self.assertEqual([c.split()[0] for c in calls], ["scene", "run", "run", "run", "run"])
        self.assertTrue(glob.glob(os.path.join(d, "cache", "scenes", "box-ref-*.exr")))
        self.assertTrue(all("sim.threads=1" in c for c in calls[1:]))  # the task's CPUs

        # Submitted again: only the killed point runs; the merge has all four.
        os.remove(os.path.join(d, "SLOW"))
        ids2 = self.submit(90)
        self.assertEqual(set(self.cluster.state(ids2["points"]).values()), {"COMPLETED"})
        with open(os.path.join(d, "calls.log")) as f:
            runs = [c for c in f.read().splitlines() if c.startswith("run ")]
        self.assertEqual(len(runs), 5)
        self.assertIn("nodes=2", runs[-1])
        self.assertIn("host.mode=vfcts", runs[-1])
        self.assertIn("4/4 points finished", self.log(f"slurm-{ids2['merge']}.log"))
        merged = self.log(f"slurm-{ids2['merge']}.log").strip()
        say(f"submitted again: only the killed point ran; merge: {merged}")

        # The same sweep run here, without Slurm: the same tables.
        r = self.sh([sweep, "sweep.yaml", "--out", "local", "-j", "2"], {"WARPENGINE_SIM": SIM})
        self.assertEqual(r.returncode, 0, r.stderr)
        cluster, local = results.load(os.path.join(d, "res")), results.load(os.path.join(d, "local"))
        self.assertEqual(len(cluster.points), 4)
        self.assertEqual([r["status"] for r in cluster.points], ["ok"] * 4)
        by_id = {r["point"]: r for r in local.points}
        self.assertEqual(sorted(by_id), sorted(r["point"] for r in cluster.points))
        for row in cluster.points:
            mine = {k: v for k, v in row.items() if k not in MAY_DIFFER}
            theirs = {k: v for k, v in by_id[row["point"]].items() if k not in MAY_DIFFER}
            self.assertEqual(mine, theirs)
            self.assertEqual(row["cfg.sim.threads"], 1)
        self.assertEqual(cluster.frames, local.frames)
        self.assertEqual(cluster.config.keys(), local.config.keys())
        say(f"{len(cluster.points)} points, {len(cluster.frames)} frames: the cluster's tables equal the local run's "
            f"(but wall time and cfg.sim.threads, 1 from SLURM_CPUS_PER_TASK)")


if __name__ == "__main__":
    reason = why_not()
    if reason:
        print(f"weexp_slurm: skipped: {reason}")
        sys.exit(77)
    unittest.main()
