"""The plants: energy conservation, power balance and agreement of the two formulations."""

import numpy as np
import pytest
from conftest import five_leg_parameters

from antibacklash import UnreachablePoseError
from antibacklash.plants import MixedPlant, RigidPlant
from antibacklash.robot import Robot


@pytest.mark.slow
@pytest.mark.parametrize("plant_cls", [RigidPlant, MixedPlant])
def test_free_motion_conserves_kinetic_energy(robot, plant_cls):
    """u = 0, no gravity: the kinetic energy is constant to 1e-6 relative over 1 s."""
    plant = plant_cls(robot)
    plant.reset([0.02, 0.01, 0.0], [0.08, -0.05, 0.3])
    e0 = robot.kinetic_energy(plant.pose, plant.velocity)
    steps = 1000 if plant_cls is RigidPlant else 250
    period = 1.0 / steps
    moved = 0.0
    for _ in range(steps):
        before = plant.pose
        pose, vel = plant.step(np.zeros(robot.n), period)
        moved += np.linalg.norm(pose[:2] - before[:2])
        assert abs(robot.kinetic_energy(pose, vel) / e0 - 1) < 1e-6
    assert moved > 0.05  # the platform really travelled


def test_power_balance(robot):
    """d(KE)/dt = u . phi' under constant torques (work over a period = integral of power)."""
    plant = RigidPlant(robot, max_step=1e-4)
    plant.reset([0.0, 0.0, 0.0], [0.05, 0.02, 0.1])
    u = np.array([0.8, -0.3, 0.5, -0.6])
    period = 1e-3
    for _ in range(50):
        e0 = robot.kinetic_energy(plant.pose, plant.velocity)
        p0 = u @ plant.drive_velocity()
        pose, vel = plant.step(u, period)
        p1 = u @ plant.drive_velocity()
        de = robot.kinetic_energy(pose, vel) - e0
        work = 0.5 * (p0 + p1) * period  # trapezoidal rule, O(period^3)
        assert de == pytest.approx(work, rel=1e-4, abs=1e-9)


@pytest.mark.slow
def test_rigid_and_mixed_plants_agree_under_torques():
    robot = Robot.from_dict(five_leg_parameters())
    rng = np.random.default_rng(5)
    rigid, mixed = RigidPlant(robot), MixedPlant(robot)
    for p in (rigid, mixed):
        p.reset([0.01, -0.02, 0.05], [0.05, 0.0, -0.1])
    for k in range(200):
        u = rng.uniform(-1, 1, robot.n)
        y1, v1 = rigid.step(u, 1e-3)
        y2, v2 = mixed.step(u, 1e-3)
    assert np.abs(y1 - y2).max() < 1e-9
    assert np.abs(v1 - v2).max() < 1e-7
    s = mixed.s
    assert np.abs(robot.constraints(s)).max() < 1e-12


def test_plant_leaving_the_workspace_raises(robot):
    plant = RigidPlant(robot)
    plant.reset([0.0, 0.0, 0.0], [3.0, 0.0, 0.0])
    with pytest.raises(UnreachablePoseError, match="left the workspace"):
        for _ in range(1000):
            plant.step(np.zeros(4), 1e-3)


def test_bad_period_and_torques(robot):
    plant = RigidPlant(robot)
    plant.reset([0, 0, 0])
    with pytest.raises(ValueError, match="period"):
        plant.step(np.zeros(4), 0.0)
    with pytest.raises(ValueError, match="u: expected 4"):
        plant.step(np.zeros(3), 1e-3)
