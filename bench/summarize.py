#!/usr/bin/env python3
"""Writes summary.json and summary.md of one scripts/bench results folder (its only argument).

Every number comes from that folder's files: bench_ibrw.json and bench_scenes.json (Google Benchmark),
runs/<case>.measure.json (wall time and peak resident memory measured around the process) and
runs/<case>/{manifest,summary}.json (the run's own figures), peer/peer.json (bench_peer: the golden
renderer against llvmpipe, frame for frame), golden/peer.json (bench_peer --golden-only: the golden
renderer alone on the whole runs' frames), and the committed bench/callgrind.md. Targets are the project's performance goals; a figure whose
measurement is missing is reported as not measured, never estimated.
"""
import csv
import json
import os
import statistics
import sys

res = sys.argv[1]


def load(*parts):
    path = os.path.join(res, *parts)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


machine = load("machine.json") or {}
quick = bool(machine.get("quick"))

# --- Google Benchmark results: per run_name, the iterations' counters; median, min, max. --------------


def bench_runs(doc):
    runs = {}
    for b in (doc or {}).get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        runs.setdefault(b.get("run_name", b["name"]), []).append(b)
    return runs


ibrw = load("bench_ibrw.json")
scenes = load("bench_scenes.json")
ibrw_runs = bench_runs(ibrw)
scene_runs = bench_runs(scenes)
TO_S = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def stat(runs, name, key):
    """Median, min, max and count of a counter (or 'real_time_s') over a benchmark's repetitions."""
    rs = runs.get(name)
    if not rs:
        return None
    if key == "real_time_s":
        vals = [r["real_time"] * TO_S[r.get("time_unit", "ns")] for r in rs]
    else:
        vals = [r[key] for r in rs if key in r]
    if not vals:
        return None
    return {"median": statistics.median(vals), "min": min(vals), "max": max(vals), "count": len(vals)}


# --- Whole runs. -------------------------------------------------------------------------------------

STARTUPS = {"predicted": "startup", "counts": "startup-counts", "image": "startup-image"}  # 1-frame runs by detail
CASES = list(STARTUPS.values()) + [f"{f}-{d}" for f in ("analytic", "lt", "at") for d in ("predicted", "counts", "image")] + [
    "long-lt-image", "hdtv-lt-image", "hdtv32-startup", "hdtv32-at-counts"]
runs = {}
for name in CASES:
    meas = load("runs", name + ".measure.json")
    man = load("runs", name, "manifest.json")
    summ = load("runs", name, "summary.json")
    if not (meas and man and summ) or meas.get("rc") != 0:
        continue
    args = open(os.path.join(res, "runs", name + ".args")).read().strip()
    frames = summ["frames"]
    runs[name] = {
        "args": args,
        "fidelity": summ.get("fidelity"),
        "detail": summ.get("detail"),
        "frames": frames,
        "wall_time_s": man["wall_time_s"],
        "wall_s_per_frame": man["wall_time_s"] / frames,
        "process_wall_s": meas["wall_s"],
        "peak_rss_MiB": meas["peak_rss_MiB"],
        "sustained_fps_paper": summ.get("sustained_fps_paper"),
        "sustained_fps_modeled": summ.get("sustained_fps_modeled"),
        "worst_frame_bottleneck": summ.get("worst_frame_bottleneck"),
        "mean_overlap": summ.get("mean_overlap"),
        "mean_n": summ.get("mean_n"),
        "mean_selected_tiles": summ.get("mean_selected_tiles"),
    }
for name, r in runs.items():
    # A frame beyond the start-up: (the run - the 1-frame run of its detail at VGA) / (frames - 1), so
    # opening the scene and loading the cell's images (pixels too at counts and image) are left out,
    # as the golden renderer's loading and preparing are.
    first = runs.get(STARTUPS.get(r["detail"], ""), {}).get("wall_time_s")
    if name not in STARTUPS.values() and not name.startswith("hdtv") and first is not None and r["frames"] > 1:
        r["beyond_startup_s_per_frame"] = max(r["wall_time_s"] - first, 0.0) / (r["frames"] - 1)

# --- Figures and targets. ----------------------------------------------------------------------------

