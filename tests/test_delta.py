"""The four-arm Delta robot (examples/robots/delta4.toml): task "translation", m = 3, n = 4.

* y'' = B u - f agrees with Pinocchio's own constrained dynamics (``pin.constraintDynamics``
  with proximal settings, the fourth arm's dependent closure row included) at tree states whose
  velocities come from Pinocchio's constraint Jacobians, not from our projection;
* the overconstrained closures: 21 rows, 20 independent, chosen once; every row (the dropped one
  too) closes along the workspace and the platform keeps its orientation;
* the same tree read from the MJCF twin (delta4.xml, closures at sites) gives the same (f, B);
* the interface (inverse and forward kinematics, J_a against differences of the drive
  positions, null space, B of rank 3 and well conditioned over the workspace);
* bad descriptions get one line naming the file and the element.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="the Pinocchio front end needs the 'pin' package "
                          "(pip install 'antibacklash[pinocchio]')")

from antibacklash.errors import RobotConfigError, UnreachablePoseError  # noqa: E402
from antibacklash.robot import ParallelRobot, PinocchioRobot, load_robot  # noqa: E402

ROBOTS = Path(__file__).resolve().parents[1] / "examples" / "robots"


@pytest.fixture(scope="module")
def delta():
    return load_robot(ROBOTS / "delta4.toml")


def _poses(rng, count, radius=0.12, z=(-0.48, -0.32)):
    """Poses in a cylinder around the axis (m), with velocities (m/s)."""
    for _ in range(count):
        rad, a = radius * np.sqrt(rng.uniform()), rng.uniform(0.0, 2 * np.pi)
        yield (np.array([rad * np.cos(a), rad * np.sin(a), rng.uniform(*z)]),
               rng.normal(0.0, 0.5, 3))


def _constraints(robot: PinocchioRobot):
    model = robot.model
    cms = pin.StdVec_RigidConstraintModel()
    for c in robot.describe()["closures"]:
        fa, fb = (model.frames[model.getFrameId(f)] for f in c["frames"])
        cms.append(pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, fa.parentJoint,
                                            fa.placement, fb.parentJoint, fb.placement,
                                            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    cds = pin.StdVec_RigidConstraintData()
    for cm in cms:
        cds.append(cm.createData())
    return cms, cds


def _pin_velocity(robot, q, yd):
    """v with Jc v = 0 (Pinocchio's constraint Jacobian, all 21 rows) and the platform's
    velocity yd (its frame Jacobian)."""
    model = robot.model
    data = model.createData()
    cms, cds = _constraints(robot)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    for cm, cd in zip(cms, cds):
        cm.calc(model, data, cd)
    jc = pin.getConstraintsJacobian(model, data, cms, cds)
    jy = pin.getFrameJacobian(model, data, model.getFrameId(robot.platform),
                              pin.LOCAL_WORLD_ALIGNED)[:3]
    v, *_ = np.linalg.lstsq(np.vstack((jc, jy)), np.concatenate((np.zeros(len(jc)), yd)),
                            rcond=None)
    return v, np.linalg.matrix_rank(jc)


def _pin_acceleration(robot, q, v, u):
    """The platform's acceleration (m/s^2) by pin.constraintDynamics under drive torques u."""
    model = robot.model
    data = model.createData()
    cms, cds = _constraints(robot)
    pin.initConstraintDynamics(model, data, cms, cds)
    tau = np.zeros(model.nv)
    for k, d in enumerate(robot.drives):
        tau[model.joints[model.getJointId(d.name)].idx_v] = u[k]
    ddq = pin.constraintDynamics(model, data, q, v, tau, cms, cds,
                                 pin.ProximalSettings(1e-14, 1e-10, 50))
    pin.forwardKinematics(model, data, q, v, ddq)
    acc = pin.getFrameClassicalAcceleration(model, data, model.getFrameId(robot.platform),
                                            pin.LOCAL_WORLD_ALIGNED)
    return acc.linear.copy()


def test_acceleration_agrees_with_constraint_dynamics(delta):
    rng = np.random.default_rng(24)
    for pose, vel in _poses(rng, 5):
        q = delta.tree_configuration(pose)
        v, rank = _pin_velocity(delta, q, vel)
        assert rank == 20  # the fourth parallelogram repeats a constraint: 20 of 21 rows
        u = rng.normal(0.0, 3.0, 4)
        np.testing.assert_allclose(delta.acceleration(pose, vel, u),
                                   _pin_acceleration(delta, q, v, u), rtol=1e-7, atol=1e-7)
        # our velocity map is Pinocchio's
        np.testing.assert_allclose(delta.velocity_map(pose) @ vel, v, atol=1e-10)


def test_the_closures_hold_on_every_row_and_the_platform_keeps_its_orientation(delta):
    """Newton uses the 20 independent closure rows; the dropped row closes as well, and the
    parallelograms keep the platform parallel to the base."""
    assert delta._n_closure_rows == 21 and delta._rows.size == 20
    model, data = delta.model, delta.model.createData()
    fid = model.getFrameId("platform")
    rng = np.random.default_rng(5)
    for pose, _ in _poses(rng, 8, radius=0.15, z=(-0.5, -0.3)):
        q = delta.tree_configuration(pose)
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(data.oMf[fid].translation, pose, atol=1e-12)
        np.testing.assert_allclose(data.oMf[fid].rotation, np.eye(3), atol=1e-11)
        for c in delta.describe()["closures"]:
            a, b = (data.oMf[model.getFrameId(f)].translation for f in c["frames"])
            np.testing.assert_allclose(a, b, atol=1e-12)


def test_the_mjcf_twin_gives_the_same_dynamics(delta):
    """delta4.xml (one top-level body, closure frames as sites) is the same tree."""
    twin = load_robot(ROBOTS / "delta4_mjcf.toml")
    assert twin.table["type"] == "mjcf" and twin.source.endswith("delta4_mjcf.toml")
    assert twin.model.nv == delta.model.nv == 23
    rng = np.random.default_rng(9)
    for pose, vel in _poses(rng, 4):
        f0, b0 = delta.dynamics(pose, vel)
        f1, b1 = twin.dynamics(pose, vel)
        np.testing.assert_allclose(f1, f0, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(b1, b0, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(twin.drive_positions(pose), delta.drive_positions(pose),
                                   atol=1e-11)


def test_the_delta_meets_the_interface(delta):
    assert isinstance(delta, ParallelRobot)
    assert (delta.m, delta.n, delta.redundancy, delta.task_name) == (3, 4, 1, "translation")
    assert [c.name for c in delta.task] == ["x", "y", "z"]
    assert {d.kind for d in delta.drives} == {"revolute"}
    np.testing.assert_allclose(delta.home, [0.0, 0.0, -0.4])
    np.testing.assert_allclose(delta.drive_positions(delta.home), 0.0, atol=1e-12)
    rng = np.random.default_rng(3)
    conds = []
    for pose, vel in _poses(rng, 6, radius=0.15, z=(-0.5, -0.3)):
        drives = delta.drive_positions(pose)
        np.testing.assert_allclose(delta.forward_kinematics(drives, guess=delta.home), pose,
                                   atol=1e-10)
        h = 1e-6
        fd = np.column_stack([(delta.drive_positions(pose + h * e)
                               - delta.drive_positions(pose - h * e)) / (2 * h)
                              for e in np.eye(3)])
        np.testing.assert_allclose(delta.actuator_jacobian(pose), fd, rtol=1e-6, atol=1e-6)
        f, b = delta.dynamics(pose, vel)
        assert f.shape == (3,) and b.shape == (3, 4) and np.linalg.matrix_rank(b) == 3
        conds.append(np.linalg.cond(b))
        np.testing.assert_allclose(b @ delta.null_space(pose), 0.0, atol=1e-10)
        assert np.all(np.linalg.eigvalsh(delta.mass_matrix(pose)) > 0)
    assert max(conds) < 1.5  # measured 1.00-1.17 over this cylinder
    # at rest at home f is gravity's pull through the mechanism: straight down
    f, _ = delta.dynamics(delta.home, np.zeros(3))
    assert f[2] > 9.81 and abs(f[0]) < 1e-3 * f[2] and abs(f[1]) < 1e-3 * f[2]
    # opposite arms share the null space with alternate signs
    np.testing.assert_allclose(np.abs(delta.null_space(delta.home)[:, 0]), 0.5, atol=1e-4)
    assert all(s.shape[1] == 3 for s in delta.segments(delta.home))


def test_an_unreachable_delta_pose_is_named_in_x_y_z(delta):
    """The one-line message names the task's coordinates (x, y, z in m), not the plane's psi."""
    with pytest.raises(UnreachablePoseError) as info:
        delta.check_reach([0.0, 0.0, -0.95])  # 0.5 m below the working height: no assembly
    text = str(info.value)
    assert "\n" not in text and "psi" not in text
    assert "x=0 m, y=0 m, z=-0.95 m" in text
    assert info.value.coordinates == ("x", "y", "z")


@pytest.mark.parametrize("changes, where, what", [
    ({"closures": [{"frames": ["tip2a", "anchor9z"]}]}, "closures[0].frames", "'anchor9z'"),
    ({"actuated": ["drive1", "drive2", "drive3", "drive5"]}, "actuated[3]", "'drive5'"),
    ({"task": "spatial", "home": [0.0, 0.0, -0.4, 0.0, 0.0, 0.0]}, "task",
     "has 6 coordinates but the platform has 3 degrees of freedom"),
    # three coordinates, but psi is not a freedom of the platform (the parallelograms hold it)
    ({"task": "planar", "gravity": [0.0, 0.0]}, "task", "do not determine the mechanism"),
    ({"gravity": [0.0, -9.81]}, "gravity", "gx, gy, gz"),
    ({"platform": "plate"}, "platform", "frame 'plate' is not in the robot's tree"),
    # a rod's top is not the platform: its position does not determine the mechanism
    ({"platform": "rod3b"}, "task", "do not determine the mechanism"),
    ({"file": str(ROBOTS / "delta4.xml")}, "file", "cannot read the URDF"),
])
def test_bad_delta_descriptions_name_the_file_and_element(changes, where, what, tmp_path):
    import tomli_w

    table = {**load_robot(ROBOTS / "delta4.toml").to_dict(), **changes}
    path = tmp_path / "delta_bad.toml"
    path.write_text(tomli_w.dumps(table))
    with pytest.raises(RobotConfigError) as info:
        load_robot(path)
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith(f"{path}: {where}") and what in msg, msg


def test_gpc_weighs_every_translation_coordinate_as_a_position(delta):
    """The default output weights come from the coordinate kinds: x, y, z are positions (1
    each), not the planar task's [1, 1, 0.01] for (x, y, psi)."""
    from antibacklash.control import GPC

    np.testing.assert_array_equal(GPC(delta).weights, [1.0, 1.0, 1.0])
    np.testing.assert_array_equal(GPC(delta, q=[1.0, 2.0, 3.0]).weights, [1.0, 2.0, 3.0])


def test_the_dynamics_along_a_path_in_space(delta):
    """timing.path_dynamics of a 3-D line: b = a s'' + c2 s'^2 + c0 equals y'' + f of the robot
    at the same state (the planner's constraint rows)."""
    from antibacklash.timing.along import path_dynamics
    from antibacklash.trajectory import Line, Path

    path = Path([Line([-0.05, 0.02, -0.45], [0.05, -0.03, -0.38])])
    s = np.linspace(0.0, path.length, 4)
    dyn = path_dynamics(delta, path, s)
    tangent = (np.array([0.05, -0.03, -0.38]) - [-0.05, 0.02, -0.45]) / path.length
    sd, sdd = 0.7, 3.0
    for k in range(s.size):
        f, b = delta.dynamics(dyn.pose[k], tangent * sd)
        np.testing.assert_allclose(dyn.B[k], b, rtol=1e-12)
        np.testing.assert_allclose(dyn.a[k] * sdd + dyn.c2[k] * sd**2 + dyn.c0[k],
                                   tangent * sdd + f, rtol=1e-9, atol=1e-9)


def test_the_delta_scenario_keeps_every_drive_sign():
    """The first 0.15 s of examples/scenario_delta.toml (up from the pick point and into the
    first arc at 20 m/s^2): without antibacklash the drives change sign, with it none does and
    no step misses the requirement, with the same tracking."""
    import tomllib

    from antibacklash.scenario import scenario_from_dict

    examples = ROBOTS.parent
    d = tomllib.loads((examples / "scenario_delta.toml").read_text())
    d.update(duration=0.15, runs=[{"type": "idc", "antibacklash": "none"},
                                  {"type": "idc", "antibacklash": "optimal",
                                   "unload_rate": 1000.0}])
    scen = scenario_from_dict(d, base_dir=examples, source="scenario_delta.toml")
    np.testing.assert_array_equal(scen.rl, [-1.0, 1.0, -1.0, 1.0])
    none, keep = (scen.simulate(spec).metrics() for spec in scen.runs)
    assert sum(none["sign_changes"]) > 0
    assert keep["sign_changes"] == [0, 0, 0, 0] and keep["infeasible_steps"] == 0
    assert keep["min_margin_nm"] >= -1e-9
    assert keep["max_error_position_mm"] < 2 * none["max_error_position_mm"]
