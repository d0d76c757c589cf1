"""Inverse dynamics control (paper eq. (1)-(3), DESIGN.md section 6)."""

from __future__ import annotations

import numpy as np

from ..allocation import Allocation, distribute
from .base import Controller

#: Antibacklash names of IDC/SMC and the distribution method behind each.
DISTRIBUTION = {"none": "min-norm", "paper": "paper", "optimal": "optimal"}


def _gain(value, name: str) -> np.ndarray:
    a = np.broadcast_to(np.asarray(value, dtype=float), (3,)).copy()
    if not (np.isfinite(a).all() and (a >= 0).all()):
        raise ValueError(f"{name}: expected a gain >= 0 or three of them (x, y, psi), got {value!r}")
    return a


class IDC(Controller):
    r"""Inverse dynamics control with torque distribution.

    The new input (eq. (3)) is the PD-corrected reference acceleration

        q = y_d'' + K_D (y_d' - y') + K_P (y_d - y),

    and the torques solve ``B(y) u = q + f(y, y')`` through
    :func:`~antibacklash.allocation.distribute`: minimum norm (``"none"``), the paper's five steps
    (``"paper"``) or the minimum-norm sign-keeping solution (``"optimal"``).

    Parameters
    ----------
    model : Robot
        The controller's model.
    kp : float or (3,) array
        Position gains K_P, 1/s^2 (default 1e4: 100 rad/s natural frequency).
    kd : float or (3,) array
        Velocity gains K_D, 1/s (default 200: critical damping with the default K_P).
    antibacklash, rl, lb, ub, unload_rate
        See :class:`~antibacklash.control.base.Controller`.
    """

    name = "idc"
    METHODS = tuple(DISTRIBUTION)

    def __init__(self, model, kp=1.0e4, kd=200.0, *, antibacklash="none", rl=None, lb=None, ub=None,
                 unload_rate=None):
        super().__init__(model, antibacklash=antibacklash, rl=rl, lb=lb, ub=ub,
                         unload_rate=unload_rate)
        self.kp = _gain(kp, "kp")
        self.kd = _gain(kd, "kd")
        self._method = DISTRIBUTION[antibacklash]

    def step(self, k, pose, velocity) -> Allocation:
        y_d, v_d, a_d = self.desired(k)
        f, b = self.model.dynamics(pose, velocity)
        q = a_d + self.kd * (v_d - velocity) + self.kp * (y_d - pose)
        return self.applied(distribute(b, q + f, self.requirement(), self._method, self.lb, self.ub))

    def describe(self) -> dict:
        return {**super().describe(), "kp": self.kp.tolist(), "kd": self.kd.tolist()}
