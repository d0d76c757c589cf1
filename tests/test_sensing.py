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


def test_the_twist_model_is_the_exact_hold_solution_of_the_gear_ode(robot):
    """Phi, Gamma of twist_model against an independent integration of
    sigma'' = J_m^-1 (v - f_m sigma') - W (K sigma + C sigma') with v held; its equilibrium
    K^-1 W^-1 J_m^-1 v, and for a held link (W = J_m^-1) the static twist v / k."""
    from scipy.integrate import solve_ivp

    from antibacklash.plants.backlash import gear_inverse_inertia, twist_model

    n = robot.n
    k, c = np.array([2e4, 1e4, 3e4, 2e4]), np.array([2.8, 0.5, 1.0, 2.0])
    jm, fm, dt = np.array([0.01, 0.02, 0.01, 0.015]), np.array([0.0, 0.3, 0.0, 0.1]), 1e-3
    w = gear_inverse_inertia(robot, jm, [0.02, -0.01, 0.1])
    phi, gam = twist_model(w, k, c, jm, dt, fm)
    x0 = np.array([1e-4, -2e-4, 0.0, 5e-5, -0.2, 0.1, 0.0, 0.3])
    v = np.array([3.0, -2.0, 1.0, 4.0])

    def ode(t, x):
        s, sd = x[:n], x[n:]
        return np.concatenate([sd, (v - fm * sd) / jm - w @ (k * s + c * sd)])

    sol = solve_ivp(ode, (0.0, dt), x0, rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(phi @ x0 + gam @ v, sol.y[:, -1], rtol=1e-7, atol=1e-12)
    for wm, want in ((w, np.linalg.solve(w * k[None, :], v / jm)), (np.diag(1.0 / jm), v / k)):
        phi, gam = twist_model(wm, k, c, jm, dt)
        x = np.zeros(2 * n)
        for _ in range(5000):
            x = phi @ x + gam @ v
        np.testing.assert_allclose(x[:n], want, rtol=1e-6)
        np.testing.assert_allclose(x[n:], 0.0, atol=1e-9)


def test_the_gear_model_follows_the_twist_through_a_torque_step(robot):
    """A torque step sets the motor-gear mode ringing: the gear-model compensation follows the
    true twist (delta - b) and its rate, so that the measured pose and velocity are nearer the
    platform's than with the static twist u / k or with the raw motor velocity."""
    u0 = np.array([3.0, 2.0, -3.0, 4.0])
    err = {}
    for comp in ("flank-twist", "gear-model"):
        plant = BacklashPlant(robot, play_arcmin=5.0, sensing="motor", compensation=comp)
        plant.reset(HOME)
        for _ in range(30):
            plant.step(u0, 1e-3)
        worst_p = worst_v = 0.0
        for _ in range(4):  # the 4 ms after a 5 N m step: the ringing at its largest
            plant.step(u0 + 5.0 * np.sign(u0), 1e-3)
            assert (plant.contact == np.sign(u0)).all()
            pose, vel = plant.measured()
            worst_p = max(worst_p, np.hypot(*(pose - plant.pose)[:2]))
            worst_v = max(worst_v, np.hypot(*(vel - plant.velocity)[:2]))
        err[comp] = worst_p, worst_v
    assert err["gear-model"][0] < 0.2 * err["flank-twist"][0]
    assert err["gear-model"][1] < 0.2 * err["flank-twist"][1]


def test_with_the_gear_model_motor_sensing_tracks_as_platform_sensing_does(robot):
    """Soft IDC with antibacklash and the unload rate: the true error with motor-side sensing and
    the gear-model compensation stays within 20 % of the platform-sensing error (the issue's
    test; the flank offset alone leaves the twist, and the plain motor velocity the ringing)."""
    from antibacklash.control import IDC, default_rl
    from antibacklash.simulation import simulate
    from antibacklash.trajectory import default_reference

    ref = default_reference()[:600]
    rl = default_rl(robot, 1.0)
    err = {}
    for sensing, comp in (("platform", "none"), ("motor", "flank"), ("motor", "gear-model")):
        plant = BacklashPlant(robot, play_arcmin=10.0, sensing=sensing, compensation=comp)
        ctrl = IDC(robot, rl=rl, kp=100.0, kd=10.0, antibacklash="rate-qp", unload_rate=1000.0)
        res = simulate(plant, ctrl, ref)
        assert not res.partial, res.message
        err[comp] = res.metrics()["max_error_xy_mm"]
    assert err["gear-model"] < 1.2 * err["none"]
    assert err["flank"] > 1.2 * err["none"]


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
