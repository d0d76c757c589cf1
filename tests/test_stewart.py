"""The eight-leg Stewart-Gough platform (examples/robots/stewart8.toml; m = 6, n = 8, r = 2).

* kinematics: the drive positions are the leg lengths |p + R a_k - b_k| and J_a is the
  analytic UPS Jacobian rows [u_k, (R a_k) x u_k] mapped to the roll-pitch-yaw rates
  (independent of the tree's projection);
* rank: B has rank 6 over sampled poses of the workspace (the staggered anchors), while the
  radial layout (no twist) loses rank at the level poses;
* dynamics: y'' = B u - f agrees with Pinocchio's own ``constraintDynamics`` (seven 3-D point
  contacts) at random states and drive forces, its platform acceleration taken to the RPY
  coordinates (rpy'' = E^-1 (alpha - E' rpy'), omega = E rpy');
* bad descriptions of it get one line naming the file and the element.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="the Pinocchio front end needs the 'pin' package "
                          "(pip install 'antibacklash[pinocchio]')")

from antibacklash.errors import RobotConfigError  # noqa: E402
from antibacklash.robot import load_robot  # noqa: E402

ROBOTS = Path(__file__).resolve().parents[1] / "examples" / "robots"


@pytest.fixture(scope="module")
def stewart():
    return load_robot(ROBOTS / "stewart8.toml")


@pytest.fixture(scope="module")
def layout():
    """The generator module (anchors, the analytic Jacobian)."""
    spec = importlib.util.spec_from_file_location("generate_stewart",
                                                  ROBOTS / "generate_stewart.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _poses(rng, count):
    """Poses of the intended workspace: x, y +-0.1 m, z 0.62..0.78 m, angles +-0.3 rad."""
    lo = np.array([-0.1, -0.1, 0.62, -0.3, -0.3, -0.3])
    hi = np.array([0.1, 0.1, 0.78, 0.3, 0.3, 0.3])
    return [rng.uniform(lo, hi) for _ in range(count)]


def test_legs_and_jacobian_are_the_ups_geometry(stewart, layout):
    base, plat = layout.anchors()
    rng = np.random.default_rng(5)
    for pose in _poses(rng, 6):
        r = layout.rotation(pose[3:])
        legs = np.linalg.norm(pose[:3] + plat @ r.T - base, axis=1)
        np.testing.assert_allclose(stewart.drive_positions(pose), legs, atol=1e-11)
        e = pin.rpy.computeRpyJacobian(pose[3:], pin.WORLD)     # omega = E rpy'
        ja = layout.actuator_jacobian(base, plat, pose)
        ja[:, 3:] = ja[:, 3:] @ e
        np.testing.assert_allclose(stewart.actuator_jacobian(pose), ja, atol=1e-10)
        np.testing.assert_allclose(stewart.forward_kinematics(legs), pose, atol=1e-9)


def test_b_has_rank_6_over_the_workspace(stewart, layout):
    rng = np.random.default_rng(1)
    corners = [np.array([0.1 * sx, 0.1 * sy, 0.70 + 0.08 * sz, 0.3 * a, 0.3 * b, 0.3 * c])
               for sx, sy, sz, a, b, c in rng.choice([-1.0, 1.0], size=(10, 6))]
    conds = []
    for pose in _poses(rng, 20) + corners:
        _, b = stewart.dynamics(pose, np.zeros(6))
        s = np.linalg.svd(b, compute_uv=False)
        assert s[-1] > 1e-3 * s[0]
        conds.append(s[0] / s[-1])
        assert np.linalg.norm(b @ stewart.null_space(pose)) < 1e-10 * np.linalg.norm(b)
    assert max(conds) < 20.0
    # the same anchors without the twist: legs in radial planes, rank 5 when the platform is level
    base, plat = layout.anchors(twist=0.0)
    for pose in _poses(rng, 4):
        pose[3:] = 0.0
        s = np.linalg.svd(layout.actuator_jacobian(base, plat, pose), compute_uv=False)
        assert s[-1] < 1e-12 * s[0]


def _pin_acceleration(robot, q, v, u):
    """(x'', rpy'') of the platform by pin.constraintDynamics (no projection of ours)."""
    model = robot.model
    data = model.createData()
    cms = pin.StdVec_RigidConstraintModel()
    for c in robot.describe()["closures"]:
        fa, fb = (model.frames[model.getFrameId(f)] for f in c["frames"])
        cms.append(pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, fa.parentJoint,
                                            fa.placement, fb.parentJoint, fb.placement,
                                            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    cds = pin.StdVec_RigidConstraintData()
    for cm in cms:
        cds.append(cm.createData())
    pin.initConstraintDynamics(model, data, cms, cds)
    tau = np.zeros(model.nv)
    for k, d in enumerate(robot.drives):
        tau[model.joints[model.getJointId(d.name)].idx_v] = u[k]
    ddq = pin.constraintDynamics(model, data, q, v, tau, cms, cds,
                                 pin.ProximalSettings(1e-14, 1e-10, 50))
    pin.forwardKinematics(model, data, q, v, ddq)
    fid = model.getFrameId(robot.platform)
    pin.updateFramePlacements(model, data)
    acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    vel = pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    rpy = pin.rpy.matrixToRpy(data.oMf[fid].rotation)
    e = pin.rpy.computeRpyJacobian(rpy, pin.WORLD)
    rate = np.linalg.solve(e, vel.angular)
    de = pin.rpy.computeRpyJacobianTimeDerivative(rpy, rate, pin.WORLD)
    return np.concatenate((acc.linear, np.linalg.solve(e, acc.angular - de @ rate)))


def _pin_velocity(robot, q, yd):
    """Tree velocities with Jc v = 0 and the platform's rates yd (omega = E rpy'), from
    Pinocchio's frame Jacobians of the closure frames and the platform."""
    model = robot.model
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)

    def jac(name):
        return pin.getFrameJacobian(model, data, model.getFrameId(name), pin.LOCAL_WORLD_ALIGNED)

    rows = [jac(a)[:3] - jac(b)[:3] for a, b in (c["frames"] for c in
                                                 robot.describe()["closures"])]
    fid = model.getFrameId(robot.platform)
    rpy = pin.rpy.matrixToRpy(data.oMf[fid].rotation)
    target = np.concatenate((yd[:3], pin.rpy.computeRpyJacobian(rpy, pin.WORLD) @ yd[3:]))
    a = np.vstack(rows + [jac(robot.platform)])
    return np.linalg.solve(a, np.concatenate((np.zeros(a.shape[0] - 6), target)))


