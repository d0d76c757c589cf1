"""Motor-side sensing of the backlash plant: what the controller receives."""

from __future__ import annotations

import numpy as np
import pytest

from antibacklash.errors import ConfigError
from antibacklash.plants.backlash import ARCMIN, BacklashPlant
from antibacklash.robot import HOME

U = np.array([-3.0, 2.0, -3.0, 4.0])


def _stepped(robot, **kw):
    plant = BacklashPlant(robot, play_arcmin=10.0, **kw)
    plant.reset(HOME)
    for _ in range(30):
        plant.step(U, 1e-3)
    return plant


def test_platform_sensing_returns_the_platform_state(robot):
    plant = _stepped(robot)
    pose, vel = plant.measured()
    np.testing.assert_array_equal(pose, plant.pose)
    np.testing.assert_array_equal(vel, plant.velocity)


@pytest.mark.parametrize("compensation", ["none", "flank", "flank-twist"])
def test_motor_sensing_is_the_forward_kinematics_of_the_motor_angles(robot, compensation):
    plant = _stepped(robot, sensing="motor", compensation=compensation)
    theta = plant.motor_angle
    if compensation != "none":
        theta = theta - plant.alpha * np.sign(U)
    if compensation == "flank-twist":
        theta = theta - U / plant.stiffness
    pose, vel = plant.measured()
    want = robot.forward_kinematics(theta, guess=plant.pose)
    np.testing.assert_allclose(pose, want, atol=1e-12)
    # the drive angles of the measured pose are the (compensated) motor angles, in the
    # least-squares sense of four encoders for three coordinates
    ja = robot.actuator_jacobian(pose)
    np.testing.assert_allclose(ja.T @ (theta - robot.inverse_kinematics(pose)[0]), 0.0, atol=1e-10)
    np.testing.assert_allclose(vel, np.linalg.lstsq(ja, plant.motor_velocity, rcond=None)[0],
                               atol=1e-12)
    assert np.abs(pose - plant.pose).max() > 1e-6  # the play and twist are visible as an error


def test_flank_compensation_removes_the_play_when_the_gears_sit_on_their_flanks(robot):
    """After 30 ms of a constant torque every gear sits on the flank of its torque: the motor
    leads the link by alpha sign(u) plus the twist. Removing the play leaves the twist, removing
    both leaves its dynamic part. (A sign pattern off the null-space one: offsets along the
    null-space vector of J_a^T are invisible to the least-squares forward kinematics.)"""
    u = np.array([3.0, 2.0, -3.0, 4.0])
    errors = []
    for compensation in ("none", "flank", "flank-twist"):
        plant = BacklashPlant(robot, play_arcmin=10.0, sensing="motor", compensation=compensation)
        plant.reset(HOME)
        for _ in range(30):
            plant.step(u, 1e-3)
        assert (plant.contact == np.sign(u)).all()
        errors.append(np.hypot(*(plant.measured()[0] - plant.pose)[:2]))
    assert errors[1] < 0.15 * errors[0] and errors[2] < 0.25 * errors[1]


def test_encoder_resolution_quantises_the_motor_angles(robot):
    q = 0.5
    plant = _stepped(robot, sensing="motor", encoder_arcmin=q)
    step = q * ARCMIN
    theta = np.round(plant.motor_angle / step) * step
    want = robot.forward_kinematics(theta, guess=plant.pose)
    np.testing.assert_allclose(plant.measured()[0], want, atol=1e-12)


@pytest.mark.parametrize("kw, key", [({"sensing": "encoder"}, "sensing"),
                                     ({"compensation": "twist"}, "compensation"),
                                     ({"encoder_arcmin": -1.0}, "encoder_arcmin")])
def test_bad_sensing_settings_name_the_key(robot, kw, key):
    with pytest.raises(ConfigError, match=key):
        BacklashPlant(robot, **kw)


def test_with_motor_sensing_the_play_becomes_a_platform_error(robot):
    """No antibacklash, a soft IDC (stable with motor-side feedback): the true platform error
    grows with the play."""
    from antibacklash.control import IDC
    from antibacklash.simulation import simulate
    from antibacklash.trajectory import default_reference

    ref = default_reference()[:600]
    errors = []
    for play in (1.0, 20.0):
        plant = BacklashPlant(robot, play_arcmin=play, sensing="motor")
        res = simulate(plant, IDC(robot, kp=100.0, kd=10.0), ref)
        assert not res.partial, res.message
        errors.append(res.metrics()["max_error_xy_mm"])
    assert errors[1] > 2.0 * errors[0]
