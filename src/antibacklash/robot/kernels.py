"""Compiled kernels of the reduced robot model (the one implementation of its physics).

The controllers evaluate the model every control period and the plants several times per period,
so the per-leg loops are compiled with Numba (``cache=True``: compiled once per machine). The
:class:`~antibacklash.robot.Robot` methods are thin wrappers around these functions; the mixed
(dependent-coordinate) form in :mod:`antibacklash.robot.mixed` is written independently in NumPy
and serves as the cross-check. This module is public: the plants' compiled kernels
(:mod:`antibacklash.plants`) are built on :func:`leg_kinematics`, :func:`jacobians`,
:func:`reduced_terms` and :func:`solve3`, on the arrays of :meth:`Robot.packed`.

Leg parameters are packed in one array ``legs`` (n, NCOL) with the columns below; platform and
gravity in ``plat = [m, m, I, g_x, g_y]``.

The kernels use NumPy's error model (``error_model="numpy"``): a leg at a singularity or out of
reach divides by zero into inf/NaN instead of raising, and the ``bad_leg`` they return lets the
caller raise :class:`~antibacklash.errors.UnreachablePoseError` naming the leg.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types

from ..kernel_cache import notice_if_cold

notice_if_cold()  # one line before a cold cache compiles (dynamics_packed, below, at import)

# Column layout of the packed leg array.
BX, BY, AX, AY, L1, L2, ELBOW, J1, J2, H, G1, G2 = range(12)
NCOL = 12


@njit(cache=True, inline="always", error_model="numpy")
def leg_pose(px, py, c, s, legs, i):
    """Closed-form inverse kinematics of leg i at E = (px, py), R(psi) = [[c, -s], [s, c]].

    With d = E + R(psi) p_i - A_i and D = |d|:
    phi = atan2(d) + elbow * acos((l1^2 + D^2 - l2^2) / (2 l1 D)), theta = atan2(d - l1 e(phi)).
    Returns (reachable, phi, theta, e1x, e1y, e2x, e2y, rpx, rpy, sin(theta - phi)); an
    unreachable leg is evaluated at its stretched limit.
    """
    l1 = legs[i, L1]
    l2 = legs[i, L2]
    rpx = c * legs[i, AX] - s * legs[i, AY]
    rpy = s * legs[i, AX] + c * legs[i, AY]
    dx = px + rpx - legs[i, BX]
    dy = py + rpy - legs[i, BY]
    dist = math.hypot(dx, dy)
    cos_a = (l1 * l1 + dist * dist - l2 * l2) / (2.0 * l1 * dist) if dist > 0.0 else 2.0
    ok = abs(cos_a) <= 1.0
    if not ok:
        cos_a = 1.0
    p = math.atan2(dy, dx) + legs[i, ELBOW] * math.acos(cos_a)
    e1x = math.cos(p)
    e1y = math.sin(p)
    t = math.atan2(dy - l1 * e1y, dx - l1 * e1x)
    e2x = math.cos(t)
    e2y = math.sin(t)
    return ok, p, t, e1x, e1y, e2x, e2y, rpx, rpy, e1x * e2y - e1y * e2x


@njit(cache=True, inline="always", error_model="numpy")
def leg_rows(legs, i, e1x, e1y, e2x, e2y, rpx, rpy, sin_t):
    """Row i of J_a = d(phi)/dy and of J_theta = d(theta)/dy (6 scalars).

    phi' = e2 . v_P / (l1 sin(theta - phi)), theta' = -e1 . v_P / (l2 sin(theta - phi)),
    v_P = [x' - psi' (Rp)_y, y' + psi' (Rp)_x].
    """
    d1 = legs[i, L1] * sin_t
    d2 = -legs[i, L2] * sin_t
    return (e2x / d1, e2y / d1, (e2y * rpx - e2x * rpy) / d1,
            e1x / d2, e1y / d2, (e1y * rpx - e1x * rpy) / d2)


@njit(cache=True, error_model="numpy")
def leg_kinematics(pose, legs):
    """Inverse kinematics of all legs (arrays over legs), see :func:`leg_pose`.

    Returns (bad_leg, phi, theta, e1, e2, rp, sin_t); ``bad_leg`` is -1 when every leg reaches its
    anchor, else the first leg that does not.
    """
    n = legs.shape[0]
    phi = np.empty(n)
    theta = np.empty(n)
    e1 = np.empty((n, 2))
    e2 = np.empty((n, 2))
    rp = np.empty((n, 2))
    sin_t = np.empty(n)
    c = math.cos(pose[2])
    s = math.sin(pose[2])
    bad = -1
    for i in range(n):
        ok, phi[i], theta[i], e1[i, 0], e1[i, 1], e2[i, 0], e2[i, 1], rp[i, 0], rp[i, 1], \
            sin_t[i] = leg_pose(pose[0], pose[1], c, s, legs, i)
        if not ok and bad < 0:
            bad = i
    return bad, phi, theta, e1, e2, rp, sin_t


@njit(cache=True, error_model="numpy")
def jacobians(legs, e1, e2, rp, sin_t):
    """Rows of J_a = d(phi)/dy and J_theta = d(theta)/dy, each (n, 3), see :func:`leg_rows`."""
    n = legs.shape[0]
    ja = np.empty((n, 3))
    jt = np.empty((n, 3))
    for i in range(n):
        ja[i, 0], ja[i, 1], ja[i, 2], jt[i, 0], jt[i, 1], jt[i, 2] = leg_rows(
            legs, i, e1[i, 0], e1[i, 1], e2[i, 0], e2[i, 1], rp[i, 0], rp[i, 1], sin_t[i])
    return ja, jt


@njit(cache=True, error_model="numpy")
def reduced_terms(pose, vel, legs, plat):
    """M_r (3, 3), h (3,), J_a (n, 3) and bad_leg at a state: M_r y'' + h = J_a^T u.

    M_r = R^T M R summed over the leg blocks [[J1, c], [c, J2]] (c = h cos(theta - phi)) plus the
    platform diag(m, m, I); h = R^T (M s''_0 - g) with s''_0 the dependent accelerations for
    y'' = 0: l1 perp(e1) phi''_0 + l2 perp(e2) theta''_0 = l1 e1 phi'^2 + l2 e2 theta'^2 - Rp psi'^2.
    One pass over the legs with scalars (no per-leg arrays): this runs several times per period.
    """
    n = legs.shape[0]
    ja = np.empty((n, 3))
    m_r = np.zeros((3, 3))
    h = np.zeros(3)
    gx = plat[3]
    gy = plat[4]
    for k in range(3):
        m_r[k, k] = plat[k]
    h[0] = -plat[0] * gx
    h[1] = -plat[1] * gy
    c_psi = math.cos(pose[2])
    s_psi = math.sin(pose[2])
    bad = -1
    jt = np.empty(3)
    for i in range(n):
        ok, _, _, e1x, e1y, e2x, e2y, rpx, rpy, sin_t = leg_pose(pose[0], pose[1], c_psi, s_psi,
                                                                 legs, i)
        if not ok and bad < 0:
            bad = i
        ja[i, 0], ja[i, 1], ja[i, 2], jt[0], jt[1], jt[2] = leg_rows(legs, i, e1x, e1y, e2x, e2y,
                                                                     rpx, rpy, sin_t)
        l1 = legs[i, L1]
        l2 = legs[i, L2]
        pd = ja[i, 0] * vel[0] + ja[i, 1] * vel[1] + ja[i, 2] * vel[2]
        td = jt[0] * vel[0] + jt[1] * vel[1] + jt[2] * vel[2]
        wx = l1 * e1x * pd * pd + l2 * e2x * td * td - rpx * vel[2] * vel[2]
        wy = l1 * e1y * pd * pd + l2 * e2y * td * td - rpy * vel[2] * vel[2]
        pdd0 = (e2x * wx + e2y * wy) / (l1 * sin_t)
        tdd0 = -(e1x * wx + e1y * wy) / (l2 * sin_t)
        c = legs[i, H] * (e1x * e2x + e1y * e2y)
        hs = legs[i, H] * sin_t
        j1 = legs[i, J1]
        j2 = legs[i, J2]
        q1 = j1 * pdd0 + c * tdd0 - hs * td * td
        q2 = c * pdd0 + j2 * tdd0 + hs * pd * pd
        if gx != 0.0 or gy != 0.0:
            q1 -= legs[i, G1] * (-e1y * gx + e1x * gy)
            q2 -= legs[i, G2] * (-e2y * gx + e2x * gy)
        for a in range(3):
            h[a] += ja[i, a] * q1 + jt[a] * q2
            for b in range(3):
                m_r[a, b] += (ja[i, a] * (j1 * ja[i, b] + c * jt[b])
                              + jt[a] * (c * ja[i, b] + j2 * jt[b]))
    return m_r, h, ja, bad


@njit(cache=True, inline="always", error_model="numpy")
def cholesky3(m):
    """The Cholesky factor L of a symmetric positive definite 3 x 3 M = L L^T, as its six entries
    ``(l00, l10, l20, l11, l21, l22)``."""
    l00 = math.sqrt(m[0, 0])
    l10 = m[1, 0] / l00
    l20 = m[2, 0] / l00
    l11 = math.sqrt(m[1, 1] - l10 * l10)
    l21 = (m[2, 1] - l20 * l10) / l11
    l22 = math.sqrt(m[2, 2] - l20 * l20 - l21 * l21)
    return l00, l10, l20, l11, l21, l22


@njit(cache=True, inline="always", error_model="numpy")
def cholesky3_solve(l00, l10, l20, l11, l21, l22, r0, r1, r2):
    """``x`` of L L^T x = r for the factor of :func:`cholesky3` (forward, then back substitution)."""
    z0 = r0 / l00
    z1 = (r1 - l10 * z0) / l11
    z2 = (r2 - l20 * z0 - l21 * z1) / l22
    x2 = z2 / l22
    x1 = (z1 - l21 * x2) / l11
    x0 = (z0 - l10 * x1 - l20 * x2) / l00
    return x0, x1, x2


@njit(cache=True, error_model="numpy")
def solve3(m, rhs):
    """Solve M X = rhs for a symmetric positive definite 3 x 3 M (Cholesky), rhs (3, k)."""
    l00, l10, l20, l11, l21, l22 = cholesky3(m)
    k = rhs.shape[1]
    out = np.empty((3, k))
    for j in range(k):
        out[0, j], out[1, j], out[2, j] = cholesky3_solve(l00, l10, l20, l11, l21, l22,
                                                          rhs[0, j], rhs[1, j], rhs[2, j])
    return out


#: Status of :func:`dynamics_packed` for a non-finite pose / velocity, or one of another length
#: (a leg out of reach gives its index, >= 0; -1 is success).
NONFINITE_POSE, NONFINITE_VELOCITY, POSE_LENGTH, VELOCITY_LENGTH = -2, -3, -4, -5

_VECTOR = types.Array(types.float64, 1, "C")
_VECTOR_RO = types.Array(types.float64, 1, "C", readonly=True)
_LEGS_RO = types.Array(types.float64, 2, "C", readonly=True)
#: The only argument types :func:`dynamics_packed` takes (float64, C order; ``model`` as
#: :func:`pack_model` gives it; ``out`` writeable): anything else is a ``TypeError`` of the
#: dispatcher, so the type check of the inputs costs nothing.
DYNAMICS_SIGNATURES = [types.int64(_VECTOR, _VECTOR, _LEGS_RO, _VECTOR),
                       types.int64(_VECTOR_RO, _VECTOR_RO, _LEGS_RO, _VECTOR)]


def pack_model(legs: np.ndarray, plat: np.ndarray) -> np.ndarray:
    """``legs`` (n, NCOL) and ``plat`` (5,) in one read-only (n + 1, NCOL) array, ``plat`` in the
    last row (zeros after it): the one model argument of :func:`dynamics_packed` (one argument
    less to pass per call).

    Parameters
    ----------
    legs : numpy.ndarray, shape (n, NCOL)
    plat : numpy.ndarray, shape (5,)

    Returns
    -------
    numpy.ndarray, shape (n + 1, NCOL)
    """
    model = np.zeros((legs.shape[0] + 1, NCOL))
    model[:-1] = legs
    model[-1, :plat.shape[0]] = plat
    model.flags.writeable = False
    return model


@njit(DYNAMICS_SIGNATURES, cache=True, error_model="numpy")
def dynamics_packed(pose, vel, model, out):
    """``status``; ``B = M_r^-1 J_a^T`` and ``f = M_r^-1 h`` of y'' = -f + B u written into ``out``.

    ``model`` is :func:`pack_model` of ``legs`` and ``plat``; ``out`` has 3 n + 3 entries (the
    caller allocates it: handing a new array out of compiled code costs more than the whole
    computation).

    ``out[:3 n]`` is B (3, n) row by row and ``out[3 n:]`` is f (3,): the columns of
    ``M_r^-1 [h, J_a^T]``, solved with one Cholesky factor of ``M_r`` (:func:`cholesky3`). The
    inputs are checked here, where it costs nothing: ``status`` is -1 (success), the index of
    the first leg out of reach, or :data:`POSE_LENGTH`, :data:`VELOCITY_LENGTH`,
    :data:`NONFINITE_POSE`, :data:`NONFINITE_VELOCITY` (checked first; ``out`` untouched).
    """
    n = model.shape[0] - 1
    legs = model[:n]
    plat = model[n]
    if len(pose) != 3:
        return POSE_LENGTH
    if len(vel) != 3:
        return VELOCITY_LENGTH
    for a in range(3):
        if not math.isfinite(pose[a]):
            return NONFINITE_POSE
    for a in range(3):
        if not math.isfinite(vel[a]):
            return NONFINITE_VELOCITY
    m_r, h, ja, bad = reduced_terms(pose, vel, legs, plat)
    l00, l10, l20, l11, l21, l22 = cholesky3(m_r)
    out[3 * n], out[3 * n + 1], out[3 * n + 2] = cholesky3_solve(l00, l10, l20, l11, l21, l22,
                                                                 h[0], h[1], h[2])
    for i in range(n):
        out[i], out[n + i], out[2 * n + i] = cholesky3_solve(l00, l10, l20, l11, l21, l22,
                                                             ja[i, 0], ja[i, 1], ja[i, 2])
    return bad


@njit(cache=True, error_model="numpy")
def acceleration(pose, vel, u, legs, plat):
    """(y'', bad_leg) with y'' = M_r^-1 (J_a^T u - h)."""
    m_r, h, ja, bad = reduced_terms(pose, vel, legs, plat)
    rhs = np.empty((3, 1))
    for a in range(3):
        acc = -h[a]
        for i in range(legs.shape[0]):
            acc += ja[i, a] * u[i]
        rhs[a, 0] = acc
    return solve3(m_r, rhs)[:, 0].copy(), bad


@njit(cache=True, error_model="numpy")
def rk4_reduced(pose, vel, u, dt, substeps, legs, plat):
    """Integrate y'' = M_r^-1 (J_a^T u - h) over ``substeps`` classical RK4 steps of ``dt``.

    u is held constant (zero-order hold). Returns (pose, vel, bad_leg); bad_leg >= 0 if any stage
    left the workspace.
    """
    y = pose.copy()
    v = vel.copy()
    worst = -1
    for _ in range(substeps):
        a1, b1 = acceleration(y, v, u, legs, plat)
        y2 = y + 0.5 * dt * v
        v2 = v + 0.5 * dt * a1
        a2, b2 = acceleration(y2, v2, u, legs, plat)
        y3 = y + 0.5 * dt * v2
        v3 = v + 0.5 * dt * a2
        a3, b3 = acceleration(y3, v3, u, legs, plat)
        y4 = y + dt * v3
        v4 = v + dt * a3
        a4, b4 = acceleration(y4, v4, u, legs, plat)
        y = y + dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
        v = v + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        for b in (b1, b2, b3, b4):
            if b >= 0 and worst < 0:
                worst = b
    return y, v, worst

