r"""How fast a drive may unload toward its bound so that a compliant gear stays engaged
(docs/design.md, section 12).

A drive with a sign requirement ``s_i u_i >= r_i`` pushes its gear on one flank. The gear is a
spring of contact stiffness ``k`` (N m/rad) between the motor inertia ``J_m`` (kg m^2, at the
output) and the link; with the link side heavier than the motor (a parallel robot's platform
and legs against one rotor) the transmitted torque ``tau`` follows the command ``u`` as

.. math:: \ddot\tau + 2 \zeta \omega_0 \dot\tau + \omega_0^2 \tau = \omega_0^2 u,
          \qquad \omega_0 = \sqrt{k / J_m},

with the link locked (a finite link inertia only raises the frequency and lowers the
amplitude). A command that starts to ramp toward zero at ``rho`` lets ``tau`` lag above it and
swing about it with amplitude ``rho / omega_0``; when the ramp stops at the bound ``r`` the stop
starts a second swing of the same amplitude. After a ramp of duration ``t_1`` the two add to

.. math:: \tau - r = \frac{2 \rho}{\omega_0} \left|\sin\frac{\omega_0 t_1}{2}\right|
          \sin(\omega_0 t + \varphi)

(undamped), at most ``2 rho / omega_0`` (a ramp of half a period), and damping only shrinks it.
So ``tau`` keeps the flank's sign, for any ramp and any damping ``zeta >= 0``, when

.. math:: \rho \le \frac{\omega_0\, r}{2} = \frac{r}{2} \sqrt{k / J_m}.

(A ramp much longer than the decay time ``1 / (zeta omega_0)`` leaves only the second swing and
would allow twice that.) A command moving away from zero (loading) lets ``tau`` lag behind it
on the same side: starting from a steady flank it does not take the gear off, at any rate. The
play does not enter: the rule keeps the teeth from separating at all, so no gap is crossed,
whatever its width (the play only sets how long a crossing takes once the teeth separate). A
step toward zero by ``d`` from a level ``u`` swings ``tau`` down to ``u - 2 d``: steps must stay
below half the torque left.

:func:`engaged_unload_rate` is that bound per drive; the plan's smooth time-optimal law
(:func:`~.smooth.smooth_optimal_law`, ``unload_rate``) and the continuity method of the
controllers (``unload_rate`` of IDC and SMC with ``"optimal"``) take it.
"""

from __future__ import annotations

import numpy as np

from ..errors import ArgumentError

__all__ = ["engaged_unload_rate"]


def engaged_unload_rate(stiffness, motor_inertia, margin) -> np.ndarray:
    r"""The fastest unloading toward the bound that keeps a compliant gear on its flank:
    ``rho = (r / 2) sqrt(k / J_m)`` per drive (module text), N m/s.

    Parameters
    ----------
    stiffness : float or array_like
        Gear contact stiffness ``k``, N m/rad (> 0; per drive).
    motor_inertia : float or array_like
        Motor inertia at the gear output ``J_m``, kg m^2 (> 0; per drive).
    margin : float or array_like
        The requirement's margin ``r = |rl|``, N m (>= 0; per drive; 0: no requirement, rate 0).

    Returns
    -------
    numpy.ndarray
        ``rho`` per drive, N m/s.
    """
    k, jm, r = np.broadcast_arrays(np.asarray(stiffness, float), np.asarray(motor_inertia, float),
                                   np.abs(np.asarray(margin, float)))
    if np.any(~(k > 0)) or np.any(~(jm > 0)) or np.any(~np.isfinite(r)):
        raise ArgumentError(f"engaged_unload_rate: expected stiffness > 0 N m/rad, motor "
                            f"inertia > 0 kg m^2 and finite margins, got {stiffness!r}, "
                            f"{motor_inertia!r}, {margin!r}")
    return np.atleast_1d(0.5 * r * np.sqrt(k / jm)).astype(float)
