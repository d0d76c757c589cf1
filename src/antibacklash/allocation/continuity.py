r"""Distributions that keep a drive off its bound where that is affordable (docs/design.md, 4).

The ``"optimal"`` rule puts ``y2`` at the end of the feasible set nearest 0: whenever a sign
requirement binds, that drive sits exactly on its bound, and ``y2`` has a kink wherever the
binding drive changes or the requirement stops binding. A compliant gear turns such kinks (a
torque stepping its rate toward the bound) into an overshoot of the motor-gear mode onto the
other flank. Cable-driven parallel robots meet the same problem (``B u = b`` with bounded,
one-signed ``u``), where continuity of the distribution along the path is an explicit requirement
(Gouttefarde, Lamaury, Reichert, Bruckmann, "A versatile tension distribution algorithm for
n-DOF parallel robots driven by n+2 cables", IEEE T-RO 31(6), 2015). Two such distributions,
both in the null-space coordinate ``y2`` of ``u = u1 + N y2`` (``u1 ⟂ N``, ``N^T N = I``, so
``||u||^2 = ||u1||^2 + ||y2||^2``), over the boxes ``lo <= u1 + N y2 <= hi`` of :mod:`.rule`:

``"rate-qp"``: the rate-aware quadratic program

.. math:: \min_u\ \|u\|^2 + w \|u - u_{prev}\|^2 \quad\text{s.t.}\quad B u = b,\
    lo \le u \le hi,\ s_i u_i \ge s_i u_{prev,i} - \Delta_{max}

(``w`` = ``smoothing``, dimensionless; ``Delta_max`` = ``unload``, N m per call, the largest step
of a required drive toward its bound). With ``p = N^T (u_prev - u1)`` the objective is
``(1 + w) ||y2 - y*||^2 + const`` with ``y* = w p / (1 + w)``: the Euclidean projection of
``y*`` onto the feasible set. One redundant drive: the feasible set is the interval ``[a, b]``
of :func:`.rule.interval` and the solution is ``clip(y*, a, b)``. More: the QP
``min ||y2 - y*||^2`` s.t. ``lo - u1 <= N y2 <= hi - u1`` (DAQP). Without a previous torque
(the first step) ``y* = 0``: the ``"optimal"`` rule. Fallback when infeasible: the unload
constraint is dropped first (the static boxes), and where those are empty too, the least
violation of ``"optimal"``.

``"barrier"``: the interior point of the feasible set of least energy plus a log barrier,

.. math:: \min_{y_2}\ \|y_2\|^2 - \mu \sum_j \log g_j(y_2),

``g_j = alpha_j + beta_j^T y2 > 0`` the slack (N m) of every finite bound (sign requirement with
margin, limits, and ``unload`` when given) of a drive that ``y2`` moves; ``mu`` = ``barrier``
(N m^2). The minimiser is a smooth (analytic) function of ``u1``, ``N`` and the bounds, so ``u``
has no kinks: a bound that starts to bind pushes ``y2`` smoothly, and the slack of a binding
bound with ``y2`` otherwise near ``a > 0`` is about ``mu / (2 a)`` (one bound:
``y2 = (a + sqrt(a^2 + 2 mu)) / 2``), at an energy cost of about ``mu`` per step. One redundant
drive: a safeguarded scalar Newton iteration on ``f'(y2) = 0`` inside ``(a, b)``. More: damped
Newton with a backtracking line search from an interior point (DAQP with the bounds tightened).
No interior (``a = b``): that point; none at all: the ``"optimal"`` least violation.

Both take the previous torque ``u_prev`` (the controllers pass the torque they applied last, the
state that ``unload_rate`` uses) and are compiled for the controllers' ``3 x 4`` case
(:func:`solve_3x4`, one call from Python).
"""

from __future__ import annotations

import math
from ctypes import c_int

import numpy as np
from numba import njit

from ._fast import HI, LO, NV, SIZE, U1, Y2, U, basis_3x4_into
from .bounds import unload_boxes as unload_boxes  # the unload rule's boxes, under its old name
from .bounds import unload_into
from .codes import MethodCode
from .qp import ABSENT, minimiser
from .rule import ZERO_N, boxes_into, interval, least_violation, optimal_y2_qp, tolerance, worst

