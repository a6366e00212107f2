"""The paper's qualitative claims, each checked against our sweeps' results.

Each claim is the paper's sentence, the sweep it needs and a check: check(data) -> (ours, holds),
`ours` the figures that decide it and `holds` True, False, or None where its sweep did not run. The
report lists them (REPORT.md, "The paper's claims") and testbench/sweep/python/test_paper.py asserts
them at the quick scale, so a change that breaks one fails CI.
"""
import statistics

from weexp import paper, results

MISSING = ("a point is missing or failed", None)


def _ok(t):
    return results.ok(t.points) if t else []


def _need(*rows):
    """True when every row is there and has its figures."""
    return all(r is not None for r in rows)


def vfcts_below_vfc(data):
    rows = _ok(data.get("efficiency"))
    parts, holds = [], True
    for scene in paper.SCENES:
        v, s = results.find(rows, scene__name=scene, host__mode="vfc"), results.find(rows, scene__name=scene, host__mode="vfcts")
        if not _need(v, s):
            return MISSING
        parts.append(f"{scene}: overlap {v['mean_overlap']:.3f} -> {s['mean_overlap']:.3f}, "
                     f"error {v['mean_error_pct']:.2f} -> {s['mean_error_pct']:.2f} %")
        holds &= s["mean_overlap"] <= v["mean_overlap"] and s["mean_error_pct"] <= v["mean_error_pct"]
    return "; ".join(parts), holds


def helicopter_segmentation(data):
    rows = _ok(data.get("efficiency"))
    v, s = (results.find(rows, scene__name="helicopter", host__mode=m) for m in ("vfc", "vfcts"))
    if not _need(v, s):
        return MISSING
    ev, es = v["mean_error_pct"], s["mean_error_pct"]
    others = [r["mean_error_pct"] for r in rows if results.cfg(r, "host.mode") == "vfc" and results.cfg(r, "scene.name") != "helicopter"]
    return (f"vfc error {ev:.2f} % (the other scenes' at most {max(others):.2f} %), vfcts {es:.2f} %",
            bool(others) and ev > max(others) and es <= ev / 2)


def _oc_fewer(scene):
    def check(data):
        rows = _ok(data.get("efficiency"))
        v, o = results.find(rows, scene__name=scene, host__mode="vfc"), results.find(rows, scene__name=scene, host__mode="oc")
        if not _need(v, o):
            return MISSING
        ratio = v["mean_selected_tiles"] / max(1e-9, o["mean_selected_tiles"])
        return f"{v['mean_selected_tiles']:.0f} / {o['mean_selected_tiles']:.0f} = {ratio:.2f}x", ratio >= 2
    return check


def _invariant(column, fmt, bound):
    """Each mode's `column` at VGA, XVGA and HDTV within a factor `bound` of each other."""
    def check(data):
        rows = _ok(data.get("resolution"))
        parts, holds = [], True
        for mode in ("vfc", "vfcts", "oc"):
            rs = [results.find(rows, output__resolution=res, host__mode=mode) for res in ("VGA", "XVGA", "HDTV")]
            if not _need(*rs):
                return MISSING
            vals = [r[column] for r in rs]
            parts.append(f"{mode} {' / '.join(fmt.format(x) for x in vals)} ({max(vals) / min(vals):.2f}x)")
            holds &= max(vals) / min(vals) <= bound
        return "; ".join(parts) + " at VGA / XVGA / HDTV", holds
    return check


def _greedy(data, *cases):
    """The greedy sweep's oc rows for each (nodes, allocation); None where one is missing."""
    rows = _ok(data.get("greedy"))
    found = [results.find(rows, host__mode="oc", nodes=n, host__allocation=a) for n, a in cases]
    return found if _need(*found) else None