figures = []


def figure(name, value, unit, target=None, op=None, bound=None, note=None, judge=True):
    """One figure; with op ('>=', '<=', '<') and bound, whether it meets its target (None: not judged)."""
    met = None
    if value is not None and op is not None and judge:
        met = {"≥": value >= bound, "≤": value <= bound, "<": value < bound}[op]
    figures.append({"figure": name, "value": value, "unit": unit,
                    "target": f"{op} {target if target is not None else bound}" if op else None,
                    "met": met, "note": note})


def ratio(num, den, key="wall_s_per_frame"):
    a, b = runs.get(num, {}).get(key), runs.get(den, {}).get(key)
    return a / b if a is not None and b else None


def note_beyond(num, den):
    r = ratio(num, den, "beyond_startup_s_per_frame")
    return None if r is None else f"beyond start-up: {r:.2f}x"


rast1 = stat(ibrw_runs, "BM_Rasterize/real_time/threads:1", "subsamples/s")
rast2 = stat(ibrw_runs, "BM_Rasterize/real_time/threads:2", "subsamples/s")
n_bench = stat(ibrw_runs, "BM_Rasterize/real_time/threads:1", "n")
figure("forward rasterization, 1 thread (median)", rast1 and rast1["median"] / 1e6, "M subsamples/s a core",
       op="≥", bound=300, note=n_bench and f"n = {n_bench['median']:.2f} subsamples a sample")
figure("forward rasterization, 2 threads over 1", rast1 and rast2 and rast2["median"] / rast1["median"], "x",
       op="≥", bound=1.8,
       note=rast2 and f"medians; 2 threads: {rast2['median'] / 1e6:.0f} M subsamples/s in all "
                      f"(min {rast2['min'] / 1e6:.0f}, max {rast2['max'] / 1e6:.0f}): both cores, so the "
                      f"machine's other load shows here first")
peer = load("peer", "peer.json")
peer_frames = (peer or {}).get("frames", [])
peer_mode = next((m for m in ("x2", "msaa4") if peer_frames and f"ratio_{m}" in peer_frames[0]), None)
if peer_mode:
    ratios = [f[f"ratio_{peer_mode}"] for f in peer_frames]
    cpu_ratios = [f[f"ratio_{peer_mode}_cpu"] for f in peer_frames]
    psnrs = [f[f"psnr_{peer_mode}_db"] for f in peer_frames]
    peer_judged = not quick and float(peer.get("scale", 0)) == 1.0
    figure(f"golden renderer's time over llvmpipe's ({peer_mode}), worst of {len(ratios)} frames", max(ratios),
           "x (wall time a frame)", target="1/6 = 0.167", op="≤", bound=1 / 6, judge=peer_judged,
           note=f"frame for frame: {', '.join(f'{r:.3f}' for r in ratios)} (golden {1 / max(ratios):.2f}x to "
                f"{1 / min(ratios):.2f}x faster); CPU time: {', '.join(f'{r:.3f}' for r in cpu_ratios)}; "
                f"PSNR llvmpipe against golden {min(psnrs):.1f} to {max(psnrs):.1f} dB; "
                f"scene.scale {peer.get('scale')}" + ("" if peer_judged else ", not the target's case: not judged"))
else:
    figure("golden renderer's time over llvmpipe's", None, "x (wall time a frame)", target="1/6 = 0.167", op="≤",
           bound=1 / 6, note="not measured: bench_peer did not run (--no-peer, or no OpenGL/EGL packages)")
