"""Discrete sliding mode control (paper eq. (4)-(8), DESIGN.md section 6)."""

from __future__ import annotations

import numpy as np

from ..allocation import Allocation, distribute
from .base import Controller
from .idc import DISTRIBUTION, _gain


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
    B, so the antibacklash term moves nothing).

    Parameters
    ----------
    lam : float or (3,) array
        Lambda of the sliding surface, 1/s (default 100).
    p : float or (3,) array
        Reaching rate P, 1/s (default 200).
    k : float or (3,) array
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
    METHODS = tuple(DISTRIBUTION)

    def __init__(self, model, lam=100.0, p=200.0, k=1e-6, phi=1e-5, psi_filter=0.0, *,
                 antibacklash="none", rl=None, lb=None, ub=None, unload_rate=None):
        super().__init__(model, antibacklash=antibacklash, rl=rl, lb=lb, ub=ub,
                         unload_rate=unload_rate)
        self.lam = _gain(lam, "lam")
        self.p = _gain(p, "p")
        self.k = _gain(k, "k")
        if not (np.isfinite(phi) and phi >= 0):
            raise ValueError(f"phi: expected a boundary layer >= 0, got {phi!r}")
        self.phi = float(phi)
        if not (np.isfinite(psi_filter) and psi_filter >= 0):
            raise ValueError(f"psi_filter: expected a time constant >= 0 s, got {psi_filter!r}")
        self.psi_filter = float(psi_filter)
        self._method = DISTRIBUTION[antibacklash]

    def reset(self, reference) -> None:
        super().reset(reference)
        d = self.period
        self._decay = np.exp(-self.p * d)                  # exp(-P delta)
        self._cbx = 0.5 * d * d * self.lam + d               # C B_X = diag(cbx) B
        self._prev = None  # (A(k-1), B_X(k-1) u(k-1)) as (pose part, velocity part) pairs
        self._psi = (np.zeros(3), np.zeros(3))  # filtered perturbation estimate (pose, velocity)
        self._alpha = d / (self.psi_filter + d)

    def _switch(self, s):
        if self.phi > 0:
            return np.maximum(-1.0, np.minimum(1.0, s / self.phi))  # sat(s / phi)
        return np.sign(s)

    def step(self, k, pose, velocity) -> Allocation:
        d = self.period
        f, b = self.model.dynamics(pose, velocity)
        # A(X(k)) in its pose and velocity halves
        a_y = pose + d * velocity - 0.5 * d * d * f
        a_v = velocity - d * f
        y_d, v_d, _ = self.desired(k)
        y_d1, v_d1, _ = self.desired(k + 1)
        s = self.lam * (pose - y_d) + (velocity - v_d)
        s_next = self._decay * s - self.k * self._switch(s)
        # C [A(k) + Psi(k) - X_d(k+1)], Psi(k) = Psi(k-1) = X(k) - A(k-1) - B_X(k-1) u(k-1)
        t_y = a_y - y_d1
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
        alloc = self.applied(distribute(self._cbx[:, None] * b, s_next - (self.lam * t_y + t_v),
                                        self.requirement(), self._method, self.lb, self.ub))
        bu = b @ alloc.u
        self._prev = (a_y, a_v, 0.5 * d * d * bu, d * bu)
        return alloc

    def describe(self) -> dict:
        return {**super().describe(), "lam": self.lam.tolist(), "p": self.p.tolist(),
                "k": self.k.tolist(), "phi": self.phi, "psi_filter": self.psi_filter}
