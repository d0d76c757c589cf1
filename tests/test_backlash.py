"""The gear-backlash plant: transmitted torque, energy, rigid limit, crossings, parameters."""

import math

import numpy as np
import pytest

from antibacklash.errors import ConfigError, ScenarioError
from antibacklash.plants import RigidPlant
from antibacklash.plants.gear import (
    ARCMIN,
    DEFAULT_DAMPING_RATIO,
    DEFAULT_PLAY_ARCMIN,
    DEFAULT_STIFFNESS,
    PLANT_PARAMETERS,
    BacklashPlant,
    backlash_metrics,
    backlash_plant_from_dict,
    contact_rate,
)
from antibacklash.robot import HOME, Robot, default_parameters
from antibacklash.robot import kernels as kn

PERIOD = 1e-3


def null_torque(robot, pose=HOME):
    """The drives' internal-force direction at ``pose`` (B u = 0), unit length."""
    return robot.null_space(pose)[:, 0]


def smooth_torques(steps, n=4, scale=2.0):
    t = np.arange(steps) * PERIOD
    return np.stack([scale * np.sin(2 * np.pi * 5 * t + ph) + 0.75 * scale
                     * np.cos(2 * np.pi * 3 * t + 2 * ph) for ph in range(n)], axis=1)


def run(plant, torques, period=PERIOD):
    """Step through ``torques``; the stacked record() rows and the poses."""
    rows, poses = [], []
    for u in torques:
        poses.append(plant.step(u, period)[0])
        rows.append(plant.record())
    log = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    return log, np.array(poses)


# ------------------------------------------------------------------------------ parameters
def test_defaults_are_the_documented_gear(robot):
    p = BacklashPlant(robot)
    assert p.play == pytest.approx(np.full(4, DEFAULT_PLAY_ARCMIN))
    assert p.alpha == pytest.approx(0.5 * DEFAULT_PLAY_ARCMIN * ARCMIN)  # play is the total 2 alpha
    assert p.stiffness == pytest.approx(np.full(4, DEFAULT_STIFFNESS))
    assert p.motor_inertia == pytest.approx(robot.rotor_inertia)
    zeta = DEFAULT_DAMPING_RATIO
    assert p.damping == pytest.approx(2 * zeta * np.sqrt(DEFAULT_STIFFNESS * robot.rotor_inertia))
    # the link side carries link inertia only: J1 - rotor_inertia
    legs, _ = robot.packed()
    assert p.derived.legs[:, kn.J1] == pytest.approx(legs[:, kn.J1] - robot.rotor_inertia)
    # automatic step: 20 steps per contact period, 6 sub-steps per 1 ms here
    rate = contact_rate(robot, p.stiffness, p.damping, p.motor_inertia)
    assert p.max_step == pytest.approx(2 * math.pi / (20 * rate))
    assert p.substeps(PERIOD) == 6


def test_reset_centres_the_gears(robot):
    p = BacklashPlant(robot)
    v = np.array([0.05, -0.02, 0.1])
    p.reset([0.02, 0.01, 0.0], v)
    assert (p.contact == 0).all() and (p.deflection == 0).all() and (p.torque == 0).all()
    assert p.motor_angle == pytest.approx(robot.inverse_kinematics([0.02, 0.01, 0.0])[0])
    assert p.drive_velocity() == pytest.approx(robot.drive_velocity([0.02, 0.01, 0.0], v))


def test_max_step_too_large_is_refused(robot):
    with pytest.raises(ValueError, match=r"max_step: 0.001 s is too large for the gear contact"):
        BacklashPlant(robot, max_step=1e-3)
    with pytest.raises(ConfigError, match="max_step"):
        BacklashPlant(robot, stiffness=1e7, max_step=1e-4)
    p = BacklashPlant(robot, max_step=5e-5)  # smaller than automatic: accepted and used
    assert p.substeps(PERIOD) == 20


@pytest.mark.parametrize("kwargs, key", [
    ({"stiffness": -1.0}, "stiffness"),
    ({"play_arcmin": [1.0, 2.0]}, "play_arcmin"),
    ({"model": "spring"}, "model"),
    ({"damping": 1.0, "damping_ratio": 0.1}, "damping_ratio"),
    ({"motor_inertia": 0.0}, "motor_inertia"),
])
def test_bad_arguments_name_the_parameter(robot, kwargs, key):
    with pytest.raises(ConfigError) as exc:
        BacklashPlant(robot, **kwargs)
    assert exc.value.key.startswith(key)