#: Default weight ``w`` of ``|u - u_prev|^2`` in ``"rate-qp"`` (dimensionless): without a binding
#: bound ``y2`` decays toward the minimum-norm value with the time constant ``(1 + w)`` periods.
DEFAULT_SMOOTHING = 20.0
#: Default barrier parameter ``mu`` of ``"barrier"``, N m^2 (slack ``sqrt(mu / 2)`` where the
#: unconstrained minimum sits on the bound).
DEFAULT_BARRIER = 0.5
#: Default weight ``w`` of ``|u - u_prev|^2`` in ``"barrier"`` (0 gives the static barrier, a
#: function of the present bounds alone, which on the backlash plant does not keep the gears on
#: their flanks; the rate term does).
DEFAULT_BARRIER_SMOOTHING = DEFAULT_SMOOTHING
#: Codes of :func:`solve_3x4` (:class:`~.codes.MethodCode`, as the ints the kernels take).
RATE_QP, BARRIER = int(MethodCode.RATE_QP), int(MethodCode.BARRIER)
_NEWTON_ITER = 60
#: Below this Newton decrement (N m^2) the several-drive barrier takes full Newton steps.
NEWTON_FULL_STEP = 1e-6


# --------------------------------------------------------------------- one redundant drive
@njit(cache=True)
def _barrier_slope(u1, nv, lo, hi, y, mu, w, p):
    """``(f'(y), f''(y))`` of ``f = y^2 + w (y - p)^2 - mu sum_j log g_j`` (one redundant
    drive)."""
    g1 = 2.0 * y + 2.0 * w * (y - p)
    g2 = 2.0 + 2.0 * w
    for i in range(u1.shape[0]):
        ni = nv[i]
        if -ZERO_N <= ni <= ZERO_N:
            continue
        ui = u1[i] + ni * y
        if lo[i] != -math.inf:
            s = ui - lo[i]
            g1 -= mu * ni / s
            g2 += mu * ni * ni / (s * s)
        if hi[i] != math.inf:
            s = hi[i] - ui
            g1 += mu * ni / s
            g2 += mu * ni * ni / (s * s)
    return g1, g2


@njit(cache=True)
def barrier_y2(u1, nv, lo, hi, mu, guess, w=0.0, p=0.0):
    r"""The ``"barrier"`` ``y2`` for one redundant drive inside the interval ``(a, b)``.

    ``f'(y) = 2 y + 2 w (y - p) - mu sum_j beta_j / g_j(y)`` (``p = N^T (u_prev - u1)``)
    increases from ``-inf`` at ``a`` to ``+inf`` at ``b`` (or with ``2 y`` where an end is
    infinite): its root is found by Newton steps kept
    inside a bracket ``[l, h]`` with ``f'(l) < 0 < f'(h)`` (a step that leaves it is replaced by
    bisection), starting from ``guess`` where it is inside. Empty interval: the least violation;
    a single point (``a = b``): that point.
    """
    a, b, _ = interval(u1, nv, lo, hi)
    if not a < b:
        if a == b:
            return a
        return least_violation(u1, nv, lo, hi)
    if mu <= 0.0:
        return min(max(w * p / (1.0 + w), a), b)
    # the bracket: finite ends, or found by doubling steps from the nearer side of 0
    lo_y = a
    hi_y = b
    if lo_y == -math.inf:
        step = 1.0 + abs(min(b, 0.0))
        lo_y = min(b, 0.0) - step
        while _barrier_slope(u1, nv, lo, hi, lo_y, mu, w, p)[0] > 0.0:
            step *= 2.0
            lo_y = min(b, 0.0) - step
    if hi_y == math.inf:
        step = 1.0 + abs(max(a, 0.0))
        hi_y = max(a, 0.0) + step
        while _barrier_slope(u1, nv, lo, hi, hi_y, mu, w, p)[0] < 0.0:
            step *= 2.0
            hi_y = max(a, 0.0) + step
    y = guess if lo_y < guess < hi_y else 0.5 * (lo_y + hi_y)
    for _ in range(_NEWTON_ITER):
        g1, g2 = _barrier_slope(u1, nv, lo, hi, y, mu, w, p)
        if g1 < 0.0:
            lo_y = y
        else:
            hi_y = y
        y_new = y - g1 / g2
        if not lo_y < y_new < hi_y:
            y_new = 0.5 * (lo_y + hi_y)
        if abs(y_new - y) <= 1e-13 * (1.0 + abs(y)):
            return y_new
        y = y_new
    return y


