"""The robot's parameters: the schema, its defaults, and TOML (docs/design.md, section 3).

A robot is described by a parameter dictionary (``name``, ``gravity`` (2,) m/s^2, ``platform``
``{mass, inertia}`` (kg, kg m^2) and ``legs``, one table per leg with the keys
:data:`LEG_KEYS`). This module reads, checks and writes it; :class:`~antibacklash.robot.Robot`
is built from the checked form.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np

from .. import schema as sch
from ..errors import RobotConfigError

__all__ = ["LEG_KEYS", "POSITIVE_KEYS", "default_parameters", "leg_tables", "parameters_to_toml",
           "read_parameters", "scaled_parameters", "validate_parameters"]

#: Keys of one leg's table: base A_i and anchor p_i (m, 2 values each), link lengths l1, l2 (m),
#: masses m1, m2 (kg), centres of mass c1, c2 (m from the joint), inertias i1, i2 about the
#: centres of mass (kg m^2), rotor_inertia (kg m^2, reflected to link 1) and elbow (+1 / -1).
LEG_KEYS = ("base", "anchor", "l1", "l2", "m1", "m2", "c1", "c2", "i1", "i2", "rotor_inertia",
            "elbow")
#: Leg keys that must be > 0.
POSITIVE_KEYS = ("l1", "l2", "m1", "m2", "i1", "i2", "rotor_inertia")


def default_parameters() -> dict:
    """The parameter dictionary of :meth:`Robot.default` (docs/design.md, section 3).

    Returns
    -------
    dict
        The parameter dictionary of :meth:`Robot.default`.
    """
    corners = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
    legs = []
    for bx, by in corners:
        r = 0.1 / math.sqrt(2.0)
        legs.append({
            "base": [bx, by],
            "anchor": [math.copysign(r, bx), math.copysign(r, by)],
            "l1": 0.45, "l2": 0.45,
            "m1": 2.0, "m2": 1.5,
            "c1": 0.225, "c2": 0.225,
            "i1": 2.0 * 0.45**2 / 12.0, "i2": 1.5 * 0.45**2 / 12.0,
            "rotor_inertia": 0.01,
            "elbow": 1,
        })
    return {"name": "4-RRR", "gravity": [0.0, 0.0],
            "platform": {"mass": 5.0, "inertia": 0.05}, "legs": legs}


def validate_parameters(d) -> dict:
    """Check a robot parameter dictionary; returns a normalised copy (floats, ``elbow`` +-1).

    Parameters
    ----------
    d : mapping
        ``name`` (optional), ``gravity`` (optional, m/s^2), ``platform`` and ``legs`` (>= 3).

    Returns
    -------
    dict
        The same keys, checked: every length, mass and inertia > 0, ``0 <= c_k <= l_k``.

    Raises
    ------
    RobotConfigError
        Naming the first missing or invalid key.
    """
    err = RobotConfigError
    sch.check_keys(d, ("legs", "platform"), ("name", "gravity"), error=err)
    out = {"name": d.get("name", "robot")}
    if not isinstance(out["name"], str):
        raise err("name", "a string", out["name"])
    out["gravity"] = sch.vector(d.get("gravity", [0.0, 0.0]), "gravity", 2, error=err)
    sch.check_keys(d["platform"], ("mass", "inertia"), path="platform", error=err)
    out["platform"] = {k: sch.number(d["platform"][k], f"platform.{k}", positive=True, error=err)
                       for k in ("mass", "inertia")}
    legs = d["legs"]
    if isinstance(legs, (str, bytes, dict)) or not hasattr(legs, "__len__"):
        raise err("legs", "a list of leg tables", legs)
    if len(legs) < 3:
        raise err("legs", "at least 3 legs (3 degrees of freedom)", f"{len(legs)} legs")
    out["legs"] = []
    for i, leg in enumerate(legs):
        path = f"legs[{i}]"
        sch.check_keys(leg, LEG_KEYS, path=path, error=err)
        v: dict[str, Any] = {k: sch.vector(leg[k], f"{path}.{k}", 2, error=err)
                             for k in ("base", "anchor")}
        for k in POSITIVE_KEYS:
            v[k] = sch.number(leg[k], f"{path}.{k}", positive=True, error=err)
        for k, length in (("c1", "l1"), ("c2", "l2")):
            v[k] = sch.number(leg[k], f"{path}.{k}", nonnegative=True, error=err)
            if v[k] > v[length]:
                raise err(f"{path}.{k}", f"a centre of mass on the link (0 <= {k} <= {length})",
                          leg[k])
        v["elbow"] = sch.choice(leg["elbow"], f"{path}.elbow", (1, -1), error=err)
        out["legs"].append(v)
    return out


def read_parameters(path) -> dict:
    """The parameter dictionary of a robot TOML file (unchecked; errors name the file).

    Parameters
    ----------
    path : path-like
        A robot TOML file.

    Returns
    -------
    dict

    Raises
    ------
    RobotConfigError
        A file that cannot be read or is not TOML.
    """
    return sch.read_toml(path, RobotConfigError)


def leg_tables(arrays: dict[str, np.ndarray], n: int) -> list[dict]:
    """The ``legs`` list of the schema from per-leg arrays (``arrays[key][i]`` for leg i).

    Parameters
    ----------
    arrays : dict of str to numpy.ndarray
        One array over the legs per key of :data:`LEG_KEYS`.
    n : int
        Number of legs.

    Returns
    -------
    list of dict
        Plain floats and lists; ``elbow`` an int.
    """
    legs = []
    for i in range(n):
        leg: dict[str, Any] = {}
        for key in LEG_KEYS:
            v = arrays[key][i]
            leg[key] = [float(x) for x in v] if np.ndim(v) else float(v)
        leg["elbow"] = int(leg["elbow"])
        legs.append(leg)
    return legs


def parameters_to_toml(d: dict, path=None) -> str:
    """A parameter dictionary (plain types, :meth:`Robot.to_dict`) as TOML text, also written to
    ``path`` when given (:func:`antibacklash.schema.write_toml`; :meth:`Robot.to_toml`).

    Parameters
    ----------
    d : dict
        Robot parameters with the keys of :meth:`Robot.to_dict` (SI units).
    path : path-like, optional
        The file to write.

    Returns
    -------
    str
        The TOML document.
    """
    return sch.write_toml(d, path)


def scaled_parameters(d: dict, **scale) -> dict:
    """A copy of ``d`` with parameters multiplied, e.g. ``platform_mass=1.2, m2=0.9``.

    Keys: ``platform_mass``, ``platform_inertia`` and any per-leg mass, inertia or length key
    (:data:`POSITIVE_KEYS`, ``c1``, ``c2``); the factor applies to every leg.

    Parameters
    ----------
    d : dict
        A parameter dictionary.
    **scale : float
        Factor per parameter name.

    Returns
    -------
    dict

    Raises
    ------
    TypeError
        An unknown parameter name (as for an unexpected keyword argument).
    """
    d = copy.deepcopy(d)
    for key, factor in scale.items():
        if key == "platform_mass":
            d["platform"]["mass"] *= factor
        elif key == "platform_inertia":
            d["platform"]["inertia"] *= factor
        elif key in POSITIVE_KEYS or key in ("c1", "c2"):
            for leg in d["legs"]:
                leg[key] *= factor
        else:
            raise TypeError(f"replace() got an unexpected parameter {key!r}")
    return d
