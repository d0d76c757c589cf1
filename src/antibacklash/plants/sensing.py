r"""Motor-side sensing of the backlash plant: encoders and compensations (docs/design.md, 7).

What the controller of a :class:`~antibacklash.plants.BacklashPlant` measures (``sensing``):

``"platform"`` (default): the platform pose and velocity themselves.
``"motor"``: as a real robot of this kind measures, the pose computed by forward kinematics
(Gauss-Newton over all n drives, :meth:`Robot.forward_kinematics`, started from the previous
measurement) from the motor angles ``theta_m``, quantised to ``encoder_arcmin``
(``round(theta_m / q) q``) when given, and the velocity ``lstsq(J_a, theta_m')`` at that pose
(the motor velocities, exact): :class:`MotorEncoders`. The play is invisible to the encoders and
becomes a position error.

Compensations (``compensation``, one :class:`Compensation` class each, chosen by name from
:data:`COMPENSATIONS`) remove an estimate of the motor-to-link offset from the motor angles (and
velocities) before the forward kinematics. With the gears held on one flank the offset is
constant and known, ``theta_m - phi = alpha s_i`` plus the elastic twist ``tau / k``, ``s_i``
the flank, which is the sign of the torque:

* ``"none"`` (:class:`NoCompensation`): nothing removed;
* ``"flank"`` (:class:`FlankCompensation`): ``alpha sign(u_i)`` (``u`` the torque applied last;
  nothing before the first step);
* ``"flank-twist"`` (:class:`FlankTwistCompensation`): also the static twist ``u_i / k``;
* ``"gear-model"`` (:class:`GearModelCompensation`): the deflections ``d`` (play and twist) of a
  model of the gears driven by the applied torques, with the robot linearised at the measured
  pose (the velocity terms left out),

  .. math:: d'' = J_m^{-1} (u - f_m \varphi') - J_m^{-1} f_m d' - W \tau(d, d'),
      \qquad W = J_m^{-1} + J_a M_r^{-1} J_a^T

  (``W`` the inverse inertia the gears see, as in :func:`~antibacklash.plants.contact_rate`, at
  the pose measured last; ``tau`` the dead-zone law with its pulling part cut off; diagonal
  ``J_m``, ``f_m``), started as the plant starts (every gear centred in its play; a real drive
  establishes its start by an engagement move) and advanced each period by RK4 at twice the
  plant's sub-steps (the compiled ``gear_model_period`` of the plants' kernels); the rates ``d'``
  are removed from the motor velocities too, so that the controller receives the link-side
  velocity, not the motors' oscillation against their gears.

The static offsets miss two things the model has: the take-up of the play at the start (the
first measurement, before any torque, has no flank to remove, and until the play is taken up the
flank of the torque is the wrong one) and the ringing of the 250 Hz motor-gear mode that each
torque step of the time law sets off (which the static twist ``u / k`` misses and the motor
velocity carries at full amplitude). Like the offsets, the model assumes that the gears stay on
their flanks once there (antibacklash): an impact of a gear crossing its play is outside it. The
simulation's results keep the true platform pose.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from . import _kernels as kn

if TYPE_CHECKING:
    from ..robot import Robot
    from .gear import DerivedGears

__all__ = ["ARCMIN", "COMPENSATIONS", "SENSING", "Compensation", "FlankCompensation",
           "FlankTwistCompensation", "GearModelCompensation", "MotorEncoders", "NoCompensation",
           "compensation"]

#: One arc minute in rad.
ARCMIN = math.pi / (180.0 * 60.0)
#: What the controller measures (``sensing``).
SENSING = ("platform", "motor")


class Compensation(ABC):
    """The motor-to-link offset that motor sensing removes (one subclass per ``compensation``).

    The plant calls :meth:`reset` on its reset, :meth:`before_step` at the start of every
    period with the torques it applies, and the encoders call :meth:`remove` on each
    measurement.

    Parameters
    ----------
    robot : Robot
        The plant's robot.
    gears : DerivedGears
        The plant's per-drive gear quantities.
    """

    #: The ``compensation`` setting that selects this class.
    name: ClassVar[str]

    def __init__(self, robot: Robot, gears: DerivedGears):
        self.robot = robot
        self.gears = gears

    def reset(self) -> None:  # noqa: B027 (a hook: nothing to reset by default)
        """Back to the start state (no torque applied yet, gears centred)."""

    def before_step(self, u: np.ndarray, period: float,  # noqa: B027 (a hook)
                    substeps: int, motor_velocity: np.ndarray, sensed: np.ndarray) -> None:
        """Take note of the torques ``u`` (N m, checked) applied over the next ``period`` (s).

        Parameters
        ----------
        u : numpy.ndarray, shape (n,)
            Drive torques, N m.
        period : float
            s.
        substeps : int
            The plant's integration sub-steps in the period.
        motor_velocity : numpy.ndarray, shape (n,)
            Motor velocities at the start of the period, rad/s.
        sensed : numpy.ndarray, shape (m,)
            The pose measured last (m, m, rad).
        """

    @abstractmethod
    def remove(self, theta: np.ndarray, omega: np.ndarray) -> None:
        """Remove the offset from motor angles ``theta`` (rad) and velocities ``omega`` (rad/s),
        in place.

        Parameters
        ----------
        theta : numpy.ndarray, shape (n,)
            Motor angles (quantised), rad.
        omega : numpy.ndarray, shape (n,)
            Motor velocities, rad/s.
        """


class NoCompensation(Compensation):
    """``"none"``: the motor angles as they are."""

    name = "none"

    def remove(self, theta: np.ndarray, omega: np.ndarray) -> None:
        pass


class FlankCompensation(Compensation):
    """``"flank"``: ``theta -= alpha sign(u)``, ``u`` the torque applied last (0 before the first
    step: nothing removed)."""

    name = "flank"

    def __init__(self, robot: Robot, gears: DerivedGears):
        super().__init__(robot, gears)
        self.u = np.zeros(robot.n)

    def reset(self) -> None:
        self.u[:] = 0.0

    def before_step(self, u, period, substeps, motor_velocity, sensed) -> None:
        self.u = u.copy()

    def remove(self, theta: np.ndarray, omega: np.ndarray) -> None:
        theta -= self.gears.alpha * np.sign(self.u)


class FlankTwistCompensation(FlankCompensation):
    """``"flank-twist"``: ``theta -= alpha sign(u)``, then ``theta -= u / k`` (the static twist)."""

    name = "flank-twist"

    def remove(self, theta: np.ndarray, omega: np.ndarray) -> None:
        super().remove(theta, omega)
        theta -= self.u / self.gears.stiffness


class GearModelCompensation(Compensation):
    """``"gear-model"``: the deflections ``d`` and rates ``d'`` of the gears' model (module text),
    removed from the angles and the velocities.

    Attributes
    ----------
    state : numpy.ndarray, shape (2n,)
        ``[d, d']`` (rad, rad/s), advanced in place each period.
    """

    name = "gear-model"

    def __init__(self, robot: Robot, gears: DerivedGears):
        super().__init__(robot, gears)
        self.state = np.zeros(2 * robot.n)

    def reset(self) -> None:
        self.state[:] = 0.0

    def before_step(self, u, period, substeps, motor_velocity, sensed) -> None:
        """One period of the model (``W`` at the pose measured last), driven by ``u`` less the
        motor friction on the link-side velocity (the motor velocities less the deflection
        rates), RK4 at ``2 substeps``.

        Parameters
        ----------
        u : numpy.ndarray, shape (n,)
            Drive torques, N m.
        period : float
            s.
        substeps : int
            The plant's integration sub-steps in the period.
        motor_velocity : numpy.ndarray, shape (n,)
            Motor velocities at the start of the period, rad/s.
        sensed : numpy.ndarray, shape (m,)
            The pose measured last (m, m, rad), where ``W`` is evaluated.
        """
        n, g = self.robot.n, self.gears
        if g.legs is not None:
            w, bad = kn.inverse_inertia(sensed, g.legs, g.plat, g.motor_inertia)
            if bad >= 0:
                raise self.robot.unreachable_error(sensed, bad)
        else:  # W = diag(1 / J_m) + J_a M_r^-1 J_a^T of the link side, from its (f, B)
            assert g.link is not None  # set by DerivedGears.of
            _, b = g.link.dynamics(sensed, np.zeros(len(sensed)))
            w = g.link.actuator_jacobian(sensed) @ b + np.diag(1.0 / g.motor_inertia)
        v = u - g.motor_friction * (motor_velocity - self.state[n:])
        kn.gear_model_period(self.state[:n], self.state[n:], v, w, g.table, float(period),
                             2 * substeps)

    def remove(self, theta: np.ndarray, omega: np.ndarray) -> None:
        n = self.robot.n
        theta -= self.state[:n]
        omega -= self.state[n:]


#: Every compensation by its ``compensation`` setting, in the order the settings list them.
COMPENSATIONS: dict[str, type[Compensation]] = {
    cls.name: cls for cls in (NoCompensation, FlankCompensation, FlankTwistCompensation,
                              GearModelCompensation)}


def compensation(name: str, robot: Robot, gears: DerivedGears) -> Compensation:
    """The :class:`Compensation` of a ``compensation`` setting (a key of :data:`COMPENSATIONS`).

    Parameters
    ----------
    name : str
        ``"none"``, ``"flank"``, ``"flank-twist"`` or ``"gear-model"``.
    robot : Robot
    gears : DerivedGears

    Returns
    -------
    Compensation
    """
    return COMPENSATIONS[name](robot, gears)


class MotorEncoders:
    """What ``"motor"`` sensing measures: the forward kinematics of the motor angles.

    Parameters
    ----------
    robot : Robot
        The plant's robot.
    resolution : float or None
        Encoder resolution at the gear output, rad (None: exact).
    compensation : Compensation
        The offset removed before the forward kinematics.

    Attributes
    ----------
    sensed : numpy.ndarray, shape (m,)
        The pose measured last (the start of the next forward kinematics), m and rad.
    """

    def __init__(self, robot: Robot, resolution: float | None, compensation: Compensation):
        self.robot = robot
        self.resolution = resolution
        self.compensation = compensation
        self.sensed = np.array(robot.home, dtype=float)

    def reset(self, pose: np.ndarray) -> None:
        """Start at ``pose`` (the plant's reset pose; its compensation reset too).

        Parameters
        ----------
        pose : numpy.ndarray, shape (m,)
            m and rad.
        """
        self.sensed = pose.copy()
        self.compensation.reset()

    def measure(self, theta: np.ndarray, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The pose ``FK(round(theta / q) q - offset)`` and the velocity ``lstsq(J_a, omega -
        offset rate)`` at that pose.

        Parameters
        ----------
        theta : numpy.ndarray, shape (n,)
            Motor angles reflected to the output, rad (not modified).
        omega : numpy.ndarray, shape (n,)
            Motor velocities, rad/s (not modified).

        Returns
        -------
        tuple of numpy.ndarray
            Pose ``[x, y, psi]`` (m, m, rad) and velocity (m/s, m/s, rad/s).
        """
        theta = theta.copy()
        if self.resolution is not None:
            theta = np.round(theta / self.resolution) * self.resolution
        omega = omega.copy()
        self.compensation.remove(theta, omega)
        pose = self.robot.forward_kinematics(theta, guess=self.sensed)
        self.sensed = pose
        ja = self.robot.actuator_jacobian(pose)
        velocity = np.linalg.lstsq(ja, omega, rcond=None)[0]
        return pose.copy(), velocity
