"""scripts/paper: every experiment of the paper (configs/paper/*.yaml) in one resumable run, then REPORT.md.

    reproduce.py SIM [--quick] [-j N] [--only NAME...] [--out DIR] [--keep-stale] [--no-report] [--no-frames]

At the paper's size (each sweep file's `full`) into OUT (default results/full), or with --quick the
files as they are (scaled down to minutes; default results/quick). First the scene cache is filled, one
scene at a time, each job's time and disk measured; then every point of every sweep runs in one
pool, the costliest first (expected costs: configs/paper/costs.json, measured by an earlier run),
under one progress line whose ETA weighs each point by its expected cost. Points already finished
by this build (with --keep-stale, by any) are kept, so a killed run resumes. OUT/NAME is each sweep's result folder, as
`scripts/sweep` writes it; OUT/costs.json and OUT/costs.md what each sweep cost (wall time of its
points, the scene cache it needs); OUT/report/REPORT.md the report of them all; OUT/paper.json
marks the folder as this command's (another non-empty folder is refused).
"""
import argparse
import glob
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

from weexp import report, results, sweep as sweeprun
from weexp.sweepfile import Sweep, SweepError

MiB = 1 << 20


def fill_cache(sim, jobs):
    """Generates each (scene, scale, path) once, one at a time: {job: (seconds, bytes its images hold
    in the cache)}; `scene generate` prints the bytes."""
    cost = {}
    for i, (name, scale, path) in enumerate(jobs, 1):
        t0 = time.monotonic()
        r = subprocess.run([sim, "scene", "generate", name, "--scale", scale, "-p", path], capture_output=True, text=True)
        m = re.search(r"([0-9.]+) MiB in the cache", r.stdout)
        if r.returncode != 0 or not m:
            lines = r.stderr.strip().splitlines() or [f"exit code {r.returncode}"]
            raise SweepError(f"scene generate {name} --scale {scale} -p {path}: {lines[-1]}")
        cost[(name, scale, path)] = (time.monotonic() - t0, float(m.group(1)) * MiB)
        s, b = cost[(name, scale, path)]
        print(f"paper: scene {i}/{len(jobs)}: {name} at scale {scale} along {path}: {s:.1f} s, "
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


def point_wall(out, p):
    m = results.read_manifest(os.path.join(out, "runs", p.id))
    return m.get("wall_time_s") if m else None


def write_costs(root_out, mode, sweeps, outs, jobs, cache_cost):
    """OUT/costs.json (the form configs/paper/costs.json takes) and OUT/costs.md, a table a sweep."""
    data = {"points": {}, "sweeps": {}}
    rows = []
    for sw in sweeps:
        walls = {p.label: point_wall(outs[sw.name], p) for p in sw.points}
        data["points"][sw.name] = {k: v for k, v in walls.items() if v is not None}
        need = jobs[sw.name]
        disk = sum(cache_cost[j][1] for j in need if j in cache_cost)
        gen = sum(cache_cost[j][0] for j in need if j in cache_cost)
        done = [v for v in walls.values() if v is not None]
        data["sweeps"][sw.name] = {"points": len(sw.points), "finished": len(done), "point_seconds": sum(done),
                                   "scene_jobs": [list(j) for j in need], "cache_bytes": disk,
                                   "cache_seconds": gen}
        rows.append(f"| `{sw.name}` | {len(done)}/{len(sw.points)} | {sum(done):.0f} | "
                    f"{max(done) if done else 0:.0f} | {len(need)} | {gen:.0f} | {disk / MiB:.0f} |")
    tmp = os.path.join(root_out, "costs.json.partial")
    with open(tmp, "w") as f:
        json.dump({mode: data}, f, indent=1, sort_keys=True)
    os.replace(tmp, os.path.join(root_out, "costs.json"))
    md = ("| sweep | points finished | seconds of points (sum) | longest point, s | scene jobs | "
          "their generation, s (near 0: cached before) | their cache, MiB |\n|---|---|---|---|---|---|---|\n"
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
        jobs = {sw.name: sweeprun.scene_jobs(a.sim, sw) for sw in sweeps}
        distinct = list(dict.fromkeys(j for sw in sweeps for j in jobs[sw.name]))
        cache_cost = fill_cache(a.sim, distinct)
    except (SweepError, results.OutputRefused) as e:
        print(f"paper: error: {e}", file=sys.stderr)
        return 2
    known = expected_costs(root, mode)
    fallback = statistics.median(known.values()) if known else 1.0
    todo, skipped, skipped_w = [], 0, 0.0
    runners = {sw.name: sweeprun.Runner(a.sim, outs[sw.name], a.jobs) for sw in sweeps}
    for sw in sweeps:
        keep = sweeprun.kept_points(outs[sw.name], sw.points, build, a.keep_stale)[2]
        for p in sw.points:
            w = known.get((sw.name, p.label), fallback)
            if p.id in keep:
                skipped, skipped_w = skipped + 1, skipped_w + w
            else:
                todo.append((w, sw.name, p))
    todo.sort(key=lambda t: -t[0])  # the costliest first: the pool ends with short points, not one long one
    total = sum(len(sw.points) for sw in sweeps)
    print(f"paper: {len(sweeps)} sweeps at {'quick' if a.quick else 'the paper'}'s size, {total} points, "
          f"{skipped} finished already, {len(todo)} to run, {a.jobs} at a time; out: {root_out}", file=sys.stderr)

    def stop(*_):
        for r in runners.values():
            r.stop()

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    progress = sweeprun.Progress(total, skipped, skipped_w + sum(w for w, _, _ in todo), skipped_w)
    t0 = time.monotonic()
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for f in [pool.submit(runners[n].run_point, p, progress, w) for w, n, p in todo]:
            f.result()
    progress.end()
    pool_seconds = time.monotonic() - t0
    failed = 0
    for sw in sweeps:
        rows = sweeprun.tabulate(outs[sw.name], sw.points, a.sim)
        failed += sum(r["status"] == "failed" for r in rows)
    write_costs(root_out, mode, sweeps, outs, jobs, cache_cost)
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
