"""Compiled kernels of the reduced robot model (the one implementation of its physics).

The controllers evaluate the model every control period and the plants several times per period,
so the per-leg loops are compiled with Numba (``cache=True``: compiled once per machine). The
:class:`~antibacklash.robot.Robot` methods are thin wrappers around these functions; the mixed
(dependent-coordinate) form in :mod:`antibacklash.robot` is written independently in NumPy and
serves as the cross-check.

Leg parameters are packed in one array ``legs`` (n, NCOL) with the columns below; platform and
gravity in ``plat = [m, m, I, g_x, g_y]``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Column layout of the packed leg array.
BX, BY, AX, AY, L1, L2, ELBOW, J1, J2, H, G1, G2 = range(12)
NCOL = 12


@njit(cache=True, inline="always")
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


@njit(cache=True, inline="always")
def leg_rows(legs, i, e1x, e1y, e2x, e2y, rpx, rpy, sin_t):
    """Row i of J_a = d(phi)/dy and of J_theta = d(theta)/dy (6 scalars).

    phi' = e2 . v_P / (l1 sin(theta - phi)), theta' = -e1 . v_P / (l2 sin(theta - phi)),
    v_P = [x' - psi' (Rp)_y, y' + psi' (Rp)_x].
    """
    d1 = legs[i, L1] * sin_t
    d2 = -legs[i, L2] * sin_t
    return (e2x / d1, e2y / d1, (e2y * rpx - e2x * rpy) / d1,
            e1x / d2, e1y / d2, (e1y * rpx - e1x * rpy) / d2)


@njit(cache=True)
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


@njit(cache=True)
def jacobians(legs, e1, e2, rp, sin_t):
    """Rows of J_a = d(phi)/dy and J_theta = d(theta)/dy, each (n, 3), see :func:`leg_rows`."""
    n = legs.shape[0]
    ja = np.empty((n, 3))
    jt = np.empty((n, 3))
    for i in range(n):
        ja[i, 0], ja[i, 1], ja[i, 2], jt[i, 0], jt[i, 1], jt[i, 2] = leg_rows(
            legs, i, e1[i, 0], e1[i, 1], e2[i, 0], e2[i, 1], rp[i, 0], rp[i, 1], sin_t[i])
    return ja, jt


@njit(cache=True)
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


@njit(cache=True)
def solve3(m, rhs):
    """Solve M X = rhs for a symmetric positive definite 3 x 3 M (Cholesky), rhs (3, k)."""
    l00 = math.sqrt(m[0, 0])
    l10 = m[1, 0] / l00
    l20 = m[2, 0] / l00
    l11 = math.sqrt(m[1, 1] - l10 * l10)
    l21 = (m[2, 1] - l20 * l10) / l11
    l22 = math.sqrt(m[2, 2] - l20 * l20 - l21 * l21)
    k = rhs.shape[1]
    out = np.empty((3, k))
    for j in range(k):
        z0 = rhs[0, j] / l00
        z1 = (rhs[1, j] - l10 * z0) / l11
        z2 = (rhs[2, j] - l20 * z0 - l21 * z1) / l22
        x2 = z2 / l22
        x1 = (z1 - l21 * x2) / l11
        x0 = (z0 - l10 * x1 - l20 * x2) / l00
        out[0, j] = x0
        out[1, j] = x1
        out[2, j] = x2
    return out


@njit(cache=True)
def dynamics(pose, vel, legs, plat):
    """(f, B, bad_leg) of y'' = -f + B u: f = M_r^-1 h, B = M_r^-1 J_a^T."""
    m_r, h, ja, bad = reduced_terms(pose, vel, legs, plat)
    n = legs.shape[0]
    rhs = np.empty((3, n + 1))
    for a in range(3):
        rhs[a, 0] = h[a]
        for i in range(n):
            rhs[a, i + 1] = ja[i, a]
    sol = solve3(m_r, rhs)
    return sol[:, 0].copy(), sol[:, 1:].copy(), bad


@njit(cache=True)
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


@njit(cache=True)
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


# ------------------------------------------------------------------ gear backlash plant (issue 6)
# Per-drive gear parameters of :class:`antibacklash.backlash.BacklashPlant`, packed in ``gear``
# (n, NGCOL): half play alpha (rad), contact stiffness k (N m/rad), damping c (N m s/rad), motor
# inertia J_m (kg m^2), motor viscous friction (N m s/rad), and 1.0 where the drive uses the
# dead-zone law (model "deadzone", or c = 0 or alpha = 0 where both laws coincide).
# The integrated state is x = [pose (3), velocity (3), motor angles (n), motor velocities (n),
# link angles phi (n)]: phi is integrated along (phi' = J_a y') so that a derivative costs one
# reduced_terms call, and reset to the closed-form phi(y) at the end of every step; per drive
# also the contact mode (0 apart, +1 / -1 on the positive / negative flank), the last flank
# touched and, for the physical law while apart, the shaft twist s = delta - b.
GA, GK, GC, GJM, GFM, GDZ = range(6)
NGCOL = 6
#: Event tolerance in rad: a switching function above it at the end of a step means the gear left
#: its mode during the step (the change is then located).
BL_TOL = 1e-13
#: A gear is switched without time passing only when its switching function exceeds this (rad):
#: more than the error of a located switch (dense output, O(h^4)), so a located switch is never
#: undone at once by that error.
BL_TOL_SWITCH = 1e-9


@njit(cache=True)
def bl_torque(mode, dz, delta, ddelta, alpha, k, c):
    """Transmitted torque of one gear (N m) in contact mode ``mode`` at delta, delta'.

    Apart: 0. On the +1 flank: k (delta - alpha) + c delta', clipped at 0 for the physical law
    (Nordin et al.: the backlash state leaves the flank instead of pulling); -1 flank likewise.
    """
    if mode == 0:
        return 0.0
    if mode > 0:
        t = k * (delta - alpha) + c * ddelta
        if dz == 0.0 and t < 0.0:
            t = 0.0
    else:
        t = k * (delta + alpha) + c * ddelta
        if dz == 0.0 and t > 0.0:
            t = 0.0
    return t


@njit(cache=True)
def bl_relative(x, legs, delta, ddelta):
    """delta = theta_m - phi and delta' = theta_m' - J_a y' at state x (in place); bad_leg.

    Also resets the integrated link angles in x to the closed-form phi(y).
    """
    n = legs.shape[0]
    bad, phi, theta, e1, e2, rp, sin_t = leg_kinematics(x[0:3], legs)
    ja, jt = jacobians(legs, e1, e2, rp, sin_t)
    for i in range(n):
        x[6 + 2 * n + i] = phi[i]
        delta[i] = x[6 + i] - phi[i]
        ddelta[i] = x[6 + n + i] - (ja[i, 0] * x[3] + ja[i, 1] * x[4] + ja[i, 2] * x[5])
    return bad


@njit(cache=True)
def bl_deriv(x, mode, u, gear, legs, plat, dx):
    """dx/dt of the backlash plant with the contact modes held (in place); bad_leg.

    Link side y'' = M_r^-1 (J_a^T tau - h) with link-only inertia (``legs``), motor side
    J_m theta_m'' = u - tau - f_m theta_m'.
    """
    n = legs.shape[0]
    m_r, h, ja, bad = reduced_terms(x[0:3], x[3:6], legs, plat)
    rhs = np.empty((3, 1))
    for a in range(3):
        rhs[a, 0] = -h[a]
    for i in range(n):
        om = x[6 + n + i]
        phid = ja[i, 0] * x[3] + ja[i, 1] * x[4] + ja[i, 2] * x[5]
        d = x[6 + i] - x[6 + 2 * n + i]
        dd = om - phid
        tau = bl_torque(mode[i], gear[i, GDZ], d, dd, gear[i, GA], gear[i, GK], gear[i, GC])
        dx[6 + 2 * n + i] = phid
        dx[6 + i] = om
        dx[6 + n + i] = (u[i] - tau - gear[i, GFM] * om) / gear[i, GJM]
        for a in range(3):
            rhs[a, 0] += ja[i, a] * tau
    acc = solve3(m_r, rhs)
    for a in range(3):
        dx[a] = x[3 + a]
        dx[3 + a] = acc[a, 0]
    return bad


@njit(cache=True)
def bl_rk4(x0, mode, u, h, gear, legs, plat, x1, k1, k2, k3, k4, tmp):
    """One classical RK4 step of length h from x0 into x1 (modes held); bad_leg."""
    m = x0.shape[0]
    bad = bl_deriv(x0, mode, u, gear, legs, plat, k1)
    for j in range(m):
        tmp[j] = x0[j] + 0.5 * h * k1[j]
    b = bl_deriv(tmp, mode, u, gear, legs, plat, k2)
    if bad < 0:
        bad = b
    for j in range(m):
        tmp[j] = x0[j] + 0.5 * h * k2[j]
    b = bl_deriv(tmp, mode, u, gear, legs, plat, k3)
    if bad < 0:
        bad = b
    for j in range(m):
        tmp[j] = x0[j] + h * k3[j]
    b = bl_deriv(tmp, mode, u, gear, legs, plat, k4)
    if bad < 0:
        bad = b
    for j in range(m):
        x1[j] = x0[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return bad


@njit(cache=True)
def bl_switching(mode, dz, delta, ddelta, s, alpha, k, c):
    """Switching functions (rad) of one gear: (g_pos, g_neg, g_off).

    Apart: g_pos = b - alpha (reaching the +1 flank), g_neg = -alpha - b, with the backlash
    position b = delta (dead-zone law) or delta - s (physical law). On a flank: g_off > 0 when the
    gear leaves it (dead zone: |delta| < alpha; physical: the torque would change sign).
    Functions that do not apply are -inf.
    """
    if mode == 0:
        b = delta if dz != 0.0 else delta - s
        return b - alpha, -alpha - b, -np.inf
    if dz != 0.0:
        if mode > 0:
            return -np.inf, -np.inf, alpha - delta
        return -np.inf, -np.inf, delta + alpha
    if mode > 0:
        return -np.inf, -np.inf, -(delta - alpha + c / k * ddelta)
    return -np.inf, -np.inf, delta + alpha + c / k * ddelta


@njit(cache=True)
def bl_switch(i, target, mode, last, s, crossings, delta, gear):
    """Put gear i into contact mode ``target``; count a move from one flank to the other."""
    if target == 0:
        if gear[i, GDZ] != 0.0 and gear[i, GA] == 0.0:
            target = -mode[i]  # no play: the two flanks touch, the law is the same
        else:
            if gear[i, GDZ] == 0.0:
                s[i] = delta[i] - mode[i] * gear[i, GA]  # twist at separation, b at the flank
            mode[i] = 0
            return
    mode[i] = target
    if last[i] == -target:
        crossings[i] += 1
    last[i] = target


@njit(cache=True)
def bl_dense_g(t, h, x0, f0, x1, f1, i, q, mode_i, gear, s0_i):
    """Switching function q of gear i at t in [0, 1] of a step of length h (cubic Hermite).

    The state along the step is the cubic Hermite interpolant of (x0, f0, x1, f1), the dense
    output of the RK4 step; delta = theta_m - phi from it, delta' = theta_m' - phi' from its
    derivative; the free twist s = s0 exp(-k t h / c) is exact.
    """
    n = gear.shape[0]
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + t
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    d00 = 6.0 * t2 - 6.0 * t
    d10 = 3.0 * t2 - 4.0 * t + 1.0
    d01 = -6.0 * t2 + 6.0 * t
    d11 = 3.0 * t2 - 2.0 * t
    a = 6 + i
    w = 6 + n + i
    p = 6 + 2 * n + i
    th = h00 * x0[a] + h10 * h * f0[a] + h01 * x1[a] + h11 * h * f1[a]
    ph = h00 * x0[p] + h10 * h * f0[p] + h01 * x1[p] + h11 * h * f1[p]
    om = h00 * x0[w] + h10 * h * f0[w] + h01 * x1[w] + h11 * h * f1[w]
    phd = (d00 * x0[p] + d01 * x1[p]) / h + d10 * f0[p] + d11 * f1[p]
    dz = gear[i, GDZ]
    s = s0_i
    if mode_i == 0 and dz == 0.0:
        s = s0_i * math.exp(-gear[i, GK] / gear[i, GC] * t * h)
    gp, gn, go = bl_switching(mode_i, dz, th - ph, om - phd, s, gear[i, GA], gear[i, GK],
                              gear[i, GC])
    if q == 0:
        return gp
    if q == 1:
        return gn
    return go


@njit(cache=True)
def bl_dense_root(h, x0, f0, x1, f1, i, q, mode_i, gear, s0_i, g_start, g_end, clear):
    """Earliest t in [0, 1] where switching function q of gear i rises above 0 (dense output).

    ``clear``: g_start < 0 < g_end, Illinois on [0, 1]. Otherwise the function starts on its
    boundary (just after the opposite switch): 16 samples find where it dips below and comes
    back; no dip means the switch is due at once (t = 0).
    """
    lo = 0.0
    glo = g_start
    hi = 1.0
    ghi = g_end
    if not clear:
        dipped = False
        found = False
        for k in range(1, 17):
            tk = k / 16.0
            gk = g_end if k == 16 else bl_dense_g(tk, h, x0, f0, x1, f1, i, q, mode_i, gear,
                                                  s0_i)
            if gk < -BL_TOL:
                dipped = True
                lo = tk
                glo = gk
            elif gk > BL_TOL:
                if not dipped:
                    return 0.0
                hi = tk
                ghi = gk
                found = True
                break
        if not found:
            return 0.0 if not dipped else 1.0
    side = 0
    for _ in range(60):
        tm = (lo * ghi - hi * glo) / (ghi - glo)
        gm = bl_dense_g(tm, h, x0, f0, x1, f1, i, q, mode_i, gear, s0_i)
        if gm > 0.0:
            hi = tm
            ghi = gm
            if side == 1:
                glo *= 0.5
            side = 1
        else:
            lo = tm
            glo = gm
            if side == -1:
                ghi *= 0.5
            side = -1
        if abs(gm) < 1e-3 * BL_TOL:
            return tm
        if hi - lo < 1e-12:
            break
    return hi


@njit(cache=True)
def bl_trial(x, mode, u, h, gear, legs, plat, x1, f0, k2, k3, k4, tmp, d1, dd1, s, s1):
    """One trial RK4 step of length h from x into x1 with the contact modes held.

    Also evaluates the gear deflections d1, dd1 at x1 and relaxes the elastic twist s1 of gears
    that are apart (exact exponential decay with rate k / c). Returns bad_leg (-1: in reach).
    """
    b = bl_rk4(x, mode, u, h, gear, legs, plat, x1, f0, k2, k3, k4, tmp)
    if b < 0:
        b = bl_relative(x1, legs, d1, dd1)
    if b >= 0:
        return b
    for i in range(mode.shape[0]):
        if mode[i] == 0 and gear[i, GDZ] == 0.0:
            s1[i] = s[i] * math.exp(-gear[i, GK] / gear[i, GC] * h)
        else:
            s1[i] = s[i]
    return -1


@njit(cache=True)
def bl_period(x, s, mode, last, u, period, substeps, gear, legs, plat, max_events,
              crossings, apart, delta, ddelta, backlash, torque):
    """Advance the backlash plant over one control period (all sub-steps), in place.

    ``substeps`` RK4 steps of period / substeps with the contact modes held. When a trial step
    ends with a gear outside its mode, the change is located on the step's cubic Hermite dense
    output (Illinois root finding of the switching function; a function that starts on its own
    boundary, just after the opposite switch, is scanned for its dip first), the step is redone
    up to that time and the gear switched there: every change of contact is resolved far below
    the step size. After ``max_events`` located changes in one period the rest of the period
    switches at step ends only. Outputs for this period, per drive: ``crossings`` (moves from
    one flank to the other), ``apart`` (time with the teeth apart, s), ``delta``, ``ddelta``,
    ``backlash`` and ``torque`` at the end (see :func:`bl_outputs`). Returns (status, mode
    changes, RK4 steps): status -1 on success, a leg index >= 0 if the motion left the
    workspace, -2 if the mode logic made no progress.
    """
    n = legs.shape[0]
    m = 6 + 3 * n
    x1 = np.empty(m)
    f0 = np.empty(m)
    f1 = np.empty(m)
    k2 = np.empty(m)
    k3 = np.empty(m)
    k4 = np.empty(m)
    tmp = np.empty(m)
    d0 = np.empty(n)
    dd0 = np.empty(n)
    d1 = np.empty(n)
    dd1 = np.empty(n)
    s1 = np.empty(n)
    g0 = np.empty((n, 3))
    g1 = np.empty((n, 3))
    for i in range(n):
        crossings[i] = 0
        apart[i] = 0.0
    dt = period / substeps
    events = 0
    steps = 0
    bad = bl_relative(x, legs, d0, dd0)
    if bad >= 0:
        return bad, events, steps
    guard = 0
    for _ in range(substeps):
        remaining = dt
        while remaining > 1e-12 * dt:
            guard += 1
            if guard > 100 * substeps + 10 * max_events:
                return -2, events, steps
            # a gear already outside its mode switches at once (no time passes)
            switched = False
            for i in range(n):
                gp, gn, go = bl_switching(mode[i], gear[i, GDZ], d0[i], dd0[i], s[i],
                                          gear[i, GA], gear[i, GK], gear[i, GC])
                if gp > BL_TOL_SWITCH:
                    bl_switch(i, 1, mode, last, s, crossings, d0, gear)
                    switched = True
                elif gn > BL_TOL_SWITCH:
                    bl_switch(i, -1, mode, last, s, crossings, d0, gear)
                    switched = True
                elif go > BL_TOL_SWITCH:
                    bl_switch(i, 0, mode, last, s, crossings, d0, gear)
                    switched = True
                g0[i, 0] = gp
                g0[i, 1] = gn
                g0[i, 2] = go
            if switched:
                events += 1
                continue
            h = remaining
            b = bl_trial(x, mode, u, h, gear, legs, plat, x1, f0, k2, k3, k4, tmp, d1, dd1, s, s1)
            steps += 1
            if b >= 0:
                return b, events, steps
            jbest = -1
            kbest = -1
            if events < max_events:
                tbest = 2.0
                have_f1 = False
                for i in range(n):
                    gp, gn, go = bl_switching(mode[i], gear[i, GDZ], d1[i], dd1[i], s1[i],
                                              gear[i, GA], gear[i, GK], gear[i, GC])
                    g1[i, 0] = gp
                    g1[i, 1] = gn
                    g1[i, 2] = go
                    for q in range(3):
                        ge = g1[i, q]
                        if ge > BL_TOL:
                            if not have_f1:
                                b = bl_deriv(x1, mode, u, gear, legs, plat, f1)
                                have_f1 = True
                            gs = g0[i, q]
                            tq = bl_dense_root(h, x, f0, x1, f1, i, q, mode[i], gear, s[i], gs,
                                               ge, gs < -1e-6 * ge)
                            if tq < tbest:
                                tbest = tq
                                jbest = i
                                kbest = q
                if jbest >= 0:
                    target = 1 if kbest == 0 else (-1 if kbest == 1 else 0)
                    if tbest * h <= 1e-12 * dt:  # due at once
                        bl_switch(jbest, target, mode, last, s, crossings, d0, gear)
                        events += 1
                        continue
                    if tbest < 1.0:
                        h = tbest * h
                        b = bl_trial(x, mode, u, h, gear, legs, plat, x1, f0, k2, k3, k4, tmp,
                                     d1, dd1, s, s1)
                        steps += 1
                        if b >= 0:
                            return b, events, steps
            # accept the step of length h
            for j in range(m):
                x[j] = x1[j]
            for i in range(n):
                d0[i] = d1[i]
                dd0[i] = dd1[i]
                s[i] = s1[i]
                if mode[i] == 0:
                    apart[i] += h
            remaining -= h
            if jbest >= 0:  # the located switch happens here
                bl_switch(jbest, 1 if kbest == 0 else (-1 if kbest == 1 else 0),
                          mode, last, s, crossings, d0, gear)
                events += 1
    for i in range(n):
        delta[i] = d0[i]
        ddelta[i] = dd0[i]
    bl_outputs(mode, s, delta, ddelta, gear, backlash, torque)
    return -1, events, steps


@njit(cache=True)
def bl_outputs(mode, s, delta, ddelta, gear, backlash, torque):
    """Position in the play b and transmitted torque per drive at the current state (in place).

    b = delta - s apart and +-alpha on a flank (physical law), clip(delta, -alpha, alpha)
    (dead-zone law).
    """
    n = mode.shape[0]
    for i in range(n):
        a = gear[i, GA]
        if gear[i, GDZ] != 0.0:
            b = min(max(delta[i], -a), a)
        elif mode[i] == 0:
            b = delta[i] - s[i]
        else:
            b = mode[i] * a
        backlash[i] = b
        torque[i] = bl_torque(mode[i], gear[i, GDZ], delta[i], ddelta[i], a, gear[i, GK],
                              gear[i, GC])
