"""A path: segments joined end to end, an orientation law and optional stops (docs/design.md, section 5).

The path length ``s`` runs from 0 to ``L = sum L_k``; segment ``k`` covers ``[s_k, s_{k+1}]``. The
platform pose along the path is ``y(s) = [p(s), psi(s)]`` with the derivatives in ``s``

    y_s  = [t(s), psi_s(s)],           y_ss = [kappa(s) n(s), psi_ss(s)],

and with a time law ``s(t)`` (chain rule, exact)

    y'(t) = y_s s',                     y''(t) = y_s s'' + y_ss s'^2.

Continuity rules, checked when the path is built:

* position: each segment starts where the previous one ends, within :data:`POSITION_TOLERANCE`;
* tangent: the unit tangents meet within :data:`TANGENT_TOLERANCE` (rad), or the junction is a
  *stop*, where the time law comes to rest (``s' = 0``), so the velocity stays continuous;
* orientation: with the ``linear`` psi law, ``psi_s`` must agree on both sides of a junction within
  :data:`PSI_SLOPE_TOLERANCE`, or the junction is a stop (the ``smooth`` law never needs one).

Stops split the path into sections; the time law runs rest to rest over each section in turn.

In space (segments of ``dim = 3``: :class:`~.segments.Line` with 3-element points,
:class:`~.segments.Arc3`, :class:`~.segments.Helix`) the pose is ``[x, y, z]`` (task
"translation") without an orientation schedule, and ``[x, y, z, rx, ry, rz]`` (task "spatial")
with one (:class:`~.orientation.SpatialOrientation`: roll-pitch-yaw angles, rad, interpolated on
SO(3)); ``y_ss = [d^2 p/ds^2, rpy_ss]``. With ``slerp`` the world angular rate per unit length
must agree at a junction without a stop, within :data:`PSI_SLOPE_TOLERANCE` (rad/m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import cast

import numpy as np

from .. import schema as sch
from ..errors import PathConfigError, UnreachablePoseError
from .laws import Profile, TimeLaw, trapezoidal
from .orientation import Orientation, SpatialOrientation
from .reference import TASK_COORDINATES, Reference, rows_for_task
from .segments import Arc, Line, Segment

__all__ = ["Path", "Schedule", "default_reference", "POSITION_TOLERANCE", "TANGENT_TOLERANCE",
           "PSI_SLOPE_TOLERANCE", "PITCH_LIMIT", "DEFAULT_V_MAX", "DEFAULT_A_MAX", "DEFAULT_PERIOD"]

POSITION_TOLERANCE = 1e-9
"""Largest gap between the end of a segment and the start of the next (m)."""

TANGENT_TOLERANCE = 1e-6
"""Largest angle between the tangents at a junction without a stop (rad)."""

PSI_SLOPE_TOLERANCE = 1e-9
"""Largest jump of dpsi/ds at a junction without a stop, ``linear`` psi law (rad/m)."""

PITCH_LIMIT = math.radians(80.0)
"""Largest |ry| of a spatial path's orientation (rad): the angles are singular at +-pi/2."""

DEFAULT_V_MAX = 0.5
"""Speed limit of the default reference (m/s)."""

DEFAULT_A_MAX = 5.0
"""Acceleration limit of the default reference (m/s^2)."""

DEFAULT_PERIOD = 1e-3
#: The most samples a reference may have (2000 s at 1 ms): a bound checked before allocating.
MAX_SAMPLES = 2_000_000
"""Sampling period of the default reference (s)."""


def _distance(a, b) -> float:
    """|a - b| (m): ``hypot`` in the plane, the Euclidean norm in space."""
    d = np.asarray(a) - np.asarray(b)
    return float(np.hypot(*d)) if d.size == 2 else float(np.linalg.norm(d))


def _fmt(p) -> str:
    return "(" + ", ".join(f"{v:.9g}" for v in p) + ")"


