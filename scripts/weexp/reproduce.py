"""scripts/paper: every experiment of the paper (configs/paper/*.yaml) in one resumable run, then REPORT.md.

    reproduce.py SIM [--quick] [-j N] [--only NAME...] [--out DIR] [--keep-stale] [--no-report] [--no-frames]

At the paper's size (each sweep file's `full`) into OUT (default results/full), or with --quick the
files as they are (scaled down to minutes; default results/quick). First the scene cache is filled, one
scene at a time, each job's time and disk measured; then every distinct simulation of every sweep runs
in one pool, the costliest first (expected costs: configs/paper/costs.json, measured by an earlier run),
under one progress line whose ETA weighs each run by its expected cost. Points of several sweeps with
the same resolved config (`config values` of the point's `config dump`: `--set nodes=4` and a config
file's `nodes: 4` are one) and the same run flags are one simulation, which is deterministic: it runs
for the first of them, and the others get a copy of its run folder (hard links where the file system
allows; logs/ID.log names the folder), or its failure. Points already finished by this build (with
--keep-stale, by any) are kept, and given to the others of their simulation, so a killed run resumes.
OUT/NAME is each sweep's result folder, as `scripts/sweep` writes it; OUT/costs.json and OUT/costs.md
what each sweep cost (wall time of its points, each simulation counted once, in the first sweep that
has it; the scene cache it needs); OUT/report/REPORT.md the report of them all; OUT/paper.json marks
the folder as this command's (another non-empty folder is refused).
"""
import argparse
import glob
import hashlib
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

from weexp import report, results, sweep as sweeprun
from weexp.sweepfile import Sweep, SweepError

MiB = 1 << 20


def fill_cache(sim, jobs):
    """Generates each (scene, scale, path, options) once, one at a time: {job: (seconds, bytes its
    images hold in the cache)}; `scene generate` prints the bytes."""
    cost = {}
    for i, job in enumerate(jobs, 1):
        name, scale, path, options = job
        args = [name, "--scale", scale, "-p", path, *options]
        t0 = time.monotonic()
        r = subprocess.run([sim, "scene", "generate"] + args, capture_output=True, text=True)
        m = re.search(r"([0-9.]+) MiB in the cache", r.stdout)
        if r.returncode != 0 or not m:
            lines = r.stderr.strip().splitlines() or [f"exit code {r.returncode}"]
            raise SweepError(f"scene generate {' '.join(args)}: {lines[-1]}")
        cost[job] = (time.monotonic() - t0, float(m.group(1)) * MiB)
        s, b = cost[job]
        with_options = f" with {' '.join(options[1::2])}" if options else ""
        print(f"paper: scene {i}/{len(jobs)}: {name} at scale {scale} along {path}{with_options}: {s:.1f} s, "
              f"{b / MiB:.0f} MiB in the cache", file=sys.stderr)
    return cost


def expected_costs(root, mode):
    """{(sweep, label): seconds} measured by an earlier run (configs/paper/costs.json), for the ETA."""
    path = os.path.join(root, "configs", "paper", "costs.json")
    if not os.path.isfile(path):
        return {}
    with open(path) as f:
        data = json.load(f).get(mode, {})
    return {(name, label): s for name, pts in data.get("points", {}).items() for label, s in pts.items()}


CONFIG_OPTIONS = ("--config", "-c", "--set", "--option")


def split_args(args):
    """A point's `run` arguments as (those that make its config: --config, --set, --option with their
    values; the others, its run's flags)."""
    config, flags, rest = [], [], iter(args[1:])  # args[0] is the subcommand, `run`
    for a in rest:
        if a in CONFIG_OPTIONS:
            config += [a, next(rest, "")]
        elif a.split("=", 1)[0] in CONFIG_OPTIONS:
            config.append(a)
        else:
            flags.append(a)
    return config, flags


