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
import statistics
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from weexp import anysweep, claims, paper, results  # noqa: E402
from weexp.anysweep import failed_note, table  # noqa: E402
from weexp.results import cfg, find, ok  # noqa: E402

FIDELITIES = ["analytic", "lt", "at"]
DETAILS = ["predicted", "counts", "image"]


def num(v, fmt="{:.3f}"):
    if v is None or v == "" or (isinstance(v, float) and (math.isnan(v) or v < 0 and fmt != "{:+.1f}")):
        return "n/a"
    return fmt.format(v)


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
        self.ratios, self.largest = [], []  # this table's (|log ratio|, ratio, where); each table's largest

    def vs(self, where, theirs, ours, fmt):
        """The cells [the paper's, ours, ours / the paper's]; the ratio is kept for the table's largest."""
        if isinstance(ours, float) and math.isnan(ours):
            ours = None
        ratio = ours / theirs if ours is not None and theirs else None
        if ratio:
            self.ratios.append((abs(math.log(ratio)), ratio, where))
        return [fmt.format(theirs), num(ours, fmt), num(ratio, "{:.2f}")]

    def paper_table(self, title, header, body):
        """A table of the paper's numbers beside ours, and a line naming its largest ratio."""
        self.md.append(table(header, body))
        if self.ratios:
            _, ratio, where = max(self.ratios)
            self.largest.append((title, ratio, where))
            self.md.append(f"\nLargest difference: ours / the paper's = {ratio:.2f} ({where}).\n")
        self.ratios = []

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
            at = f"{scene} {mode}"
            body.append([paper.SCENES[scene], mode]
                        + self.vs(f"{at}, selected tiles", sel, r and r["mean_selected_tiles"], "{:.0f}")
                        + self.vs(f"{at}, overlap", ov, r and r["mean_overlap"], "{:.3f}")
                        + self.vs(f"{at}, error", err, r and r["mean_error_pct"], "{:.2f}"))
        self.paper_table("Efficiency", ["scene", "mode", "sel. tiles paper", "ours", "ratio", "overlap paper", "ours",
                                        "ratio", "error % paper", "ours", "ratio"], body)
        self.md.append("\nWhy they differ: our scenes are procedural analogs of Eurotown, the Kamov and the reading "
                       "room, not the paper's models, so what each selects also depends on geometry and image "
                       "placement this table cannot separate from the rest. Measured: the sampling rate, in the "
                       "ablation below (selected tiles, overlap, error and n against scene.scale), the reference "
                       "images' placement (the cells ablation: the town's panoramas spaced wider), and frame 0, "
                       "which counts here as any other (the efficiency figures do not depend on a warm start).\n\n")

    def sampling(self):
        rows = self.section("Sampling rate against efficiency (an ablation)", "sampling",
                            "The reference images' sampling rate (scene.scale: 1 is the output's, the paper's) against "
                            "selected tiles, overlap factor and error, VGA, 128x128 regions: how much of a difference "
                            "from the efficiency table a lower rate makes, and how n, the subsamples a sample (the "
                            "paper: 8 to 16 with 2x2 supersampling), follows it. k is the measured exponent of selected "
                            "tiles against the scale (tiles ~ scale^k between the lowest and highest scale).")
        if not rows:
            return
        scales = sorted({float(cfg(r, "scene.scale")) for r in rows})
        body = []
        for scene in paper.SCENES:
            for mode in ("vfc", "oc"):
                rs = [find(rows, scene__name=scene, host__mode=mode, scene__scale=sc)
                      for sc in scales]
                if not all(rs):
                    continue
                t0, t1 = rs[0]["mean_selected_tiles"], rs[-1]["mean_selected_tiles"]
                k = math.log(t1 / t0) / math.log(scales[-1] / scales[0]) if t0 and t1 and len(scales) > 1 else None
                body.append([paper.SCENES[scene], mode]
                            + [" / ".join(num(r[c], f) for r in rs) for c, f in
                               (("mean_selected_tiles", "{:.0f}"), ("mean_overlap", "{:.3f}"), ("mean_error_pct", "{:.2f}"),
                                ("mean_n", "{:.2f}"))]
                            + [num(k, "{:.2f}")])
        shown = " / ".join(f"{x:g}" for x in scales)
        self.md.append(table(["scene", "mode", f"sel. tiles at {shown}", f"overlap at {shown}", f"error % at {shown}",
                              f"n (subsamples a sample) at {shown}", "k"], body) + "\n")

    def coincidence(self):
        rows = self.section("Occlusion culling's coincidence tolerance (an ablation)", "coincidence",
                            "oc's coincident-tile arbitration: a segment covered, within this relative depth, by a "
                            "better-sampled one counts as the same surface and goes (host.oc_coincidence; the paper "
                            "gives no value, ours defaults to 0.05). Selected tiles, overlap and error in oc mode "
                            "against it, VGA, beside the paper's oc row of the efficiency table.")
        if not rows:
            return
        tols = sorted({float(cfg(r, "host.oc_coincidence")) for r in rows})
        body = []
        for scene in paper.SCENES:
            sel, ov, err = paper.EFFICIENCY[(scene, "oc")]
            for t in tols:
                r = find(rows, scene__name=scene, host__oc_coincidence=t)
                if r:
                    body.append([paper.SCENES[scene], f"{t:g}", sel, num(r["mean_selected_tiles"], "{:.0f}"),
                                 f"{ov:.3f}", num(r["mean_overlap"]), f"{err:.2f}", num(r["mean_error_pct"], "{:.2f}")])
        self.md.append(table(["scene", "tolerance", "oc sel. tiles paper", "ours", "overlap paper", "ours",
                              "error % paper", "ours"], body) + "\n")

    def capacity(self):
        rows = self.section("Tile-cache capacity against host traffic (an ablation)", "capacity",
                            "The town along typ in vfc mode on 4 nodes: host tiles a frame beyond frame 0 (mean and "
                            "max) against tile_cache.capacity (one chip a node; 256 Mbit holds 16 Ktiles of 2 KB), "
                            "beside the selected tiles a frame, for appendix 2's host figures.")
        if not rows:
            return
        frames = self.sweep("capacity")[1]
        body = []
        for r in sorted(rows, key=lambda r: (paper.resolution_size(cfg(r, "output.resolution")),
                                             r["cfg.tile_cache.capacity[B]"])):
            host = results.after_first(frames.get(r["point"], []), "host_tiles")
            body.append([cfg(r, "output.resolution"), cfg(r, "tile_cache.capacity"),
                         num(r["mean_selected_tiles"], "{:.0f}"),
                         num(statistics.fmean(host) if host else None, "{:.0f}"), num(max(host, default=None), "{:.0f}")])
        self.md.append(table(["res", "capacity", "sel. tiles", "host tiles beyond frame 0, mean", "max"], body) + "\n")

    def aspect(self):
        rows = self.section("Tiles a pixel against the image's aspect (an ablation)", "aspect",
                            "The town along typ in vfc mode at the paper's three resolutions and at XVGA's and "
                            "HDTV's widths with VGA's aspect (1280x864, 2000x1350), the reference images at the "
                            "output's rate throughout: selected tiles, tiles a pixel and overlap. The horizontal "
                            "field of view is the same in all, so the aspect sets how much of the scene above and "
                            "below the horizon each sees.")
        if not rows:
            return
        body = []
        for r in sorted(rows, key=lambda r: paper.resolution_size(cfg(r, "output.resolution"))):
            res = cfg(r, "output.resolution")
            w, h = paper.resolution_size(res)
            body.append([res, f"{w}x{h}", f"{w / h:.3f}", num(r["mean_selected_tiles"], "{:.0f}"),
                         num(r["mean_tiles_per_pixel"], "{:.4f}"), num(r["mean_overlap"], "{:.3f}")])
        self.md.append(table(["res", "pixels", "aspect", "sel. tiles", "tiles a pixel", "overlap"], body) + "\n")

        def spread(names):  # the largest tiles a pixel over the least, among these resolutions
            tpp = [r["mean_tiles_per_pixel"] for n in names for r in [find(rows, output__resolution=n)] if r]
            return max(tpp) / min(tpp) if len(tpp) == len(names) and min(tpp) > 0 else None

        native, same = spread(["VGA", "XVGA", "HDTV"]), spread(["VGA", "1280x864", "2000x1350"])
        if native and same:
            self.md.append(f"\nTiles a pixel spreads {native:.2f}x (largest over least) across the paper's three "
                           f"resolutions and {same:.2f}x across the same widths at VGA's aspect: the resolution "
                           "table's spread is the aspect's more than the size's.\n\n")

    def cells(self):
        rows = self.section("The reference images' placement against efficiency (an ablation)", "cells",
                            "The town along typ at VGA, the reference images at the output's rate: panoramas at "
                            "every street crossing (cells of one block, 40 m across, the default) or at every "
                            "other (cells of 2 x 2 blocks, 80 m), their two levels 8 m or 16 m apart. Selected "
                            "tiles, overlap, error and n (subsamples a sample; the paper: 8 to 16) beside the "
                            "paper's efficiency row; the panoramas a level are (4 / cell_blocks + 1)^2.")
        if not rows:
            return
        body = []
        for mode in ("vfc", "oc"):
            sel, ov, err = paper.EFFICIENCY[("town", mode)]
            for r in sorted((r for r in rows if cfg(r, "host.mode") == mode),
                            key=lambda r: (float(cfg(r, "scene.options.cell_blocks") or 1),
                                           float(cfg(r, "scene.options.cell_height") or 8))):
                k = float(cfg(r, "scene.options.cell_blocks") or 1)
                body.append([mode, f"{40 * k:g} m x {float(cfg(r, 'scene.options.cell_height') or 8):g} m",
                             f"{(4 / k + 1) ** 2:.0f}", sel, num(r["mean_selected_tiles"], "{:.0f}"), f"{ov:.3f}",
                             num(r["mean_overlap"]), f"{err:.2f}", num(r["mean_error_pct"], "{:.2f}"),
                             num(r["mean_n"], "{:.2f}")])
        self.md.append(table(["mode", "cell", "panoramas a level", "sel. tiles paper", "ours", "overlap paper",
                              "ours", "error % paper", "ours", "n"], body) + "\n")
        one = find(rows, host__mode="vfc", scene__options__cell_blocks=1)
        two = find(rows, host__mode="vfc", scene__options__cell_blocks=2, scene__options__cell_height=8)
        if one and two and one["mean_selected_tiles"] and one["mean_n"]:
            t, n1, n2 = two["mean_selected_tiles"] / one["mean_selected_tiles"], one["mean_n"], two["mean_n"]
            away = t > 1 and n2 < n1
            self.md.append(f"\nIn vfc, cells of 2 x 2 blocks select {t:.2f}x the tiles of one-block cells and n goes "
                           f"from {n1:.2f} to {n2:.2f}"
                           + (": reference images spaced wider move both figures away from the paper's (fewer "
                              "tiles than ours, n of 8 to 16), so their placement does not explain the gap.\n\n"
                              if away else ".\n\n"))

    def resolution(self):
        rows = self.section("Overlap against resolution (section 3.1, second table)", "resolution",
                            "The town at VGA, XVGA and HDTV: selected tiles, tiles a pixel, overlap and error.")
        body = []
        for (res, mode), (sel, tpp, ov, err) in paper.RESOLUTION.items():
            r = find(rows, output__resolution=res, host__mode=mode)
            at = f"{res} {mode}"
            body.append([res, mode] + self.vs(f"{at}, selected tiles", sel, r and r["mean_selected_tiles"], "{:.0f}")
                        + self.vs(f"{at}, tiles a pixel", tpp, r and r["mean_tiles_per_pixel"], "{:.4f}")
                        + self.vs(f"{at}, overlap", ov, r and r["mean_overlap"], "{:.3f}")
                        + self.vs(f"{at}, error", err, r and r["mean_error_pct"], "{:.2f}"))
        self.paper_table("Overlap against resolution", ["res", "mode", "sel. tiles paper", "ours", "ratio",
                                                        "tiles/pixel paper", "ours", "ratio", "overlap paper", "ours",
                                                        "ratio", "error % paper", "ours", "ratio"], body)
        self.md.append("\nWhy they differ: the paper's path for this table is another, shorter one (its text); "
                       "ours is typ. The figure to compare is how little overlap and tiles a pixel change with "
                       "resolution (the claims section below checks it); how much of tiles a pixel's change is the "
                       "three images' aspects, at one horizontal field of view, the aspect ablation below "
                       "measures.\n\n")

    def _comm(self, name, rows, keyed, key_cols, lookup):
        """Ours beyond frame 0 beside the paper's (frame 0 loads every tile it needs from the host, a
        start the paper's walks do not have), and ours with it."""
        frames = self.sweep(name)[1]

        def beyond_first(r, col, f):
            fr = results.after_first(frames.get(r["point"], []), col) if r else []
            return f(fr) if fr else None

        body = []
        for key, (ha, hm, na, nm) in keyed.items():
            r = lookup(rows, key)
            at = " ".join(str(k) for k in key)
            cells = list(key_cols(key))
            for what, col, (pa, pm), (avg, mx) in (("host", "host_tiles", (ha, hm), ("mean_host_tiles", "max_host_tiles")),
                                                  ("nodes", "peer_tiles", (na, nm), ("mean_peer_tiles", "max_peer_tiles"))):
                cells += self.vs(f"{at}, {what} avg", pa, beyond_first(r, col, statistics.fmean), "{:.0f}")
                cells += [num(r and r[avg], "{:.0f}")]
                cells += self.vs(f"{at}, {what} max", pm, beyond_first(r, col, max), "{:.0f}")
                cells += [num(r and r[mx], "{:.0f}")]
            body.append(cells)
        return body

    COMM_HEADER = [h for what in ("host", "nodes") for h in
                   (f"{what} avg paper", "ours", "ratio", "with frame 0", f"{what} max paper", "ours", "ratio",
                    "with frame 0")]

    def appendix1(self):
        rows = self.section("Communication along typ (appendix 1)", "appendix1",
                            "Tiles a frame from the host over AGP and node to node over the ring, mean and max; VGA, "
                            "4 nodes, static interleaved allocation, a tile dropped when unused for a frame. Ours "
                            "beyond frame 0 (the ratio's), and with it: frame 0 sends every tile it needs.")
        body = self._comm("appendix1", rows, paper.APPENDIX1, lambda k: (paper.SCENES[k[0]], k[1]),
                          lambda rs, k: find(rs, scene__name=k[0], host__mode=k[1]))
        self.paper_table("Appendix 1", ["scene", "mode"] + self.COMM_HEADER, body)
        self.md.append("\nWhy they differ: frame 0 sends every tile it needs from the host (the 'with frame 0' "
                       "columns), which the paper's walks, starting warm, do not show, so the ratios compare the "
                       "frames after it. The paper's Eurotown figures leave cell transitions out (its text); ours "
                       "include them, and the communication section below shows the transition frame by frame.\n\n")

    def appendix2(self):
        rows = self.section("Communication by resolution, typ and rot (appendix 2)", "appendix2",
                            "The town: tiles a frame, host and node to node, mean and max, for a typical walk and a "
                            "90 deg/s rotation.")
        body = self._comm("appendix2", rows, paper.APPENDIX2, lambda k: k,
                          lambda rs, k: find(rs, output__resolution=k[0], scene__path=k[1], host__mode=k[2]))
        self.paper_table("Appendix 2", ["res", "path", "mode"] + self.COMM_HEADER, body)
        self.md.append("\nWhy they differ: as for appendix 1, and at XVGA and HDTV the frame's tiles outgrow the "
                       "tile caches (4 nodes x 16 Ktiles at the default 256 Mbit): the capacity ablation below "
                       "measures the host traffic with larger caches.\n\n")

    def _lb(self, rows, keyed, key_cols, lookup):
        body = []
        for key, (it, itm, fps) in keyed.items():
            r = lookup(rows, key)
            at = " ".join(str(k) for k in key)
            body.append(list(key_cols(key)) + self.vs(f"{at}, imbalance by tiles", it, r and r["mean_imbalance_tiles"], "{:.2f}")
                        + self.vs(f"{at}, imbalance by time", itm, r and r["mean_imbalance_time"], "{:.2f}")
                        + self.vs(f"{at}, fps", fps, r and r["sustained_fps_paper"], "{:.1f}"))
        return body

    LB_HEADER = ["imb. tiles paper", "ours", "ratio", "imb. time paper", "ours", "ratio", "fps paper", "ours", "ratio"]

    def loadbalance(self):
        rows = self.section("Load balance (section 3.3, first table)", "loadbalance",
                            "Busiest / least busy node by tiles and by warp-array time (means over frames), and the "
                            "sustained fps: 1 / the busiest warp array in the worst frame; VGA, static allocation.")
        body = self._lb(rows, paper.LOADBALANCE, lambda k: (paper.SCENES[k[0]], k[1], k[2]),
                        lambda rs, k: find(rs, scene__name=k[0], host__mode=k[1], nodes=k[2]))
        self.paper_table("Load balance", ["scene", "mode", "nodes"] + self.LB_HEADER, body)
        self.md.append("\nWhy they differ: a node's time is its tiles' cycles (docs/timing-model.md), so the "
                       "sustained fps follows the busiest node's share of the selected tiles: where ours select more "
                       "tiles than the paper's (efficiency table), ours run slower; the imbalance follows where each "
                       "scene's tiles fall on screen, which our analogs' geometry decides.\n\n")
        if rows:
            self.fps_plot(rows)

    def loadbalance_hires(self):
        rows = self.section("Load balance at higher resolutions (section 3.3, second table)", "loadbalance_hires",
                            "The town at XVGA and HDTV, static allocation.")
        body = self._lb(rows, paper.LOADBALANCE_HIRES, lambda k: k,
                        lambda rs, k: find(rs, output__resolution=k[0], host__mode=k[1], nodes=k[2]))
        self.paper_table("Load balance at higher resolutions", ["res", "mode", "nodes"] + self.LB_HEADER, body)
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
                at = f"{nodes} nodes {mode} {pol}"
                if pol == "greedy" and mode == "oc":  # the paper's case
                    cells = (self.vs(f"{at}, time imbalance", imb, r and r["mean_imbalance_time"], "{:.3f}")
                             + self.vs(f"{at}, fps", fps, r and r["sustained_fps_paper"], "{:.1f}")
                             + [num(r and r["sustained_fps_modeled"], "{:.1f}")]
                             + self.vs(f"{at}, max node-to-node tiles", paper.GREEDY_MAX_PEER_TILES,
                                       r and r["max_peer_tiles"], "{:.0f}"))
                else:
                    cells = ["", num(r and r["mean_imbalance_time"], "{:.3f}"), "", "",
                             num(r and r["sustained_fps_paper"], "{:.1f}"), "",
                             num(r and r["sustained_fps_modeled"], "{:.1f}"), "", num(r and r["max_peer_tiles"], "{:.0f}"), ""]
                body.append([nodes, mode, pol] + cells)
        self.paper_table("Greedy allocation", ["nodes", "mode", "allocation", "time imb. paper", "ours", "ratio",
                                               "fps paper", "ours (warp array)", "ratio", "ours (modeled)",
                                               "max node-to-node paper", "ours", "ratio"], body)
        self.md.append("\nWhy they differ: the modeled fps includes the ring and AGP, which the paper's figure "
                       "leaves out; the paper's maximum node-to-node figure is over its whole path, ours over the "
                       "frames named above.\n\n")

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

    def claims(self):
        """The paper's qualitative claims whose sweeps are among the results, each with its verdict."""
        ran = {cid for cid, _, names, _ in claims.CLAIMS if all(n in self.data for n in names)}
        body = [[text, ours, {True: "holds", False: "**does not hold**", None: "not measured"}[holds]]
                for cid, text, ours, holds in claims.check_all(self.data) if cid in ran]
        if not body:
            return
        self.md.append("## The paper's claims\n\n")
        self.md.append("Each qualitative claim of the paper, the figures of ours that decide it, and whether it holds "
                       "here (testbench/sweep/python/test_paper.py asserts the verdicts at the quick scale):\n\n")
        self.md.append(table(["the paper", "ours", "verdict"], body) + "\n")

    def differences(self):
        """Each paper table's largest ratio between ours and the paper's, at the top of the paper's part."""
        if not self.largest:
            return ""
        body = [[title, f"{ratio:.2f}", where] for title, ratio, where in self.largest]
        return ("## Largest differences from the paper\n\nFor each of the paper's tables, the figure where ours is "
                "furthest from the paper's (ratio ours / the paper's; the tables below give every figure):\n\n"
                + table(["table", "ratio", "where"], body) + "\n")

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
    (("sampling",), Report.sampling),
    (("coincidence",), Report.coincidence),
    (("cells",), Report.cells),
    (("resolution",), Report.resolution),
    (("aspect",), Report.aspect),
    (("appendix1",), Report.appendix1),
    (("appendix2",), Report.appendix2),
    (("capacity",), Report.capacity),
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
    paper_part = len(rep.md)
    for names, section in PAPER_SECTIONS:
        if any(n in data for n in names):
            section(rep)
    if any(n in data for names, _ in PAPER_SECTIONS for n in names):
        rep.claims()
        rep.frames(None if a.no_frames else a.sim)
        rep.md.insert(paper_part, rep.differences())  # the summary first, then the tables it names
    rep.stability(stab)
    rep.write()
    print(f"report: {os.path.join(a.out, 'REPORT.md')} ({len(folders)} result folders)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
