"""Workspace of a robot: reachability, transmission and null-space sign pattern (psi fixed),
and the robot's properties at the home pose.

:func:`workspace_map` samples the workspace on a grid and :func:`robot_properties` gathers what
``antibacklash robot show`` prints (:mod:`antibacklash.reporting.workspace` draws and writes
them). The antibacklash ability of a once-redundant robot rests on the null-space vector n of
J_a^T (B n = 0): an internal torque u = y2 n moves nothing, and it can make every drive keep its
required sign only where the sign pattern of n stays the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..control import default_rl
from ..errors import ArgumentError, ConfigError, UnreachablePoseError
from ..robot import HOME, Robot

__all__ = ["RobotProperties", "WorkspaceMap", "plane_pose", "robot_properties",
           "transmission_measure", "workspace_map"]


def _native(robot) -> bool:
    """Whether ``robot`` is the n-RRR (its leg transmission and reach are known in closed form)."""
    return hasattr(robot, "transmission") and hasattr(robot, "leg_state")


def plane_pose(robot, x: float, y: float, psi: float = 0.0) -> np.ndarray:
    """The pose of ``robot`` with the platform at ``(x, y)`` (and orientation ``psi``, where the
    task has a ``psi`` coordinate), every other coordinate at the home pose.

    Parameters
    ----------
    robot : ParallelRobot
    x, y : float
        m.
    psi : float
        rad; must be 0 for a task without ``psi``.

    Returns
    -------
    numpy.ndarray, shape (m,)

    Raises
    ------
    ArgumentError
        A task without x and y, or a ``psi`` the task cannot take.
    """
    names = [c.name for c in robot.task]
    if "x" not in names or "y" not in names:
        raise ArgumentError(f"robot {robot.name!r}: its task ({', '.join(names)}) has no x and y; "
                            "the workspace map is over the platform's x and y")
    pose = np.array(robot.home, dtype=float)
    pose[names.index("x")], pose[names.index("y")] = x, y
    if "psi" in names:
        pose[names.index("psi")] = psi
    elif psi != 0.0:
        raise ArgumentError(f"psi: robot {robot.name!r} has no orientation psi (task "
                            f"{', '.join(names)}); map it at psi = 0")
    return pose


def transmission_measure(robot, pose) -> np.ndarray:
    """Per drive, how well the drive moves the platform at ``pose`` (0 at a singularity): the
    n-RRR's leg transmission ``|sin(theta_i - phi_i)|``; for any other robot the kinematic
    isotropy ``sigma_min(J_a S) / sigma_max(J_a S)`` of the actuator Jacobian (the same for
    every drive), its angle columns scaled by ``S = 1 / L`` with the robot's characteristic
    length ``L``, the mean distance of the legs' platform ends from the platform point at home
    (positions unscaled).

    Parameters
    ----------
    robot : ParallelRobot
    pose : array_like, shape (m,)

    Returns
    -------
    numpy.ndarray, shape (n,)

    Raises
    ------
    UnreachablePoseError
        Where the robot does not reach (``check_reach``).
    """
    if _native(robot):
        return robot.transmission(pose)
    robot.check_reach(pose)
    ja = robot.actuator_jacobian(pose) * _column_scales(robot)
    sv = np.linalg.svd(ja, compute_uv=False)
    return np.full(robot.n, sv[-1] / sv[0] if sv[0] > 0 else 0.0)


def _column_scales(robot) -> np.ndarray:
    """Per task coordinate, the scale that makes ``J_a``'s columns commensurate: 1 for a
    position, ``1 / L`` for an angle, ``L`` (m) the robot's characteristic length, the mean
    distance of the legs' platform ends (the last points of the first n ``segments`` at home)
    from the platform point (1 m where that is 0)."""
    scales = np.ones(robot.m)
    angles = [i for i, c in enumerate(robot.task) if c.kind == "angle"]
    if angles:
        home = np.asarray(robot.home, dtype=float)
        ends = np.array([np.asarray(seg, float)[-1, :2]
                         for seg in robot.segments(home)[: robot.n]])
        length = float(np.mean(np.hypot(*(ends - home[:2]).T))) if len(ends) else 0.0
        scales[angles] = 1.0 / (length if length > 0 else 1.0)
    return scales


@dataclass(frozen=True)
class WorkspaceMap:
    """Grid samples of the workspace at orientation ``psi``.

    ``x``, ``y`` (m) grid axes; ``transmission`` (ny, nx): the worst of
    :func:`transmission_measure` (the n-RRR's leg |sin(theta - phi)|), NaN where unreachable;
    ``same_pattern`` (ny, nx): 1 where the null-space sign pattern equals that of the home pose
    (up to the overall sign), 0 where it differs, NaN where unreachable or undefined.
    """

    x: np.ndarray
    y: np.ndarray
    psi: float
    transmission: np.ndarray
    same_pattern: np.ndarray
    home_pattern: np.ndarray | None


def workspace_map(robot: Robot, psi: float = 0.0, extent: float | None = None,
                  resolution: int = 161) -> WorkspaceMap:
    """Sample reachability, worst transmission and null-space sign pattern on a square grid.

    ``extent`` (m) is the half width of the grid around the origin; by default the reach of the
    longest leg plus the base spread (another robot: the reachable part of a square 1.5 times
    the size of its drawing at home). A robot other than the n-RRR is mapped through the
    interface (:func:`plane_pose`, ``check_reach``, :func:`transmission_measure`).

    Parameters
    ----------
    robot : Robot or ParallelRobot
    psi : float
        Platform orientation, rad.
    extent : float, optional
        Half width of the grid, m.
    resolution : int
        Grid points per axis.

    Returns
    -------
    WorkspaceMap
    """
    if extent is None:
        extent = _reach_extent(robot, psi)
    xs = np.linspace(-extent, extent, resolution)
    ys = np.linspace(-extent, extent, resolution)
    trans = np.full((resolution, resolution), np.nan)
    same = np.full((resolution, resolution), np.nan)
    native = _native(robot)
    home = robot.null_sign_pattern(HOME if native else robot.home)
    for j, yv in enumerate(ys):
        for i, xv in enumerate(xs):
            pose = (xv, yv, psi) if native else plane_pose(robot, xv, yv, psi)
            try:
                t = transmission_measure(robot, pose)
            except UnreachablePoseError:
                continue
            trans[j, i] = t.min()
            if home is not None and t.min() > 1e-6:
                pat = robot.null_sign_pattern(pose)
                assert pat is not None  # home is not None: redundancy 1
                same[j, i] = float(np.array_equal(pat, home) or np.array_equal(pat, -home))
    return WorkspaceMap(xs, ys, psi, trans, same, home)


def _reach_extent(robot: Robot, psi: float) -> float:
    """Half width of a square around the origin that holds the reachable region (coarse scan)."""
    native = _native(robot)
    if native:
        far = float(np.max(np.hypot(*robot.base.T)) + np.max(robot.l1 + robot.l2))
    else:
        points = np.vstack([np.asarray(seg, float)[:, :2] for seg in robot.segments(robot.home)])
        far = 1.5 * float(np.max(np.abs(points)))
    grid = np.linspace(-far, far, 81)
    reach = 0.0
    for xv in grid:
        for yv in grid:
            try:
                if native:
                    robot.leg_state((xv, yv, psi))
                else:
                    robot.check_reach(plane_pose(robot, xv, yv, psi))
            except UnreachablePoseError:
                continue
            reach = max(reach, abs(xv), abs(yv))
    return 1.15 * reach + 2 * (grid[1] - grid[0])


@dataclass(frozen=True)
class RobotProperties:
    """A robot's key properties at the home pose.

    ``transmission`` per leg |sin(theta - phi)| (:func:`transmission_measure`); ``null_space``
    the columns of the null space of J_a^T (None without redundancy); ``pattern`` its sign
    pattern (r = 1, else None); ``default_rl`` the best sign pattern at rest at home with 1 N m
    (N m; None with the reason in ``default_rl_error``, or without redundancy); ``mass_diag``
    the diagonal of the reduced mass matrix M_r (kg, kg, kg m^2 for the n-RRR). For a robot
    other than the n-RRR (any :class:`~antibacklash.robot.ParallelRobot`) the properties are
    at its home pose and the transmission is the kinematic isotropy of
    :func:`transmission_measure`.
    """

    transmission: np.ndarray
    null_space: np.ndarray | None
    pattern: np.ndarray | None
    default_rl: np.ndarray | None
    default_rl_error: str | None
    mass_diag: np.ndarray


def robot_properties(robot: Robot) -> RobotProperties:
    """The properties of ``robot`` at the home pose (:class:`RobotProperties`).

    Parameters
    ----------
    robot : Robot or ParallelRobot

    Returns
    -------
    RobotProperties
    """
    home = robot.home
    transmission = transmission_measure(robot, home)
    null_space = robot.null_space(home) if robot.redundancy >= 1 else None
    pattern = robot.null_sign_pattern(home)
    rl, error = None, None
    if robot.redundancy >= 1:
        try:
            rl = default_rl(robot)
        except ConfigError as exc:
            error = str(exc)
    return RobotProperties(transmission, null_space, pattern, rl, error,
                           np.diag(robot.mass_matrix(home)))
