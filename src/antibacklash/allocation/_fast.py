"""The controllers' case of :func:`~antibacklash.allocation.distribute`, compiled.

A ``3 x 4`` full-row-rank ``B`` with sign requirements only is what IDC, SMC and GPC ask for every
control period. :func:`basis_3x4` gives its minimum-norm solution and unit null vector in closed
form; :func:`sign_keeping_3x4` adds the scalar ``y2`` of the ``"optimal"`` and ``"paper"`` rules.
Numba (``cache=True``) removes the interpreter's cost from these ~150 floating-point operations.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: ``B`` counts as well conditioned for the closed form when ``||c|| > FAST_MIN_VOLUME ||B||_F^3``
#: for its cofactor vector ``c`` (this bounds ``cond_2(B)`` by about ``1 / FAST_MIN_VOLUME``).
FAST_MIN_VOLUME = 1e-6
#: Null-space components at most this large count as zero (the drive cannot be moved by y2).
ZERO_N = 64.0 * float(np.finfo(float).eps)
#: Relative tolerance of the paper's candidates against the feasible interval.
Y_RTOL = 1e-12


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
    r"""(ok, u1 (4,), N (4,)): minimum-norm solution of ``B u = b`` and unit null vector.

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
    u1 = np.zeros(4)
    nv = np.zeros(4)
    if not vol2 > FAST_MIN_VOLUME * FAST_MIN_VOLUME * fro2 * fro2 * fro2:
        return False, u1, nv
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
    return True, u1, nv


@njit(cache=True)
def sign_keeping_3x4(B, b, rl, mode):
    r"""One array ``[code, y2, u (4), u1 (4), N (4)]`` for sign requirements ``rl`` on a 3 x 4 system.

    ``mode``: 0 ``"optimal"``, 1 ``"paper"``, 2 ``"min-norm"`` (``u = u1``). Each drive with
    ``rl_i != 0`` gives a half-line for ``y2`` (``s_i (u1_i + N_i y2) >= r_i``); their
    intersection is ``[ya, yb]``. ``code`` 0: not handled here (ill-conditioned ``B``, a drive the
    null space cannot move, or an empty interval: the general path decides); 1: done.
    ``"optimal"``: the point of ``[ya, yb]`` nearest 0, the minimum-norm ``u`` since ``u1 ⟂ N``.
    ``"paper"``: Steps 1-5 of the paper's section 2.3: the candidate ``y2(i) = (rl_i - u1_i) / N_i``
    of a violated drive nearest to ``N^T (rl - u1)`` (the minimiser of ``||rl - U(i)||``, Step 4)
    that meets every requirement (Step 5); 0 when ``u1`` meets them all (Step 1 finds no drive).
    One output array keeps the call cheap (a single array crosses into Python).
    """
    out = np.zeros(14)
    if not math.isfinite(b[0] + b[1] + b[2] + rl[0] + rl[1] + rl[2] + rl[3]):
        return out            # the general path names the bad entry
    ok, u1, nv = basis_3x4(B, b)
    if not ok:
        return out
    for i in range(4):
        out[6 + i] = u1[i]
        out[10 + i] = nv[i]
        out[2 + i] = u1[i]
    if mode == 2:
        out[0] = 1.0
        return out
    ya = -np.inf
    yb = np.inf
    tcand = np.empty(4)
    violated = np.zeros(4, dtype=np.bool_)
    for i in range(4):
        r = rl[i]
        if r == 0.0:
            continue
        ni = nv[i]
        if -ZERO_N <= ni <= ZERO_N:
            return out
        t = (r - u1[i]) / ni
        tcand[i] = t
        if r * ni > 0.0:      # s_i N_i > 0: y2 >= t
            ya = max(ya, t)
            violated[i] = t > 0.0
        else:                 # y2 <= t
            yb = min(yb, t)
            violated[i] = t < 0.0
    if not ya <= yb:
        return out
    y = 0.0
    if not ya <= 0.0 <= yb:
        if mode == 0:
            y = ya if ya > 0.0 else yb
        else:
            q = 0.0
            for i in range(4):
                q += nv[i] * (rl[i] - u1[i])
            best = np.inf
            y = np.nan
            for i in range(4):
                if violated[i]:
                    t = tcand[i]
                    tol = Y_RTOL * (1.0 + abs(t))
                    dist = abs(t - q)
                    if dist < best and ya - tol <= t <= yb + tol:
                        best = dist
                        y = t
            if math.isnan(y):
                return out
    out[0] = 1.0
    out[1] = y
    for i in range(4):
        out[2 + i] = u1[i] + nv[i] * y
    return out