def test_from_dict_defaults_and_values(robot):
    p = backlash_plant_from_dict(robot, {})
    assert p.play == pytest.approx(np.full(4, DEFAULT_PLAY_ARCMIN)) and p.model == "physical"
    q = backlash_plant_from_dict(robot, {
        "play_arcmin": [1.0, 5.0, 10.0, 20.0], "stiffness": 3e4, "damping": 1.5,
        "motor_inertia": 0.02, "motor_friction": 0.01, "model": "deadzone", "max_step": 1e-4})
    assert q.alpha == pytest.approx(0.5 * np.array([1.0, 5.0, 10.0, 20.0]) * ARCMIN)
    assert q.damping == pytest.approx(np.full(4, 1.5)) and q.model == "deadzone"
    assert q.max_step == 1e-4 and q.motor_friction == pytest.approx(np.full(4, 0.01))
    assert set(PLANT_PARAMETERS) >= {"play_arcmin", "stiffness", "damping", "motor_inertia",
                                     "motor_friction", "model", "max_step"}


@pytest.mark.parametrize("table, key", [
    ({"stifness": 1e4}, "plant.backlash.stifness"),
    ({"stiffness": -1.0}, "plant.backlash.stiffness"),
    ({"stiffness": "stiff"}, "plant.backlash.stiffness"),
    ({"play_arcmin": [1.0, 2.0, 3.0]}, "plant.backlash.play_arcmin"),
    ({"play_arcmin": [1.0, 2.0, -3.0, 4.0]}, "plant.backlash.play_arcmin[2]"),
    ({"model": "linear"}, "plant.backlash.model"),
    ({"max_step": 0.01}, "plant.backlash.max_step"),
    ({"damping": 1.0, "damping_ratio": 0.2}, "plant.backlash.damping_ratio"),
])
def test_from_dict_errors_name_the_key(robot, table, key):
    with pytest.raises(ScenarioError) as exc:
        backlash_plant_from_dict(robot, table)
    assert exc.value.key == key
    assert key in str(exc.value)


# ------------------------------------------------------------------------ transmitted torque
@pytest.mark.slow
def test_teeth_apart_transmit_nothing(robot):
    """Gears in their play: motors coast under u alone, the links move as if unpowered."""
    d = default_parameters()
    for leg in d["legs"]:
        leg["rotor_inertia"] = 1e-12  # the link-only robot
    links = RigidPlant(Robot.from_dict(d), max_step=1e-4)
    p = BacklashPlant(robot)
    pose, vel = np.array([0.02, -0.01, 0.05]), np.array([0.05, 0.03, -0.2])
    p.reset(pose, vel)
    links.reset(pose, vel)
    theta0, omega0 = p.motor_angle, p.motor_velocity
    u = 0.05 * np.array([1.0, -1.0, 1.0, -1.0])
    for k in range(1, 6):
        y, v = p.step(u, PERIOD)
        y_free, v_free = links.step(np.zeros(4), PERIOD)
        t = k * PERIOD
        assert (p.contact == 0).all() and (p.torque == 0).all()
        coast = theta0 + omega0 * t + 0.5 * u / p.motor_inertia * t * t
        assert p.motor_angle == pytest.approx(coast, abs=1e-12)
        assert np.abs(y - y_free).max() < 1e-11 and np.abs(v - v_free).max() < 1e-9
    assert (p.record()["apart"] == 1.0).all()


def test_physical_law_never_pulls_the_dead_zone_does(robot):
    """tau * contact >= 0 with the physical law; the dead zone's damping gives pulling torques."""
    t = np.arange(300) * PERIOD
    torques = np.outer(np.sin(2 * np.pi * 25 * t), [1.0, -0.6, 0.8, -0.4]) * 1.5
    out = {}
    for model in ("physical", "deadzone"):
        p = BacklashPlant(robot, model=model, damping_ratio=0.5)
        p.reset(HOME)
        log, _ = run(p, torques, period=2.5e-4)
        out[model] = log
        tau, c = log["torque"], log["contact"]
        assert (tau[c == 0] == 0).all()
        assert (log["crossings"].sum(axis=0) > 0).all()  # the gears did cross their play
    assert (out["physical"]["torque"] * out["physical"]["contact"]).min() >= 0.0
    assert (out["deadzone"]["torque"] * out["deadzone"]["contact"]).min() < -0.05


