"""The Pinocchio front end (antibacklash.robot.pinocchio, antibacklash.robot.loading).

* conformance: the default 4-RRR read from its URDF gives the native model's (f, B);
* independence: y'' = B u - f agrees with Pinocchio's own constrained dynamics
  (``pin.constraintDynamics`` with proximal settings) at tree states built without the
  projection (the native inverse kinematics, or Pinocchio's constraint Jacobians);
* the example robots meet the interface (kinematics round trips, null space, link side);
* bad robot descriptions get one line naming the file and the element.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="the Pinocchio front end needs the 'pin' package "
                          "(pip install 'antibacklash[pinocchio]')")

from antibacklash.errors import RobotConfigError, UnreachablePoseError  # noqa: E402
from antibacklash.robot import ParallelRobot, PinocchioRobot, Robot, load_robot  # noqa: E402

ROBOTS = Path(__file__).resolve().parents[1] / "examples" / "robots"
EXAMPLES = ("4-RRR-urdf", "4-RRR-offset", "five_bar_3leg", "4-PRR")


@pytest.fixture(scope="module")
def urdf_4rrr():
    return load_robot(ROBOTS / "4-RRR-urdf.toml")


@pytest.fixture(scope="module")
def examples():
    return {name: load_robot(ROBOTS / f"{name}.toml") for name in EXAMPLES}


def _states(robot, rng, count, scale=0.06):
    for _ in range(count):
        pose = robot.home + rng.uniform(-scale, scale, robot.m)
        yield pose, rng.normal(0.0, 0.5, robot.m)


def test_urdf_4rrr_matches_the_native_model(urdf_4rrr):
    """(f, B) within 1e-10 (relative to their size) of Robot.default() at random states."""
    native = Robot.default()
    rng = np.random.default_rng(7)
    worst = 0.0
    for pose, vel in _states(native, rng, 25, scale=0.1):
        f0, b0 = native.dynamics(pose, vel)
        f1, b1 = urdf_4rrr.dynamics(pose, vel)
        worst = max(worst, np.abs(b1 - b0).max() / np.abs(b0).max(),
                    np.abs(f1 - f0).max() / max(np.abs(f0).max(), 1e-3))
        np.testing.assert_allclose(urdf_4rrr.drive_positions(pose), native.drive_positions(pose),
                                   atol=1e-11)
        np.testing.assert_allclose(urdf_4rrr.actuator_jacobian(pose),
                                   native.actuator_jacobian(pose), rtol=1e-10, atol=1e-12)
    assert worst < 1e-10
    pose = np.array([0.03, -0.02, 0.05])
    np.testing.assert_allclose(urdf_4rrr.link_side().mass_matrix(pose),
                               native.link_side().mass_matrix(pose), rtol=1e-10)
    # the plant's mismatch: every mass and inertia scaled alike
    heavy = urdf_4rrr.replace(platform_mass=1.05, m1=1.05, i1=1.05, rotor_inertia=1.05)
    np.testing.assert_allclose(heavy.dynamics(pose, np.ones(3))[1],
                               native.replace(platform_mass=1.05, platform_inertia=1.05, m1=1.05,
                                              m2=1.05, i1=1.05, i2=1.05, rotor_inertia=1.05)
                               .dynamics(pose, np.ones(3))[1], rtol=1e-10)


def _constraint_models(robot: PinocchioRobot):
    """Pinocchio's own closure constraints of the robot (3D point contacts, world-aligned)."""
    model = robot.model
    out = pin.StdVec_RigidConstraintModel()
    for c in robot.describe()["closures"]:
        fa, fb = (model.frames[model.getFrameId(f)] for f in c["frames"])
        out.append(pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, fa.parentJoint,
                                            fa.placement, fb.parentJoint, fb.placement,
                                            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    return out


def _datas(cms):
    out = pin.StdVec_RigidConstraintData()
    for cm in cms:
        out.append(cm.createData())
    return out


def _pin_acceleration(robot: PinocchioRobot, q, v, u):
    """y'' of the platform by pin.constraintDynamics (no projection of ours)."""
    model = robot.model
    data = model.createData()
    cms = _constraint_models(robot)
    cds = _datas(cms)
    pin.initConstraintDynamics(model, data, cms, cds)
    tau = np.zeros(model.nv)
    for k, d in enumerate(robot.describe()["drives"]):
        tau[model.joints[model.getJointId(d["name"])].idx_v] = u[k]
    prox = pin.ProximalSettings(1e-14, 1e-10, 50)
    ddq = pin.constraintDynamics(model, data, q, v, tau, cms, cds, prox)
    pin.forwardKinematics(model, data, q, v, ddq)
    fid = model.getFrameId(robot.platform)
    acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    if robot.task_name == "planar":
        return np.array([acc.linear[0], acc.linear[1], acc.angular[2]])
    return acc.linear[:2].copy()


def _pin_velocity(robot: PinocchioRobot, q, yd):
    """Tree velocities v with the closures' Jc v = 0 and the platform's rates yd, from
    Pinocchio's constraint and frame Jacobians (least squares over the redundant rows)."""
    model = robot.model
    data = model.createData()
    cms = _constraint_models(robot)
    cds = _datas(cms)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    for cm, cd in zip(cms, cds):
        cm.calc(model, data, cd)
    jc = pin.getConstraintsJacobian(model, data, cms, cds)
    jf = pin.getFrameJacobian(model, data, model.getFrameId(robot.platform),
                              pin.LOCAL_WORLD_ALIGNED)
    jy = jf[[0, 1, 5]] if robot.task_name == "planar" else jf[:2]
    return np.linalg.lstsq(np.vstack((jc, jy)), np.concatenate((np.zeros(len(jc)), yd)),
                           rcond=None)[0]


def test_acceleration_agrees_with_constraint_dynamics_native_state(urdf_4rrr):
    """At tree states from the native inverse kinematics and velocity map (independent of the
    projection), B u - f equals pin.constraintDynamics' platform acceleration."""
    native = Robot.default()
    rng = np.random.default_rng(3)
    for pose, vel in _states(native, rng, 6, scale=0.08):
        phi, theta = native.inverse_kinematics(pose)
        ja, jt = native._jacobians(native.leg_state(pose))
        dphi, dtheta = ja @ vel, jt @ vel
        q = np.array([phi[0], theta[0] - phi[0], pose[2] - theta[0]]
                     + [x for k in range(1, 4) for x in (phi[k], theta[k] - phi[k])])
        v = np.array([dphi[0], dtheta[0] - dphi[0], vel[2] - dtheta[0]]
                     + [x for k in range(1, 4) for x in (dphi[k], dtheta[k] - dphi[k])])
        u = rng.normal(0.0, 5.0, 4)
        np.testing.assert_allclose(urdf_4rrr.acceleration(pose, vel, u),
                                   _pin_acceleration(urdf_4rrr, q, v, u), rtol=1e-8, atol=1e-8)


@pytest.mark.parametrize("name", ["five_bar_3leg", "4-PRR", "4-RRR-offset"])
def test_acceleration_agrees_with_constraint_dynamics(examples, name):
    robot = examples[name]
    rng = np.random.default_rng(11)
    for pose, vel in _states(robot, rng, 4, scale=0.03):
        q = robot.tree_configuration(pose)
        v = _pin_velocity(robot, q, vel)
        u = rng.normal(0.0, 5.0, robot.n)
        np.testing.assert_allclose(robot.acceleration(pose, vel, u),
                                   _pin_acceleration(robot, q, v, u), rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_robots_meet_the_interface(examples, name):
    robot = examples[name]
    assert isinstance(robot, ParallelRobot)
    assert robot.redundancy == 1 and robot.packed() is None
    rng = np.random.default_rng(5)
    for pose, vel in _states(robot, rng, 3, scale=0.03):
        drives = robot.drive_positions(pose)
        np.testing.assert_allclose(robot.forward_kinematics(drives, guess=robot.home), pose,
                                   atol=1e-10)
        f, b = robot.dynamics(pose, vel)
        assert f.shape == (robot.m,) and b.shape == (robot.m, robot.n)
        np.testing.assert_allclose(b @ robot.null_space(pose), 0.0, atol=1e-10)
        # the actuator Jacobian is the derivative of the drive positions (central differences)
        h = 1e-6
        fd = np.column_stack([(robot.drive_positions(pose + h * e)
                               - robot.drive_positions(pose - h * e)) / (2 * h)
                              for e in np.eye(robot.m)])
        np.testing.assert_allclose(robot.actuator_jacobian(pose), fd, rtol=1e-6, atol=1e-6)
        # energy: M_r is symmetric positive definite, and the link side lacks the rotor inertia
        mr = robot.mass_matrix(pose)
        ja = robot.actuator_jacobian(pose)
        np.testing.assert_allclose(robot.link_side().mass_matrix(pose)
                                   + ja.T @ np.diag(robot.drive_inertia) @ ja, mr, rtol=1e-10,
                                   atol=1e-12)
        assert np.all(np.linalg.eigvalsh(mr) > 0)
    d = robot.describe()
    assert d["type"] == "urdf" and d["m"] == robot.m and d["n"] == robot.n
    assert all(s.shape[1] == 2 for s in robot.segments(robot.home))
    kinds = {x.kind for x in robot.drives}
    assert kinds == ({"prismatic"} if name == "4-PRR" else {"revolute"})


def test_reach_names_the_loop(examples):
    robot = examples["five_bar_3leg"]
    with pytest.raises(UnreachablePoseError, match="closure loop"):
        robot.check_reach([0.0, 0.9])
    robot.check_reach(robot.home)  # and it recovers its branch afterwards
    np.testing.assert_allclose(robot.tree_configuration(robot.home),
                               robot.reference_configuration, atol=1e-10)


def _table(**changes):
    base = load_robot(ROBOTS / "4-RRR-urdf.toml").to_dict()
    return {**base, **changes}


@pytest.mark.parametrize("changes, where, what", [
    ({"closures": [{"frames": ["tip2", "nowhere"]}]}, "closures[0].frames", "'nowhere'"),
    ({"actuated": ["drive1", "drive2", "drive3", "drive9"]}, "actuated[3]", "'drive9'"),
    ({"platform": "tip4", "closures": [{"frames": ["tip2", "anchor2"]},
                                       {"frames": ["tip3", "anchor3"]}]},
     "platform", "not constrained"),
    ({"task": "planar-xy", "home": [0.0, 0.0]}, "task", "degrees of freedom"),
    ({"task": "wobbly"}, "task", "unknown task"),
    ({"file": "missing.urdf"}, "file", "no such URDF"),
    ({"closures": [{"frames": ["tip2", "anchor2"], "kind": "glue"}]}, "closures[0].kind",
     "glue"),
])
def test_bad_descriptions_name_the_file_and_element(changes, where, what, tmp_path):
    path = tmp_path / "bad.toml"
    import tomli_w
    table = _table(**changes)
    path.write_text(tomli_w.dumps(table))
    with pytest.raises(RobotConfigError) as info:
        load_robot(path)
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith(f"{path}: {where}") and what in msg, msg


def test_singular_assembly_is_refused(tmp_path):
    """A five-bar whose two legs are stretched along one line at home: the closure Jacobian
    loses rank there."""
    legs = []
    for k, bx in enumerate((-0.65, 0.65), start=1):
        legs.append(f"""
  <joint name="drive{k}" type="revolute"><parent link="base"/><child link="a{k}"/>
    <origin xyz="{bx} 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-9" upper="9" effort="1" velocity="1"/></joint>
  <link name="a{k}"><inertial><origin xyz="0.15 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="elbow{k}" type="revolute"><parent link="a{k}"/><child link="b{k}"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-9" upper="9" effort="1" velocity="1"/></joint>
  <link name="b{k}"><inertial><origin xyz="0.15 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="tip{k}_fixed" type="fixed"><parent link="b{k}"/><child link="tip{k}"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/></joint>
  <link name="tip{k}"/>""")
    (tmp_path / "line.urdf").write_text('<?xml version="1.0"?>\n<robot name="line">\n'
                                        '  <link name="base"/>' + "".join(legs) + "\n</robot>\n")
    table = {"type": "urdf", "file": "line.urdf", "actuated": ["drive1", "drive2"],
             "platform": "tip1", "task": "planar-xy",
             "closures": [{"frames": ["tip2", "tip1"]}],
             "reference": {"drive2": float(np.pi)}}
    with pytest.raises(RobotConfigError, match="closures: the closure Jacobian loses rank at "
                                               "home"):
        load_robot(table, base_dir=tmp_path, source="line.toml")


def test_native_robot_files_still_load():
    robot = load_robot(ROBOTS / "3-RRR.toml")
    assert isinstance(robot, Robot) and robot.n == 3
    assert load_robot(Robot.default().to_dict()).n == 4
    with pytest.raises(RobotConfigError, match="type"):
        load_robot({"type": "sdf"})


@pytest.mark.slow
def test_the_experiment_on_the_urdf_robot_matches_the_native_one():
    """A short version of `antibacklash run examples/scenario_urdf.toml` against the paper's
    experiment: the metrics of the closed loops (IDC, SMC, GPC with and without antibacklash,
    noise and a 5 % heavier plant) agree to 1e-6 relative."""
    from antibacklash.scenario import scenario_from_dict

    table = {"duration": 0.04, "runs": [{"type": "idc", "antibacklash": "optimal"},
                                        {"type": "smc", "antibacklash": "none"},
                                        {"type": "gpc", "antibacklash": "preload"}],
             "plant": {"mismatch": {"mass_scale": 1.05}},
             "noise": {"pose": 1e-6, "velocity": 1e-4, "seed": 1}}
    native = scenario_from_dict(table)
    urdf = scenario_from_dict({**table, "robot": "robots/4-RRR-urdf.toml"},
                              base_dir=ROBOTS.parent)
    assert isinstance(urdf.robot, PinocchioRobot)
    np.testing.assert_array_equal(urdf.rl, native.rl)
    for spec_n, spec_u in zip(native.runs, urdf.runs):
        a, b = native.simulate(spec_n).metrics(), urdf.simulate(spec_u).metrics()
        for key, value in a.items():
            if "time" in key or not isinstance(value, (int, float, list)) or \
                    isinstance(value, bool):
                continue
            np.testing.assert_allclose(np.asarray(b[key], dtype=float),
                                       np.asarray(value, dtype=float), rtol=1e-6, atol=1e-12,
                                       err_msg=key)


@pytest.mark.slow
def test_cli_takes_a_urdf_robot_file(tmp_path, capsys):
    from antibacklash.cli import main

    assert main(["robot", "show", str(ROBOTS / "five_bar_3leg.toml"), "--out",
                 str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "five-bar + 1" in out and (tmp_path / "workspace.png").exists()
    assert main(["signs", str(ROBOTS.parent / "scenario_4prr.toml"), "--out",
                 str(tmp_path / "signs")]) == 0
    out = capsys.readouterr().out
    assert "min slack [N]" in out and "best: rl = [-5.0, 5.0, -5.0, 5.0] N" in out
    bad = tmp_path / "bad.toml"
    bad.write_text('type = "urdf"\nfile = "nowhere.urdf"\nactuated = ["a"]\nplatform = "p"\n'
                   'task = "planar"\n')
    assert main(["robot", "show", str(bad)]) != 0
    err = capsys.readouterr().err
    assert f"{bad}: file: no such URDF file 'nowhere.urdf'" in err and "Traceback" not in err
