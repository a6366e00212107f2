"""scripts/sweep: runs a sweep file's points with warpengine-sim, resumably, and tabulates them.

    sweep.py SIM SWEEP.yaml [-j N] [--full] [--out DIR] [--set KEY=VALUE...] [--keep-stale] [--merge DIR...]
             [--emit slurm [--time T] [--mem M] [--cpus-per-task N] [--max-running N] [--partition P]
              [--account A] [--sbatch OPTION...] [--submit-dir DIR]]

--full runs the sweep file's `full` points (the paper's size) into OUT (default results/full/NAME).
OUT (default results/NAME) holds runs/ID (each point's run folder), logs/ID.log, logs/ID.failed,
points.json (every point: id, label, overrides, command), results.csv and results.sqlite. A point
finished by another build (its manifest's git_revision or sim_hash is not SIM's) is run again,
unless --keep-stale.
"""
import argparse
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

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
    """One status line on stderr: done, failed, running, elapsed time and ETA. A point's weight (its
    expected cost; 1 each by default) is what the ETA counts: the time so far over the weight done."""

    def __init__(self, total, skipped, total_weight=None, skipped_weight=None):
        self.total, self.done, self.failed, self.running = total, skipped, 0, 0
        self.total_weight = total if total_weight is None else total_weight
        self.weight_done = skipped if skipped_weight is None else skipped_weight
        self.start, self.ran_weight = time.monotonic(), 0.0
        self.tty = sys.stderr.isatty()
        self.lock = threading.Lock()

    def update(self, started=0, finished=0, failed=0, label="", weight=1.0):
        with self.lock:
            self.running += started - finished - failed
            self.done += finished
            self.failed += failed
            if finished or failed:
                self.weight_done += weight
                self.ran_weight += weight
            el = time.monotonic() - self.start
            left = max(0.0, self.total_weight - self.weight_done)
            eta = f"{el / self.ran_weight * left:.0f} s" if self.ran_weight else "?"
            width = 30
            n = int(self.weight_done * width / max(1e-9, self.total_weight)) if self.total_weight else width
            bar = "#" * min(width, n) + "-" * (width - min(width, n))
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

    def run_point(self, p, progress, weight=1.0):
        """Runs point p into OUT/runs/ID: True when it finished, False when it failed (logs/ID.failed), None
        when stopped (what its folder holds then is no result of this call's)."""
        if self.stopping:
            return None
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
            return None
        run_dir = os.path.join(self.out, "runs", p.id)
        if rc == 0 and results.finished(run_dir):
            progress.update(finished=1, label=p.label, weight=weight)
            return True
        # A folder still there is another build's (a rerun stale point): not this build's result.
        shutil.rmtree(run_dir, ignore_errors=True)
        with open(log_path) as f:
            lines = [l.strip() for l in f.read().replace("\r", "\n").splitlines() if l.strip()]
        reason = lines[-1] if lines else f"exit code {rc}"
        with open(failed_path, "w") as f:
            json.dump({"exit_code": rc, "error": reason}, f)
        progress.update(failed=1, label=f"{p.label}: {reason}", weight=weight)
        return False

    def stop(self, *_):
        self.stopping = True
        with self.lock:
            for proc in self.live:
                proc.terminate()


def tabulate(out, points, sim):
    rows, frames, per_point = [], {}, {"nodes": {}, "links": {}}
    done = [p for p in points if results.finished(os.path.join(out, "runs", p.id))]
    columns = results.config_columns(sim, [os.path.join(out, "runs", p.id) for p in done])
    for p in points:
        run_dir = os.path.join(out, "runs", p.id)
        if run_dir in columns:
            row, fr = results.point_row(p.id, p.label, run_dir, columns[run_dir])
            rows.append(row)
            frames[p.id] = fr
            for table in per_point:
                per_point[table][p.id] = results.read_frames(run_dir, results.ROW_TABLES[table])
            continue
        failed = os.path.join(out, "logs", p.id + ".failed")
        if os.path.exists(failed):
            with open(failed) as f:
                rows.append(results.failed_row(p.id, p.label, p.overrides, json.load(f)["error"]))
    results.write_tables(out, rows, frames, per_point)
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


def kept_points(out, points, build, keep_stale):
    """The ids of the points finished in OUT, of those another build finished, and of those not to
    run again: this build's, or with keep_stale every finished one."""
    done = {p.id for p in points if results.finished(os.path.join(out, "runs", p.id))}
    stale = {i for i in done if results.build_of(results.read_manifest(os.path.join(out, "runs", i))) != build}
    return done, stale, done if keep_stale else done - stale


