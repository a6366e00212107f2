"""scripts/report: REPORT.md and PNG plots of any sweep's results, and the paper's numbers beside ours.

    report.py [RESULTS...] [--out DIR] [--metric NAME...] [--stability DIR] [--sim EXE] [--no-frames]

RESULTS are sweep result folders (default: every results/*/ with a results.sqlite). Every sweep gets
a table of its points and plots of the metrics (--metric, default anysweep.DEFAULT_METRICS) against
each axis it swept, a colour for each value of the others; a sweep with a sim.fidelity or sim.detail
axis also gets the speed-against-accuracy chart. The paper's tables and plots appear for the
paper's sweeps (configs/paper/NAME.yaml) that are among the results, and only those. --stability:
the stability suite's records (default build/*/stability). --sim: the simulator, to render a few
frames beside their ground truth with the paper's sections (skipped without it).
"""
import argparse
import glob
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from weexp import anysweep, paper, results  # noqa: E402
from weexp.anysweep import failed_note, table  # noqa: E402

FIDELITIES = ["analytic", "lt", "at"]
DETAILS = ["predicted", "counts", "image"]


def ok(rows):
    return [r for r in rows if r.get("status") == "ok"]


def cfg(r, key):
    v = r.get("cfg." + key)
    return "" if v is None else str(v)


def num(v, fmt="{:.3f}"):
    if v is None or v == "" or (isinstance(v, float) and (math.isnan(v) or v < 0 and fmt != "{:+.1f}")):
        return "n/a"
    return fmt.format(v)


def find(rows, **want):
    for r in rows:
        if all(cfg(r, k.replace("__", ".")) == str(v) for k, v in want.items()):
            return r
    return None


def sizes_note(rows):
    r = ok(rows)
    if not r:
        return ""
    scales = sorted({cfg(x, "scene.scale") for x in r})
    frames = sorted({str(x.get("frames")) for x in r})
    return (f"Ours: scene.scale {', '.join(scales)}, {', '.join(frames)} frames a point "
            f"(the paper: reference images at the output's sampling rate, scale 1, and whole paths).\n\n")


