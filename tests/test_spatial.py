"""Spatial tasks: SO(3) orientation (rotation module), 3-D path segments with an orientation
schedule, the controllers' orientation feedback on SO(3), and closed-loop runs on an analytic
eight-leg rigid body (tests/analytic_robots.py) without Pinocchio."""

from __future__ import annotations

import math

import numpy as np
import pytest
from analytic_robots import RigidBodyRobot
from scipy.spatial.transform import Rotation

from antibacklash.cli import main
from antibacklash.control import GPC, IDC, SMC
from antibacklash.control.base import pose_difference
from antibacklash.errors import PathConfigError, UnreachablePoseError
from antibacklash.plants import RigidPlant
from antibacklash.robot import TASKS
from antibacklash.simulation import simulate
from antibacklash.trajectory import (
    Arc,
    Arc3,
    Helix,
    Line,
    Path,
    Reference,
    SpatialOrientation,
    path_from_dict,
    smooth,
    trapezoidal,
)
from antibacklash.trajectory.rotation import (
    log_error,
    rotation_matrix,
    rpy_error,
    rpy_from_matrix,
    rpy_jacobian,
    rpy_jacobian_derivative,
    slerp,
)

RNG = np.random.default_rng(20261218)


def _random_rpy(count: int) -> np.ndarray:
    a = RNG.uniform(-math.pi, math.pi, (count, 3))
    a[:, 1] *= 0.45  # |ry| < 0.45 pi: away from the singularity of the angles
    return a


# ------------------------------------------------------------------------------ rotation
def test_log_error_is_scipys_rotation_vector_of_rd_transpose_r():
    rd, r = _random_rpy(400), _random_rpy(400)
    # rotations near pi too (the closed form hands them to SciPy)
    axes = RNG.normal(size=(50, 3))
    turns = 3.1 * axes / np.linalg.norm(axes, axis=1)[:, None]
    r[:50] = (Rotation.from_euler("xyz", rd[:50]) * Rotation.from_rotvec(turns)).as_euler("xyz")
    want = (Rotation.from_euler("xyz", rd).inv() * Rotation.from_euler("xyz", r)).as_rotvec()
    np.testing.assert_allclose(log_error(rd, r), want, atol=1e-12)
    np.testing.assert_allclose(rotation_matrix(rd), Rotation.from_euler("xyz", rd).as_matrix(),
                               atol=1e-15)
    np.testing.assert_allclose(rpy_from_matrix(rotation_matrix(rd)), rd, atol=1e-12)
    # R = Rz Ry Rx
    x, y, z = rd[0]
    rz = Rotation.from_rotvec([0, 0, z]).as_matrix()
    ry = Rotation.from_rotvec([0, y, 0]).as_matrix()
    rx = Rotation.from_rotvec([x, 0, 0]).as_matrix()
    np.testing.assert_allclose(rotation_matrix(rd[0]), rz @ ry @ rx, atol=1e-15)


def test_the_angles_are_pinocchios_rpy():
    pin = pytest.importorskip("pinocchio")
    for a, v in zip(_random_rpy(10), RNG.normal(size=(10, 3))):
        np.testing.assert_allclose(rotation_matrix(a), pin.rpy.rpyToMatrix(*a), atol=1e-15)
        np.testing.assert_allclose(rpy_jacobian(a), pin.rpy.computeRpyJacobian(a, pin.WORLD),
                                   atol=1e-15)
        np.testing.assert_allclose(rpy_from_matrix(pin.rpy.rpyToMatrix(*a)), a, atol=1e-12)
        np.testing.assert_allclose(rpy_jacobian_derivative(a, v),
                                   pin.rpy.computeRpyJacobianTimeDerivative(a, v, pin.WORLD),
                                   atol=1e-15)


