"""The sweep file: base scenario, parameters by dotted key path, grid and random points.

:func:`load_sweep` / :func:`sweep_from_dict` validate a sweep document (the schema is in
:mod:`antibacklash.studies.sweep`) and expand it into :class:`Point` objects. Every error is a
:class:`~antibacklash.errors.ScenarioError` naming the sweep file and the key path in it
(``grid.law.v_max``, ``random.noise.seed.integers``, ...).
"""

from __future__ import annotations

import copy
import errno
import hashlib
import itertools
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ... import schema as sch
from ...errors import ConfigError, ScenarioError

_E = ScenarioError
#: The most runs a sweep may have (checked before any run is made).
MAX_RUNS = 100_000
SWEEP_KEYS = ("scenario", "per_run_seed", "set", "grid", "random", "figure")
#: Scenario keys a sweep refuses to set or vary, with the reason: they change none of its runs
#: (a base scenario may still hold them).
NOT_SWEPT = {"plan": "the [plan] options are read by `antibacklash plan` only and change no "
                     "simulated run"}
RANDOM_KINDS = ("range", "integers", "choice")
FIGURE_KEYS = ("metrics", "x", "y", "enabled")
DEFAULT_FIGURE_METRICS = ("max_error_xy_mm", "energy_u2")

_SEGMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")
_INDEX = re.compile(r"\[(\d+)\]")


# ------------------------------------------------------------------------------ key paths
def parse_key(key: str, where: str = "key") -> list:
    """Split a dotted key path into its parts: ``"runs[1].kp"`` -> ``["runs", 1, "kp"]``.

    Parameters
    ----------
    key : str
        Table names separated by dots, each optionally followed by list indices ``[i]``.
    where : str
        Key path of the entry in the sweep file, for the error message.

    Raises
    ------
    ScenarioError
        For an empty or malformed path.

    Returns
    -------
    list of str and int
    """
    if not isinstance(key, str) or not key:
        raise _E(where, "a dotted key path such as 'law.v_max'", key)
    parts: list = []
    for segment in key.split("."):
        m = _SEGMENT.match(segment)
        if m is None:
            raise _E(where, "a dotted key path such as 'law.v_max' or 'runs[1].kp'", key,
                     message=f"malformed key path {key!r} (at {segment!r})")
        parts.append(m.group(1))
        parts.extend(int(i) for i in _INDEX.findall(m.group(2)))
    return parts


def format_key(parts: Sequence) -> str:
    """The dotted form of a parsed key path (inverse of :func:`parse_key`)."""
    out = ""
    for p in parts:
        out = sch.join(out, p)
    return out


def set_key(d: dict, key: str, value, *, where: str | None = None) -> dict:
    """Set ``value`` at the dotted key path ``key`` inside the nested dictionary ``d`` (in place).

    Missing tables on the way are created; list indices must exist. Returns ``d``.

    Raises
    ------
    ScenarioError
        When the path runs through a value that is not a table (or not a list for an index),
        or an index is out of range. ``where`` (default ``key``) names the entry.

    Parameters
    ----------
    d : dict
        The nested document.
    key : str
        Dotted key path.
    value : object
    where : str, optional
        Named in errors.

    Returns
    -------
    dict
        ``d``.
    """
    parts = parse_key(key, where or key)
    node = d
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        prefix = format_key(parts[: i + 1])
        if isinstance(part, int):
            if not isinstance(node, list):
                raise _E(where or key, f"a list at {format_key(parts[:i])}", type(node).__name__)
            if part >= len(node):
                raise _E(where or key, f"an index below {len(node)}", part,
                         message=f"{prefix}: no such entry ({len(node)} in the scenario)")
            if last:
                node[part] = value
            else:
                node = node[part]
            continue
        if not isinstance(node, dict):
            raise _E(where or key, f"a table at {format_key(parts[:i])}", type(node).__name__)
        if last:
            node[part] = value
        else:
            if part not in node:
                node[part] = [] if isinstance(parts[i + 1], int) else {}
            node = node[part]
    return d