class Report:
    def __init__(self, data, out):
        self.data, self.out, self.md = data, out, []

    def sweep(self, name):
        """A sweep's (point rows, {point id: frames}); empty where it did not run."""
        t = self.data.get(name)
        return (t.points, t.frames_by_point()) if t else ([], {})

    def section(self, title, name, intro):
        self.md.append(f"## {title}\n\n{intro}\n\n")
        rows, _ = self.sweep(name)
        if not rows:
            return []
        self.md.append(sizes_note(rows) + failed_note(rows))
        return ok(rows)

    def plot(self, fig, name, caption):
        path = os.path.join(self.out, name)
        tmp = path + ".partial.png"
        fig.savefig(tmp, dpi=110, bbox_inches="tight")
        plt.close(fig)
        os.replace(tmp, path)
        self.md.append(f"![{caption}]({name})\n\n*{caption}*\n\n")

    # ---- the paper's tables ---------------------------------------------------------------------
    def efficiency(self):
        rows = self.section("Efficiency (section 3.1, first table)", "efficiency",
                            "Selected tiles a frame, overlap factor (bin entries / distinct primitives) and error "
                            "(% of bin entries none of whose samples warp into the region), VGA, 128x128 regions.")
        body = []
        for (scene, mode), (sel, ov, err) in paper.EFFICIENCY.items():
            r = find(rows, scene__name=scene, host__mode=mode)
            body.append([paper.SCENES[scene], mode, sel, num(r and r["mean_selected_tiles"], "{:.0f}"), f"{ov:.3f}",
                         num(r and r["mean_overlap"]), f"{err:.2f}", num(r and r["mean_error_pct"], "{:.2f}")])
        self.md.append(table(["scene", "mode", "sel. tiles paper", "ours", "overlap paper", "ours", "error % paper", "ours"], body))
        self.md.append("\nWhy they differ: our scenes are procedural analogs of Eurotown, the Kamov and the reading "
                       "room (other geometry, other reference-image layout), sampled at a lower rate and over the "
                       "first frames of the path only. A tile's count goes with the reference images' samples, so at "
                       "scene.scale s a point selects about s squared of what scale 1 would (expected, not measured "
                       "here); each tile covers about 1/s squared times as many pixels on screen, which raises overlap "
                       "and error. Our oc culls most on the town, whose panoramas see the same facades many times, and "
                       "little on the Kamov analog, whose nine images around one object see little of the same "
                       "surface twice.\n\n")

    def resolution(self):
        rows = self.section("Overlap against resolution (section 3.1, second table)", "resolution",
                            "The town at VGA, XVGA and HDTV: selected tiles, tiles a pixel, overlap and error.")
        body = []
        for (res, mode), (sel, tpp, ov, err) in paper.RESOLUTION.items():
            r = find(rows, output__resolution=res, host__mode=mode)
            body.append([res, mode, sel, num(r and r["mean_selected_tiles"], "{:.0f}"), f"{tpp:.4f}",
                         num(r and r["mean_tiles_per_pixel"], "{:.4f}"), f"{ov:.3f}", num(r and r["mean_overlap"]),
                         f"{err:.2f}", num(r and r["mean_error_pct"], "{:.2f}")])
        self.md.append(table(["res", "mode", "sel. tiles paper", "ours", "tiles/pixel paper", "ours", "overlap paper",
                              "ours", "error % paper", "ours"], body))
        self.md.append("\nWhy they differ: tiles a pixel scales with scene.scale squared (ours is below 1), and the "
                       "paper's path for this table is another, shorter one; the invariance of overlap with "
                       "resolution is the figure to compare.\n\n")

    def _comm(self, rows, keyed, key_cols, lookup):
        body = []
        for key, (ha, hm, na, nm) in keyed.items():
            r = lookup(rows, key)
            body.append(list(key_cols(key)) + [ha, num(r and r["mean_host_tiles"], "{:.0f}"), hm,
                                               num(r and r["max_host_tiles"], "{:.0f}"), na,
                                               num(r and r["mean_peer_tiles"], "{:.0f}"), nm,
                                               num(r and r["max_peer_tiles"], "{:.0f}")])
        return body

    def appendix1(self):
        rows = self.section("Communication along typ (appendix 1)", "appendix1",
                            "Tiles a frame from the host over AGP and node to node over the ring, mean and max; VGA, "
                            "4 nodes, static interleaved allocation, a tile dropped when unused for a frame.")
        body = self._comm(rows, paper.APPENDIX1, lambda k: (paper.SCENES[k[0]], k[1]),
                          lambda rs, k: find(rs, scene__name=k[0], host__mode=k[1]))
        self.md.append(table(["scene", "mode", "host avg paper", "ours", "host max paper", "ours", "nodes avg paper",
                              "ours", "nodes max paper", "ours"], body))
        self.md.append("\nWhy they differ: the paper's path is whole (its maxima include cell transitions, and its "
                       "Eurotown figures leave the transitions out); ours is the first frames of our analog's path at "
                       "a lower sampling rate, so fewer and larger tiles move, and our maxima include frame 0, when "
                       "every tile the frame needs comes from the host (the paper's do not appear to).\n\n")

    def appendix2(self):
        rows = self.section("Communication by resolution, typ and rot (appendix 2)", "appendix2",
                            "The town: tiles a frame, host and node to node, mean and max, for a typical walk and a "
                            "90 deg/s rotation.")
        body = self._comm(rows, paper.APPENDIX2, lambda k: k,
                          lambda rs, k: find(rs, output__resolution=k[0], scene__path=k[1], host__mode=k[2]))
        self.md.append(table(["res", "path", "mode", "host avg paper", "ours", "host max paper", "ours",
                              "nodes avg paper", "ours", "nodes max paper", "ours"], body))
        self.md.append("\nWhy they differ: as for appendix 1; rot's node-to-node traffic grows with the turn, and a "
                       "prefix of the path sees only part of the turn.\n\n")

    def _lb(self, rows, keyed, key_cols, lookup):
        body = []
        for key, (it, itm, fps) in keyed.items():
            r = lookup(rows, key)
            body.append(list(key_cols(key)) + [it, num(r and r["mean_imbalance_tiles"], "{:.2f}"), itm,
                                               num(r and r["mean_imbalance_time"], "{:.2f}"), fps,
                                               num(r and r["sustained_fps_paper"], "{:.1f}")])
        return body

    def loadbalance(self):
        rows = self.section("Load balance (section 3.3, first table)", "loadbalance",
                            "Busiest / least busy node by tiles and by warp-array time (means over frames), and the "
                            "sustained fps: 1 / the busiest warp array in the worst frame; VGA, static allocation.")
        body = self._lb(rows, paper.LOADBALANCE, lambda k: (paper.SCENES[k[0]], k[1], k[2]),
                        lambda rs, k: find(rs, scene__name=k[0], host__mode=k[1], nodes=k[2]))
        self.md.append(table(["scene", "mode", "nodes", "imb. tiles paper", "ours", "imb. time paper", "ours",
                              "fps paper", "ours"], body))
        self.md.append("\nWhy they differ: the imbalance depends on where each scene's tiles fall on screen, and "
                       "our analogs place them differently; the fps follows the busiest node's tiles, about scale "
                       "squared of scale 1's, so at scene.scale below 1 ours run faster than the paper's would.\n\n")
        if rows:
            self.fps_plot(rows)

    def loadbalance_hires(self):
        rows = self.section("Load balance at higher resolutions (section 3.3, second table)", "loadbalance_hires",
                            "The town at XVGA and HDTV, static allocation.")
        body = self._lb(rows, paper.LOADBALANCE_HIRES, lambda k: k,
                        lambda rs, k: find(rs, output__resolution=k[0], host__mode=k[1], nodes=k[2]))
        self.md.append(table(["res", "mode", "nodes", "imb. tiles paper", "ours", "imb. time paper", "ours",
                              "fps paper", "ours"], body))
        self.md.append("\nWhy they differ: as for the VGA table.\n\n")

    def fps_plot(self, rows):
        fig, ax = plt.subplots(figsize=(6, 4))
        for scene in paper.SCENES:
            for mode in ("vfc", "oc"):
                pts = sorted((int(cfg(r, "nodes")), r["sustained_fps_paper"]) for r in rows
                             if cfg(r, "scene.name") == scene and cfg(r, "host.mode") == mode)
                if pts:
                    ax.plot(*zip(*pts), marker="o", label=f"{scene} {mode}")
        ax.set_xlabel("nodes")
        ax.set_ylabel("sustained fps (frames/s, busiest warp array)")
        ax.set_yscale("log")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        self.plot(fig, "fps_vs_nodes.png", "Sustained fps against nodes (loadbalance sweep), VGA, static allocation")

    def allocation(self):
        rows = self.section("Load imbalance against nodes, by allocation policy", "allocation",
                            "The town at VGA (vfc): time imbalance (busiest / least busy warp array, mean over "
                            "frames) and node-to-node tiles for static, greedy and quasi-static allocation.")
        if not rows:
            return
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
        for pol in ("static", "greedy", "quasi_static"):
            pts = sorted((int(cfg(r, "nodes")), r["mean_imbalance_time"], r["mean_peer_tiles"]) for r in rows
                         if cfg(r, "host.allocation") == pol)
            if pts:
                n, imb, peer = zip(*pts)
                a1.plot(n, imb, marker="o", label=pol)
                a2.plot(n, peer, marker="o", label=pol)
        a1.set_xlabel("nodes")
        a1.set_ylabel("load imbalance by time (ratio)")
        a2.set_xlabel("nodes")
        a2.set_ylabel("node-to-node tiles a frame (mean)")
        for a in (a1, a2):
            a.legend()
            a.grid(alpha=0.3)
        self.plot(fig, "imbalance_vs_nodes.png", "Load imbalance and node-to-node tiles against nodes, per allocation policy")

    def greedy(self):
        rows = self.section("Greedy allocation (section 3.3)", "greedy",
                            "The town at HDTV, oc: greedy allocation every frame against static interleaving. The "
                            "paper quotes the worst frame's time imbalance; ours is the mean over frames.")
        body = []
        modes = ["oc"] + sorted({cfg(r, "host.mode") for r in rows} - {"oc"})  # the paper's rows always
        for nodes, (imb, fps) in paper.GREEDY.items():
            for mode, pol in [(m, p) for m in modes for p in ("greedy", "static")]:
                r = find(rows, nodes=nodes, host__allocation=pol, host__mode=mode)
                paper_row = pol == "greedy" and mode == "oc"
                pimb, pfps = (f"{imb:.3f}", fps) if paper_row else ("", "")
                pmax = f"{paper.GREEDY_MAX_PEER_TILES}" if paper_row else ""
                body.append([nodes, mode, pol, pimb, num(r and r["mean_imbalance_time"], "{:.3f}"), pfps,
                             num(r and r["sustained_fps_paper"], "{:.1f}"), num(r and r["sustained_fps_modeled"], "{:.1f}"),
                             pmax, num(r and r["max_peer_tiles"], "{:.0f}")])
        self.md.append(table(["nodes", "mode", "allocation", "time imb. paper", "ours", "fps paper", "ours (warp array)",
                              "ours (modeled)", "max node-to-node paper", "ours"], body))
        self.md.append("\nWhy they differ: our HDTV town is sampled at a quarter of the rate and run for a few "
                       "frames; the paper's maximum node-to-node figure is over its whole path. The modeled fps "
                       "includes the ring and AGP, which the paper's figure leaves out.\n\n")

    def regions(self):
        rows = self.section("Region size", "regions",
                            "128x128, 128x64 and 64x64 regions on the town at VGA: overlap, time imbalance, "
                            "sustained fps (both measures) and PSNR against the ray-cast ground truth.")
        if not rows:
            return
        body = []
        for r in sorted(rows, key=lambda r: (cfg(r, "host.mode"), int(cfg(r, "nodes")), -int(cfg(r, "region.width")) * int(cfg(r, "region.height")))):
            body.append([f"{cfg(r, 'region.width')}x{cfg(r, 'region.height')}", cfg(r, "nodes"), cfg(r, "host.mode"),
                         num(r["mean_overlap"]), num(r["mean_imbalance_time"], "{:.2f}"),
                         num(r["sustained_fps_paper"], "{:.1f}"), num(r["sustained_fps_modeled"], "{:.1f}"),
                         num(r["mean_psnr_dB"], "{:.2f}")])
        self.md.append(table(["region", "nodes", "mode", "overlap", "imb. time", "fps (warp array)", "fps (modeled)",
                              "PSNR dB"], body))
        self.md.append("\nThe paper gives no numbers for smaller regions; it expects 128x64 to keep overlap "
                       "reasonable and to raise the frame rate of many-node systems.\n\n")
        fig, ax = plt.subplots(figsize=(6, 4))
        for mode in sorted({cfg(r, "host.mode") for r in rows}):
            pts = sorted({(int(cfg(r, "region.width")) * int(cfg(r, "region.height")), r["mean_overlap"]) for r in rows
                          if cfg(r, "host.mode") == mode and cfg(r, "nodes") == cfg(rows[0], "nodes")})
            if pts:
                ax.plot(*zip(*pts), marker="o", label=mode)
        sizes = sorted({(int(cfg(r, "region.width")), int(cfg(r, "region.height"))) for r in rows}, key=lambda wh: wh[0] * wh[1])
        ax.set_xscale("log", base=2)
        ax.set_xticks([w * h for w, h in sizes], [f"{w}x{h}" for w, h in sizes])
        ax.set_xlabel("region size (pixels)")
        ax.set_ylabel("overlap factor (bin entries / primitives)")
        ax.legend()
        ax.grid(alpha=0.3)
        self.plot(fig, "overlap_vs_region.png", "Overlap factor against region size (town, VGA)")

    # ---- along the path, frames ------------------------------------------------------------------
    def communication_plot(self):
        self.md.append("## Communication along the path\n\n")
        found = False
        for name in ("communication", "appendix2", "appendix1"):
            rows, frames = self.sweep(name)
            rows = [r for r in ok(rows) if cfg(r, "scene.name") == "town" and cfg(r, "host.mode") == "vfc"
                    and cfg(r, "output.resolution") in ("VGA", "")]
            if not rows:
                continue
            fig, ax = plt.subplots(figsize=(8, 4))
            for r in rows:
                fr = frames.get(r["point"], [])
                if not fr:
                    continue
                k = [f["frame"] for f in fr]
                path = cfg(r, "scene.path")
                ax.plot(k, [f["host_tiles"] for f in fr], label=f"{path}: host tiles")
                ax.plot(k, [f["peer_tiles"] for f in fr], "--", label=f"{path}: node-to-node tiles")
            ax.set_xlabel("frame")
            ax.set_ylabel("tiles a frame")
            ax.set_yscale("symlog")
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
            self.plot(fig, "communication_along_path.png",
                      f"Tiles a frame along the path, town, VGA, vfc ({name} sweep): a cell transition is a spike of "
                      f"host tiles; the rotation keeps node-to-node traffic high")
            found = True
            break
        if not found:
            self.md.append("No point of the town at VGA with vfc among these sweeps' points.\n\n")

    def frames(self, sim):
        self.md.append("## Rendered frames beside their ground truth\n\n")
        if not sim:
            self.md.append("Skipped (--no-frames, or no simulator built).\n\n")
            return
        cells = []
        for scene in paper.SCENES:
            d = os.path.join(self.out, f"frame_{scene}")
            r = subprocess.run([sim, "render", "--scene", scene, "--frame", "0", "--set", "scene.scale=0.5", "-o", d],
                               capture_output=True, text=True)
            if r.returncode != 0:
                self.md.append(f"{scene}: render failed: {r.stderr.strip().splitlines()[-1:]}\n\n")
                continue
            psnr = next((l for l in r.stdout.splitlines() if "PSNR" in l), "").strip()
            cells.append([scene, f"![{scene}](frame_{scene}/render.png)", f"![{scene} truth](frame_{scene}/truth.png)", psnr])
        if cells:
            self.md.append("Frame 0 of typ, VGA, scene.scale 0.5, by the golden renderer (the engine's frames equal it "
                           "byte for byte), and the ray-cast ground truth.\n\n")
            self.md.append(table(["scene", "WarpEngine", "ground truth", "quality"], cells))
            self.md.append("\n")

    # ---- speed against accuracy ------------------------------------------------------------------
    def fps_against_psnr(self):
        """Modeled fps against PSNR over every sweep's points rendered against ground truth."""
        pts = []
        for name, t in self.data.items():
            rows = t.points
            for r in ok(rows):
                p = r.get("mean_psnr_dB")
                if p is not None:
                    pts.append((r, name))
        if not pts:
            return
        self.md.append("## The architecture's trade-off: modeled fps against image quality\n\n")
        keys = ["host.mode", "nodes", "region.width", "region.height", "scene.scale", "reconstruction.method"]
        varying = [k for k in keys if len({cfg(r, k) for r, _ in pts}) > 1]
        fig, ax = plt.subplots(figsize=(8, 5))
        groups = {}
        for r, name in pts:
            groups.setdefault((name, cfg(r, "reconstruction.method"), cfg(r, "scene.scale")), []).append(r)
        body = []
        for (name, method, scale), rs in sorted(groups.items()):
            ax.scatter([r["sustained_fps_modeled"] for r in rs], [r["mean_psnr_dB"] for r in rs],
                       label=f"{name}: {method}, scale {scale}", alpha=0.8)
            for r in rs:
                body.append([name] + [cfg(r, k) for k in varying] +
                            [f"{r['sustained_fps_modeled']:.1f}", f"{r['mean_psnr_dB']:.2f}"])
        ax.set_xscale("log")
        anysweep.readable_y(ax, [r["mean_psnr_dB"] for r, _ in pts])
        ax.set_xlabel("modeled sustained fps (frames/s, every bottleneck)")
        ax.set_ylabel("mean PSNR against ground truth (dB)")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        self.plot(fig, "fps_vs_psnr.png", "Modeled fps against PSNR for host modes, node counts, region sizes, "
                                          "sampling rates and reconstructions (points of one colour differ in mode, "
                                          "nodes or region size)")
        spread = {}
        for r, name in pts:
            spread.setdefault((name, cfg(r, "reconstruction.method"), cfg(r, "scene.scale")), []).append(r["mean_psnr_dB"])
        same = all(max(v) - min(v) < 0.05 for v in spread.values())
        if same:
            self.md.append("Within a colour (one sampling rate and reconstruction), PSNR moves by less than 0.05 dB "
                           "across host modes, node counts and region sizes: sort-first divides the work, not the "
                           "image, and vfcts selects the same samples as vfc; only the fps moves.\n\n")
        means = sorted(sum(v) / len(v) for v in spread.values())
        if len(means) > 1:
            self.md.append(f"Across sampling rates and reconstructions mean PSNR spans {means[0]:.2f} to "
                           f"{means[-1]:.2f} dB.\n\n")
        else:
            self.md.append("One sampling rate and reconstruction only: `configs/paper/quality.yaml` varies them.\n\n")
        self.md.append(table(["sweep"] + varying + ["modeled fps", "PSNR dB"], body) + "\n")

    # ---- stability -------------------------------------------------------------------------------
    def stability(self, folders):
        recs = []
        for d in folders:
            for p in sorted(glob.glob(os.path.join(d, "*.json"))):
                with open(p) as f:
                    recs.append(json.load(f))
        if not recs:
            return
        self.md.append("## Where methods fail (the stability suite)\n\n")
        self.md.append("Each case ran to completion with finite figures and complete outputs; what it measured:\n\n")
        body = [[r["case"], r["what"], ", ".join(f"{k} {v:.4g}" for k, v in r["figures"].items())] for r in recs]
        self.md.append(table(["case", "what", "figures"], body) + "\n")

    def write(self):
        tmp = os.path.join(self.out, "REPORT.md.partial")
        with open(tmp, "w") as f:
            names = ", ".join(f"`{n}`" for n in self.data) or "none"
            f.write("# WarpEngine: sweep report\n\n"
                    f"Sweeps: {names}. Every figure (unit, definition) is described in docs/outputs.md; a metric "
                    "not measured is n/a. Each sweep's points come first, plotted against the axes it swept; then, "
                    "for the paper's experiments among them (`configs/paper/`), its numbers beside ours (Popescu et "
                    "al., \"Sort-First Parallelism for Image-Based Rendering\", the section named in each heading).\n\n")
            f.write("".join(self.md))
        os.replace(tmp, os.path.join(self.out, "REPORT.md"))