def test_slerp_meets_its_ends_at_a_constant_angular_rate():
    a, b = _random_rpy(2)
    u = np.linspace(0.0, 1.0, 41)
    path = slerp(a, b, u)
    np.testing.assert_allclose(path[0], a, atol=1e-12)
    np.testing.assert_allclose(log_error(path[-1], b), 0.0, atol=1e-12)
    steps = log_error(path[:-1], path[1:])             # each step in the moving frame
    np.testing.assert_allclose(np.linalg.norm(steps, axis=1),
                               np.linalg.norm(log_error(a, b)) / 40, rtol=1e-9)
    np.testing.assert_allclose(steps, np.broadcast_to(steps[0], steps.shape), atol=1e-12)  # one axis


def test_rpy_error_of_a_small_rotation_lies_along_its_axis():
    rd = _random_rpy(1)[0]
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    r = rpy_from_matrix(Rotation.from_rotvec(1e-3 * axis).as_matrix() @ rotation_matrix(rd))
    # E(rpy) rpy_error is the world rotation vector of R R_d^T
    np.testing.assert_allclose(rpy_jacobian(r) @ rpy_error(rd, r), 1e-3 * axis, atol=1e-15)
    np.testing.assert_allclose(rotation_matrix(rd) @ log_error(rd, r), 1e-3 * axis, atol=1e-15)
    # the controllers' error: y_d - y, the angles on SO(3), the positions as they are
    y_d = np.concatenate(([0.1, 0.2, 0.3], rd))
    y = np.concatenate(([0.1, 0.25, 0.3], r))
    e = pose_difference(y_d, y, slice(3, 6))
    np.testing.assert_allclose(e[:3], [0.0, -0.05, 0.0], atol=1e-15)
    np.testing.assert_allclose(rpy_jacobian(r) @ e[3:], -1e-3 * axis, atol=1e-15)
    # an angle wrap is no error: rz = pi - d against -pi + d is a turn of 2 d
    near = pose_difference(np.array([0, 0, 0, 0.0, 0.0, math.pi - 1e-3]),
                           np.array([0, 0, 0, 0.0, 0.0, -math.pi + 1e-3]), slice(3, 6))
    np.testing.assert_allclose(near[3:], [0.0, 0.0, -2e-3], atol=1e-12)
    planar = np.array([0.1, 0.2, 0.3])
    assert np.array_equal(pose_difference(planar, planar[::-1], None), planar - planar[::-1])


def test_idc_feedback_turns_about_the_axis_of_the_orientation_error():
    robot = RigidBodyRobot.eight_legs()
    ref = Path([Line((0.0, 0.0, 0.5), (0.001, 0.0, 0.5))],
               orientation=(0.0, 0.0, 0.0)).sample(trapezoidal(0.1, 1.0), 1e-3)
    idc = IDC(robot, kd=0.0, rl=np.zeros(8))
    idc.reset(ref)
    axis = np.array([1.0, 2.0, -2.0]) / 3.0
    rpy = rpy_from_matrix(Rotation.from_rotvec(2e-3 * axis).as_matrix())
    pose = np.concatenate((ref.pose[0, :3], rpy))
    alloc = idc.step(0, pose, np.zeros(6))
    f, b = robot.dynamics(pose, np.zeros(6))
    q = b @ alloc.u - f                           # the commanded acceleration
    turn = rpy_jacobian(rpy) @ q[3:]              # as a world angular acceleration
    np.testing.assert_allclose(turn, -1e4 * 2e-3 * axis, rtol=1e-9)


# ------------------------------------------------------------------------------ 3-D paths
CENTRE = np.array([0.0, 0.0, 0.5])
NORMAL = np.array([0.0, 1.0, 1.0]) / math.sqrt(2.0)


def spatial_path(**kwargs) -> Path:
    """A line, a quarter circle in a tilted plane and a helix, with stops at both corners."""
    line = Line(CENTRE + [-0.02, 0.0, 0.0], CENTRE + [0.03, 0.0, 0.0])
    arc = Arc3(CENTRE, 0.03, NORMAL, 0.0, math.pi / 2)
    helix = Helix(arc.end + [0.0, 0.0, 0.0] - [0.02, 0.0, 0.0], 0.02, [0, 0, 1], 0.01, 0.5)
    orient = kwargs.pop("orientation", SpatialOrientation.smooth(
        [[0.0, 0.0, 0.0], [0.04, -0.03, 0.08], [0.0, 0.05, -0.02], [0.02, 0.0, 0.0]]))
    return Path([line, arc, helix], orientation=orient, stops=[1, 2], **kwargs)