def default_out(sweep):
    """results/NAME, or results/full/NAME for a sweep's full points, in the checkout."""
    return os.path.join(os.environ.get("WE_ROOT", "."), "results", *(["full"] if sweep.full else []), sweep.name)


def write_points(out, sweep, sim):
    data = [{"id": p.id, "label": p.label, "overrides": p.overrides, "command": [sim] + p.args} for p in sweep.points]
    tmp = os.path.join(out, f"points.json.partial-{os.getpid()}")
    with open(tmp, "w") as f:
        json.dump({"sweep": os.path.abspath(sweep.path), "name": sweep.name, "points": data}, f, indent=1)
    os.replace(tmp, os.path.join(out, "points.json"))


SLURM_WORD = re.compile(r"^[A-Za-z0-9_.,:+@%=/-]+$")
SLURM_TIME = re.compile(r"^(\d+-)?\d+(:\d+){0,2}$")
SLURM_MEM = re.compile(r"^\d+[KMGT]?$")


def slurm_options(a):
    """The #SBATCH options of --emit slurm's arguments; SweepError for a malformed one."""
    def check(flag, value, pattern, expected):
        if value is not None and not pattern.match(value):
            raise SweepError(f"{flag} {value!r}: expected {expected}")
        return value
    opts = []
    for flag, value, pattern, expected in (
            ("--time", a.time, SLURM_TIME, "Slurm's time limit: MINUTES, H:MM:SS or D-HH:MM"),
            ("--mem", a.mem, SLURM_MEM, "memory a task: a whole number with K, M, G or T (Slurm's --mem)"),
            ("--partition", a.partition, SLURM_WORD, "a partition name"),
            ("--account", a.account, SLURM_WORD, "an account name")):
        if check(flag, value, pattern, expected) is not None:
            opts.append(f"{flag}={value}")
    if a.cpus_per_task < 1:
        raise SweepError(f"--cpus-per-task {a.cpus_per_task}: expected a positive number of CPUs a task")
    opts.append(f"--cpus-per-task={a.cpus_per_task}")
    for extra in a.sbatch:
        if not extra.startswith("-") or any(c.isspace() for c in extra):
            raise SweepError(f"--sbatch {extra!r}: expected one sbatch option without spaces, e.g. --sbatch=--qos=long")
        opts.append(extra)
    if a.max_running is not None and a.max_running < 1:
        raise SweepError(f"--max-running {a.max_running}: expected a positive number of tasks at a time")
    return opts


