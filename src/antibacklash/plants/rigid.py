"""The rigid plant: the reduced model integrated by compiled RK4 (docs/design.md, section 7)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import schema as sch
from ..errors import UnreachablePoseError
from ..robot import kernels as kn
from .base import Plant, PlantSettings


@dataclasses.dataclass(frozen=True, eq=False)
class RigidSettings(PlantSettings):
    """Settings of :class:`RigidPlant`."""

    of = "rigid plant"
    max_step: float = sch.setting(5e-4, sch.positive, "largest RK4 sub-step, s")


class RigidPlant(Plant):
    """The rigid reduced model y'' = -f + B u integrated by classical RK4 (sub-step 0.5 ms).

    A control period is split into ceil(period / max_step) equal RK4 steps with ``u`` held. With
    the default step the kinetic energy of free motion is conserved to better than 1e-6 relative
    over 1 s (the energy test), and a 1 ms control period costs two RK4 steps.

    A robot with a compiled form (``robot.packed()``, the native n-RRR) is integrated by the
    compiled kernel; any other robot of the interface by the same RK4 in NumPy on
    ``robot.acceleration`` (:func:`rk4`).
    """

    name = "rigid"
    Settings = RigidSettings
    settings: RigidSettings

    def __init__(self, robot, settings: RigidSettings | None = None, /, **params):
        super().__init__(robot, settings, **params)
        packed = robot.packed()
        self._packed = packed is not None
        self._legs: np.ndarray | None = None
        self._plat: np.ndarray | None = None
        if packed is not None:
            self._legs, self._plat = packed

    @property
    def max_step(self) -> float:
        """Largest RK4 sub-step, s (the ``max_step`` setting)."""
        return self.settings.max_step

    def step(self, u, period: float):
        u = self.torques(u)
        k = self.substeps(period)
        if self._packed:
            pose, vel, bad = kn.rk4_reduced(self.pose, self.velocity, u, period / k, k,
                                            self._legs, self._plat)
        else:
            pose, vel, bad = rk4(self.robot, self.pose, self.velocity, u, period / k, k)
        if bad >= 0 or not (np.isfinite(pose).all() and np.isfinite(vel).all()):
            raise UnreachablePoseError(pose, bad if bad >= 0 else None,
                                       "the plant left the workspace",
                                       coordinates=tuple(c.name for c in self.robot.task))
        self.pose, self.velocity = pose, vel
        return pose.copy(), vel.copy()


def rk4(robot, pose, velocity, u, dt: float, substeps: int):
    """Integrate ``y'' = B u - f`` of any robot over ``substeps`` classical RK4 steps of ``dt``.

    The NumPy form of the compiled :func:`~antibacklash.robot.kernels.rk4_reduced` (the same
    stages, in the same order), on ``robot.acceleration``; ``u`` held (zero-order hold).

    Parameters
    ----------
    robot : ParallelRobot
        The robot.
    pose, velocity : numpy.ndarray, shape (m,)
        The state at the start, m, rad and m/s, rad/s.
    u : numpy.ndarray, shape (n,)
        Drive efforts, N m or N.
    dt : float
        RK4 step, s.
    substeps : int
        Steps.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, int)
        Pose and velocity at the end, and the leg (0-based) that failed to reach, -1 when none
        (the integration then stops at the step that failed).
    """
    y = np.array(pose, dtype=float)
    v = np.array(velocity, dtype=float)
    acc = robot.acceleration
    try:
        for _ in range(substeps):
            a1 = acc(y, v, u)
            y2 = y + 0.5 * dt * v
            v2 = v + 0.5 * dt * a1
            a2 = acc(y2, v2, u)
            y3 = y + 0.5 * dt * v2
            v3 = v + 0.5 * dt * a2
            a3 = acc(y3, v3, u)
            y4 = y + dt * v3
            v4 = v + dt * a3
            a4 = acc(y4, v4, u)
            y = y + dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
            v = v + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    except UnreachablePoseError as exc:
        return y, v, exc.leg if exc.leg is not None else 0
    return y, v, -1
