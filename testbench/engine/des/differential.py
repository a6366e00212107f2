#!/usr/bin/env python3
"""The differential test: the SystemC engine against des.py on random cases.

    python3 differential.py --engine PATH_TO_BINARY --seed S --count N [--keep DIR]

Writes N cases (cases.py; case i of seed S is the same as cases.py writes),
runs `PATH_TO_BINARY CASE.yaml` and des.simulate on each in a pool of two
processes, and compares every frame's end and every node's finish: more than
1 ps apart is a mismatch.  Prints one summary line, then the first few
mismatches and failures; exits 1 on any mismatch or failure, 0 otherwise.
Cases go to a temporary folder, removed unless --keep names a folder to
write them to instead.
"""

import argparse
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import cases  # noqa: E402
import des  # noqa: E402

TOLERANCE_PS = 1
SHOWN = 5  # mismatches and failures listed in full
ENGINE_TIMEOUT_S = 300

_FRAME = re.compile(r"^frame (\d+) end (-?\d+)$")
_NODE = re.compile(r"^node (\d+) finish (-?\d+)$")


def parse_output(text):
    """The output format -> [{"frame", "end_ps", "finish_ps"}]; ValueError if malformed."""
    frames = []
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        m = _FRAME.match(line)
        if m:
            frames.append({"frame": int(m.group(1)), "end_ps": int(m.group(2)), "finish_ps": []})
            continue
        m = _NODE.match(line)
        if m and frames and int(m.group(1)) == len(frames[-1]["finish_ps"]):
            frames[-1]["finish_ps"].append(int(m.group(2)))
            continue
        raise ValueError("line %d not understood: %r" % (number, line))
    return frames


def compare(ours, theirs):
    """(figures compared as (frames, nodes), largest difference, differing figures)."""
    diffs = []
    largest = 0
    nodes = 0
    if len(ours) != len(theirs):
        diffs.append("frames: des %d, engine %d" % (len(ours), len(theirs)))
    for a, b in zip(ours, theirs):
        f = a["frame"]
        if a["frame"] != b["frame"]:
            diffs.append("frame numbered %d by des, %d by the engine" % (a["frame"], b["frame"]))
        d = abs(a["end_ps"] - b["end_ps"])
        largest = max(largest, d)
        if d > TOLERANCE_PS:
            diffs.append("frame %d end: des %d, engine %d (%+d ps)" % (f, a["end_ps"], b["end_ps"], b["end_ps"] - a["end_ps"]))
        if len(a["finish_ps"]) != len(b["finish_ps"]):
            diffs.append("frame %d nodes: des %d, engine %d" % (f, len(a["finish_ps"]), len(b["finish_ps"])))
        for n, (x, y) in enumerate(zip(a["finish_ps"], b["finish_ps"])):
            nodes += 1
            d = abs(x - y)
            largest = max(largest, d)
            if d > TOLERANCE_PS:
                diffs.append("frame %d node %d finish: des %d, engine %d (%+d ps)" % (f, n, x, y, y - x))
    return (min(len(ours), len(theirs)), nodes), largest, diffs


def run_one(job):
    """One case in a worker: {"path", "failure" or None, "frames", "nodes", "largest", "diffs"}."""
    engine, path = job
    result = {"path": path, "failure": None, "frames": 0, "nodes": 0, "largest": 0, "diffs": []}
    try:
        ours = des.simulate(des.load_case(path))
    except Exception as e:
        result["failure"] = "des.py failed: %s: %s" % (type(e).__name__, e)
        return result
    try:
        env = dict(os.environ, SC_COPYRIGHT_MESSAGE="DISABLE")  # SystemC's banner, not the engine's output
        proc = subprocess.run([engine, path], capture_output=True, text=True, timeout=ENGINE_TIMEOUT_S, env=env)
    except subprocess.TimeoutExpired:
        result["failure"] = "engine timed out after %d s" % ENGINE_TIMEOUT_S
        return result
    except OSError as e:
        result["failure"] = "engine did not start: %s" % e
        return result
    if proc.returncode != 0:
        tail = proc.stderr.strip().splitlines()[-3:]
        result["failure"] = "engine exit %d%s" % (proc.returncode, (": " + " / ".join(tail)) if tail else "")
        return result
    try:
        theirs = parse_output(proc.stdout)
    except ValueError as e:
        result["failure"] = "engine output: %s" % e
        return result
    (result["frames"], result["nodes"]), result["largest"], result["diffs"] = compare(ours, theirs)
    return result


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--engine", required=True, help="the C++ program: ENGINE CASE.yaml prints the output format")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--count", type=int, required=True)
    ap.add_argument("--keep", metavar="DIR", help="write the cases here and keep them")
    a = ap.parse_args(argv)

    engine = os.path.abspath(a.engine) if os.sep in a.engine else a.engine
    if a.keep:
        folder = a.keep
        os.makedirs(folder, exist_ok=True)
    else:
        folder = tempfile.mkdtemp(prefix="des-cases-")
    try:
        paths = []
        for i in range(a.count):
            path = os.path.join(folder, "case_%04d.yaml" % i)
            cases.write_case(path, cases.make_case(cases.case_rng(a.seed, i), i), i)
            paths.append(path)
        with multiprocessing.Pool(2) as pool:
            results = pool.map(run_one, [(engine, p) for p in paths], chunksize=4)
    finally:
        if not a.keep:
            shutil.rmtree(folder, ignore_errors=True)

    failures = [r for r in results if r["failure"]]
    mismatched = [r for r in results if r["diffs"]]
    frames = sum(r["frames"] for r in results)
    nodes = sum(r["nodes"] for r in results)
    figures = sum(len(r["diffs"]) for r in results)
    largest = max([r["largest"] for r in results] or [0])
    print("cases %d, frames %d, nodes %d compared, mismatches %d (in %d cases), failures %d, largest difference %d ps"
          % (len(results), frames, nodes, figures, len(mismatched), len(failures), largest))
    where = "" if a.keep else " (removed: --keep DIR, or cases.py --seed %d, writes it again)" % a.seed
    for r in mismatched[:SHOWN]:
        print("mismatch: %s%s" % (r["path"], where))
        for d in r["diffs"][:8]:
            print("  " + d)
        if len(r["diffs"]) > 8:
            print("  ... %d more" % (len(r["diffs"]) - 8))
    for r in failures[:SHOWN]:
        print("failure: %s%s: %s" % (r["path"], where, r["failure"]))
    return 1 if failures or mismatched else 0


if __name__ == "__main__":
    sys.exit(main())
