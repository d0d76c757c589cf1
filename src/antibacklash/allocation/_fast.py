"""The controllers' case of :func:`~antibacklash.allocation.distribute`, in one compiled call.

A full-row-rank ``m x n`` ``B`` (``m`` task coordinates, ``n >= m`` drives, redundancy
``r = n - m``: a planar n-RRR robot's ``3 x n``, a Delta's ``3 x 4``, an eight-leg Stewart
platform's ``6 x 8``) is what IDC, SMC and GPC ask for every control period. :func:`basis` gives
its minimum-norm solution ``u1`` and an orthonormal null-space basis ``N`` without the complete
orthogonal decomposition: in closed form for ``3 x 4`` (:func:`basis_3x4_into`, the cofactor
vector, whose sign is a smooth function of ``B``), by a Householder QR of ``B^T`` otherwise
(:func:`householder_basis_into`). :func:`solve` applies the antibacklash rule of :mod:`.rule` to
them, the same compiled functions the general path calls, so that one call from Python does the
whole distribution for ``r <= 1`` (a few microseconds); for ``r >= 2`` it returns ``u1``, ``N``
and the boxes, and :func:`~antibacklash.allocation.distribute` solves the small QP in ``y2``
(DAQP) only when ``u1`` misses a bound. The conformance test requires the same results from this
path and from the general one.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .codes import MethodCode
from .rule import boxes_into, min_norm_y2, optimal_y2, paper_steps, tolerance, worst

#: ``B`` counts as well conditioned for the closed form when ``||c|| > FAST_MIN_VOLUME ||B||_F^3``
#: for its cofactor vector ``c`` (n = 4), or ``||B||_F ||R^-1||_F < 1 / FAST_MIN_VOLUME`` for the
#: triangular factor ``R`` of ``B^T`` (other n); both bound ``cond_2(B)`` by about
#: ``1 / FAST_MIN_VOLUME``.
FAST_MIN_VOLUME = 1e-6
#: Method codes of :func:`solve` (:class:`~.codes.MethodCode`, as the ints the kernels take).
MIN_NORM, PAPER, OPTIMAL, PAPER_LITERAL = (int(MethodCode.MIN_NORM), int(MethodCode.PAPER),
                                           int(MethodCode.OPTIMAL), int(MethodCode.PAPER_LITERAL))


@njit(cache=True)
def layout(n: int, m: int = 3) -> tuple[int, int, int, int, int, int, int]:
    """Offsets ``(Y2, U, U1, NV, LO, HI, SIZE)`` of the array :func:`solve` returns first for
    ``n`` drives and ``m`` task coordinates (``r = n - m``): ``[y2 (r), u (n), u1 (n), N (n x r,
    row by row), lo (n), hi (n)]``."""
    r = n - m
    return 0, r, r + n, r + 2 * n, r + 2 * n + n * r, r + 3 * n + n * r, r + 4 * n + n * r


#: The layout of the default robot's 3 x 4 case.
Y2, U, U1, NV, LO, HI, SIZE = layout(4)


@njit(cache=True, inline="always")
def det3(m):
    """Determinant of a 3 x 3 matrix (expansion along the first row)."""
    return (m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1])
            - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
            + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]))


@njit(cache=True, inline="always")
def drop_column(B, j, out):
    """The 3 x 3 matrix of B (3 x 4) without column j, written into out."""
    k = 0
    for col in range(4):
        if col != j:
            for r in range(3):
                out[r, k] = B[r, col]
            k += 1
    return out


@njit(cache=True)
def basis_3x4(B, b):
    """(ok, u1 (4,), N (4,)): :func:`basis_3x4_into` into new arrays."""
    u1 = np.zeros(4)
    nv = np.zeros(4)
    ok = basis_3x4_into(B, b, u1, nv)
    return ok, u1, nv


@njit(cache=True)
def basis_3x4_into(B, b, u1, nv):
    r"""Minimum-norm solution ``u1`` of ``B u = b`` and unit null vector ``N``, written into the
    given (4,) arrays; returns ``ok``.

    Null vector: the cofactor (generalised cross product) vector ``c_j = (-1)^j det(B_-j)``
    (``B_-j`` = ``B`` without column ``j``): ``B c = 0`` (Laplace expansion of a matrix with a
    repeated row), ``||c||^2 = det(B B^T)`` (Cauchy-Binet), ``det([B; c^T]) = ||c||^2 > 0``;
    ``N = c / ||c||``.

    Minimum-norm solution: the particular solution ``z`` with ``z_j* = 0`` for the column ``j*`` of
    the largest ``|det(B_-j)|`` (Cramer's rule on ``B_-j*``), then ``u1 = z - N (N^T z)``, the part
    orthogonal to the null space; as ``|N_j*| >= 1/2``, ``|N^T z| <= 2 ||u1||``.

    ``ok`` is False (use the decomposition) unless ``||c|| > FAST_MIN_VOLUME ||B||_F^3``, which
    also rejects non-finite entries.
    """
    d = np.empty(4)
    sub = np.empty((3, 3))
    for j in range(4):
        d[j] = det3(drop_column(B, j, sub))
    vol2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]
    fro2 = 0.0
    for r in range(3):
        for col in range(4):
            fro2 += B[r, col] * B[r, col]
    if not vol2 > FAST_MIN_VOLUME * FAST_MIN_VOLUME * fro2 * fro2 * fro2:
        return False
    s = 1.0 / math.sqrt(vol2)
    for j in range(4):
        nv[j] = (-d[j] if j % 2 == 0 else d[j]) * s
    jstar = 0
    for j in range(1, 4):
        if d[j] * d[j] > d[jstar] * d[jstar]:
            jstar = j
    # z on the kept columns by Cramer's rule: replace each kept column by b in turn.
    z = np.zeros(4)
    drop_column(B, jstar, sub)
    det = d[jstar]
    m = np.empty((3, 3))
    k = 0
    for col in range(4):
        if col == jstar:
            continue
        m[:, :] = sub
        for r in range(3):
            m[r, k] = b[r]
        z[col] = det3(m) / det
        k += 1
    t = nv[0] * z[0] + nv[1] * z[1] + nv[2] * z[2] + nv[3] * z[3]
    for j in range(4):
        u1[j] = z[j] - nv[j] * t
    return True


@njit(cache=True)
def householder_basis_into(B, b, u1, nflat):
    r"""``u1`` and ``N`` of an ``m x n`` ``B`` (``m <= n``) from the Householder QR of ``B^T``;
    returns ``ok``.

    ``B^T = Q [R; 0]`` (``Q`` orthogonal ``n x n`` as the product of ``m`` reflections
    ``H_k = I - beta_k v_k v_k^T``, ``R`` upper triangular ``m x m``), so ``B = [R^T 0] Q^T``:
    the last ``n - m`` columns of ``Q`` span the null space (``N``, written row by row into
    ``nflat``), and ``u1 = Q_{:, :m} R^{-T} b`` is the solution orthogonal to it, the minimum-norm
    one. ``ok`` is False unless ``||B||_F ||R^-1||_F < 1 / FAST_MIN_VOLUME`` (since
    ``||R^-1||_2 = 1 / sigma_min(B)``, this bounds ``cond_2(B)``), which also rejects non-finite
    entries. One null vector (``n = m + 1``) is oriented as the decomposition orients it,
    ``det([B; N^T]) > 0``: ``[B; N^T] = diag(R^T, 1) Q^T`` and ``det Q = (-1)^m``, so the sign is
    that of ``(-1)^m prod R_kk``.
    """
    m, n = B.shape
    r = n - m
    a = np.empty((n, m))
    fro2 = 0.0
    for i in range(n):
        for k in range(m):
            a[i, k] = B[k, i]
            fro2 += B[k, i] * B[k, i]
    v = np.zeros((n, m))
    beta = np.zeros(m)
    for k in range(m):
        norm2 = 0.0
        for i in range(k, n):
            norm2 += a[i, k] * a[i, k]
        norm = math.sqrt(norm2)
        if not norm > 0.0:
            return False
        alpha = -norm if a[k, k] >= 0.0 else norm
        vv = 0.0
        for i in range(k, n):
            v[i, k] = a[i, k]
        v[k, k] -= alpha
        for i in range(k, n):
            vv += v[i, k] * v[i, k]
        beta[k] = 2.0 / vv
        for j in range(k, m):
            t = 0.0
            for i in range(k, n):
                t += v[i, k] * a[i, j]
            t *= beta[k]
            for i in range(k, n):
                a[i, j] -= t * v[i, k]
    # R^-1 by back substitution, column by column: its Frobenius norm bounds 1 / sigma_min(B)
    # from above.
    inv2 = 0.0
    x = np.zeros(n)
    for j in range(m):
        for i in range(j, -1, -1):
            t = 1.0 if i == j else 0.0
            for c in range(i + 1, j + 1):
                t -= a[i, c] * x[c]
            x[i] = t / a[i, i]
            inv2 += x[i] * x[i]
    if not fro2 * inv2 < 1.0 / (FAST_MIN_VOLUME * FAST_MIN_VOLUME):
        return False
    # w = R^-T b (forward substitution), then Q [w; 0] and the columns m.. of Q, each as
    # H_0 H_1 ... H_{m-1} applied to a vector.
    w = np.empty(m)
    for i in range(m):
        t = b[i]
        for c in range(i):
            t -= a[c, i] * w[c]
        w[i] = t / a[i, i]
    sign = 1.0
    if r == 1:
        for k in range(m):
            sign = -sign if a[k, k] < 0.0 else sign
        sign = -sign if m % 2 == 1 else sign
    for col in range(-1, r):
        for i in range(n):
            x[i] = 0.0
        if col < 0:
            for i in range(m):
                x[i] = w[i]
        else:
            x[m + col] = sign
        for k in range(m - 1, -1, -1):
            t = 0.0
            for i in range(k, n):
                t += v[i, k] * x[i]
            t *= beta[k]
            for i in range(k, n):
                x[i] -= t * v[i, k]
        if col < 0:
            for i in range(n):
                u1[i] = x[i]
        else:
            for i in range(n):
                nflat[i * r + col] = x[i]
    return True


@njit(cache=True)
def basis_into(B, b, u1, nflat):
    """``u1`` and ``N`` (row by row into ``nflat``) of an ``m x n`` ``B`` (``m <= n``):
    :func:`basis_3x4_into` for a ``3 x 4`` ``B``, :func:`householder_basis_into` otherwise;
    returns ``ok``."""
    if B.shape[0] == 3 and B.shape[1] == 4:
        return basis_3x4_into(B, b, u1, nflat)
    return householder_basis_into(B, b, u1, nflat)


@njit(cache=True)
def basis(B, b):
    """(ok, u1 (n,), N (n, n - m)): :func:`basis_into` into new arrays."""
    m, n = B.shape
    u1 = np.zeros(n)
    nflat = np.zeros(n * (n - m))
    ok = basis_into(B, b, u1, nflat)
    return ok, u1, nflat.reshape((n, n - m))


@njit(cache=True)
def solve(B, b, rl, lb, ub, method):
    """One distribution of an m x n system (``m <= n``): ``(out, ok, feasible, violation, drive,
    residual)``.

    ``out`` holds ``[y2 (r), u (n), u1 (n), N (n x r), lo (n), hi (n)]`` at the offsets of
    :func:`layout` (the boxes are those of :func:`~.rule.boxes_into`). ``ok`` is False when ``B``
    is too close to rank deficiency for the closed form (or an entry is not finite), or for a
    paper method with ``r >= 2``: the general path decides then. ``method``: :data:`MIN_NORM`,
    :data:`PAPER`, :data:`PAPER_LITERAL` or :data:`OPTIMAL`; with ``r >= 2``, :data:`OPTIMAL`
    solves the QP in ``y2`` (:func:`~.rule.min_norm_y2`); where it is infeasible, ``u = u1`` is
    returned infeasible and the caller finds the least violation. ``violation`` (N m) and
    ``drive`` as in :func:`~.rule.worst` (for a clipped paper result those of ``U*``),
    ``residual`` ``||b - B u||``, nonzero only where the paper's Step 5 clipped.
    """
    m, n = B.shape
    r = n - m
    o_y2, o_u, o_u1, o_nv, o_lo, o_hi, size = layout(n, m)
    out = np.zeros(size)
    check = 0.0
    for k in range(m):
        check += b[k]
    for i in range(n):
        check += rl[i]
    if not math.isfinite(check) or (r >= 2 and (method == PAPER or method == PAPER_LITERAL)):
        return out, False, False, 0.0, -1, 0.0  # the general path names the bad entry
    u1 = out[o_u1:o_u1 + n]
    nflat = out[o_nv:o_nv + n * r]
    if not basis_into(B, b, u1, nflat):
        return out, False, False, 0.0, -1, 0.0
    lo = out[o_lo:o_lo + n]
    hi = out[o_hi:o_hi + n]
    boxes_into(rl, lb, ub, lo, hi)
    u = out[o_u:o_u + n]
    y = 0.0
    v = 0.0
    at = -1
    clipped = False
    if method == PAPER or method == PAPER_LITERAL:
        nv = nflat if r == 1 else np.zeros(n)
        y, v, at, clipped = paper_steps(u1, nv, rl, lo, hi, lb, ub, u, method == PAPER_LITERAL)
    elif method == OPTIMAL and r >= 2:
        N = nflat.reshape((n, r))
        y2, qp_ok = min_norm_y2(u1, N, lo, hi)
        if not qp_ok:  # infeasible: u = u1, the caller finds the least violation
            y2[:] = 0.0
        for j in range(n):
            t = u1[j]
            for c in range(r):
                t += N[j, c] * y2[c]
            u[j] = t
        out[o_y2:o_u] = y2
    else:
        if method == OPTIMAL and r == 1:
            y = optimal_y2(u1, nflat, lo, hi)
        for j in range(n):
            u[j] = u1[j] + (nflat[j] * y if r == 1 else 0.0)
    if r == 1:
        out[o_y2] = y
    if clipped:
        res = 0.0
        for k in range(m):
            d = b[k]
            for j in range(n):
                d -= B[k, j] * u[j]
            res += d * d
        return out, True, False, v, at, math.sqrt(res)
    v, at = worst(u, lo, hi)
    if v <= tolerance(u):
        return out, True, True, 0.0, at, 0.0
    return out, True, False, v, at, 0.0