def identities(sim, points, jobs):
    """{(sweep, point id): a hash of the point's resolved config and run flags}: points with one are the
    same simulation, which is deterministic, so one run serves them all. The config is `config values`
    of the point's `config dump`, not the dump itself, whose comments name where each value came from:
    `--set nodes=4` and a config file's `nodes: 4` are one config."""
    def error(r, what):
        return SweepError(f"{sim} {what}: {(r.stderr.strip().splitlines() or ['exit code ' + str(r.returncode)])[-1]}")

    if not points:
        return {}
    with tempfile.TemporaryDirectory(prefix="we-paper-configs-") as tmp:
        def dump(i):
            r = subprocess.run([sim, "config", "dump"] + split_args(points[i][1].args)[0], capture_output=True,
                               text=True)
            if r.returncode != 0:
                raise error(r, "config dump")
            path = os.path.join(tmp, f"{i}.yaml")
            with open(path, "w") as f:
                f.write(r.stdout)
            return path

        with ThreadPoolExecutor(max_workers=jobs) as pool:
            files = list(pool.map(dump, range(len(points))))
        r = subprocess.run([sim, "config", "values"] + files, capture_output=True, text=True)
    if r.returncode != 0:
        raise error(r, "config values")
    out = {}
    for (name, p), line in zip(points, r.stdout.splitlines()):
        ident = {"config": json.loads(line), "flags": split_args(p.args)[1]}
        out[(name, p.id)] = hashlib.sha256(json.dumps(ident, sort_keys=True).encode()).hexdigest()
    return out


def link_or_copy(src, dst):
    try:
        os.link(src, dst)
    except OSError:  # another file system, or one without hard links
        shutil.copy2(src, dst)


def copy_run(src, dst):
    """The run folder SRC at DST too, put in place whole by one rename (replacing another build's folder
    there), its files hard links where the file system allows: a run folder is never written in place,
    so the copies of a full run cost next to no disk."""
    tmp = f"{dst}.partial-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    shutil.copytree(src, tmp, copy_function=link_or_copy)
    shutil.rmtree(dst, ignore_errors=True)
    os.replace(tmp, dst)


def fail_point(out, p, failure, why, progress):
    """Point p of the sweep folder OUT failed without a run of its own: logs/ID.log says why, and
    logs/ID.failed holds the failure as the runner writes it."""
    shutil.rmtree(os.path.join(out, "runs", p.id), ignore_errors=True)  # another build's: no result of this one
    with open(os.path.join(out, "logs", p.id + ".log"), "w") as f:
        f.write(why + "\n")
    with open(os.path.join(out, "logs", p.id + ".failed"), "w") as f:
        json.dump(failure, f)
    progress.update(started=1, failed=1, label=f"{p.label}: {failure['error']}", weight=0.0)


def share(src_out, src, out, p, ok, progress):
    """Point p of the sweep folder OUT gets the outcome of src, the same simulation's point in SRC_OUT:
    a copy of its run folder when it finished (ok), else its failure. Either costs next to nothing,
    so its ETA weight is 0."""
    src_dir = os.path.join(src_out, "runs", src.id)
    if not ok:
        with open(os.path.join(src_out, "logs", src.id + ".failed")) as f:
            failure = json.load(f)
        fail_point(out, p, failure, f"the same simulation as {src_dir}, which failed: see "
                   f"{os.path.join(src_out, 'logs', src.id + '.log')}", progress)
        return
    failed_path = os.path.join(out, "logs", p.id + ".failed")
    if os.path.exists(failed_path):
        os.remove(failed_path)
    try:
        copy_run(src_dir, os.path.join(out, "runs", p.id))
    except OSError as e:  # the disk full: this point fails, the rest go on
        fail_point(out, p, {"exit_code": -1, "error": f"copying {src_dir}: {e.strerror or e}"},
                   f"the same simulation as {src_dir}; its copy failed: {e}", progress)
        return
    with open(os.path.join(out, "logs", p.id + ".log"), "w") as f:
        f.write(f"the same simulation as {src_dir} (the same resolved config and flags): "
                "not run again, its run folder copied here\n")
    progress.update(started=1, finished=1, label=f"{p.label}, copied from {os.path.basename(src_out)}", weight=0.0)


def point_wall(out, p):
    m = results.read_manifest(os.path.join(out, "runs", p.id))
    return m.get("wall_time_s") if m else None


