"""The sampled reference trajectory ``y_d(t)``, ``y_d'(t)``, ``y_d''(t)`` the controllers track.

Time is the first axis of every array; ``pose = [x, y, psi]`` (m, m, rad), ``velocity`` (m/s,
rad/s), ``acceleration`` (m/s^2, rad/s^2), the path length ``s`` (m) and its derivatives. Samples
are at a constant ``period`` (s). A path in space gives ``[x, y, z]`` (task "translation") or
``[x, y, z, rx, ry, rz]`` (task "spatial", roll-pitch-yaw angles, rad; ``Reference.task``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path as FilePath
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import schema as sch
from ..errors import ArgumentError, PathConfigError, UnreachablePoseError

if TYPE_CHECKING:
    from .laws import TimeLaw
    from .path import Path

__all__ = ["CSV_COLUMNS", "CSV_HEADER", "Reference", "column_name", "csv_columns",
           "rows_for_task", "transmission_table"]

#: The pose columns of a reference by its task.
TASK_COORDINATES = {"planar": ("x", "y", "psi"), "planar-xy": ("x", "y"),
                    "translation": ("x", "y", "z"), "spatial": ("x", "y", "z", "rx", "ry", "rz")}
_ANGLES = ("psi", "rx", "ry", "rz")

CSV_COLUMNS = (
    ("t", "s"), ("s", "m"), ("s_dot", "m/s"), ("s_ddot", "m/s^2"),
    ("x", "m"), ("y", "m"), ("psi", "rad"),
    ("x_dot", "m/s"), ("y_dot", "m/s"), ("psi_dot", "rad/s"),
    ("x_ddot", "m/s^2"), ("y_ddot", "m/s^2"), ("psi_ddot", "rad/s^2"),
)
"""Columns of ``Reference.to_csv``: (name, unit). The header names each column with its unit
as a suffix (``column_name``: ``t_s``, ``x_dot_m_s``, ``psi_ddot_rad_s2``), the scheme of
``Result.columns`` and ``result.csv``; a file with the earlier header ``t [s],s [m],...`` still
reads."""


def column_name(name: str, unit: str) -> str:
    """A column's name with its unit as suffix: ``/`` becomes ``_``, a power is its digit
    (``("x_ddot", "m/s^2")`` -> ``x_ddot_m_s2``), as in ``Result.columns``.

    Parameters
    ----------
    name : str
        The quantity.
    unit : str
        Its SI unit (``m``, ``m/s``, ``rad/s^2``).

    Returns
    -------
    str
    """
    return f"{name}_{unit.replace('/', '_').replace('^', '')}"


#: The header of ``Reference.to_csv``, and the one written before the unit-suffix names.
CSV_HEADER = ",".join(column_name(n, u) for n, u in CSV_COLUMNS)
_OLD_HEADER = ",".join(f"{n} [{u}]" for n, u in CSV_COLUMNS)

_ARRAYS = ("t", "pose", "velocity", "acceleration", "s", "s_dot", "s_ddot")


def csv_columns(coordinates) -> tuple[tuple[str, str], ...]:
    """The columns of ``Reference.to_csv`` for pose columns ``coordinates``: (name, unit); for
    the planar ``("x", "y", "psi")`` they are :data:`CSV_COLUMNS`.

    Parameters
    ----------
    coordinates : sequence of str
        The pose columns' names (``Reference.coordinates``).

    Returns
    -------
    tuple of (str, str)
    """
    def unit(name: str, suffix: str) -> str:
        return ("rad" if name in _ANGLES else "m") + suffix

    cols = [("t", "s"), ("s", "m"), ("s_dot", "m/s"), ("s_ddot", "m/s^2")]
    for tail, suffix in (("", ""), ("_dot", "/s"), ("_ddot", "/s^2")):
        cols += [(c + tail, unit(c, suffix)) for c in coordinates]
    return tuple(cols)


def _converted(arrays, own: tuple[str, ...], task, key: str = "path"):
    """``arrays`` (pose first, then its derivatives; columns ``own``) in the coordinates of
    ``task``: the same, a translation with the identity orientation appended for a spatial
    task, or a spatial pose without its angles for a translation (only where they are zero)."""
    names = tuple(c.name for c in task)
    if names == own:
        return arrays
    if own == TASK_COORDINATES["translation"] and names == TASK_COORDINATES["spatial"]:
        return [np.concatenate((a, np.zeros(a.shape[:-1] + (3,))), axis=-1) for a in arrays]
    if own == TASK_COORDINATES["spatial"] and names == TASK_COORDINATES["translation"]:
        worst = max(float(np.abs(a[..., 3:]).max(initial=0.0)) for a in arrays[:2])
        if worst > 0.0:
            raise PathConfigError(f"{key}.orientation", "no orientation schedule for a robot "
                                  "with the task (x, y, z)",
                                  message=f"the robot only translates (x, y, z), but the path "
                                          f"turns the platform (angles or rates up to "
                                          f"{worst:.4g}); leave out its orientation")
        return [a[..., :3] for a in arrays]
    raise PathConfigError(key, f"a path in the coordinates ({', '.join(names)})",
                          message=f"the path's poses are ({', '.join(own)}); a robot with the "
                                  f"task ({', '.join(names)}) cannot follow them"
                                  + (" (write its points with 3 elements, x, y, z)"
                                     if "z" in names and "z" not in own else ""))


def rows_for_task(pose, coordinates, task, key: str = "path") -> np.ndarray:
    """Poses of a path in space (columns ``coordinates``) in a robot's task coordinates.

    The same poses for the same coordinates; a translation ``[x, y, z]`` with the identity
    orientation appended for a spatial task; a spatial pose without its angles for a translation
    task, where they are zero (else :class:`~antibacklash.errors.PathConfigError`, as for any
    other pair).

    Parameters
    ----------
    pose : array_like, shape (N, k)
        Poses, m and rad.
    coordinates : sequence of str
        Their columns' names.
    task : sequence of Coordinate
        The robot's task coordinates.
    key : str
        Named in errors.

    Returns
    -------
    numpy.ndarray, shape (N, m)
    """
    return _converted([np.asarray(pose, dtype=float)], tuple(coordinates), task, key)[0]


def has_leg_table(robot) -> bool:
    """Whether :func:`transmission_table` describes ``robot`` (the n-RRR's arrays ``base``,
    ``anchor``, ``l1``, ``l2``); another robot of the interface is checked pose by pose, by its
    own ``check_reach``."""
    return all(hasattr(robot, a) for a in ("base", "anchor", "l1", "l2"))


def transmission_table(robot, pose):
    """Reach and transmission of every leg at many poses, without a Python loop over poses.

    For leg ``i`` with ``d = E + R(psi) p_i - A_i`` and ``D = |d|`` the elbow angle ``gamma``
    satisfies ``cos gamma = (l1^2 + l2^2 - D^2) / (2 l1 l2)``; the leg reaches its anchor iff
    ``|cos gamma| <= 1`` and its transmission is ``|sin(theta - phi)| = sin gamma``.

    Parameters
    ----------
    robot : Robot
        Needs the arrays ``base`` (n, 2), ``anchor`` (n, 2), ``l1``, ``l2`` (n,).
    pose : (N, 3) array_like

    Returns
    -------
    reachable : (N, n) bool
    transmission : (N, n) float, 0 where a leg does not reach.
    """
    pose = np.atleast_2d(np.asarray(pose, dtype=float))
    c, s = np.cos(pose[:, 2])[:, None], np.sin(pose[:, 2])[:, None]
    ax, ay = robot.anchor[:, 0][None], robot.anchor[:, 1][None]
    dx = pose[:, :1] + c * ax - s * ay - robot.base[:, 0][None]
    dy = pose[:, 1:2] + s * ax + c * ay - robot.base[:, 1][None]
    l1, l2 = robot.l1[None], robot.l2[None]
    cos_g = (l1**2 + l2**2 - (dx**2 + dy**2)) / (2.0 * l1 * l2)
    reachable = np.abs(cos_g) <= 1.0
    trans = np.sqrt(np.clip(1.0 - cos_g**2, 0.0, None))
    return reachable, np.where(reachable, trans, 0.0)


def out_of_reach(robot, pose, reachable_row, time: float | None = None) -> UnreachablePoseError:
    """The error for a pose where some leg does not reach (``reachable_row`` of
    :func:`transmission_table`): the robot's own message naming the leg, at ``time``."""
    try:
        robot.inverse_kinematics(pose)
    except UnreachablePoseError as exc:
        return UnreachablePoseError(pose, exc.leg, exc.reason, time=time)
    leg = int(np.flatnonzero(~np.asarray(reachable_row))[0])
    return UnreachablePoseError(pose, leg, "the leg cannot span the distance to its anchor",
                                time=time)


