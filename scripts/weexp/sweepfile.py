"""Sweep files: a base config, fixed overrides and axes, read with line numbers for every error.

    name: efficiency                 # optional; default: the file's stem
    base: ../warpengine.yaml         # optional config file, relative to this file (default: built-in defaults)
    set:                             # optional overrides of every point (nested or dotted keys)
      sim.frames: 8
    axes:                            # one axis a key: a list, or a range {from, to, step} (inclusive)
      scene.name: [town, helicopter, room]
      nodes: {from: 4, to: 32, step: 4}
      ring.bandwidth: {from: 8 Gb/s, to: 64 Gb/s, step: 8 Gb/s}   # a quantity's range in one unit
    zip:                             # optional groups of keys that move together (equal-length lists);
      - {output.resolution: [VGA, HDTV], nodes: [4, 32]}   # each group is one more axis
    combine: product                 # product (default) or zip (every axis moves together)
    run_args: [--no-truth]           # optional extra arguments of `warpengine-sim run`
    full:                            # optional: the paper's size, which `scripts/sweep --full` applies
      sim.frames: 0                  #   a value: replaces or adds the key in set
      scene.scale: [1, 1.78]         #   a list (or range): an axis's values instead of its own

A point is the base config, `set`, then one value of every axis; with --full, `full` first amends
both (a list replaces an axis's values, as many as its zip group has), and --set still comes last. Errors raise SweepError with
"file:line: key: [what; ]expected ...", before anything is queued or written: a file that is not
UTF-8, a YAML alias (an anchor's copies multiply without bound), a key given twice, a non-finite
range, more than MAX_POINTS points, a name that is not one folder under results/, a point twice.
"""
import hashlib
import itertools
import json
import math
import os
import re

import yaml

MAX_POINTS = 10000


class SweepError(Exception):
    pass


TOP_KEYS = ("name", "base", "set", "axes", "zip", "combine", "run_args", "full")


def _shown(text):
    """Text for a one-line message: as it is when short and printable, else quoted, escaped and cut."""
    text = str(text)
    if len(text) <= 80 and text.isprintable():
        return text
    quoted = "'" + text[:80].encode("unicode_escape").decode("ascii").replace("'", "\\'")
    return quoted + (f"...' ({len(text)} characters)" if len(text) > 80 else "'")


class _KnownKeys:
    """`config list`'s keys, in which a last part KEY (scene.options.KEY) stands for any name."""

    def __init__(self, keys):
        self.keys = set(keys)
        self.families = {k[:-len("KEY")] for k in self.keys if k.endswith(".KEY")}

    def __contains__(self, key):
        head, _, last = key.rpartition(".")
        return key in self.keys or (bool(last) and head + "." in self.families)


def _err(path, node, key, expected, what=None):
    line = node.start_mark.line + 1 if node is not None else 1
    return SweepError(f"{path}:{line}: {_shown(key)}: {what + '; ' if what else ''}expected {expected}")


def _scalar(path, node, key):
    if not isinstance(node, yaml.ScalarNode):
        raise _err(path, node, key, "a value (number, word or quantity with a unit)")
    if node.tag == "tag:yaml.org,2002:str":
        return node.value
    try:
        return yaml.safe_load(yaml.serialize(node))
    except (yaml.YAMLError, ValueError) as e:  # a tag PyYAML cannot build (!!python/..., !!int on a word)
        raise _err(path, node, key, "a plain value", f"tag {_shown(node.tag)} ({type(e).__name__})") from None


