"""The report's sections for any sweep: its points against the axes it swept, and, where it swept
sim.fidelity or sim.detail, the simulator's speed against its accuracy.

A sweep's axes are read from its points' labels ("nodes=4 ring.bandwidth=8 Gb/s"). A metric is a
column of the points table (summary.json's figures and the sweep's own: docs/outputs.md) or
frames.COLUMN, the mean over a point's frames of a stats.csv column.
"""
import math
import re

import matplotlib.pyplot as plt
from matplotlib.ticker import EngFormatter, FuncFormatter, LogLocator

from weexp.results import cfg as text

DEFAULT_METRICS = ("sustained_fps_modeled", "sustained_fps_paper", "mean_frame_time_ms", "mean_imbalance_time",
                   "mean_psnr_dB", "startup_s", "wall_per_frame_beyond_startup_s")
FIDELITY_RANK = {"analytic": 0, "lt": 1, "at": 2}
DETAIL_RANK = {"predicted": 0, "counts": 1, "image": 2}
ACCURACY_AXES = ("sim.fidelity", "sim.detail")
_LABEL_KEY = re.compile(r"(?:^| )([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)*)=")
_QUANTITY = re.compile(r"^\s*([-+0-9.eE]+)\s*(\S+)\s*$")


def table(head, rows):
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def failed_note(rows):
    bad = [r for r in rows if r.get("status") != "ok"]
    if not bad:
        return ""
    by_error = {}
    for r in bad:
        by_error.setdefault(r["error"], []).append(r["label"])
    return "".join(f"{len(labels)} point{'s' if len(labels) > 1 else ''} failed (`{labels[0]}`"
                   f"{' and others' if len(labels) > 1 else ''}): {err}\n\n" for err, labels in by_error.items())


def axes_of(rows):
    """The swept keys, in the sweep's order: the keys of the points' labels."""
    keys = []
    for r in rows:
        for k in _LABEL_KEY.findall(r.get("label") or ""):
            if k not in keys:
                keys.append(k)
    return keys


def metric(r, name, frames):
    """A point's value of a metric, or None where it has none (not measured, or a failed point)."""
    if name.startswith("frames."):
        col = name[len("frames."):]
        vals = [f.get(col) for f in frames.get(r.get("point"), [])]
        vals = [v for v in vals if isinstance(v, (int, float)) and not math.isnan(v)]
        return sum(vals) / len(vals) if vals else None
    v = r.get(name)
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) and not math.isnan(v) else None


class Axis:
    """How one swept key is drawn: a number in the unit its values share ("8 Gb/s" -> 8, "Gb/s"), its
    base-unit column with an engineering formatter where units differ, a plain number, or categories."""

    def __init__(self, key, rows, units):
        self.key = key
        values = [r.get("cfg." + key) for r in rows if r.get("cfg." + key) is not None]
        si = [c for c in (rows[0].keys() if rows else []) if c.startswith(f"cfg.{key}[")]
        self.kind, self.unit, self.categories = "category", "", []
        parsed = [_QUANTITY.match(str(v)) for v in values]
        if si and values and all(parsed) and len({m.group(2) for m in parsed}) == 1:
            self.kind, self.unit = "quantity", parsed[0].group(2)
        elif si:
            self.kind, self.si, self.unit = "si", si[0], si[0][si[0].index("[") + 1:-1]
        elif values and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            self.kind = "number"
        else:
            for v in values:
                if str(v) not in self.categories:
                    self.categories.append(str(v))
        self.label = key + (f" ({self.unit})" if self.unit else "")

    def x(self, r):
        v = r.get("cfg." + self.key)
        if v is None:
            return None
        if self.kind == "quantity":
            m = _QUANTITY.match(str(v))
            return float(m.group(1)) if m else None
        if self.kind == "si":
            return r.get(self.si)
        if self.kind == "number":
            return v
        return self.categories.index(str(v)) if str(v) in self.categories else None

    def dress(self, ax, xs):
        ax.set_xlabel(self.label)
        if self.kind == "category":
            ax.set_xticks(range(len(self.categories)), self.categories)
            ax.set_xlim(-0.5, len(self.categories) - 0.5)
            return
        if self.kind == "si":
            ax.xaxis.set_major_formatter(EngFormatter(unit=self.unit))
        xs = [x for x in xs if x is not None]
        if xs and min(xs) > 0 and max(xs) / min(xs) >= 100:
            ax.set_xscale("log")
            if self.kind != "si":
                readable_log(ax.xaxis)
        elif self.kind != "si":
            ax.ticklabel_format(axis="x", useOffset=False, style="plain")
        if len(set(xs)) <= 8 and self.kind != "si":
            ax.set_xticks(sorted(set(xs)))
            ax.set_xticklabels([f"{x:g}" for x in sorted(set(xs))])


