"""Sweep files: a base config, fixed overrides and axes, read with line numbers for every error.

    name: efficiency                 # optional; default: the file's stem
    base: ../warpengine.yaml         # optional config file, relative to this file (default: built-in defaults)
    set:                             # optional overrides of every point (nested or dotted keys)
      sim.frames: 8
    axes:                            # one axis a key: a list, or a range {from, to, step} (inclusive)
      scene.name: [town, helicopter, room]
      nodes: {from: 4, to: 32, step: 4}
    zip:                             # optional groups of keys that move together (equal-length lists);
      - {output.resolution: [VGA, HDTV], nodes: [4, 32]}   # each group is one more axis
    combine: product                 # product (default) or zip (every axis moves together)
    run_args: [--no-truth]           # optional extra arguments of `warpengine-sim run`

A point is the base config, `set`, then one value of every axis. Errors raise SweepError with
"file:line: key: expected ...".
"""
import hashlib
import itertools
import json
import os

import yaml


class SweepError(Exception):
    pass


TOP_KEYS = ("name", "base", "set", "axes", "zip", "combine", "run_args")


def _err(path, node, key, expected):
    line = node.start_mark.line + 1 if node is not None else 1
    return SweepError(f"{path}:{line}: {key}: expected {expected}")


def _scalar(path, node, key):
    if not isinstance(node, yaml.ScalarNode):
        raise _err(path, node, key, "a value (number, word or quantity with a unit)")
    return yaml.safe_load(yaml.serialize(node)) if node.tag != "tag:yaml.org,2002:str" else node.value


def _text(value):
    """A value as `--set KEY=VALUE` takes it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _mapping(path, node, key):
    if not isinstance(node, yaml.MappingNode):
        raise _err(path, node, key, "a mapping")
    return node.value


def _flatten(path, node, prefix, out):
    """Nested or dotted keys to {dotted.key: (value, node)}."""
    for k, v in _mapping(path, node, prefix or "set"):
        name = f"{prefix}.{k.value}" if prefix else k.value
        if isinstance(v, yaml.MappingNode):
            _flatten(path, v, name, out)
        else:
            out[name] = (_text(_scalar(path, v, name)), v)


def _number(path, node, key):
    v = _scalar(path, node, key)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise _err(path, node, key, "a number")
    return v


def _axis_values(path, node, key):
    if isinstance(node, yaml.SequenceNode):
        if not node.value:
            raise _err(path, node, key, "a non-empty list of values")
        return [_text(_scalar(path, v, key)) for v in node.value]
    if isinstance(node, yaml.MappingNode):
        fields = {k.value: v for k, v in node.value}
        if set(fields) != {"from", "to", "step"}:
            raise _err(path, node, key, "a list of values or a range {from: A, to: B, step: S}")
        a, b, s = (_number(path, fields[f], f"{key}.{f}") for f in ("from", "to", "step"))
        if s <= 0 or b < a:
            raise _err(path, node, key, "a range with step > 0 and to >= from")
        count = int((b - a) / s + 1e-9) + 1
        vals = [a + i * s for i in range(count)]
        if all(isinstance(x, int) for x in (a, b, s)):
            return [str(int(v)) for v in vals]
        return [_text(round(v, 12)) for v in vals]
    raise _err(path, node, key, "a list of values or a range {from: A, to: B, step: S}")


class Sweep:
    """A parsed sweep file: its points, each an ordered list of (key, value) overrides."""

    def __init__(self, path, config_keys=None, extra_sets=()):
        self.path = path
        with open(path, encoding="utf-8") as f:
            text = f.read()
        try:
            root = yaml.compose(text)
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            line = mark.line + 1 if mark else 1
            raise SweepError(f"{path}:{line}: sweep file: expected YAML ({getattr(e, 'problem', e)})") from None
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
        self.base = None
        if "base" in fields:
            b = str(_scalar(path, fields["base"][1], "base"))
            self.base = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), b))
            if not os.path.isfile(self.base):
                raise _err(path, fields["base"][1], "base", f"an existing config file ({self.base} not found)")
        fixed = {}
        if "set" in fields:
            _flatten(path, fields["set"][1], "", fixed)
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
        if config_keys is not None:
            for key, (_, node) in fixed.items():
                if key not in config_keys:
                    if node is None:
                        raise SweepError(f"--set {key}: expected a config key (see warpengine-sim config list)")
                    raise _err(path, node, key, "a config key (see warpengine-sim config list)")
            for key in seen:
                if key not in config_keys:
                    raise _err(path, nodes[key], key, "a config key (see warpengine-sim config list)")
        self.fixed = [(k, v) for k, (v, _) in fixed.items()]
        self.axis_keys = [key for g in groups for key, _ in g]
        base_text = open(self.base, encoding="utf-8").read() if self.base else ""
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