def write_costs(root_out, mode, sweeps, outs, jobs, cache_cost, ident):
    """OUT/costs.json (the form configs/paper/costs.json takes) and OUT/costs.md, a table a sweep. Every
    point's wall time is its run's (a point that shares another's simulation has its manifest), but
    each simulation counts once in the seconds summed: in the first sweep that has it."""
    data = {"points": {}, "sweeps": {}}
    rows, counted = [], set()
    for sw in sweeps:
        walls = {p.label: point_wall(outs[sw.name], p) for p in sw.points}
        data["points"][sw.name] = {k: v for k, v in walls.items() if v is not None}
        need = jobs[sw.name]
        disk = sum(cache_cost[j][1] for j in need if j in cache_cost)
        gen = sum(cache_cost[j][0] for j in need if j in cache_cost)
        done = [v for v in walls.values() if v is not None]
        runs = []
        for p in sw.points:
            if walls[p.label] is not None and ident[(sw.name, p.id)] not in counted:
                counted.add(ident[(sw.name, p.id)])
                runs.append(walls[p.label])
        data["sweeps"][sw.name] = {"points": len(sw.points), "finished": len(done), "point_seconds": sum(runs),
                                   "shared_points": len(done) - len(runs), "scene_jobs": [list(j[:3]) + list(j[3]) for j in need],
                                   "cache_bytes": disk, "cache_seconds": gen}
        rows.append(f"| `{sw.name}` | {len(done)}/{len(sw.points)} | {len(done) - len(runs)} | {sum(runs):.0f} | "
                    f"{max(done) if done else 0:.0f} | {len(need)} | {gen:.0f} | {disk / MiB:.0f} |")
    tmp = os.path.join(root_out, "costs.json.partial")
    with open(tmp, "w") as f:
        json.dump({mode: data}, f, indent=1, sort_keys=True)
    os.replace(tmp, os.path.join(root_out, "costs.json"))
    md = ("| sweep | points finished | of them an earlier sweep's simulation | seconds of its points (sum; each "
          "simulation once) | longest point, s | scene jobs | their generation, s (near 0: cached before) | "
          "their cache, MiB |\n|---|---|---|---|---|---|---|---|\n"
          + "\n".join(rows) + "\n")
    tmp = os.path.join(root_out, "costs.md.partial")
    with open(tmp, "w") as f:
        f.write(md)
    os.replace(tmp, os.path.join(root_out, "costs.md"))


