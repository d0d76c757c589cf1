"""Discrete sliding mode control (paper eq. (4)-(8), docs/design.md section 6)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import schema as sch
from ..allocation import Allocation
from .base import Controller, ControllerSettings, SettingField, gains, per_coordinate, pose_difference
from .idc import DISTRIBUTION


@dataclasses.dataclass(frozen=True, eq=False)
class SMCSettings(ControllerSettings):
    """Settings of :class:`SMC`."""

    METHODS = tuple(DISTRIBUTION)
    of = "SMC"
    lam: np.ndarray = sch.setting(100.0, gains, "Lambda of the sliding surface (x, y, psi), 1/s")
    p: np.ndarray = sch.setting(200.0, gains, "reaching rate P (x, y, psi), 1/s")
    k: np.ndarray = sch.setting(1e-6, gains, "switching gain K per step (x, y, psi), m/s, rad/s")
    phi: float = sch.setting(1e-5, sch.nonnegative, "boundary-layer width, m/s; 0: the sign of eq. (6)")
    psi_filter: float = sch.setting(0.0, sch.nonnegative,
                                    "time constant of the perturbation-estimate filter, s")


class SMC(Controller):
    r"""Discrete sliding mode control with perturbation estimate and torque distribution.

    Taylor discretisation of eq. (1) with state X = [y; y'] and period delta (eq. (4)):

        X(k+1) = A(X(k)) + B_X(X(k)) u(k),
        A(X) = [y + delta y' - delta^2/2 f;  y' - delta f],   B_X = [delta^2/2 B;  delta B].

    Sliding variable s(k) = C (X(k) - X_d(k)) with C = [Lambda I] (eq. (7)), reaching law
    (eq. (6)) s(k+1) = exp(-P delta) s(k) - K sat(s(k) / phi) (sat = sign when ``phi`` is 0),
    perturbation estimate (eq. (8)) Psi(k-1) = X(k) - A(k-1) - B_X(k-1) u(k-1), taken as Psi(k).
    The torque solves (eq. (5), (9))

        C B_X u = s(k+1) - C [A(k) + Psi(k) - X_d(k+1)]

    through :func:`~antibacklash.allocation.distribute` (C B_X is 3 x n and has the null space of
    B, so the antibacklash term moves nothing). For the roll-pitch-yaw angles of a spatial task
    the pose errors ``y - y_d(k)`` in s(k) and ``y - y_d(k+1)`` in ``A(k) - X_d(k+1)`` are the
    SO(3) error in the rate space of the angles
    (:func:`~antibacklash.control.base.pose_difference`), not differences of angles.

    Parameters
    ----------
    settings : SMCSettings, optional
        Or its fields as keyword arguments (below).

    Other Parameters
    ----------------
    lam : float or (m,) array
        Lambda of the sliding surface per task coordinate, 1/s (default 100).
    p : float or (m,) array
        Reaching rate P, 1/s (default 200).
    k : float or (m,) array
        Switching gain K, m/s (rad/s for psi) per step (default 1e-6).
    phi : float
        Boundary-layer width, m/s (default 1e-5); 0 gives the pure sign of eq. (6).
    psi_filter : float
        Time constant (s) of a first-order low-pass on the perturbation estimate (default 0: the
        paper's one-step estimate, eq. (8)). The one-step estimate also feeds back every fast
        unmodelled mode (a compliant gear at a few hundred hertz), which it then destabilises; a
        filter of a few control periods keeps the slow perturbations and drops those.
    """

    name = "smc"
    Settings = SMCSettings
    settings: SMCSettings
    METHODS = SMCSettings.METHODS

    lam = SettingField()
    p = SettingField()
    k = SettingField()
    phi = SettingField()
    psi_filter = SettingField()

    def __init__(self, model, settings: SMCSettings | None = None, /, *, bounds=None, rl=None,
                 lb=None, ub=None, **params):
        super().__init__(model, settings, bounds=bounds, rl=rl, lb=lb, ub=ub, **params)
        self.method = DISTRIBUTION[self.settings.antibacklash]
        st, task = self.settings, model.task
        #: Lambda, P and K, one per task coordinate.
        self.gains = (per_coordinate(st.lam, task, "lam"), per_coordinate(st.p, task, "p"),
                      per_coordinate(st.k, task, "k"))

    def reset(self, reference) -> None:
        super().reset(reference)
        st = self.settings
        lam, p, _ = self.gains
        d = self.period
        assert d is not None  # set by Controller.reset
        self._decay = np.exp(-p * d)                       # exp(-P delta)
        self._cbx = 0.5 * d * d * lam + d                    # C B_X = diag(cbx) B
        # (A(k-1), B_X(k-1) u(k-1)) as (pose part, velocity part) pairs
        self._prev: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        m = self.model.m
        self._psi = (np.zeros(m), np.zeros(m))  # filtered perturbation estimate (pose, velocity)
        self._alpha = d / (st.psi_filter + d)

    def _switch(self, s):
        phi = self.settings.phi
        if phi > 0:
            return np.maximum(-1.0, np.minimum(1.0, s / phi))  # sat(s / phi)
        return np.sign(s)

    def step(self, k, pose, velocity) -> Allocation:
        d = self.period
        assert d is not None, "reset() binds a reference before step()"
        lam, _, gain_k = self.gains
        f, b = self.model.dynamics(pose, velocity)
        # A(X(k)) in its pose and velocity halves
        a_y = pose + d * velocity - 0.5 * d * d * f
        a_v = velocity - d * f
        y_d, v_d, _ = self.desired(k)
        y_d1, v_d1, _ = self.desired(k + 1)
        rot = self.orientation
        if rot is None:
            s = lam * (pose - y_d) + (velocity - v_d)
        else:  # the orientation error on SO(3), in the rate space of the angles
            s = lam * -pose_difference(y_d, pose, rot) + (velocity - v_d)
        s_next = self._decay * s - gain_k * self._switch(s)
        # C [A(k) + Psi(k) - X_d(k+1)], Psi(k) = Psi(k-1) = X(k) - A(k-1) - B_X(k-1) u(k-1)
        if rot is None:
            t_y = a_y - y_d1
        else:  # A(k) - y_d(k+1) = (A(k) - y(k)) + (y(k) - y_d(k+1)), the latter on SO(3)
            t_y = (a_y - pose) - pose_difference(y_d1, pose, rot)
        t_v = a_v - v_d1
        if self._prev is not None:
            p_ay, p_av, p_by, p_bv = self._prev
            psi_y, psi_v = pose - p_ay - p_by, velocity - p_av - p_bv
            if self._alpha < 1.0:  # first-order low-pass, starting from Psi = 0
                a = self._alpha
                psi_y = self._psi[0] + a * (psi_y - self._psi[0])
                psi_v = self._psi[1] + a * (psi_v - self._psi[1])
            self._psi = (psi_y, psi_v)
            t_y = t_y + psi_y
            t_v = t_v + psi_v
        alloc = self.allocate(self._cbx[:, None] * b, s_next - (lam * t_y + t_v))
        bu = b @ alloc.u
        self._prev = (a_y, a_v, 0.5 * d * d * bu, d * bu)
        return alloc
