"""Task spaces of any size above the robot: the generic paths on an analytic robot (m = 2,
prismatic drives) and the generic plants against the compiled ones on the native robot."""

from __future__ import annotations

import numpy as np
import pytest
from analytic_robots import PointMassRobot, Unpacked
from scipy.optimize import linprog

from antibacklash.allocation import distribute, sign_patterns
from antibacklash.control import GPC, IDC, SMC
from antibacklash.errors import ConfigError, PathConfigError
from antibacklash.plants import BacklashPlant, RigidPlant
from antibacklash.robot import TASKS, Coordinate, ParallelRobot, Robot
from antibacklash.simulation import simulate
from antibacklash.timing import fastest_law, feasible_forces
from antibacklash.timing.forces import _zonotope_any, zonotope
from antibacklash.trajectory import Line, Path, default_reference, trapezoidal


@pytest.fixture(scope="module")
def robot():
    return PointMassRobot.regular(3, drive_inertia=0.05)


@pytest.fixture(scope="module")
def reference():
    """A short line of the default path, from rest to rest (0.2 s)."""
    return Path([Line((0.0, -0.08), (0.05, -0.08))]).sample(trapezoidal(0.5, 5.0), 1e-3)


def test_the_analytic_robot_meets_the_interface(robot):
    assert isinstance(robot, ParallelRobot)
    assert (robot.m, robot.n, robot.redundancy) == (2, 3, 1)
    pose, vel, u = np.array([0.05, -0.02]), np.array([0.3, -0.1]), np.array([1.0, -2.0, 0.5])
    f, b = robot.dynamics(pose, vel)
    assert f.shape == (2,) and b.shape == (2, 3)
    np.testing.assert_allclose(b @ robot.null_space(pose), 0.0, atol=1e-14)
    # the link side without drive mass: B = [e_1 .. e_n] / M, f = -g
    side = robot.link_side()
    f0, b0 = side.dynamics(pose, vel)
    np.testing.assert_allclose(b0, robot.actuator_jacobian(pose).T / robot.mass, rtol=1e-14)
    np.testing.assert_allclose(f0, -side.gravity, atol=1e-15)
    # energy balance: d/dt T = u . L' (no gravity)
    h = 1e-6
    acc = robot.acceleration(pose, vel, u)
    dt = (robot.kinetic_energy(pose + h * vel, vel + h * acc)
          - robot.kinetic_energy(pose - h * vel, vel - h * acc)) / (2 * h)
    assert dt == pytest.approx(u @ robot.drive_velocity(pose, vel), rel=1e-6)


@pytest.mark.parametrize("n", [3, 4])
@pytest.mark.parametrize("method", ["optimal", "qp", "paper", "rate-qp", "barrier"])
def test_distribute_on_a_2_x_n_system_keeps_the_sign_pattern(n, method):
    robot = PointMassRobot.regular(n)
    if method == "paper" and n != 3:
        pytest.skip("the paper's steps are for one redundant drive")
    pose = np.array([0.04, 0.03])
    f, b = robot.dynamics(pose, np.zeros(2))
    rhs = np.array([0.7, -0.4]) + f
    pattern = np.sign(robot.null_space(pose)[:, 0]) if n == 3 else np.ones(n)
    if n == 4:  # a pattern some null-space direction reaches
        N = robot.null_space(pose)
        pattern = np.sign(N @ np.array([1.0, 0.3]))
    rl = 2.0 * pattern
    a = distribute(b, rhs, rl, method)
    np.testing.assert_allclose(b @ a.u, rhs, atol=1e-9)
    assert a.feasible and np.all(pattern * a.u >= 2.0 - 1e-9)


def _sign_keeping_lp(B, b, lo, hi) -> bool:
    """Whether some u in [lo, hi] gives B u = b (HiGHS, independent of the zonotope code)."""
    res = linprog(np.zeros(B.shape[1]), A_eq=B, b_eq=b, bounds=list(zip(lo, hi)), method="highs")
    return res.status == 0