def readable_y(ax, ys):
    """A linear y axis with plain tick labels (no "+2.54e1" offset), and a span of at least 2% of the
    values' size, so a flat metric looks flat rather than noise magnified."""
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")
    ys = [y for y in ys if y is not None]
    if not ys:
        return
    lo, hi = min(ys), max(ys)
    mid, span = (lo + hi) / 2, max(hi - lo, 0.02 * max(abs(lo), abs(hi)), 1e-12)
    ax.set_ylim(mid - 0.6 * span, mid + 0.6 * span)


def readable_log(axis):
    """A log axis labelled in plain numbers at 1, 2 and 5 of each decade (0.002, 0.005, 0.01), not
    powers of ten alone."""
    plain = FuncFormatter(lambda v, _: f"{v:g}")
    axis.set_major_formatter(plain)
    axis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
    axis.set_minor_formatter(plain)


def axis_label(name, units):
    unit = units.get(name[len("frames."):] if name.startswith("frames.") else name, "")
    return name + (f" ({unit})" if unit else "")


def groups_by(rows, keys):
    """{(value of each key...): [rows]} in the rows' order."""
    out = {}
    for r in rows:
        out.setdefault(tuple(text(r, k) for k in keys), []).append(r)
    return out


def fmt(v):
    return "n/a" if v is None else f"{v:.4g}"


