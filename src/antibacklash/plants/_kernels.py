"""Compiled kernels of the gear-backlash plant (:class:`~antibacklash.plants.BacklashPlant`).

The link side is the reduced robot model of :mod:`antibacklash.robot.kernels` (link-only
inertia); these functions add the motor side, the contact law of each gear and the event-located
RK4 step over one control period (docs/design.md, section 7).

Per-drive gear parameters are packed in ``gear`` (n, NGCOL): half play alpha (rad), contact
stiffness k (N m/rad), damping c (N m s/rad), motor inertia J_m (kg m^2), motor viscous friction
(N m s/rad), and 1.0 where the drive uses the dead-zone law (model "deadzone", or c = 0 or
alpha = 0 where both laws coincide). The integrated state is x = [pose (3), velocity (3), motor
angles (n), motor velocities (n), link angles phi (n)]: phi is integrated along (phi' = J_a y') so
that a derivative costs one reduced_terms call, and reset to the closed-form phi(y) at the end of
every step; per drive also the contact mode (0 apart, +1 / -1 on the positive / negative flank),
the last flank touched and, for the physical law while apart, the shaft twist s = delta - b.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..errors import UnreachablePoseError
from ..robot.kernels import jacobians, leg_kinematics, reduced_terms, solve3

GA, GK, GC, GJM, GFM, GDZ = range(6)
NGCOL = 6
#: Event tolerance in rad: a switching function above it at the end of a step means the gear left
#: its mode during the step (the change is then located).
BL_TOL = 1e-13
#: A gear is switched without time passing only when its switching function exceeds this (rad):
#: more than the error of a located switch (dense output, O(h^4)), so a located switch is never
#: undone at once by that error.
BL_TOL_SWITCH = 1e-9


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
def bl_dense_g(t, h, x0, f0, x1, f1, i, q, mode_i, gear, s0_i):
    """Switching function q of gear i at t in [0, 1] of a step of length h (cubic Hermite).

    The state along the step is the cubic Hermite interpolant of (x0, f0, x1, f1), the dense
    output of the RK4 step; delta = theta_m - phi from it, delta' = theta_m' - phi' from its
    derivative; the free twist s = s0 exp(-k t h / c) is exact.
    """
    n = gear.shape[0]
    o = x0.shape[0] - 3 * n  # 2 m: the pose and velocity (6 for the planar task)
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
    a = o + i
    w = o + n + i
    p = o + 2 * n + i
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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
    n = gear.shape[0]
    m = x.shape[0]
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


@njit(cache=True, error_model="numpy")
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


# ------------------------------------------------------------ the gear model of motor sensing
@njit(cache=True)
def inverse_inertia(pose, legs, plat, jm):
    """``(W, bad_leg)``: ``W = diag(1 / J_m) + J_a M_r^-1 J_a^T`` (n, n) at ``pose`` (link-side
    ``M_r``), the inverse inertia the gears see; ``bad_leg >= 0`` where the pose is out of
    reach (``W`` then undefined)."""
    n = jm.shape[0]
    w = np.zeros((n, n))
    m_r, _, ja, bad = reduced_terms(pose, np.zeros(3), legs, plat)
    if bad >= 0:
        return w, bad
    x = solve3(m_r, np.ascontiguousarray(ja.T))  # M_r^-1 J_a^T (3, n)
    for i in range(n):
        for j in range(n):
            w[i, j] = ja[i, 0] * x[0, j] + ja[i, 1] * x[1, j] + ja[i, 2] * x[2, j]
        w[i, i] += 1.0 / jm[i]
    return w, bad


@njit(cache=True)
def _model_acceleration(d, dv, v, w, gear, out):
    """``d'' = (v - f_m d') / J_m - W tau(d, d')`` of :func:`gear_model_period` into ``out``."""
    n = d.shape[0]
    tau = np.empty(n)
    for i in range(n):
        a, k, c = gear[i, GA], gear[i, GK], gear[i, GC]
        if d[i] > a:
            tau[i] = max(0.0, k * (d[i] - a) + c * dv[i])
        elif d[i] < -a:
            tau[i] = min(0.0, k * (d[i] + a) + c * dv[i])
        else:
            tau[i] = 0.0
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += w[i, j] * tau[j]
        out[i] = (v[i] - gear[i, GFM] * dv[i]) / gear[i, GJM] - s


@njit(cache=True)
def gear_model_period(d, dv, v, w, gear, period, steps):
    """Advance the gears' model over one period in place: deflections ``d`` (rad) and their
    rates ``dv`` (rad/s), ``d'' = (v - f_m d') / J_m - W tau(d, d')`` with ``v`` (N m) held,
    ``W`` (n, n) the inverse inertia the gears see (:func:`inverse_inertia`) and ``tau`` the
    dead-zone contact law whose pulling part is cut off (``tau = max(0, k (d - alpha) + c d')``
    beyond ``+alpha``, the mirror beyond ``-alpha``, 0 inside the play); ``steps`` RK4 steps."""
    n = d.shape[0]
    h = period / steps
    k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    dt, vt = np.empty(n), np.empty(n)
    for _ in range(steps):
        _model_acceleration(d, dv, v, w, gear, k1)
        for i in range(n):
            dt[i] = d[i] + 0.5 * h * dv[i]
            vt[i] = dv[i] + 0.5 * h * k1[i]
        _model_acceleration(dt, vt, v, w, gear, k2)
        for i in range(n):
            dt[i] = d[i] + 0.5 * h * (dv[i] + 0.5 * h * k1[i])
            vt[i] = dv[i] + 0.5 * h * k2[i]
        _model_acceleration(dt, vt, v, w, gear, k3)
        for i in range(n):
            dt[i] = d[i] + h * (dv[i] + 0.5 * h * k2[i])
            vt[i] = dv[i] + h * k3[i]
        _model_acceleration(dt, vt, v, w, gear, k4)
        for i in range(n):
            d[i] += h * dv[i] + h * h / 6.0 * (k1[i] + k2[i] + k3[i])
            dv[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


# ------------------------------------------------- the same period for any robot (NumPy)
# A robot without a compiled form (``robot.packed() is None``) runs the very code of
# bl_period, bl_trial and bl_rk4 as Python functions (their ``py_func``), with the two
# robot-specific pieces, bl_deriv and bl_relative, replaced by the NumPy forms below on the
# robot's interface; ``legs`` is then the link-side robot and ``plat`` unused. The state is
# x = [y (m), y' (m), theta_m (n), theta_m' (n), q_a (n)], q_a the drive positions.

def generic_relative(x, robot, delta, ddelta):
    """:func:`bl_relative` of any robot: delta = theta_m - q_a(y), delta' = theta_m' - J_a y'
    (in place; the integrated drive positions reset to ``robot.drive_positions``); bad leg."""
    n, m = delta.shape[0], x.shape[0] - 3 * delta.shape[0]
    d = m // 2
    try:
        q = robot.drive_positions(x[0:d])
        ja = robot.actuator_jacobian(x[0:d])
    except UnreachablePoseError as exc:
        return exc.leg if exc.leg is not None else 0
    x[m + 2 * n:m + 3 * n] = q
    delta[:] = x[m:m + n] - q
    ddelta[:] = x[m + n:m + 2 * n] - ja @ x[d:m]
    return -1


def gear_torques(mode, gear, d, dd):
    """:func:`bl_torque` of every gear at once (NumPy, the same arithmetic), N m or N (n,)."""
    k, c, a, dz = gear[:, GK], gear[:, GC], gear[:, GA], gear[:, GDZ]
    tp = k * (d - a) + c * dd
    tn = k * (d + a) + c * dd
    tp = np.where((dz == 0.0) & (tp < 0.0), 0.0, tp)
    tn = np.where((dz == 0.0) & (tn > 0.0), 0.0, tn)
    return np.where(mode > 0, tp, np.where(mode < 0, tn, 0.0))


def generic_deriv(x, mode, u, gear, robot, plat, dx):
    """:func:`bl_deriv` of any robot (NumPy): link side y'' = B tau - f of the link-side robot,
    motor side J_m theta_m'' = u - tau - f_m theta_m' (in place); bad leg."""
    n = gear.shape[0]
    m = x.shape[0] - 3 * n
    d = m // 2
    pose, vel = x[0:d], x[d:m]
    try:
        f, b = robot.dynamics(pose, vel)
        ja = robot.actuator_jacobian(pose)
    except UnreachablePoseError as exc:
        dx[:] = 0.0
        return exc.leg if exc.leg is not None else 0
    om = x[m + n:m + 2 * n]
    qd = ja @ vel
    tau = gear_torques(mode, gear, x[m:m + n] - x[m + 2 * n:m + 3 * n], om - qd)
    dx[m + 2 * n:m + 3 * n] = qd
    dx[m:m + n] = om
    dx[m + n:m + 2 * n] = (u - tau - gear[:, GFM] * om) / gear[:, GJM]
    dx[0:d] = vel
    dx[d:m] = b @ tau - f
    return -1


def _python(kernel, **replace):
    """The Python code of a compiled kernel with some of the functions it calls replaced."""
    import types

    return types.FunctionType(kernel.py_func.__code__, {**globals(), **replace},
                              kernel.__name__ + "_generic")


generic_rk4 = _python(bl_rk4, bl_deriv=generic_deriv)
generic_trial = _python(bl_trial, bl_rk4=generic_rk4, bl_relative=generic_relative)
#: :func:`bl_period` for any robot: ``legs`` is the link-side robot, ``plat`` None.
generic_period = _python(bl_period, bl_trial=generic_trial, bl_relative=generic_relative,
                         bl_deriv=generic_deriv)
