r"""Torque distribution ``B u = b`` with the antibacklash requirement (DESIGN.md section 4).

All solutions of ``B u = b`` (least-squares solutions when ``b`` is not in the range of ``B``)
are ``u = u1 + N y2`` (paper eq. (15)-(19)): ``u1`` the minimum-norm solution, ``N`` an
orthonormal null-space basis (``B N = 0``), ``y2`` free. Each drive ``i`` may carry

* an antibacklash requirement ``rl_i = s_i r_i`` (sign ``s_i``, margin ``r_i >= 0``, N m):
  drive ``i`` is satisfied when ``s_i u_i >= r_i``, i.e. ``u_i >= rl_i`` for ``rl_i > 0`` and
  ``u_i <= rl_i`` for ``rl_i < 0``; ``rl_i = 0`` means no requirement;
* hard torque limits ``lb_i <= u_i <= ub_i``.

Together they form one box ``lo_i <= u_i <= hi_i`` per drive (``lo_i = max(lb_i, rl_i)`` where
``rl_i > 0``, ``hi_i = min(ub_i, rl_i)`` where ``rl_i < 0``); the *violation* of a torque vector
is the worst amount (N m) by which it leaves these boxes.

Methods (:func:`distribute`): ``"min-norm"`` (``u1``), ``"paper"`` (the paper's Steps 1-5),
``"optimal"`` (the minimum-norm ``u`` meeting every bound; closed form for one redundant drive,
a DAQP quadratic program in ``y2`` otherwise) and ``"qp"`` (the quadratic program over ``u`` with
the equality ``B u = b``, through qpsolvers and DAQP).

For the common ``3 x 4`` full-row-rank case ``u1`` and ``N`` are computed in closed form
(cofactor vector and Cramer's rule, compiled in :mod:`._fast`), so that a call costs a few
microseconds; every other
case (and a ``3 x 4`` matrix close to rank deficiency) goes through
:func:`~antibacklash.allocation.complete_orthogonal_decomposition`. Both give the same ``u1`` and
``N`` (the sign of ``N`` included) up to rounding.
"""

from __future__ import annotations

import math
from ctypes import c_int
from dataclasses import dataclass

import numpy as np

from ..errors import InfeasibleAllocationError
from ._fast import Y_RTOL, ZERO_N, basis_3x4, sign_keeping_3x4
from .decomposition import complete_orthogonal_decomposition

__all__ = ["Allocation", "METHODS", "FEASIBILITY_RTOL", "distribute", "violation"]

#: Names accepted by ``distribute(method=...)``.
METHODS = ("min-norm", "paper", "optimal", "qp")
_ON_INFEASIBLE = ("least-violation", "raise")

#: A bound counts as met when it is missed by at most ``FEASIBILITY_RTOL * max(1, max|u_i|)``
#: (N m): the rounding of ``u1 + N y2`` at a bound that ``y2`` was chosen to touch exactly.
FEASIBILITY_RTOL = 1e-9

_INF = math.inf
#: Null-space components at most this large (``N`` has unit columns) count as zero: that drive
#: cannot be moved by ``y2`` (loss of antibacklash ability). Shared with the compiled path.
_ZERO_N = ZERO_N
_DAQP_BIG = 1e30
#: A paper candidate ``y2(i)`` passes Step 5 within ``_Y_RTOL (1 + |y2(i)|)`` of the feasible
#: interval (rounding of the interval's ends; far below FEASIBILITY_RTOL in torque).
_Y_RTOL = Y_RTOL
_FLOAT = np.dtype(float)
_NDARRAY = np.ndarray
_SHAPE_3X4 = (3, 4)
_SHAPE_3 = (3,)
_SHAPE_4 = (4,)
_FAST_METHODS = ("optimal", "paper", "min-norm")
_FIELDS = ("u", "u1", "N", "y2", "feasible", "violation", "method", "rank", "residual")


