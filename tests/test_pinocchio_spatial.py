"""The Pinocchio front end on a spatial task (the eight-leg Stewart platform, task "spatial").

* the reduced form ``y'' = B u - f`` in roll-pitch-yaw coordinates equals Pinocchio's own
  constrained motion (``pin.constraintDynamics``) of the tree, mapped to the platform's
  position and roll-pitch-yaw angles by second central differences of Pinocchio's forward
  kinematics (so neither the RPY Jacobian nor its time derivative of ours enters the check);
* the compiled tree (one call: inverse kinematics from the last solution, mass matrix, bias,
  drift) gives the (f, B) of Pinocchio's own crba / nonLinearEffects / Jacobian time variation
  along a motion interleaved with the robot's other kinematics calls, and after a pose that
  no assembly reaches.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="the Pinocchio front end needs the 'pin' package "
                          "(pip install 'antibacklash[pinocchio]')")

from antibacklash.errors import ArgumentError, UnreachablePoseError  # noqa: E402
from antibacklash.robot import load_robot  # noqa: E402

ROBOTS = Path(__file__).resolve().parents[1] / "examples" / "robots"


@pytest.fixture(scope="module")
def stewart():
    return load_robot(ROBOTS / "stewart8.toml")


def _constraints(robot):
    model = robot.model
    cms = pin.StdVec_RigidConstraintModel()
    cds = pin.StdVec_RigidConstraintData()
    for c in robot.describe()["closures"]:
        fa, fb = (model.frames[model.getFrameId(f)] for f in c["frames"])
        cm = pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, fa.parentJoint,
                                      fa.placement, fb.parentJoint, fb.placement,
                                      pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        cms.append(cm)
        cds.append(cm.createData())
    return cms, cds


def _platform_pose(robot, data, q):
    """x, y, z and pin.rpy angles of the platform frame at q (Pinocchio's kinematics)."""
    pin.framesForwardKinematics(robot.model, data, q)
    placement = data.oMf[robot.model.getFrameId(robot.platform)]
    return np.concatenate((placement.translation, pin.rpy.matrixToRpy(placement.rotation)))


def test_spatial_acceleration_agrees_with_constraint_dynamics(stewart):
    """B u - f (rpy coordinates) = the second time derivative of the platform's pose along the
    tree's constrained motion q(t) = q + v t + q'' t^2 / 2 (q'' by pin.constraintDynamics)."""
    robot, model = stewart, stewart.model
    data = model.createData()
    cms, cds = _constraints(robot)
    pin.initConstraintDynamics(model, data, cms, cds)
    prox = pin.ProximalSettings(1e-14, 1e-10, 50)
    fid = model.getFrameId(robot.platform)
    rng = np.random.default_rng(24)
    drives = [model.joints[model.getJointId(d["name"])].idx_v
              for d in robot.describe()["drives"]]
    for _ in range(4):
        pose = robot.home + rng.uniform(-1, 1, 6) * np.array([0.05, 0.05, 0.04, 0.15, 0.15,
                                                               0.15])
        yd = rng.normal(0.0, 1.0, 6) * np.array([0.2, 0.2, 0.2, 0.5, 0.5, 0.5])
        u = rng.normal(0.0, 80.0, robot.n)
        q = robot.tree_configuration(pose)
        # the tree state, checked with Pinocchio: the loops closed and the platform at pose
        np.testing.assert_allclose(_platform_pose(robot, data, q), pose, atol=1e-11)
        pin.computeJointJacobians(model, data, q)
        for cm, cd in zip(cms, cds):
            cm.calc(model, data, cd)
        jc = pin.getConstraintsJacobian(model, data, cms, cds)
        jf = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        omega = pin.rpy.computeRpyJacobian(pose[3:], pin.WORLD) @ yd[3:]
        v = np.linalg.lstsq(np.vstack((jc, jf)), np.concatenate((np.zeros(len(jc)), yd[:3],
                                                                  omega)), rcond=None)[0]
        np.testing.assert_allclose(jc @ v, 0.0, atol=1e-12)
        tau = np.zeros(model.nv)
        tau[drives] = u
        ddq = pin.constraintDynamics(model, data, q, v, tau, cms, cds, prox)
        h = 1e-4
        y = [_platform_pose(robot, data, pin.integrate(model, q, t * v + 0.5 * t * t * ddq))
             for t in (-h, 0.0, h)]
        fd = (y[0] - 2.0 * y[1] + y[2]) / (h * h)
        ours = robot.acceleration(pose, yd, u)
        np.testing.assert_allclose(ours, fd, rtol=1e-5, atol=2e-5 * np.abs(fd).max())
        # the velocity map agrees with the closure and frame rows
        np.testing.assert_allclose(robot.velocity_map(pose) @ yd, v, atol=1e-10)


def _pinocchio_terms(robot, pose, yd):
    """(f, B) from Pinocchio's crba, nonLinearEffects and computeJointJacobiansTimeVariation
    with the projection of docs/design.md section 3.2, at the robot's own tree state."""
    model = robot.model
    data = model.createData()
    q = robot.tree_configuration(pose)
    r = robot.velocity_map(pose)
    v = r @ yd
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    bias = pin.nonLinearEffects(model, data, q, v)
    # a0: the closure and task rows' drift, from Pinocchio's classical frame accelerations
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    rows = []
    for c in robot.describe()["closures"]:
        a, b = (pin.getFrameClassicalAcceleration(model, data, model.getFrameId(f),
                                                  pin.LOCAL_WORLD_ALIGNED).linear
                for f in c["frames"])
        rows.append(a - b)
    fid = model.getFrameId(robot.platform)
    acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    einv = np.linalg.inv(pin.rpy.computeRpyJacobian(pose[3:], pin.WORLD))
    de = pin.rpy.computeRpyJacobianTimeDerivative(pose[3:], yd[3:], pin.WORLD)
    # y'' = J_y q'' + drift: [Jc; Jy] q'' = [0; y''] - [gc; gy]
    pin.computeJointJacobians(model, data, q)
    cms, cds = _constraints(robot)
    for cm, cd in zip(cms, cds):
        cm.calc(model, data, cd)
    jc = pin.getConstraintsJacobian(model, data, cms, cds)
    jf = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    jy = np.vstack((jf[:3], einv @ jf[3:]))
    gc = np.concatenate(rows)
    gy = np.concatenate((acc.linear, einv @ (acc.angular - de @ yd[3:])))
    # q'' = R y'' + a0 with a0 the least-squares solution of [Jc; Jy] a0 = -[gc; gy]
    a0 = np.linalg.lstsq(np.vstack((jc, jy)), -np.concatenate((gc, gy)), rcond=None)[0]
    mr = r.T @ mass @ r
    ja = robot.actuator_jacobian(pose)
    f = np.linalg.solve(mr, r.T @ (mass @ a0 + bias))
    return f, np.linalg.solve(mr, ja.T)


def test_compiled_tree_along_a_motion(stewart):
    """The compiled (f, B) at each pose of a motion equals Pinocchio's (independent drift and
    projection), whatever the robot was asked before: new poses (the Newton iteration from the
    last solution), a pose asked again, the kinematics in between, an unreachable pose."""
    robot = stewart
    rng = np.random.default_rng(5)
    pose = robot.home.copy()
    for k in range(12):
        pose = pose + rng.normal(0.0, 2e-3, 6)
        yd = rng.normal(0.0, 0.3, 6)
        if k == 4:
            robot.forward_kinematics(robot.drive_positions(pose + 0.01), guess=pose)
        if k == 7:
            with pytest.raises(UnreachablePoseError):
                robot.dynamics(robot.home + np.array([0.0, 0.0, 0.0, 0.0, np.pi / 2, 0.0]),
                               yd)  # pitch 90 deg: the rpy coordinates are singular
        f, b = robot.dynamics(pose, yd)
        f_ref, b_ref = _pinocchio_terms(robot, pose, yd)
        np.testing.assert_allclose(b, b_ref, rtol=1e-9, atol=1e-9 * np.abs(b_ref).max())
        np.testing.assert_allclose(f, f_ref, rtol=1e-9, atol=1e-9 * np.abs(f_ref).max())
        f2, b2 = robot.dynamics(pose.copy(), yd)  # the same pose again: its terms kept
        np.testing.assert_array_equal(f2, f)
        np.testing.assert_array_equal(b2, b)
    with pytest.raises(ArgumentError, match="velocity"):
        robot.dynamics(pose, np.full(6, np.nan))
    with pytest.raises(ArgumentError, match="pose"):
        robot.dynamics(np.full(6, np.inf), np.zeros(6))
