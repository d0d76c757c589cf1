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
from ..errors import ConfigError, UnreachablePoseError
from ..robot import HOME, Robot

__all__ = ["RobotProperties", "WorkspaceMap", "robot_properties", "workspace_map"]


@dataclass(frozen=True)
class WorkspaceMap:
    """Grid samples of the workspace at orientation ``psi``.

    ``x``, ``y`` (m) grid axes; ``transmission`` (ny, nx): worst leg |sin(theta - phi)|, NaN where
    unreachable; ``same_pattern`` (ny, nx): 1 where the null-space sign pattern equals that of the
    home pose (up to the overall sign), 0 where it differs, NaN where unreachable or undefined.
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
    longest leg plus the base spread.

    Parameters
    ----------
    robot : Robot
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
    home = robot.null_sign_pattern(HOME)
    for j, yv in enumerate(ys):
        for i, xv in enumerate(xs):
            pose = (xv, yv, psi)
            try:
                t = robot.transmission(pose)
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
    far = float(np.max(np.hypot(*robot.base.T)) + np.max(robot.l1 + robot.l2))
    grid = np.linspace(-far, far, 81)
    reach = 0.0
    for xv in grid:
        for yv in grid:
            try:
                robot.leg_state((xv, yv, psi))
            except UnreachablePoseError:
                continue
            reach = max(reach, abs(xv), abs(yv))
    return 1.15 * reach + 2 * (grid[1] - grid[0])


@dataclass(frozen=True)
class RobotProperties:
    """A robot's key properties at the home pose.

    ``transmission`` per leg |sin(theta - phi)|; ``null_space`` the columns of the null space of
    J_a^T (None without redundancy); ``pattern`` its sign pattern (r = 1, else None);
    ``default_rl`` the best sign pattern at rest at home with 1 N m (N m; None with the reason in
    ``default_rl_error``, or without redundancy); ``mass_diag`` the diagonal of the reduced mass
    matrix M_r (kg, kg, kg m^2 for the n-RRR). For a robot other than the n-RRR (any
    :class:`~antibacklash.robot.ParallelRobot`) the properties are at its home pose and the
    transmission is NaN.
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
    # the leg transmission is the n-RRR's; another robot of the interface reads NaN
    transmission = (robot.transmission(home) if hasattr(robot, "transmission")
                    else np.full(robot.n, np.nan))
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
