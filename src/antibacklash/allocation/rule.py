r"""The antibacklash rule: which ``u = u1 + N y2`` keeps every drive on its side (docs/design.md, 4).

One module holds the rule, every piece of it written once:

* :func:`boxes`: the requirement ``rl`` and the limits ``lb``/``ub`` as one box per drive,
  ``lo_i <= u_i <= hi_i`` (``lo_i = max(lb_i, rl_i)`` where ``rl_i > 0``,
  ``hi_i = min(ub_i, rl_i)`` where ``rl_i < 0``);
* :func:`worst` and :func:`slack`: how far a torque vector is inside or outside the boxes;
* :func:`interval`: for one redundant drive, the ``y2`` that keep ``u1 + N y2`` in the boxes, an
  interval ``[a, b]`` (each bounded drive gives a half-line);
* :func:`nearest_zero`: the point of that interval nearest 0, the minimum-norm ``u`` (``u1 ⟂ N``);
* :func:`least_violation`: where the interval is empty, the ``y2`` of least worst violation (a
  1-D minimax in closed form);
* :func:`paper_steps`: the paper's Steps 1-5 (section 2.3), literally;
* :func:`optimal_y2_qp`: more than one redundant drive: the small QP in ``y2`` (DAQP) and, where it
  is infeasible, lexicographic least violation (HiGHS linear programs).

The scalar pieces are compiled with Numba (``cache=True``), so that the controllers' fast path
(:mod:`._fast`) and the general path of :func:`~antibacklash.allocation.distribute` run the same
code; each compiled function keeps its pure-Python original as ``.py_func``, and the conformance
test runs both on the same problems. Torques in N m; ``y2`` in N m (``N`` has unit columns).
"""

from __future__ import annotations

import math
from ctypes import c_int

import numpy as np
from numba import njit

#: A bound counts as met when it is missed by at most ``FEASIBILITY_RTOL * max(1, max|u_i|)``
#: (N m): the rounding of ``u1 + N y2`` at a bound that ``y2`` was chosen to touch exactly.
FEASIBILITY_RTOL = 1e-9
#: Null-space components at most this large (``N`` has unit columns) count as zero: that drive
#: cannot be moved by ``y2`` (loss of antibacklash ability).
ZERO_N = 64.0 * float(np.finfo(float).eps)
#: A paper candidate ``y2(i)`` passes Step 5 within ``Y_RTOL (1 + |y2(i)|)`` of the feasible
#: interval (rounding of the interval's ends; far below FEASIBILITY_RTOL in torque).
Y_RTOL = 1e-12
_DAQP_BIG = 1e30


# ------------------------------------------------------------------------------- the boxes
@njit(cache=True)
def boxes_into(rl, lb, ub, lo, hi):
    """The box ``lo_i <= u_i <= hi_i`` of each drive from ``rl``, ``lb``, ``ub`` (arrays of n;
    infinite limits where there are none, ``rl_i = 0`` for no requirement), written into ``lo``
    and ``hi``: ``lo_i = max(lb_i, rl_i)`` where ``rl_i > 0``, ``hi_i = min(ub_i, rl_i)`` where
    ``rl_i < 0``, the limits elsewhere."""
    for i in range(rl.shape[0]):
        r = rl[i]
        lo[i] = lb[i]
        hi[i] = ub[i]
        if r > 0.0 and r > lo[i]:
            lo[i] = r
        elif r < 0.0 and r < hi[i]:
            hi[i] = r


@njit(cache=True)
def boxes_of(rl, lb, ub):
    """``(lo, hi)``: :func:`boxes_into` into new arrays."""
    n = rl.shape[0]
    lo = np.empty(n)
    hi = np.empty(n)
    boxes_into(rl, lb, ub, lo, hi)
    return lo, hi