# ------------------------------------------------------------------------------------ energy
def rattling(robot, **kw):
    p = BacklashPlant(robot, play_arcmin=5.0, damping=0.0, **kw)
    p.reset([0.02, 0.01, 0.0], [0.05, -0.03, 0.2])
    p.set_motor_state(velocity=p.motor_velocity + np.array([0.3, -0.4, 0.5, -0.2]))
    return p


def test_energy_is_conserved_without_damping(robot):
    """u = 0, no damping, no friction: kinetic + spring energy constant (error shrinks as h^5)."""
    drift = []
    for fac in (1, 2):
        p0 = rattling(robot)
        p = rattling(robot, max_step=p0.max_step / fac)
        e0 = p.energy()
        crossings = np.zeros(4, dtype=int)
        worst = 0.0
        for _ in range(400):
            p.step(np.zeros(4), PERIOD)
            crossings += p.record()["crossings"]
            worst = max(worst, abs(p.energy() / e0 - 1))
        assert (crossings >= 10).all()  # many impacts on both flanks
        drift.append(worst)
    assert drift[0] < 1e-3
    assert drift[1] < drift[0] / 16


def test_work_of_the_motors_is_the_energy_gained(robot):
    """No damping: E(t1) - E(t0) = u . (theta_m(t1) - theta_m(t0)) over each held period."""
    p = rattling(robot, max_step=rattling(robot).max_step / 2)
    scale = p.energy()
    for u in smooth_torques(60, scale=0.5):
        e0, th0 = p.energy(), p.motor_angle
        p.step(u, PERIOD)
        work = float(u @ (p.motor_angle - th0))
        assert abs(work) > 1e-6
        assert p.energy() - e0 == pytest.approx(work, abs=1e-6 * scale)


def test_damping_and_friction_only_dissipate(robot):
    p = BacklashPlant(robot, play_arcmin=5.0, motor_friction=0.01)
    p.reset([0.02, 0.01, 0.0], [0.05, -0.03, 0.2])
    p.set_motor_state(velocity=p.motor_velocity + np.array([0.3, -0.4, 0.5, -0.2]))
    energy = [p.energy()]
    for _ in range(200):
        p.step(np.zeros(4), PERIOD)
        energy.append(p.energy())
    assert np.diff(energy).max() <= 1e-12 * energy[0]
    assert energy[-1] < 0.95 * energy[0]


# ------------------------------------------------------------------------------- rigid limit
def test_rigid_limit_open_loop(robot):
    """play -> 0, stiffness -> infinity: the response to the same torques tends to RigidPlant's."""
    torques = smooth_torques(80)
    rigid = RigidPlant(robot, max_step=2e-5)
    rigid.reset([0.01, 0.0, 0.0])
    y_rigid = np.array([rigid.step(u, PERIOD)[0] for u in torques])
    errors = []
    for play, k in ((1.0, 1e5), (0.1, 1e6), (0.01, 1e7)):
        p = BacklashPlant(robot, play_arcmin=play, stiffness=k, damping_ratio=0.3)
        p.reset([0.01, 0.0, 0.0])
        _, y = run(p, torques)
        errors.append(np.abs(y - y_rigid).max())
    assert errors[0] > 5 * errors[1] > 25 * errors[2]
    assert errors[2] < 2e-7  # m / rad
    assert np.abs(y_rigid - y_rigid[0]).max() > 1e-3  # the robot really moved


@pytest.mark.slow
def test_rigid_limit_closed_loop(robot):
    """Tracking on the backlash plant approaches the rigid plant's as play -> 0, k -> infinity."""
    pytest.importorskip("antibacklash.control")
    from antibacklash.control import IDC
    from antibacklash.simulation import simulate
    from antibacklash.trajectory import Path, trapezoidal

    ref = Path.stadium(half_length=0.02, radius=0.02).sample(trapezoidal(0.3, 3.0), PERIOD)
    base = simulate(RigidPlant(robot), IDC(robot), ref)
    gaps = []
    for play, k in ((0.5, 2e5), (0.05, 2e6)):
        res = simulate(BacklashPlant(robot, play_arcmin=play, stiffness=k, damping_ratio=0.3),
                       IDC(robot), ref)
        gaps.append(np.abs(res.error - base.error).max())
    assert gaps[1] < gaps[0] / 5
    assert gaps[1] < 0.05 * np.abs(base.error).max() + 1e-7