def scene_jobs(sim, sweep):
    """The distinct (scene.name, scene.scale, scene.path, scene.options as `scene generate` arguments) of
    the sweep's points: what fills the scene cache."""
    r = subprocess.run([sim, "config", "dump"] + (["--config", sweep.base] if sweep.base else []),
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SweepError(f"{sim} config dump: {(r.stderr.strip().splitlines() or ['exit code ' + str(r.returncode)])[-1]}")
    base = (yaml.safe_load(r.stdout) or {}).get("scene", {})
    out = []
    for p in sweep.points:
        o = dict(p.overrides)
        options = dict(base.get("options") or {})
        options.update({k[len("scene.options."):]: v for k, v in o.items() if k.startswith("scene.options.")})
        s = tuple(str(o.get(f"scene.{k}", base.get(k))) for k in ("name", "scale", "path"))
        s += (tuple(a for k, v in sorted(options.items()) for a in ("--option", f"{k}={v}")),)
        if s not in out:
            out.append(s)
    return out


def emit_slurm(out, sweep, sim, keep_stale, a):
    """OUT/sweep.slurm: `sbatch OUT/sweep.slurm` from the submit folder fills the scene cache, then submits
    the job array (task K runs point K unless this build, or with keep_stale any, finished it) and the
    merge after it. Paths inside the submit folder are relative to it."""
    opts = slurm_options(a)
    submit = os.path.abspath(a.submit_dir or os.getcwd())
    if not os.path.isdir(submit):
        raise SweepError(f"--submit-dir {a.submit_dir}: expected an existing folder (the one sbatch runs from)")

    def rel(path):
        p = os.path.abspath(path)
        return os.path.relpath(p, submit) if p == submit or p.startswith(submit.rstrip(os.sep) + os.sep) else p

    root = os.environ.get("WE_ROOT") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    n = len(sweep.points)
    array = f"0-{n - 1}" + (f"%{a.max_running}" if a.max_running else "")
    # The build fields of manifest.json and of `build-info` are the same lines, so grep compares them.
    done = "exit 0" if keep_stale else (
        """build() { grep -E '^  "(git_revision|sim_hash)": ' "$@"; }\n"""
        """    [ "$(build "$run/manifest.json")" = "$("$sim" build-info | build)" ] && exit 0""")
    stale = ", nor one another build finished (--keep-stale)" if keep_stale else ""
    cases = []
    for i, p in enumerate(sweep.points):
        args = [rel(x) if sweep.base and x == sweep.base else x for x in p.args]
        threads = "" if any(k == "sim.threads" for k, _ in p.overrides) else ' --set "sim.threads=$threads"'
        cases.append(f"    {i}) id={p.id}; args=({shlex.join(args)}{threads}) ;;")
    scenes = "\n".join(f"    \"$sim\" scene generate {shlex.join([name, '--scale', scale, '-p', path, *options])}"
                       for name, scale, path, options in scene_jobs(sim, sweep))
    q = lambda path: shlex.quote(rel(path))
    # The merge names the same points: the same --full and --set as this call.
    again = "".join(" " + shlex.quote(x) for x in (["--full"] if sweep.full else []) + [f"--set={s}" for s in a.set])
    sbatch = "\n".join(f"#SBATCH {o}" for o in opts)
    script = f"""#!/bin/bash
# Slurm job array of sweep '{sweep.name}' ({n} points), written by scripts/sweep --emit slurm.
#
#   cd {submit} && sbatch {q(out)}/sweep.slurm
#
# Paths are relative to that folder, the submit folder (or WE_SUBMIT_DIR=FOLDER at submission);
# outside Slurm, to the current folder.
# This job fills the scene cache once (every scene the points use), then submits the array, a
# task a point ({array}: at most {a.max_running or 'all'} at a time), and after it the merge, which
# tabulates {q(out)}/results.csv and results.sqlite; their job ids go to {q(out)}/logs/slurm-jobs.
# A task skips a point this build finished{stale}; a task killed (its time limit)
# leaves no staging folder: submit again to run what did not finish. Each point runs with
# sim.threads = the task's CPUs (SLURM_CPUS_PER_TASK), unless the sweep sets sim.threads.
# At submission: WARPENGINE_SIM=PATH runs that simulator, WARPENGINE_CACHE=FOLDER the scene cache
# (default ~/.cache/warpengine-sim; on a file system every node sees). Stages by hand:
# `bash sweep.slurm scenes-only`, `SLURM_ARRAY_TASK_ID=K bash sweep.slurm point`, `bash sweep.slurm merge`.
#SBATCH --job-name=we-{sweep.name}
{sbatch}
#SBATCH --output={rel(out)}/logs/slurm-%j.log
set -euo pipefail
cd "${{WE_SUBMIT_DIR:-${{SLURM_SUBMIT_DIR:-.}}}}"
out={q(out)}
sim=${{WARPENGINE_SIM:-{q(sim)}}}
threads=${{SLURM_CPUS_PER_TASK:-1}}
if [ ! -f "$out/points.json" ]; then
  echo "sweep.slurm: $PWD/$out/points.json: not found: submit from the folder the paths are relative to" \\
    "({submit} when written) or set WE_SUBMIT_DIR=FOLDER" >&2
  exit 2
fi
stage=${{1:-scenes}}
case $stage in
  scenes|scenes-only)
{scenes}
    [ "$stage" = scenes-only ] && exit 0
    if ! command -v sbatch >/dev/null; then
      echo "sweep.slurm: no sbatch on $(hostname): submit the rest from the submit folder:" >&2
      echo "  sbatch --array={array} $out/sweep.slurm point; then sbatch --dependency=afterany:ARRAY_JOB_ID $out/sweep.slurm merge" >&2
      exit 1
    fi
    points=$(sbatch --parsable --job-name=we-{sweep.name}-points --array={array} \\
      --output="$out/logs/slurm-%A_%a.log" "$out/sweep.slurm" point)
    merge=$(sbatch --parsable --job-name=we-{sweep.name}-merge --dependency="afterany:${{points%%;*}}" \\
      --output="$out/logs/slurm-%j.log" "$out/sweep.slurm" merge)
    echo "scenes ${{SLURM_JOB_ID:-none}} points ${{points%%;*}} merge ${{merge%%;*}}" > "$out/logs/slurm-jobs"
    echo "sweep.slurm: scene cache filled; submitted the array (job ${{points%%;*}}) and the merge (job ${{merge%%;*}})"
    exit 0 ;;
  point) ;;
  merge)
    WARPENGINE_SIM=$sim exec {q(os.path.join(root, "scripts", "sweep"))} {q(sweep.path)}{again} --out "$out" --merge "$out" ;;
  *) echo "sweep.slurm: stage '$stage': expected scenes, scenes-only, point or merge" >&2; exit 2 ;;
esac
case ${{SLURM_ARRAY_TASK_ID:?the point stage is a job array task}} in
{chr(10).join(cases)}
    *) echo "sweep.slurm: no point $SLURM_ARRAY_TASK_ID (0 to {n - 1})" >&2; exit 2 ;;
esac
run="$out/runs/$id"
if [ -f "$run/manifest.json" ]; then
    {done}
fi
# In the background, so that a SIGTERM (Slurm's at a time limit or scancel, sent to every process of
# the job) reaches this shell at once: the simulator, signalled too, removes its staging folder and
# ends. Forwarded only to a simulator still running 2 s later (this shell alone was signalled): a
# second SIGTERM could end it before its cleanup. What a SIGKILL left is removed here.
"$sim" "${{args[@]}}" -o "$run" &
pid=$!
signalled=0
trap 'signalled=1; echo "sweep.slurm: point $id: signalled (a time limit or scancel)" >&2' TERM INT HUP
rc=0
wait "$pid" || rc=$?
if [ "$signalled" = 1 ]; then  # the wait was cut short: the simulator's own status next
  for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
  kill -TERM "$pid" 2>/dev/null || true
  rc=0
  wait "$pid" || rc=$?
fi
rm -rf -- "$run.partial-$pid" "$run.partial-$pid.owner"
[ "$rc" = 0 ] || echo "sweep.slurm: point $id: exit code $rc, not finished; submit again to rerun it" >&2
exit "$rc"
"""
    path = os.path.join(out, "sweep.slurm")
    with open(path + ".partial", "w") as f:
        f.write(script)
    os.chmod(path + ".partial", 0o755)
    os.replace(path + ".partial", path)
    return path, submit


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
    ap.add_argument("--full", action="store_true", help="the sweep file's full points (the paper's size)")
    ap.add_argument("--emit", choices=["slurm"])
    ap.add_argument("--merge", nargs="+", metavar="DIR")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--keep-stale", action="store_true",
                    help="keep points finished by another build (git revision or binary) instead of rerunning them")
    slurm = ap.add_argument_group("--emit slurm")
    slurm.add_argument("--time", help="each job's time limit (sbatch --time: MINUTES, H:MM:SS, D-HH:MM)")
    slurm.add_argument("--mem", help="each job's memory (sbatch --mem: 4G)")
    slurm.add_argument("--cpus-per-task", type=int, default=1, help="CPUs a point (sim.threads); default 1")
    slurm.add_argument("--max-running", type=int, metavar="N", help="at most N points at a time (the array's %%N)")
    slurm.add_argument("--partition")
    slurm.add_argument("--account")
    slurm.add_argument("--sbatch", action="append", default=[], metavar="OPTION",
                       help="another #SBATCH option (repeatable): --sbatch=--qos=long")
    slurm.add_argument("--submit-dir", metavar="DIR",
                       help="the folder sbatch runs from; the script's paths inside it are relative (default: here)")
    a = ap.parse_args(argv)
    if a.jobs < 1:
        ap.error("-j: expected a positive number of parallel runs")
    given = [f for f, v in (("--time", a.time), ("--mem", a.mem), ("--cpus-per-task", a.cpus_per_task != 1),
                            ("--max-running", a.max_running), ("--partition", a.partition), ("--account", a.account),
                            ("--sbatch", a.sbatch), ("--submit-dir", a.submit_dir)) if v]
    if given and a.emit != "slurm":
        ap.error(f"{given[0]}: only with --emit slurm")
    try:
        if a.emit == "slurm":
            slurm_options(a)  # a bad option before anything is written
        if not os.path.isfile(a.sweep):
            raise SweepError(f"{a.sweep}: sweep file: expected an existing file")
        sweep = Sweep(a.sweep, config_keys(a.sim), a.set, full=a.full)
        out = results.check_output(a.out or default_out(sweep), "points.json", "sweep's result folder")
        if not a.merge:
            check_points(a.sim, sweep)
        for sub in ("runs", "logs"):
            os.makedirs(os.path.join(out, sub), exist_ok=True)
        write_points(out, sweep, a.sim)
        if a.emit == "slurm":
            path, submit = emit_slurm(out, sweep, a.sim, a.keep_stale, a)
            shown = os.path.relpath(path, submit) if path.startswith(submit.rstrip(os.sep) + os.sep) else path
            print(f"sweep: {len(sweep.points)} points; job array: {path}\n"
                  f"submit: cd {shlex.quote(submit)} && sbatch {shlex.quote(shown)}")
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
    done, stale, keep = kept_points(out, sweep.points, build, a.keep_stale)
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