def boxes(rl, lb, ub, n: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`boxes_of` for optional arguments: ``rl``, ``lb``, ``ub`` None or n values (a scalar
    limit applies to every drive).

    Parameters
    ----------
    rl : array_like or None
        Requirement rl_i = s_i r_i, N m.
    lb, ub : float, array_like or None
        Torque limits, N m.
    n : int
        Number of drives.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``lo`` and ``hi``, each (n,), N m (infinite where unbounded).
    """
    rla = np.zeros(n) if rl is None else np.asarray(rl, dtype=float)
    lba = np.full(n, -np.inf) if lb is None else np.broadcast_to(np.asarray(lb, float), (n,))
    uba = np.full(n, np.inf) if ub is None else np.broadcast_to(np.asarray(ub, float), (n,))
    return boxes_of(np.ascontiguousarray(rla), np.ascontiguousarray(lba),
                    np.ascontiguousarray(uba))


@njit(cache=True)
def worst(u, lo, hi):
    """``(violation, drive)``: the worst amount (N m) by which ``u`` leaves its boxes,
    ``max_i max(lo_i - u_i, u_i - hi_i, 0)``, and the drive where it occurs (-1 if none)."""
    v = 0.0
    at = -1
    for i in range(u.shape[0]):
        d = lo[i] - u[i]
        if d > v:
            v = d
            at = i
        d = u[i] - hi[i]
        if d > v:
            v = d
            at = i
    return v, at


@njit(cache=True)
def slack(u, lo, hi):
    """Per drive ``min(u_i - lo_i, hi_i - u_i)`` (N m): > 0 inside the box, < 0 outside, +inf for
    a drive without bounds. The margin of a sign requirement is this with its box alone."""
    n = u.shape[0]
    out = np.empty(n)
    for i in range(n):
        out[i] = min(u[i] - lo[i], hi[i] - u[i])
    return out


@njit(cache=True)
def tolerance(u):
    """The feasibility tolerance for ``u``: ``FEASIBILITY_RTOL * max(1, max|u_i|)`` (N m)."""
    big = 1.0
    for x in u:
        if abs(x) > big:
            big = abs(x)
    return FEASIBILITY_RTOL * big


# ------------------------------------------------------------------- one redundant drive
@njit(cache=True)
def interval(u1, nv, lo, hi):
    """``(a, b, fixed_ok)``: the ``y2`` with ``lo <= u1 + N y2 <= hi`` form ``[a, b]`` (empty when
    ``a > b``) for the drives that ``y2`` moves; ``fixed_ok`` tells whether the drives with
    ``N_i = 0`` (up to :data:`ZERO_N`) meet their bounds."""
    a = -math.inf
    b = math.inf
    fixed_ok = True
    for i in range(u1.shape[0]):
        ni = nv[i]
        ui = u1[i]
        low = lo[i]
        high = hi[i]
        if ni > ZERO_N:
            if low != -math.inf:
                t = (low - ui) / ni
                if t > a:
                    a = t
            if high != math.inf:
                t = (high - ui) / ni
                if t < b:
                    b = t
        elif ni < -ZERO_N:
            if low != -math.inf:
                t = (low - ui) / ni
                if t < b:
                    b = t
            if high != math.inf:
                t = (high - ui) / ni
                if t > a:
                    a = t
        elif ui < low or ui > high:
            fixed_ok = False
    return a, b, fixed_ok


@njit(cache=True)
def nearest_zero(a, b):
    """The point of ``[a, b]`` (not empty) nearest 0: ``clip(0, a, b)``."""
    if a <= 0.0 <= b:
        return 0.0
    return a if a > 0.0 else b


@njit(cache=True)
def least_violation(u1, nv, lo, hi):
    r"""The ``y2`` of least worst violation (one redundant drive, empty interval).

    Each bound of a drive that ``y2`` moves is violated by an affine amount of ``y2``:
    ``lo_i - u_i = (lo_i - u1_i) - N_i y2`` and ``u_i - hi_i = (u1_i - hi_i) + N_i y2``. The least
    worst violation ``V* = min_y2 max_j (alpha_j + beta_j y2)`` is a 1-D minimax: ``V*`` is the
    largest value at a crossing of an increasing and a decreasing line, and its minimiser that
    crossing (unique: at level ``V*`` the increasing line bounds ``y2`` from above and the
    decreasing one from below). Lines in drive order, lower bound first; ties keep the first.
    """
    n = u1.shape[0]
    alpha = np.empty(2 * n)
    beta = np.empty(2 * n)
    m = 0
    for i in range(n):
        ni = nv[i]
        if -ZERO_N <= ni <= ZERO_N:
            continue
        if lo[i] != -math.inf:
            alpha[m] = lo[i] - u1[i]
            beta[m] = -ni
            m += 1
        if hi[i] != math.inf:
            alpha[m] = u1[i] - hi[i]
            beta[m] = ni
            m += 1
    level = -math.inf
    y = 0.0
    for p in range(m):
        if beta[p] <= 0.0:
            continue
        for q in range(m):
            if beta[q] >= 0.0:
                continue
            yc = (alpha[q] - alpha[p]) / (beta[p] - beta[q])
            v = alpha[p] + beta[p] * yc
            if v > level:
                level = v
                y = yc
    return y


@njit(cache=True)
def optimal_y2(u1, nv, lo, hi):
    """The ``"optimal"`` rule for one redundant drive: the point of the feasible interval nearest
    0 (the minimum-norm feasible ``u``), else :func:`least_violation`."""
    a, b, _ = interval(u1, nv, lo, hi)
    if a <= b:
        return nearest_zero(a, b)
    return least_violation(u1, nv, lo, hi)


@njit(cache=True)
def paper_steps(u1, nv, rl, lo, hi, lb, ub, u, literal=False):
    """The paper's Steps 1-5 for one redundant drive (``u2 = N``), the torques written into ``u``.

    Returns ``(y2, violation, drive, clipped)``: ``y2`` of ``U*`` (0 without a candidate), the
    worst violation of ``U*`` and its drive (:func:`worst`), and whether Step 5's hard
    restrictions clipped ``u`` (``U*`` missed a bound and a limit cut it back).

    1. the drives with ``u1(i)`` outside ``<rl_i, ub>`` (required positive) or ``<lb, rl_i>``
       (required negative); 2. for each, ``y2(i) = (rl(i) - u1(i)) / u2(i)``; 3.
       ``U(i) = u1 + u2 y2(i)``; 4. ``U*`` minimising ``||rl - U(i)||``, evaluated as the order
       of ``|y2(i) - q|`` with ``q = u2^T (rl - u1)`` (``||u2|| = 1``), ties to the lower drive;
       5. the first candidate in that order inside every box (``y2(i)`` in :func:`interval`, to
       ``Y_RTOL``) is the result; if none is, ``U*`` is clipped into ``[lb, ub]`` (sign
       requirements are not clipped: ``B u = b`` stays exact for them). No drive in Step 1:
       ``u = u1``. See :func:`~antibacklash.allocation.distribute` for the choices the paper
       leaves open.

    That reading of Step 5 (a candidate that breaks another bound is rejected and the next one
    tried) is the *repaired* one: on a feasible problem the only candidate that passes is the end
    of the feasible interval nearest 0, so it equals :func:`optimal_y2` there. ``literal=True``
    takes Steps 1-5 as written: ``U*`` is Step 4's choice, and Step 5 only checks it and clips it
    into the hard limits ``[lb, ub]``; ``U*`` may then miss another drive's sign or margin.
    """
    n = u1.shape[0]
    a, b, fixed_ok = interval(u1, nv, lo, hi)
    q = 0.0
    for j in range(n):
        q += nv[j] * (rl[j] - u1[j])
    first = math.nan
    first_d = math.inf
    y = math.nan
    best = math.inf
    for i in range(n):
        r = rl[i]
        ui = u1[i]
        if r > 0.0:                                        # Step 1
            if not (ui < r or ui > ub[i]):
                continue
        elif r < 0.0:
            if not (ui > r or ui < lb[i]):
                continue
        else:
            continue
        ni = nv[i]
        if -ZERO_N <= ni <= ZERO_N:
            continue  # u2(i) = 0: the drive cannot be moved, no candidate
        t = (r - ui) / ni                                  # Step 2
        d = abs(t - q)                                     # Step 4 (order)
        if d < first_d:
            first_d = d
            first = t
        tol = Y_RTOL * (1.0 + abs(t))
        if not literal and fixed_ok and a - tol <= t <= b + tol and d < best:   # Step 5
            best = d
            y = t
    clip = math.isnan(y)
    if clip:
        y = first
    if math.isnan(y):
        y = 0.0                                            # no candidate: U* = u1
    for j in range(n):                                     # Step 3
        u[j] = u1[j] + nv[j] * y
    v, at = worst(u, lo, hi)
    if not clip or v <= tolerance(u):
        return y, v, at, False
    clipped = False                                        # Step 5: hard restrictions
    for j in range(n):
        if u[j] < lb[j]:
            u[j] = lb[j]
            clipped = True
        if u[j] > ub[j]:
            u[j] = ub[j]
            clipped = True
    return y, v, at, clipped


# --------------------------------------------------------------- several redundant drives
def _daqp_min_norm(A: np.ndarray, up: np.ndarray, scale: float, low: np.ndarray | None = None):
    """``min ||y2||^2`` s.t. ``low <= A y2 <= up`` with DAQP; ``y2``, or None if infeasible."""
    import daqp

    r = A.shape[1]
    bu = np.where(np.isfinite(up), up, _DAQP_BIG)
    bl = np.full(bu.shape[0], -_DAQP_BIG) if low is None else np.where(np.isfinite(low), low,
                                                                       -_DAQP_BIG)
    sense = np.zeros(bu.shape[0], dtype=c_int)
    x, _fval, exitflag, _info = daqp.solve(np.eye(r), np.zeros(r), np.ascontiguousarray(A),
                                           bu, bl, sense, primal_tol=1e-12 * scale)
    if exitflag > 0 and np.isfinite(x).all():
        return np.asarray(x, dtype=float)
    return None


def optimal_y2_qp(u1: np.ndarray, N: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    r"""The ``"optimal"`` rule for ``n - rank > 1`` redundant drives: the minimum-norm ``y2`` of
    least violation.

    Drives whose row of ``N`` is zero are left out (no ``y2`` moves them). Feasible case: the
    quadratic program ``min ||y2||^2`` s.t. ``lo - u1 <= N y2 <= hi - u1`` (rows of the bounded
    drives), solved by DAQP; by ``u1 ⟂ N`` this is the minimum-norm ``u``.

    Infeasible case, lexicographic least violation: write every bound as
    ``g_j(y2) = alpha_j + beta_j^T y2 <= 0`` (``g_j`` its violation). The linear program
    ``min t`` s.t. ``g_j <= t``, ``t >= 0`` (SciPy, HiGHS) gives the least worst violation ``t*``;
    the bounds with a nonzero multiplier must be missed by ``t*`` and are fixed at the level
    ``g_j <= t*``; the linear program is repeated for the others until their level is 0. Then
    ``min ||y2||^2`` s.t. ``g_j <= level_j`` (DAQP) gives the minimum-norm ``y2`` among those.
    """
    r = N.shape[1]
    movable = np.abs(N).max(axis=1) > ZERO_N
    rows = np.flatnonzero((np.isfinite(lo) | np.isfinite(hi)) & movable)
    if rows.size == 0:
        return np.zeros(r)
    Nr = N[rows]
    low = lo[rows] - u1[rows]
    up = hi[rows] - u1[rows]
    flo = np.isfinite(low)
    fup = np.isfinite(up)
    scale = max(1.0, float(np.abs(u1).max()), float(np.abs(low[flo]).max(initial=0.0)),
                float(np.abs(up[fup]).max(initial=0.0)))
    y2 = _daqp_min_norm(Nr, up, scale, low)
    if y2 is not None:
        return y2

    from scipy.optimize import linprog

    # g_j(y2) = alpha_j + beta_j y2 <= 0: rows -N y2 <= -low and N y2 <= up.
    beta = np.vstack([-Nr[flo], Nr[fup]])
    alpha = np.concatenate([low[flo], -up[fup]])
    m = beta.shape[0]
    level = np.full(m, np.nan)  # nan: not fixed yet
    cost = np.zeros(r + 1)
    cost[-1] = 1.0
    bounds = [(None, None)] * r + [(0.0, None)]
    y_lp = np.zeros(r)
    for _ in range(m):
        free = np.isnan(level)
        A_ub = np.hstack([beta, -free[:, None].astype(float)])
        b_ub = np.where(free, 0.0, np.nan_to_num(level)) - alpha
        res = linprog(cost, A_ub=A_ub, b_ub=b_ub, bounds=bounds, method="highs")
        if res.status != 0 or res.x is None or not np.isfinite(res.x).all():
            break
        y_lp = np.asarray(res.x[:r], dtype=float)
        t = float(res.x[-1])
        if t <= 1e-13 * scale:
            level[free] = 0.0
            break
        duals = np.abs(res.ineqlin.marginals)
        critical = free & (duals > 1e-9 * max(1.0, float(duals.max())))
        if not critical.any():
            critical = free
        level[critical] = t
        if not np.isnan(level).any():
            break
    level = np.nan_to_num(level, nan=0.0)
    # The minimum-norm y2 at these levels, relaxed by little more than rounding first (HiGHS
    # meets its constraints only to a tolerance, so the exact levels may be infeasible).
    for rel in (1e-13, 1e-10):
        y2 = _daqp_min_norm(beta, level - alpha + rel * np.maximum(scale, level), scale)
        if y2 is not None:
            return y2
    return y_lp
