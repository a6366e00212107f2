"""A sweep's results: one row a point (results.csv, results.sqlite) from its run folders.

A point is finished when its run folder OUT/runs/ID exists: `warpengine-sim run` assembles the folder
under a staging name and renames it into place only when complete. Its manifest.json names the build
that made it (git_revision, sim_hash); a point finished by another build is stale. A failed point
leaves OUT/logs/ID.failed (exit code and last error line) and no run folder.

A figure not measured is None: an empty cell in results.csv, NULL in results.sqlite, never -1. A
key with a unit has two columns: cfg.KEY, its text ("8 Gb/s"), and cfg.KEY[UNIT], its value in the
base unit (8e9 / 8 = 1e9 for cfg.ring.bandwidth[B/s]), as `warpengine-sim config values` gives them.
"""
import csv
import json
import os
import re
import sqlite3
import subprocess

RUN_FILES = ("summary.json", "stats.csv", "config.yaml", "manifest.json")
# The columns a sweep adds to each point's summary.json figures: name -> (unit, description). The
# simulator's own figures are described in OUT/figures.json (`warpengine-sim stats docs --json`).
POINT_COLUMNS = {
    "wall_time_s": ("s", "the run's wall time, from its manifest.json"),
    "wall_per_frame_s": ("s", "wall time / frames, start-up included"),
    "startup_s": ("s", "start-up: the wall time until the first frame was done (opening the scene, loading its "
                       "images, the first frame), manifest.json's first_frame_wall_s; scripts/bench's 1-frame run"),
    "wall_per_frame_beyond_startup_s": ("s", "a frame's cost beyond start-up: (wall time - start-up) / (frames - 1), "
                                             "as scripts/bench counts it; empty for a run of one frame"),
    "mean_frame_time_ms": ("ms", "frame_time_ms, mean over frames"),
}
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


def read_frames(run_dir, name="stats.csv"):
    """A run's CSV table as dicts: stats.csv (a row a frame), nodes.csv or links.csv; [] for one the run lacks."""
    path = os.path.join(run_dir, name)
    if not os.path.isfile(path):  # nodes.csv and links.csv came after stats.csv
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# The per-point tables of results.sqlite beyond points: table name -> the run's CSV it comes from.
ROW_TABLES = {"frames": "stats.csv", "nodes": "nodes.csv", "links": "links.csv"}


def read_summary(run_dir):
    """summary.json; an undefined figure is None. Builds before the JSON library wrote a non-finite
    figure as inf or nan, which JSON lacks: read as None too."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        text = f.read()
    try:
        return json.loads(text, parse_constant=lambda _: None)
    except ValueError:
        return json.loads(re.sub(r"(?<=: )-?(inf|nan)\b", "null", text))


def config_columns(sim, run_dirs):
    """{run folder: {"cfg.KEY": value, "cfg.KEY[UNIT]": number}} of the resolved config.yaml of each
    run folder, from one `SIM config values` call."""
    run_dirs = list(run_dirs)
    if not run_dirs:
        return {}
    r = subprocess.run([sim, "config", "values"] + [os.path.join(d, "config.yaml") for d in run_dirs],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{sim} config values: {(r.stderr.strip().splitlines() or ['exit code ' + str(r.returncode)])[-1]}")
    out = {}
    for d, line in zip(run_dirs, r.stdout.splitlines()):
        out[d] = {"cfg." + k: ("true" if v else "false") if isinstance(v, bool) else v for k, v in json.loads(line).items()}
    return out


def beyond_startup(manifest, frames):
    """(start-up s, s a frame beyond it) of a run: its wall time until the first frame was done, and the
    rest of its wall time over the other frames; None where the run has no such figure (one frame, or a
    run made before first_frame_wall_s was recorded)."""
    wall, first = manifest.get("wall_time_s"), manifest.get("first_frame_wall_s")
    if not isinstance(wall, (int, float)) or not isinstance(first, (int, float)):
        return None, None
    return first, (max(wall - first, 0.0) / (frames - 1) if frames > 1 else None)


def point_row(point_id, label, run_dir, cfg_columns):
    """The figures of a finished point: summary.json, wall time, mean frame time, resolved config
    (cfg_columns: its config_columns)."""
    row = {"point": point_id, "label": label, "status": "ok", "error": ""}
    row.update(read_summary(run_dir))
    manifest = read_manifest(run_dir)
    frames = read_frames(run_dir)
    row["git_revision"], row["sim_hash"] = build_of(manifest)
    row["wall_time_s"] = manifest.get("wall_time_s")
    row["wall_per_frame_s"] = row["wall_time_s"] / len(frames) if frames and row["wall_time_s"] is not None else None
    row["startup_s"], row["wall_per_frame_beyond_startup_s"] = beyond_startup(manifest, len(frames))
    times = [float(r["frame_time_ms"]) for r in frames if r.get("frame_time_ms")]
    row["mean_frame_time_ms"] = sum(times) / len(times) if times else None
    for k in ("fidelity_auto_choice", "fidelity_auto_error_pct"):
        if k in manifest:
            row[k] = manifest[k]
    row.update(cfg_columns)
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


def write_figures(out_dir, sim):
    """OUT/figures.json: every figure's name, unit and description, from the simulator's table."""
    r = subprocess.run([sim, "stats", "docs", "--json"], capture_output=True, text=True)
    if r.returncode != 0:  # a simulator without the table (an older build): the report labels by name only
        return
    figures = json.loads(r.stdout)
    figures["point"] = [{"name": k, "unit": u, "description": d} for k, (u, d) in POINT_COLUMNS.items()]
    def write(tmp):
        with open(tmp, "w") as f:
            json.dump(figures, f, indent=1)

    _atomic(os.path.join(out_dir, "figures.json"), write)


def figure_units(folders):
    """{figure name: unit} from the result folders' figures.json, and the sweep's own columns."""
    units = {k: u for k, (u, _) in POINT_COLUMNS.items()}
    for d in folders:
        try:
            with open(os.path.join(d, "figures.json")) as f:
                for scope in json.load(f).values():
                    units.update({x["name"]: x["unit"] for x in scope})
        except (OSError, ValueError):
            pass
    return units


def ok(rows):
    """The points that finished."""
    return [r for r in rows if r.get("status") == "ok"]


def cfg(r, key):
    """A point's config value as text ("" where it has none)."""
    v = r.get("cfg." + key)
    return "" if v is None else str(v)