# The golden renderer alone on the whole runs' frames (bench_peer --golden-only): its mean wall time a
# frame, against each image run's wall time a frame beyond start-up (the golden renderer's reference
# images are loaded and prepared untimed, as the whole runs' start-up is subtracted).
golden = load("golden", "peer.json")
golden_frames = (golden or {}).get("frames", [])
golden_s = statistics.mean(f["golden_s"] for f in golden_frames) if golden_frames else None
for fid, bound in (("lt", 1.2), ("at", 1.3)):
    run_s = runs.get(f"{fid}-image", {}).get("beyond_startup_s_per_frame")
    measured = golden_s is not None and run_s is not None
    figure(f"{fid} + image over the golden renderer", run_s / golden_s if measured else None,
           "x (wall time a frame)", op="≤", bound=bound,
           note=(f"{fid} + image {run_s:.3f} s a frame beyond start-up, golden renderer {golden_s:.3f} s a frame "
                 f"(mean of {len(golden_frames)} frames, the same frames, median of {golden.get('repeat')} after a "
                 f"warm-up); SystemC engine alone (over analytic + image): "
                 f"{ratio(f'{fid}-image', 'analytic-image', 'beyond_startup_s_per_frame') or float('nan'):.2f}x")
           if measured else "not measured: needs the whole runs and bench_peer (scripts/bench without --no-peer)")
# The SystemC engine's own time a frame: a run's wall time a frame beyond start-up over analytic's at
# the predicted detail (the same host work, no kernel), and at's per tile job (nodes.csv's tiles).
def engine_s(fid):
    a, b = (runs.get(n, {}).get("beyond_startup_s_per_frame") for n in (f"{fid}-predicted", "analytic-predicted"))
    return a - b if a is not None and b is not None else None


