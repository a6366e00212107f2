#!/usr/bin/env python3
"""Callgrind instruction counts of the IBRW kernels, per sample and per subsample.

    python3 bench/callgrind.py BENCH_IBRW OUT.md

Runs bench_ibrw under valgrind's callgrind once a kernel, collecting only inside that kernel's
function (--toggle-collect), on one iteration of its benchmark at one thread, and divides the
instructions by what the kernel processed over the whole process (bench_ibrw's "tally" lines: the
benchmark's setup calls count too, as they are collected too). Writes OUT.md atomically. Valgrind
emulates no AVX-512 and cannot run libhwy.so's start-up (RDTSCP), so BENCH_IBRW is the callgrind
preset's: the SIMD rasterizer and the SIMD warp (footprint, quad decision and setup) compiled for
Highway's AVX2 target alone, statically dispatched; instruction counts are deterministic for a
given build, which is what makes them regression figures.
"""
import os
import re
import subprocess
import sys
import tempfile

# kernel, benchmark filter, function to collect in (callgrind wildcard on the demangled name), what it is.
# Toggles nest: a function the wildcard matches, called inside one it matched, turns collection off
# until it returns, so a kernel's helpers must not match (TileRasterizer::simd_warp_footprint, not
# warp_...).
KERNELS = [
    ("box", "BM_Box", "we::ibrw::frustum_box*", "tile box of a precomputed frustum (per reference-image sample)"),
    ("warp", "BM_Warp/", "we::ibrw::TileRasterizer::warp*", "tile warp and quad setup"),
    ("count", "BM_Count/", "we::ibrw::TileRasterizer::count*", "tile warp and counts only, no quad setup (`counts` detail)"),
    ("rasterize", "BM_Rasterize/", "we::ibrw::TileRasterizer::rasterize(*", "forward rasterization, SIMD path"),
    ("rasterize_reference", "BM_RasterizeReference/", "we::ibrw::TileRasterizer::rasterize_reference*",
     "forward rasterization, scalar reference"),
    ("reconstruct", "BM_Reconstruct", "we::ibrw::RegionReconstructor::reconstruct*",
     "reconstruction of the 128x128 region the tiles fill"),
]


def die(msg):
    print(f"callgrind.py: {msg}", file=sys.stderr)
    sys.exit(2)


def run(bench, kernel, bfilter, fn, tmp):
    out = os.path.join(tmp, f"{kernel}.callgrind")
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", f"--toggle-collect={fn}",
           bench, f"--benchmark_filter={bfilter}.*threads:1", "--benchmark_min_time=0.000001"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        die(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    tallies = {}
    for line in p.stderr.splitlines():
        m = re.match(r"tally (\S+) (\d+) (\d+) (\d+)$", line)
        if m:
            tallies[m.group(1)] = tuple(int(m.group(i)) for i in (2, 3, 4))
    m = re.search(r"Collected : (\d+)", p.stderr)
    if not m or kernel not in tallies:
        die(f"no instruction total or tally for {kernel} in valgrind's output")
    return int(m.group(1)), tallies[kernel], tallies


def main():
    if len(sys.argv) != 3:
        die("usage: callgrind.py BENCH_IBRW OUT.md")
    bench, out_md = sys.argv[1], sys.argv[2]
    if not os.access(bench, os.X_OK):
        die(f"{bench}: not an executable")
    version = subprocess.run(["valgrind", "--version"], capture_output=True, text=True).stdout.strip()
    rev = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True).stdout.strip()
    rows = []
    n_bench = None
    with tempfile.TemporaryDirectory() as tmp:
        for kernel, bfilter, fn, what in KERNELS:
            ir, (samples, subsamples, pixels), tallies = run(bench, kernel, bfilter, fn, tmp)
            warp = tallies.get("warp")
            if warp and warp[0]:
                n_bench = warp[1] / warp[0]
            rows.append((kernel, what, ir, samples, subsamples, pixels))
    lines = [
        "# Callgrind instruction counts of the IBRW kernels",
        "",
        "Made by `scripts/bench --callgrind` (`bench/callgrind.py`); do not edit by hand. Instructions",
        "(callgrind's Ir) executed inside each kernel's function, over every call in one run of its",
        "benchmark (`testbench/ibrw/bench_ibrw.cpp`, one thread, setup included), divided by what those",
        "calls processed. A sample is a reference-image sample, a subsample one the forward rasterizer",
        "generates (n = subsamples / samples). The bench's case: a ground plane magnified to "
        + (f"n = {n_bench:.2f}" if n_bench else "n = ?") + " subsamples",
        "a sample, the tiles whose boxes meet one 128x128 region. Valgrind emulates no AVX-512, so the",
        "SIMD rasterizer and the SIMD warp (footprint, quad decision and setup) are compiled for their",
        "AVX2 target alone here (the callgrind preset: no libhwy.so, whose start-up valgrind cannot",
        "run). Lower is better; a rise is a regression.",
        "",
        f"Build: callgrind preset, git {rev}; {version}.",
        "",
        "| kernel | what | instructions | samples | subsamples | instr./sample | instr./subsample | instr./pixel |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for kernel, what, ir, samples, subsamples, pixels in rows:
        per_sample = f"{ir / samples:.1f}" if samples else "-"
        if kernel == "box" and n_bench:
            per_sub = f"{ir / (samples * n_bench):.2f} (at the bench's n)"
        else:
            per_sub = f"{ir / subsamples:.2f}" if subsamples else "-"
        per_pixel = f"{ir / pixels:.1f}" if pixels else "-"
        lines.append(f"| {kernel} | {what} | {ir:,} | {samples:,} | {subsamples:,} | {per_sample} | {per_sub} | {per_pixel} |")
    text = "\n".join(lines) + "\n"
    d = os.path.dirname(os.path.abspath(out_md))
    fd, tmp_path = tempfile.mkstemp(dir=d, prefix=".callgrind-", suffix=".md")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp_path, out_md)
    print(text, end="")


if __name__ == "__main__":
    main()
