"""Inverse dynamics control (paper eq. (1)-(3), docs/design.md section 6)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import schema as sch
from ..allocation import Allocation
from .base import Controller, ControllerSettings, SettingField, gains, per_coordinate, pose_difference

#: Antibacklash names of IDC/SMC and the distribution method behind each.
DISTRIBUTION = {"none": "min-norm", "paper": "paper", "paper-literal": "paper-literal",
                "optimal": "optimal", "rate-qp": "rate-qp", "barrier": "barrier"}


@dataclasses.dataclass(frozen=True, eq=False)
class IDCSettings(ControllerSettings):
    """Settings of :class:`IDC`."""

    METHODS = tuple(DISTRIBUTION)
    of = "IDC"
    kp: np.ndarray = sch.setting(1.0e4, gains, "position gains K_P (x, y, psi), 1/s^2")
    kd: np.ndarray = sch.setting(200.0, gains, "velocity gains K_D (x, y, psi), 1/s")


class IDC(Controller):
    r"""Inverse dynamics control with torque distribution.

    The new input (eq. (3)) is the PD-corrected reference acceleration

        q = y_d'' + K_D (y_d' - y') + K_P (y_d - y),

    with, for the roll-pitch-yaw angles of a spatial task, the SO(3) error
    ``y_d - y = -E(rpy)^-1 R_d log(R_d^T R)`` in their place
    (:func:`~antibacklash.control.base.pose_difference`),

    and the torques solve ``B(y) u = q + f(y, y')`` through
    :func:`~antibacklash.allocation.distribute`: minimum norm (``"none"``), the paper's five steps
    (``"paper"``), the minimum-norm sign-keeping solution (``"optimal"``) or the continuous ones
    (``"rate-qp"``, ``"barrier"``, :mod:`antibacklash.allocation.continuity`).

    Parameters
    ----------
    model : Robot
        The controller's model.
    settings : IDCSettings, optional
        Or its fields as keyword arguments (below).
    bounds, rl, lb, ub
        See :class:`~antibacklash.control.base.Controller`.

    Other Parameters
    ----------------
    kp : float or (m,) array
        Position gains K_P per task coordinate, 1/s^2 (default 1e4: 100 rad/s natural
        frequency).
    kd : float or (m,) array
        Velocity gains K_D per task coordinate, 1/s (default 200: critical damping with the
        default K_P).
    antibacklash : str
        See :class:`~antibacklash.control.base.Controller`.
    unload_rate : float, optional
        See :class:`~antibacklash.control.base.Controller`.
    """

    name = "idc"
    Settings = IDCSettings
    settings: IDCSettings
    METHODS = IDCSettings.METHODS

    kp = SettingField()
    kd = SettingField()

    def __init__(self, model, settings: IDCSettings | None = None, /, *, bounds=None, rl=None,
                 lb=None, ub=None, **params):
        super().__init__(model, settings, bounds=bounds, rl=rl, lb=lb, ub=ub, **params)
        self.method = DISTRIBUTION[self.settings.antibacklash]
        task = model.task
        #: K_P and K_D, one per task coordinate.
        self.gains = (per_coordinate(self.settings.kp, task, "kp"),
                      per_coordinate(self.settings.kd, task, "kd"))

    def step(self, k, pose, velocity) -> Allocation:
        kp, kd = self.gains
        y_d, v_d, a_d = self.desired(k)
        f, b = self.model.dynamics(pose, velocity)
        if self.orientation is None:
            q = a_d + kd * (v_d - velocity) + kp * (y_d - pose)
        else:  # the orientation error on SO(3), in the rate space of the angles
            q = a_d + kd * (v_d - velocity) + kp * pose_difference(y_d, pose, self.orientation)
        return self.allocate(b, q + f)
