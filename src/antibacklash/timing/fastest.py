r"""The fastest backlash-free time law within the motor limits (docs/design.md, section 12).

:func:`fastest_law` is the time-optimal parameterisation of the path by reachability analysis
(TOPP-RA, Pham & Pham 2018; the ``toppra`` package): on a grid of path points the platform force
``b = a s'' + c2 s'^2 + c0`` (:mod:`.along`) must lie in the zonotope of the drive boxes,
``F b <= h`` (:mod:`.forces`), which is a linear constraint on ``(s'', s'^2)``:
``(F a) s'' + (F c2) s'^2 + (F c0 - h) <= 0``, given to toppra as a canonical linear constraint.
Each section between stops runs rest to rest. Every junction of segments inside a section is a
grid point with the rows of both sides (the curvature jumps there), so that between grid points
the law strays from the zonotope only by O(h^2) of the spacing h. The result is a
:class:`~antibacklash.trajectory.Tabulated` law of constant-acceleration phases between grid
points, usable wherever a law is.

A time-optimal law is bang-bang: ``s''`` jumps between its limits, and the torques with it.
:func:`fastest_smooth_law` is the fastest jerk-limited law of the ``smooth`` type that is
feasible, found by bisection of its time scale with :func:`~.check.check_law`.
"""

from __future__ import annotations

import time

import numpy as np

from ..allocation import DriveBounds
from ..errors import ArgumentError, InfeasibleAllocationError
from ..trajectory import Smooth, Tabulated, smooth
from .along import path_dynamics
from .forces import drive_boxes, zonotope

#: Grid points of the whole path when none are given.
DEFAULT_GRID = 1000


def _toppra_constraint(a, b, c):
    """A toppra canonical linear constraint ``a u + b x + c <= 0`` at the grid points, in the
    interpolation scheme (also enforced at the end of each grid interval under that interval's
    constant ``s''``, so that the law between grid points stays close to feasible)."""
    from toppra.constraint import DiscretizationType, LinearConstraint
    from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

    class ZonotopeConstraint(LinearConstraint):
        def __init__(self):
            super().__init__()
            self.discretization_type = DiscretizationType.Interpolation
            self.identical = True  # F = I, g = 0 at every grid point: a u + b x + c <= 0

        def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
            m = a.shape[1]
            return canlinear_colloc_to_interpolate(a, b, c, np.eye(m), np.zeros(m), None, None,
                                                   gridpoints, identical=True)

    return ZonotopeConstraint()


def _toppra_path(s0: float, s1: float):
    from toppra.interpolator import AbstractGeometricPath

    class Interval(AbstractGeometricPath):
        """The path as toppra sees it: only its interval (the constraint carries the rest)."""

        def __call__(self, path_positions, order=0):  # pragma: no cover - not called
            raise NotImplementedError

        @property
        def dof(self):
            return 3

        @property
        def path_interval(self):
            return np.array([s0, s1])

    return Interval()


def _section_law(robot, path, s0, s1, lo_seg, hi_seg, lo, hi, points, v_max, timings):
    import toppra

    t0 = time.perf_counter()
    grid, joints, before = _section_grid(path, s0, s1, lo_seg, hi_seg, max(points, 3))
    dyn = path_dynamics(robot, path, grid, np.full(grid.size, lo_seg), np.full(grid.size, hi_seg))
    # at a junction of segments the curvature (and an orientation rate) jumps: the point takes
    # the rows of both sides, the end of the interval before it and the start of the one after
    left = (path_dynamics(robot, path, grid[joints], np.full(joints.size, lo_seg), before)
            if joints.size else None)
    side = {int(k): i for i, k in enumerate(joints)}
    facets = [zonotope(dyn.B[k], lo, hi) for k in range(grid.size)]
    rows = max(F.shape[0] * (2 if k in side else 1) for k, (F, _) in enumerate(facets))
    a = np.zeros((grid.size, rows))
    b = np.zeros((grid.size, rows))
    c = np.zeros((grid.size, rows))
    for k, (F, h) in enumerate(facets):
        m = F.shape[0]
        a[k, :m], b[k, :m], c[k, :m] = F @ dyn.a[k], F @ dyn.c2[k], F @ dyn.c0[k] - h
        if k in side and left is not None:
            i = side[k]
            a[k, m:2 * m] = F @ left.a[i]
            b[k, m:2 * m] = F @ left.c2[i]
            c[k, m:2 * m] = F @ left.c0[i] - h
    constraints = [_toppra_constraint(a, b, c)]
    if v_max is not None:  # a path-speed cap: s'^2 <= v_max^2 at every grid point
        constraints.append(_speed_cap(grid.size, v_max))
    timings["constraints"] += time.perf_counter() - t0
    t0 = time.perf_counter()
    algo = toppra.algorithm.TOPPRA(constraints, _toppra_path(s0, s1), gridpoints=grid,
                                   solver_wrapper="seidel")
    out = algo.compute_parameterization(0.0, 0.0)
    timings["toppra"] += time.perf_counter() - t0
    sd = out[1] if out is not None else None
    if sd is None or not np.all(np.isfinite(sd)):
        k = _first_infeasible(dyn, facets)
        where = "" if k is None else (f": at s = {grid[k]:.4g} m (pose {np.round(dyn.pose[k], 4)})"
                                      " not even the static force fits the drive boxes")
        raise InfeasibleAllocationError(f"fastest_law: no backlash-free motion along the path "
                                        f"within the limits{where}")
    sd = np.sqrt(np.maximum(np.asarray(sd, dtype=float) ** 2, 0.0))
    ds = np.diff(grid)
    v = sd[:-1] + sd[1:]
    durations = np.where(v > 0, 2.0 * ds / np.where(v > 0, v, 1.0), 0.0)
    accelerations = np.where(ds > 0, (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds), 0.0)
    return durations, accelerations, s1 - s0