def greedy_balances_16(data):
    found = _greedy(data, (16, "greedy"), (16, "static"))
    if not found:
        return MISSING
    g, s = found
    return (f"time imbalance {g['mean_imbalance_time']:.3f} greedy, {s['mean_imbalance_time']:.3f} static",
            g["mean_imbalance_time"] <= 1.15 and g["mean_imbalance_time"] < s["mean_imbalance_time"])


def greedy_32_faster(data):
    found = _greedy(data, (16, "greedy"), (32, "greedy"))
    if not found:
        return MISSING
    g16, g32 = found
    return (f"sustained fps (paper's way) {g16['sustained_fps_paper']:.1f} at 16 nodes, "
            f"{g32['sustained_fps_paper']:.1f} at 32; time imbalance at 32 {g32['mean_imbalance_time']:.3f}",
            g32["sustained_fps_paper"] > g16["sustained_fps_paper"]
            and g32["mean_imbalance_time"] > g16["mean_imbalance_time"])


def _transition(t, r):
    """(largest host tiles of a frame after the first, the path's median host tiles a frame) of a point."""
    fr = results.after_first(t.frames_of(r["point"]), "host_tiles")
    return (max(fr), statistics.median(fr)) if fr else (None, None)


def cell_transition(data):
    t = data.get("communication")
    rows = _ok(t)
    v, o = (results.find(rows, scene__path="typ", host__mode=m) for m in ("vfc", "oc"))
    if not _need(v, o):
        return MISSING
    (vmax, vmed), (omax, omed) = _transition(t, v), _transition(t, o)
    if vmax is None or omax is None:
        return "no frames after the first", None
    return (f"largest host tiles of a frame after the first: vfc {vmax:.0f} (the path's median {vmed:.0f}), "
            f"oc {omax:.0f} (median {omed:.0f})", vmax >= 5 * max(1, vmed) and omax < vmax)


# (id, the paper's claim, its sweeps, check)
CLAIMS = [
    ("vfcts", "Segmenting the reference images (vfcts) lowers vfc's overlap factor and error on every scene "
              "(3.1, first table)", ("efficiency",), vfcts_below_vfc),
    ("kamov", "The Kamov's vfc error is by far the largest (50.5 %) and segmentation more than halves it "
              "(12.8 %) (3.1)", ("efficiency",), helicopter_segmentation),
    ("oc_town", "Occlusion culling (oc) selects several times (at least 2x) fewer tiles than vfc on Eurotown "
                "(4.0x) (3.1)", ("efficiency",), _oc_fewer("town")),
    ("oc_kamov", "... and on the Kamov (3.3x) (3.1)", ("efficiency",), _oc_fewer("helicopter")),
    ("overlap_resolution", "The overlap factor hardly changes with the output resolution (1.32 to 1.43 in vfc, "
                           "within 1.15x) (3.1, second table)", ("resolution",),
     _invariant("mean_overlap", "{:.3f}", 1.15)),
    ("tiles_resolution", "Tiles a pixel hardly change with the output resolution: tiles grow with the screen "
                         "area (0.037 to 0.040 in vfc, within 1.15x) (3.1)", ("resolution",),
     _invariant("mean_tiles_per_pixel", "{:.4f}", 1.15)),
    ("greedy16", "Greedy allocation every frame gives an almost perfect 1.031 time imbalance on 16 nodes, "
                 "Eurotown HDTV oc (3.3)", ("greedy",), greedy_balances_16),
    ("greedy32", "32 nodes render faster than 16 (38 against 30 fps) though less balanced (imbalance 1.689) (3.3)",
     ("greedy",), greedy_32_faster),
    ("transition", "A cell transition is a spike of host tiles: about 15 Ktiles in vfc, 6 Ktiles in oc, against "
                   "tens a frame along the rest of the path (3.2, appendix 1)", ("communication",), cell_transition),
]


def check_all(data):
    """[(id, claim, ours, holds)] for every claim."""
    return [(cid, text, *check(data)) for cid, text, _, check in CLAIMS]
