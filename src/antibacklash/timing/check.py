r"""Is a time law feasible backlash-free within the motor limits, and how much faster could it
run? (docs/design.md, section 12).

At every sample the platform force ``b = y_d'' + f`` must lie in the zonotope of the drive boxes
(:func:`~.forces.zonotope`). Its facets ``F_j b <= h_j`` do not turn when every box shrinks (or
grows) by the same torque ``t`` at both ends: ``h_j(t) = h_j - t sum_k |F_j B_k|``. So

.. math:: t^* = \min_j \frac{h_j - F_j b}{\sum_k |F_j B_k|}

is the exact uniform torque margin (N m) of the best distribution: ``t* >= 0`` feasible with
every drive ``t*`` inside its box, ``-t*`` the torque every box would need to grow by. A law run
``k`` times faster (``s_k(t) = s(k t)``) needs ``b = k^2 (y_s s'' + (y_ss + f_2) s'^2) + f_0`` at
the same path points: ``max_scale`` is the largest ``k`` with ``t* >= 0`` everywhere (bisection).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..allocation import DriveBounds, distribute
from ..errors import ArgumentError
from .along import path_dynamics
from .forces import drive_boxes, zonotope

#: Feasibility tolerance of the uniform margin, N m (rounding of the zonotope facets).
SLACK_TOL = 1e-9


@dataclass(frozen=True)
class LawCheck:
    """The verdict of :func:`check_law` (times in s, torques in N m, drives from 1)."""

    feasible: bool
    duration: float
    min_slack_nm: float
    max_scale: float
    first_infeasible_time: float | None
    drive: int | None
    missing_nm: float | None
    peak_torque_nm: list[float]
    #: With ``planned``: the smallest uniform margin of the samples against the boxes the law was
    #: planned in (shrunk by that reserve), N m; a planner's grid holds it >= 0 at its points, so
    #: a negative value is how far the law leaves its boxes between them.
    planned_slack_nm: float | None = None

    def to_dict(self) -> dict:
        """Plain values (for plan.json).

        Returns
        -------
        dict
        """
        return asdict(self)


class _Along:
    """The zonotopes of the drive boxes along sampled path points, for the margin at a scale."""

    def __init__(self, robot, path, s, sd, sdd, lo, hi, sections=None):
        self.dyn = path_dynamics(robot, path, s, *(sections or (None, None)))
        self.sd, self.sdd = np.asarray(sd, float), np.asarray(sdd, float)
        self.facets = []
        for k in range(len(s)):
            F, h = zonotope(self.dyn.B[k], lo, hi)
            self.facets.append((F, h, np.abs(F @ self.dyn.B[k]).sum(axis=1)))

    def forces(self, scale: float = 1.0) -> np.ndarray:
        d = self.dyn
        return scale**2 * (d.a * self.sdd[:, None] + d.c2 * (self.sd**2)[:, None]) + d.c0

    def slack(self, scale: float = 1.0) -> np.ndarray:
        b = self.forces(scale)
        return np.array([float(np.min((h - F @ b[k]) / w))
                         for k, (F, h, w) in enumerate(self.facets)])

    def slack_within(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """The margin at scale 1 against other boxes ``[lo, hi]`` of the same drives, each of
        positive width where the checked one has: the facet normals of ``B [lo, hi]`` are
        those of the checked boxes (a facet is spanned by columns of ``B``, whatever their
        widths), only the offsets ``h = F B (lo + hi) / 2 + |F B| (hi - lo) / 2`` change."""
        b = self.forces(1.0)
        centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
        out = np.empty(len(self.facets))
        for k, (F, _, w) in enumerate(self.facets):
            FB = F @ self.dyn.B[k]
            h = FB @ centre + np.abs(FB) @ half
            out[k] = float(np.min((h - F @ b[k]) / w))
        return out


def check_law(path, law, robot, rl, lb=None, ub=None, period: float = 1e-3, *,
              reserve: float = 0.0, scale_max: float = 100.0,
              planned: float | None = None) -> LawCheck:
    """Check a time law along a path against the sign requirement and the torque limits.

    Parameters
    ----------
    path : antibacklash.trajectory.Path
    law : antibacklash.trajectory.TimeLaw
    robot : Robot
    rl : (n,) array or DriveBounds
        Sign requirement ``rl_i = s_i r_i`` (N m); or the drive bounds (then without ``lb``,
        ``ub``: ``check_law(path, law, robot, bounds, period=...)``).
    lb, ub : float or (n,)
        Finite torque limits (N m).
    period : float
        Sampling period (s).
    reserve : float
        Fraction of every drive box kept free for feedback (``drive_boxes``).
    scale_max : float
        Largest speed-up looked at by the bisection.
    planned : float, optional
        The reserve the law was planned with (a fraction of every box, as ``reserve``): also
        the margin of the samples against those shrunk boxes (``planned_slack_nm``). A law
        planned on a grid (:func:`~.fastest.fastest_law`) holds them at its grid points only;
        between them the margin may dip by an amount that shrinks with the grid spacing
        (docs/design.md, section 12).

    Returns
    -------
    LawCheck
        ``feasible``; ``min_slack_nm`` (the smallest uniform margin along the path, negative
        where infeasible); ``max_scale``; at the first infeasible sample its time, the drive that
        misses its box most in the ``"optimal"`` distribution and by how much; the peak ``|u|``
        per drive of that distribution along the law; with ``planned``, ``planned_slack_nm``.
    """
    lo, hi = drive_boxes(DriveBounds.of(rl, lb, ub, robot.n), reserve=reserve)
    within = DriveBounds(None, lo, hi)  # the (shrunk) boxes as limits
    ref = path.sample(law, period)
    along = _Along(robot, path, ref.s, ref.s_dot, ref.s_ddot, lo, hi)
    slack = along.slack(1.0)
    feasible = bool(np.all(slack >= -SLACK_TOL))
    b = along.forces(1.0)
    peak = np.zeros(robot.n)
    first = drive = missing = None
    for k in range(len(ref.t)):
        alloc = distribute(along.dyn.B[k], b[k], method="optimal", bounds=within)
        peak = np.maximum(peak, np.abs(alloc.u))
        if first is None and slack[k] < -SLACK_TOL:
            over = np.maximum(lo - alloc.u, alloc.u - hi)
            first, drive, missing = float(ref.t[k]), int(np.argmax(over)) + 1, float(over.max())
    margin = None
    if planned is not None:
        inner = drive_boxes(DriveBounds.of(rl, lb, ub, robot.n), reserve=planned)
        margin = float(along.slack_within(*inner).min())
    return LawCheck(feasible=feasible, duration=float(ref.t[-1]),
                    min_slack_nm=float(slack.min()),
                    max_scale=_max_scale(along, scale_max), first_infeasible_time=first,
                    drive=drive, missing_nm=missing, peak_torque_nm=[float(v) for v in peak],
                    planned_slack_nm=margin)


def _max_scale(along: _Along, scale_max: float, iterations: int = 50) -> float:
    """The largest time scale k with a non-negative margin everywhere (0 if even a law run
    infinitely slowly is infeasible: the static forces alone leave the zonotope)."""
    def ok(k):
        return bool(np.all(along.slack(k) >= -SLACK_TOL))
    if not ok(1e-9):
        return 0.0
    lo, hi = 1e-9, 1.0
    while ok(hi):
        lo, hi = hi, 2.0 * hi
        if hi > scale_max:
            return scale_max
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        if hi - lo < 1e-6 * hi:
            break
    return lo


def max_speed(path, robot, rl, lb=None, ub=None, s=None, *, reserve: float = 0.0) -> np.ndarray:
    """The maximum velocity curve: at each path length ``s`` (m) the largest path speed ``s'``
    (m/s) with which some ``s''`` keeps the platform force in the zonotope of the drive boxes
    (a two-variable linear program per point, HiGHS); 0 where not even rest is feasible.

    Parameters
    ----------
    path : Path
    robot : Robot
    rl : array_like or DriveBounds
        N m; or the drive bounds (then without ``lb``, ``ub``, and ``s=`` by keyword).
    lb, ub : float or array_like
        Torque limits, N m.
    s : array_like
        Path lengths, m (required).
    reserve : float
        Fraction of every drive box kept free.

    Returns
    -------
    numpy.ndarray
        s'_max at each ``s``, m/s.
    """
    from scipy.optimize import linprog

    if s is None:
        raise ArgumentError("s: expected the path lengths (m) to evaluate the curve at")
    lo, hi = drive_boxes(DriveBounds.of(rl, lb, ub, robot.n), reserve=reserve)
    dyn = path_dynamics(robot, path, s)
    out = np.zeros(len(dyn.s))
    for k in range(len(dyn.s)):
        F, h = zonotope(dyn.B[k], lo, hi)
        A = np.column_stack((F @ dyn.a[k], F @ dyn.c2[k]))      # [s'', s'^2]
        res = linprog([0.0, -1.0], A_ub=A, b_ub=h - F @ dyn.c0[k],
                      bounds=[(None, None), (0.0, 1e6)], method="highs")
        out[k] = float(np.sqrt(max(res.x[1], 0.0))) if res.status == 0 else 0.0
    return out