def test_feasible_forces_of_m_2_are_the_forces_a_linear_program_finds(robot):
    pose = np.array([0.03, -0.05])
    rl, lb, ub = -np.ones(3), -40.0, 40.0
    F, g = feasible_forces(robot, pose, rl, lb, ub)
    _, B = robot.dynamics(pose, np.zeros(2))
    lo, hi = np.full(3, lb), -np.ones(3)
    rng = np.random.default_rng(3)
    inside = 0
    for b in rng.uniform(-20, 20, size=(80, 2)):
        margin = float((F @ b - g).max())
        if abs(margin) < 1e-6:
            continue
        assert (margin < 0) == _sign_keeping_lp(B, b, lo, hi)
        inside += margin < 0
    assert 5 < inside < 75


@pytest.mark.parametrize("m, n", [(3, 5), (4, 6), (2, 5)])
def test_the_general_zonotope_is_the_image_of_the_box(m, n):
    """Facets from (m - 1)-subsets of columns; for m = 3 the same set as the pairwise form."""
    rng = np.random.default_rng(m * 10 + n)
    B = rng.normal(size=(m, n))
    lo, hi = -rng.uniform(0.5, 2, n), rng.uniform(0.5, 2, n)
    c, G = B @ (0.5 * (lo + hi)), B * (0.5 * (hi - lo))
    F, h = _zonotope_any(G, c)
    F3, h3 = zonotope(B, lo, hi)
    for b in rng.normal(scale=2.5, size=(60, m)):
        margin = float((F @ b - h).max())
        if abs(margin) < 1e-7:
            continue
        assert (margin < 0) == _sign_keeping_lp(B, b, lo, hi)
        assert (margin < 0) == (float((F3 @ b - h3).max()) < 0)


def test_fastest_law_for_m_2_keeps_every_force_realisable(robot):
    """Every sampled force of the law is realisable with each drive in its box (HiGHS, up to the
    law's interpolation between grid points), and 10 % faster is not: time optimal."""
    path = Path([Line((0.0, -0.05), (0.1, 0.05))], psi=0.0)
    rl, lb = -0.5 * np.ones(3), -6.0
    law = fastest_law(path, robot, rl, lb, 6.0, grid=100)
    ref = path.sample(law, 1e-3).for_task(robot.task)
    lo, hi = np.full(3, lb), -0.5 * np.ones(3)
    tol = 0.02  # N: the law is feasible at the grid points, close to it between them

    def realisable(k, speed):
        f, B = robot.dynamics(ref.pose[k], speed * ref.velocity[k])
        return _sign_keeping_lp(B, speed**2 * ref.acceleration[k] + f, lo - tol, hi + tol)

    samples = range(0, len(ref.t), 8)
    assert all(realisable(k, 1.0) for k in samples)
    assert not all(realisable(k, 1.1) for k in samples)


def test_sign_patterns_rank_the_two_null_space_patterns_first(robot, reference):
    pats = sign_patterns(robot, reference, 1.0)
    feasible = [tuple(p.pattern) for p in pats if p.feasible]
    assert set(feasible) == {(-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)}


@pytest.mark.slow
@pytest.mark.parametrize("controller, method", [(IDC, "optimal"), (SMC, "optimal"),
                                                 (GPC, "qp"), (GPC, "preload")])
def test_controllers_track_with_antibacklash_on_an_m_2_prismatic_robot(robot, reference,
                                                                      controller, method):
    rl = sign_patterns(robot, reference, 1.0)[0].rl
    res = simulate(RigidPlant(robot), controller(robot, antibacklash=method, rl=rl), reference)
    m = res.metrics()
    assert not res.partial and res.pose.shape == (len(reference), 2)
    assert m["sign_changes"] == [0, 0, 0] and m["infeasible_steps"] == 0
    # the paper's box-constrained GPC does not use the redundancy: its tracking suffers
    assert m["max_error_position_mm"] < (1.0 if method == "qp" else 0.05)
    assert m["max_error_angle_mrad"] == 0.0
    assert [name for name, _, _ in res.columns()][1:3] == ["x_m", "y_m"]
    assert "u1_N" in [name for name, _, _ in res.columns()]