def _section_grid(path, s0, s1, lo_seg, hi_seg, points):
    """The grid of a section: ``points`` evenly spaced from ``s0`` to ``s1`` (m), the point
    nearest to each junction of segments inside the section moved onto it (a point inserted
    where two junctions share a nearest point). Returns the grid, the indices of its junction
    points and the segment before each."""
    grid = np.linspace(s0, s1, points)
    inner = [(float(path.boundaries[j]), j - 1) for j in range(lo_seg + 1, hi_seg + 1)]
    taken = set()
    extra = []
    for s, _ in inner:
        k = int(np.argmin(np.abs(grid - s)))
        if 0 < k < points - 1 and k not in taken:
            grid[k] = s
            taken.add(k)
        else:
            extra.append(s)
    if extra:
        grid = np.union1d(grid, extra)
    at = {s: seg for s, seg in inner}
    joints = np.array([k for k, s in enumerate(grid) if float(s) in at], dtype=int)
    before = np.array([at[float(grid[k])] for k in joints], dtype=int)
    return grid, joints, before


def _speed_cap(points: int, v_max: float):
    a = np.zeros((points, 1))
    b = np.ones((points, 1))
    c = np.full((points, 1), -v_max**2)
    return _toppra_constraint(a, b, c)


def _first_infeasible(dyn, facets):
    """The first grid point where even the static force ``c0`` leaves its zonotope."""
    for k, (F, h) in enumerate(facets):
        if np.any(F @ dyn.c0[k] > h + 1e-9):
            return k
    return None


def fastest_law(path, robot, rl, lb=None, ub=None, *, v_max: float | None = None, reserve: float = 0.0,
                grid: int | None = None, timings: dict | None = None) -> Tabulated:
    """The time-optimal backlash-free law along ``path`` within the torque limits.

    Parameters
    ----------
    path : antibacklash.trajectory.Path
    robot : Robot
        Any n-RRR robot.
    rl : (n,) array or DriveBounds
        Sign requirement ``rl_i = s_i r_i`` (N m); zeros: the limits alone. Or the drive
        bounds (then without ``lb``, ``ub``).
    lb, ub : float or (n,)
        Finite torque limits (N m).
    v_max : float, optional
        A cap on the path speed (m/s).
    reserve : float
        Fraction of every drive box kept free for feedback (``drive_boxes``).
    grid : int, optional
        Grid points of the whole path (default :data:`DEFAULT_GRID`), shared by the sections in
        proportion to their lengths; the point nearest to each junction of segments moves onto
        it.
    timings : dict, optional
        Receives the seconds spent building the constraints and in toppra.

    Raises
    ------
    InfeasibleAllocationError
        When no motion is feasible (even at rest, a point of the path needs forces outside the
        drive boxes); the message names the first such point.

    Returns
    -------
    Tabulated
        The time-optimal law.
    """
    lo, hi = drive_boxes(DriveBounds.of(rl, lb, ub, robot.n), reserve=reserve)
    if v_max is not None and not v_max > 0:
        raise ArgumentError(f"v_max: expected a speed > 0 m/s, got {v_max!r}")
    points = DEFAULT_GRID if grid is None else int(grid)
    if points < 10:
        raise ArgumentError(f"grid: expected at least 10 points, got {grid!r}")
    spent = {"constraints": 0.0, "toppra": 0.0}
    sections = []
    for s0, s1, lo_seg, hi_seg in path.sections:
        share = max(int(round(points * (s1 - s0) / path.length)), 10)
        sections.append(_section_law(robot, path, s0, s1, lo_seg, hi_seg, lo, hi, share, v_max,
                                     spent))
    if timings is not None:
        timings.update(spent)
    return Tabulated(sections)


def fastest_smooth_law(path, robot, rl, lb=None, ub=None, base: Smooth | None = None, *,
                       reserve: float = 0.0, period: float = 1e-3) -> Smooth:
    """The fastest jerk-limited law of the ``smooth`` type within the limits: ``base`` (default
    ``smooth(0.5, 5, 250)``) time-scaled by the largest feasible factor ``k``, i.e. limits
    ``(k v, k^2 a, k^3 j)`` (the S-curve's phases scale with ``1/k``).

    Parameters
    ----------
    path : Path
    robot : Robot
    rl : array_like or DriveBounds
        N m; or the drive bounds (then without ``lb``, ``ub``).
    lb, ub : float or array_like
        Torque limits, N m.
    base : Smooth, optional
        The law to scale.
    reserve : float
    period : float
        Sampling period of the check, s.

    Returns
    -------
    Smooth
    """
    from .check import check_law

    base = smooth(0.5, 5.0, 250.0) if base is None else base
    bounds = DriveBounds.of(rl, lb, ub, robot.n)
    k = check_law(path, base, robot, bounds, period=period, reserve=reserve).max_scale
    if k <= 0.0:
        raise InfeasibleAllocationError("fastest_smooth_law: no backlash-free motion within the "
                                        "limits, even at rest")
    return base.scaled(k)


__all__ = ["DEFAULT_GRID", "fastest_law", "fastest_smooth_law"]