def _overlap(a: list, b: list) -> bool:
    n = min(len(a), len(b))
    return a[:n] == b[:n]


def _plain(value, where: str):
    """A TOML value as plain, JSON-serialisable data."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v, sch.join(where, k)) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, sch.join(where, i)) for i, v in enumerate(value)]
    if isinstance(value, float) and not math.isfinite(value):
        raise _E(where, "a finite number", value)
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise _E(where, "a number, string, boolean, list or table", type(value).__name__)


def run_id(params: Mapping) -> str:
    """The identifier of a run: a hash of its parameters (12 hexadecimal digits)."""
    text = json.dumps(params, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode()).hexdigest()[:12]


# ---------------------------------------------------------------------------------- types
@dataclass(frozen=True)
class Point:
    """One run of a sweep: ``params`` maps each swept dotted key to its value."""

    run_id: str
    index: int
    params: dict


@dataclass
class Sweep:
    """A validated sweep.

    ``base`` is the base scenario document with the ``[set]`` keys applied, ``base_dir`` the
    folder its relative file names (a robot file) refer to, ``keys`` the swept dotted keys (in
    file order: grid keys, then random keys), ``points`` the runs, ``figure`` the figure options.
    """

    base: dict
    base_dir: str
    keys: list[str]
    points: list[Point]
    grid: dict = field(default_factory=dict)
    random: dict = field(default_factory=dict)
    fixed: dict = field(default_factory=dict)
    figure: dict = field(default_factory=dict)
    per_run_seed: bool = False
    duplicates: int = 0
    source: str | None = None
    scenario_source: str | None = None

    def __len__(self) -> int:
        return len(self.points)

    def scenario_dict(self, point: Point) -> dict:
        """The scenario document of one run: the base with the point's values set.

        Parameters
        ----------
        point : Point

        Returns
        -------
        dict
        """
        return point_scenario(self.base, point.params, point.run_id, self.per_run_seed)

    @property
    def base_hash(self) -> str:
        """A fingerprint of what every run shares (base scenario and seeding rule)."""
        return run_id({"base": self.base, "per_run_seed": self.per_run_seed})

    def describe(self) -> dict:
        """The sweep as plain data (``sweep.json``).

        Returns
        -------
        dict
        """
        return {"source": self.source, "scenario_source": self.scenario_source or "inline",
                "base": self.base, "base_dir": self.base_dir, "base_hash": self.base_hash,
                "set": self.fixed, "grid": self.grid, "random": self.random, "keys": self.keys,
                "points": len(self.points), "duplicates_dropped": self.duplicates,
                "per_run_seed": self.per_run_seed, "figure": self.figure}


def point_scenario(base: Mapping, params: Mapping, rid: str, per_run_seed: bool) -> dict:
    """The scenario document of one run (a deep copy of ``base`` with ``params`` set)."""
    d = copy.deepcopy(dict(base))
    for key, value in params.items():
        set_key(d, key, copy.deepcopy(value))
    if per_run_seed and "noise.seed" not in params:
        set_key(d, "noise.seed", int(rid, 16) % (2**31 - 1))
    return d


# -------------------------------------------------------------------------------- loading
def load_sweep(path) -> Sweep:
    """Read and validate a sweep file (TOML); errors name the file and the key path.

    Parameters
    ----------
    path : path-like

    Returns
    -------
    Sweep
    """

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(errno.ENOENT, "no such sweep file", str(path))
    d = sch.read_toml(path)
    return sweep_from_dict(d, source=str(path), base_dir=path.parent)


def sweep_from_dict(d: Mapping, *, source: str | None = None, base_dir=None) -> Sweep:
    """Validate a sweep document and expand its points.

    Parameters
    ----------
    d : mapping
        The sweep document (schema in :mod:`antibacklash.studies.sweep`).
    source : str, optional
        The sweep file, named in error messages.
    base_dir : path-like, optional
        Folder a relative ``scenario`` file name refers to (default: the working directory).

    Raises
    ------
    ScenarioError
        Malformed sweep, unknown scenario keys, or a base scenario that is invalid in a key no
        swept parameter touches.

    Returns
    -------
    Sweep
    """
    try:
        return _build(d, source, Path(base_dir or Path.cwd()))
    except ConfigError as exc:
        raise (exc.with_source(source) if source and exc.source is None else exc) from None


def _build(d, source, base_dir: Path) -> Sweep:
    from ...scenario import TOP_KEYS

    sch.check_keys(d, ("scenario",), SWEEP_KEYS, error=_E)
    base, scen_dir, scen_source = _base(d["scenario"], base_dir)
    per_run_seed = d.get("per_run_seed", False)
    if not isinstance(per_run_seed, bool):
        raise _E("per_run_seed", "true or false", per_run_seed)

    fixed = _flatten_values(d.get("set", {}), "set", leaf=lambda v: not isinstance(v, Mapping))
    grid = _flatten_values(d.get("grid", {}), "grid", leaf=lambda v: not isinstance(v, Mapping))
    rnd = d.get("random", {})
    if not isinstance(rnd, Mapping):
        raise _E("random", "a table", rnd)
    specs = _flatten_values({k: v for k, v in rnd.items() if k not in ("count", "seed")},
                            "random", leaf=_is_random_spec)
    if not grid and not specs:
        raise _E("grid", "a [grid] or [random] table with at least one key",
                 message="nothing to vary: give a [grid] or a [random] table with at least one key")

    parsed: dict[str, tuple[str, list]] = {}
    for section, table in (("set", fixed), ("grid", grid), ("random", specs)):
        for key in table:
            where = sch.join(section, key)
            parts = parse_key(key, where)
            if parts[0] not in TOP_KEYS or parts[0] in NOT_SWEPT:
                allowed = ", ".join(k for k in TOP_KEYS if k not in NOT_SWEPT)
                raise _E(where, "a scenario key", message=(
                    f"{parts[0]!r} cannot be swept: {NOT_SWEPT[parts[0]]} (allowed: {allowed})"
                    if parts[0] in NOT_SWEPT else
                    f"unknown scenario key {parts[0]!r} (allowed: {allowed})"))
            for other, (osec, oparts) in parsed.items():
                if _overlap(parts, oparts):
                    raise _E(where, "a key set once", message=f"overlaps {osec}.{other}")
            parsed[key] = (section, parts)

    base = copy.deepcopy(base)
    for key, value in fixed.items():
        set_key(base, key, _plain(value, sch.join("set", key)), where=sch.join("set", key))

    grid_values = {}
    for key, values in grid.items():
        where = sch.join("grid", key)
        if isinstance(values, (str, bytes)) or not isinstance(values, Sequence) or not values:
            raise _E(where, "a non-empty list of values", values)
        values = _plain(list(values), where)
        texts = [json.dumps(v, sort_keys=True) for v in values]
        for i, t in enumerate(texts):
            if t in texts[:i]:
                raise _E(sch.join(where, i), "distinct values", values[i],
                         message=f"repeats the value {values[i]!r}")
        grid_values[key] = values

    random_desc: dict[str, Any] = {}
    samples: list[dict[str, Any]] = [{}]
    if specs:
        count = rnd.get("count")
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise _E("random.count", "an integer >= 1", count)
        if count > MAX_RUNS:
            raise _E("random.count", f"at most {MAX_RUNS} runs", count,
                     message=f"{count} samples exceed the limit of {MAX_RUNS} runs")
        seed = rnd.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise _E("random.seed", "an integer >= 0", seed)
        samples, random_desc = _sample(specs, count, seed)
    elif "count" in rnd or "seed" in rnd:
        raise _E("random", "at least one key to sample",
                 message="count/seed given but no key to sample")

    keys = list(grid_values) + list(specs)
    total = math.prod(len(v) for v in grid_values.values()) * len(samples)
    if total > MAX_RUNS:
        raise _E("grid", f"at most {MAX_RUNS} runs", total,
                 message=f"{total} runs (grid x random samples) exceed the limit of {MAX_RUNS}")
    points: list[Point] = []
    seen: set[str] = set()
    duplicates = 0
    combos = itertools.product(*grid_values.values()) if grid_values else [()]
    for combo in combos:
        for sample in samples:
            params = {**dict(zip(grid_values, combo)), **sample}
            rid = run_id(params)
            if rid in seen:
                duplicates += 1
                continue
            seen.add(rid)
            points.append(Point(rid, len(points), params))

    figure = _figure(d.get("figure", {}), keys)
    sweep = Sweep(base=base, base_dir=str(scen_dir), keys=keys, points=points, grid=grid_values,
                  random=random_desc, fixed=_plain(dict(fixed), "set"), figure=figure,
                  per_run_seed=per_run_seed, duplicates=duplicates, source=source,
                  scenario_source=scen_source)
    _check_scenarios(sweep, [parsed[k][1] for k in keys])
    return sweep


def _base(value, base_dir: Path):

    if isinstance(value, str):
        file = Path(value)
        if not file.is_absolute():
            file = base_dir / file
        if not file.exists():
            raise _E("scenario", "an existing scenario file", value,
                     message=f"no such scenario file {value!r} (relative to the sweep file)")
        return sch.read_toml(file), file.parent, str(file)
    if isinstance(value, Mapping):
        return _plain(dict(value), "scenario"), base_dir, None
    raise _E("scenario", "a scenario file name or a [scenario] table", value)


def _flatten_values(table, section: str, *, leaf) -> dict:
    """Nested tables to dotted keys: ``{"law": {"v_max": [..]}}`` -> ``{"law.v_max": [..]}``."""
    if not isinstance(table, Mapping):
        raise _E(section, "a table", table)
    out = {}

    def walk(node, prefix):
        for k, v in node.items():
            key = f"{prefix}.{k}" if prefix else str(k)
            if leaf(v):
                out[key] = v
            elif isinstance(v, Mapping) and v:
                walk(v, key)
            else:
                raise _E(sch.join(section, key), "a value", v)
    walk(table, "")
    return out


def _is_random_spec(v) -> bool:
    if not isinstance(v, Mapping):
        return True  # reported as malformed by _sample
    return bool(v) and set(v) <= {*RANDOM_KINDS, "log"}


def _sample(specs: dict, count: int, seed: int):
    rng = np.random.default_rng(seed)
    columns, desc = {}, {"count": count, "seed": seed}
    for key, spec in specs.items():
        where = sch.join("random", key)
        if not isinstance(spec, Mapping):
            raise _E(where, "a table such as { range = [lo, hi] }, { integers = [lo, hi] } or "
                     "{ choice = [...] }", spec)
        kinds = [k for k in RANDOM_KINDS if k in spec]
        if len(kinds) != 1:
            raise _E(where, "exactly one of range, integers, choice", dict(spec))
        kind = kinds[0]
        log = spec.get("log", False)
        if not isinstance(log, bool):
            raise _E(sch.join(where, "log"), "true or false", log)
        if log and kind != "range":
            raise _E(sch.join(where, "log"), "log only with range", log)
        kw = sch.join(where, kind)
        if kind == "choice":
            values = spec["choice"]
            if isinstance(values, (str, bytes)) or not isinstance(values, Sequence) or not values:
                raise _E(kw, "a non-empty list of values", values)
            values = _plain(list(values), kw)
            idx = rng.integers(0, len(values), size=count)
            columns[key] = [copy.deepcopy(values[i]) for i in idx]
        elif kind == "integers":
            lo, hi = _bounds(spec["integers"], kw, integers=True)
            columns[key] = [int(v) for v in rng.integers(lo, hi, size=count, endpoint=True)]
        else:
            lo, hi = _bounds(spec["range"], kw, integers=False)
            if log:
                if lo <= 0:
                    raise _E(kw, "bounds > 0 for a log-uniform range", spec["range"])
                vals = np.exp(rng.uniform(math.log(lo), math.log(hi), size=count))
            else:
                vals = rng.uniform(lo, hi, size=count)
            columns[key] = [float(v) for v in vals]
        desc[key] = _plain(dict(spec), where)
    samples = [{k: columns[k][i] for k in specs} for i in range(count)]
    return samples, desc


def _bounds(value, where: str, *, integers: bool):
    if integers:
        if (isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, int) for v in value)):
            raise _E(where, "two integers [lo, hi]", value)
        lo, hi = value
    else:
        lo, hi = sch.vector(value, where, 2, error=_E)
    if not lo <= hi:
        raise _E(where, "lo <= hi", value)
    return lo, hi


def _figure(fig, keys: list[str]) -> dict:
    sch.check_keys(fig, (), FIGURE_KEYS, path="figure", error=_E)
    out = {"enabled": True, "metrics": list(DEFAULT_FIGURE_METRICS), "x": None, "y": None}
    if "enabled" in fig:
        if not isinstance(fig["enabled"], bool):
            raise _E("figure.enabled", "true or false", fig["enabled"])
        out["enabled"] = fig["enabled"]
    if "metrics" in fig:
        m = fig["metrics"]
        if (isinstance(m, (str, bytes)) or not isinstance(m, Sequence) or not m
                or not all(isinstance(v, str) and v for v in m)):
            raise _E("figure.metrics", "a non-empty list of metric names", m)
        out["metrics"] = list(m)
    for axis in ("x", "y"):
        if axis in fig:
            if fig[axis] not in keys:
                raise _E(f"figure.{axis}", "one of the swept keys (" + ", ".join(keys) + ")",
                         fig[axis])
            out[axis] = fig[axis]
    if (out["x"] is None) != (out["y"] is None):
        raise _E("figure.x" if out["x"] is None else "figure.y", "both figure.x and figure.y",
                 message="give both figure.x and figure.y, or neither")
    if out["x"] is not None and out["x"] == out["y"]:
        raise _E("figure.y", "a key other than figure.x", out["y"])
    return out


def _check_scenarios(sweep: Sweep, swept: list[list]) -> None:
    """Fail early on what would make every run fail.

    The base scenario must be valid in every key no swept parameter touches, and the first run's
    scenario must have no unknown keys and no conflicting tables (structure errors: the swept
    values cannot repair them).
    """
    from ...scenario import scenario_from_dict

    base_dir = Path(sweep.base_dir)
    try:
        scenario_from_dict(sweep.base, base_dir=base_dir)
    except ConfigError as exc:
        top = exc.key.split(".")[0].split("[")[0]
        if not any(parts[0] == top for parts in swept):
            raise _E(f"scenario.{exc.key}" if exc.key != "<root>" else "scenario", exc.expected,
                     exc.got, message=f"the base scenario is invalid: {exc}") from None
    first = sweep.points[0]
    doc = sweep.scenario_dict(first)  # a key path that cannot exist (runs[5].kp) fails here
    try:
        scenario_from_dict(doc, base_dir=base_dir)
    except ConfigError as exc:
        if (exc._message or "").startswith(("unknown key", "missing key", "give either")):
            raise _E(exc.key, exc.expected, exc.got,
                     message=f"{exc._message} (in the scenario of the first run: "
                             f"{_describe_params(first.params)})") from None


def _describe_params(params: Mapping) -> str:
    return ", ".join(f"{k} = {v!r}" for k, v in params.items())
