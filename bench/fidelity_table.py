#!/usr/bin/env python3
"""Speed against accuracy of lt and analytic against at, on the paper's case and contended ones.

python3 bench/fidelity_table.py SIM [OUT]: runs each case below at at, lt and analytic (scene.scale
0.5, 10 frames, counts detail, no trace) with the simulator SIM (the release build's, for wall
times: build/release/testbench/warpengine-sim) into OUT (a new folder; default a temporary one) and
prints a Markdown table: at's mean frame time, each fidelity's frame-time error against at (mean and
max over the frames, |t - t_at| / t_at, %) and each run's wall time (s, start-up included, one run:
run it on an idle machine and quote it with the machine's load).
"""
import csv
import os
import subprocess
import sys
import tempfile
import time

BASE = ["--set", "sim.trace=false", "--set", "sim.detail=counts", "--set", "sim.frames=10", "--set", "scene.scale=0.5"]
CASES = {
    "town, static, 8 Gb/s (the paper's)": [],
    "town, ring 0.25 Gb/s, depth 2": ["--set", "ring.bandwidth=0.25 Gb/s", "--set", "ring.buffer_depth=2"],
    "town, greedy allocation": ["--set", "host.allocation=greedy"],
    "town, warp reads, 1 chip": ["--set", "tile_cache.warp_reads=true"],
    "helicopter, vfc": ["--set", "scene.name=helicopter", "--set", "host.mode=vfc"],
    "room": ["--set", "scene.name=room"],
}
FIDELITIES = ["at", "lt", "analytic"]


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    sim = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else tempfile.mkdtemp(prefix="fidelity-table-")
    if os.path.exists(out) and os.listdir(out):
        sys.exit(f"{out}: exists and is not empty; expected a new folder")
    print("| case | at mean frame | lt error mean / max | analytic error mean / max | wall at / lt / analytic |")
    print("|---|---|---|---|---|")
    for i, (name, extra) in enumerate(CASES.items()):
        times, wall = {}, {}
        for f in FIDELITIES:
            run = os.path.join(out, f"case{i}", f)
            t = time.monotonic()
            r = subprocess.run([sim, "run", *BASE, *extra, "--set", "sim.fidelity=" + f, "-o", run],
                               capture_output=True, text=True)
            wall[f] = time.monotonic() - t
            if r.returncode:
                sys.exit(f"{name} at {f}: {r.stderr.strip().splitlines()[-1]}")
            with open(os.path.join(run, "stats.csv"), newline="") as s:
                times[f] = [float(x["frame_time_ms"]) for x in csv.DictReader(s)]
        at = times["at"]
        cells = [name, f"{sum(at) / len(at):.2f} ms"]
        for f in ("lt", "analytic"):
            e = [abs(a - b) / b * 100 for a, b in zip(times[f], at)]
            cells.append(f"{sum(e) / len(e):.2f} / {max(e):.2f} %")
        cells.append(" / ".join(f"{wall[f]:.2f}" for f in FIDELITIES) + " s")
        print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
