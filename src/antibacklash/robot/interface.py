"""The robot interface every parallel robot meets (docs/design.md, section 3).

Everything above the robot (allocation, control, plants, timing, simulation, studies, reporting)
needs of a robot only its reduced platform form

    y'' = B(y) u - f(y, y'),        B (m x n), f (m,),

its kinematics (drive positions from the pose and back, the actuator Jacobian, the null space of
``B``), its home pose and a few descriptive members. :class:`ParallelRobot` states that contract
as a :class:`typing.Protocol`: the native n-RRR :class:`~antibacklash.robot.Robot` meets it, and
so does any other robot (a Pinocchio model, an analytic test robot) that has these members.

The task coordinates ``y`` (m of them, 2 <= m <= 6) are named by :class:`Coordinate` (positions in
m, angles in rad); the drives (n of them, redundancy r = n - m) by :class:`Drive` (revolute: rad
and N m; prismatic: m and N). :data:`TASKS` names the usual task spaces.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["TASKS", "Coordinate", "Drive", "ParallelRobot", "angle_mask", "effort_unit",
           "effort_unit_of", "position_mask", "robot_document"]

_COORDINATE_KINDS = {"position": "m", "angle": "rad"}
_DRIVE_KINDS = {"revolute": ("rad", "N m"), "prismatic": ("m", "N")}


@dataclass(frozen=True)
class Coordinate:
    """One task coordinate of the platform.

    Attributes
    ----------
    name : str
        ``"x"``, ``"y"``, ``"z"``, ``"psi"``, ``"rx"``, ...
    kind : str
        ``"position"`` (m) or ``"angle"`` (rad).
    """

    name: str
    kind: str

    def __post_init__(self):
        if self.kind not in _COORDINATE_KINDS:
            raise ValueError(f"coordinate {self.name!r}: kind must be 'position' or 'angle', "
                             f"got {self.kind!r}")

    @property
    def unit(self) -> str:
        """SI unit of the coordinate: ``"m"`` for a position, ``"rad"`` for an angle."""
        return _COORDINATE_KINDS[self.kind]


@dataclass(frozen=True)
class Drive:
    """One actuated joint.

    Attributes
    ----------
    name : str
        ``"drive1"`` or the joint's name in its model (URDF).
    kind : str
        ``"revolute"`` (position in rad, effort in N m) or ``"prismatic"`` (m, N).
    """

    name: str
    kind: str

    def __post_init__(self):
        if self.kind not in _DRIVE_KINDS:
            raise ValueError(f"drive {self.name!r}: kind must be 'revolute' or 'prismatic', "
                             f"got {self.kind!r}")

    @property
    def unit(self) -> str:
        """SI unit of the drive position: ``"rad"`` (revolute) or ``"m"`` (prismatic)."""
        return _DRIVE_KINDS[self.kind][0]

    @property
    def effort_unit(self) -> str:
        """SI unit of the drive effort: ``"N m"`` (revolute) or ``"N"`` (prismatic)."""
        return _DRIVE_KINDS[self.kind][1]


def effort_unit(robot) -> str:
    """The unit of a robot's drive efforts, for tables and log lines: ``"N m"`` (revolute
    drives), ``"N"`` (prismatic drives) or ``"N m or N"`` (both); ``"N m"`` for a robot that
    names no drives. :mod:`antibacklash.robot.units` names the outputs by it.

    Parameters
    ----------
    robot : ParallelRobot
        The robot (its ``drives``).

    Returns
    -------
    str
    """
    return effort_unit_of(d.kind for d in getattr(robot, "drives", ()))


def effort_unit_of(kinds) -> str:
    """The effort unit of drives of the given kinds.

    Parameters
    ----------
    kinds : iterable of str
        ``"revolute"`` and/or ``"prismatic"``, one per drive (none: revolute).

    Returns
    -------
    str
        ``"N m"`` (revolute only), ``"N"`` (prismatic only) or ``"N m or N"`` (both).
    """
    found = frozenset(kinds) or frozenset({"revolute"})
    return {frozenset({"revolute"}): "N m", frozenset({"prismatic"}): "N"}.get(found, "N m or N")


_X, _Y, _Z = Coordinate("x", "position"), Coordinate("y", "position"), Coordinate("z", "position")

#: The usual task spaces by name: ``"planar"`` (x, y, psi), ``"planar-xy"`` (x, y),
#: ``"translation"`` (x, y, z) and ``"spatial"`` (x, y, z, rx, ry, rz).
TASKS: dict[str, tuple[Coordinate, ...]] = {
    "planar": (_X, _Y, Coordinate("psi", "angle")),
    "planar-xy": (_X, _Y),
    "translation": (_X, _Y, _Z),
    "spatial": (_X, _Y, _Z, Coordinate("rx", "angle"), Coordinate("ry", "angle"),
                Coordinate("rz", "angle")),
}


def position_mask(task) -> np.ndarray:
    """Boolean mask of the position coordinates of a task.

    Parameters
    ----------
    task : sequence of Coordinate
        The task coordinates (``robot.task``).

    Returns
    -------
    numpy.ndarray of bool, shape (m,)
        True where the coordinate is a position (m).
    """
    return np.array([c.kind == "position" for c in task], dtype=bool)


def angle_mask(task) -> np.ndarray:
    """Boolean mask of the angle coordinates of a task.

    Parameters
    ----------
    task : sequence of Coordinate
        The task coordinates (``robot.task``).

    Returns
    -------
    numpy.ndarray of bool, shape (m,)
        True where the coordinate is an angle (rad).
    """
    return np.array([c.kind == "angle" for c in task], dtype=bool)


def robot_document(robot) -> dict:
    """The robot as summaries write it: its parameters (``to_dict()``, the native n-RRR's
    schema) where it has them, else its :meth:`ParallelRobot.describe`.

    Parameters
    ----------
    robot : ParallelRobot

    Returns
    -------
    dict
        JSON-able.
    """
    to_dict = getattr(robot, "to_dict", None)
    return to_dict() if callable(to_dict) else robot.describe()


@runtime_checkable
class ParallelRobot(Protocol):
    """A redundantly actuated parallel robot as the toolkit sees it.

    The platform pose ``y`` has m task coordinates (:attr:`task`); n drives (:attr:`drives`) act
    on it with efforts ``u`` (N m for a revolute drive, N for a prismatic one); the reduced model
    is ``y'' = B(y) u - f(y, y')`` with ``B = M_r^-1 J_a^T`` (m x n, rank m away from
    singularities), the redundancy r = n - m >= 0. Units are SI throughout.

    Attributes
    ----------
    name : str
        The robot's name.
    task : tuple of Coordinate
        The m task coordinates, in the order of ``y``.
    drives : tuple of Drive
        The n drives, in the order of ``u``.
    m, n, redundancy : int
        Task dimension, drive count and r = n - m.
    home : numpy.ndarray, shape (m,)
        The home pose.
    drive_inertia : numpy.ndarray, shape (n,)
        Reflected rotor inertia of each drive (kg m^2 revolute, kg prismatic), may be 0; it is
        part of :meth:`dynamics` and absent from :meth:`link_side`.
    gravity : numpy.ndarray, shape (2,) or (3,)
        Gravity in the task frame, m/s^2.
    """

    name: str
    task: tuple[Coordinate, ...]
    drives: tuple[Drive, ...]
    home: np.ndarray
    drive_inertia: np.ndarray
    gravity: np.ndarray

    @property
    def m(self) -> int:
        """Task dimension (number of task coordinates)."""
        ...

    @property
    def n(self) -> int:
        """Number of drives."""
        ...

    @property
    def redundancy(self) -> int:
        """Degree of redundancy r = n - m."""
        ...

    def dynamics(self, pose, velocity) -> tuple[np.ndarray, np.ndarray]:
        """(f, B) of the reduced model y'' = B u - f (drive-side inertia included).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.
        velocity : array_like, shape (m,)
            Platform velocity, m/s and rad/s.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``f`` (m,) and ``B`` (m, n).
        """
        ...

    def acceleration(self, pose, velocity, u) -> np.ndarray:
        """Platform acceleration y'' = B u - f for drive efforts u.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.
        velocity : array_like, shape (m,)
            Platform velocity, m/s and rad/s.
        u : array_like, shape (n,)
            Drive efforts, N m or N.

        Returns
        -------
        numpy.ndarray, shape (m,)
            y'', m/s^2 and rad/s^2.
        """
        ...

    def link_side(self) -> ParallelRobot:
        """The same robot without the drive-side inertia (a plant that models the motor).

        Returns
        -------
        ParallelRobot
            The robot with :attr:`drive_inertia` zero.
        """
        ...

    def mass_matrix(self, pose) -> np.ndarray:
        """Reduced mass matrix M_r (m x m, symmetric positive definite).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.

        Returns
        -------
        numpy.ndarray, shape (m, m)
            M_r, kg / kg m^2.
        """
        ...

    def kinetic_energy(self, pose, velocity) -> float:
        """Kinetic energy T = 1/2 y'^T M_r y' (J).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.
        velocity : array_like, shape (m,)
            Platform velocity, m/s and rad/s.

        Returns
        -------
        float
            J.
        """
        ...

    def drive_positions(self, pose) -> np.ndarray:
        """Inverse kinematics of the drives: their positions at ``pose``.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.

        Returns
        -------
        numpy.ndarray, shape (n,)
            Drive positions, rad or m.

        Raises
        ------
        UnreachablePoseError
            Naming the leg, loop or joint that fails.
        """
        ...

    def actuator_jacobian(self, pose) -> np.ndarray:
        """J_a, (n, m): drive velocities = J_a y'.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.

        Returns
        -------
        numpy.ndarray, shape (n, m)
        """
        ...

    def drive_velocity(self, pose, velocity) -> np.ndarray:
        """Drive velocities J_a y' (rad/s or m/s).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.
        velocity : array_like, shape (m,)
            Platform velocity, m/s and rad/s.

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        ...

    def forward_kinematics(self, drives, guess=None) -> np.ndarray:
        """The pose from the drive positions (motor-side sensing).

        Parameters
        ----------
        drives : array_like, shape (n,)
            Drive positions, rad or m.
        guess : array_like, shape (m,), optional
            Start of the iteration (default the home pose).

        Returns
        -------
        numpy.ndarray, shape (m,)
            The pose.
        """
        ...

    def check_reach(self, pose) -> None:
        """Check that ``pose`` can be reached.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.

        Raises
        ------
        UnreachablePoseError
            Naming the leg, loop or joint that fails.
        """
        ...

    def null_space(self, pose) -> np.ndarray:
        """Orthonormal basis N of the null space of B (equivalently of J_a^T): B N = 0.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.

        Returns
        -------
        numpy.ndarray, shape (n, r)
        """
        ...

    def null_sign_pattern(self, pose, tol: float = 1e-9) -> np.ndarray | None:
        """Signs (+1/-1/0) of the null-space vector for r = 1, None otherwise.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.
        tol : float
            Components below it count as zero.

        Returns
        -------
        numpy.ndarray or None
        """
        ...

    def describe(self) -> dict:
        """A JSON-able summary: type, name, m, n, task names, drive kinds, source file.

        Returns
        -------
        dict
        """
        ...

    def segments(self, pose) -> list[np.ndarray]:
        """Polylines that draw the robot at ``pose`` (legs, platform), each (k, 2) or (k, 3), m.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Platform pose, m and rad.

        Returns
        -------
        list of numpy.ndarray
        """
        ...

    def packed(self, *, rotor_inertia: bool = True):
        """The compiled form of the robot for fast paths, or None.

        Only the native n-RRR has one (``(legs, plat)`` of :mod:`antibacklash.robot.kernels`);
        every other robot returns None and runs the generic NumPy paths.

        Parameters
        ----------
        rotor_inertia : bool
            Include the drive-side inertia.

        Returns
        -------
        object or None
        """
        ...
