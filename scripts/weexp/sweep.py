"""scripts/sweep: runs a sweep file's points with warpengine-sim, resumably, and tabulates them.

    sweep.py SIM SWEEP.yaml [-j N] [--out DIR] [--set KEY=VALUE...] [--keep-stale] [--emit slurm] [--merge DIR...]

OUT (default results/NAME) holds runs/ID (each point's run folder), logs/ID.log, logs/ID.failed,
points.json (every point: id, label, overrides, command), results.csv and results.sqlite. A point
finished by another build (its manifest's git_revision or sim_hash is not SIM's) is run again,
unless --keep-stale.
"""
import argparse
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor

from weexp import results
from weexp.sweepfile import Sweep, SweepError


def config_keys(sim):
    """Every config key: the first word of each line of `warpengine-sim config list`."""
    out = subprocess.run([sim, "config", "list"], check=True, capture_output=True, text=True).stdout
    return {line.split()[0] for line in out.splitlines() if line.strip()}


def current_build(sim):
    """SIM's (git_revision, sim_hash), as the manifests of its runs record them."""
    r = subprocess.run([sim, "build-info"], capture_output=True, text=True)
    if r.returncode != 0:
        raise SweepError(f"{sim} build-info: exit code {r.returncode}; expected a warpengine-sim that names its build")
    return results.build_of(json.loads(r.stdout))


class Progress:
    """One status line on stderr: done, failed, running, elapsed time and ETA."""

    def __init__(self, total, skipped):
        self.total, self.done, self.failed, self.running = total, skipped, 0, 0
        self.start, self.ran = time.monotonic(), 0
        self.tty = sys.stderr.isatty()
        self.lock = threading.Lock()

    def update(self, started=0, finished=0, failed=0, label=""):
        with self.lock:
            self.running += started - finished - failed
            self.done += finished
            self.failed += failed
            self.ran += finished + failed
            el = time.monotonic() - self.start
            left = self.total - self.done - self.failed
            eta = f"{el / self.ran * left:.0f} s" if self.ran else "?"
            width = 30
            n = (self.done + self.failed) * width // max(1, self.total)
            bar = "#" * n + "-" * (width - n)
            line = (f"[{bar}] {self.done}/{self.total} done, {self.failed} failed, {self.running} running, "
                    f"{el:.0f} s, ETA {eta}")
            if self.tty:
                sys.stderr.write("\r" + line + "   ")
            elif finished or failed:
                sys.stderr.write(f"{line}  ({'failed' if failed else 'done'}: {label})\n")
            sys.stderr.flush()

    def end(self):
        if self.tty:
            sys.stderr.write("\n")


