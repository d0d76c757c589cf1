"""Plants: what "reality" is in a simulation (DESIGN.md section 7).

A plant holds the robot's physical state and advances it over one control period with the drive
torques ``u`` held constant (zero-order hold)::

    plant.reset(pose, velocity)
    pose, velocity = plant.step(u, period)

* :class:`RigidPlant` integrates the reduced model y'' = -f + B u with fixed-step RK4 sub-steps
  (compiled, the fast default);
* :class:`MixedPlant` integrates the Lagrange equations of mixed type in the dependent coordinates
  s = [phi, theta, x, y, psi] as an index-1 DAE with Baumgarte stabilisation and a coordinate
  projection after each period: an independent formulation for cross-checks.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from . import _kernels as kn
from .errors import UnreachablePoseError
from .robot import Robot


class Plant(ABC):
    """Common interface of all plants.

    Parameters
    ----------
    robot : Robot
        The physical robot (may differ from the controller's model).
    max_step : float
        Largest integration sub-step, s; a period is split into ceil(period / max_step) equal steps.
    """

    name = "plant"

    def __init__(self, robot: Robot, max_step: float):
        if not max_step > 0:
            raise ValueError(f"max_step: expected a step > 0 s, got {max_step!r}")
        self.robot = robot
        self.max_step = float(max_step)
        self.pose = np.zeros(3)
        self.velocity = np.zeros(3)

    def substeps(self, period: float) -> int:
        """Number of integration sub-steps per control period."""
        if not period > 0:
            raise ValueError(f"period: expected a period > 0 s, got {period!r}")
        return max(1, math.ceil(period / self.max_step - 1e-9))

    def reset(self, pose, velocity=(0.0, 0.0, 0.0)) -> None:
        """Place the robot at ``pose`` (m, m, rad) with platform velocity ``velocity``."""
        self.robot.inverse_kinematics(pose)  # raises UnreachablePoseError naming the leg
        self.pose = np.array(pose, dtype=float)
        self.velocity = np.array(velocity, dtype=float)

    @abstractmethod
    def step(self, u, period: float) -> tuple[np.ndarray, np.ndarray]:
        """Advance one period with torques ``u`` (N m) held; returns (pose, velocity)."""

    def drive_velocity(self) -> np.ndarray:
        """Drive (motor-side link 1) angular velocities phi', rad/s."""
        return self.robot.drive_velocity(self.pose, self.velocity)


class RigidPlant(Plant):
    """The rigid reduced model integrated by classical RK4 (default sub-step 0.5 ms).

    With the default step the kinetic energy of free motion is conserved to better than 1e-6
    relative over 1 s (the energy test), and a 1 ms control period costs two RK4 steps.
    """

    name = "rigid"

    def __init__(self, robot: Robot, max_step: float = 5e-4):
        super().__init__(robot, max_step)

    def step(self, u, period: float):
        u = np.asarray(u, dtype=float)
        if u.shape != (self.robot.n,):
            raise ValueError(f"u: expected {self.robot.n} drive torques, got shape {u.shape}")
        k = self.substeps(period)
        pose, vel, bad = kn.rk4_reduced(self.pose, self.velocity, u, period / k, k,
                                        self.robot._legs, self.robot._plat)
        if bad >= 0 or not (np.isfinite(pose).all() and np.isfinite(vel).all()):
            raise UnreachablePoseError(pose, bad if bad >= 0 else None,
                                       "the plant left the workspace")
        self.pose, self.velocity = pose, vel
        return pose.copy(), vel.copy()


class MixedPlant(Plant):
    """The mixed-form DAE  M s'' = g + Phi_s^T lambda + T u,  Phi(s) = 0.

    Integrated by RK4 on (s, s') with the constraint acceleration replaced by the Baumgarte form
    Phi'' + 2 a Phi' + b^2 Phi = 0, then projected back onto Phi = 0, Phi_s s' = 0 at the end of
    each period (Gauss-Newton on s, least-norm velocity correction).
    """

    name = "mixed"

    def __init__(self, robot: Robot, max_step: float = 2.5e-4, baumgarte=(20.0, 20.0)):
        super().__init__(robot, max_step)
        self.baumgarte = tuple(float(v) for v in baumgarte)
        self.s = None
        self.sd = None

    def reset(self, pose, velocity=(0.0, 0.0, 0.0)) -> None:
        super().reset(pose, velocity)
        self.s = self.robot.coordinates(self.pose)
        self.sd = self.robot.velocity_map(self.pose) @ self.velocity

    def _rates(self, s, sd, u):
        sdd, _ = self.robot.mixed_acceleration(s, sd, u, baumgarte=self.baumgarte)
        return sd, sdd

    def step(self, u, period: float):
        u = np.asarray(u, dtype=float)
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
        """Coordinate projection onto the constraint manifold (minimum-norm corrections)."""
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
        return self.sd[: self.robot.n].copy()


#: The rigid-body plants by their scenario name (``[plant] type``).
PLANTS = {"rigid": RigidPlant, "mixed": MixedPlant}