def _same(text, want):
    if text == str(want):
        return True
    try:
        return float(text) == float(want)  # 1 and 1.0, 0.25 and "0.25"
    except ValueError:
        return False


def find(rows, **want):
    """The first row whose config has every value wanted (key dots written __: host__mode="oc"); None."""
    for r in rows:
        if all(_same(cfg(r, k.replace("__", ".")), v) for k, v in want.items()):
            return r
    return None


def after_first(frames, column):
    """A column's values over a point's frames after frame 0 (which loads every tile it needs from
    the host, a start a warm walk does not have), the frames not measured left out."""
    return [f[column] for f in frames[1:] if f.get(column) is not None]


def write_tables(out_dir, rows, frames, per_point=None):
    """results.csv (a row a point) and results.sqlite (tables points, frames and every table of
    `per_point`, {table: {point id: [rows]}}, such as nodes and links), atomically."""
    cols = _columns(rows) or ["point", "label", "status", "error"]  # no point finished yet: the header alone
    tables = {"frames": frames, **(per_point or {})}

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
        for name, by_point in tables.items():
            tcols = []
            for table_rows in by_point.values():
                for r in table_rows[:1]:
                    tcols += [k for k in r if k not in tcols]
            if not tcols:
                continue
            db.execute(f"CREATE TABLE {name} (point, {', '.join(q(c) for c in tcols)})")
            for pid, table_rows in sorted(by_point.items()):
                db.executemany(f"INSERT INTO {name} VALUES (?, {', '.join('?' for _ in tcols)})",
                               [[pid] + [_sql(r.get(c)) for c in tcols] for r in table_rows])
        db.commit()
        db.close()

    _atomic(os.path.join(out_dir, "results.csv"), csv_out)
    _atomic(os.path.join(out_dir, "results.sqlite"), db_out)


def _sql(v):
    """Numbers as numbers, an empty cell (a figure not measured) as NULL, everything else as text."""
    if v is None or v == "":
        return None
    if isinstance(v, (int, float)):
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


CFG_SI = re.compile(r"^cfg\.(.+)\[(.+)\]$")


