"""Motor-side sensing of the backlash plant: what the controller receives."""

from __future__ import annotations

import numpy as np
import pytest

from antibacklash.errors import ConfigError
from antibacklash.plants.gear import ARCMIN, BacklashPlant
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


@pytest.mark.slow
def test_the_gear_model_integrates_its_ode_in_contact_and_in_the_play(robot):
    """gear_model_period against an independent integration of d'' = (v - f_m d') / J_m -
    W tau(d, d') where every gear stays on its positive flank (the law is then linear), and
    free flight inside the play (tau = 0: d = v t^2 / (2 J_m))."""
    from scipy.integrate import solve_ivp

    from antibacklash.plants import _kernels as kn
    from antibacklash.plants.gear import gear_inverse_inertia
    from antibacklash.robot import kernels as rk

    plant = BacklashPlant(robot, play_arcmin=10.0, motor_friction=[0.0, 0.3, 0.0, 0.1])
    g = plant.derived.table
    a, k, c, jm, fm = g[:, kn.GA], g[:, kn.GK], g[:, kn.GC], g[:, kn.GJM], g[:, kn.GFM]
    w = gear_inverse_inertia(robot, jm, [0.02, -0.01, 0.1])
    m_r, _, ja, _ = rk.reduced_terms(np.array([0.02, -0.01, 0.1]), np.zeros(3),
                                     *robot.packed(rotor_inertia=False))
    np.testing.assert_allclose(w, np.diag(1.0 / jm) + ja @ np.linalg.solve(m_r, ja.T),
                               rtol=1e-12)  # the inverse inertia the gears see
    v = np.array([20.0, 15.0, 25.0, 18.0])
    d0 = a + np.linalg.solve(w * k[None, :], v / jm) + 1e-6
    dv0 = np.array([0.01, -0.02, 0.0, 0.015])
    d, dv = d0.copy(), dv0.copy()
    kn.gear_model_period(d, dv, v, w, g, 1e-3, 40)

    def ode(t, x):
        tau = k * (x[:4] - a) + c * x[4:]
        return np.concatenate([x[4:], (v - fm * x[4:]) / jm - w @ tau])

    sol = solve_ivp(ode, (0.0, 1e-3), np.concatenate([d0, dv0]), rtol=1e-11, atol=1e-15)
    np.testing.assert_allclose(d, sol.y[:4, -1], rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(dv, sol.y[4:, -1], rtol=1e-5, atol=1e-9)
    assert (d > a).all()
    d, dv = np.zeros(4), np.zeros(4)  # centred, a small torque: free flight
    u = np.array([0.5, -0.5, 0.5, -0.5])
    g0 = g.copy()
    g0[:, kn.GFM] = 0.0
    kn.gear_model_period(d, dv, u, w, g0, 1e-3, 10)
    np.testing.assert_allclose(d, 0.5 * u / jm * 1e-6, rtol=1e-12)
    assert (np.abs(d) < a).all()


def test_the_gear_model_follows_the_twist_through_a_torque_step(robot):
    """A torque step sets the motor-gear mode ringing: the gear-model compensation follows the
    true deflection and its rate, so that the measured pose and velocity are nearer the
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


@pytest.mark.parametrize("gains", [{"kp": 100.0, "kd": 10.0}, {}], ids=["soft", "default"])
def test_with_the_gear_model_motor_sensing_tracks_as_platform_sensing_does(robot, gains):
    """IDC with antibacklash and the unload rate: the true error with motor-side sensing and the
    gear-model compensation stays within 20 % of the platform-sensing error (the issue's test),
    with soft gains and with the default ones. With the soft gains the flank offset alone leaves
    the twist and the ringing (with the default ones that loop diverges)."""
    from antibacklash.control import IDC, default_rl
    from antibacklash.simulation import simulate
    from antibacklash.trajectory import default_reference

    ref = default_reference()[:600]
    rl = default_rl(robot, 1.0)
    err = {}
    cases = [("platform", "none"), ("motor", "gear-model")] + (
        [("motor", "flank")] if gains else [])
    for sensing, comp in cases:
        plant = BacklashPlant(robot, play_arcmin=10.0, sensing=sensing, compensation=comp)
        ctrl = IDC(robot, rl=rl, antibacklash="rate-qp", unload_rate=1000.0, **gains)
        res = simulate(plant, ctrl, ref)
        assert not res.partial, res.message
        assert sum(res.metrics()["gap_crossings"]) == 0
        err[comp] = res.metrics()["max_error_xy_mm"]
    assert err["gear-model"] < 1.2 * err["none"]
    if gains:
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


@pytest.mark.slow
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


# ------------------------------------------------------------------ the seams of the plant
def test_each_compensation_is_one_class_chosen_from_the_table(robot):
    """The settings offer exactly the table's names, and a plant holds the class of its setting
    (no string branch in the plant)."""
    from antibacklash.plants.sensing import COMPENSATIONS, Compensation, compensation

    assert "one of 'none', 'flank', 'flank-twist', 'gear-model'" in str(
        pytest.raises(ConfigError, BacklashPlant, robot, compensation="twist").value)
    assert list(COMPENSATIONS) == ["none", "flank", "flank-twist", "gear-model"]
    for name, cls in COMPENSATIONS.items():
        assert issubclass(cls, Compensation) and cls.name == name
        plant = BacklashPlant(robot, sensing="motor", compensation=name)
        assert type(plant.encoders.compensation) is cls
        assert plant.compensation == name == plant.settings.compensation
        assert type(compensation(name, robot, plant.derived)) is cls


def test_a_compensation_removes_its_offset_in_place(robot):
    """Flank: alpha sign(u) of the torque applied last (nothing before a step); flank-twist:
    also u / k; gear model: its deflections and rates; none: nothing."""
    from antibacklash.plants.sensing import COMPENSATIONS

    plant = BacklashPlant(robot, play_arcmin=10.0)
    g = plant.derived
    theta0, omega0 = np.linspace(0.1, 0.4, 4), np.linspace(-1.0, 1.0, 4)
    results = {}
    for name, cls in COMPENSATIONS.items():
        comp = cls(robot, g)
        theta, omega = theta0.copy(), omega0.copy()
        comp.remove(theta, omega)
        np.testing.assert_array_equal(theta, theta0)  # nothing applied yet: nothing removed
        comp.before_step(U, 1e-3, 6, np.zeros(4), HOME.copy())
        theta, omega = theta0.copy(), omega0.copy()
        comp.remove(theta, omega)
        results[name] = (theta0 - theta, omega0 - omega)
        comp.reset()
        theta = theta0.copy()
        comp.remove(theta, omega0.copy())
        np.testing.assert_array_equal(theta, theta0)  # reset: back to the start
    np.testing.assert_array_equal(results["none"][0], 0.0)
    np.testing.assert_allclose(results["flank"][0], g.alpha * np.sign(U), rtol=1e-12)
    np.testing.assert_array_equal(results["flank"][1], 0.0)
    np.testing.assert_allclose(results["flank-twist"][0], g.alpha * np.sign(U) + U / g.stiffness,
                               rtol=1e-12)
    d, dv = results["gear-model"]
    assert (np.sign(d) == np.sign(U)).all() and (np.sign(dv) == np.sign(U)).all()


def test_the_state_layout_names_the_slices_of_the_state(robot5):
    """y, y', theta_m, theta_m', phi partition the 6 + 3n state; the plant's properties read
    them, and after a reset the motors sit at the link angles."""
    from antibacklash.plants.gear import StateLayout

    lay = StateLayout.of(robot5.n)
    idx = np.arange(lay.size)
    parts = [idx[s] for s in (lay.pose, lay.velocity, lay.motor_angle, lay.motor_velocity,
                              lay.link_angle)]
    assert [len(p) for p in parts] == [3, 3, 5, 5, 5]
    np.testing.assert_array_equal(np.concatenate(parts), idx)
    plant = BacklashPlant(robot5)
    pose = np.array([0.01, -0.02, 0.05])
    plant.reset(pose, [0.1, 0.0, -0.2])
    phi, _ = robot5.inverse_kinematics(pose)
    np.testing.assert_allclose(plant.motor_angle, phi, atol=1e-15)
    np.testing.assert_allclose(plant.motor_velocity,
                               robot5.actuator_jacobian(pose) @ [0.1, 0.0, -0.2], atol=1e-15)


def test_the_plant_reads_its_settings(robot):
    """Per-drive quantities are derived once from the settings; the choices are the settings'
    own; parameters() reports them."""
    plant = BacklashPlant(robot, play_arcmin=[2.0, 3.0, 4.0, 5.0], damping=1.5,
                          model="deadzone", sensing="motor", encoder_arcmin=0.5)
    st, g = plant.settings, plant.derived
    assert plant.model == st.model == "deadzone" and plant.sensing == st.sensing == "motor"
    np.testing.assert_array_equal(plant.play, [2.0, 3.0, 4.0, 5.0])
    np.testing.assert_allclose(plant.alpha, 0.5 * np.array([2.0, 3.0, 4.0, 5.0]) * ARCMIN)
    np.testing.assert_array_equal(plant.damping, np.full(4, 1.5))
    assert g.deadzone.all() and plant.encoder == pytest.approx(0.5 * ARCMIN)
    params = plant.parameters()
    assert params["play_arcmin"] == [2.0, 3.0, 4.0, 5.0] and params["model"] == "deadzone"
    assert params["encoder_arcmin"] == 0.5 and params["max_step"] == plant.max_step
    with pytest.raises(ConfigError, match="play_arcmin"):
        BacklashPlant(robot, play_arcmin=[1.0, 2.0])