def test_3d_segments_lie_on_their_curves_with_exact_derivatives():
    arc = Arc3(CENTRE, 0.03, [0, 2, 2], 0.3, -1.2)
    helix = Helix(CENTRE, 0.02, [1, 0, 1], 0.015, -1.25, start_angle=0.4)
    for seg in (arc, helix, Line(CENTRE, CENTRE + [0.01, -0.02, 0.03])):
        s = np.linspace(0.0, seg.length, 21)
        h = 1e-6
        inner = s[1:-1]
        fd = (seg.position(inner + h) - seg.position(inner - h)) / (2 * h)
        np.testing.assert_allclose(seg.tangent(inner), fd, atol=1e-8)
        np.testing.assert_allclose(np.linalg.norm(seg.tangent(s), axis=1), 1.0, atol=1e-14)
        fd2 = (seg.tangent(inner + h) - seg.tangent(inner - h)) / (2 * h)
        np.testing.assert_allclose(seg.curvature_vector(inner), fd2, atol=1e-6)
    p = arc.position(np.linspace(0.0, arc.length, 9))
    n = np.array([0, 1, 1]) / math.sqrt(2.0)
    np.testing.assert_allclose(np.linalg.norm(p - CENTRE, axis=1), 0.03, rtol=1e-14)
    np.testing.assert_allclose((p - CENTRE) @ n, 0.0, atol=1e-15)
    assert arc.length == pytest.approx(0.03 * 1.2)
    # the helix: radius about its axis, rising a pitch per turn, |turns| 2 pi sqrt(r^2 + h^2) long
    axis = np.array([1.0, 0.0, 1.0]) / math.sqrt(2.0)
    s = np.linspace(0.0, helix.length, 31)
    d = helix.position(s) - CENTRE
    rise = d @ axis
    np.testing.assert_allclose(np.linalg.norm(d - rise[:, None] * axis, axis=1), 0.02, rtol=1e-12)
    np.testing.assert_allclose(rise, 0.015 * 1.25 * s / helix.length, atol=1e-15)
    assert helix.length == pytest.approx(2 * math.pi * 1.25 * math.hypot(0.02, 0.015 / (2 * math.pi)))
    # normal +z: the planar arc at the centre's height
    flat = Arc3(CENTRE, 0.03, [0, 0, 1], 0.3, 1.0)
    assert np.allclose(flat.position(0.01), [0.03 * math.cos(0.3 + 0.01 / 0.03),
                                             0.03 * math.sin(0.3 + 0.01 / 0.03), 0.5])


def test_a_planar_arc_an_arc3_about_z_and_a_flat_helix_are_one_circle():
    """The three circular segments share their arc-length parameterisation: in the plane z = 0.5
    with the same start and sweep they give the same points, tangents and d^2 p/ds^2."""
    centre, radius, start, sweep = CENTRE[:2], 0.03, 0.3, -1.7
    arc = Arc(centre, radius, start, sweep)
    arc3 = Arc3(CENTRE, radius, [0, 0, 1], start, sweep)
    flat = Helix(CENTRE, radius, [0, 0, 1], 0.0, sweep / (2 * math.pi), start_angle=start)
    s = np.linspace(0.0, arc.length, 13)
    assert arc3.length == arc.length and flat.length == pytest.approx(arc.length, abs=1e-15)
    for seg in (arc3, flat):
        np.testing.assert_allclose(seg.angle(s), arc.angle(s), atol=1e-15)
        np.testing.assert_allclose(seg.position(s)[:, :2], arc.position(s), atol=1e-15)
        np.testing.assert_allclose(seg.position(s)[:, 2], 0.5, atol=1e-15)
        np.testing.assert_allclose(seg.tangent(s)[:, :2], arc.tangent(s), atol=1e-15)
        np.testing.assert_allclose(seg.curvature_vector(s)[:, :2], arc.curvature_vector(s),
                                   atol=1e-12)
        assert (seg.radius, seg.start_angle) == (radius, start)
        np.testing.assert_array_equal(seg.center, CENTRE)