class Tables:
    """One sweep's tables, from its result folder's results.sqlite (a figure not measured is None).

    name    the sweep's name (its points.json), else the folder's
    folders the result folders read (several when a sweep ran in parts: load_all)
    points  a dict a point, failed ones too: results.csv's row (status, error, label, every figure
            of summary.json, wall time, git_revision, sim_hash, cfg.* columns)
    frames  a dict a frame of every finished point: its stats.csv row, its point's id in "point"
    config  {point id: {key: value}}, each finished point's resolved config: a key with a unit as
            a float in its SI base unit (ring.bandwidth 1e9, in B/s), the others as read (nodes 4,
            host.mode "vfc", sim.trace False)
    units   {config key: its SI unit}, for the keys with one ("ring.bandwidth": "B/s")
    figures {figure name: unit}, from the folder's figures.json and the sweep's own columns
    nodes   a dict a node a frame of every finished point: its nodes.csv row (work, waits by cause), "point"
    links   a dict a link a frame: its links.csv row (AGP, ring links, tile-cache ports: busy, bytes, queue)
    tables  {table name: [rows]}: every table of results.sqlite, points and frames among them
    """

    def __init__(self, name, folders, tables, figures):
        self.name, self.folders, self.tables, self.figures = name, list(folders), tables, figures
        self.points = tables.get("points", [])
        self.frames = tables.get("frames", [])
        self.nodes = tables.get("nodes", [])
        self.links = tables.get("links", [])
        self.units, self.config = {}, {}
        for r in self.points:
            if r.get("status") != "ok":
                continue
            cfg = {}
            for col, v in r.items():
                if not col.startswith("cfg."):
                    continue
                m = CFG_SI.match(col)
                if m:
                    self.units[m.group(1)] = m.group(2)
                    cfg[m.group(1)] = None if v is None else float(v)
                elif col[4:] not in cfg:
                    cfg[col[4:]] = {"true": True, "false": False}.get(v, v) if isinstance(v, str) else v
            self.config[r["point"]] = cfg

    def frames_of(self, point):
        """The frames of one point, in order."""
        return [f for f in self.frames if f.get("point") == point]

    def frames_by_point(self):
        """{point id: [its frames, in order]}."""
        out = {}
        for f in self.frames:
            out.setdefault(f.get("point"), []).append(f)
        return out

    def to_pandas(self):
        """{"points", "frames", "config", and every other table: a pandas DataFrame} (needs pandas);
        config is a row a point, indexed by its id, a column a key in SI."""
        import pandas as pd  # optional: the rest of weexp needs only the standard library
        out = {k: pd.DataFrame(v) for k, v in self.tables.items()}
        out.setdefault("points", pd.DataFrame(self.points))
        out.setdefault("frames", pd.DataFrame(self.frames))
        out["config"] = pd.DataFrame.from_dict(self.config, orient="index")
        return out

    def __repr__(self):
        return (f"<weexp.results.Tables {self.name!r}: {len(self.points)} points, {len(self.frames)} frames, "
                f"tables {sorted(self.tables)}>")


def _read_db(folder):
    db_path = os.path.join(folder, "results.sqlite")
    if not os.path.isfile(db_path):
        raise FileNotFoundError(f"{folder}: expected a sweep result folder (with results.sqlite)")
    db = sqlite3.connect(db_path)
    try:
        db.row_factory = sqlite3.Row
        names = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table' ORDER BY name")]
        tables = {}
        for t in names:
            order = " ORDER BY point, frame" if t == "frames" else ""
            tables[t] = [dict(r) for r in db.execute(f'SELECT * FROM "{t}"{order}')]
    finally:
        db.close()
    return tables


def sweep_name(folder):
    """The sweep's name (its points.json), else the folder's name."""
    try:
        with open(os.path.join(folder, "points.json")) as f:
            return json.load(f)["name"]
    except (OSError, ValueError, KeyError):
        return os.path.basename(os.path.normpath(folder))


def load(folder):
    """The tables of a sweep's result folder (scripts/sweep's --out, results/NAME): a Tables, whose
    points, frames and config (each point's, in SI) are lists and dicts of the standard library.
    FileNotFoundError for a folder without results.sqlite."""
    return Tables(sweep_name(folder), [folder], _read_db(folder), figure_units([folder]))


def load_all(folders):
    """{sweep name: Tables} of several result folders; folders of one sweep's name are put together
    (a sweep run in parts). A folder without results.sqlite is left out."""
    parts = {}
    for d in folders:
        if os.path.isfile(os.path.join(d, "results.sqlite")):
            parts.setdefault(sweep_name(d), []).append(d)
    out = {}
    for name, ds in parts.items():
        merged = {}
        for d in ds:
            for t, rows in _read_db(d).items():
                merged.setdefault(t, []).extend(rows)
        out[name] = Tables(name, ds, merged, figure_units(ds))
    return out