class Runner:
    def __init__(self, sim, out, jobs):
        self.sim, self.out, self.jobs = sim, out, jobs
        self.live = set()
        self.lock = threading.Lock()
        self.stopping = False

    def run_point(self, p, progress):
        if self.stopping:
            return
        log_path = os.path.join(self.out, "logs", p.id + ".log")
        failed_path = os.path.join(self.out, "logs", p.id + ".failed")
        if os.path.exists(failed_path):
            os.remove(failed_path)
        progress.update(started=1)
        with open(log_path, "w") as log:
            try:
                proc = subprocess.Popen([self.sim] + p.args + ["-o", os.path.join(self.out, "runs", p.id)],
                                        stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
            except OSError as e:  # the simulator vanished or is being relinked: this point fails, the rest go on
                log.write(f"{self.sim}: cannot run: {e.strerror}\n")
                rc = -1
            else:
                with self.lock:
                    self.live.add(proc)
                rc = proc.wait()
                with self.lock:
                    self.live.discard(proc)
        if self.stopping:
            progress.update(finished=0, failed=0, started=-1)
            return
        run_dir = os.path.join(self.out, "runs", p.id)
        if rc == 0 and results.finished(run_dir):
            progress.update(finished=1, label=p.label)
            return
        # A folder still there is another build's (a rerun stale point): not this build's result.
        shutil.rmtree(run_dir, ignore_errors=True)
        with open(log_path) as f:
            lines = [l.strip() for l in f.read().replace("\r", "\n").splitlines() if l.strip()]
        reason = lines[-1] if lines else f"exit code {rc}"
        with open(failed_path, "w") as f:
            json.dump({"exit_code": rc, "error": reason}, f)
        progress.update(failed=1, label=f"{p.label}: {reason}")

    def stop(self, *_):
        self.stopping = True
        with self.lock:
            for proc in self.live:
                proc.terminate()


def tabulate(out, points, sim):
    rows, frames = [], {}
    done = [p for p in points if results.finished(os.path.join(out, "runs", p.id))]
    columns = results.config_columns(sim, [os.path.join(out, "runs", p.id) for p in done])
    for p in points:
        run_dir = os.path.join(out, "runs", p.id)
        if run_dir in columns:
            row, fr = results.point_row(p.id, p.label, run_dir, columns[run_dir])
            rows.append(row)
            frames[p.id] = fr
            continue
        failed = os.path.join(out, "logs", p.id + ".failed")
        if os.path.exists(failed):
            with open(failed) as f:
                rows.append(results.failed_row(p.id, p.label, p.overrides, json.load(f)["error"]))
    results.write_tables(out, rows, frames)
    results.write_figures(out, sim)
    return rows


def check_points(sim, sweep):
    """Every point's config checked by SIM before any runs: a bad one raises SweepError naming the point
    and (the config's own error) the key."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", prefix="we-sweep-points-", delete=False) as f:
        json.dump([{"point": p.label or p.id, "config": sweep.base or "", "set": [f"{k}={v}" for k, v in p.overrides]}
                   for p in sweep.points], f)
    try:
        r = subprocess.run([sim, "config", "check", "--each", f.name], capture_output=True, text=True)
    finally:
        os.remove(f.name)
    if r.returncode != 0:
        lines = r.stderr.strip().splitlines() or [f"exit code {r.returncode}"]
        raise SweepError(lines[-1].replace("warpengine-sim: error: ", "", 1) + "; nothing run")


def write_points(out, sweep, sim):
    data = [{"id": p.id, "label": p.label, "overrides": p.overrides, "command": [sim] + p.args} for p in sweep.points]
    tmp = os.path.join(out, f"points.json.partial-{os.getpid()}")
    with open(tmp, "w") as f:
        json.dump({"sweep": os.path.abspath(sweep.path), "name": sweep.name, "points": data}, f, indent=1)
    os.replace(tmp, os.path.join(out, "points.json"))


def emit_slurm(out, sweep, sim, keep_stale):
    """A Slurm job array: task K runs point K into OUT/runs/ID unless this build (or, keep_stale, any) finished it."""
    out_abs = os.path.abspath(out)
    # The build fields of manifest.json and of `build-info` are the same lines, so grep compares them.
    done = "exit 0" if keep_stale else (
        """build() { grep -E '^  "(git_revision|sim_hash)": ' "$@"; }\n"""
        """  [ "$(build "$run/manifest.json")" = "$("$sim" build-info | build)" ] && exit 0""")
    stale = ", nor one another build finished (--keep-stale)" if keep_stale else ""
    cases = []
    for i, p in enumerate(sweep.points):
        cases.append(f"  {i}) id={p.id}; args=({shlex.join(p.args)}) ;;")
    script = f"""#!/bin/bash
# Slurm job array of sweep '{sweep.name}' ({len(sweep.points)} points), written by scripts/sweep --emit slurm.
# Submit: sbatch {out_abs}/sweep.slurm   Then tabulate: scripts/sweep {os.path.abspath(sweep.path)} --out {out_abs}
# (a point this build finished is not run again{stale};
# several machines' folders: scripts/sweep ... --merge DIR...).
#SBATCH --job-name=we-{sweep.name}
#SBATCH --array=0-{len(sweep.points) - 1}
#SBATCH --cpus-per-task=1
#SBATCH --output={out_abs}/logs/slurm-%A_%a.log
set -euo pipefail
sim=${{WARPENGINE_SIM:-{sim}}}
case $SLURM_ARRAY_TASK_ID in
{chr(10).join(cases)}
  *) echo "no point $SLURM_ARRAY_TASK_ID" >&2; exit 2 ;;
esac
run="{out_abs}/runs/$id"
if [ -f "$run/manifest.json" ]; then
  {done}