def test_acceleration_agrees_with_constraint_dynamics(stewart):
    rng = np.random.default_rng(13)
    for pose in _poses(rng, 4):
        vel = rng.normal(0.0, [0.2, 0.2, 0.2, 0.5, 0.5, 0.5])
        q = stewart.tree_configuration(pose)
        v = _pin_velocity(stewart, q, vel)
        u = rng.normal(0.0, 200.0, stewart.n)
        ref = _pin_acceleration(stewart, q, v, u)
        np.testing.assert_allclose(stewart.acceleration(pose, vel, u), ref, rtol=1e-7,
                                   atol=1e-7 * np.abs(ref).max())


@pytest.mark.parametrize("sub, where, what", [
    (('"tip5"', '"tip9"'), "closures[3].frames", "'tip9'"),
    (('"drive3"', '"ram3"'), "actuated[2]", "'ram3'"),
    (('task = "spatial"', 'task = "translation"'), "task", "6 degrees of freedom"),
    (("gravity = [", "gravity = [\n    1.0,"), "gravity", "gx, gy, gz"),
])
def test_bad_descriptions_name_the_file_and_element(sub, where, what, tmp_path):
    text = (ROBOTS / "stewart8.toml").read_text()
    assert sub[0] in text
    path = tmp_path / "stewart8.toml"
    path.write_text(text.replace(sub[0], sub[1], 1).replace(
        'file = "stewart8.urdf"', f'file = "{(ROBOTS / "stewart8.urdf").as_posix()}"'))
    with pytest.raises(RobotConfigError) as info:
        load_robot(path)
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith(f"{path}: {where}") and what in msg, msg


def test_antibacklash_keeps_every_leg_force_sign_on_the_scenario():
    """The first 0.15 s of examples/scenario_stewart.toml (the tilted circle, rl = 20 N times
    the best sign pattern of `antibacklash signs`): IDC with antibacklash keeps every sign, at
    no cost in tracking."""
    import tomllib

    from antibacklash.scenario import scenario_from_dict

    doc = tomllib.loads((ROBOTS.parent / "scenario_stewart.toml").read_text())
    del doc["rl_margin"]  # the sign search over 256 patterns is the CLI's (minutes)
    doc.update(duration=0.15, rl=[20.0, 20.0, -20.0, -20.0, 20.0, 20.0, -20.0, -20.0],
               runs=[{"type": "idc", "antibacklash": "none"},
                     {"type": "idc", "antibacklash": "optimal"}])
    scenario = scenario_from_dict(doc, base_dir=ROBOTS.parent)
    assert scenario.reference.pose.shape[1] == 6
    none, optimal = (scenario.simulate(spec).metrics() for spec in scenario.runs)
    assert optimal["sign_changes"] == [0] * 8 and optimal["infeasible_steps"] == 0
    assert none["infeasible_steps"] > 0
    assert optimal["max_error_position_mm"] <= 2.0 * none["max_error_position_mm"]
    assert optimal["energy_u2"] > none["energy_u2"]


def test_path_dynamics_of_the_spatial_path_is_the_reduced_form(stewart):
    """timing.along on the scenario's tilted circle (a path in space with an orientation
    schedule): b = a s'' + c2 s'^2 + c0 equals y'' + f at the reference's states."""
    import tomllib

    from antibacklash.timing.along import path_dynamics
    from antibacklash.trajectory.config import law_from_dict, path_from_dict

    doc = tomllib.loads((ROBOTS.parent / "scenario_stewart.toml").read_text())
    path = path_from_dict(doc["path"])
    ref = path.sample(law_from_dict(doc["law"]), 0.001)
    ks = np.array([200, 700, 1300])
    dyn = path_dynamics(stewart, path, ref.s[ks])
    assert dyn.B.shape == (3, 6, 8)
    force = dyn.force(ref.s_ddot[ks], ref.s_dot[ks])
    for i, k in enumerate(ks):
        f, b = stewart.dynamics(ref.pose[k], ref.velocity[k])
        np.testing.assert_allclose(dyn.pose[i], ref.pose[k], atol=1e-12)
        np.testing.assert_allclose(force[i], ref.acceleration[k] + f, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(dyn.B[i], b, rtol=1e-12, atol=1e-14)