@dataclass(frozen=True, eq=False)
class Reference:
    """A sampled reference: ``N`` samples at a constant period.

    Slicing (``ref[:n]``, ``ref[a:b]``) returns a Reference of those samples (the later ones as
    its ``lookahead``); :meth:`head` keeps the first seconds.

    Attributes
    ----------
    t : (N,) ndarray
        Sample times ``t_k = t_0 + k * period`` (s).
    pose : (N, 3) ndarray
        ``y_d = [x, y, psi]`` (m, m, rad).
    velocity : (N, 3) ndarray
        ``y_d' = y_s s'`` (m/s, m/s, rad/s).
    acceleration : (N, 3) ndarray
        ``y_d'' = y_s s'' + y_ss s'^2`` (m/s^2, m/s^2, rad/s^2).
    s, s_dot, s_ddot : (N,) ndarray
        Path length (m), path speed (m/s), tangential acceleration (m/s^2).
    period : float
        Sampling period (s).
    path : Path or None
        The path sampled (None for a reference read from a file).
    law : TimeLaw or None
        The time law used.
    task : str or None
        The task of the pose columns: ``"planar"`` ``[x, y, psi]``, ``"planar-xy"``,
        ``"translation"`` ``[x, y, z]`` or ``"spatial"`` ``[x, y, z, rx, ry, rz]``; None: by the
        column count (3 planar, 2 planar-xy, 6 spatial). :attr:`coordinates` names them.
    lookahead : Reference or None
        The samples after a cut (``head``, a slice, ``Path.sample(duration=...)``): what the
        controllers' look-ahead (SMC's next sample, GPC's prediction horizon) sees beyond the
        last sample, so a run cut short follows the motion as the whole run does up to the cut
        instead of a reference that stops dead there. They are neither simulated nor part of
        ``__len__``, ``duration``, the metrics or ``to_csv``. None at the end of the
        motion. ``extended`` gives the samples followed by them.

    """

    t: np.ndarray
    pose: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    s: np.ndarray
    s_dot: np.ndarray
    s_ddot: np.ndarray
    period: float
    path: Path | None = field(default=None, repr=False)
    law: TimeLaw | None = field(default=None, repr=False)
    lookahead: Reference | None = field(default=None, repr=False)
    task: str | None = field(default=None, repr=False)

    def __post_init__(self):
        n = len(self.t)
        pose = np.asarray(self.pose)
        m = pose.shape[1] if pose.ndim == 2 and 2 <= pose.shape[1] <= 6 else 3
        for name in _ARRAYS:
            a = np.asarray(getattr(self, name), dtype=float)
            want = (n, m) if name in ("pose", "velocity", "acceleration") else (n,)
            if a.shape != want:
                raise ArgumentError(f"Reference.{name}: expected shape {want}, got {a.shape}")
            object.__setattr__(self, name, a)
        object.__setattr__(self, "period", float(self.period))
        if self.task is not None and (self.task not in TASK_COORDINATES
                                      or len(TASK_COORDINATES[self.task]) != m):
            raise ArgumentError(f"Reference.task: expected one of "
                                f"{', '.join(map(repr, TASK_COORDINATES))} with {m} columns, got "
                                f"{self.task!r}")
        ahead = self.lookahead
        if ahead is not None and (not isinstance(ahead, Reference) or ahead.lookahead is not None):
            raise ArgumentError("Reference.lookahead: expected a Reference without a lookahead "
                                "of its own (the samples after the last one)")
        if ahead is not None and len(ahead) == 0:
            object.__setattr__(self, "lookahead", None)

    # --------------------------------------------------------------------------- access
    def __len__(self) -> int:
        return len(self.t)

    def __getitem__(self, index) -> Reference:
        if not isinstance(index, slice):
            raise TypeError("a Reference is sliced with ref[a:b] (use ref.pose[k] etc. for one "
                            "sample)")
        step = 1 if index.step is None else index.step
        if step <= 0:
            raise ArgumentError("Reference slices need a positive step")
        arrays = {name: getattr(self, name)[index] for name in _ARRAYS}
        rows = range(len(self))[index]
        whole = self.extended()
        after = rows[-1] + step if len(rows) else len(whole)
        tail = {name: getattr(whole, name)[after::step] for name in _ARRAYS}
        ahead = (Reference(**tail, period=self.period * step, task=self.task)
                 if len(tail["t"]) and len(rows) else None)
        return replace(self, **arrays, period=self.period * step, lookahead=ahead)

    def extended(self) -> Reference:
        """The samples followed by the ``lookahead`` (itself when there is none).

        A controller binds to this (``Controller.reset``), so that its look-ahead at the last
        samples reads the motion that goes on after a cut.

        Returns
        -------
        Reference
            ``len(self) + len(self.lookahead)`` samples, without a lookahead.
        """
        ahead = self.lookahead
        if ahead is None:
            return self
        arrays: dict[str, Any] = {name: np.concatenate((getattr(self, name), getattr(ahead, name)))
                                  for name in _ARRAYS}
        return replace(self, **arrays, lookahead=None)

    def head(self, duration: float) -> Reference:
        """The samples with ``t - t_0 <= duration`` (s); the later ones become the
        ``lookahead``, so the controllers' look-ahead sees the motion go on past the cut.

        Parameters
        ----------
        duration : float
            s.

        Returns
        -------
        Reference
        """
        duration = sch.number(duration, "duration", nonnegative=True, error=PathConfigError)
        if len(self) == 0:
            return self
        count = int(math.floor(duration / self.period + 1e-9)) + 1
        return self[:count]

    @property
    def coordinates(self) -> tuple[str, ...]:
        """The names of the pose columns (``("x", "y", "psi")`` for a planar reference)."""
        if self.task is not None:
            return TASK_COORDINATES[self.task]
        width = self.pose.shape[1]
        for names in TASK_COORDINATES.values():
            if len(names) == width:
                return names
        return tuple(f"y{j + 1}" for j in range(width))

    def for_task(self, task) -> Reference:
        """This reference in the task coordinates of a robot (``robot.task``).

        A planar path, ``[x, y, psi]``: a robot whose task is ``"planar"`` (x, y, psi)
        takes the reference as it is; one whose task is ``"planar-xy"`` (x, y) takes its x and y
        columns, and only when the orientation schedule is zero throughout. A path in space: a
        robot of its task takes it as it is, a spatial robot takes a translation with the
        identity orientation, a translation robot a spatial path whose orientation is zero
        throughout (:func:`rows_for_task`).

        Parameters
        ----------
        task : sequence of Coordinate
            The robot's task coordinates.

        Returns
        -------
        Reference
            ``self`` for the planar task, else a reference with m columns.

        Raises
        ------
        PathConfigError
            A task the planar paths do not describe, or a non-zero psi schedule for x, y.
        """
        names = tuple(c.name for c in task)
        own = self.coordinates
        if names == own or (self.task is None and self.pose.shape[1] == len(names) != 3):
            return self
        if own != TASK_COORDINATES["planar"]:
            pose, vel, acc = _converted([self.pose, self.velocity, self.acceleration], own, task)
            ahead = None if self.lookahead is None else self.lookahead.for_task(task)
            width = pose.shape[1]
            new = next(k for k, v in TASK_COORDINATES.items() if len(v) == width
                       and v == names)
            return replace(self, pose=pose, velocity=vel, acceleration=acc, lookahead=ahead,
                           task=new)
        if names != ("x", "y"):
            raise PathConfigError("path", "a robot whose task is planar (x, y, psi) or x, y",
                                  message=f"the paths are planar (x, y, psi); a robot with the "
                                          f"task ({', '.join(names)}) cannot follow them")
        if self.pose.shape[1] != 3:
            raise PathConfigError("path", "a planar reference (x, y, psi)", self.pose.shape)
        worst = float(np.abs(self.pose[:, 2]).max(initial=0.0))
        if worst > 0.0 or np.abs(self.velocity[:, 2]).max(initial=0.0) > 0.0:
            raise PathConfigError("path.psi", "a zero orientation schedule for a robot with the "
                                  "task (x, y)",
                                  message=f"the robot moves only x and y, but the path turns the "
                                          f"platform (|psi| up to {worst:.4g} rad); set psi = 0")
        cols = slice(0, 2)
        ahead = None if self.lookahead is None else self.lookahead.for_task(task)
        return replace(self, pose=self.pose[:, cols], velocity=self.velocity[:, cols],
                       acceleration=self.acceleration[:, cols], lookahead=ahead,
                       task=None if self.task is None else "planar-xy")

    @property
    def duration(self) -> float:
        """Time spanned by the samples, ``t[-1] - t[0]`` (s)."""
        return float(self.t[-1] - self.t[0]) if len(self) else 0.0

    @property
    def speed(self) -> np.ndarray:
        """Speed of the point E, ``|[x', y']|`` (``|[x', y', z']|`` in space, m/s); equals
        ``|s'|``."""
        if "z" in self.coordinates:
            return np.linalg.norm(self.velocity[:, :3], axis=1)
        return np.hypot(self.velocity[:, 0], self.velocity[:, 1])

    def __repr__(self) -> str:
        return (f"Reference({len(self)} samples, period={self.period:g} s, "
                f"duration={self.duration:.6g} s)")

    # ------------------------------------------------------------------------ workspace
    def check_reachable(self, robot, margin: float = 0.05) -> np.ndarray:
        """Check that the robot reaches every sample with transmission >= ``margin``.

        The transmission of leg ``i`` is ``|sin(theta_i - phi_i)|`` (0 at a leg singularity,
        where links 1 and 2 are aligned); see :func:`transmission_table`. All samples are checked
        at once. A robot of the interface without ``transmission`` is checked by its
        ``check_reach`` alone (transmission 1 where it reaches).

        Parameters
        ----------
        robot : Robot
        margin : float, default 0.05
            Smallest admissible transmission, ``0 <= margin < 1``.

        Returns
        -------
        (N, n) ndarray
            Transmission of every leg at every sample.

        Raises
        ------
        UnreachablePoseError
            At the first failing sample, naming its time, pose and leg.
        """
        margin = sch.number(margin, "margin", nonnegative=True, error=PathConfigError)
        if margin >= 1.0:
            raise PathConfigError("margin", "a transmission margin 0 <= margin < 1", margin)
        if has_leg_table(robot):
            if self.pose.shape[1] != 3 or "z" in self.coordinates:
                self.for_task(robot.task)  # the error naming the coordinates
            reachable, trans = transmission_table(robot, self.pose)
        else:  # any object with the per-pose Robot interface
            reachable, trans = self._transmission_loop(robot)
        bad = ~reachable | (trans < margin)
        rows = np.flatnonzero(bad.any(axis=1))
        if rows.size == 0:
            return trans
        k = int(rows[0])
        pose, time = self.pose[k], float(self.t[k])
        if not reachable[k].all():
            raise out_of_reach(robot, pose, reachable[k], time)
        leg = int(np.argmin(trans[k]))
        raise UnreachablePoseError(
            pose, leg, f"transmission |sin(theta - phi)| = {trans[k, leg]:.3g} is below the margin "
            f"{margin:g} (close to a leg singularity)", time=time)

    def _transmission_loop(self, robot):
        n = robot.n
        reachable = np.ones((len(self), n), dtype=bool)
        trans = np.zeros((len(self), n))
        measure = getattr(robot, "transmission", None)
        own = self.coordinates
        poses = (self.pose[:, :robot.m] if own == TASK_COORDINATES["planar"]  # x, y first
                 else rows_for_task(self.pose, own, robot.task))
        for k, pose in enumerate(poses):
            try:
                if measure is not None:
                    trans[k] = measure(pose)
                else:  # a robot of the interface without a transmission: its reach check
                    robot.check_reach(pose)
                    trans[k] = 1.0
            except UnreachablePoseError as exc:
                reachable[k, exc.leg if exc.leg is not None else 0] = False
        return reachable, trans

    # ----------------------------------------------------------------------------- files
    def table(self) -> np.ndarray:
        """The samples as an ``(N, 13)`` array in the order of :data:`CSV_COLUMNS` (in space
        ``(N, 4 + 3 m)``, :func:`csv_columns`).

        Returns
        -------
        numpy.ndarray
        """
        return np.column_stack((self.t, self.s, self.s_dot, self.s_ddot, self.pose,
                                self.velocity, self.acceleration))

    def to_csv(self, file) -> FilePath:
        """Write the samples as CSV with the header row ``CSV_HEADER`` (``t_s,s_m,...``).

        Parameters
        ----------
        file : path-like

        Returns
        -------
        pathlib.Path
        """
        file = FilePath(file)
        own = self.coordinates
        header = (CSV_HEADER if own == TASK_COORDINATES["planar"]
                  else ",".join(column_name(n, u) for n, u in csv_columns(own)))
        np.savetxt(file, self.table(), delimiter=",", header=header, comments="", fmt="%.12g")
        return file

    @classmethod
    def from_csv(cls, file) -> Reference:
        """Read a file written by ``to_csv`` (``path`` and ``law`` are None), also one with
        the earlier header ``t [s],s [m],...``.

        Parameters
        ----------
        file : path-like

        Returns
        -------
        Reference
        """
        file = FilePath(file)
        with file.open() as fh:
            header = fh.readline().strip()
        headers = {",".join(column_name(n, u) for n, u in csv_columns(v)): k
                   for k, v in TASK_COORDINATES.items() if k != "planar-xy"}
        if header not in (CSV_HEADER, _OLD_HEADER) and header not in headers:
            raise PathConfigError("<header>", CSV_HEADER, header, source=str(file))
        task = headers.get(header, "planar")
        m = len(TASK_COORDINATES[task])
        data = np.loadtxt(file, delimiter=",", skiprows=1, ndmin=2)
        t = data[:, 0]
        period = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        return cls(t=t, s=data[:, 1], s_dot=data[:, 2], s_ddot=data[:, 3],
                   pose=data[:, 4:4 + m], velocity=data[:, 4 + m:4 + 2 * m],
                   acceleration=data[:, 4 + 2 * m:4 + 3 * m], period=period,
                   task=None if task == "planar" else task)
