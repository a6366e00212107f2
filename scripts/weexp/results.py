"""A sweep's results: one row a point (results.csv, results.sqlite) from its run folders.

A point is finished when its run folder OUT/runs/ID exists: `warpengine-sim run` assembles the folder
under a staging name and renames it into place only when complete. Its manifest.json names the build
that made it (git_revision, sim_hash); a point finished by another build is stale. A failed point
leaves OUT/logs/ID.failed (exit code and last error line) and no run folder.
"""
import csv

import json
import os
import re
import sqlite3

import yaml

RUN_FILES = ("summary.json", "stats.csv", "config.yaml", "manifest.json")
# Hex ids and hashes stay text in results.sqlite: one that happens to be all digits is no number.
TEXT_COLUMNS = ("point", "git_revision", "sim_hash")


class OutputRefused(Exception):
    """An --out that holds what this program did not write, or cannot be a folder."""


def check_output(out, marker, what):
    """Refuses, before any work, an --out that is not free, empty, or an earlier `what` folder:
    one that holds `marker` (a file only that folder has). Returns the folder's absolute path."""
    if not out:
        raise OutputRefused("--out '': expected a folder path")
    path = os.path.abspath(out)
    shown = path.encode("unicode_escape").decode("ascii")
    if os.path.islink(path) and not os.path.exists(path):
        raise OutputRefused(f"--out {shown}: is a dangling symlink")
    if os.path.lexists(path) and not os.path.isdir(path):
        raise OutputRefused(f"--out {shown}: is not a folder; refusing to write into it")
    if os.path.isdir(path):
        home = os.path.expanduser("~")
        if os.path.realpath(path) in (os.path.realpath(home), os.path.realpath(os.sep)):
            raise OutputRefused(f"--out {shown}: is the home or root folder; expected a folder of its own")
        if os.listdir(path) and not os.path.isfile(os.path.join(path, marker)):
            raise OutputRefused(f"--out {shown}: is a folder that is not a {what} (no {marker} in it); "
                                "refusing to write into it: choose a new path")
    parent = os.path.dirname(path)
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise OutputRefused(f"--out {shown}: its parent {parent} is not a folder")
    return path


def finished(run_dir):
    return all(os.path.isfile(os.path.join(run_dir, f)) for f in RUN_FILES)


def build_of(manifest):
    """The build a manifest (or `warpengine-sim build-info`) names: (git_revision, sim_hash); None for a field
    it lacks (a run made before sim_hash was recorded), which matches no build."""
    return manifest.get("git_revision"), manifest.get("sim_hash")


def read_manifest(run_dir):
    """The run's manifest.json; {} where it is not JSON (edited by hand), whose build then matches none."""
    try:
        with open(os.path.join(run_dir, "manifest.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def flatten(tree, prefix=""):
    out = {}
    for k, v in tree.items():
        name = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, dict):
            out.update(flatten(v, name))
        elif isinstance(v, bool):
            out[name] = "true" if v else "false"
        else:
            out[name] = v
    return out


def read_frames(run_dir):
    with open(os.path.join(run_dir, "stats.csv"), newline="") as f:
        return list(csv.DictReader(f))


def point_row(point_id, label, run_dir):
    """The figures of a finished point: summary.json, wall time, mean frame time, resolved config."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        row = {"point": point_id, "label": label, "status": "ok", "error": ""}
        # Earlier builds wrote an imbalance over an idle node as inf or nan, which JSON lacks (now null).
        text = re.sub(r"(?<=: )(-?)(inf|nan)\b", lambda m: m.group(1) + "Infinity" if m.group(2) == "inf" else "NaN", f.read())
        row.update(json.loads(text))
    manifest = read_manifest(run_dir)
    frames = read_frames(run_dir)
    row["git_revision"], row["sim_hash"] = build_of(manifest)
    row["wall_time_s"] = manifest.get("wall_time_s", 0.0)
    row["wall_per_frame_s"] = row["wall_time_s"] / len(frames) if frames else 0.0
    times = [float(r["frame_time_ms"]) for r in frames]
    row["mean_frame_time_ms"] = sum(times) / len(times) if times else 0.0
    for k in ("fidelity_auto_choice", "fidelity_auto_error_pct"):
        if k in manifest:
            row[k] = manifest[k]
    with open(os.path.join(run_dir, "config.yaml")) as f:
        cfg = flatten(yaml.safe_load(f) or {})
    for k, v in cfg.items():
        row["cfg." + k] = v
    return row, frames


def failed_row(point_id, label, overrides, reason):
    row = {"point": point_id, "label": label, "status": "failed", "error": reason}
    for k, v in overrides:
        row["cfg." + k] = v
    return row


def _atomic(path, write):
    tmp = f"{path}.partial-{os.getpid()}"
    if os.path.exists(tmp):
        os.remove(tmp)
    write(tmp)
    os.replace(tmp, path)


def _columns(rows):
    cols = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    first = [c for c in cols if not c.startswith("cfg.")]
    return first + sorted(c for c in cols if c.startswith("cfg."))


def write_tables(out_dir, rows, frames):
    """results.csv (a row a point) and results.sqlite (tables points and frames), atomically."""
    cols = _columns(rows)

    def csv_out(tmp):
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=cols, restval="")
            w.writeheader()
            w.writerows(rows)

    def db_out(tmp):
        db = sqlite3.connect(tmp)
        q = lambda c: '"' + c.replace('"', '""') + '"'
        db.execute(f"CREATE TABLE points ({', '.join(q(c) for c in cols)})")
        db.executemany(f"INSERT INTO points VALUES ({', '.join('?' for _ in cols)})",
                       [[r.get(c) if c in TEXT_COLUMNS else _sql(r.get(c)) for c in cols] for r in rows])
        fcols = []
        for fr in frames.values():
            for r in fr:
                for k in r:
                    if k not in fcols:
                        fcols.append(k)
                break
        if fcols:
            db.execute(f"CREATE TABLE frames (point, {', '.join(q(c) for c in fcols)})")
            for pid, fr in sorted(frames.items()):
                db.executemany(f"INSERT INTO frames VALUES (?, {', '.join('?' for _ in fcols)})",
                               [[pid] + [_sql(r.get(c)) for c in fcols] for r in fr])
        db.commit()
        db.close()

    _atomic(os.path.join(out_dir, "results.csv"), csv_out)
    _atomic(os.path.join(out_dir, "results.sqlite"), db_out)


def _sql(v):
    """Numbers as numbers, everything else as text."""
    if v is None or isinstance(v, (int, float)):
        return v
    if isinstance(v, bool):
        return int(v)
    s = str(v)
    try:
        return int(s)
    except ValueError:
        pass
    try:
        return float(s)
    except ValueError:
        return s