class Schedule:
    """The time law applied to a path section by section: ``s(t)`` over the whole path.

    Attributes
    ----------
    profiles : list of Profile
        One rest-to-rest profile per section (sections are separated by stops).
    offsets : ndarray
        Path length at the start of each section (m).
    start_times : ndarray
        Time at the start of each section (s).
    duration : float
        Total motion time (s).
    knots : ndarray
        Every time at which the law switches phase (jerk or acceleration changes), section
        boundaries included (s).
    """

    def __init__(self, profiles: Sequence[Profile], offsets):
        self.profiles = list(profiles)
        self.offsets = np.asarray(offsets, dtype=float)
        durations = np.array([p.duration for p in self.profiles])
        self.start_times = np.concatenate(([0.0], np.cumsum(durations)[:-1]))
        self.duration = float(np.sum(durations))
        self.knots = np.unique(np.concatenate(
            [t0 + p.knots for t0, p in zip(self.start_times, self.profiles)]))

    def section(self, t):
        """Index of the section active at time ``t`` (right-continuous at the stops).

        Parameters
        ----------
        t : float
            Time, s.

        Returns
        -------
        int
        """
        t = np.asarray(t, dtype=float)
        k = np.searchsorted(self.start_times, t, side="right") - 1
        return np.clip(k, 0, len(self.profiles) - 1)

    def evaluate(self, t):
        """``s``, ``s'``, ``s''``, ``s'''`` (m, m/s, m/s^2, m/s^3) at times ``t`` (s).

        Parameters
        ----------
        t : float or array_like
            Times, s.

        Returns
        -------
        tuple of numpy.ndarray
            ``(s, s', s'', s''')``, each shaped like ``t``.
        """
        t = np.asarray(t, dtype=float)
        k = self.section(t)
        out = [np.zeros(t.shape) for _ in range(4)]
        for i, prof in enumerate(self.profiles):
            mask = k == i
            if not np.any(mask):
                continue
            vals = prof.evaluate(t[mask] - self.start_times[i])
            out[0][mask] = self.offsets[i] + vals[0]
            for o, v in zip(out[1:], vals[1:]):
                o[mask] = v
        return tuple(out)