def test_spatial_reference_matches_finite_differences_and_rests_at_stops():
    path = spatial_path()
    assert path.task == "spatial" and path.coordinates == TASKS_NAMES
    ref = path.sample(smooth(0.2, 2.0, 40.0), 5e-4)
    assert ref.pose.shape == (len(ref), 6) and ref.task == "spatial"
    dt = ref.period
    fd = (ref.pose[2:] - ref.pose[:-2]) / (2 * dt)
    np.testing.assert_allclose(ref.velocity[1:-1], fd, atol=2e-5)
    fd2 = (ref.velocity[2:] - ref.velocity[:-2]) / (2 * dt)
    np.testing.assert_allclose(ref.acceleration[1:-1], fd2, atol=1e-2 * np.abs(ref.acceleration).max())
    # rpy' = E^-1 omega: the angular velocity of the rotation matrices
    r = rotation_matrix(ref.pose[:, 3:])
    omega = np.array([Rotation.from_matrix(b @ a.T).as_rotvec() for a, b in zip(r[:-2], r[2:])])
    np.testing.assert_allclose(np.einsum("nij,nj->ni", rpy_jacobian(ref.pose[1:-1, 3:]),
                                         ref.velocity[1:-1, 3:]), omega / (2 * dt), atol=2e-5)
    # the orientation meets its values at the segment ends, and every stop is at rest
    for k, s_k in enumerate(path.boundaries):
        np.testing.assert_allclose(path.pose(s_k)[3:], path.rpy_knots[k], atol=1e-12)
    sched = path.schedule(ref.law)
    for j, stop in enumerate(path.stops, start=1):
        s, s_dot, _, _ = sched.evaluate(np.array([sched.start_times[j]]))
        assert s[0] == pytest.approx(path.boundaries[stop], abs=1e-12) and s_dot[0] == 0.0
        i = int(np.argmin(np.abs(ref.s - path.boundaries[stop])))
        np.testing.assert_allclose(ref.velocity[i], 0.0, atol=1e-6)  # the sample next to it
    np.testing.assert_allclose(ref.velocity[-1], 0.0, atol=1e-12)
    np.testing.assert_allclose(ref.speed, ref.s_dot, atol=1e-12)


TASKS_NAMES = ("x", "y", "z", "rx", "ry", "rz")


def test_schedule_rates_are_the_derivatives_of_the_angles_in_s():
    for law in (SpatialOrientation.slerp([[0.0, 0.0, 0.0], [0.3, -0.2, 0.5], [0.1, 0.2, -0.1],
                                          [0.0, 0.0, 0.0]]),
                SpatialOrientation.smooth([[0.1, 0.0, 0.0], [0.3, -0.2, 0.5], [0.1, 0.2, -0.1],
                                           [0.0, 0.1, 0.0]])):
        path = spatial_path(orientation=law)
        s = np.linspace(0.0, path.length, 50)[1:-1]
        s = s[np.min(np.abs(s[:, None] - path.boundaries[None]), axis=1) > 1e-4]
        h = 1e-6
        y, d1, d2 = path.geometry(s)
        np.testing.assert_allclose(d1, (path.pose(s + h) - path.pose(s - h)) / (2 * h), atol=1e-7)
        fd2 = (path.geometry(s + h)[1] - path.geometry(s - h)[1]) / (2 * h)
        np.testing.assert_allclose(d2, fd2, atol=1e-4 * max(1.0, np.abs(d2).max()))
    # slerp: a constant world angular rate inside each segment
    slerped = spatial_path(orientation=SpatialOrientation.slerp(
        [[0.0, 0.0, 0.0], [0.3, -0.2, 0.5], [0.1, 0.2, -0.1], [0.0, 0.0, 0.0]]))
    s = np.linspace(0.001, slerped.boundaries[1] - 0.001, 7)
    y, d1, _ = slerped.geometry(s)
    omega = np.einsum("nij,nj->ni", rpy_jacobian(y[:, 3:]), d1[:, 3:])
    np.testing.assert_allclose(omega, np.broadcast_to(omega[0], omega.shape), atol=1e-12)


