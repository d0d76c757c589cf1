"""The controllers' case of :func:`~antibacklash.allocation.distribute`, in one compiled call.

A ``3 x 4`` full-row-rank ``B`` is what IDC, SMC and GPC ask for every control period (the
default robot). :func:`basis_3x4` gives its minimum-norm solution and unit null vector in closed
form (instead of the complete orthogonal decomposition), and :func:`solve_3x4` applies the
antibacklash rule of :mod:`.rule` to them, the same compiled functions the general path calls,
so that one call from Python does the whole distribution (a few microseconds). The conformance
test requires the same results from this path and from the general one.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .rule import boxes_into, optimal_y2, paper_steps, tolerance, worst

#: ``B`` counts as well conditioned for the closed form when ``||c|| > FAST_MIN_VOLUME ||B||_F^3``
#: for its cofactor vector ``c`` (this bounds ``cond_2(B)`` by about ``1 / FAST_MIN_VOLUME``).
FAST_MIN_VOLUME = 1e-6
#: Method codes of :func:`solve_3x4`.
MIN_NORM, PAPER, OPTIMAL, PAPER_LITERAL = 0, 1, 2, 3
#: Layout of the array :func:`solve_3x4` returns first.
Y2, U, U1, NV, LO, HI = 0, 1, 5, 9, 13, 17
SIZE = 21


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
def solve_3x4(B, b, rl, lb, ub, method):
    """One distribution of a 3 x 4 system: ``(out, ok, feasible, violation, drive, residual)``.

    ``out`` holds ``[y2, u (4), u1 (4), N (4), lo (4), hi (4)]`` (slices at :data:`Y2`,
    :data:`U`, :data:`U1`, :data:`NV`, :data:`LO`, :data:`HI`; the boxes are those of
    :func:`~.rule.boxes_into`). ``ok`` is False when ``B`` is too close to rank deficiency for
    the closed form (or an entry is not finite): the general path decides then. ``method``:
    :data:`MIN_NORM`, :data:`PAPER`, :data:`PAPER_LITERAL` or :data:`OPTIMAL`. ``violation``
    (N m) and ``drive`` as in :func:`~.rule.worst` (for a clipped paper result those of ``U*``),
    ``residual``
    ``||b - B u||``, nonzero only where the paper's Step 5 clipped.
    """
    out = np.zeros(SIZE)
    if not math.isfinite(b[0] + b[1] + b[2] + rl[0] + rl[1] + rl[2] + rl[3]):
        return out, False, False, 0.0, -1, 0.0  # the general path names the bad entry
    u1 = out[U1:U1 + 4]
    nv = out[NV:NV + 4]
    if not basis_3x4_into(B, b, u1, nv):
        return out, False, False, 0.0, -1, 0.0
    lo = out[LO:LO + 4]
    hi = out[HI:HI + 4]
    boxes_into(rl, lb, ub, lo, hi)
    u = out[U:U + 4]
    y = 0.0
    v = 0.0
    at = -1
    clipped = False
    if method == PAPER or method == PAPER_LITERAL:
        y, v, at, clipped = paper_steps(u1, nv, rl, lo, hi, lb, ub, u, method == PAPER_LITERAL)
    else:
        if method == OPTIMAL:
            y = optimal_y2(u1, nv, lo, hi)
        for j in range(4):
            u[j] = u1[j] + nv[j] * y
    out[Y2] = y
    if clipped:
        res = 0.0
        for r in range(3):
            d = b[r]
            for j in range(4):
                d -= B[r, j] * u[j]
            res += d * d
        return out, True, False, v, at, math.sqrt(res)
    v, at = worst(u, lo, hi)
    if v <= tolerance(u):
        return out, True, True, 0.0, at, 0.0
    return out, True, False, v, at, 0.0
