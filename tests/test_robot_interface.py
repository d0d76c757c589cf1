"""The robot interface (antibacklash.robot.interface): the native n-RRR meets it."""

from __future__ import annotations

import numpy as np
import pytest

from antibacklash.errors import UnreachablePoseError
from antibacklash.robot import TASKS, Coordinate, Drive, ParallelRobot, Robot


def test_coordinates_and_drives_carry_their_units():
    assert [c.name for c in TASKS["planar"]] == ["x", "y", "psi"]
    assert [c.unit for c in TASKS["spatial"]] == ["m"] * 3 + ["rad"] * 3
    assert [c.name for c in TASKS["planar-xy"]] == ["x", "y"]
    assert [c.name for c in TASKS["translation"]] == ["x", "y", "z"]
    assert (Drive("d", "revolute").unit, Drive("d", "revolute").effort_unit) == ("rad", "N m")
    assert (Drive("d", "prismatic").unit, Drive("d", "prismatic").effort_unit) == ("m", "N")
    with pytest.raises(ValueError, match="kind"):
        Coordinate("x", "length")
    with pytest.raises(ValueError, match="kind"):
        Drive("d", "helical")


def test_native_robot_meets_the_interface():
    robot = Robot.default()
    assert isinstance(robot, ParallelRobot)
    assert (robot.m, robot.n, robot.redundancy) == (3, 4, 1)
    assert robot.task == TASKS["planar"]
    assert [d.kind for d in robot.drives] == ["revolute"] * 4
    np.testing.assert_array_equal(robot.home, np.zeros(3))
    np.testing.assert_array_equal(robot.drive_inertia, robot.rotor_inertia)
    pose = np.array([0.05, -0.03, 0.1])
    np.testing.assert_array_equal(robot.drive_positions(pose), robot.inverse_kinematics(pose)[0])
    d = robot.describe()
    assert (d["type"], d["m"], d["n"], d["task"]) == ("n-RRR", 3, 4, ["x", "y", "psi"])
    segs = robot.segments(pose)
    assert len(segs) == 5 and segs[0].shape == (3, 2) and segs[-1].shape == (5, 2)
    with pytest.raises(UnreachablePoseError, match="leg"):
        robot.check_reach([2.0, 0.0, 0.0])


def test_link_side_drops_only_the_rotor_inertia():
    """M_r(link side) + J_a^T diag(rotor) J_a = M_r(robot): the rotor adds its reflected inertia."""
    robot = Robot.default()
    side = robot.link_side()
    assert side.link_side() is side and robot.link_side() is side
    np.testing.assert_array_equal(side.drive_inertia, np.zeros(4))
    pose = np.array([0.04, 0.02, -0.1])
    ja = robot.actuator_jacobian(pose)
    np.testing.assert_allclose(side.mass_matrix(pose) + ja.T @ np.diag(robot.rotor_inertia) @ ja,
                               robot.mass_matrix(pose), rtol=1e-12, atol=1e-12)
    assert robot.packed() is not None