def _text(value):
    """A value as `--set KEY=VALUE` takes it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _mapping(path, node, key, prefix=""):
    """The (key, value) node pairs of a mapping whose keys are distinct (PyYAML keeps both of a pair)."""
    if not isinstance(node, yaml.MappingNode):
        raise _err(path, node, key, "a mapping")
    first = {}
    for k, _ in node.value:
        if not isinstance(k, yaml.ScalarNode):
            continue
        if k.value in first:
            raise _err(path, k, f"{prefix}.{k.value}" if prefix else k.value, "each key once",
                       f"given a second time (first at line {first[k.value]})")
        first[k.value] = k.start_mark.line + 1
    return node.value


def _flatten(path, node, prefix, out):
    """Nested or dotted keys to {dotted.key: (value, node)}."""
    for k, v in _mapping(path, node, prefix or "set", prefix):
        name = f"{prefix}.{k.value}" if prefix else k.value
        if name in out:  # dotted and nested: `ring.bandwidth:` and `ring: {bandwidth:}`
            first = out[name][1].start_mark.line + 1
            raise _err(path, k, name, "each key once", f"given a second time (first at line {first})")
        if isinstance(v, yaml.MappingNode):
            _flatten(path, v, name, out)
        else:
            out[name] = (_text(_scalar(path, v, name)), v)


_QUANTITY = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*")


def _quantity(path, node, key):
    """A range bound: (number, unit), the unit "" for a plain number. A key with a dimension takes
    its unit with the value (8 Gb/s), so a range over it is written in one: {from: 8 Gb/s, ...}."""
    v, unit = _scalar(path, node, key), ""
    if isinstance(v, str) and node.style is None:  # 1e-300 (a word to PyYAML's YAML 1.1 rules), 8 Gb/s
        m = _QUANTITY.fullmatch(v)
        if m:
            number, unit = m.groups()
            v = int(number) if re.fullmatch(r"[-+]?\d+", number) else float(number)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise _err(path, node, key, "a number, or a number with a unit (8 Gb/s)")
    if not math.isfinite(v):
        raise _err(path, node, key, "a finite number", f"{v} is not finite")
    return v, unit


def _axis_values(path, node, key):
    if isinstance(node, yaml.SequenceNode):
        if not node.value:
            raise _err(path, node, key, "a non-empty list of values")
        return [_text(_scalar(path, v, key)) for v in node.value]
    if isinstance(node, yaml.MappingNode):
        fields = {k.value: v for k, v in _mapping(path, node, key, key)}
        if set(fields) != {"from", "to", "step"}:
            raise _err(path, node, key, "a list of values or a range {from: A, to: B, step: S}")
        (a, ua), (b, ub), (s, us) = (_quantity(path, fields[f], f"{key}.{f}") for f in ("from", "to", "step"))
        if not ua == ub == us:
            raise _err(path, node, key, "from, to and step in one unit",
                       f"units {', '.join(repr(u) if u else 'none' for u in (ua, ub, us))}")
        unit = f" {ua}" if ua else ""
        if s <= 0 or b < a:
            raise _err(path, node, key, "a range with step > 0 and to >= from")
        span = (b - a) / s  # inf past the floats (a step of 1e-300 over a wide range)
        if not span < MAX_POINTS:
            raise _err(path, node, key, f"at most {MAX_POINTS} points", f"{span + 1:.6g} points")
        count = int(span + 1e-9) + 1
        vals = [a + i * s for i in range(count)]
        if all(isinstance(x, int) for x in (a, b, s)):
            return [str(int(v)) + unit for v in vals]
        return [_text(round(v, 12)) + unit for v in vals]
    raise _err(path, node, key, "a list of values or a range {from: A, to: B, step: S}")


def _full(path, node):
    """The `full` mapping's (scalars {key: (value, node)}, lists {key: ([values], node)}), dotted keys."""
    scalars, lists = {}, {}
    if node is None:
        return scalars, lists
    for k, v in _mapping(path, node, "full"):
        if isinstance(v, (yaml.SequenceNode, yaml.MappingNode)):
            lists[k.value] = (_axis_values(path, v, f"full.{k.value}"), k)
        else:
            scalars[k.value] = (_text(_scalar(path, v, f"full.{k.value}")), k)
    return scalars, lists


def _full_axes(path, groups, lists, scalars):
    """The axis groups with `full`'s lists in place of their keys' values; a key no axis moves takes
    no list, and an axis key no value (it would be overridden by the axis anyway)."""
    axis_keys = {key for g in groups for key, _ in g}
    for key, (_, node) in scalars.items():
        if key in axis_keys:
            raise _err(path, node, f"full.{key}", "a list of values (an axis moves this key)")
    for key, (_, node) in lists.items():
        if key not in axis_keys:
            raise _err(path, node, f"full.{key}", "a single value (no axis moves this key), or an axis key")
    out = []
    for g in groups:
        g = [(key, lists[key][0] if key in lists else vals) for key, vals in g]
        if len({len(vals) for _, vals in g}) > 1:
            key = next(k for k, _ in g if k in lists)
            raise _err(path, lists[key][1], f"full.{key}", "as many values as the other keys of its zip group")
        out.append(g)
    return out


