"""Weld closures (``kind = "weld"``): the frames coincide, position and orientation.

The default 4-RRR as a tree (examples/robots/4-RRR.urdf) closes legs 2-4 by point closures at
the platform anchors. Here leg 4's distal link carries its platform joint in the tree (a
revolute ``pin4`` to a massless ``tip4`` body) and ``tip4`` is welded to the platform's
``anchor4`` frame: the same mechanism, so the same (f, B) as the point-closure robot; and the
weld robot's y'' agrees with ``pin.constraintDynamics`` with a 6-D contact for the weld.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="the Pinocchio front end needs the 'pin' package "
                          "(pip install 'antibacklash[pinocchio]')")

from antibacklash.errors import RobotConfigError  # noqa: E402
from antibacklash.robot import load_robot  # noqa: E402

ROBOTS = Path(__file__).resolve().parents[1] / "examples" / "robots"
FIXED = """  <joint name="tip4_fixed" type="fixed">
    <parent link="link2_4"/>
    <child link="tip4"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
  </joint>"""
HINGED = """  <joint name="pin4" type="revolute">
    <parent link="link2_4"/>
    <child link="tip4"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>"""

TIP4_MASS = """<link name="tip4"><inertial><origin xyz="0.05 0 0" rpy="0 0 0"/><mass value="0.2"/>
    <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>"""


@pytest.fixture(scope="module")
def robots(tmp_path_factory):
    point = load_robot(ROBOTS / "4-RRR-urdf.toml")
    folder = tmp_path_factory.mktemp("weld")
    text = (ROBOTS / "4-RRR.urdf").read_text()
    assert FIXED in text
    (folder / "weld.urdf").write_text(text.replace(FIXED, HINGED))
    table = point.to_dict()
    ref = dict(table["reference"])
    # tip4 parallel to the platform (psi = 0) at the reference: the weld's orientation closes
    ref["pin4"] = math.remainder(-(ref["drive4"] + ref["elbow4"]), 2 * math.pi)
    table.update(file="weld.urdf", name="4-RRR weld", reference=ref,
                 closures=[{"frames": ["tip2", "anchor2"], "kind": "point"},
                           {"frames": ["tip3", "anchor3"], "kind": "point"},
                           {"frames": ["tip4", "anchor4"], "kind": "weld"}])
    weld = load_robot(table, base_dir=folder, source="weld.toml")
    return point, weld, table, folder


def _states(robot, rng, count, scale=0.08):
    for _ in range(count):
        yield robot.home + rng.uniform(-scale, scale, robot.m), rng.normal(0.0, 0.5, robot.m)


def test_a_weld_is_the_point_closure_with_the_joint_in_the_tree(robots):
    point, weld, _, _ = robots
    assert weld.model.nv == point.model.nv + 1
    # 3 + 3 point rows and 6 weld rows; in the plane 2 + 2 + 3 are independent
    assert weld._n_closure_rows == 12 and weld._rows.size == 7
    assert weld.describe()["closures"][2] == {"frames": ["tip4", "anchor4"], "kind": "weld"}
    rng = np.random.default_rng(23)
    for pose, vel in _states(point, rng, 6):
        f0, b0 = point.dynamics(pose, vel)
        f1, b1 = weld.dynamics(pose, vel)
        np.testing.assert_allclose(b1, b0, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(f1, f0, rtol=1e-9, atol=1e-10)
        np.testing.assert_allclose(weld.drive_positions(pose), point.drive_positions(pose),
                                   atol=1e-11)
        q = weld.tree_configuration(pose)
        # the weld holds: tip4's frame is anchor4's, position and orientation
        data = weld.model.createData()
        pin.framesForwardKinematics(weld.model, data, q)
        a, b = (data.oMf[weld.model.getFrameId(f)] for f in ("tip4", "anchor4"))
        np.testing.assert_allclose(a.translation, b.translation, atol=1e-12)
        np.testing.assert_allclose(a.rotation, b.rotation, atol=1e-11)
    drives = weld.drive_positions([0.03, -0.02, 0.04])
    np.testing.assert_allclose(weld.forward_kinematics(drives, guess=weld.home),
                               [0.03, -0.02, 0.04], atol=1e-10)


def test_the_weld_robot_agrees_with_constraint_dynamics(robots):
    """Pinocchio's own closures (3-D contacts and a 6-D contact for the weld, world-aligned).
    constraintDynamics factors the tree's mass matrix, so tip4 gets a mass here (0.2 kg, its
    centre 0.05 m off the joint): a body of the weld's own."""
    _, _, table, folder = robots
    text = (folder / "weld.urdf").read_text()
    assert '<link name="tip4"/>' in text
    (folder / "weld_mass.urdf").write_text(text.replace('<link name="tip4"/>', TIP4_MASS))
    weld = load_robot({**table, "file": "weld_mass.urdf"}, base_dir=folder)
    model = weld.model
    cms = pin.StdVec_RigidConstraintModel()
    for c in weld.describe()["closures"]:
        fa, fb = (model.frames[model.getFrameId(f)] for f in c["frames"])
        kind = pin.ContactType.CONTACT_6D if c["kind"] == "weld" else pin.ContactType.CONTACT_3D
        cms.append(pin.RigidConstraintModel(kind, model, fa.parentJoint, fa.placement,
                                            fb.parentJoint, fb.placement,
                                            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    cds = pin.StdVec_RigidConstraintData()
    for cm in cms:
        cds.append(cm.createData())
    fid = model.getFrameId(weld.platform)
    rng = np.random.default_rng(4)
    for pose, vel in _states(weld, rng, 4):
        q = weld.tree_configuration(pose)
        data = model.createData()
        pin.computeJointJacobians(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        for cm, cd in zip(cms, cds):
            cm.calc(model, data, cd)
        jc = pin.getConstraintsJacobian(model, data, cms, cds)
        jf = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[[0, 1, 5]]
        v = np.linalg.lstsq(np.vstack((jc, jf)), np.concatenate((np.zeros(len(jc)), vel)),
                            rcond=None)[0]
        u = rng.normal(0.0, 5.0, 4)
        tau = np.zeros(model.nv)
        for k, d in enumerate(weld.drives):
            tau[model.joints[model.getJointId(d.name)].idx_v] = u[k]
        pin.initConstraintDynamics(model, data, cms, cds)
        ddq = pin.constraintDynamics(model, data, q, v, tau, cms, cds,
                                     pin.ProximalSettings(1e-14, 1e-10, 50))
        pin.forwardKinematics(model, data, q, v, ddq)
        acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(weld.acceleration(pose, vel, u),
                                   [acc.linear[0], acc.linear[1], acc.angular[2]],
                                   rtol=1e-7, atol=1e-7)


def test_a_weld_that_cannot_close_names_the_loop(robots):
    """A weld whose frames' orientations differ by a fixed 90 degrees cannot close from the
    reference: the reference is refused, naming a closure loop."""
    _, _, table, folder = robots
    text = (folder / "weld.urdf").read_text().replace(
        '<child link="anchor4"/>\n    <origin xyz="-0.07071067811865475 0.07071067811865475 0" '
        'rpy="0 0 0.0"/>',
        '<child link="anchor4"/>\n    <origin xyz="-0.07071067811865475 0.07071067811865475 0" '
        'rpy="1.5707963 0 0.0"/>')
    (folder / "tilted.urdf").write_text(text)
    with pytest.raises(RobotConfigError) as info:
        load_robot({**table, "file": "tilted.urdf"}, base_dir=folder, source="tilted.toml")
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("tilted.toml: reference: the loops cannot be "
                                              "closed"), msg