# The paper's experiments: the sweeps (configs/paper/NAME.yaml) each section reads, and the section.
PAPER_SECTIONS = [
    (("efficiency",), Report.efficiency),
    (("resolution",), Report.resolution),
    (("appendix1",), Report.appendix1),
    (("appendix2",), Report.appendix2),
    (("communication", "appendix2", "appendix1"), Report.communication_plot),
    (("loadbalance",), Report.loadbalance),
    (("loadbalance_hires",), Report.loadbalance_hires),
    (("allocation",), Report.allocation),
    (("greedy",), Report.greedy),
    (("regions",), Report.regions),
    (("regions", "quality"), Report.fps_against_psnr),
]


def main(argv):
    ap = argparse.ArgumentParser(prog="scripts/report", description=__doc__.split("\n")[0])
    ap.add_argument("results", nargs="*")
    root = os.environ.get("WE_ROOT", ".")
    ap.add_argument("--out", default=os.path.join(root, "results", "report"))
    ap.add_argument("--stability", nargs="*")
    ap.add_argument("--sim")
    ap.add_argument("--no-frames", action="store_true")
    ap.add_argument("--metric", action="append", metavar="NAME",
                    help="a figure to plot against the swept axes (repeatable): a column of results.csv, or "
                         "frames.COLUMN for the mean over a point's frames of a stats.csv column")
    a = ap.parse_args(argv)
    folders = a.results or sorted(os.path.dirname(p) for p in glob.glob(os.path.join(root, "results", "*", "results.sqlite")))
    for d in folders:
        if not os.path.isfile(os.path.join(d, "results.sqlite")):
            print(f"report: error: {d}: expected a sweep result folder (with results.sqlite)", file=sys.stderr)
            return 2
    stab = a.stability if a.stability is not None else sorted(glob.glob(os.path.join(root, "build", "*", "stability")))
    try:
        a.out = results.check_output(a.out, "REPORT.md", "report folder")
    except results.OutputRefused as e:
        print(f"report: error: {e}", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    data = results.load_all(folders)
    rep = Report(data, a.out)
    units = results.figure_units(folders)
    for name, t in data.items():
        frames = t.frames_by_point()
        anysweep.sweep_section(rep, name, t.points, frames, a.metric, units)
        anysweep.speed_accuracy(rep, name, t.points, frames)
    # The paper's comparisons, each only where its sweep ran.
    for names, section in PAPER_SECTIONS:
        if any(n in data for n in names):
            section(rep)
    if any(n in data for names, _ in PAPER_SECTIONS for n in names):
        rep.frames(None if a.no_frames else a.sim)
    rep.stability(stab)
    rep.write()
    print(f"report: {os.path.join(a.out, 'REPORT.md')} ({len(folders)} result folders)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
