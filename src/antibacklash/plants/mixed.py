"""The mixed plant: the Lagrange equations of mixed type as an index-1 DAE (docs/design.md, 7).

An independent formulation of the same robot in the dependent coordinates
s = [phi, theta, x, y, psi], for cross-checks of the reduced model.
"""

from __future__ import annotations

import dataclasses
from typing import cast

import numpy as np

from .. import schema as sch
from ..errors import ConfigError, UnreachablePoseError
from ..robot import Robot
from .base import Plant, PlantSettings


def _baumgarte(value, key: str) -> tuple[float, float]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ConfigError(key, "two rates (a, b) >= 0, 1/s", value)
    return cast(tuple[float, float],
                tuple(sch.number(v, sch.join(key, i), nonnegative=True) for i, v in enumerate(value)))


@dataclasses.dataclass(frozen=True, eq=False)
class MixedSettings(PlantSettings):
    """Settings of :class:`MixedPlant`."""

    of = "mixed plant"
    max_step: float = sch.setting(2.5e-4, sch.positive, "largest RK4 sub-step, s")
    baumgarte: tuple = sch.setting((20.0, 20.0), _baumgarte,
                                   "Baumgarte rates (a, b) of Phi'' + 2a Phi' + b^2 Phi = 0, 1/s")


class MixedPlant(Plant):
    """The mixed-form DAE  M s'' = g + Phi_s^T lambda + T u,  Phi(s) = 0.

    Integrated by RK4 on (s, s') with the constraint acceleration replaced by the Baumgarte form
    Phi'' + 2 a Phi' + b^2 Phi = 0, then projected back onto Phi = 0, Phi_s s' = 0 at the end of
    each period (Gauss-Newton on s, least-norm velocity correction).
    """

    name = "mixed"
    Settings = MixedSettings
    settings: MixedSettings
    robot: Robot

    def __init__(self, robot, settings: MixedSettings | None = None, /, **params):
        if not isinstance(robot, Robot):
            raise ConfigError("plant", "a robot with a mixed form",
                              message=f"the mixed plant integrates the n-RRR's mixed form; "
                                      f"{getattr(robot, 'name', 'this robot')} has none (use "
                                      f"the rigid or the backlash plant)")
        super().__init__(robot, settings, **params)
        self.s: np.ndarray | None = None
        self.sd: np.ndarray | None = None

    @property
    def max_step(self) -> float:
        """Largest RK4 sub-step, s (the ``max_step`` setting)."""
        return self.settings.max_step

    @property
    def baumgarte(self) -> tuple:
        """Baumgarte rates ``(a, b)``, 1/s (the ``baumgarte`` setting)."""
        return self.settings.baumgarte

    def reset(self, pose, velocity=(0.0, 0.0, 0.0)) -> None:
        super().reset(pose, velocity)
        self.s = self.robot.coordinates(self.pose)
        self.sd = self.robot.velocity_map(self.pose) @ self.velocity

    def _rates(self, s, sd, u):
        sdd, _ = self.robot.mixed_acceleration(s, sd, u, baumgarte=self.settings.baumgarte)
        return sd, sdd

    def step(self, u, period: float):
        u = self.torques(u)
        k = self.substeps(period)
        dt = period / k
        s, sd = self.s, self.sd
        for _ in range(k):
            k1 = self._rates(s, sd, u)
            k2 = self._rates(s + 0.5 * dt * k1[0], sd + 0.5 * dt * k1[1], u)
            k3 = self._rates(s + 0.5 * dt * k2[0], sd + 0.5 * dt * k2[1], u)
            k4 = self._rates(s + dt * k3[0], sd + dt * k3[1], u)
            s = s + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            sd = sd + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        s, sd = self.project(s, sd)
        if not (np.isfinite(s).all() and np.isfinite(sd).all()):
            raise UnreachablePoseError(s[-3:], None, "the plant left the workspace")
        self.s, self.sd = s, sd
        n = self.robot.n
        self.pose, self.velocity = s[2 * n:].copy(), sd[2 * n:].copy()
        return self.pose.copy(), self.velocity.copy()

    def project(self, s, sd, tol: float = 1e-13, max_iter: int = 5):
        """Coordinate projection onto the constraint manifold (minimum-norm corrections).

        Parameters
        ----------
        s : numpy.ndarray
            Mixed coordinates.
        sd : numpy.ndarray
            Their velocities.
        tol : float
            Constraint tolerance, m.
        max_iter : int
            Gauss-Newton iterations at most.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``s`` and ``sd`` on the constraint manifold.
        """
        r = self.robot
        for _ in range(max_iter):
            phi = r.constraints(s)
            if np.max(np.abs(phi)) < tol:
                break
            s = s - np.linalg.lstsq(r.constraint_jacobian(s), phi, rcond=None)[0]
        jac = r.constraint_jacobian(s)
        sd = sd - np.linalg.lstsq(jac, jac @ sd, rcond=None)[0]
        return s, sd

    def drive_velocity(self) -> np.ndarray:
        assert self.sd is not None, "reset() sets the state"
        return self.sd[: self.robot.n].copy()