@njit(cache=True)
def continuity_y2(u1, nv, rl, lo, hi, u_prev, has_prev, unload, method, param, w, tlo, thi):
    """``y2`` of ``"rate-qp"`` (weight ``w``) or ``"barrier"`` (``param`` = ``mu``, with the
    weight ``w`` of ``|u - u_prev|^2``) for one redundant drive; ``unload < 0`` for none.
    ``tlo``/``thi`` are work arrays (n,) that receive the boxes used (with the unload constraint
    where it was feasible)."""
    use = False
    if has_prev and unload >= 0.0:
        if unload_into(rl, lo, hi, u_prev, unload, np.empty(rl.shape[0]), tlo, thi):
            a, b, _ = interval(u1, nv, tlo, thi)
            use = a <= b
    if not use:
        for i in range(u1.shape[0]):
            tlo[i] = lo[i]
            thi[i] = hi[i]
    p = 0.0
    if has_prev:
        for i in range(u1.shape[0]):
            p += nv[i] * (u_prev[i] - u1[i])
    else:
        w = 0.0
    if method == RATE_QP:
        a, b, _ = interval(u1, nv, tlo, thi)
        if a <= b:
            return min(max(w * p / (1.0 + w), a), b)
        return least_violation(u1, nv, lo, hi)
    return barrier_y2(u1, nv, tlo, thi, param, p, w, p)


@njit(cache=True)
def solve_3x4(B, b, rl, lb, ub, u_prev, has_prev, unload, method, param, w):
    """One ``"rate-qp"`` or ``"barrier"`` distribution of a 3 x 4 system in one compiled call:
    ``(out, ok, feasible, violation, drive, residual)`` as :func:`._fast.solve_3x4` (``out`` in
    its layout; ``ok`` False: the general path decides). Feasibility is judged against the
    static boxes (the requirement and the limits), not the unload constraint."""
    out = np.zeros(SIZE)
    if not math.isfinite(b[0] + b[1] + b[2] + rl[0] + rl[1] + rl[2] + rl[3]):
        return out, False, False, 0.0, -1, 0.0
    u1 = out[U1:U1 + 4]
    nv = out[NV:NV + 4]
    if not basis_3x4_into(B, b, u1, nv):
        return out, False, False, 0.0, -1, 0.0
    lo = out[LO:LO + 4]
    hi = out[HI:HI + 4]
    boxes_into(rl, lb, ub, lo, hi)
    y = continuity_y2(u1, nv, rl, lo, hi, u_prev, has_prev, unload, method, param, w,
                      np.empty(4), np.empty(4))
    u = out[U:U + 4]
    for j in range(4):
        u[j] = u1[j] + nv[j] * y
    out[Y2] = y
    v, at = worst(u, lo, hi)
    if v <= tolerance(u):
        return out, True, True, 0.0, at, 0.0
    return out, True, False, v, at, 0.0


