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
    """

    name = "rigid"
    Settings = RigidSettings
    settings: RigidSettings

    def __init__(self, robot, settings: RigidSettings | None = None, /, **params):
        super().__init__(robot, settings, **params)
        self._legs, self._plat = robot.packed()

    @property
    def max_step(self) -> float:
        """Largest RK4 sub-step, s (the ``max_step`` setting)."""
        return self.settings.max_step

    def step(self, u, period: float):
        u = self.torques(u)
        k = self.substeps(period)
        pose, vel, bad = kn.rk4_reduced(self.pose, self.velocity, u, period / k, k,
                                        self._legs, self._plat)
        if bad >= 0 or not (np.isfinite(pose).all() and np.isfinite(vel).all()):
            raise UnreachablePoseError(pose, bad if bad >= 0 else None,
                                       "the plant left the workspace")
        self.pose, self.velocity = pose, vel
        return pose.copy(), vel.copy()