# ---------------------------------------------------------------------------- gap crossings
def test_constant_sign_torques_keep_the_flanks(robot):
    """Sign-keeping internal torques: after the start-up the gears never leave their flanks."""
    t = np.arange(250) * PERIOD
    torques = np.outer(2.0 + 0.8 * np.sin(2 * np.pi * 7 * t), null_torque(robot))
    p = BacklashPlant(robot)
    p.reset(HOME)
    log, _ = run(p, torques)
    m = p.metrics(log, t)
    assert m["gap_crossings"] == [0, 0, 0, 0]
    assert m["contact_loss_fraction"] == [0.0, 0.0, 0.0, 0.0]
    assert (log["contact"][-1] == np.sign(null_torque(robot))).all()


def test_torque_reversals_are_counted_as_crossings(robot):
    t = np.arange(300) * PERIOD
    sign = np.where(np.sin(2 * np.pi * 10 * t + 0.3) >= 0, 1.0, -1.0)
    torques = np.outer(2.0 * sign, null_torque(robot))
    p = BacklashPlant(robot)
    p.reset(HOME)
    log, _ = run(p, torques)
    m = p.metrics(log, t)
    reversals = int(np.sum((np.diff(sign) != 0) & (t[1:] >= 0.05)))
    assert reversals == 5
    assert m["gap_crossings"] == [reversals] * 4
    # each impact bounces off the new flank (restitution about 0.73 at 0.1 of critical)
    assert all(0.05 < f < 0.5 for f in m["contact_loss_fraction"])
    # the sampled contact sees the same crossings here (each reversal takes a few periods)
    sampled = backlash_metrics(t, log["contact"])
    assert sampled["gap_crossings"] == m["gap_crossings"]


def test_crossings_inside_one_period_are_counted(robot):
    """An undamped gear rattling across its play many times within one long period."""
    p = BacklashPlant(robot, play_arcmin=5.0, damping=0.0)
    p.reset(HOME)
    p.set_motor_state(velocity=[2.0, 0.0, 0.0, 0.0])
    p.step(np.zeros(4), 0.02)
    rec = p.record()
    assert rec["crossings"][0] >= 4
    assert 0.0 < rec["apart"][0] < 1.0


def test_backlash_metrics_by_hand():
    t = np.arange(10) * 0.01
    c = np.array([[1, 1], [1, 0], [0, -1], [-1, -1], [-1, -1],
                  [0, -1], [1, 0], [1, -1], [0, 0], [1, 1]])
    m = backlash_metrics(t, c, skip=0.0)
    assert m["gap_crossings"] == [2, 2]  # drive 0: + -> - -> +; drive 1: + -> - -> +
    assert m["contact_loss_fraction"] == pytest.approx([0.3, 0.3])
    m = backlash_metrics(t, c, skip=0.05)  # samples 5..9 only; flanks before still known
    assert m["gap_crossings"] == [1, 1]
    assert m["contact_loss_fraction"] == pytest.approx([0.4, 0.4])
    m = backlash_metrics(t, c, skip=0.05, crossings=np.ones((10, 2), int),
                         apart=np.full((10, 2), 0.25))
    assert m == {"gap_crossings": [5, 5], "contact_loss_fraction": [0.25, 0.25]}
    assert backlash_metrics(t, c, skip=1.0) == {"gap_crossings": [0, 0],
                                                "contact_loss_fraction": [0.0, 0.0]}


def test_simulator_records_the_plant_log(robot):
    pytest.importorskip("antibacklash.control")
    from antibacklash.control import IDC
    from antibacklash.simulation import simulate
    from antibacklash.trajectory import Path, trapezoidal

    ref = Path.stadium(half_length=0.02, radius=0.02).sample(trapezoidal(0.3, 3.0), PERIOD)
    plant = BacklashPlant(robot, play_arcmin=5.0)
    res = simulate(plant, IDC(robot), ref)
    n = len(res.t)
    for key in ("deflection", "backlash", "torque", "contact", "crossings", "apart"):
        assert res.plant_log[key].shape == (n, 4), key
    m = plant.metrics(res.plant_log, res.t)
    assert len(m["gap_crossings"]) == 4 and len(m["contact_loss_fraction"]) == 4
    assert (np.abs(res.plant_log["backlash"]) <= plant.alpha * (1 + 1e-9)).all()
    # drive velocities are the motors': at the start the links', later the motors rattle
    assert res.drive_velocity[0] == pytest.approx(robot.drive_velocity(ref.pose[0],
                                                                       ref.velocity[0]))
    assert not np.allclose(res.drive_velocity[1:], [robot.drive_velocity(y, v) for y, v in
                                                    zip(res.pose[1:], res.velocity[1:])])
