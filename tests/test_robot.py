"""The robot model: parameters, kinematics, and agreement of the reduced and mixed dynamics."""

import copy
import math

import numpy as np
import pytest
from conftest import five_leg_parameters, random_states

from antibacklash import RobotConfigError, UnreachablePoseError
from antibacklash.robot import Robot, default_parameters

SCHEMA_LEG_KEYS = {"base", "anchor", "l1", "l2", "m1", "m2", "c1", "c2", "i1", "i2",
                   "rotor_inertia", "elbow"}


# ------------------------------------------------------------------------------- parameters
def test_default_robot_has_the_design_numbers(robot):
    d = robot.to_dict()
    assert set(d) == {"name", "gravity", "platform", "legs"}
    assert d["platform"] == {"mass": 5.0, "inertia": 0.05}
    assert d["gravity"] == [0.0, 0.0]
    assert [leg["base"] for leg in d["legs"]] == [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    for leg in d["legs"]:
        assert set(leg) == SCHEMA_LEG_KEYS
        assert math.hypot(*leg["anchor"]) == pytest.approx(0.1)
        # anchors on the same diagonals as the bases
        assert np.sign(leg["anchor"]).tolist() == np.sign(leg["base"]).tolist()
        assert (leg["l1"], leg["l2"], leg["m1"], leg["m2"]) == (0.45, 0.45, 2.0, 1.5)
        assert (leg["c1"], leg["c2"], leg["rotor_inertia"], leg["elbow"]) == (0.225, 0.225, 0.01, 1)
        # uniform links: i = m l^2 / 12 about the centre of mass
        assert leg["i1"] == pytest.approx(2.0 * 0.45**2 / 12)
        assert leg["i2"] == pytest.approx(1.5 * 0.45**2 / 12)
    assert robot.n == 4 and robot.redundancy == 1


def test_dict_and_toml_round_trip(robot, tmp_path):
    d = robot.to_dict()
    assert Robot.from_dict(d).to_dict() == d
    assert all(isinstance(v, float) for leg in d["legs"] for k, v in leg.items() if k not in
               ("base", "anchor", "elbow"))
    path = tmp_path / "r.toml"
    robot.to_toml(path)
    assert Robot.from_toml(path).to_dict() == d


def _broken(mutate):
    d = copy.deepcopy(default_parameters())
    mutate(d)
    return d


@pytest.mark.parametrize("mutate, key, fragment", [
    (lambda d: d.update(colour="red"), "colour", "unknown key"),
    (lambda d: d["legs"][1].update(spring=1.0), "legs[1].spring", "unknown key"),
    (lambda d: d["legs"][2].pop("l2"), "legs[2].l2", "missing key"),
    (lambda d: d.pop("platform"), "platform", "missing key"),
    (lambda d: d["legs"][0].update(l1=0.0), "legs[0].l1", "> 0"),
    (lambda d: d["legs"][3].update(m2=-1.5), "legs[3].m2", "> 0"),
    (lambda d: d["legs"][1].update(i1=0), "legs[1].i1", "> 0"),
    (lambda d: d["legs"][1].update(rotor_inertia=-0.01), "legs[1].rotor_inertia", "> 0"),
    (lambda d: d["platform"].update(mass=0.0), "platform.mass", "> 0"),
    (lambda d: d["platform"].update(inertia=float("nan")), "platform.inertia", "finite"),
    (lambda d: d["legs"][0].update(base=[float("inf"), 0.0]), "legs[0].base[0]", "finite"),
    (lambda d: d["legs"][0].update(c1=0.5), "legs[0].c1", "centre of mass"),
    (lambda d: d.update(legs=d["legs"][:2]), "legs", "at least 3 legs"),
    (lambda d: d["legs"][2].update(elbow=0), "legs[2].elbow", "one of 1, -1"),
    (lambda d: d["legs"][2].update(elbow=True), "legs[2].elbow", "one of 1, -1"),
    (lambda d: d["legs"][1].update(l1=0.3, l2=0.3, c1=0.15, c2=0.15), "legs[1]", "home pose (0, 0, 0) is unreachable"),
    (lambda d: d["legs"][0].update(l1="long"), "legs[0].l1", "a number"),
])
def test_validation_names_key_and_problem(mutate, key, fragment):
    with pytest.raises(RobotConfigError) as info:
        Robot.from_dict(_broken(mutate))
    msg = str(info.value)
    assert msg.startswith(key + ":"), msg
    assert fragment in msg
    assert isinstance(info.value, ValueError)


def test_toml_errors_name_the_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(Robot.default().to_toml().replace("m2 = 1.5", "m2 = -1.5", 1))
    with pytest.raises(RobotConfigError, match=r"bad.toml: legs\[0\].m2: expected a number > 0"):
        Robot.from_toml(path)
    path.write_text("name = [")
    with pytest.raises(RobotConfigError, match="bad.toml.*not valid TOML"):
        Robot.from_toml(path)


# ------------------------------------------------------------------------------- kinematics
def test_inverse_forward_round_trip(robot, robot5, rng):
    for r in (robot, robot5):
        for pose, _ in random_states(r, 50, rng):
            phi, theta = r.inverse_kinematics(pose)
            # the loop closes
            s = np.concatenate((phi, theta, pose))
            assert np.abs(r.constraints(s)).max() < 1e-12
            guess = pose + rng.uniform(-0.02, 0.02, 3)
            assert np.abs(r.forward_kinematics(phi, guess=guess) - pose).max() < 1e-10


def test_unreachable_pose_names_the_leg(robot):
    with pytest.raises(UnreachablePoseError) as info:
        robot.inverse_kinematics([0.6, 0.0, 0.0])
    assert info.value.leg in (0, 3)  # the legs on the far side cannot stretch so far
    assert f"leg {info.value.leg + 1}" in str(info.value) and "x=0.6" in str(info.value)


def test_actuator_jacobian_matches_finite_differences(robot, robot5, rng):
    h = 1e-6
    for r in (robot, robot5):
        for pose, _ in random_states(r, 20, rng):
            fd = np.column_stack([(r.inverse_kinematics(pose + h * e)[0]
                                   - r.inverse_kinematics(pose - h * e)[0]) / (2 * h)
                                  for e in np.eye(3)])
            ja = r.actuator_jacobian(pose)
            assert np.allclose(ja, fd, rtol=1e-6, atol=1e-7)


def test_input_matrix_rank_and_null_space(robot, robot5, rng):
    for r in (robot, robot5):
        for pose, vel in random_states(r, 20, rng):
            _, b = r.dynamics(pose, vel)
            assert b.shape == (3, r.n)
            assert np.linalg.matrix_rank(b) == 3
            ns = r.null_space(pose)
            assert ns.shape == (r.n, r.n - 3)
            assert np.allclose(ns.T @ ns, np.eye(r.n - 3), atol=1e-12)
            assert np.abs(b @ ns).max() < 1e-12 * np.abs(b).max()
            assert np.abs(r.actuator_jacobian(pose).T @ ns).max() < 1e-10


def test_null_space_sign_pattern_over_the_design_box(robot):
    """docs/design.md, section 3: +-[-1, 1, -1, 1] over |x| <= 0.2 m, |y| <= 0.1 m, psi = 0."""
    expected = np.array([-1, 1, -1, 1])
    for x in np.linspace(-0.2, 0.2, 21):
        for y in np.linspace(-0.1, 0.1, 11):
            pattern = robot.null_sign_pattern((x, y, 0.0))
            assert np.array_equal(pattern, expected) or np.array_equal(pattern, -expected), (x, y)


def test_transmission_is_the_leg_sine(robot):
    phi, theta = robot.inverse_kinematics([0.05, 0.02, 0.1])
    assert np.allclose(robot.transmission([0.05, 0.02, 0.1]), np.abs(np.sin(theta - phi)))


# ------------------------------------------------------------------------------- dynamics
def _mixed_yddot(r, pose, vel, u):
    s = r.coordinates(pose)
    sd = r.velocity_map(pose) @ vel
    sdd, _ = r.mixed_acceleration(s, sd, u)
    return sdd[-3:]


@pytest.mark.parametrize("params", [default_parameters, five_leg_parameters])
@pytest.mark.parametrize("gravity", [(0.0, 0.0), (0.5, -9.81)])
def test_reduced_and_mixed_forms_agree(params, gravity, rng):
    d = params()
    d["gravity"] = list(gravity)
    r = Robot.from_dict(d)
    for pose, vel in random_states(r, 100, rng):
        u = rng.uniform(-5, 5, r.n)
        f, b = r.dynamics(pose, vel)
        reduced = -f + b @ u
        mixed = _mixed_yddot(r, pose, vel, u)
        assert np.abs(reduced - mixed).max() <= 1e-9 * max(1.0, np.abs(mixed).max())
        assert np.allclose(r.acceleration(pose, vel, u), reduced, rtol=1e-12, atol=1e-12)


def test_mass_matrix_is_symmetric_positive_definite_and_matches_r_t_m_r(robot5, rng):
    for pose, _ in random_states(robot5, 20, rng):
        m_r = robot5.mass_matrix(pose)
        assert np.allclose(m_r, m_r.T, atol=1e-12)
        assert np.linalg.eigvalsh(m_r).min() > 0
        big_r = robot5.velocity_map(pose)
        m = robot5.mass_matrix_mixed(robot5.coordinates(pose))
        assert np.allclose(m_r, big_r.T @ m @ big_r, rtol=1e-12, atol=1e-12)


def test_velocity_map_satisfies_the_velocity_constraint(robot, rng):
    for pose, vel in random_states(robot, 20, rng):
        s = robot.coordinates(pose)
        sd = robot.velocity_map(pose) @ vel
        assert np.abs(robot.constraint_jacobian(s) @ sd).max() < 1e-12


def test_bad_state_shapes_raise(robot):
    with pytest.raises(ValueError, match="velocity: expected"):
        robot.dynamics([0, 0, 0], [0, 0])
    with pytest.raises(ValueError, match="u: expected 4 drive torques"):
        robot.acceleration([0, 0, 0], [0, 0, 0], [1, 2, 3])


# ------------------------------------------------------------------ the seams of the robot
def test_dynamics_checks_its_inputs_in_the_compiled_call(robot):
    """f and B are the columns of M_r^-1 [h, J_a^T] (solve3) bit for bit; any array-like input
    gives the same; a wrong length or a non-finite value is an ArgumentError naming it."""
    from antibacklash.errors import ArgumentError
    from antibacklash.robot import kernels as kn

    pose, vel = np.array([0.05, -0.03, 0.02]), np.array([0.3, -0.2, 0.1])
    m_r, h, ja, bad = kn.reduced_terms(pose, vel, *robot.packed())
    sol = kn.solve3(m_r, np.ascontiguousarray(np.column_stack((h, ja.T))))
    f0, b0 = sol[:, 0], sol[:, 1:]
    assert bad == -1
    f, b = robot.dynamics(pose, vel)
    np.testing.assert_array_equal(f, f0)
    np.testing.assert_array_equal(b, b0)
    assert b.shape == (3, 4) and b.flags.c_contiguous and not np.shares_memory(f, b)
    strided = np.zeros(6)
    strided[::2] = pose
    frozen = pose.copy()
    frozen.flags.writeable = False
    for p, v in ((list(pose), tuple(vel)), (strided[::2], vel), (frozen, vel)):
        f, b = robot.dynamics(p, v)
        np.testing.assert_array_equal(f, f0)
        np.testing.assert_array_equal(b, b0)
    for bad, match in (([0.0, 0.0], "expected"), ([0.0, np.nan, 0.0], "finite"),
                       (np.array([np.inf, 0.0, 0.0]), "finite"), (np.zeros((3, 1)), "expected"),
                       (np.zeros(3, dtype=int), None)):
        for name, args in (("pose", (bad, vel)), ("velocity", (pose, bad))):
            if match is None:  # another dtype is converted, not refused
                robot.dynamics(*args)
                continue
            with pytest.raises(ArgumentError, match=f"{name}: expected"):
                robot.dynamics(*args)
    with pytest.raises(UnreachablePoseError, match="leg 1"):
        robot.dynamics(np.array([1.0, 1.0, 0.0]), vel)


def test_parameters_module_reads_checks_and_scales(robot, tmp_path):
    from antibacklash.robot import parameters as rp

    d = rp.default_parameters()
    assert set(d["legs"][0]) == set(rp.LEG_KEYS) == SCHEMA_LEG_KEYS
    assert rp.validate_parameters(d) == robot.to_dict()
    text = rp.parameters_to_toml(robot.to_dict(), tmp_path / "r.toml")
    assert rp.read_parameters(tmp_path / "r.toml") == robot.to_dict()
    assert "[[legs]]" in text
    scaled = rp.scaled_parameters(d, m2=2.0, platform_mass=0.5)
    assert scaled["legs"][3]["m2"] == 2.0 * d["legs"][3]["m2"] and d["legs"][3]["m2"] == 1.5
    assert scaled["platform"]["mass"] == 2.5
    with pytest.raises(TypeError, match="unexpected parameter 'elbow'"):
        rp.scaled_parameters(d, elbow=2.0)
    with pytest.raises(RobotConfigError, match="legs"):
        rp.validate_parameters({**d, "legs": d["legs"][:2]})


def test_the_mixed_module_is_what_the_robot_methods_give(robot5, rng):
    from antibacklash.robot import mixed

    pose, vel = random_states(robot5, 1, rng)[0]
    s = mixed.coordinates(robot5, pose)
    sd = robot5.velocity_map(pose) @ vel
    u = np.linspace(-1.0, 1.0, 5)
    np.testing.assert_array_equal(s, robot5.coordinates(pose))
    np.testing.assert_array_equal(mixed.mass_matrix_mixed(robot5, s), robot5.mass_matrix_mixed(s))
    np.testing.assert_array_equal(mixed.forces_mixed(robot5, s, sd), robot5.forces_mixed(s, sd))
    np.testing.assert_array_equal(mixed.constraint_jacobian(robot5, s),
                                  robot5.constraint_jacobian(s))
    np.testing.assert_array_equal(mixed.input_matrix(robot5), robot5.input_matrix)
    sdd, lam = mixed.mixed_acceleration(robot5, s, sd, u)
    assert sdd.shape == (13,) and lam.shape == (10,)
    np.testing.assert_allclose(sdd[10:], robot5.acceleration(pose, vel, u), rtol=1e-8, atol=1e-9)
    assert np.abs(mixed.constraints(robot5, s)).max() < 1e-12