def test_gpc_weights_default_from_the_coordinate_kinds(robot):
    assert GPC(robot, rl=-np.ones(3)).weights.tolist() == [1.0, 1.0]
    assert GPC(Robot.default()).weights.tolist() == [1.0, 1.0, 0.01]
    assert IDC(robot, rl=-np.ones(3), kp=[1e4, 2e4]).gains[0].tolist() == [1e4, 2e4]
    with pytest.raises(ConfigError, match="kp: expected one value or 2 of them"):
        IDC(robot, rl=-np.ones(3), kp=[1e4, 2e4, 3e4])


def test_generic_rigid_plant_agrees_with_the_compiled_one():
    native = Robot.default()
    ref = default_reference().head(0.15)
    a = simulate(RigidPlant(native), IDC(native, antibacklash="optimal"), ref)
    b = simulate(RigidPlant(Unpacked(native)), IDC(native, antibacklash="optimal"), ref)
    np.testing.assert_allclose(b.pose, a.pose, rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.u, a.u, rtol=0, atol=1e-9)


@pytest.mark.slow
def test_generic_backlash_plant_agrees_with_the_compiled_one():
    native = Robot.default()
    ref = default_reference().head(0.08)
    a = simulate(BacklashPlant(native), IDC(native, antibacklash="optimal"), ref)
    b = simulate(BacklashPlant(Unpacked(native)), IDC(native, antibacklash="optimal"), ref)
    np.testing.assert_allclose(b.pose, a.pose, rtol=0, atol=1e-11)
    np.testing.assert_array_equal(b.plant_log["contact"], a.plant_log["contact"])
    assert b.metrics()["gap_crossings"] == a.metrics()["gap_crossings"]


def test_backlash_plant_runs_prismatic_drives(robot):
    plant = BacklashPlant(robot)
    assert plant.layout.size == 4 + 9 and plant.motor_inertia.tolist() == [0.05] * 3
    plant.reset(np.array([0.02, 0.01]))
    pose, vel = plant.step(np.array([-1.0, -1.0, -1.0]), 1e-3)
    assert pose.shape == (2,) and np.isfinite(plant.energy())
    with pytest.raises(ConfigError, match="motor_inertia"):
        BacklashPlant(robot.link_side())


def test_a_robot_of_another_task_cannot_follow_a_planar_path(reference):
    class Spatial(PointMassRobot):
        task = TASKS["translation"]

    with pytest.raises(PathConfigError, match="the paths are planar"):
        reference.for_task(Spatial.task)
    turning = Path([Line((0.0, 0.0), (0.1, 0.0))], psi=(0.0, 0.1)).sample(trapezoidal(0.5, 5.0))
    with pytest.raises(PathConfigError, match="psi = 0"):
        turning.for_task(TASKS["planar-xy"])
    with pytest.raises(PathConfigError, match="psi = 0"):
        robot = PointMassRobot.regular(3)
        simulate(RigidPlant(robot), IDC(robot, rl=-np.ones(3)), turning)
    assert reference.for_task(TASKS["planar"]) is reference
    assert Coordinate("z", "position").unit == "m"


def test_figures_draw_a_robot_of_another_task(robot, reference):
    from matplotlib.figure import Figure

    from antibacklash.reporting.figures import torques_figure, tracking_figure
    from antibacklash.reporting.trajectory import draw_robot

    short = reference[:30]
    runs = [simulate(RigidPlant(robot), IDC(robot, antibacklash=ab, rl=-np.ones(3)), short)
            for ab in ("none", "optimal")]
    fig = tracking_figure(runs)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "position error $|e_{xy}|$ [mm]" in labels
    assert any("no angle coordinate" in label for label in labels)
    fig = torques_figure(*runs)
    assert "$u_{1}$ [N]" in [ax.get_ylabel() for ax in fig.axes]
    ax = Figure().add_subplot()
    draw_robot(ax, robot, robot.home)
    assert len(ax.lines) == robot.n + 1