class _Loader(yaml.SafeLoader):
    """Composes a sweep file's nodes, refusing aliases: copies of an anchor multiply without bound."""

    def __init__(self, text, path):
        super().__init__(text)
        self.path, self.keys = path, []

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            key = ".".join(k for k in self.keys if k) or "sweep file"
            raise SweepError(f"{self.path}:{event.start_mark.line + 1}: {_shown(key)}: YAML alias "
                             f"*{_shown(event.anchor)}; expected values written out (no anchors and aliases)")
        self.keys.append(index.value if isinstance(index, yaml.ScalarNode) else None)
        try:
            return super().compose_node(parent, index)
        finally:
            self.keys.pop()


def _not_utf8(data):
    """Where bytes stop being UTF-8: (line, byte), or None."""
    try:
        data.decode("utf-8")
        return None
    except UnicodeDecodeError as e:
        return data.count(b"\n", 0, e.start) + 1, data[e.start]


class Sweep:
    """A parsed sweep file: its points, each an ordered list of (key, value) overrides."""

    def __init__(self, path, config_keys=None, extra_sets=(), full=False):
        self.path, self.full = path, full
        with open(path, "rb") as f:
            data = f.read()
        bad = _not_utf8(data)
        if bad:
            raise SweepError(f"{path}:{bad[0]}: sweep file: byte 0x{bad[1]:02x} is not UTF-8; expected UTF-8 text")
        loader = _Loader(data.decode("utf-8"), path)
        try:
            root = loader.get_single_node()  # a second document is an error too
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            line = mark.line + 1 if mark else 1
            raise SweepError(f"{path}:{line}: sweep file: expected YAML ({getattr(e, 'problem', e)})") from None
        except RecursionError:
            raise SweepError(f"{path}:1: sweep file: nested too deeply; expected YAML a person wrote") from None
        finally:
            loader.dispose()
        if root is None:
            raise SweepError(f"{path}:1: sweep file: expected a mapping with 'axes' (empty file)")
        fields = {}
        for k, v in _mapping(path, root, "sweep file"):
            if k.value not in TOP_KEYS:
                raise _err(path, k, k.value, "one of " + ", ".join(TOP_KEYS))
            fields[k.value] = (k, v)
        self.name = os.path.splitext(os.path.basename(path))[0]
        if "name" in fields:
            self.name = str(_scalar(path, fields["name"][1], "name"))
        # The results folder results/NAME and the Slurm job's name: one folder, one line.
        if self.name in ("", ".", "..") or "/" in self.name or "\\" in self.name or not self.name.isprintable():
            raise _err(path, fields["name"][1] if "name" in fields else None, "name",
                       "a folder name (no /, not . or ..) for results/NAME",
                       f"{_shown(repr(self.name))} is not one folder")
        self.base = None
        if "base" in fields:
            b = str(_scalar(path, fields["base"][1], "base"))
            self.base = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), b))
            if not os.path.isfile(self.base):
                raise _err(path, fields["base"][1], "base", f"an existing config file ({self.base} not found)")
        fixed = {}
        if "set" in fields:
            _flatten(path, fields["set"][1], "", fixed)
        scalars, lists = _full(path, fields.get("full", (None, None))[1])
        if full:
            if "full" not in fields:
                raise _err(path, root, "full", "a 'full' mapping (the paper's size) for --full")
            fixed.update(scalars)
        for assignment in extra_sets:
            key, eq, value = assignment.partition("=")
            if not eq or not key:
                raise SweepError(f"--set {assignment}: expected KEY=VALUE")
            fixed[key] = (value, None)
        self.combine = "product"
        if "combine" in fields:
            self.combine = str(_scalar(path, fields["combine"][1], "combine"))
            if self.combine not in ("product", "zip"):
                raise _err(path, fields["combine"][1], "combine", "product or zip")
        self.run_args = []
        if "run_args" in fields:
            node = fields["run_args"][1]
            if not isinstance(node, yaml.SequenceNode):
                raise _err(path, node, "run_args", "a list of arguments")
            self.run_args = [str(_scalar(path, v, "run_args")) for v in node.value]
        # Axes: a list of groups, each a list of (key, values) that move together.
        groups, nodes = [], {}
        if "axes" in fields:
            for k, v in _mapping(path, fields["axes"][1], "axes"):
                groups.append([(k.value, _axis_values(path, v, k.value))])
                nodes[k.value] = k
        if "zip" in fields:
            znode = fields["zip"][1]
            items = znode.value if isinstance(znode, yaml.SequenceNode) else [znode]
            for g in items:
                group = []
                for k, v in _mapping(path, g, "zip"):
                    group.append((k.value, _axis_values(path, v, k.value)))
                    nodes[k.value] = k
                lengths = {len(vals) for _, vals in group}
                if len(lengths) > 1:
                    raise _err(path, g, "zip", "lists of equal length in a zip group")
                groups.append(group)
        if not groups:
            raise _err(path, root, "axes", "at least one axis (axes: {KEY: [values]}) or zip group")
        if "full" in fields:  # checked with or without --full, so the quick runs catch a bad one
            full_groups = _full_axes(path, groups, lists, scalars)
            groups = full_groups if full else groups
        if self.combine == "zip":
            lengths = {len(vals) for g in groups for _, vals in g}
            if len(lengths) > 1:
                raise _err(path, fields.get("combine", (None, root))[1], "combine: zip",
                           "every axis with the same number of values")
            groups = [[kv for g in groups for kv in g]]
        seen = set()
        for g in groups:
            for key, _ in g:
                if key in seen:
                    raise _err(path, nodes[key], key, "each key on one axis only")
                seen.add(key)
            # Each point once: a value twice on an axis (or rounded together in a range) is the same run twice.
            first = {}
            for i, values in enumerate(zip(*[vals for _, vals in g])):
                if values in first:
                    label = " ".join(f"{k}={v}" for (k, _), v in zip(g, values))
                    raise _err(path, nodes[g[0][0]], g[0][0], "distinct values (each point once)",
                               f"values {first[values] + 1} and {i + 1} are the same point ({_shown(label)})")
                first[values] = i
        total = math.prod(len(g[0][1]) for g in groups)
        if total > MAX_POINTS:
            raise _err(path, fields.get("axes", fields.get("zip"))[0], "axes",
                       f"at most {MAX_POINTS} points (split the sweep)", f"{total} points in all")
        if config_keys is not None:
            config_keys = _KnownKeys(config_keys)
            for key, (_, node) in fixed.items():
                if key not in config_keys:
                    if node is None:
                        raise SweepError(f"--set {key}: expected a config key (see warpengine-sim config list)")
                    raise _err(path, node, key, "a config key (see warpengine-sim config list)")
            for key in seen:
                if key not in config_keys:
                    raise _err(path, nodes[key], key, "a config key (see warpengine-sim config list)")
            for key, (_, node) in scalars.items():
                if key not in config_keys:
                    raise _err(path, node, f"full.{key}", "a config key (see warpengine-sim config list)")
        self.fixed = [(k, v) for k, (v, _) in fixed.items()]
        self.axis_keys = [key for g in groups for key, _ in g]
        base_text = ""
        if self.base:
            with open(self.base, "rb") as f:
                data = f.read()
            bad = _not_utf8(data)
            if bad:
                raise _err(path, fields["base"][1], "base", "a UTF-8 config file",
                           f"{self.base}:{bad[0]}: byte 0x{bad[1]:02x} is not UTF-8")
            base_text = data.decode("utf-8")
        self.points = []
        for combo in itertools.product(*[range(len(g[0][1])) for g in groups]):
            axis = [(key, vals[i]) for g, i in zip(groups, combo) for key, vals in g]
            self.points.append(Point(self, axis, base_text))


class Point:
    """One run of a sweep: its overrides, its id (a hash of everything that defines the run) and its command."""

    def __init__(self, sweep, axis, base_text):
        self.axis = axis
        self.overrides = [kv for kv in sweep.fixed if kv[0] not in dict(axis)] + axis
        self.label = " ".join(f"{k}={v}" for k, v in axis)
        ident = json.dumps({"base": base_text, "set": sorted(self.overrides), "args": sweep.run_args})
        self.id = hashlib.sha1(ident.encode()).hexdigest()[:12]
        self.args = ["run"]
        if sweep.base:
            self.args += ["--config", sweep.base]
        for k, v in self.overrides:
            self.args += ["--set", f"{k}={v}"]
        self.args += sweep.run_args