def test_translation_paths_and_task_conversions():
    path = spatial_path(orientation=None)
    ref = path.sample(trapezoidal(0.2, 2.0), 1e-3)
    assert path.task == "translation" and ref.pose.shape[1] == 3
    assert ref.for_task(TASKS["translation"]) is ref
    spatial = ref.for_task(TASKS["spatial"])      # the identity orientation appended
    assert spatial.task == "spatial" and not spatial.pose[:, 3:].any()
    np.testing.assert_array_equal(spatial.pose[:, :3], ref.pose)
    with pytest.raises(PathConfigError, match="turns the platform"):
        spatial_path().sample(trapezoidal(0.2, 2.0), 1e-3).for_task(TASKS["translation"])
    with pytest.raises(PathConfigError, match="cannot follow them"):
        ref.for_task(TASKS["planar"])
    with pytest.raises(PathConfigError, match="3 elements"):
        Path.stadium().sample(trapezoidal(0.5, 5.0)).for_task(TASKS["translation"])
    with pytest.raises(PathConfigError, match="ry reaches 85 deg: the roll-pitch-yaw angles "
                                              "are singular"):
        spatial_path(orientation=SpatialOrientation.smooth(
            [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, math.radians(85.0), 0.0], [0.0, 0.0, 0.0]]))
    d = path_from_dict(spatial_path().to_dict())
    np.testing.assert_allclose(d.pose(np.linspace(0, d.length, 11)),
                               spatial_path().pose(np.linspace(0, d.length, 11)), atol=1e-15)


def test_reference_csv_round_trip_in_space(tmp_path):
    ref = spatial_path().sample(trapezoidal(0.2, 2.0), 5e-3)
    back = Reference.from_csv(ref.to_csv(tmp_path / "r.csv"))
    assert back.task == "spatial"
    np.testing.assert_allclose(back.acceleration, ref.acceleration, rtol=1e-10, atol=1e-12)
    assert (tmp_path / "r.csv").read_text().splitlines()[0].endswith("rz_ddot_rad_s2")


BAD = """
[path]
orientation = {{ type = "smooth", values = {values} }}
stops = [1]
[[path.segments]]
type = "line"
start = [0.0, 0.0, 0.5]
end = [0.05, 0.0, 0.5]
[[path.segments]]
type = "{kind}"
center = [0.0, 0.0, 0.5]
radius = {radius}
{extra}
"""
ARC = 'normal = {normal}\nstart_angle = 0.0\nsweep_deg = 90'
HELIX = 'axis = [0, 0, 1]\npitch = 0.01\nturns = 0.5'
GOOD_VALUES = "[[0, 0, 0], [0.1, 0, 0], [0, 0, 0]]"