def main(argv):
    ap = argparse.ArgumentParser(prog="scripts/paper", description=__doc__.split("\n")[0])
    ap.add_argument("sim")
    ap.add_argument("--quick", action="store_true", help="the sweep files as they are (minutes), not the paper's size")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--only", nargs="+", metavar="NAME", help="only these sweeps (configs/paper/NAME.yaml)")
    ap.add_argument("--out")
    ap.add_argument("--no-report", action="store_true")
    ap.add_argument("--keep-stale", action="store_true",
                    help="keep points finished by another build (git revision or binary) instead of rerunning them")
    ap.add_argument("--no-frames", action="store_true", help="the report without rendered frames")
    a = ap.parse_args(argv)
    if a.jobs < 1:
        ap.error("-j: expected a positive number of parallel runs")
    root = os.environ.get("WE_ROOT", ".")
    mode = "quick" if a.quick else "full"
    files = sorted(glob.glob(os.path.join(root, "configs", "paper", "*.yaml")))
    names = {os.path.splitext(os.path.basename(f))[0]: f for f in files}
    for n in a.only or []:
        if n not in names:
            print(f"paper: error: --only {n}: expected one of {', '.join(names)}", file=sys.stderr)
            return 2
    try:
        keys = sweeprun.config_keys(a.sim)
        sweeps = [Sweep(names[n], keys, full=not a.quick) for n in names if not a.only or n in a.only]
        root_out = results.check_output(a.out or os.path.join(root, "results", mode), "paper.json",
                                        "paper's result folder")
        outs = {}
        for sw in sweeps:
            outs[sw.name] = results.check_output(os.path.join(root_out, sw.name), "points.json", "sweep's result folder")
            sweeprun.check_points(a.sim, sw)
        os.makedirs(root_out, exist_ok=True)
        tmp = os.path.join(root_out, "paper.json.partial")
        with open(tmp, "w") as f:  # the marker that makes OUT this command's, before anything else is written
            json.dump({"mode": mode, "sweeps": [sw.name for sw in sweeps]}, f)
        os.replace(tmp, os.path.join(root_out, "paper.json"))
        for sw in sweeps:
            for sub in ("runs", "logs"):
                os.makedirs(os.path.join(outs[sw.name], sub), exist_ok=True)
            sweeprun.write_points(outs[sw.name], sw, a.sim)
        build = sweeprun.current_build(a.sim)
        points = [(sw.name, p) for sw in sweeps for p in sw.points]
        ident = identities(a.sim, points, a.jobs)
        jobs = {sw.name: sweeprun.scene_jobs(a.sim, sw) for sw in sweeps}
        distinct = list(dict.fromkeys(j for sw in sweeps for j in jobs[sw.name]))
        cache_cost = fill_cache(a.sim, distinct)
    except (SweepError, results.OutputRefused) as e:
        print(f"paper: error: {e}", file=sys.stderr)
        return 2
    known = expected_costs(root, mode)
    fallback = statistics.median(known.values()) if known else 1.0
    groups = {}  # a simulation's points, in sweep then point order
    for n, p in points:
        groups.setdefault(ident[(n, p.id)], []).append((n, p))
    keep = {sw.name: sweeprun.kept_points(outs[sw.name], sw.points, build, a.keep_stale)[2] for sw in sweeps}
    todo, skipped, skipped_w, copies = [], 0, 0.0, 0
    for members in groups.values():
        # The group's weight is one run's expected cost: its copies cost next to nothing.
        w = next((known[(n, p.label)] for n, p in members if (n, p.label) in known), fallback)
        done = [(n, p) for n, p in members if p.id in keep[n]]
        rest = [(n, p) for n, p in members if p.id not in keep[n]]
        skipped += len(done)
        skipped_w += w if done else 0.0
        if rest:  # copied from a point that finished it, or from the first point's run
            todo.append((0.0 if done else w, done[0] if done else None, rest))
            copies += len(rest) - (0 if done else 1)
    todo.sort(key=lambda t: -t[0])  # the costliest first: the pool ends with short points, not one long one
    total = len(points)
    print(f"paper: {len(sweeps)} sweeps at {'quick' if a.quick else 'the paper'}'s size, {total} points, "
          f"{len(groups)} distinct simulations, {skipped} finished already, "
          f"{sum(source is None for _, source, _ in todo)} to run and {copies} to copy from a run of the same "
          f"simulation, {a.jobs} at a time; out: {root_out}", file=sys.stderr)
    runners = {sw.name: sweeprun.Runner(a.sim, outs[sw.name], a.jobs) for sw in sweeps}

    def stop(*_):
        for r in runners.values():
            r.stop()

    def simulate(w, source, members):
        """One simulation for its points: the first one's run (unless source, a point that finished it
        already), then its outcome for the others."""
        ok = True
        if source is None:
            source, members = members[0], members[1:]
            ok = runners[source[0]].run_point(source[1], progress, w)
        for n, p in members:
            if ok is None or runners[n].stopping:
                return
            share(outs[source[0]], source[1], outs[n], p, ok, progress)

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    progress = sweeprun.Progress(total, skipped, skipped_w + sum(w for w, _, _ in todo), skipped_w)
    t0 = time.monotonic()
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for f in [pool.submit(simulate, *t) for t in todo]:
            f.result()
    progress.end()
    pool_seconds = time.monotonic() - t0
    failed = 0
    for sw in sweeps:
        rows = sweeprun.tabulate(outs[sw.name], sw.points, a.sim)
        failed += sum(r["status"] == "failed" for r in rows)
    write_costs(root_out, mode, sweeps, outs, jobs, cache_cost, ident)
    if any(r.stopping for r in runners.values()):
        print("paper: interrupted; finished points are kept, run again to resume", file=sys.stderr)
        return 130
    print(f"paper: points took {pool_seconds:.0f} s wall; {failed} failed; costs: "
          f"{os.path.join(root_out, 'costs.md')}", file=sys.stderr)
    if not a.no_report:
        rargs = [outs[sw.name] for sw in sweeps] + ["--out", os.path.join(root_out, "report")]
        rargs += ["--no-frames"] if a.no_frames else ["--sim", a.sim]
        rc = report.main(rargs)
        if rc:
            return rc
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