@dataclass(frozen=True, eq=False)
class Allocation:
    """The result of :func:`distribute`.

    Attributes
    ----------
    u : ndarray, shape (n,)
        Drive torques (N m).
    u1 : ndarray, shape (n,)
        Minimum-norm (least-squares) solution of ``B u = b``, paper eq. (19) with ``y2 = 0``.
    N : ndarray, shape (n, n - rank)
        Orthonormal null-space basis of ``B`` (the paper's ``u2`` for one redundant drive).
    y2 : ndarray, shape (n - rank,)
        Free parameter: ``u = u1 + N y2`` (except after the clipping of the ``"paper"``
        method's Step 5, see :func:`distribute`).
    feasible : bool
        True when ``u`` meets every requirement ``rl`` and limit ``lb``/``ub`` (to
        :data:`FEASIBILITY_RTOL`) and solves ``B u = b`` (in the least-squares sense).
    violation : float
        Worst amount (N m) by which a requirement or limit is missed; 0.0 when ``feasible``.
    method : str
        The method that produced ``u``.
    rank : int
        Numerical rank of ``B``.
    residual : float
        ``||b - B u||``: ``||c2||`` of eq. (16) (0 for a consistent system) for every
        ``u = u1 + N y2``; larger only where the ``"paper"`` method clipped torques.
    """

    u: np.ndarray
    u1: np.ndarray
    N: np.ndarray
    y2: np.ndarray
    feasible: bool
    violation: float
    method: str
    rank: int
    residual: float

    def __getattr__(self, name):
        # Called only for attributes missing from the instance dict: the closed-form 3 x 4 path
        # stores u1, N and y2 as floats and makes them arrays on first access (this saves
        # microseconds on every control step that reads only u).
        d = self.__dict__
        if name in ("u1", "N", "y2"):
            lazy = d.get("_lazy")
            if lazy is not None:
                u1, nv, y = lazy
                d.setdefault("u1", np.array(u1))
                d.setdefault("N", np.array(nv).reshape(len(nv), 1))
                d.setdefault("y2", np.array([y]))
                d.pop("_lazy", None)
            if name in d:
                return d[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __getstate__(self):
        return {name: getattr(self, name) for name in _FIELDS}

    def __setstate__(self, state):
        self.__dict__.update(state)


def _allocation(u, u1, N, y2, feasible, violation, method, rank, residual) -> Allocation:
    # The frozen dataclass's __init__ costs a microsecond (object.__setattr__ per field); the
    # instance made here is the same.
    out = object.__new__(Allocation)
    d = out.__dict__
    d["u"] = u
    d["u1"] = u1
    d["N"] = N
    d["y2"] = y2
    d["feasible"] = feasible
    d["violation"] = violation
    d["method"] = method
    d["rank"] = rank
    d["residual"] = residual
    return out


def _allocation_lazy(u, u1l, nv, y, feasible, violation, method, residual) -> Allocation:
    out = object.__new__(Allocation)
    d = out.__dict__
    d["u"] = u
    d["_lazy"] = (u1l, nv, y)
    d["feasible"] = feasible
    d["violation"] = violation
    d["method"] = method
    d["rank"] = 3
    d["residual"] = residual
    return out


# --------------------------------------------------------------------------------------------
# Input checking
# --------------------------------------------------------------------------------------------

def _as_array(x, name: str) -> np.ndarray:
    if type(x) is np.ndarray and x.dtype == _FLOAT:
        return x
    try:
        return np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: expected an array of real numbers ({exc})") from None


def _check_finite(values: list, name: str, arr: np.ndarray) -> None:
    # A sum of finite floats is finite unless it overflows; numpy decides in that case.
    if not math.isfinite(sum(values)) and not np.isfinite(arr).all():
        raise ValueError(f"{name}: contains NaN or infinite entries")


def _requirement(rl, n: int) -> list | None:
    if rl is None:
        return None
    a = _as_array(rl, "rl")
    if a.shape != (n,):
        raise ValueError(f"rl: expected shape ({n},) (one entry per drive), got shape {a.shape}")
    rls = a.tolist()
    _check_finite(rls, "rl", a)
    return rls


def _limit(x, n: int, name: str, forbidden: float) -> list | None:
    """``lb``/``ub`` as a list of n floats (infinite entries allowed), or None."""
    if x is None:
        return None
    a = _as_array(x, name)
    if a.ndim == 0:
        a = np.full(n, float(a))
    elif a.shape != (n,):
        raise ValueError(f"{name}: expected a scalar or shape ({n},), got shape {a.shape}")
    if np.isnan(a).any():
        raise ValueError(f"{name}: contains NaN")
    if (a == forbidden).any():
        raise ValueError(f"{name}: must not be {forbidden} (a limit no torque can meet)")
    return a.tolist()


def _limits(lb, ub, n: int):
    lbs = _limit(lb, n, "lb", _INF)
    ubs = _limit(ub, n, "ub", -_INF)
    if lbs is not None and ubs is not None:
        for i in range(n):
            if lbs[i] > ubs[i]:
                raise ValueError(f"lb, ub: lb[{i}] = {lbs[i]!r} exceeds ub[{i}] = {ubs[i]!r}")
    return lbs, ubs


def _boxes(rls, lbs, ubs, n: int):
    """Per-drive boxes ``lo_i <= u_i <= hi_i`` (lists with infinite entries), or (None, None)."""
    if rls is None:
        if lbs is None and ubs is None:
            return None, None
        lo = list(lbs) if lbs is not None else [-_INF] * n
        hi = list(ubs) if ubs is not None else [_INF] * n
        return lo, hi
    if lbs is None and ubs is None:
        return ([r if r > 0.0 else -_INF for r in rls], [r if r < 0.0 else _INF for r in rls])
    lo = list(lbs) if lbs is not None else [-_INF] * n
    hi = list(ubs) if ubs is not None else [_INF] * n
    for i in range(n):
        r = rls[i]
        if r > 0.0:
            if r > lo[i]:
                lo[i] = r
        elif r < 0.0:
            if r < hi[i]:
                hi[i] = r
    return lo, hi


def violation(u, rl=None, lb=None, ub=None) -> float:
    """Worst amount (N m) by which ``u`` misses a requirement ``rl`` or a limit ``lb``/``ub``.

    ``max_i max(lo_i - u_i, u_i - hi_i, 0)`` with ``lo_i = max(lb_i, rl_i)`` where ``rl_i > 0``
    and ``hi_i = min(ub_i, rl_i)`` where ``rl_i < 0`` (``lb_i``/``ub_i`` elsewhere).

    Parameters
    ----------
    u : array_like, shape (n,)
        Drive torques (N m).
    rl, lb, ub : array_like, optional
        As in :func:`distribute`.

    Returns
    -------
    float
        0.0 when every bound holds exactly.
    """
    ua = _as_array(u, "u")
    if ua.ndim != 1:
        raise ValueError(f"u: expected a 1-D array, got shape {ua.shape}")
    n = ua.shape[0]
    lo, hi = _boxes(_requirement(rl, n), *_limits(lb, ub, n), n)
    if lo is None:
        return 0.0
    return _worst(ua.tolist(), lo, hi)[0]


def _worst(u: list, lo: list, hi: list) -> tuple[float, int]:
    """The violation of ``u`` and the drive where it occurs (-1 if none)."""
    worst = 0.0
    at = -1
    for i in range(len(u)):
        ui = u[i]
        d = lo[i] - ui
        if d > worst:
            worst = d
            at = i
        d = ui - hi[i]
        if d > worst:
            worst = d
            at = i
    return worst, at


def _worst_signs(u: list, rls: list) -> tuple[float, int]:
    """:func:`_worst` for sign requirements alone."""
    worst = 0.0
    at = -1
    for i in range(len(u)):
        r = rls[i]
        d = (r - u[i]) if r > 0.0 else ((u[i] - r) if r < 0.0 else 0.0)
        if d > worst:
            worst = d
            at = i
    return worst, at


def _tol(u) -> float:
    big = 1.0
    for x in u:
        if x > big:
            big = x
        elif -x > big:
            big = -x
    return FEASIBILITY_RTOL * big


# --------------------------------------------------------------------------------------------
# u1 and N in closed form (3 x 4, full row rank)
# --------------------------------------------------------------------------------------------

# --------------------------------------------------------------------------------------------
# y2 for one redundant drive (closed form)
# --------------------------------------------------------------------------------------------

def _interval(u1: list, nv: list, lo: list, hi: list) -> tuple[float, float, bool]:
    """``(a, b, fixed_ok)``: the ``y2`` with ``lo <= u1 + N y2 <= hi`` form ``[a, b]`` (empty
    when ``a > b``) for the drives that ``y2`` moves; ``fixed_ok`` tells whether the drives with
    ``N_i = 0`` meet their bounds."""
    a = -_INF
    b = _INF
    fixed_ok = True
    for i in range(len(u1)):
        ni = nv[i]
        ui = u1[i]
        l = lo[i]
        h = hi[i]
        if ni > _ZERO_N:
            if l != -_INF:
                t = (l - ui) / ni
                if t > a:
                    a = t
            if h != _INF:
                t = (h - ui) / ni
                if t < b:
                    b = t
        elif ni < -_ZERO_N:
            if l != -_INF:
                t = (l - ui) / ni
                if t < b:
                    b = t
            if h != _INF:
                t = (h - ui) / ni
                if t > a:
                    a = t
        elif ui < l or ui > h:
            fixed_ok = False
    return a, b, fixed_ok


def _y2_scalar(u1: list, nv: list, lo: list, hi: list) -> float:
    r"""The ``y2`` of least violation, and of minimum ``|y2|`` among those (one redundant drive).

    Each bounded drive gives affine violations of the scalar ``y2`` (``u_i = u1_i + N_i y2``):
    ``lo_i - u_i = alpha + beta y2`` and ``u_i - hi_i``. For a level ``V`` every line
    ``alpha + beta y2 <= V`` is a half-line for ``y2``; their intersection is an interval
    ``[a, b]``. Drives with ``N_i = 0`` are left out: no ``y2`` changes their torque.

    * Feasible (``V = 0`` gives a non-empty interval): ``y2 = clip(0, a, b)``, the point of the
      interval nearest 0. Because ``u1 ⟂ N``, ``||u||^2 = ||u1||^2 + y2^2``: the minimum-norm
      feasible ``u``.
    * Otherwise (least violation): the smallest level ``V* = min_y2 max_j (alpha_j + beta_j y2)``,
      a 1-D minimax in closed form: ``V*`` is the largest value at a crossing of an increasing
      and a decreasing line, and the minimiser is that crossing (unique: at level ``V*`` the
      increasing line bounds ``y2`` from above and the decreasing one from below).
    """
    a, b, _fixed_ok = _interval(u1, nv, lo, hi)
    if a <= b:
        return 0.0 if a <= 0.0 <= b else (a if a > 0.0 else b)
    n = len(u1)

    # Least violation: the lines alpha + beta y2 (violation of one bound as a function of y2).
    inc = []
    dec = []
    for i in range(n):
        ni = nv[i]
        if -_ZERO_N <= ni <= _ZERO_N:
            continue
        ui = u1[i]
        if lo[i] != -_INF:
            (dec if ni > 0.0 else inc).append((lo[i] - ui, -ni))
        if hi[i] != _INF:
            (inc if ni > 0.0 else dec).append((ui - hi[i], ni))
    level = -_INF
    y = 0.0
    for ap, bp in inc:
        for aq, bq in dec:
            yc = (aq - ap) / (bp - bq)
            v = ap + bp * yc
            if v > level:
                level = v
                y = yc
    return y


# --------------------------------------------------------------------------------------------
# y2 for several redundant drives (DAQP; least violation by HiGHS linear programs)
# --------------------------------------------------------------------------------------------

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


def _y2_vector(u1: np.ndarray, N: np.ndarray, lo: list, hi: list) -> np.ndarray:
    r"""Minimum-norm ``y2`` of least violation for ``n - rank > 1`` redundant drives.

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
    lo_a = np.asarray(lo)
    hi_a = np.asarray(hi)
    r = N.shape[1]
    movable = np.abs(N).max(axis=1) > _ZERO_N
    rows = np.flatnonzero((np.isfinite(lo_a) | np.isfinite(hi_a)) & movable)
    if rows.size == 0:
        return np.zeros(r)
    Nr = N[rows]
    low = lo_a[rows] - u1[rows]
    up = hi_a[rows] - u1[rows]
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


# --------------------------------------------------------------------------------------------
# The paper's five steps (one redundant drive)
# --------------------------------------------------------------------------------------------

def _paper(u1: list, nv: list, rls: list | None, lo: list, hi: list, lbs, ubs):
    """The paper's Steps 1-5 for one redundant drive: ``(y2, u, clipped, (violation, drive))``.

    Step 4's distance is evaluated as ``||rl - U(i)||^2 = ||e||^2 - 2 y2(i) q + y2(i)^2`` with
    ``e = rl - u1`` and ``q = u2^T e`` (``||u2|| = 1``): the candidates are taken in the order
    of ``|y2(i) - q|``, ties to the lower drive index. Step 5's check of ``U(i)`` against every
    bound is ``y2(i)`` in the interval of :func:`_interval` (to a relative ``_Y_RTOL``).
    """
    n = len(u1)
    y = None
    if rls is not None:
        a, b, fixed_ok = _interval(u1, nv, lo, hi)
        q = 0.0
        for j in range(n):
            q += nv[j] * (rls[j] - u1[j])
        first = None
        best = _INF
        for i in range(n):
            r = rls[i]
            ui = u1[i]
            # Step 1: u1(i) outside <rl_i, ub> (positive sign) or <lb, rl_i> (negative sign).
            if r > 0.0:
                if not (ui < r or (ubs is not None and ui > ubs[i])):
                    continue
            elif r < 0.0:
                if not (ui > r or (lbs is not None and ui < lbs[i])):
                    continue
            else:
                continue
            ni = nv[i]
            if -_ZERO_N <= ni <= _ZERO_N:
                continue  # u2(i) = 0: the drive cannot be moved, no candidate
            t = (r - ui) / ni                               # Step 2
            d = abs(t - q)                                  # Step 4 (order)
            if first is None or d < first[0]:
                first = (d, t)
            tol = _Y_RTOL * (1.0 + abs(t))
            if fixed_ok and a - tol <= t <= b + tol and d < best:   # Step 5 (check)
                best = d
                y = t
        if y is None and first is not None:
            y = first[1]
            clip = True
        else:
            clip = y is None
    else:
        clip = True
    if y is None:
        y = 0.0
        U = list(u1)
    else:
        U = [0.0] * n                                       # Step 3
        for j in range(n):
            U[j] = u1[j] + nv[j] * y
    w = _worst(U, lo, hi)
    if not clip or w[0] <= _tol(U):
        return y, U, False, w
    # Step 5's hard restrictions: U* clipped into the torque limits.
    u = list(U)
    for i in range(n):
        if lbs is not None and u[i] < lbs[i]:
            u[i] = lbs[i]
        if ubs is not None and u[i] > ubs[i]:
            u[i] = ubs[i]
    return y, u, u != U, w


def _paper_redundancy_error(r: int) -> ValueError:
    return ValueError(f"method 'paper': the paper's Steps 1-5 are defined for one redundant drive "
                      f"(n - rank = 1), got n - rank = {r}; use method 'optimal'")


# --------------------------------------------------------------------------------------------
# The quadratic program over u (reference)
# --------------------------------------------------------------------------------------------

def _qp_over_u(Ba: np.ndarray, ba: np.ndarray, rank: int, Q1, lo, hi):
    """``min ||u||^2`` s.t. ``B u = b``, ``lo <= u <= hi`` by qpsolvers/DAQP; None if none found."""
    import qpsolvers

    m, n = Ba.shape
    if rank == m:
        A_eq, b_eq = Ba, ba
    else:
        A_eq, b_eq = Q1 @ Ba, Q1 @ ba
    G = h = None
    if lo is not None:
        lo_a = np.asarray(lo)
        hi_a = np.asarray(hi)
        flo = np.flatnonzero(np.isfinite(lo_a))
        fhi = np.flatnonzero(np.isfinite(hi_a))
        if flo.size or fhi.size:
            eye = np.eye(n)
            G = np.vstack([-eye[flo], eye[fhi]])
            h = np.concatenate([-lo_a[flo], hi_a[fhi]])
    if A_eq.shape[0] == 0:
        A_eq = b_eq = None
    x = qpsolvers.solve_qp(np.eye(n), np.zeros(n), G, h, A_eq, b_eq, solver="daqp",
                           primal_tol=1e-12)
    if x is None or not np.isfinite(x).all():
        return None
    return np.asarray(x, dtype=float)


# --------------------------------------------------------------------------------------------
# distribute
# --------------------------------------------------------------------------------------------

def distribute(B, b, rl=None, method: str = "optimal", lb=None, ub=None,
               on_infeasible: str = "least-violation") -> Allocation:
    r"""Distribute ``B u = b`` over the drives, keeping each drive's torque sign (antibacklash).

    Parameters
    ----------
    B : array_like, shape (m, n)
        Input matrix (``B(y)`` of ``y'' = -f + B u``, 3 x n for a planar robot).
    b : array_like, shape (m,)
        Right-hand side (``y_d'' + f`` for the feed-forward of inverse dynamics control).
    rl : array_like, shape (n,), optional
        Requirement per drive, ``rl_i = s_i r_i`` (N m): sign ``s_i`` and margin ``r_i``; drive
        ``i`` is satisfied when ``s_i u_i >= r_i``. A zero entry places no requirement. The
        paper's value is ``[-1, 1, -1, 1]``.
    method : {"optimal", "paper", "min-norm", "qp"}
        ``"min-norm"``: ``u = u1`` (the unconstrained reference; ``feasible`` tells whether it
        happens to meet ``rl``/``lb``/``ub``).

        ``"optimal"``: the minimum-norm ``u`` among all ``u1 + N y2`` meeting every requirement
        and limit. Since ``u1 ⟂ N``, ``||u||^2 = ||u1||^2 + ||y2||^2``. One redundant drive
        (``n - rank = 1``): closed form, each bounded drive gives a half-line (or interval) for
        the scalar ``y2``; intersect them and take the point nearest 0. More redundant drives:
        ``min ||y2||^2`` s.t. ``lo - u1 <= N y2 <= hi - u1`` with DAQP. No redundancy: ``u1``.
        When no ``y2`` meets everything: least violation. Drives that ``N`` cannot move
        (``N_i = 0``) keep ``u1_i`` whatever ``y2``; over the others ``y2`` minimises the worst
        violation (one redundant drive: a closed-form 1-D minimax with a unique minimiser; more:
        HiGHS linear programs, lexicographically, the worst violation first, then the worst of
        the bounds not forced to that level, and so on), with minimum norm among those.

        ``"paper"``: the five steps of the paper's section 2.3, taken literally for one redundant
        drive, with ``u2 = N[:, 0]``:

        1. find the drives with ``u1(i)`` outside ``<rl_i, ub>`` (required positive) or
           ``<lb, rl_i>`` (required negative);
        2. for each, ``y2(i) = (rl(i) - u1(i)) / u2(i)``;
        3. ``U(i) = u1 + u2 y2(i)``;
        4. choose ``U*`` minimising ``||rl - U(i)||``;
        5. check ``U*`` against the bounds and apply the hard restrictions.

        Where the paper leaves a choice open, and what is done here:

        * no drive found in Step 1: ``U* = u1`` (``y2 = 0``);
        * drives with ``rl_i = 0`` carry no sign requirement and are not examined in Step 1;
          their limits ``lb``/``ub`` are checked in Step 5;
        * a drive with ``u2(i) = 0`` (up to rounding) cannot be moved and yields no candidate;
        * equal distances in Step 4 keep the lower drive index;
        * the chosen candidate still misses another bound (another drive's sign or margin, or a
          limit): Step 5's check rejects it and the next candidate in Step 4's order is checked;
          the first that meets every bound is the result (``feasible``);
        * no candidate meets every bound (or there is none): the hard restrictions of Step 5
          clip Step 4's choice ``U*`` into the torque limits ``[lb, ub]``, which a drive cannot
          exceed anyway. The result is flagged infeasible with the violation of ``U*``;
          clipping changes ``B u``, the lost part is reported in ``residual``, and ``y2`` is
          that of ``U*``. Sign requirements are not clipped: that would change the motion to
          meet a margin, which the paper does not do (it keeps ``B u = b`` exact).

        No redundancy (``n = rank``): Steps 2-4 have no candidates and Step 5 applies to
        ``u1``. More than one redundant drive is outside the paper's sequence and raises
        ``ValueError`` (use ``"optimal"``).

        ``"qp"``: ``min ||u||^2`` s.t. ``B u = b`` and the bounds, solved over ``u`` by
        qpsolvers with DAQP (a reference for ``"optimal"`` and a speed baseline). For a
        rank-deficient ``B`` the equality is the consistent reduced system
        ``Q_1 B u = c1`` (eq. (12)), i.e. all least-squares solutions. If the solver finds no
        solution the least-violation ``y2`` of ``"optimal"`` is used.
    lb, ub : float or array_like, shape (n,), optional
        Hard torque limits ``lb_i <= u_i <= ub_i`` (N m); infinite entries mean no limit.
    on_infeasible : {"least-violation", "raise"}
        What to do when the result misses a requirement or limit: return it with
        ``feasible=False`` (default) or raise
        :class:`~antibacklash.errors.InfeasibleAllocationError`.

    Returns
    -------
    Allocation
        ``u``, ``u1``, ``N``, ``y2``, ``feasible``, ``violation``, ``method``, ``rank``,
        ``residual``. ``u`` never contains NaN.

    Raises
    ------
    ValueError
        For malformed input (shapes, NaN or infinite entries, ``lb > ub``, unknown method), and
        for ``method="paper"`` with more than one redundant drive.
    InfeasibleAllocationError
        With ``on_infeasible="raise"``, when the result misses a requirement or limit.

    Notes
    -----
    An inconsistent ``b`` (rank-deficient ``B`` and ``b`` outside its range) is distributed over
    the least-squares solutions ``u1 + N y2``; their common residual ``||c2||`` is reported.

    Cost per call: the controllers' case (``B``, ``b``, ``rl`` float arrays of shapes
    ``(3, 4)``, ``(3,)``, ``(4,)``, no ``lb``/``ub``, ``B`` not close to rank deficiency, the
    requirement feasible) takes the compiled closed form of :mod:`._fast` for ``"optimal"``,
    ``"paper"`` and ``"min-norm"``, about six microseconds (``benchmarks/bench_allocation.py``);
    ``u1``, ``N`` and ``y2`` of its result become arrays when first read. Everything else goes
    through the general path (tens of microseconds; DAQP or HiGHS where ``n - rank > 1``).
    """
    if (lb is None and ub is None and type(B) is _NDARRAY and type(b) is _NDARRAY
            and type(rl) is _NDARRAY and B.shape == _SHAPE_3X4 and b.shape == _SHAPE_3
            and rl.shape == _SHAPE_4 and B.dtype == _FLOAT and b.dtype == _FLOAT
            and (rl.dtype == _FLOAT or rl.dtype.kind == "i") and method in _FAST_METHODS
            and (on_infeasible == "least-violation" or on_infeasible == "raise")):
        # The controllers' case, in a few microseconds: 3 x 4 float arrays, sign requirements
        # only, a feasible interval for y2. Everything else continues below.
        rlf = rl if rl.dtype == _FLOAT else rl.astype(float)
        out = sign_keeping_3x4(B, b, rlf, _FAST_METHODS.index(method))
        if out[0]:
            u = out[2:6]
            if method != "min-norm":
                # Feasible by construction: u_i is on the right side of every bound up to the
                # rounding of u1_i + N_i y2, far below FEASIBILITY_RTOL * max|u_i|.
                return _allocation_lazy(u, out[6:10], out[10:14], out[1], True, 0.0, method, 0.0)
            u1l = u.tolist()
            viol, at = _worst_signs(u1l, rlf.tolist())
            feasible = viol <= _tol(u1l)
            if feasible:
                viol = 0.0
            elif on_infeasible == "raise":
                raise _infeasible(method, viol, at)
            return _allocation_lazy(u, out[6:10], out[10:14], 0.0, feasible, viol, method, 0.0)
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(map(repr, METHODS))}, got {method!r}")
    if on_infeasible not in _ON_INFEASIBLE:
        raise _bad_on_infeasible(on_infeasible)
    Ba = B if (type(B) is np.ndarray and B.dtype == _FLOAT) else _as_array(B, "B")
    if Ba.ndim != 2 or Ba.shape[0] < 1 or Ba.shape[1] < 1:
        raise ValueError(f"B: expected a non-empty 2-D array (m x n), got shape {Ba.shape}")
    m, n = Ba.shape
    ba = b if (type(b) is np.ndarray and b.dtype == _FLOAT) else _as_array(b, "b")
    if ba.shape != (m,):
        raise ValueError(f"b: expected shape ({m},) to match B with {m} rows, got shape {ba.shape}")
    bl = ba.tolist()
    if not math.isfinite(sum(bl)):
        _check_finite(bl, "b", ba)
    if type(rl) is np.ndarray and rl.dtype == _FLOAT and rl.shape == (n,):
        rls = rl.tolist()
        if not math.isfinite(sum(rls)):
            _check_finite(rls, "rl", rl)
    else:
        rls = _requirement(rl, n)
    if lb is None and ub is None:
        lbs = ubs = None
    else:
        lbs, ubs = _limits(lb, ub, n)

    ok, u1a, nva = basis_3x4(Ba, ba) if (m == 3 and n == 4) else (False, None, None)
    if ok:
        u1l = u1a.tolist()
        nv = nva.tolist()
        rank = 3
        r = 1
        residual = 0.0
        u1 = N = None
    else:
        # General path: the complete orthogonal decomposition.
        if not np.isfinite(Ba).all():
            raise ValueError("B: contains NaN or infinite entries")
        cod = complete_orthogonal_decomposition(Ba)
        u1, residual = cod.solve(ba)
        N = cod.N
        rank = cod.rank
        r = n - rank
        u1l = u1.tolist()
        nv = N[:, 0].tolist() if r == 1 else None
    lo, hi = _boxes(rls, lbs, ubs, n)
    clipped = False
    y = 0.0
    y2 = None
    if method == "paper":
        if r > 1:
            raise _paper_redundancy_error(r)
        if lo is None:
            ul, worst = u1l, (0.0, -1)
        else:
            y, ul, clipped, worst = _paper(u1l, nv if r else [], rls if r else None, lo, hi,
                                           lbs, ubs)
        if r == 0:
            y2 = np.zeros(0)
    elif method == "qp":
        if u1 is None:
            u1 = np.array(u1l)
            N = np.array(nv).reshape(n, 1)
        Q1 = None if rank == m else cod.Q[:rank]
        ua = _qp_over_u(Ba, ba, rank, Q1, lo, hi)
        if ua is None:
            y2 = _y2_vector(u1, N, lo, hi) if (lo is not None and r) else np.zeros(r)
            ua = u1 + N @ y2
        else:
            y2 = N.T @ (ua - u1)
        ul = ua.tolist()
    elif method == "min-norm" or r == 0 or lo is None:
        ul = u1l
        if r != 1:
            y2 = np.zeros(r)
    elif r == 1:  # optimal, closed form
        y = _y2_scalar(u1l, nv, lo, hi)
        ul = [0.0] * n
        for i in range(n):
            ul[i] = u1l[i] + nv[i] * y
    else:  # optimal, quadratic program in y2
        y2 = _y2_vector(u1, N, lo, hi)
        ul = (u1 + N @ y2).tolist()

    u = np.array(ul)
    if clipped:
        viol, at = worst
        feasible = False
        residual = float(np.linalg.norm(ba - Ba @ u))
    else:
        viol, at = (0.0, -1) if lo is None else _worst(ul, lo, hi)
        feasible = viol <= _tol(ul)
        if feasible:
            viol = 0.0
    if not feasible and on_infeasible == "raise":
        raise _infeasible(method, viol, at)
    if u1 is None:
        return _allocation_lazy(u, u1l, nv, y, feasible, float(viol), method, residual)
    if y2 is None:
        y2 = np.array([y])
    return _allocation(u, u1, N, y2, feasible, float(viol), method, rank, float(residual))


def _bad_on_infeasible(on_infeasible) -> ValueError:
    return ValueError(f"on_infeasible: expected one of {', '.join(map(repr, _ON_INFEASIBLE))}, "
                      f"got {on_infeasible!r}")


def _infeasible(method: str, viol: float, at: int) -> InfeasibleAllocationError:
    return InfeasibleAllocationError(
        f"method {method!r}: no torque vector meets every requirement and limit; worst violation "
        f"{viol:.6g} N m at drive {at}")