def sweep_section(rep, name, rows, frames, metrics, units):
    """The points of one sweep: a table of every point, and a plot of the metrics against each axis."""
    axes = axes_of(rows)
    good = [r for r in rows if r.get("status") == "ok"]
    rep.md.append(f"## Sweep `{name}`: {len(rows)} points" + (f" over {', '.join(f'`{a}`' for a in axes)}" if axes else "")
                  + "\n\n")
    rep.md.append(failed_note(rows))
    wanted = list(metrics) if metrics else list(DEFAULT_METRICS)
    shown = [m for m in wanted if any(metric(r, m, frames) is not None for r in good)]
    missing = [m for m in wanted if m not in shown]
    if missing:
        rep.md.append("Not measured in this sweep: " + ", ".join(f"`{m}`" for m in missing) + ".\n\n")
    rep.md.append(table(axes + [axis_label(m, units) for m in shown] + ["status"],
                            [[text(r, a) for a in axes] + [fmt(metric(r, m, frames)) for m in shown] + [r.get("status")]
                             for r in rows]) + "\n")
    if not good or not shown:
        return
    for key in axes:
        axis = Axis(key, good, units)
        others = [a for a in axes if a != key]
        groups = groups_by(good, others)
        cols = min(3, len(shown))
        nrows = math.ceil(len(shown) / cols)
        fig, grid = plt.subplots(nrows, cols, figsize=(4.6 * cols, 3.6 * nrows), squeeze=False)
        for i, m in enumerate(shown):
            ax = grid[i // cols][i % cols]
            ys_all = []
            for g, (values, rs) in enumerate(groups.items()):
                pts = sorted((axis.x(r), metric(r, m, frames)) for r in rs
                             if axis.x(r) is not None and metric(r, m, frames) is not None)
                if not pts:
                    continue
                xs, ys = zip(*pts)
                ys_all += ys
                # Markers smaller group by group, so a line drawn over an equal one leaves it in sight.
                ax.plot(xs, ys, marker="osD^v"[g % 5], markersize=max(3.0, 8 - 1.2 * g), color=f"C{g % 10}",
                        linestyle=("-", "--", "-.", ":")[g // 10 % 4], label=", ".join(values) or None)
            axis.dress(ax, [axis.x(r) for r in good])
            readable_y(ax, ys_all)
            ax.set_ylabel(axis_label(m, units))
            ax.grid(alpha=0.3)
        for j in range(len(shown), nrows * cols):
            grid[j // cols][j % cols].set_visible(False)
        if others:
            handles, labels = grid[0][0].get_legend_handles_labels()
            fig.legend(handles, labels, loc="lower center", ncol=min(4, len(labels)), fontsize=8,
                       title=", ".join(others), bbox_to_anchor=(0.5, 1.0))
        fig.tight_layout()
        safe = re.sub(r"[^A-Za-z0-9_.-]", "_", f"{name}_vs_{key}")
        rep.plot(fig, f"{safe}.png", f"Sweep {name}: {', '.join(shown)} against {key}"
                 + (f", a colour for each {', '.join(others)}" if others else ""))


def reference_rank(r):
    """How accurate a point's timing is: fidelity first, then detail (auto counts as its choice)."""
    fid = r.get("fidelity_auto_choice") or text(r, "sim.fidelity")
    return FIDELITY_RANK.get(fid, -1), DETAIL_RANK.get(text(r, "sim.detail"), -1)


def frame_cost(r):
    """A point's wall time a frame beyond start-up, and whether it is the whole run's a frame instead (True
    where the run has no figure beyond start-up: one frame, or made before start-up was recorded)."""
    beyond = r.get("wall_per_frame_beyond_startup_s")
    if beyond is not None:
        return beyond, False
    whole = r.get("wall_per_frame_s")
    return whole, whole is not None


def speed_accuracy(rep, name, rows, frames):
    """Wall time a frame against frame-time error, for a sweep with a fidelity or detail axis: each point
    against the most accurate point (fidelity, then detail) of the same other axes' values."""
    axes = axes_of(rows)
    if not any(a in axes for a in ACCURACY_AXES):
        return
    good = [r for r in rows if r.get("status") == "ok"]
    others = [a for a in axes if a not in ACCURACY_AXES]
    rep.md.append(f"### Sweep `{name}`: the simulator's speed against its accuracy\n\n"
                  "Frame-time error: the mean over frames of |frame time - the reference's| / the reference's, in %, "
                  "the reference being the most accurate point (fidelity, then detail) of the same "
                  + (", ".join(f"`{a}`" for a in others) if others else "sweep") +
                  ". Wall time a frame: a frame's cost beyond start-up, (the run's wall time - its start-up) / "
                  "(its frames - 1), the start-up being the wall time until its first frame was done (opening the "
                  "scene, loading its images, the first frame), as scripts/bench parts them; where a run has no "
                  "such figure (one frame), its wall time / its frames, start-up included, marked *.\n\n")
    markers = {"analytic": "o", "lt": "s", "at": "^", "auto": "D"}
    colours = {"predicted": "C0", "counts": "C1", "image": "C2"}
    psnr = [r for r in good if r.get("mean_psnr_dB") is not None]  # image detail against the ground truth
    fig, axs = plt.subplots(1, 2 if psnr else 1, figsize=(12 if psnr else 7, 4.5), squeeze=False)
    ax = axs[0][0]
    body = []
    for values, rs in groups_by(good, others).items():
        ref = max(rs, key=reference_rank)
        tref = [f.get("frame_time_ms") for f in frames.get(ref["point"], [])]
        for r in rs:
            t = [f.get("frame_time_ms") for f in frames.get(r["point"], [])]
            errs = [abs(a - b) / b * 100 for a, b in zip(t, tref) if a is not None and b]
            err = sum(errs) / len(errs) if errs else None
            wall, whole = frame_cost(r)
            fid, det = text(r, "sim.fidelity"), text(r, "sim.detail")
            if wall is not None and err is not None:
                ax.scatter(max(wall, 1e-4), max(err, 1e-4), marker=markers.get(fid, "x"), color=colours.get(det, "k"),
                           s=50)
            if psnr and wall is not None and r.get("mean_psnr_dB") is not None:
                axs[0][1].scatter(max(wall, 1e-4), r["mean_psnr_dB"], marker=markers.get(fid, "x"),
                                  color=colours.get(det, "k"), s=50)
            body.append([text(r, a) for a in others]
                        + [fid, det, fmt(r.get("startup_s")), fmt(wall) + ("*" if whole else ""), fmt(err)]
                        + ([fmt(r.get("mean_psnr_dB"))] if psnr else []) + ["yes" if r is ref else ""])
    for fid in sorted({text(r, "sim.fidelity") for r in good}, key=lambda f: FIDELITY_RANK.get(f, 9)):
        ax.scatter([], [], marker=markers.get(fid, "x"), color="gray", label=f"fidelity {fid}")
    for det in sorted({text(r, "sim.detail") for r in good}, key=lambda d: DETAIL_RANK.get(d, 9)):
        ax.plot([], [], color=colours.get(det, "k"), linewidth=6, label=f"detail {det}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    readable_log(ax.xaxis)
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.set_xlabel("simulation wall time a frame beyond start-up (s)")
    ax.set_ylabel("frame-time error (%)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    if psnr:
        a2 = axs[0][1]
        a2.set_xscale("log")
        readable_log(a2.xaxis)
        a2.set_xlabel("simulation wall time a frame beyond start-up (s)")
        a2.set_ylabel("PSNR against the ray-cast ground truth (dB)")
        a2.grid(alpha=0.3)
    rep.plot(fig, f"{re.sub(r'[^A-Za-z0-9_.-]', '_', name)}_speed_vs_accuracy.png",
             f"Sweep {name}: simulation wall time a frame beyond start-up against frame-time error against the "
             f"reference, a marker "
             f"a fidelity, a colour a detail (an error of 0.0001%: exact, the reference itself)"
             + ("; right, the image detail's PSNR against the ground truth" if psnr else ""))
    rep.md.append(table(others + ["fidelity", "detail", "start-up s", "wall s a frame beyond start-up",
                                  "frame-time error %"] + (["PSNR dB"] if psnr else []) + ["reference"], body)
                  + "\n")
