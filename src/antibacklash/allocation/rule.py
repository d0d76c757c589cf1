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
* :func:`optimal_y2_qp`: more than one redundant drive: the small QP in ``y2`` (compiled active set,
  DAQP) and, where it is infeasible, lexicographic least violation (compiled dual simplex
  linear programs, :func:`lex_levels`; HiGHS where it gives up).

The scalar pieces are compiled with Numba (``cache=True``), so that the controllers' fast path
(:mod:`._fast`) and the general path of :func:`~antibacklash.allocation.distribute` run the same
code; each compiled function keeps its pure-Python original as ``.py_func``, and the conformance
test runs both on the same problems. Torques in N m; ``y2`` in N m (``N`` has unit columns).
"""

from __future__ import annotations

import math
from ctypes import c_int
from typing import Any

import numpy as np
from numba import njit

from .qp import ABSENT, minimiser

#: A bound counts as met when it is missed by at most ``FEASIBILITY_RTOL * max(1, max|u_i|)``
#: (N m): the rounding of ``u1 + N y2`` at a bound that ``y2`` was chosen to touch exactly.
FEASIBILITY_RTOL = 1e-9
#: Null-space components at most this large (``N`` has unit columns) count as zero: that drive
#: cannot be moved by ``y2`` (loss of antibacklash ability).
ZERO_N = 64.0 * float(np.finfo(float).eps)
#: A paper candidate ``y2(i)`` passes Step 5 within ``Y_RTOL (1 + |y2(i)|)`` of the feasible
#: interval (rounding of the interval's ends; far below FEASIBILITY_RTOL in torque).
Y_RTOL = 1e-12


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
    limit applies to every drive), each checked as :class:`~.bounds.DriveBounds` checks it, but
    not against each other (a limit beyond another gives an empty box). Checked bounds have
    their boxes as ``DriveBounds(rl, lb, ub).boxes``.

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
    from .bounds import entries

    return boxes_of(*entries(rl, lb, ub, n))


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
    bu = np.where(np.isfinite(up), up, ABSENT)
    bl = np.full(bu.shape[0], -ABSENT) if low is None else np.where(np.isfinite(low), low,
                                                                    -ABSENT)
    return _daqp(np.ascontiguousarray(A), bu, bl, scale)


def _daqp(A: np.ndarray, bu: np.ndarray, bl: np.ndarray, scale: float):
    """DAQP on ``min ||y2||^2`` s.t. ``bl <= A y2 <= bu`` (finite bounds); ``y2`` or None."""
    r = A.shape[1]
    eye = _EYE.get(r)
    return minimiser(_eye(r) if eye is None else eye, np.zeros(r), A, bu, bl,
                     np.zeros(bu.shape[0], dtype=c_int), primal_tol=1e-12 * scale)


_EYE: dict = {}


def _eye(r: int) -> np.ndarray:
    got = _EYE[r] = np.eye(r)
    return got


@njit(cache=True)
def qp_rows(u1, N, lo, hi):
    """The bounds of the QP in ``y2``: ``(A, up, low, scale)`` with ``low <= A y2 <= up`` the
    rows ``lo_i - u1_i <= N_i y2 <= hi_i - u1_i`` of the drives that are bounded and that ``y2``
    moves (an infinite side as -/+ 1e30, DAQP's absent bound), and the scale of the problem,
    ``max(1, |u1|, |finite bounds|)`` (N m)."""
    n, r = N.shape
    keep = np.zeros(n, dtype=np.bool_)
    m = 0
    scale = 1.0
    for i in range(n):
        if abs(u1[i]) > scale:
            scale = abs(u1[i])
        big = 0.0
        for j in range(r):
            if abs(N[i, j]) > big:
                big = abs(N[i, j])
        if big > ZERO_N and (lo[i] != -math.inf or hi[i] != math.inf):
            keep[i] = True
            m += 1
    A = np.empty((m, r))
    up = np.empty(m)
    low = np.empty(m)
    k = 0
    for i in range(n):
        if not keep[i]:
            continue
        for j in range(r):
            A[k, j] = N[i, j]
        low[k] = lo[i] - u1[i] if lo[i] != -math.inf else -ABSENT
        up[k] = hi[i] - u1[i] if hi[i] != math.inf else ABSENT
        if lo[i] != -math.inf and abs(low[k]) > scale:
            scale = abs(low[k])
        if hi[i] != math.inf and abs(up[k]) > scale:
            scale = abs(up[k])
        k += 1
    return A, up, low, scale


@njit(cache=True)
def _active_qr(C, act, q, Qa, R):
    """Modified Gram-Schmidt of the active normals ``C[act[0..q-1]]`` (columns of an ``r x q``
    matrix) into ``Qa`` (orthonormal columns) and upper triangular ``R``."""
    r = C.shape[1]
    for a in range(q):
        for i in range(r):
            Qa[i, a] = C[act[a], i]
        for c in range(a):
            t = 0.0
            for i in range(r):
                t += Qa[i, c] * Qa[i, a]
            R[c, a] = t
            for i in range(r):
                Qa[i, a] -= t * Qa[i, c]
        t = 0.0
        for i in range(r):
            t += Qa[i, a] * Qa[i, a]
        t = math.sqrt(t)
        R[a, a] = t
        for i in range(r):
            Qa[i, a] /= t


@njit(cache=True)
def min_norm_y2(u1, N, lo, hi):
    r"""``(y2, ok)``: ``min ||y2||^2`` s.t. ``lo - u1 <= N y2 <= hi - u1`` by the dual active-set
    method of Goldfarb and Idnani (Math. Programming 27, 1983) for the Hessian ``I``.

    Every bound is a row ``c_j^T y2 >= d_j`` (``c_j = N_i``, ``d_j = lo_i - u1_i`` for a lower
    bound; ``c_j = -N_i``, ``d_j = u1_i - hi_i`` for an upper one). Starting from the
    unconstrained minimum ``y2 = 0``, the most violated row ``p`` is added: along the primal
    direction ``z = (I - P_A) c_p`` (``P_A`` the projector onto the active normals) and the dual
    direction ``R^-1 Q_A^T c_p``, a full step ``-s_p / z^T z`` makes ``p`` active; a partial step
    drops the active row whose multiplier reaches 0 first. Each iterate is the minimum-norm
    point of its active rows, so the first one that violates nothing is the solution. ``ok`` is
    False when the rows are infeasible (no step can satisfy ``p``) or after ``50 + 10 n``
    iterations; ``y2`` is then meaningless. Violations below ``1e-12`` of the problem's scale
    (:func:`qp_rows`) count as met.
    """
    n, r = N.shape
    C, up, low, scale = qp_rows(u1, N, lo, hi)
    mrows = C.shape[0]
    # the rows c_j^T y >= d_j: lower bounds first, then upper bounds (negated)
    cc = np.empty((2 * mrows, r))
    dd = np.empty(2 * mrows)
    m = 0
    for k in range(mrows):
        if low[k] > -ABSENT:
            cc[m, :] = C[k, :]
            dd[m] = low[k]
            m += 1
        if up[k] < ABSENT:
            cc[m, :] = -C[k, :]
            dd[m] = -up[k]
            m += 1
    return _min_norm_rows(cc, dd, m, 1e-12 * scale, 50 + 10 * n)


@njit(cache=True)
def _min_norm_rows(cc, dd, m, tol, iterations):
    """``(y, ok)``: ``min ||y||^2`` s.t. ``cc[j] . y >= dd[j]`` for ``j < m``, the dual active-set
    iterations of :func:`min_norm_y2` (violations below ``tol`` count as met; ``ok`` False where
    the rows are infeasible or after ``iterations`` iterations)."""
    r = cc.shape[1]
    y = np.zeros(r)
    act = np.empty(r, dtype=np.int64)
    lam = np.empty(r)
    Qa = np.empty((r, r))
    R = np.zeros((r, r))
    dv = np.empty(r)
    rv = np.empty(r)
    z = np.empty(r)
    q = 0
    for _ in range(iterations):
        p = -1
        most = -tol
        for j in range(m):
            sj = -dd[j]
            for i in range(r):
                sj += cc[j, i] * y[i]
            if sj < most:
                most = sj
                p = j
        if p < 0:
            return y, True
        lam_p = 0.0
        added = False
        for _ in range(r + 2):
            # dv = Qa^T c_p, z = c_p - Qa dv, rv = R^-1 dv
            for a in range(q):
                t = 0.0
                for i in range(r):
                    t += Qa[i, a] * cc[p, i]
                dv[a] = t
            cn = 0.0
            for i in range(r):
                t = cc[p, i]
                cn += t * t
                for a in range(q):
                    t -= Qa[i, a] * dv[a]
                z[i] = t
            for a in range(q - 1, -1, -1):
                t = dv[a]
                for c in range(a + 1, q):
                    t -= R[a, c] * rv[c]
                rv[a] = t / R[a, a]
            zz = 0.0
            sp = -dd[p]
            for i in range(r):
                zz += z[i] * z[i]
                sp += cc[p, i] * y[i]
            t1 = math.inf
            k = -1
            for a in range(q):
                if rv[a] > 0.0 and lam[a] / rv[a] < t1:
                    t1 = lam[a] / rv[a]
                    k = a
            # z = 0 when the active normals span R^r (q = r), whatever the rounding says
            t2 = -sp / zz if q < r and zz > 1e-20 * cn else math.inf
            if t1 == math.inf and t2 == math.inf:
                return y, False  # no step satisfies row p: infeasible
            t = t2 if t2 <= t1 else t1
            if t2 < math.inf:
                for i in range(r):
                    y[i] += t * z[i]
            for a in range(q):
                lam[a] -= t * rv[a]
            lam_p += t
            if t2 <= t1:  # full step: p becomes active
                act[q] = p
                lam[q] = lam_p
                q += 1
                _active_qr(cc, act, q, Qa, R)
                added = True
                break
            for a in range(k, q - 1):  # partial step: drop the blocking row k
                act[a] = act[a + 1]
                lam[a] = lam[a + 1]
            q -= 1
            _active_qr(cc, act, q, Qa, R)
        if not added:
            return y, False
    return y, False


#: The least violation by :func:`lex_levels` first (False: HiGHS only, as the tests' reference).
SIMPLEX = True


@njit(cache=True)
def _residual_norm(A, j, Q, s, res):
    """``||res||`` of ``res = y2 part of row j of A`` minus its projection on the first ``s``
    orthonormal rows of ``Q`` (one Gram-Schmidt step, written into ``res``)."""
    r = res.shape[0]
    for i in range(r):
        res[i] = A[j, i]
    for a in range(s):
        t = 0.0
        for i in range(r):
            t += Q[a, i] * A[j, i]
        for i in range(r):
            res[i] -= t * Q[a, i]
    t = 0.0
    for i in range(r):
        t += res[i] * res[i]
    return math.sqrt(t)


@njit(cache=True)
def _solve_small(S, rhs, x):
    """``S x = rhs`` for a small square ``S`` by Gaussian elimination with partial pivoting
    (``S`` and ``rhs`` overwritten); False where a pivot is below ``1e-10`` (a singular or nearly
    singular basis: rows of ``N`` have norms at most 1)."""
    c = S.shape[0]
    for k in range(c):
        p = k
        big = abs(S[k, k])
        for i in range(k + 1, c):
            if abs(S[i, k]) > big:
                big = abs(S[i, k])
                p = i
        if big < 1e-10:
            return False
        if p != k:
            for j in range(c):
                t = S[k, j]
                S[k, j] = S[p, j]
                S[p, j] = t
            t = rhs[k]
            rhs[k] = rhs[p]
            rhs[p] = t
        for i in range(k + 1, c):
            f = S[i, k] / S[k, k]
            if f != 0.0:
                for j in range(k, c):
                    S[i, j] -= f * S[k, j]
                rhs[i] -= f * rhs[k]
    for k in range(c - 1, -1, -1):
        t = rhs[k]
        for j in range(k + 1, c):
            t -= S[k, j] * x[j]
        x[k] = t / S[k, k]
    return True


@njit(cache=True)
def _column(A, j, k, out):
    """Column ``j`` of the dual simplex of :func:`min_last_simplex`: row ``j`` of ``A``, or for
    ``j = k`` the row ``-e_last`` of ``x_last >= 0``."""
    c = A.shape[1]
    for i in range(c):
        out[i] = A[j, i] if j < k else (-1.0 if i == c - 1 else 0.0)


@njit(cache=True)
def min_last_simplex(A, b, scale):
    r"""``(x, duals, ok)``: ``min x_last`` s.t. ``A x <= b``, ``x_last >= 0`` (the programme of
    :func:`min_last`), an exact optimum by the dual simplex method.

    The multipliers solve the dual, ``min b^T lambda`` s.t. ``sum_j lambda_j a_j - mu e_last =
    -e_last``, ``lambda, mu >= 0`` (``a_j`` the rows of ``A``): a standard-form programme with
    as many equality rows as ``A`` has columns, solved by the revised simplex method with
    Bland's rule (the first improving column enters, the first of the tied rows leaves: no
    cycling at degenerate vertices). It starts
    from the feasible basis ``mu = 1`` and ``c - 1`` rows whose ``y2`` parts are linearly
    independent (greedy Gram-Schmidt). At a basis the primal point ``x`` solves
    ``A_B x = b_B``; a column's reduced cost is the slack ``b_j - a_j^T x`` of its row, so the
    optimal basis (no slack below ``-1e-11 scale``) gives a feasible vertex and the rows'
    multipliers (``duals``, ``>= 0``, zero off the basis) together. ``ok`` is False where the rows'
    ``y2`` parts do not span ``R^(c-1)`` (a direction no bound sees), a pivot is nearly singular,
    the programme is infeasible, or after ``50 + 10 (rows + c)`` iterations.
    """
    k, c = A.shape
    r = c - 1
    x = np.zeros(c)
    duals = np.zeros(k)
    ptol = 1e-11 * scale
    basis = np.empty(c, dtype=np.int64)
    # the starting basis: r rows with independent y2 parts, then mu (index k)
    Q = np.zeros((r, r))
    chosen = np.zeros(k, dtype=np.bool_)
    res = np.empty(r)
    for s in range(r):
        best = 1e-8
        p = -1
        for j in range(k):
            if chosen[j]:
                continue
            t = _residual_norm(A, j, Q, s, res)
            if t > best:
                best = t
                p = j
        if p < 0:
            return x, duals, False
        chosen[p] = True
        basis[s] = p
        _residual_norm(A, p, Q, s, res)
        for i in range(r):
            Q[s, i] = res[i] / best
    basis[r] = k
    S = np.empty((c, c))
    rhs = np.empty(c)
    v = np.empty(c)
    w = np.empty(c)
    col = np.empty(c)
    for _ in range(50 + 10 * (k + c)):
        # the primal point: A_B x = b_B (B^T x = c_B)
        for a in range(c):
            _column(A, basis[a], k, col)
            for i in range(c):
                S[a, i] = col[i]
            rhs[a] = b[basis[a]] if basis[a] < k else 0.0
        if not _solve_small(S, rhs, x):
            return x, duals, False
        # the entering column: the first row missed (Bland)
        enter = -1
        for j in range(k + 1):
            inside = False
            for a in range(c):
                if basis[a] == j:
                    inside = True
            if inside:
                continue
            if j < k:
                d = b[j]
                for i in range(c):
                    d -= A[j, i] * x[i]
            else:
                d = x[c - 1]
            if d < -ptol:
                enter = j
                break
        # the basic values: B v = -e_last
        for a in range(c):
            _column(A, basis[a], k, col)
            for i in range(c):
                S[i, a] = col[i]
            rhs[a] = 0.0
        rhs[c - 1] = -1.0
        if not _solve_small(S, rhs, v):
            return x, duals, False
        if enter < 0:  # optimal
            for a in range(c):
                if basis[a] < k:
                    duals[basis[a]] = max(v[a], 0.0)
            return x, duals, True
        for a in range(c):
            _column(A, basis[a], k, col)
            for i in range(c):
                S[i, a] = col[i]
        _column(A, enter, k, rhs)
        if not _solve_small(S, rhs, w):
            return x, duals, False
        leave = -1
        ratio = math.inf
        for a in range(c):
            if w[a] > 1e-12:
                q = max(v[a], 0.0) / w[a]
                if q < ratio or (q == ratio and basis[a] < basis[leave]):
                    ratio = q
                    leave = a
        if leave < 0:
            return x, duals, False  # the dual is unbounded: no x meets the rows
        basis[leave] = enter
    return x, duals, False


@njit(cache=True)
def violation_rows(C, up, low):
    """``(beta, alpha)``: the bounds of :func:`qp_rows` as violations ``g_j(y2) = alpha_j +
    beta_j^T y2 <= 0``, first the finite lower bounds (``-C_k y2 <= -low_k``), then the finite
    upper ones (``C_k y2 <= up_k``), in the order of the rows."""
    mrows, r = C.shape
    m = 0
    for k in range(mrows):
        if low[k] > -ABSENT:
            m += 1
        if up[k] < ABSENT:
            m += 1
    beta = np.empty((m, r))
    alpha = np.empty(m)
    j = 0
    for k in range(mrows):
        if low[k] > -ABSENT:
            for i in range(r):
                beta[j, i] = -C[k, i]
            alpha[j] = low[k]
            j += 1
    for k in range(mrows):
        if up[k] < ABSENT:
            for i in range(r):
                beta[j, i] = C[k, i]
            alpha[j] = -up[k]
            j += 1
    return beta, alpha


@njit(cache=True)
def lex_levels(beta, alpha, scale):
    r"""``(level, y_lp, first, ok)``: the levels of the lexicographic least violation of the bounds
    ``g_j(y2) = alpha_j + beta_j^T y2 <= 0`` by :func:`min_last_simplex`, the steps of
    :func:`optimal_y2_qp`: ``t* = min t`` s.t. ``g_j <= t`` (free rows), ``g_j <= level_j``
    (fixed rows), ``t >= 0``; the free rows with a multiplier above ``1e-9 max(1, max
    multiplier)`` (all free rows where none is) are fixed at ``t*``; repeated until ``t*`` is at
    most ``1e-13 scale`` (the free rows then at level 0) or every row is fixed. ``y_lp`` is the
    last programme's point, ``first`` the first one's ``t*`` (the least worst violation); ``ok``
    False where the simplex method gave up on a programme."""
    m, r = beta.shape
    level = np.zeros(m)
    fixed = np.zeros(m, dtype=np.bool_)
    y_lp = np.zeros(r)
    first = math.inf
    A = np.empty((m, r + 1))
    b = np.empty(m)
    for _ in range(m):
        for j in range(m):
            for i in range(r):
                A[j, i] = beta[j, i]
            A[j, r] = 0.0 if fixed[j] else -1.0
            b[j] = (level[j] if fixed[j] else 0.0) - alpha[j]
        x, duals, ok = min_last_simplex(A, b, scale)
        if not ok:
            return level, y_lp, first, False
        for i in range(r):
            y_lp[i] = x[i]
        t = x[r]
        if first == math.inf:
            first = t
        if t <= 1e-13 * scale:
            break  # the free rows stay at level 0
        big = 1.0
        for j in range(m):
            if duals[j] > big:
                big = duals[j]
        any_critical = False
        for j in range(m):
            if not fixed[j] and duals[j] > 1e-9 * big:
                any_critical = True
        done = True
        for j in range(m):
            if not fixed[j] and (duals[j] > 1e-9 * big or not any_critical):
                fixed[j] = True
                level[j] = t
            if not fixed[j]:
                done = False
        if done:
            break
    return level, y_lp, first, True


@njit(cache=True)
def min_norm_at_levels(beta, alpha, level, scale, rel):
    """``(y2, ok)``: ``min ||y2||^2`` s.t. ``beta y2 <= level - alpha + rel max(scale, level)``
    (:func:`_min_norm_rows`, violations below ``1e-12 scale`` met), the last step of the
    lexicographic least violation."""
    m, r = beta.shape
    cc = np.empty((m, r))
    dd = np.empty(m)
    for j in range(m):
        for i in range(r):
            cc[j, i] = -beta[j, i]
        dd[j] = -(level[j] - alpha[j] + rel * max(scale, level[j]))
    return _min_norm_rows(cc, dd, m, 1e-12 * scale, 50 + 10 * m)


class _MinLast:
    """The linear programme ``min x_last`` s.t. ``A x <= b``, ``x_last >= 0``, the other entries
    free, solved as ``scipy.optimize.linprog(c, A_ub=A, b_ub=b, bounds=..., method="highs")``
    solves it, without its per-call parsing and option checks: the same HiGHS (SciPy's), the
    same options (presolve on, dual simplex, no output), the same column-wise matrix (zeros
    dropped), one solver cleared to its fresh state for every programme (``clear``: no basis
    carried over) and the same check of the result, so the point and the row duals are those of
    ``linprog`` bit for bit. Where SciPy's HiGHS module is
    not as expected, ``linprog`` itself is called."""

    def __init__(self) -> None:
        self.core: Any = None
        try:
            import scipy.optimize._highspy._core as core  # SciPy's HiGHS, as linprog calls it

            options = core.HighsOptions()
            options.presolve = "on"
            options.highs_debug_level = core.HighsDebugLevel.kHighsDebugLevelNone
            options.log_to_console = False
            options.output_flag = False
            options.simplex_strategy = core.simplex_constants.SimplexStrategy.kSimplexStrategyDual
            self.options, self.optimal, self.inf = (options, core.HighsModelStatus.kOptimal,
                                                    core.kHighsInf)
            self.highs = core._Highs()
            self.shapes: dict = {}
            self.error = core.HighsStatus.kError
            self.colwise = int(core.MatrixFormat.kColwise)
            self.minimise = int(core.ObjSense.kMinimize)
            self.core = core
        except (ImportError, AttributeError, TypeError):  # pragma: no cover - another SciPy
            self.core = None

    def __call__(self, A: np.ndarray, b: np.ndarray):
        """``(x, duals)`` of the programme (``duals`` the rows' multipliers, linprog's
        ``ineqlin.marginals``), or None where linprog's status would not be 0."""
        rows, cols = A.shape
        if self.core is None or not (np.isfinite(A).all() and np.isfinite(b).all()):
            return self._linprog(A, b)  # (which names what is not finite)
        fixed = self.shapes.get((rows, cols))
        if fixed is None:
            fixed = self._fixed(rows, cols)
        cost, lower, upper, row_lower, continuous = fixed
        # column-wise, the nonzeros of each column by increasing row (scipy.sparse.csc_array)
        flat = A.T.ravel()
        at = np.flatnonzero(flat)
        start = np.searchsorted(at, np.arange(0, rows * (cols + 1), rows)).astype(np.int32)
        highs = self.highs
        highs.clear()  # a fresh solver: no basis, solution or option of the last programme
        # the arrays as HiGHS's passModel(HighsLp) receives them from linprog: minimise, no
        # offset, every column continuous
        if highs.passOptions(self.options) == self.error or highs.passModel(
                cols, rows, len(at), self.colwise, self.minimise, 0.0, cost, lower, upper,
                row_lower, b, start, (at % rows).astype(np.int32), flat[at], continuous
        ) == self.error or highs.run() == self.error or highs.getModelStatus() != self.optimal:
            return None
        solution = highs.getSolution()
        x = np.array(solution.col_value)
        slack = b - np.array(solution.row_value)
        # linprog's check of the result (scipy.optimize._linprog_util._check_result, tol 1e-9;
        # the objective x_last is finite where x is)
        tol = math.sqrt(1e-9) * 10
        if not np.isfinite(x).all() or np.isnan(slack).any() or x[-1] < -tol or \
                (slack < -tol).any():
            return None
        return x, np.array(solution.row_dual)

    def _fixed(self, rows: int, cols: int):
        """The model's parts that depend on its shape only (made once per shape)."""
        cost = np.zeros(cols)
        cost[-1] = 1.0
        lower = np.full(cols, -self.inf)
        lower[-1] = 0.0
        got = self.shapes[(rows, cols)] = (cost, lower, np.full(cols, self.inf),
                                           np.full(rows, -self.inf), np.zeros(cols, np.int32))
        return got

    @staticmethod
    def _linprog(A, b):
        from scipy.optimize import linprog

        cols = A.shape[1]
        cost = np.zeros(cols)
        cost[-1] = 1.0
        res = linprog(cost, A_ub=A, b_ub=b, bounds=[(None, None)] * (cols - 1) + [(0.0, None)],
                      method="highs")
        if res.status != 0 or res.x is None:
            return None
        return np.asarray(res.x, dtype=float), np.asarray(res.ineqlin.marginals, dtype=float)


_MIN_LAST: list = []  # the one _MinLast, made on first use


def min_last(A: np.ndarray, b: np.ndarray):
    """``min x_last`` s.t. ``A x <= b``, ``x_last >= 0`` (:class:`_MinLast`): ``(x, duals)`` as
    ``linprog(method="highs")`` gives them, or None where its status is not 0.

    Parameters
    ----------
    A : numpy.ndarray, shape (k, c)
        Rows of the inequalities.
    b : numpy.ndarray, shape (k,)
        Their right-hand sides.

    Returns
    -------
    tuple of numpy.ndarray or None
        The point (c,) and the rows' multipliers (k,, <= 0).
    """
    if not _MIN_LAST:
        _MIN_LAST.append(_MinLast())
    return _MIN_LAST[0](np.ascontiguousarray(A, dtype=float), np.ascontiguousarray(b, dtype=float))


def optimal_y2_qp(u1: np.ndarray, N: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    r"""The ``"optimal"`` rule for ``n - rank > 1`` redundant drives: the minimum-norm ``y2`` of
    least violation.

    Drives whose row of ``N`` is zero are left out (no ``y2`` moves them). Feasible case: the
    quadratic program ``min ||y2||^2`` s.t. ``lo - u1 <= N y2 <= hi - u1`` (rows of the bounded
    drives, :func:`qp_rows`), solved by :func:`min_norm_y2` (compiled, about a microsecond) and,
    should it give up, DAQP; by ``u1 ⟂ N`` this is the minimum-norm ``u``.

    Infeasible case, lexicographic least violation: write every bound as
    ``g_j(y2) = alpha_j + beta_j^T y2 <= 0`` (``g_j`` its violation, :func:`violation_rows`).
    The linear program ``min t`` s.t. ``g_j <= t``, ``t >= 0`` gives the least worst violation
    ``t*``; the bounds with a nonzero multiplier must be missed by ``t*`` and are fixed at the
    level ``g_j <= t*``; the linear program is repeated for the others until their level is 0
    (:func:`lex_levels`, the compiled dual simplex :func:`min_last_simplex`). Then
    ``min ||y2||^2`` s.t. ``g_j <= level_j`` (:func:`min_norm_at_levels`, DAQP where it gives
    up) gives the minimum-norm ``y2`` among those. DAQP's try on the boxes is skipped where
    ``t* > 1e-11`` of the scale. Where the simplex method gives up, the same chain runs with
    SciPy's HiGHS (:func:`min_last`) and DAQP; the levels, hence ``y2``, do not depend on which
    solver gives the multipliers (docs/design.md, section 4).

    Parameters
    ----------
    u1 : numpy.ndarray, shape (n,)
        Minimum-norm particular torques (N m).
    N : numpy.ndarray, shape (n, r)
        Null-space basis (unit columns).
    lo, hi : numpy.ndarray, shape (n,)
        The boxes of :func:`boxes` (N m, infinite sides allowed).

    Returns
    -------
    numpy.ndarray, shape (r,)
        ``y2`` (N m).
    """
    r = N.shape[1]
    N = np.ascontiguousarray(N)
    y2, ok = min_norm_y2(u1, N, lo, hi)
    if ok:
        return y2
    Nr, up, low, scale = qp_rows(u1, N, lo, hi)
    if Nr.shape[0] == 0:
        return np.zeros(r)
    levels = None
    if SIMPLEX:
        beta, alpha = violation_rows(Nr, up, low)
        level, y_lp, first, ok = lex_levels(beta, alpha, scale)
        if ok:
            levels = level, y_lp
        # DAQP accepts misses up to 1e-12 scale: where every y2 misses a bound by more than
        # 1e-11 scale, it cannot give a point
        infeasible = ok and first > 1e-11 * scale
    else:
        infeasible = False
    if not infeasible:
        y2 = _daqp(Nr, up, low, scale)  # a second solver where the active-set method gave up
        if y2 is not None:
            return y2
    if levels is None:
        flo = low > -ABSENT
        fup = up < ABSENT
        # g_j(y2) = alpha_j + beta_j y2 <= 0: rows -N y2 <= -low and N y2 <= up.
        beta = np.vstack([-Nr[flo], Nr[fup]])
        alpha = np.concatenate([low[flo], -up[fup]])
        return _least_violation_highs(beta, alpha, scale)
    level, y_lp = levels
    # the minimum-norm y2 at these levels (compiled, DAQP where it gives up), relaxed by little
    # more than rounding first, as in _least_violation_highs
    for rel in (1e-13, 1e-10):
        y2, ok = min_norm_at_levels(beta, alpha, level, scale, rel)
        if ok:
            return y2
        y2 = _daqp_min_norm(beta, level - alpha + rel * np.maximum(scale, level), scale)
        if y2 is not None:
            return y2
    return y_lp


def _least_violation_highs(beta: np.ndarray, alpha: np.ndarray, scale: float) -> np.ndarray:
    """The lexicographic least violation of ``alpha + beta y2 <= 0`` by HiGHS linear programmes
    (:func:`min_last`) and DAQP (the minimum-norm ``y2`` at the levels): the route of
    :func:`optimal_y2_qp` where
    :func:`lex_levels` fails, and the tests' reference for it."""
    m, r = beta.shape
    level = np.full(m, np.nan)  # nan: not fixed yet
    y_lp = np.zeros(r)
    for _ in range(m):
        free = np.isnan(level)
        A_ub = np.hstack([beta, -free[:, None].astype(float)])
        b_ub = np.where(free, 0.0, level) - alpha  # (the fixed levels are finite)
        got = min_last(A_ub, b_ub)  # linprog(method="highs"), bit for bit
        if got is None or not np.isfinite(got[0]).all():
            break
        x, marginals = got
        y_lp = np.asarray(x[:r], dtype=float)
        t = float(x[-1])
        if t <= 1e-13 * scale:
            level[free] = 0.0
            break
        duals = np.abs(marginals)
        critical = free & (duals > 1e-9 * max(1.0, float(duals.max())))
        if not critical.any():
            critical = free
        level[critical] = t
        if not np.isnan(level).any():
            break
    level = np.where(np.isnan(level), 0.0, level)
    # The minimum-norm y2 at these levels, relaxed by little more than rounding first (HiGHS
    # meets its constraints only to a tolerance, so the exact levels may be infeasible).
    for rel in (1e-13, 1e-10):
        y2 = _daqp_min_norm(beta, level - alpha + rel * np.maximum(scale, level), scale)
        if y2 is not None:
            return y2
    return y_lp
