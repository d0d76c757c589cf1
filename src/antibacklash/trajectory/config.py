"""Paths and time laws from scenario dictionaries (the ``[path]``, ``[law]`` tables and ``period``).

Scenario form (TOML)::

    period = 0.001                      # s, default 0.001

    [path]                              # default: the stadium of docs/design.md, section 5
    psi = 0.0                           # rad: a number, a list (one value per segment end,
                                        # linear), or {type = "smooth", values = [...]}
    stops = [2]                         # rest between segments[1] and segments[2]
    [[path.segments]]
    type = "line"
    start = [-0.1, -0.08]               # m
    end = [0.1, -0.08]
    [[path.segments]]
    type = "arc"
    center = [0.1, 0.0]                 # m
    radius = 0.08                       # m, > 0
    start_angle = -1.5707963267948966   # rad (or start_angle_deg = -90)
    sweep = 3.141592653589793           # rad, signed, CCW > 0 (or sweep_deg = 180)

    # or:  [path]  type = "stadium", half_length = 0.1, radius = 0.08, center = [0, 0], psi = 0

    # a path in space (docs/guide/paths.md): 3-element points, arc3 and helix segments,
    # and for a spatial robot an orientation schedule instead of psi
    [path]
    orientation = { type = "smooth", values = [[0, 0, 0], [0.1, 0, 0], [0, 0, 0]] }  # rad
    # (or values_deg; type "slerp" | "smooth" | "constant" with value = [rx, ry, rz])
    stops = [1]
    [[path.segments]]
    type = "line"
    start = [0.0, 0.0, -0.4]            # m
    end = [0.05, 0.0, -0.4]
    [[path.segments]]
    type = "arc3"
    center = [0.0, 0.0, -0.4]           # m
    radius = 0.05                       # m, > 0
    normal = [0.0, 0.0, 1.0]            # plane normal, any length > 0; sweep CCW about it > 0
    start_angle = 0.0                   # rad from the x axis projected onto the plane
    sweep = 3.14159                     # rad (or *_deg)
    [[path.segments]]
    type = "helix"
    center = [0.0, 0.0, -0.4]           # the axis point at the height of the first point, m
    radius = 0.05                       # m, > 0
    axis = [0.0, 0.0, 1.0]              # the helix rises along it
    pitch = 0.02                        # m per turn, signed
    turns = 1.5                         # signed, > 0 CCW about the axis
    start_angle_deg = 180.0             # optional, default 0

    [law]                               # default: trapezoidal, v_max = 0.5, a_max = 5
    type = "smooth"                     # "trapezoidal" (v_max, a_max) or "smooth" (+ j_max)
    v_max = 0.5                         # m/s
    a_max = 5.0                         # m/s^2
    j_max = 100.0                       # m/s^3

Every error is a :class:`~antibacklash.errors.PathConfigError` naming the key path, e.g.
``path.segments[2].radius: expected a number > 0, got -1``. Unknown keys are rejected; other
top-level keys of a scenario (robot, controller, ...) are left to their own readers.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from .. import schema as sch
from ..errors import ConfigError, PathConfigError
from ..schema import read_toml  # noqa: F401  (the scenario and path readers' TOML reader)
from .laws import Tabulated, TimeLaw, smooth, trapezoidal
from .orientation import KINDS, SPATIAL_KINDS, Orientation, SpatialOrientation
from .path import DEFAULT_A_MAX, DEFAULT_PERIOD, DEFAULT_V_MAX, Path
from .reference import Reference
from .segments import Arc, Arc3, Helix, Line, Segment

__all__ = ["path_from_dict", "segment_from_dict", "law_from_dict", "period_from_dict",
           "reference_from_scenario", "read_toml", "SEGMENT_TYPES", "LAW_TYPES"]

SEGMENT_TYPES = ("line", "arc", "arc3", "helix")
LAW_TYPES = ("trapezoidal", "smooth", "table")
_E = PathConfigError


def _prefixed(exc: ConfigError, prefix: str) -> PathConfigError:
    """The same error with its key path under ``prefix``."""
    key = exc.key
    key = prefix + key if key.startswith("[") else sch.join(prefix, key)
    return _E(key, exc.expected, exc.got, exc.source, message=exc._message)


def _angle(d: Mapping, name: str, path: str) -> float:
    """``name`` (rad) or ``name_deg`` (degrees), exactly one of them."""
    deg = f"{name}_deg"
    if (name in d) == (deg in d):
        raise _E(sch.join(path, name), f"exactly one of {name} (rad) and {deg} (degrees)",
                 message=f"give exactly one of {name} (rad) and {deg} (degrees)")
    if name in d:
        return sch.number(d[name], sch.join(path, name), error=_E)
    return math.radians(sch.number(d[deg], sch.join(path, deg), error=_E))


def segment_from_dict(d, path: str = "segment") -> Segment:
    """A segment from its table (``type`` first): ``line`` (``start``, ``end``: 2 or 3
    numbers each), ``arc`` (``center``, ``radius``, ``start_angle``, ``sweep``), ``arc3``
    (``center`` and ``normal``, 3 numbers each, ``radius``, ``start_angle``, ``sweep``) or
    ``helix`` (``center``, ``axis``, ``radius``, ``pitch``, ``turns``, optional
    ``start_angle``); every angle in rad, or ``*_deg`` in degrees.

    Parameters
    ----------
    d : mapping
    path : str
        Named in errors.

    Returns
    -------
    Segment
    """
    if not isinstance(d, Mapping):
        raise _E(path, "a segment table", d)
    if "type" not in d:
        raise _E(sch.join(path, "type"), "a value",
                 message="missing key (\"line\", \"arc\", \"arc3\" or \"helix\")")
    kind = sch.choice(d["type"], sch.join(path, "type"), SEGMENT_TYPES, error=_E)
    try:
        if kind == "line":
            sch.check_keys(d, ("type", "start", "end"), path=path, error=_E)
            start = d["start"]
            size = len(start) if isinstance(start, (list, tuple)) and len(start) == 3 else 2
            return Line(sch.vector(start, sch.join(path, "start"), size, error=_E),
                        sch.vector(d["end"], sch.join(path, "end"), size, error=_E))
        if kind == "helix":
            optional = ("start_angle", "start_angle_deg")
            sch.check_keys(d, ("type", "center", "radius", "axis", "pitch", "turns"), optional,
                           path=path, error=_E)
            start = (_angle(d, "start_angle", path)
                     if any(k in d for k in optional) else 0.0)
            return Helix(sch.vector(d["center"], sch.join(path, "center"), 3, error=_E),
                         sch.number(d["radius"], sch.join(path, "radius"), positive=True,
                                    error=_E),
                         sch.vector(d["axis"], sch.join(path, "axis"), 3, error=_E),
                         sch.number(d["pitch"], sch.join(path, "pitch"), error=_E),
                         sch.number(d["turns"], sch.join(path, "turns"), error=_E), start)
        angles = ("start_angle", "start_angle_deg", "sweep", "sweep_deg")
        if kind == "arc3":
            sch.check_keys(d, ("type", "center", "radius", "normal"), angles, path=path,
                           error=_E)
            return Arc3(sch.vector(d["center"], sch.join(path, "center"), 3, error=_E),
                        sch.number(d["radius"], sch.join(path, "radius"), positive=True,
                                   error=_E),
                        sch.vector(d["normal"], sch.join(path, "normal"), 3, error=_E),
                        _angle(d, "start_angle", path), _angle(d, "sweep", path))
        sch.check_keys(d, ("type", "center", "radius"), angles, path=path, error=_E)
        center = sch.vector(d["center"], sch.join(path, "center"), 2, error=_E)
        radius = sch.number(d["radius"], sch.join(path, "radius"), positive=True, error=_E)
        return Arc(center, radius, _angle(d, "start_angle", path), _angle(d, "sweep", path))
    except PathConfigError as exc:
        if exc.key.startswith(path):
            raise
        raise _prefixed(exc, path) from None


def _psi_from(value, path: str):
    """psi: a number (constant), a list (linear) or a table ``{type, value | values}``."""
    if isinstance(value, Mapping):
        kind = sch.choice(value.get("type"), sch.join(path, "type"), KINDS, error=_E)
        if kind == "constant":
            sch.check_keys(value, ("type", "value"), path=path, error=_E)
            return Orientation.constant(sch.number(value["value"], sch.join(path, "value"),
                                                   error=_E))
        sch.check_keys(value, ("type", "values"), path=path, error=_E)
        vals = sch.vector(value["values"], sch.join(path, "values"), error=_E)
        return Orientation(kind, vals)
    if isinstance(value, (list, tuple)):
        return Orientation.linear(sch.vector(value, path, error=_E))
    return Orientation.constant(sch.number(value, path, error=_E))


def _orientation_from(value, path: str) -> SpatialOrientation:
    """orientation: ``[rx, ry, rz]`` (constant) or a table ``{type, value | values}`` (rad, or
    ``value_deg`` / ``values_deg`` in degrees)."""
    if isinstance(value, (list, tuple)):
        return SpatialOrientation("constant", sch.vector(value, path, 3, error=_E), key=path)
    if not isinstance(value, Mapping):
        raise _E(path, "[rx, ry, rz] or a table {type, values}", value)
    kind = sch.choice(value.get("type"), sch.join(path, "type"), SPATIAL_KINDS, error=_E)
    name = "value" if kind == "constant" else "values"
    deg = f"{name}_deg"
    sch.check_keys(value, ("type",), (name, deg), path=path, error=_E)
    if (name in value) == (deg in value):
        raise _E(sch.join(path, name), f"exactly one of {name} (rad) and {deg} (degrees)",
                 message=f"give exactly one of {name} (rad) and {deg} (degrees)")
    raw = value[name] if name in value else value[deg]
    where = sch.join(path, name if name in value else deg)
    scale = math.pi / 180.0 if deg in value else 1.0
    rows: Any
    if kind == "constant":
        rows = [scale * v for v in sch.vector(raw, where, 3, error=_E)]
    else:
        if isinstance(raw, (str, bytes)) or not isinstance(raw, (list, tuple)):
            raise _E(where, "a list of orientations [rx, ry, rz]", raw)
        rows = [[scale * v for v in sch.vector(r, sch.join(where, i), 3, error=_E)]
                for i, r in enumerate(raw)]
    law = SpatialOrientation(kind, rows, key=path)
    law.values_key = where
    return law


def path_from_dict(d, *, key: str = "path") -> Path:
    """Build a :class:`~.path.Path` from a ``[path]`` table.

    ``type = "segments"`` (the default when ``segments`` is given): keys ``segments`` (list of
    segment tables), optional ``psi`` (a planar path), ``orientation`` (a path in space:
    ``[rx, ry, rz]`` or ``{type = "constant" | "slerp" | "smooth", value(s) | value(s)_deg}``,
    roll-pitch-yaw angles at the segment ends), ``stops``. ``type = "stadium"`` (the default otherwise):
    optional ``half_length``, ``radius``, ``center``, ``psi`` (defaults of :meth:`Path.stadium`).
    ``key`` is the dotted key path of the table, used in error messages.

    Parameters
    ----------
    d : mapping
        The ``[path]`` table.
    key : str
        Named in errors.

    Returns
    -------
    Path
    """
    if not isinstance(d, Mapping):
        raise _E(key, "a table", d)
    kind = d.get("type", "stadium" if "segments" not in d else "segments")
    kind = sch.choice(kind, sch.join(key, "type"), ("segments", "stadium"), error=_E)
    psi_key = sch.join(key, "psi")
    try:
        if kind == "stadium":
            sch.check_keys(d, (), ("type", "half_length", "radius", "center", "psi"), path=key,
                           error=_E)
            kwargs: dict[str, Any] = {}
            for name in ("half_length", "radius"):
                if name in d:
                    kwargs[name] = sch.number(d[name], sch.join(key, name), positive=True,
                                              error=_E)
            if "center" in d:
                kwargs["center"] = sch.vector(d["center"], sch.join(key, "center"), 2, error=_E)
            psi = _psi_from(d.get("psi", 0.0), psi_key)
            return Path.stadium(**kwargs, psi=psi)
        sch.check_keys(d, ("segments",), ("type", "psi", "stops", "orientation"), path=key,
                       error=_E)
        segs_key = sch.join(key, "segments")
        raw = d["segments"]
        if not isinstance(raw, (list, tuple)) or not raw:
            raise _E(segs_key, "a non-empty list of segment tables", raw)
        segments = [segment_from_dict(s, sch.join(segs_key, i)) for i, s in enumerate(raw)]
        psi = _psi_from(d.get("psi", 0.0), psi_key)
        orientation = (_orientation_from(d["orientation"], sch.join(key, "orientation"))
                       if "orientation" in d else None)
        stops = d.get("stops", [])
        if not isinstance(stops, (list, tuple)):
            raise _E(sch.join(key, "stops"), "a list of junction indices", stops)
        if segments[0].dim == 3 and "psi" in d:
            raise _E(psi_key, "no psi on a path in space",
                     message="psi is the orientation of a planar path; a path in space takes "
                             "orientation = [rx, ry, rz] or {type, values}")
        return Path(segments, psi=psi, stops=list(stops), orientation=orientation)
    except PathConfigError as exc:
        if exc.key == key or exc.key.startswith(key + ".") or exc.key.startswith(key + "["):
            raise
        raise _prefixed(exc, key) from None


def law_from_dict(d, *, key: str = "law") -> TimeLaw:
    """Build a time law from a ``[law]`` table: ``type`` and its limits.

    ``trapezoidal``: ``v_max`` (m/s), ``a_max`` (m/s^2); ``smooth``: also ``j_max`` (m/s^3);
    ``table``: ``[[law.sections]]`` with ``distance`` (m), ``durations`` (s) and
    ``accelerations`` (m/s^2) per section, as :func:`antibacklash.timing.fastest_law` writes it.

    Parameters
    ----------
    d : mapping
        The ``[law]`` table.
    key : str
        Named in errors.

    Returns
    -------
    TimeLaw
    """
    if not isinstance(d, Mapping):
        raise _E(key, "a table", d)
    if "type" not in d:
        raise _E(sch.join(key, "type"), "a value",
                 message="missing key (\"trapezoidal\", \"smooth\" or \"table\")")
    kind = sch.choice(d["type"], sch.join(key, "type"), LAW_TYPES, error=_E)
    if kind == "table":
        sch.check_keys(d, ("type", "sections"), path=key, error=_E)
        if not isinstance(d["sections"], list) or not d["sections"]:
            raise _E(sch.join(key, "sections"), "a non-empty list of section tables", d["sections"])
        rows = []
        for i, sec in enumerate(d["sections"]):
            where = f"{key}.sections[{i}]"
            sch.check_keys(sec, ("distance", "durations", "accelerations"), path=where, error=_E)
            durations = sch.vector(sec["durations"], f"{where}.durations", error=_E)
            accelerations = sch.vector(sec["accelerations"], f"{where}.accelerations",
                                       len(durations), error=_E)
            rows.append((durations, accelerations,
                         sch.number(sec["distance"], f"{where}.distance", positive=True, error=_E)))
        return Tabulated(rows)
    names = ("v_max", "a_max") if kind == "trapezoidal" else ("v_max", "a_max", "j_max")
    sch.check_keys(d, ("type", *names), path=key, error=_E)
    vals = [sch.number(d[n], sch.join(key, n), positive=True, error=_E) for n in names]
    return trapezoidal(*vals) if kind == "trapezoidal" else smooth(*vals)


#: The longest control period, s: the discretised control laws (SMC's exp(-P delta), GPC's
#: prediction) assume a period far shorter than the robot's dynamics.
MAX_PERIOD = 0.1


def period_from_dict(d, *, key: str = "period") -> float:
    """The sampling period (s), ``d[key]`` or :data:`~.path.DEFAULT_PERIOD`; at most
    :data:`MAX_PERIOD`."""
    period = sch.number(d.get(key, DEFAULT_PERIOD), key, positive=True, error=_E)
    if period > MAX_PERIOD:
        raise _E(key, f"a period <= {MAX_PERIOD:g} s", period,
                 message=f"{period:g} s is longer than {MAX_PERIOD:g} s: the discretised control "
                         "laws need a period far shorter than the robot's dynamics")
    return period


def reference_from_scenario(d, *, source: str | None = None, robot=None) -> Reference:
    """The sampled reference of a scenario dictionary.

    Reads only ``path`` (default ``Path.stadium()``), ``law`` (default
    ``trapezoidal(0.5, 5.0)``), ``period`` (default 0.001 s) and ``duration`` (s, optional: only
    the samples up to it are made); other keys are ignored. With ``robot``, the path's reach is
    checked on its geometry before the law is sampled (``Path.check_reach``).
    Errors name ``source`` (the file) when given.

    Parameters
    ----------
    d : mapping
        The scenario document.
    source : str, optional
    robot : Robot, optional

    Returns
    -------
    Reference
    """
    try:
        if not isinstance(d, Mapping):
            raise _E("<root>", "a table", d)
        path = path_from_dict(d["path"]) if "path" in d else Path.stadium()
        law = (law_from_dict(d["law"]) if "law" in d
               else trapezoidal(DEFAULT_V_MAX, DEFAULT_A_MAX))
        duration = (sch.number(d["duration"], "duration", positive=True, error=_E)
                    if "duration" in d else None)
        period = period_from_dict(d)
        if robot is not None:  # the geometry first: an unreachable path samples nothing
            path.check_reach(robot, law)
        return path.sample(law, period, duration)
    except ConfigError as exc:
        raise (exc.with_source(source) if source else exc) from None