@pytest.mark.parametrize("kind, radius, extra, values, needle", [
    ("arc3", 0.05, ARC.format(normal="[0, 0, 0]"), GOOD_VALUES,
     "path.segments[1].normal: expected a non-zero direction"),
    ("helix", -0.05, HELIX, GOOD_VALUES, "path.segments[1].radius: expected a number > 0"),
    ("arc3", 0.05, ARC.format(normal="[0, 0, 1]"), "[[0, 0, 0], [0.1, 0], [0, 0, 0]]",
     "path.orientation.values[1]: expected a list of 3 numbers"),
    ("arc3", 0.05, ARC.format(normal="[0, 0, 1]"), "[[0, 0, 0], [0, 0, 0]]",
     "path.orientation.values: expected 3 orientations"),
])
def test_bad_spatial_path_files_are_one_line_errors(tmp_path, capsys, kind, radius, extra,
                                                     values, needle):
    scn = tmp_path / "bad.toml"
    scn.write_text(BAD.format(kind=kind, radius=radius, extra=extra, values=values))
    assert main(["path", str(scn), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert str(scn) in err and needle in err


def test_reach_checks_name_the_leg():
    robot = RigidBodyRobot.eight_legs(min_length=0.3)
    path = Path([Line((0.0, 0.0, 0.5), (0.3, 0.0, 0.2))], orientation=(0.0, 0.0, 0.0))
    with pytest.raises(UnreachablePoseError, match=r"unreachable for leg \d: leg shorter") as exc:
        path.check_reach(robot)
    assert exc.value.leg is not None and ", z=" in str(exc.value) and "rz=0 rad" in str(exc.value)


# ------------------------------------------------------------------------ closed loop
def test_the_analytic_rigid_body_meets_the_interface():
    from antibacklash.robot import ParallelRobot

    body = RigidBodyRobot.eight_legs()
    assert isinstance(body, ParallelRobot) and (body.m, body.n, body.redundancy) == (6, 8, 2)
    pose = body.home + np.array([0.01, -0.02, 0.03, 0.1, -0.05, 0.2])
    vel = np.array([0.1, 0.2, -0.1, 0.5, -0.3, 0.4])
    u = np.arange(8) - 3.5
    f, b = body.dynamics(pose, vel)
    assert np.linalg.matrix_rank(b) == 6
    np.testing.assert_allclose(b @ body.null_space(pose), 0.0, atol=1e-14)
    np.testing.assert_allclose(body.mass_matrix(pose) @ b, body.actuator_jacobian(pose).T,
                               atol=1e-14)
    h = 1e-6
    jac = np.column_stack([(body.drive_positions(pose + h * e) - body.drive_positions(pose - h * e))
                           / (2 * h) for e in np.eye(6)])
    np.testing.assert_allclose(body.actuator_jacobian(pose), jac, atol=1e-8)
    # energy balance without gravity: d/dt T = u . L'
    acc = body.acceleration(pose, vel, u)
    rate = (body.kinetic_energy(pose + h * vel, vel + h * acc)
            - body.kinetic_energy(pose - h * vel, vel - h * acc)) / (2 * h)
    assert rate == pytest.approx(u @ body.drive_velocity(pose, vel), rel=1e-6)
    np.testing.assert_allclose(body.forward_kinematics(body.drive_positions(pose)), pose,
                               atol=1e-12)


@pytest.fixture(scope="module")
def robot():
    return RigidBodyRobot.eight_legs(gravity=(0.0, 0.0, -9.81))


@pytest.fixture(scope="module")
def short_reference():
    """A short spatial motion: a line in a tilted direction turning the platform, 0.12 s."""
    c = CENTRE
    path = Path([Line(c, c + [0.006, -0.004, 0.003])],
                orientation=SpatialOrientation.smooth([[0.0, 0.0, 0.0], [0.03, -0.02, 0.04]]))
    return path.sample(trapezoidal(0.1, 2.0), 1e-3)


def pattern(robot, pose) -> np.ndarray:
    """rl (1 N each) of the sign pattern of internal forces ``N y2`` whose smallest entry is
    largest: the null space is 2-D, its directions sampled every degree."""
    null = robot.null_space(pose)
    a = np.radians(np.arange(360))
    forces = null @ np.stack((np.cos(a), np.sin(a)))
    best = np.argmax(np.abs(forces).min(axis=0))
    return np.sign(forces[:, best])


@pytest.mark.parametrize("controller, methods", [(IDC, ("none", "optimal")),
                                                 (SMC, ("none", "optimal")),
                                                 (GPC, ("none", "preload"))])
def test_controllers_track_a_spatial_path_and_antibacklash_keeps_the_signs(
        robot, short_reference, controller, methods):
    rl = pattern(robot, short_reference.pose[0])
    runs = [simulate(RigidPlant(robot), controller(robot, antibacklash=m, rl=rl), short_reference)
            for m in methods]
    free, held = (r.metrics() for r in runs)
    for res, m in zip(runs, (free, held)):
        assert not res.partial and res.pose.shape == (len(short_reference), 6)
        assert m["max_error_position_mm"] < 0.05 and m["max_error_angle_mrad"] < 0.5
        assert m["max_error_psi_mrad"] == m["max_error_angle_mrad"]
        turn = np.linalg.norm(log_error(res.reference[:, 3:], res.pose[:, 3:]), axis=1)
        assert m["rms_error_angle_mrad"] == pytest.approx(np.sqrt(np.mean(turn**2)) * 1e3)
    assert sum(free["sign_changes"]) > 0
    assert held["sign_changes"] == [0] * 8 and held["infeasible_steps"] == 0
    assert held["min_margin_nm"] >= 0.0
    assert held["max_error_position_mm"] < 2 * free["max_error_position_mm"] + 1e-3


def test_idc_brings_an_orientation_error_back_along_its_axis(robot):
    """From a pose turned by 0.3 rad, IDC's SO(3) feedback turns the platform back about
    nearly that one axis: within 1 % of the turn (the E' rpy' term of the angles' dynamics
    bends it; a difference of the angles in the feedback bends it by 1.7 %)."""
    c = CENTRE
    ref = Path([Line(c, c + [1e-4, 0.0, 0.0])], orientation=(0.05, -0.1, 0.2)).sample(
        trapezoidal(0.1, 1.0), 1e-3)
    ref = ref.for_task(robot.task)
    ctl = IDC(robot, rl=np.array([-1.0, 1.0, 1.0, 1.0, -1.0, 1.0, 1.0, 1.0]))
    ctl.reset(ref)
    plant = RigidPlant(robot)
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    start = rpy_from_matrix(Rotation.from_rotvec(0.3 * axis).as_matrix()
                            @ rotation_matrix(ref.pose[0, 3:]))
    plant.reset(np.concatenate((ref.pose[0, :3], start)), np.zeros(6))
    errors = []
    for k in range(80):
        errors.append(rotation_matrix(ref.pose[-1, 3:]) @ log_error(ref.pose[-1, 3:],
                                                                    plant.pose[3:]))
        plant.step(ctl.step(k, plant.pose, plant.velocity).u, ref.period)
    errors = np.array(errors)
    size = np.linalg.norm(errors, axis=1)
    assert size[0] == pytest.approx(0.3, rel=1e-9) and size[-1] < 0.01 * size[0]
    along = errors @ axis
    off = np.linalg.norm(errors - along[:, None] * axis, axis=1)
    assert off.max() < 0.01 * size[0]


def test_a_turn_across_the_wrap_of_rz_is_tracked(robot):
    """rz from 3.0 to -3.0 rad is a turn of 0.28 rad through pi: the reference's angles jump by
    2 pi there, the controller's SO(3) error and the loop's divergence check do not."""
    c = CENTRE
    ref = Path([Line(c, c + [0.002, 0.0, 0.0])],
               orientation=SpatialOrientation.smooth([[0.0, 0.0, 3.0], [0.0, 0.0, -3.0]])).sample(
        trapezoidal(0.05, 1.0), 1e-3)
    assert np.abs(np.diff(ref.pose[:, 5])).max() > 6.0           # the jump of the angles
    res = simulate(RigidPlant(robot), IDC(robot, rl=pattern(robot, ref.pose[0])), ref)
    m = res.metrics()
    assert not res.partial and m["max_error_angle_mrad"] < 3.0     # of a 0.28 rad turn in 90 ms
    assert m["max_error_position_mm"] < 0.05
    from matplotlib.figure import Figure

    from antibacklash.simulation.plot import plot_orientation

    line = plot_orientation(res, Figure().add_subplot()).axes[0].lines[0].get_ydata()
    assert line.max() == pytest.approx(m["max_error_angle_mrad"])  # not the 2 pi of the angles
