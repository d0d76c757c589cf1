"""Robot files of any kind: :func:`load_robot` (docs/guide/robots.md).

A robot TOML file (or its dictionary) is either

* the native n-RRR schema (``name``, ``gravity``, ``platform``, ``[[legs]]``; no ``type`` key,
  or ``type = "n-RRR"``): a :class:`~antibacklash.robot.Robot`; or
* a kinematic tree with loop closures, ``type = "urdf"`` (or ``"mjcf"``): a
  :class:`~antibacklash.robot.pinocchio.PinocchioRobot`::

      type = "urdf"
      file = "five_bar.urdf"          # relative to the robot TOML's folder
      actuated = ["drive1", "drive2", "drive3"]
      platform = "effector"           # the frame that carries the task coordinates
      task = "planar-xy"              # planar | planar-xy | translation | spatial
      gravity = [0.0, -9.81]          # m/s^2 (a URDF carries none); default 0
      drive_inertia = 0.005           # kg m^2 (revolute) or kg (prismatic): a number or a list
      home = [0.0, 0.2]               # optional: the home pose (default: the reference's)
      [[closures]]
      frames = ["tip2", "effector"]
      kind = "point"                  # point | weld
      [reference]                     # the assembly branch: joint values, rad or m
      drive1 = 2.1

Every error is a one-line :class:`~antibacklash.errors.RobotConfigError` naming the file and the
element (key, frame, joint).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import schema as sch
from ..errors import ConfigError, RobotConfigError
from .model import Robot

__all__ = ["NATIVE_TYPES", "TREE_TYPES", "load_robot"]

#: ``type`` values of the native n-RRR schema.
NATIVE_TYPES = ("n-RRR",)
#: ``type`` values of a kinematic tree read by Pinocchio.
TREE_TYPES = ("urdf", "mjcf")
_TREE_REQUIRED = ("type", "file", "actuated", "platform", "task")
_TREE_OPTIONAL = ("name", "closures", "gravity", "drive_inertia", "reference", "home")
_E = RobotConfigError


def load_robot(path_or_dict, *, base_dir=None, source: str | None = None):
    """The robot of any robot file: a native n-RRR :class:`~antibacklash.robot.Robot` or a
    :class:`~antibacklash.robot.pinocchio.PinocchioRobot` (``type = "urdf"`` / ``"mjcf"``).

    Parameters
    ----------
    path_or_dict : path-like or mapping
        A robot TOML file, or its parsed table.
    base_dir : path-like, optional
        Folder of a table's relative ``file`` (default: the TOML's folder, or the working folder
        for a table).
    source : str, optional
        The file named in errors (default the path).

    Returns
    -------
    ParallelRobot
        ``Robot`` or ``PinocchioRobot``.

    Raises
    ------
    FileNotFoundError
        No such robot file.
    RobotConfigError
        One line naming the file and the element: a missing key, a closure frame or actuated
        joint not in the tree, an unconstrained platform, a singular assembly, a task that does
        not match the platform's freedom.
    """
    if isinstance(path_or_dict, Mapping):
        d = dict(path_or_dict)
        base = Path(base_dir) if base_dir is not None else Path.cwd()
    elif isinstance(path_or_dict, (str, os.PathLike)):
        file = Path(path_or_dict)
        source = source or str(file)
        d = sch.read_toml(file, _E)  # a missing file: FileNotFoundError, as for any file
        base = Path(base_dir) if base_dir is not None else file.parent
    else:
        raise _E("<root>", "a robot file name or a robot table", type(path_or_dict).__name__,
                 source=source)
    kind = d.get("type")
    if kind is None or kind in NATIVE_TYPES:
        d.pop("type", None)
        return Robot.from_dict(d, source=source)
    if kind not in TREE_TYPES:
        raise _E("type", f"one of {', '.join(NATIVE_TYPES + TREE_TYPES)}", kind, source=source)
    try:
        return _tree_robot(d, base, source)
    except ConfigError as exc:
        raise (exc.with_source(source) if source and exc.source is None else exc) from None


def _strings(value, key: str) -> list[str]:
    if isinstance(value, str) or not isinstance(value, (list, tuple)) or not value or \
            not all(isinstance(v, str) for v in value):
        raise _E(key, "a non-empty list of names", value)
    return list(value)


def _tree_robot(d: dict, base: Path, source: str | None):
    from .pinocchio import PinocchioRobot  # Pinocchio is imported only for a tree robot

    sch.check_keys(d, _TREE_REQUIRED, _TREE_OPTIONAL, error=_E)
    file = d["file"]
    if not isinstance(file, str) or not file.strip():
        raise _E("file", "a file name", file)
    path = Path(file)
    if not path.is_absolute():
        path = base / path
    if not path.is_file():
        raise _E("file", "an existing robot model file", file,
                 message=f"no such {d['type'].upper()} file {file!r}")
    actuated = _strings(d["actuated"], "actuated")
    platform = d["platform"]
    if not isinstance(platform, str):
        raise _E("platform", "a frame name", platform)
    task = d["task"]
    if not isinstance(task, str):
        raise _E("task", "a task name", task)
    closures = []
    raw = d.get("closures", [])
    if not isinstance(raw, list):
        raise _E("closures", "a list of [[closures]] tables", raw)
    for i, c in enumerate(raw):
        key = f"closures[{i}]"
        sch.check_keys(c, ("frames",), ("kind",), path=key, error=_E)
        frames = _strings(c["frames"], f"{key}.frames")
        if len(frames) != 2:
            raise _E(f"{key}.frames", "two frame names", c["frames"])
        kind = sch.choice(c.get("kind", "point"), f"{key}.kind", ("point", "weld"), error=_E)
        closures.append((frames[0], frames[1], kind))
    kwargs: dict[str, Any] = {}
    if "gravity" in d:
        kwargs["gravity"] = sch.vector(d["gravity"], "gravity", error=_E)
    if "drive_inertia" in d:
        v = d["drive_inertia"]
        kwargs["drive_inertia"] = (sch.vector(v, "drive_inertia", len(actuated), error=_E)
                                   if isinstance(v, list) else
                                   sch.number(v, "drive_inertia", nonnegative=True, error=_E))
    if "reference" in d:
        ref = d["reference"]
        if isinstance(ref, Mapping):
            kwargs["reference"] = {str(k): (sch.vector(v, f"reference.{k}", error=_E)
                                            if isinstance(v, list) else
                                            sch.number(v, f"reference.{k}", error=_E))
                                   for k, v in ref.items()}
        else:
            kwargs["reference"] = sch.vector(ref, "reference", error=_E)
    if "home" in d:
        kwargs["home"] = sch.vector(d["home"], "home", error=_E)
    if "name" in d:
        if not isinstance(d["name"], str):
            raise _E("name", "a string", d["name"])
        kwargs["name"] = d["name"]
    build = PinocchioRobot.from_urdf if d["type"] == "urdf" else PinocchioRobot.from_mjcf
    robot = build(path, actuated=actuated, platform=platform, task=task, closures=closures,
                  source=source, **kwargs)
    robot.table = {**d, "file": str(path.resolve())}
    return robot