fi
exec "$sim" "${{args[@]}}" -o "$run"
"""
    path = os.path.join(out, "sweep.slurm")
    with open(path + ".partial", "w") as f:
        f.write(script)
    os.chmod(path + ".partial", 0o755)
    os.replace(path + ".partial", path)
    return path


def merge(out, sweep, dirs):
    """Copies the finished run folders of other machines' result folders that OUT lacks."""
    ids = {p.id for p in sweep.points}
    copied = 0
    for d in dirs:
        runs = os.path.join(d, "runs")
        if not os.path.isdir(runs):
            raise SweepError(f"{d}: --merge: expected a sweep result folder (with runs/)")
        for name in sorted(os.listdir(runs)):
            src, dst = os.path.join(runs, name), os.path.join(out, "runs", name)
            if name in ids and results.finished(src) and not results.finished(dst):
                tmp = f"{dst}.partial-{os.getpid()}"
                shutil.rmtree(tmp, ignore_errors=True)
                shutil.copytree(src, tmp)
                os.replace(tmp, dst)
                copied += 1
    return copied


def main(argv):
    ap = argparse.ArgumentParser(prog="scripts/sweep", description=__doc__.split("\n")[0])
    ap.add_argument("sim")
    ap.add_argument("sweep")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out")
    ap.add_argument("--emit", choices=["slurm"])
    ap.add_argument("--merge", nargs="+", metavar="DIR")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--keep-stale", action="store_true",
                    help="keep points finished by another build (git revision or binary) instead of rerunning them")
    a = ap.parse_args(argv)
    if a.jobs < 1:
        ap.error("-j: expected a positive number of parallel runs")
    try:
        if not os.path.isfile(a.sweep):
            raise SweepError(f"{a.sweep}: sweep file: expected an existing file")
        sweep = Sweep(a.sweep, config_keys(a.sim), a.set)
        out = results.check_output(a.out or os.path.join(os.environ.get("WE_ROOT", "."), "results", sweep.name),
                                   "points.json", "sweep's result folder")
        if not a.merge:
            check_points(a.sim, sweep)
        for sub in ("runs", "logs"):
            os.makedirs(os.path.join(out, sub), exist_ok=True)
        write_points(out, sweep, a.sim)
        if a.emit == "slurm":
            print(f"sweep: {len(sweep.points)} points; job array: {emit_slurm(out, sweep, a.sim, a.keep_stale)}")
            return 0
        if a.merge:
            n = merge(out, sweep, a.merge)
            rows = tabulate(out, sweep.points, a.sim)
            missing = len(sweep.points) - sum(r["status"] == "ok" for r in rows)
            print(f"sweep: merged {n} run folders; {len(sweep.points) - missing}/{len(sweep.points)} points finished; "
                  f"results: {os.path.join(out, 'results.csv')}")
            return 0
        build = current_build(a.sim)
    except (SweepError, results.OutputRefused) as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return 2
    # A killed run's staging folder is removed by the next run into runs/ once its process is gone
    # (never here: a Slurm array's other tasks may be running into the same folder).
    done = {p.id for p in sweep.points if results.finished(os.path.join(out, "runs", p.id))}
    stale = {i for i in done if results.build_of(results.read_manifest(os.path.join(out, "runs", i))) != build}
    keep = done if a.keep_stale else done - stale
    todo = [p for p in sweep.points if p.id not in keep]
    skipped = len(keep)
    stale_note = (f"{len(stale)} finished by another build, {'kept (--keep-stale)' if a.keep_stale else 'rerun'}, "
                  if stale else "")
    print(f"sweep: {sweep.name}: {len(sweep.points)} points, {len(done - stale)} finished already, {stale_note}"
          f"{len(todo)} to run, {a.jobs} at a time; out: {out}", file=sys.stderr)
    runner = Runner(a.sim, out, a.jobs)
    signal.signal(signal.SIGTERM, runner.stop)
    signal.signal(signal.SIGINT, runner.stop)
    progress = Progress(len(sweep.points), skipped)
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for f in [pool.submit(runner.run_point, p, progress) for p in todo]:
            f.result()
    progress.end()
    rows = tabulate(out, sweep.points, a.sim)
    if runner.stopping:
        print("sweep: interrupted; finished points are kept, run again to resume", file=sys.stderr)
        return 130
    failed = [r for r in rows if r["status"] == "failed"]
    for r in failed:
        print(f"sweep: failed: {r['label']}: {r['error']}", file=sys.stderr)
    print(f"sweep: {len(rows) - len(failed)} finished, {len(failed)} failed; results: "
          f"{os.path.join(out, 'results.csv')}, {os.path.join(out, 'results.sqlite')}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