def tile_jobs_per_frame(name):
    path = os.path.join(res, "runs", name, "nodes.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return sum(int(r["tiles"]) for r in rows) / runs[name]["frames"] if rows and name in runs else None


lt_engine, at_engine, jobs = engine_s("lt"), engine_s("at"), tile_jobs_per_frame("at-predicted")
resolved = lt_engine is not None and at_engine is not None and lt_engine > 0 and at_engine > 0
engine_note = (f"engine time a frame beyond start-up (over analytic + predicted): lt {lt_engine * 1e3:.1f} ms, "
               f"at {at_engine * 1e3:.1f} ms; differences of whole-run times, so noisy on a loaded machine"
               + ("" if resolved else ": not resolved (one is not above the noise), not judged")
               if lt_engine is not None and at_engine is not None else "not measured: needs the predicted runs")
figure("lt's engine time over at's: at / lt", at_engine / lt_engine if resolved else None, "x", op="≥", bound=1.5,
       note=engine_note)
at_resolved = at_engine is not None and at_engine > 0
figure("at's SystemC engine, a tile job", at_engine / jobs * 1e6 if at_resolved and jobs else None, "us", op="≤",
       bound=2, note=(f"{jobs:.0f} tile jobs a frame (at + predicted, nodes.csv)" if jobs else "")
       + ("" if at_resolved else "; at's engine time not above the noise: not judged"))
figure("analytic + predicted speed-up over lt + image", ratio("lt-image", "analytic-predicted"),
       "x (wall time a frame)", op="≥", bound=50, note=note_beyond("lt-image", "analytic-predicted"))
for f in ("analytic", "lt", "at"):
    figure(f"counts speed-up over image, at {f}", ratio(f"{f}-image", f"{f}-counts"), "x (wall time a frame)",
           op="≥", bound=5, note=note_beyond(f"{f}-image", f"{f}-counts"))
long_run = runs.get("long-lt-image")
figure("town, VGA, 4 nodes, typ at lt + image: wall time", long_run and long_run["wall_time_s"], "s",
       op="<", bound=120,
       judge=bool(long_run and long_run["frames"] == 300 and float(machine.get("scale", 0)) == 1.0),
       note=(f"{long_run['frames']} frames at scale {machine.get('scale')}" + (
           "" if long_run["frames"] == 300 and float(machine.get("scale", 0)) == 1.0
           else "; not the target's case (300 frames, scale 1): not judged")) if long_run
       else "not measured: run scripts/bench --long")
hdtv = runs.get("hdtv-lt-image")
figure("town at HDTV, lt + image: peak resident memory", hdtv and hdtv["peak_rss_MiB"], "MiB", op="<", bound=4096,
       judge=bool(hdtv) and not quick,
       note=(f"{hdtv['frames']} frames, scene.scale {machine.get('scale')} (the VGA-rate cache)"
             + ("; --quick: not judged" if quick else "")) if hdtv else "not measured: run scripts/bench --long")
hdtv32, hdtv32_first = runs.get("hdtv32-at-counts"), runs.get("hdtv32-startup")
hdtv32_frame = ((hdtv32["wall_time_s"] - hdtv32_first["wall_time_s"]) / (hdtv32["frames"] - 1)
                if hdtv32 and hdtv32_first and hdtv32["frames"] > 1 else None)
hdtv32_note = (f"{hdtv32['frames']} frames against 1, scene.scale {machine.get('scale')}; sustained "
               f"{hdtv32['sustained_fps_modeled']:.1f} fps modeled, {hdtv32['sustained_fps_paper']:.1f} the paper's way "
               f"(the paper: 38 fps); worst frame's bottleneck {hdtv32['worst_frame_bottleneck']}") if hdtv32 else (
    "not measured: run scripts/bench --long")
figure("town at HDTV, oc, 32 nodes, greedy, at + counts: a frame beyond start-up", hdtv32_frame, "s", op="<",
       bound=1, judge=bool(hdtv32) and not quick, note=hdtv32_note + ("; --quick: not judged" if quick else ""))
figure("town at HDTV, oc, 32 nodes, greedy, at + counts: peak resident memory", hdtv32 and hdtv32["peak_rss_MiB"],
       "MiB", op="<", bound=4096, judge=bool(hdtv32) and not quick,
       note=None if hdtv32 else "not measured: run scripts/bench --long")
sweep = load("runs", "efficiency-sweep.measure.json")
figure("the paper's efficiency sweep at full size (9 points, whole paths): wall time",
       sweep and sweep.get("rc") == 0 and sweep["wall_s"], "s", op="<", bound=600,
       judge=bool(sweep) and not quick and float(machine.get("scale", 0)) == 1.0,
       note=(f"scene.scale {machine.get('scale')}, its scenes cached first (untimed), points a core each"
             + ("; --quick: not judged" if quick else "")) if sweep else "not measured: run scripts/bench --long")
# The committed instruction counts (scripts/bench --callgrind): read, not measured by this run.
callgrind_md = os.path.join(os.path.dirname(os.path.abspath(__file__)), "callgrind.md")
callgrind = {}
if os.path.exists(callgrind_md):
    for line in open(callgrind_md):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 8 and cells[0] in ("warp", "count", "rasterize"):
            callgrind[cells[0]] = (cells[5], cells[6])
figure("callgrind instructions: warp a sample, count a sample, rasterize a subsample",
       " / ".join(callgrind[k][i] for k, i in (("warp", 0), ("count", 0), ("rasterize", 1))) if len(callgrind) == 3
       else None, "instructions", note="from the committed bench/callgrind.md (scripts/bench --callgrind), not this "
                                       "run: lower is better, a rise is a regression")

# --- Tables. -----------------------------------------------------------------------------------------


def fmt(v, digits=3):
    if v is None:
        return "not measured"
    if isinstance(v, str):
        return v
    a = abs(v)
    if a >= 1000:
        return f"{v:,.0f}"
    if a >= 100:
        return f"{v:.0f}" if digits <= 3 else f"{v:.1f}"
    if a >= 10:
        return f"{v:.1f}"
    if a >= 1:
        return f"{v:.2f}"
    return f"{v:.3g}"


KERNELS = [
    ("BM_Rasterize", "forward rasterization, SIMD (tiles warped beforehand)", [("subsamples/s", 1e6, "M subsamples/s"),
                                                                         ("samples/s", 1e6, "M samples/s")]),
    ("BM_RasterizeReference", "forward rasterization, scalar reference", [("subsamples/s", 1e6, "M subsamples/s")]),
    ("BM_Box", "tile box of a precomputed frustum", [("samples/s", 1e6, "M samples/s")]),
    ("BM_WarpAndRasterize", "warp and forward rasterization (a region's bin)", [("subsamples/s", 1e6, "M subsamples/s"),
                                                                               ("samples/s", 1e6, "M samples/s")]),
    ("BM_Warp", "warp alone (footprint, quad setup)", [("samples/s", 1e6, "M samples/s")]),
    ("BM_Count", "count-only warp (footprint and counts, no quad setup)", [("samples/s", 1e6, "M samples/s")]),
    ("BM_Reconstruct", "reconstruction of a 128x128 region", [("pixels/s", 1e6, "M pixels/s")]),
]
kernel_rows = []
for bm, what, keys in KERNELS:
    for threads in (1, 2):
        name = f"{bm}/real_time/threads:{threads}"
        for key, div, unit in keys:
            s = stat(ibrw_runs, name, key)
            if s is None:
                continue
            kernel_rows.append({"benchmark": name, "what": what, "threads": threads, "unit": unit,
                                "median": s["median"] / div, "min": s["min"] / div, "max": s["max"] / div,
                                "repetitions": s["count"]})

SCENE = [
    ("BM_FaceWriteRead/0/real_time", "write one 1024x1024 face (EXR)", None),
    ("BM_FaceWriteRead/1/real_time", "write and read back one face", None),
    ("BM_TownCellRayCast/100/iterations:1/real_time", "ray cast the town's first cell, scale 1 (48 faces)", "rays/s"),
    ("BM_TownCellRayCast/25/iterations:1/real_time", "ray cast the town's first cell, scale 0.25", "rays/s"),
    ("BM_TownCellGenerate/100/iterations:1/real_time", "generate the first cell, scale 1, into a fresh cache", "rays/s"),
]
scene_rows = []
for name, what, rate in SCENE:
    t = stat(scene_runs, name, "real_time_s")
    if t is None:
        continue
    row = {"benchmark": name, "what": what, "time_s": t["median"]}
    if rate:
        r = stat(scene_runs, name, rate)
        row["M_rays_per_s"] = r and r["median"] / 1e6
    scene_rows.append(row)

summary = {"machine": machine, "figures": figures, "kernels": kernel_rows, "scenes": scene_rows, "runs": runs,
           "peer": peer}
with open(os.path.join(res, "summary.json"), "w") as f:
    json.dump(summary, f, indent=2)

# --- summary.md. ------------------------------------------------------------------------------------

md = []
mode = "--quick" if quick else "full"
md.append(f"# warpengine-sim benchmarks, {machine.get('stamp')} ({mode}{', --long' if machine.get('long') else ''})")
md.append("")
md.append(f"git {machine.get('git_revision')}{' (uncommitted changes in the tree)' if machine.get('git_dirty') else ''}; "
          f"{machine.get('host')}: {machine.get('cores')} cores, {machine.get('cpu')}; "
          f"load average {machine.get('load_start')} at the start, {machine.get('load_end')} at the end. "
          f"Kernel benchmarks: median of {machine.get('repetitions')} repetitions. Whole runs: the town along typ, "
          f"VGA, 4 nodes, scene.scale {machine.get('scale')}, {machine.get('frames')} frames, sim.trace=false, --no-truth.")
md.append("")
md.append("## Targets")
md.append("")
md.append("| figure | measured | unit | target | met | note |")
md.append("|---|---|---|---|---|---|")
for fg in figures:
    met = {True: "yes", False: "**no**", None: "-"}[fg["met"]]
    md.append(f"| {fg['figure']} | {fmt(fg['value'])} | {fg['unit']} | {fg['target'] or '-'} | {met} | {fg['note'] or ''} |")
judged = [fg for fg in figures if fg["met"] is not None]
md.append("")
unmeasured = sum(fg["value"] is None for fg in figures)
md.append(f"{sum(fg['met'] for fg in judged)} of {len(judged)} judged targets met; "
          f"{unmeasured} figure{'' if unmeasured == 1 else 's'} not measured by this run.")
md.append("")
md.append("## Kernels (bench_ibrw)")
md.append("")
md.append("| benchmark | threads | median | min | max | unit |")
md.append("|---|---|---|---|---|---|")
for k in kernel_rows:
    md.append(f"| {k['what']} | {k['threads']} | {fmt(k['median'])} | {fmt(k['min'])} | {fmt(k['max'])} | {k['unit']} |")
md.append("")
md.append("Rates of 2 threads are totals over both threads.")
md.append("")
md.append("## Scene generation (bench_scenes, once each)")
md.append("")
md.append("| benchmark | time (s) | M rays/s |")
md.append("|---|---|---|")
for s in scene_rows:
    md.append(f"| {s['what']} | {fmt(s['time_s'])} | {fmt(s.get('M_rays_per_s')) if 'M_rays_per_s' in s else '-'} |")
md.append("")
if peer_mode:
    md.append(f"## Golden renderer against llvmpipe (bench_peer, {peer_mode})")
    md.append("")
    md.append(f"{peer['scene']} along {peer['path']} at {peer['width']}x{peer['height']}, scene.scale {peer['scale']}; "
              f"the golden renderer on {peer['golden_threads']} threads, {peer['renderer']} with LP_NUM_THREADS="
              f"{peer['LP_NUM_THREADS'] or 'unset'} and GLIBC_TUNABLES={peer['GLIBC_TUNABLES'] or 'unset'}; median of "
              f"{peer['repeat']} timed renders a frame after a warm-up. Wall: the render call to its image (llvmpipe: "
              "through glFinish); CPU: the process's user + system time meanwhile, every thread. ratio = golden / "
              "llvmpipe (target ≤ 0.167). page faults: llvmpipe's minor page faults a frame (memory touched afresh). "
              "prepare: CPU time of preparing the cell's images for the golden renderer (every tile's frustum), once a "
              "cell and untimed in the frames, as llvmpipe's meshes are built once an image. PSNR, SSIM: llvmpipe's image against the golden "
              "renderer's. tiles: selected by the golden renderer / drawn by llvmpipe.")
    md.append("")
    md.append("| frame | golden wall (ms) | llvmpipe wall (ms) | ratio wall | golden CPU (ms) | llvmpipe CPU (ms) "
              "| ratio CPU | page faults | prepare (ms) | PSNR (dB) | SSIM | tiles | llvmpipe triangles |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for f in peer_frames:
        m = peer_mode
        md.append(f"| {f['frame']} | {fmt(1e3 * f['golden_s'])} | {fmt(1e3 * f[f'llvmpipe_{m}_s'])} | "
                  f"{f[f'ratio_{m}']:.3f} | {fmt(1e3 * f['golden_cpu_s'])} | {fmt(1e3 * f[f'llvmpipe_{m}_cpu_s'])} | "
                  f"{f[f'ratio_{m}_cpu']:.3f} | {f[f'llvmpipe_{m}_page_faults']:.0f} | {fmt(1e3 * f['prepare_cpu_s'])} | "
                  f"{f[f'psnr_{m}_db']:.2f} | {f[f'ssim_{m}']:.4f} | "
                  f"{f['golden_primitives']} / {f['peer_tiles']} | {f['peer_triangles']:,} |")
    md.append("")
md.append("## Whole runs (warpengine-sim run)")
md.append("")
md.append("Wall time from the run's manifest.json (wall_time_s), a frame = wall time / summary.json frames; "
          "a frame beyond start-up = (wall time - the 1-frame run's of the same detail: startup, startup-counts, "
          "startup-image) / (frames - 1), so opening the scene and loading the cell's images (at counts and image "
          "their pixels too) are left out. Peak memory: the process's maximum resident set.")
md.append("")
md.append("| case | frames | wall (s) | s a frame | s a frame beyond start-up | peak (MiB) | sustained fps (paper) "
          "| sustained fps (modeled) | mean overlap | mean n |")
md.append("|---|---|---|---|---|---|---|---|---|---|")
for name, r in runs.items():
    md.append(f"| {name} | {r['frames']} | {fmt(r['wall_time_s'])} | {fmt(r['wall_s_per_frame'])} | "
              f"{fmt(r['beyond_startup_s_per_frame']) if 'beyond_startup_s_per_frame' in r else '-'} | {fmt(r['peak_rss_MiB'])} | "
              f"{fmt(r['sustained_fps_paper'])} | {fmt(r['sustained_fps_modeled'])} | {fmt(r['mean_overlap'])} | "
              f"{fmt(r['mean_n'])} |")
missing = [c for c in CASES[:12] if c not in runs]
if missing:
    md.append("")
    md.append("Missing (failed or not run): " + ", ".join(missing))
md.append("")
with open(os.path.join(res, "summary.md"), "w") as f:
    f.write("\n".join(md))
