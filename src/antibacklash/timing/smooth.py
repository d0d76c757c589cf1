r"""The smooth time-optimal backlash-free law: the fastest parameterisation of a path that keeps
the sign requirement and the torque limits with bounds on the rate of every drive torque, on
the rate at which a drive unloads toward its sign bound, and on the path jerk (docs/design.md,
section 12).

Convex time-optimal path following in ``b = s'^2`` (Verscheure, Demeulenaere, Swevers,
De Schutter and Diehl, IEEE TAC 54(10), 2009) on a grid ``s_0 < ... < s_N`` of each section
between stops, rest to rest, with every junction of segments (a jump of the curvature) on the
grid. Variables: ``b_k = s'^2`` at the grid points, the mean path acceleration ``a_k`` of
interval ``k`` (``b_{k+1} - b_k = 2 a_k ds_k``), and torque vectors ``u_r`` at rows ``r``.

* **a continuous acceleration**: ``s''`` is piecewise linear in ``s`` with knots at the grid
  points, ``p_k = (a_{k-1} + a_k) / 2`` (``a_{-1} = a_N = 0``), and at the interval midpoints,
  ``m_k = 2 a_k - (p_k + p_{k+1}) / 2`` (so that its mean over the interval is ``a_k`` and ``b``
  at the grid points is exact; ``b`` at the midpoint ``b_k + ds_k (p_k + m_k) / 2``);
* **signs and limits**: at every row (at rest before the motion, at every knot, twice at a
  junction, one row per side, and at rest after it) ``B u_r = y_s s'' + (y_ss + f_2) s'^2 + f_0``
  (:mod:`.along`) with ``lo <= u_r <= hi``, the drive boxes shrunk by the reserve;
* **torque rate**: ``|u_{r+1,i} - u_{r,i}| <= R_i tau_r``, ``tau_r`` the time between the rows:
  half an interval, ``dt_k / 2`` with ``dt_k = 2 ds_k / (sqrt b_k + sqrt b_{k+1})``, between
  knots; one control period across a junction and from or to rest (the torque steps there
  within a period);
* **unloading**: ``s_i (u_{r+1,i} - u_{r,i}) >= -rho_i tau_r`` for the drives with a sign
  requirement (``s_i`` its sign): how fast a drive may move toward its bound
  (:mod:`.engagement`);
* **path jerk**: ``|s''_{r+1} - s''_r| <= J tau_r``;
* **objective**: the motion time ``sum_k 2 ds_k / (c_k + c_{k+1})`` with ``c_k <= sqrt b_k``
  (a second-order cone program).

Without the rate, unloading and jerk rows the problem is convex. With them it is not:
``dt_k(b)`` is convex in ``b``, so ``|x| <= R dt_k(b)`` bounds ``|x|`` by a convex function (a
reverse-convex constraint). Sequential convex programming (Debrouwere, Van Loock, Pipeleers,
Dinh, Diehl, De Schutter and Swevers, Mechatronics 23, 2013; the convex-concave procedure)
replaces ``dt_k(b)`` by its tangent at the previous iterate ``b^j``, an under-estimator of a
convex function: every subproblem's solution satisfies the true bounds, and ``b^j`` is
feasible for the next subproblem, so the motion time never grows from one iterate to the next.
The first iterate is the law without those rows, its ``b`` scaled by :data:`START_SCALE` (by a
quarter of that, then a slow constant speed, should its subproblem fail); the
iteration stops when the time falls by less than ``tol`` (relative); the first iterate is not
a law (it ignores the rate rows): the law is the first subproblem's solution or a later, faster
one. Each subproblem is the same cvxpy problem with new parameter values (one canonicalisation,
solved by Clarabel), in torques scaled to their boxes, ``u = (hi + lo) / 2 + (hi - lo) / 2 v``
with ``|v| <= 1``, and every dynamics row divided by the sum of its scaled coefficients: the
solver sees numbers of order one whatever the units (Clarabel stalled, "insufficient
progress", on the forces of hundreds of newtons of a Stewart platform).

The result is a :class:`~antibacklash.trajectory.Tabulated` law: per grid interval an even
number of constant-acceleration phases of at most half a control period, at the piecewise
linear ``s''``, so that a sampled controller sees a continuous acceleration.
:class:`SmoothReport` holds the iterations, the motion time after each (s) and the seconds
spent building the problem and in the solver.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..allocation import DriveBounds
from ..errors import ArgumentError, InfeasibleAllocationError
from ..trajectory import Tabulated
from .along import path_dynamics
from .forces import drive_boxes

__all__ = ["DEFAULT_SMOOTH_GRID", "SmoothReport", "smooth_optimal_law", "torque_rates"]

#: Grid points of the whole path for the smooth time-optimal law when none are given.
DEFAULT_SMOOTH_GRID = 300
#: Path speed of the first iterate, m/s (a slow constant-speed law).
START_SPEED = 0.02
#: Most constant-acceleration phases per grid interval of the tabulated law.
MAX_PHASES = 400
#: The first iterate: the law without rate and jerk bounds with ``b`` scaled by this factor.
START_SCALE = 0.6
#: Floor of ``b`` (m^2/s^2) where the tangent of ``dt(b)`` is taken.
B_FLOOR = 1e-8


@dataclass
class SmoothReport:
    """How :func:`smooth_optimal_law` got its law: the SCP iterations, the motion time after each
    (s), and the seconds spent building the problem, in the solver (Clarabel) and in total."""

    iterations: int = 0
    durations: list[float] = field(default_factory=list)
    build_s: float = 0.0
    solver_s: float = 0.0
    total_s: float = 0.0
    converged: bool = False

    @property
    def solver_share(self) -> float:
        """Fraction of the planning time spent in the solver."""
        return self.solver_s / self.total_s if self.total_s > 0 else 0.0

    def to_dict(self) -> dict:
        """Plain values (for plan.json).

        Returns
        -------
        dict
        """
        return {"iterations": self.iterations, "durations_s": list(self.durations),
                "build_s": self.build_s, "solver_s": self.solver_s, "total_s": self.total_s,
                "solver_share": self.solver_share, "converged": self.converged}


def _dt(b, ds):
    """Interval times ``2 ds / (sqrt b_k + sqrt b_{k+1})`` and their partial derivatives."""
    r = np.sqrt(np.maximum(b, 0.0))
    rf = np.sqrt(np.maximum(b, B_FLOOR))
    sum_ = r[:-1] + r[1:]
    sum_f = rf[:-1] + rf[1:]
    dt = 2.0 * ds / np.maximum(sum_, 1e-300)
    # d dt / d b_k = -ds / ((sqrt b_k + sqrt b_{k+1})^2 sqrt b_k), at b floored
    g_left = -ds / (sum_f**2 * rf[:-1])
    g_right = -ds / (sum_f**2 * rf[1:])
    g_left[0] = g_right[-1] = 0.0  # b = 0 at the rest ends is fixed
    return dt, g_left, g_right


def _grid(path, s0, s1, lo_seg, hi_seg, points):
    """Grid points of a section with every junction of segments on the grid, spread over the
    segments in proportion to their lengths; and the segment of every interval."""
    edges = [s0] + [float(path.boundaries[k]) for k in range(lo_seg + 1, hi_seg + 1)] + [s1]
    grid, seg_of = [np.array([s0])], []
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        m = max(int(round((points - 1) * (b - a) / (s1 - s0))), 2)
        grid.append(np.linspace(a, b, m + 1)[1:])
        seg_of += [lo_seg + k] * m
    return np.concatenate(grid), np.array(seg_of)


class _Section:
    """The cvxpy problem of one section; its tangent parameters change per iteration.

    The law's acceleration is continuous and piecewise linear in ``s`` with knots at the grid
    points (``p_k = (a_{k-1} + a_k) / 2``, ``a_{-1} = a_N = 0``) and the interval midpoints
    (``m_k = 2 a_k - (p_k + p_{k+1}) / 2``, so that the mean over the interval is ``a_k`` and
    ``b`` at the grid points is exact); the torques are rows at rest before the motion, at every
    knot (twice at a junction of segments, one row per side) and at rest after it.
    """

    def __init__(self, robot, path, s0, s1, lo_seg, hi_seg, lo, hi, points, rate, jerk,
                 period, unload=None, signs=None):
        import cvxpy as cp
        import scipy.sparse as sp

        self.grid, seg_of = _grid(path, s0, s1, lo_seg, hi_seg, max(points, 3))
        N = self.grid.size - 1
        n = robot.n
        self.ds = np.diff(self.grid)
        self.period = float(period)
        Mp = sp.diags([np.full(N, 0.5), np.full(N, 0.5)], [0, -1], shape=(N + 1, N)).tocsr()
        Mm = (2.0 * sp.identity(N) - 0.5 * (Mp[:-1] + Mp[1:])).tocsr()
        Mbm = sp.diags(self.ds / 2.0) @ (Mp[:-1] + Mm)                   # b_mid - b_k, over a
        # the rows: (s, segment, kind, k); kinds 0 rest, 1 grid point, 2 midpoint
        rows, gaps = [(s0, seg_of[0], 0, 0)], []          # gaps: (interval or -1 for a period)
        for k in range(N + 1):
            left, right = seg_of[max(k - 1, 0)], seg_of[min(k, N - 1)]
            gaps.append(-1 if k == 0 else k - 1)
            rows.append((self.grid[k], left, 1, k))
            if left != right:                              # a junction: the other side too
                gaps.append(-1)
                rows.append((self.grid[k], right, 1, k))
            if k < N:
                gaps.append(k)
                rows.append((0.5 * (self.grid[k] + self.grid[k + 1]), right, 2, k))
        gaps.append(-1)
        rows.append((s1, seg_of[-1], 0, N))
        R = len(rows)
        kind = np.array([r[2] for r in rows])
        idx = np.array([r[3] for r in rows])
        seg = np.array([r[1] for r in rows])
        dyn = path_dynamics(robot, path, np.array([r[0] for r in rows]), seg, seg)
        self.dyn = dyn
        Ra = sp.lil_matrix((R, N))
        Rb = sp.lil_matrix((R, N + 1))
        Rab = sp.lil_matrix((R, N))
        for r in range(R):
            if kind[r] == 1:
                Ra[r] = Mp[idx[r]]
                Rb[r, idx[r]] = 1.0
            elif kind[r] == 2:
                Ra[r] = Mm[idx[r]]
                Rb[r, idx[r]] = 1.0
                Rab[r] = Mbm[idx[r]]
        Ra, Rb, Rab = Ra.tocsr(), Rb.tocsr(), Rab.tocsr()
        self.b = cp.Variable(N + 1)
        self.a = cp.Variable(N)
        # the torques scaled to their boxes, u = mid + half v with |v| <= 1: every variable
        # and row of order one whatever the units (600 N forces of a Stewart platform, 40 N m
        # of a planar robot), so that the interior point solver does not stall
        lo_, hi_ = np.asarray(lo, float), np.asarray(hi, float)
        mid, half = 0.5 * (hi_ + lo_), np.maximum(0.5 * (hi_ - lo_), 1e-12)
        self.mid, self.half = mid, half
        self.v = cp.Variable((R, n))
        self.c = cp.Variable(N + 1)
        b, a, v, c = self.b, self.a, self.v, self.c
        cons = [b[0] == 0, b[N] == 0, b >= 0, c >= 0, c <= cp.sqrt(b),
                b[1:] - b[:-1] == 2.0 * cp.multiply(self.ds, a)]
        for j in range(dyn.a.shape[1]):  # every task coordinate, each row scaled to order one
            Bh = dyn.B[:, j, :] * half
            w = 1.0 / np.maximum(np.abs(Bh).sum(axis=1), 1e-12)
            Ka = (sp.diags(w * dyn.a[:, j]) @ Ra + sp.diags(w * dyn.c2[:, j]) @ Rab).tocsr()
            Kb = (sp.diags(w * dyn.c2[:, j]) @ Rb).tocsr()
            cons.append(cp.sum(cp.multiply(Bh * w[:, None], v), axis=1)
                        == Ka @ a + Kb @ b + w * (dyn.c0[:, j] - dyn.B[:, j, :] @ mid))
        cons += [v >= -1.0, v <= 1.0]
        # tangents of dt(b) at the previous iterate: dt_lin = t0 + gl b_k + gr b_{k+1}; the time
        # between consecutive rows: half an interval between knots, one period across a
        # junction (the torque steps within a control period) and from or to rest
        self.t0 = cp.Parameter(N)
        self.gl = cp.Parameter(N, nonpos=True)
        self.gr = cp.Parameter(N, nonpos=True)
        dt_lin = self.t0 + cp.multiply(self.gl, b[:-1]) + cp.multiply(self.gr, b[1:])
        gaps_ = np.array(gaps)
        inside = np.flatnonzero(gaps_ >= 0)
        G = sp.csr_matrix((np.full(inside.size, 0.5), (inside, gaps_[inside])),
                          shape=(R - 1, N))
        tau = G @ dt_lin + np.where(gaps_ < 0, self.period, 0.0)
        if rate is not None:  # in the scaled torques: |v_{r+1} - v_r| <= (R_i / half_i) tau
            dv = v[1:] - v[:-1]
            lim = cp.reshape(tau, (R - 1, 1), order="F") @ np.reshape(rate / half, (1, n))
            cons += [dv <= lim, -dv <= lim]
        if unload is not None:  # toward the bound: s_i (u_{r+1} - u_r) >= -rho_i tau
            held = np.flatnonzero(signs != 0)
            if held.size:
                du = v[1:, held] - v[:-1, held]
                lim = (cp.reshape(tau, (R - 1, 1), order="F")
                       @ np.reshape(unload[held] / half[held], (1, held.size)))
                cons.append(cp.multiply(du, np.broadcast_to(signs[held], (R - 1, held.size)))
                            >= -lim)
        if jerk is not None:
            D = (Ra[1:] - Ra[:-1]).tocsr()
            cons += [D @ a <= jerk * tau, -(D @ a) <= jerk * tau]
        self.smooth = rate is not None or jerk is not None or unload is not None
        objective = cp.Minimize(cp.sum(2.0 * cp.multiply(self.ds, cp.inv_pos(c[:-1] + c[1:]))))
        self.problem = cp.Problem(objective, cons)

    def start(self) -> np.ndarray:
        """A slow first iterate: constant speed :data:`START_SPEED` between rest ends."""
        b0 = np.full(self.grid.size, START_SPEED**2)
        b0[0] = b0[-1] = 0.0
        return b0

    def solve(self, b_prev, timings) -> np.ndarray | None:
        """The subproblem with the tangents at ``b_prev`` (None: without rate and jerk bounds,
        every interval given 1 s, far beyond the motion's intervals)."""
        if b_prev is None:
            self.t0.value = np.full(self.ds.size, 1.0)
            self.gl.value = self.gr.value = np.zeros(self.ds.size)
        else:
            dt, gl, gr = _dt(b_prev, self.ds)
            self.t0.value = dt - gl * b_prev[:-1] - gr * b_prev[1:]
            self.gl.value = gl
            self.gr.value = gr
        t0 = time.perf_counter()
        try:
            with warnings.catch_warnings():  # "inaccurate": the law is checked afterwards
                warnings.simplefilter("ignore", UserWarning)
                self.problem.solve(solver="CLARABEL")
        except Exception:  # noqa: BLE001 - a failed subproblem is reported as infeasible
            return None
        finally:
            spent = time.perf_counter() - t0
            stats = self.problem.solver_stats
            solve = getattr(stats, "solve_time", None) if stats is not None else None
            timings["solver"] += float(solve) if solve else spent
            timings["build"] += spent - (float(solve) if solve else spent)
        if self.problem.status not in ("optimal", "optimal_inaccurate") or self.b.value is None:
            return None
        b = np.maximum(np.asarray(self.b.value, float), 0.0)
        b[0] = b[-1] = 0.0
        return b

    def law(self, b) -> tuple[np.ndarray, np.ndarray, float]:
        """The section as constant-acceleration phases (durations, accelerations, length): per
        grid interval an even number of phases, each at most half a control period long (at
        the first iterate's speed of the interval), at the piecewise-linear acceleration at its
        midpoint (the midpoint rule is exact on each linear piece: ``b`` at the grid points is
        the solution's)."""
        a = (b[1:] - b[:-1]) / (2.0 * self.ds)
        p = 0.5 * (np.concatenate(([0.0], a)) + np.concatenate((a, [0.0])))
        m = 2.0 * a - 0.5 * (p[:-1] + p[1:])
        sd = np.sqrt(np.maximum(b, 0.0))
        v = sd[:-1] + sd[1:]
        dt = np.where(v > 0, 2.0 * self.ds / np.where(v > 0, v, 1.0), 0.0)
        subs = 2 * np.clip(np.ceil(dt / self.period), 1, MAX_PHASES // 2).astype(int)
        fine_a, fine_ds, marks = [], [], [0]
        for k, sub in enumerate(subs):
            x = (np.arange(sub) + 0.5) / sub
            w = np.where(x < 0.5, 2.0 * x, 2.0 * (1.0 - x))        # weight of m_k (a hat)
            edge = np.where(x < 0.5, p[k], p[k + 1])
            fine_a.append(edge * (1.0 - w) + m[k] * w)
            fine_ds.append(np.full(sub, self.ds[k] / sub))
            marks.append(marks[-1] + sub)
        fa, fds = np.concatenate(fine_a), np.concatenate(fine_ds)
        fb = np.concatenate(([0.0], np.cumsum(2.0 * fa * fds)))
        fb[marks] = b                                              # exact at the grid points
        fb = np.maximum(fb, 0.0)
        fb[0] = fb[-1] = 0.0
        fsd = np.sqrt(fb)
        fv = fsd[:-1] + fsd[1:]
        durations = np.where(fv > 0, 2.0 * fds / np.where(fv > 0, fv, 1.0), 0.0)
        accelerations = (fb[1:] - fb[:-1]) / (2.0 * fds)
        return durations, accelerations, float(self.grid[-1] - self.grid[0])

    def duration(self, b) -> float:
        sd = np.sqrt(np.maximum(b, 0.0))
        v = sd[:-1] + sd[1:]
        return float(np.sum(np.where(v > 0, 2.0 * self.ds / np.where(v > 0, v, 1.0), 0.0)))


def smooth_optimal_law(path, robot, rl, lb=None, ub=None, *, rate_max=None,
                       unload_rate=None, jerk_max: float | None = None, reserve: float = 0.0,
                       grid: int | None = None, period: float = 1e-3, iterations: int = 30,
                       tol: float = 1e-3, report: SmoothReport | None = None) -> Tabulated:
    r"""The fastest backlash-free law along ``path`` within the torque limits with every drive
    torque's rate bounded by ``rate_max`` and the path jerk by ``jerk_max`` (module text: the
    convex problem in ``b = s'^2`` of Verscheure et al. 2009, the rate and jerk bounds by
    sequential convex programming).

    Parameters
    ----------
    path : antibacklash.trajectory.Path
    robot : Robot
    rl : (n,) array or DriveBounds
        Sign requirement ``rl_i = s_i r_i`` (N m); or the drive bounds (then without ``lb``,
        ``ub``).
    lb, ub : float or (n,)
        Finite torque limits, N m.
    rate_max : float or (n,), optional
        Bound on ``|du_i/dt|`` of the distribution, N m/s (N/s for a prismatic drive); none
        when not given.
    unload_rate : float or (n,), optional
        Bound on the rate at which a drive with a sign requirement moves toward its bound
        (toward zero torque), N m/s: ``s_i du_i/dt >= -rho_i`` (the unload rule of
        ``DriveBounds.unloaded``; :func:`~.engagement.engaged_unload_rate` gives the rate
        that keeps a compliant gear engaged). None: no such bound.
    jerk_max : float, optional
        Bound on the path jerk ``|s'''|``, m/s^3; none when not given.
    reserve : float
        Fraction of every drive box kept free for feedback (``drive_boxes``).
    grid : int, optional
        Grid points of the whole path (default :data:`DEFAULT_SMOOTH_GRID`), shared by the
        sections in proportion to their lengths.
    period : float
        Control period, s: the torque step at the start and the end of the motion (from rest)
        is bounded by ``rate_max`` times one period.
    iterations : int
        Most SCP iterations.
    tol : float
        Relative fall of the motion time below which the iteration stops.
    report : SmoothReport, optional
        Receives the iterations and the time spent.

    Returns
    -------
    Tabulated
        The law.

    Raises
    ------
    InfeasibleAllocationError
        When the first subproblem has no solution (not even a slow motion keeps the signs and
        limits, or the rate bound is below what the static torques need).
    """
    t_start = time.perf_counter()
    bounds = DriveBounds.of(rl, lb, ub, robot.n)
    lo, hi = drive_boxes(bounds, reserve=reserve)
    rate = None
    if rate_max is not None:
        rate = np.broadcast_to(np.asarray(rate_max, dtype=float), (robot.n,)).copy()
        if not np.all(rate > 0) or not np.all(np.isfinite(rate)):
            raise ArgumentError(f"rate_max: expected torque rates > 0 N m/s, got {rate_max!r}")
    unload = None
    if unload_rate is not None:
        unload = np.broadcast_to(np.asarray(unload_rate, dtype=float), (robot.n,)).copy()
        if not np.all(unload > 0) or not np.all(np.isfinite(unload)):
            raise ArgumentError(f"unload_rate: expected torque rates > 0 N m/s, got "
                                f"{unload_rate!r}")
    if jerk_max is not None and not (jerk_max > 0 and np.isfinite(jerk_max)):
        raise ArgumentError(f"jerk_max: expected a path jerk > 0 m/s^3, got {jerk_max!r}")
    points = DEFAULT_SMOOTH_GRID if grid is None else int(grid)
    if points < 10:
        raise ArgumentError(f"grid: expected at least 10 points, got {grid!r}")
    if iterations < 1:
        raise ArgumentError(f"iterations: expected at least 1, got {iterations!r}")
    out = SmoothReport() if report is None else report
    timings = {"solver": 0.0, "build": 0.0}
    t0 = time.perf_counter()
    sections = []
    for s0, s1, lo_seg, hi_seg in path.sections:
        share = max(int(round(points * (s1 - s0) / path.length)), 10)
        sections.append(_Section(robot, path, s0, s1, lo_seg, hi_seg, lo, hi, share, rate,
                                 jerk_max, period, unload, np.sign(bounds.rl)))
    timings["build"] += time.perf_counter() - t0
    free = [sec.solve(None, timings) for sec in sections]  # without the rate and jerk rows
    current = [sec.start() if b is None else START_SCALE * b for sec, b in zip(sections, free)]
    total = sum(sec.duration(b) for sec, b in zip(sections, current))
    converged = False
    for it in range(iterations):
        new = []
        for k, (sec, b_prev) in enumerate(zip(sections, current)):
            b = sec.solve(b_prev, timings)
            unbounded = free[k]
            if b is None and it == 0 and unbounded is not None:  # slower first iterates
                retries: list[np.ndarray] = [0.25 * START_SCALE * unbounded, sec.start()]
                for retry in retries:
                    current[k] = retry
                    b = sec.solve(retry, timings)
                    if b is not None:
                        break
            if b is None:
                if it == 0:
                    raise InfeasibleAllocationError(
                        f"smooth_optimal_law: no backlash-free motion of section {k + 1} within "
                        f"the limits and the rate bound (the convex subproblem has no solution)")
                b = b_prev  # keep the last feasible iterate of this section
            new.append(b)
        duration = sum(sec.duration(b) for sec, b in zip(sections, new))
        out.durations.append(duration)
        out.iterations = it + 1
        if it == 0:  # the first feasible iterate (the start is not one: it ignores the rates)
            current, total = new, duration
            if not any(sec.smooth for sec in sections):  # convex in one solve
                converged = True
                break
            continue
        improved = duration <= total
        if improved:
            current = new
        if not improved or (total - duration) <= tol * duration:
            converged = True
            total = min(total, duration)
            break
        total = duration
        if not any(sec.smooth for sec in sections):  # convex in one solve
            converged = True
            break
    out.converged = converged
    out.solver_s += timings["solver"]
    out.build_s += timings["build"]
    out.total_s += time.perf_counter() - t_start
    return Tabulated([sec.law(b) for sec, b in zip(sections, current)])


def torque_rates(path, law, robot, rl, lb=None, ub=None, period: float = 1e-3,
                 method: str = "optimal") -> tuple[np.ndarray, np.ndarray]:
    r"""The feed-forward torques along a law and their peak rate per drive: at every sample the
    path dynamics ``B u = b`` (:func:`~.along.path_dynamics`) distributed with ``method`` under
    the drive bounds, and ``max_k |u_{k+1,i} - u_{k,i}| / period``.

    Parameters
    ----------
    path : Path
    law : TimeLaw
    robot : Robot
    rl : (n,) array or DriveBounds
        N m; or the drive bounds (then without ``lb``, ``ub``).
    lb, ub : float or (n,)
        Torque limits, N m.
    period : float
        Sampling period, s.
    method : str
        Distribution method (``allocation.distribute``).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The torques (N m, one row per sample) and the peak rate per drive (N m/s).
    """
    from ..allocation import distribute

    bounds = DriveBounds.of(rl, lb, ub, robot.n)
    ref = path.sample(law, period)
    dyn = path_dynamics(robot, path, ref.s)
    b = dyn.force(ref.s_ddot, ref.s_dot)
    u = np.array([distribute(dyn.B[k], b[k], method=method, bounds=bounds).u
                  for k in range(len(ref.t))])
    rates = (np.abs(np.diff(u, axis=0)).max(axis=0) / period if len(u) > 1
             else np.zeros(robot.n))
    return u, rates