# --------------------------------------------------------------- several redundant drives
def _rows(u1: np.ndarray, N: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """``(A, c)``: every finite bound of a movable drive as a slack ``g = c + A y2 >= 0``."""
    movable = np.abs(N).max(axis=1) > ZERO_N
    flo = np.flatnonzero(np.isfinite(lo) & movable)
    fhi = np.flatnonzero(np.isfinite(hi) & movable)
    A = np.vstack([N[flo], -N[fhi]])
    c = np.concatenate([u1[flo] - lo[flo], hi[fhi] - u1[fhi]])
    return A, c


def _daqp_projection(A: np.ndarray, c: np.ndarray, target: np.ndarray, shrink: float = 0.0):
    """``min ||y2 - target||^2`` s.t. ``A y2 >= shrink - c`` (DAQP); None if infeasible."""
    r = A.shape[1]
    m = A.shape[0]
    if m == 0:
        return target.copy()
    scale = max(1.0, float(np.abs(c).max()), float(np.abs(target).max(initial=0.0)))
    return minimiser(np.eye(r), -target, np.ascontiguousarray(A), np.full(m, ABSENT), shrink - c,
                     np.zeros(m, dtype=c_int), primal_tol=1e-12 * scale)


def _barrier_newton(A: np.ndarray, c: np.ndarray, y: np.ndarray, mu: float, w: float,
                    p: np.ndarray) -> np.ndarray:
    """Newton on ``||y||^2 + w ||y - p||^2 - mu sum log(c + A y)`` from the interior point
    ``y``: damped (backtracking to a strictly interior point of sufficient decrease) while the
    Newton decrement ``lambda^2 = -grad . dy`` is large, full steps once it is below
    ``NEWTON_FULL_STEP`` (the region of quadratic convergence), until it is at rounding level."""
    def f(z):
        return float(z @ z + w * (z - p) @ (z - p) - mu * np.log(c + A @ z).sum())

    fy = f(y)
    for _ in range(2 * _NEWTON_ITER):
        s = c + A @ y
        grad = 2.0 * y + 2.0 * w * (y - p) - mu * (A.T @ (1.0 / s))
        hess = 2.0 * (1.0 + w) * np.eye(y.size) + mu * (A.T * (1.0 / s**2)) @ A
        dy = -np.linalg.solve(hess, grad)
        dec = float(-grad @ dy)
        if dec <= 1e-30 * (1.0 + abs(fy)):
            break
        t = 1.0
        while True:
            z = y + t * dy
            if (c + A @ z > 0.0).all():
                fz = f(z)
                if dec < NEWTON_FULL_STEP or fz <= fy - 0.25 * t * dec:
                    break
            t *= 0.5
            if t < 1e-16:
                return y
        y, fy = z, fz
    return y


def multi_y2(u1, N, rl, lo, hi, u_prev, unload, method: int, param: float,
             w: float) -> np.ndarray:
    """``y2`` of ``"rate-qp"`` or ``"barrier"`` for ``n - rank > 1`` (see the module text)."""
    r = N.shape[1]
    boxes = [(lo, hi)]
    if u_prev is not None and unload is not None:
        tlo, thi = np.empty_like(lo), np.empty_like(hi)
        if unload_into(rl, lo, hi, u_prev, float(unload), np.empty_like(rl), tlo, thi):
            boxes.insert(0, (tlo, thi))
    prev = np.zeros(r) if u_prev is None else N.T @ (u_prev - u1)
    if u_prev is None:
        w = 0.0
    for blo, bhi in boxes:
        A, c = _rows(u1, N, blo, bhi)
        if method == RATE_QP:
            target = w * prev / (1.0 + w)
            y = _daqp_projection(A, c, target)
            if y is not None:
                return y
            continue
        if A.shape[0] == 0:
            return np.zeros(r)
        # an interior start: the previous y2 where it is strictly inside, else the point nearest
        # it with every slack at least delta (delta shrinking to 0)
        if (c + A @ prev > 0.0).all():
            return _barrier_newton(A, c, prev, param, w, prev)
        for delta in (math.sqrt(max(param, 0.0) / 2.0), 1e-3, 1e-6, 0.0):
            y = _daqp_projection(A, c, prev, delta)
            if y is not None and (c + A @ y > 0.0).all():
                return _barrier_newton(A, c, y, param, w, prev)
            if y is not None and delta == 0.0:
                return y  # no interior: a boundary point
    return optimal_y2_qp(u1, N, lo, hi)


# --------------------------------------------------------------------- distribute methods
def _solve(p, method: int):
    param, w = parameters(method, p.options)
    u_prev = p.options.get("u_prev")
    unload = p.options.get("unload")
    r = p.N.shape[1]
    if r == 0:
        return np.zeros(0), p.u1.copy(), None
    if r == 1:
        nv = np.ascontiguousarray(p.N[:, 0])
        has = u_prev is not None
        prev = np.ascontiguousarray(u_prev, dtype=float) if has else np.zeros(p.u1.shape[0])
        n = p.u1.shape[0]
        y = continuity_y2(p.u1, nv, p.rl, p.lo, p.hi, prev, has,
                          -1.0 if unload is None else float(unload), method, param, w,
                          np.empty(n), np.empty(n))
        return np.array([y]), p.u1 + nv * y, None
    y2 = multi_y2(p.u1, p.N, p.rl, p.lo, p.hi, u_prev, unload, method, param, w)
    return y2, p.u1 + p.N @ y2, None


def parameters(method: int, options) -> tuple[float, float]:
    """``(mu, w)`` of ``method`` from the options of ``distribute`` (None: the defaults)."""
    w = options.get("smoothing")
    mu = options.get("barrier")
    default_w = DEFAULT_SMOOTHING if method == RATE_QP else DEFAULT_BARRIER_SMOOTHING
    return (DEFAULT_BARRIER if mu is None else float(mu)), (default_w if w is None else float(w))


def rate_qp(p):
    """``"rate-qp"``: ``min |u|^2 + w |u - u_prev|^2`` over the boxes and the unload constraint."""
    return _solve(p, RATE_QP)


def barrier(p):
    """``"barrier"``: ``min |u|^2 + w |u - u_prev|^2 - mu sum log(slack)`` inside the boxes."""
    return _solve(p, BARRIER)


#: The code of :func:`solve_3x4` of each method (the compiled 3 x 4 path).
FAST_3X4 = {"rate-qp": RATE_QP, "barrier": BARRIER}
