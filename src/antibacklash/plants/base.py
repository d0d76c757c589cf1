"""What every plant shares: the interface the closed loop drives (docs/design.md, section 7).

A plant holds the robot's physical state and advances it over one control period with the drive
torques ``u`` held constant (zero-order hold)::

    plant.reset(pose, velocity)
    pose, velocity = plant.step(u, period)
    row = plant.record()                 # what the simulator logs per period (may be empty)
    figures = plant.metrics(log, t)      # the plant's own figures of a run (may be empty)

Every plant is built the same way, from the robot and its settings dataclass (``Plant.Settings``),
given as keyword arguments or as a scenario table::

    RigidPlant(robot, max_step=2e-4)
    BacklashPlant.from_dict(robot, {"play_arcmin": 5.0}, path="plant")
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from .. import schema as sch
from ..errors import ArgumentError, ConfigError
from ..robot import ParallelRobot

#: The most integration sub-steps a plant takes per control period.
MAX_SUBSTEPS = 10_000


class PlantSettings(sch.Settings):
    """Settings of a plant (fields declared by each plant's subclass)."""

    of = "plant"


class Plant(ABC):
    """Common interface and state of all plants.

    Parameters
    ----------
    robot : ParallelRobot
        The physical robot (may differ from the controller's model): any robot of the
        interface :class:`~antibacklash.robot.ParallelRobot`.
    settings : Plant.Settings, optional
        The plant's settings; or give them as keyword arguments (``**params``), not both.
    """

    #: The plant's name in scenario files (``[plant] type``) and summaries.
    name: ClassVar[str] = "plant"
    #: The settings dataclass of this plant.
    Settings: ClassVar[type[PlantSettings]] = PlantSettings

    def __init__(self, robot: ParallelRobot, settings: PlantSettings | None = None, /, **params):
        settings = self.Settings.given(settings, params, type(self).__name__)
        self.settings = settings
        self.robot = robot
        self.pose = np.zeros(robot.m)
        self.velocity = np.zeros(robot.m)

    @classmethod
    def from_dict(cls, robot: ParallelRobot, table: Mapping | None, *, path: str = "plant",
                  error: type[ConfigError] = ConfigError, ignore=("type",)) -> Plant:
        """The plant of a scenario table (``[plant]`` without ``type``); errors name ``path.key``.

        Parameters
        ----------
        robot : Robot
            The plant's robot.
        table : mapping or None
            The plant's settings (``[plant.<type>]``).
        path : str
            Key path named in errors.
        error : type
            The error type raised for a bad key.
        ignore : tuple of str
            Keys of ``table`` that are not settings.

        Returns
        -------
        Plant
        """
        settings = cls.Settings.from_dict(table, path=path, error=error, ignore=ignore)
        try:
            return cls(robot, settings)
        except ConfigError as exc:
            raise exc.within(path, error) from None

    # ------------------------------------------------------------------------------ the loop
    #: The step of a plant whose step follows a rule of its own (BacklashPlant's), s.
    _max_step: float = 5e-4

    @property
    def max_step(self) -> float:
        """Largest integration sub-step, s: the ``max_step`` setting where a plant has one (its
        property), else the plant's own rule."""
        return self._max_step

    def substeps(self, period: float) -> int:
        """Number of integration sub-steps of at most ``max_step`` per control period (at most
        :data:`MAX_SUBSTEPS`: a ``ConfigError`` naming ``max_step`` beyond).

        Parameters
        ----------
        period : float
            Control period, s.

        Returns
        -------
        int
        """
        if not period > 0:
            raise ArgumentError(f"period: expected a period > 0 s, got {period!r}")
        ratio = period / self.max_step if self.max_step > 0 else math.inf
        if not ratio <= MAX_SUBSTEPS:
            raise ConfigError("max_step", f"a step >= period / {MAX_SUBSTEPS}", self.max_step,
                              message=f"{self.max_step:.3g} s would take more than "
                                      f"{MAX_SUBSTEPS} integration steps per {period:g} s period")
        return max(1, math.ceil(ratio - 1e-9))

    def reset(self, pose, velocity=None) -> None:
        """Place the robot at ``pose`` (m, m, rad) with platform velocity ``velocity``.

        Parameters
        ----------
        pose : array_like, shape (m,)
            m and rad.
        velocity : array_like, shape (m,), optional
            m/s and rad/s (default at rest).
        """
        self.robot.check_reach(pose)  # raises UnreachablePoseError naming the leg
        self.pose = np.array(pose, dtype=float)
        self.velocity = (np.zeros(self.robot.m) if velocity is None
                         else np.array(velocity, dtype=float))

    @abstractmethod
    def step(self, u, period: float) -> tuple[np.ndarray, np.ndarray]:
        """Advance one period with torques ``u`` (N m) held; returns (pose, velocity).

        Parameters
        ----------
        u : array_like, shape (n,)
            Drive torques, N m, held over the period.
        period : float
            s.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The pose and velocity at the end of the period.
        """

    def measured(self) -> tuple[np.ndarray, np.ndarray]:
        """The pose and velocity the controller receives (before sensor noise): the platform's
        own state here; a plant with other sensors overrides it.

        Returns
        -------
        tuple of numpy.ndarray
            Pose ``[x, y, psi]`` (m, m, rad) and velocity (m/s, m/s, rad/s).
        """
        return self.pose.copy(), self.velocity.copy()

    def torques(self, u) -> np.ndarray:
        """``u`` as a float array of one finite torque per drive (N m), checked.

        Parameters
        ----------
        u : array_like
            Drive torques, N m.

        Returns
        -------
        numpy.ndarray, shape (n,)

        Raises
        ------
        ArgumentError
            A wrong length or a non-finite torque.
        """
        u = np.asarray(u, dtype=float)
        if u.shape != (self.robot.n,):
            raise ArgumentError(f"u: expected {self.robot.n} drive torques, got shape {u.shape}")
        if not np.isfinite(u).all():
            raise ArgumentError(f"u: expected finite drive torques, got {u}")
        return u

    def drive_velocity(self) -> np.ndarray:
        """Drive (motor-side link 1) angular velocities phi', rad/s.

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        return self.robot.drive_velocity(self.pose, self.velocity)

    def record(self) -> dict[str, np.ndarray]:
        """What the simulator stores per control period beyond the platform state (none here).

        Returns
        -------
        dict of str to numpy.ndarray
        """
        return {}

    def metrics(self, log: Mapping, t) -> dict:
        """The plant's own figures of a run from its ``record`` rows (none here); ``t`` is the
        time of each row since the plant's :meth:`reset` (a settling rest included), s.

        Parameters
        ----------
        log : mapping
            The rows of :meth:`record`, stacked per key.
        t : array_like
            Times of the rows since :meth:`reset`, s.

        Returns
        -------
        dict
            Metric name -> value (plain types).
        """
        return {}

    def parameters(self) -> dict:
        """The plant's type and settings (plain types), for summaries.

        Returns
        -------
        dict
        """
        return {"type": self.name, **self.settings.to_dict()}