class Path:
    """Segments joined end to end with an orientation law and optional stops.

    Parameters
    ----------
    segments : sequence of Segment
        :class:`~.segments.Line` and :class:`~.segments.Arc` objects in the plane, or
        :class:`~.segments.Line` (3-element points), :class:`~.segments.Arc3` and
        :class:`~.segments.Helix` objects in space, in travel order.
    psi : float, sequence of float or Orientation, default 0.0
        Orientation of the platform (rad): a number (constant), ``len(segments) + 1`` values at
        the segment ends (linear in the path length inside each segment), or an
        :class:`~.orientation.Orientation` (e.g. ``Orientation.smooth(values)``).
    stops : sequence of int, default ()
        Junctions where the motion comes to rest: stop ``k`` (``1 <= k < len(segments)``) lies
        between ``segments[k - 1]`` and ``segments[k]``. A corner (tangent discontinuity) is
        allowed only at a stop.
    orientation : SpatialOrientation or array_like, optional
        For a path in space: the platform orientation (roll-pitch-yaw, rad): a
        :class:`~.orientation.SpatialOrientation`, one ``(rx, ry, rz)`` (constant) or one per
        segment end (slerp). Without it the path is a translation ``[x, y, z]``. A planar path
        takes ``psi`` instead.

    Attributes
    ----------
    task : str
        ``"planar"`` (pose ``[x, y, psi]``), ``"translation"`` (``[x, y, z]``) or ``"spatial"``
        (``[x, y, z, rx, ry, rz]``).
    coordinates : tuple of str
        The names of the pose's columns.
    dim : int
        2 (planar) or 3 (in space).

    Raises
    ------
    PathConfigError
        Empty path, a gap between segments (> :data:`POSITION_TOLERANCE` m), a corner without a
        stop (> :data:`TANGENT_TOLERANCE` rad), a psi slope jump without a stop (``linear`` law),
        a bad stop index or a wrong number of psi values. The message names the segments.
    """

    def __init__(self, segments: Sequence[Segment], psi=0.0, stops: Sequence[int] = (),
                 orientation=None):
        if isinstance(segments, Segment):
            segments = [segments]
        segments = list(segments)
        if not segments:
            raise PathConfigError("segments", "at least one segment", message="a path needs at "
                                  "least one segment")
        for i, seg in enumerate(segments):
            if not isinstance(seg, Segment):
                raise PathConfigError(f"segments[{i}]", "a Line or an Arc", type(seg).__name__)
            if seg.dim != segments[0].dim:
                raise PathConfigError(f"segments[{i}]", f"a segment in {segments[0].dim}-D as "
                                      "segments[0] (all in the plane or all in space)",
                                      f"{seg.dim}-D")
        self.segments: tuple[Segment, ...] = tuple(segments)
        self.dim = segments[0].dim
        m = len(segments)
        self.lengths = np.array([seg.length for seg in segments])
        self.boundaries = np.concatenate(([0.0], np.cumsum(self.lengths)))
        self.length = float(self.boundaries[-1])

        self.spatial: SpatialOrientation | None = None
        if self.dim == 3:
            zero = (psi.kind == "constant" and psi.values[0] == 0.0
                    if isinstance(psi, Orientation) else isinstance(psi, (int, float)) and psi == 0)
            if not zero:
                raise PathConfigError("psi", "no psi on a path in space (give its orientation)",
                                      message="psi is the orientation of a planar path; a path "
                                              "in space takes an orientation schedule "
                                              "(orientation = {type = \"smooth\", values = "
                                              "[[rx, ry, rz], ...]})")
            if orientation is not None and not isinstance(orientation, SpatialOrientation):
                rows = np.asarray(orientation, dtype=float)
                orientation = (SpatialOrientation.constant(rows) if rows.ndim == 1
                               else SpatialOrientation.slerp(rows))
            self.spatial = orientation
        elif orientation is not None:
            raise PathConfigError("orientation", "no orientation schedule on a planar path",
                                  message="a planar path turns the platform by psi; an "
                                          "orientation schedule needs segments in space "
                                          "(3-element points, arc3, helix)")
        self.task = "planar" if self.dim == 2 else (
            "translation" if self.spatial is None else "spatial")
        self.coordinates = TASK_COORDINATES[self.task]
        if isinstance(psi, Orientation):
            self.orientation = psi
        elif isinstance(psi, (int, float, np.integer, np.floating)) and not isinstance(psi, bool):
            self.orientation = Orientation.constant(cast(float, psi))
        else:
            self.orientation = Orientation.linear(psi)
        self.psi_knots = self.orientation.knots(m)
        if self.spatial is not None:
            self.rpy_knots = self.spatial.knots(m)

        self.stops = self._check_stops(stops, m)
        self._check_continuity()
        # Sections between stops: (first segment, last segment) and their path-length range.
        bounds = [0, *self.stops, m]
        self._sections = [(bounds[i], bounds[i + 1] - 1) for i in range(len(bounds) - 1)]
        if self.task == "spatial":  # 32 points of each segment
            u = np.linspace(0.0, 1.0, 33)
            s = (self.boundaries[:-1, None] + self.lengths[:, None] * u).ravel()
            self._check_pitch(self.pose(s)[:, 4])

    # ------------------------------------------------------------------------------ checks
    @staticmethod
    def _check_stops(stops, m) -> tuple[int, ...]:
        if isinstance(stops, (str, bytes)) or not isinstance(stops, Sequence):
            raise PathConfigError("stops", "a list of junction indices", stops)
        out = []
        for j, k in enumerate(stops):
            if isinstance(k, bool) or not isinstance(k, (int, np.integer)):
                raise PathConfigError(f"stops[{j}]", "an integer junction index", k)
            if not 1 <= k <= m - 1:
                raise PathConfigError(f"stops[{j}]", f"a junction index 1 <= k <= {m - 1} (stop k "
                                      "lies between segments[k-1] and segments[k])", k)
            out.append(int(k))
        return tuple(sorted(set(out)))

    def _check_continuity(self) -> None:
        for k in range(1, len(self.segments)):
            prev, seg = self.segments[k - 1], self.segments[k]
            gap = _distance(seg.start, prev.end)
            if gap > POSITION_TOLERANCE:
                raise PathConfigError(
                    f"segments[{k}]", "", message=(
                        f"starts at {_fmt(seg.start)} m but segments[{k - 1}] ends at "
                        f"{_fmt(prev.end)} m (gap {gap:.3g} m > {POSITION_TOLERANCE:g} m): the "
                        "path must be continuous"))
            if k in self.stops:
                continue
            t0, t1 = prev.end_tangent, seg.start_tangent
            if self.dim == 2:
                angle = math.atan2(t0[0] * t1[1] - t0[1] * t1[0], float(t0 @ t1))
            else:
                angle = math.atan2(float(np.linalg.norm(np.cross(t0, t1))), float(t0 @ t1))
            if abs(angle) > TANGENT_TOLERANCE:
                raise PathConfigError(
                    f"segments[{k}]", "", message=(
                        f"corner of {math.degrees(angle):.4g} deg between segments[{k - 1}] and "
                        f"segments[{k}] at {_fmt(seg.start)} m: make the tangents meet or put a "
                        f"stop there (stops = [{k}])"))
            if self.orientation.kind == "linear":
                v = self.psi_knots
                left = (v[k] - v[k - 1]) / self.lengths[k - 1]
                right = (v[k + 1] - v[k]) / self.lengths[k]
                if abs(left - right) > PSI_SLOPE_TOLERANCE:
                    raise PathConfigError(
                        f"segments[{k}]", "", message=(
                            f"dpsi/ds jumps from {left:.4g} to {right:.4g} rad/m between "
                            f"segments[{k - 1}] and segments[{k}] (linear psi law): put a stop "
                            f"there (stops = [{k}]) or use psi type \"smooth\""))
            if self.spatial is not None and self.spatial.kind == "slerp":
                rates = self.spatial.rates(self.lengths)
                jump = float(np.linalg.norm(rates[k, 0] - rates[k - 1, 1]))
                if jump > PSI_SLOPE_TOLERANCE:
                    raise PathConfigError(
                        f"segments[{k}]", "", message=(
                            f"the angular rate per length jumps by {jump:.4g} rad/m between "
                            f"segments[{k - 1}] and segments[{k}] (slerp orientation): put a "
                            f"stop there (stops = [{k}]) or use orientation type \"smooth\""))

    def _check_pitch(self, ry) -> None:
        """The roll-pitch-yaw angles are singular at ry = +-pi/2: refuse a schedule whose |ry|
        exceeds :data:`PITCH_LIMIT` (its angle rates grow as 1 / cos ry)."""
        worst = float(np.abs(ry).max(initial=0.0))
        if worst > PITCH_LIMIT:
            raise PathConfigError(
                "orientation", "", message=(
                    f"ry reaches {math.degrees(worst):.4g} deg: the roll-pitch-yaw angles are "
                    f"singular at ry = +-90 deg; keep |ry| <= {math.degrees(PITCH_LIMIT):g} deg"))

    # ---------------------------------------------------------------------------- geometry
    @property
    def closed(self) -> bool:
        """True when the path ends where it starts (within :data:`POSITION_TOLERANCE`)."""
        return bool(_distance(self.end, self.start) <= POSITION_TOLERANCE)

    @property
    def start(self) -> np.ndarray:
        """First point (m)."""
        return self.segments[0].start

    @property
    def end(self) -> np.ndarray:
        """Last point (m)."""
        return self.segments[-1].end

    @property
    def start_pose(self) -> np.ndarray:
        """Pose at ``s = 0`` (``[x, y, psi]`` for a planar path, :attr:`coordinates`)."""
        return self.pose(0.0)

    @property
    def sections(self) -> list[tuple[float, float, int, int]]:
        """The parts between stops: ``(s_start, s_end, first segment, last segment)`` each (m);
        a time law runs rest to rest over each."""
        return [(float(self.boundaries[lo]), float(self.boundaries[hi + 1]), lo, hi)
                for lo, hi in self._sections]

    def locate(self, s, lo=None, hi=None):
        """Segment index and local arc length of path lengths ``s``.

        A point on a junction belongs to the following segment (except ``s = L``). ``lo``/``hi``
        restrict the index (used inside a section, so that round-off cannot cross a stop).

        Parameters
        ----------
        s : float or array_like
            Path lengths, m (0 <= s <= length).
        lo, hi : array_like, optional
            Segment indices to search between (a warm start for sorted ``s``).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Segment indices and arc lengths within those segments, m.
        """
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        idx = np.searchsorted(self.boundaries, s, side="right") - 1
        idx = np.clip(idx, 0 if lo is None else lo, len(self.segments) - 1 if hi is None else hi)
        local = np.clip(s - self.boundaries[idx], 0.0, self.lengths[idx])
        return idx, local

    def geometry(self, s, lo=None, hi=None):
        """Pose ``y(s)`` and its path derivatives ``y_s``, ``y_ss`` at path lengths ``s``.

        Returns three arrays of shape ``s.shape + (3,)``: ``[x, y, psi]`` (m, rad),
        ``[t_x, t_y, psi_s]`` (1, rad/m) and ``[kappa n_x, kappa n_y, psi_ss]`` (1/m, rad/m^2).
        In space: ``[p, rpy]``, ``[t, rpy_s]``, ``[d^2 p/ds^2, rpy_ss]`` (``s.shape + (6,)``),
        or the position parts alone for a translation (``s.shape + (3,)``).

        Parameters
        ----------
        s : float or array_like
            Path lengths, m (0 <= s <= length).
        lo, hi : array_like, optional
            Segment indices to search between (a warm start for sorted ``s``).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            ``y``, ``y_s``, ``y_ss``, each (N, 3).
        """
        s = np.asarray(s, dtype=float)
        shape = s.shape
        idx, local = self.locate(s.ravel(), lo if lo is None else np.ravel(lo),
                                 hi if hi is None else np.ravel(hi))
        n, dim = idx.size, self.dim
        pos, tan, curv = np.zeros((n, dim)), np.zeros((n, dim)), np.zeros((n, dim))
        for k, seg in enumerate(self.segments):
            mask = idx == k
            if not np.any(mask):
                continue
            sl = local[mask]
            pos[mask] = seg.position(sl)
            tan[mask] = seg.tangent(sl)
            if dim == 2:
                curv[mask] = seg.curvature(sl)[:, None] * seg.normal(sl)
            else:
                curv[mask] = seg.curvature_vector(sl)
        width = len(self.coordinates)
        if self.task == "translation":
            return pos.reshape(shape + (3,)), tan.reshape(shape + (3,)), curv.reshape(shape + (3,))
        law = self.orientation if self.spatial is None else self.spatial
        psi, psi_s, psi_ss = law.evaluate(idx, local / self.lengths[idx], self.lengths[idx])
        pose = np.column_stack((pos, psi)).reshape(shape + (width,))
        d1 = np.column_stack((tan, psi_s)).reshape(shape + (width,))
        d2 = np.column_stack((curv, psi_ss)).reshape(shape + (width,))
        return pose, d1, d2

    def pose(self, s):
        """Pose ``[x, y, psi]`` at path lengths ``s`` (m, rad); in space the columns of
        :attr:`coordinates`.

        Parameters
        ----------
        s : float or array_like
            Path lengths, m (0 <= s <= length).

        Returns
        -------
        numpy.ndarray, shape (3,) or (N, 3) (or (6,), (N, 6))
        """
        return self.geometry(s)[0]

    def check_reach(self, robot, law: TimeLaw | None = None, step: float = 1e-3) -> None:
        """Check on the geometry alone, every ``step`` (m) of path length, that every leg reaches
        its anchor: cheap, and done before a time law is sampled. Raises
        :class:`~antibacklash.errors.UnreachablePoseError` at the first point out of reach,
        with the time ``law`` reaches it when a law is given.

        Parameters
        ----------
        robot : Robot
        law : TimeLaw, optional
            With it, the error gives the time at which the law would reach the point.
        step : float
            Spacing of the checked points, m.

        Raises
        ------
        UnreachablePoseError
            At the first point a leg cannot reach.
        """
        from .reference import has_leg_table, out_of_reach, transmission_table

        count = max(int(math.ceil(self.length / step)), 1) + 1
        s = np.linspace(0.0, self.length, min(count, MAX_SAMPLES))
        pose = self.pose(s)
        if not has_leg_table(robot) or self.task != "planar":
            # any other robot: its own reach check, pose by pose, in its task coordinates
            rows = (pose[:, :robot.m] if self.task == "planar"  # x, y first: planar paths
                    else rows_for_task(pose, self.coordinates, robot.task))
            for k, p in enumerate(rows):
                try:
                    robot.check_reach(p)
                except UnreachablePoseError as exc:
                    time = None if law is None else self._time_at(law, float(s[k]))
                    raise UnreachablePoseError(pose[k], exc.leg, exc.reason, time=time,
                                               coordinates=self.coordinates) from None
            return
        reachable, _ = transmission_table(robot, pose)
        rows = np.flatnonzero(~reachable.all(axis=1))
        if rows.size == 0:
            return
        k = int(rows[0])
        time = None if law is None else self._time_at(law, float(s[k]))
        raise out_of_reach(robot, pose[k], reachable[k], time)

    def _time_at(self, law: TimeLaw, s_target: float) -> float:
        """The first time the law reaches path length ``s_target`` (bisection on s(t))."""
        sched = self.schedule(law)
        lo, hi = 0.0, sched.duration
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if float(sched.evaluate(np.array([mid]))[0][0]) < s_target:
                lo = mid
            else:
                hi = mid
        return hi

    # --------------------------------------------------------------------------- timing
    def schedule(self, law: TimeLaw) -> Schedule:
        """The law run rest to rest over each section between stops.

        Parameters
        ----------
        law : TimeLaw

        Returns
        -------
        Schedule
        """
        if not isinstance(law, TimeLaw):
            raise TypeError(f"law: expected a TimeLaw (trapezoidal(...), smooth(...)), got "
                            f"{type(law).__name__}")
        offsets = [self.boundaries[lo] for lo, _ in self._sections]
        # in path order: a tabulated law gives each section its own table
        profiles = law.profiles([self.boundaries[hi + 1] - self.boundaries[lo]
                                 for lo, hi in self._sections])
        return Schedule(profiles, offsets)

    def duration(self, law: TimeLaw) -> float:
        """Motion time along the whole path with ``law`` (s).

        Parameters
        ----------
        law : TimeLaw

        Returns
        -------
        float
            s, every section between stops from rest to rest.
        """
        return self.schedule(law).duration

    def sample(self, law: TimeLaw, period: float = DEFAULT_PERIOD,
               duration: float | None = None) -> Reference:
        """The reference ``y_d(t)``, ``y_d'(t)``, ``y_d''(t)`` at ``t_k = k * period``.

        Samples ``k = 0 .. K`` with ``K = ceil(T / period)``, ``T`` the motion time, so the last
        sample is at rest at the end of the path; with ``duration`` (s) only the samples up to
        it, the later ones kept as the reference's ``lookahead`` (what the controllers'
        look-ahead sees past the cut; docs/design.md section 5). Derivatives are exact (module
        notes). More than ``MAX_SAMPLES`` samples is an error (before anything is
        allocated), naming the count.

        Parameters
        ----------
        law : TimeLaw
        period : float
            Sampling period, s.
        duration : float, optional
            Only the samples up to this time, s (the rest as the look-ahead).

        Returns
        -------
        Reference
        """
        period = sch.number(period, "period", positive=True, error=PathConfigError)
        sched = self.schedule(law)
        count = max(int(math.ceil(sched.duration / period - 1e-9)), 1)
        cut = None
        if duration is not None:
            limit = int(math.floor(duration / period + 1e-9))
            if limit < count:
                cut = max(limit, 0)
                # the samples after the cut are the look-ahead (up to the sample limit)
                count = min(count, max(cut, MAX_SAMPLES - 1))
        if (count if cut is None else cut) + 1 > MAX_SAMPLES:
            raise PathConfigError("period", f"at most {MAX_SAMPLES} samples",
                                  message=f"{count + 1} samples of {period:g} s over "
                                          f"{sched.duration:.6g} s exceed the limit of "
                                          f"{MAX_SAMPLES} (a longer period, or a duration)")
        whole = count == max(int(math.ceil(sched.duration / period - 1e-9)), 1)
        t = np.arange(count + 1) * period
        s, sd, sdd, _ = sched.evaluate(t)
        if whole:
            s[-1], sd[-1], sdd[-1] = self.length, 0.0, 0.0
        sec = sched.section(t)
        if whole:
            sec[-1] = len(self._sections) - 1
        lo = np.array([a for a, _ in self._sections])[sec]
        hi = np.array([b for _, b in self._sections])[sec]
        pose, d1, d2 = self.geometry(s, lo, hi)
        velocity = d1 * sd[:, None]
        acceleration = d1 * sdd[:, None] + d2 * (sd**2)[:, None]
        ref = Reference(t=t, pose=pose, velocity=velocity, acceleration=acceleration, s=s,
                        s_dot=sd, s_ddot=sdd, period=period, path=self, law=law,
                        task=self.task)
        return ref if cut is None else ref[:cut + 1]

    # ------------------------------------------------------------------------ construction
    @classmethod
    def stadium(cls, half_length: float = 0.1, radius: float = 0.08, center=(0.0, 0.0),
                psi=0.0) -> Path:
        """The closed "stadium" path of docs/design.md, section 5, travelled counter-clockwise.

        Two straight sides of length ``2 half_length`` at ``y = c_y -+ radius`` joined by half
        circles of ``radius`` about ``c -+ [half_length, 0]``. It starts (and ends) in the middle of
        the bottom side, ``c + [0, -radius]``, heading in +x. Length ``4 h + 2 pi r``.
        Five segments: half of the bottom side, right half circle, top side, left half circle,
        other half of the bottom side.

        Parameters
        ----------
        half_length : float
            Half the length of each straight line, m.
        radius : float
            Radius of the half circles, m.
        center : (float, float)
            Centre of the stadium, m.
        psi : float
            Constant platform orientation, rad.

        Returns
        -------
        Path
        """
        h = sch.number(half_length, "half_length", positive=True, error=PathConfigError)
        r = sch.number(radius, "radius", positive=True, error=PathConfigError)
        cx, cy = sch.vector(center, "center", 2, error=PathConfigError)
        half = math.pi
        segments = [
            Line((cx, cy - r), (cx + h, cy - r)),
            Arc((cx + h, cy), r, -0.5 * half, half),
            Line((cx + h, cy + r), (cx - h, cy + r)),
            Arc((cx - h, cy), r, 0.5 * half, half),
            Line((cx - h, cy - r), (cx, cy - r)),
        ]
        return cls(segments, psi=psi)

    def to_dict(self) -> dict:
        """The scenario-file form of the ``[path]`` table.

        Returns
        -------
        dict
        """
        d: dict = {"segments": [seg.to_dict() for seg in self.segments]}
        if self.dim == 2:
            d["psi"] = self.orientation.to_dict()
        elif self.spatial is not None:
            d["orientation"] = self.spatial.to_dict()
        if self.stops:
            d["stops"] = list(self.stops)
        return d

    def __len__(self) -> int:
        return len(self.segments)

    def __repr__(self) -> str:
        law = f"psi={self.orientation!r}" if self.dim == 2 else f"orientation={self.spatial!r}"
        return (f"Path({len(self.segments)} segments, length={self.length:.6g} m, "
                f"stops={list(self.stops)}, {law})")


def default_reference(period: float = DEFAULT_PERIOD) -> Reference:
    """The default reference of docs/design.md, section 5.

    ``Path.stadium()`` (centred on the home pose, psi = 0) with ``trapezoidal(0.5 m/s, 5 m/s^2)``
    sampled every ``period`` (default 1 ms).

    Parameters
    ----------
    period : float
        Sampling period, s.

    Returns
    -------
    Reference
    """
    return Path.stadium().sample(trapezoidal(DEFAULT_V_MAX, DEFAULT_A_MAX), period)
