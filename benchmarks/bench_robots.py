"""Speed of the robot front ends: (f, B) of the native n-RRR and of PinocchioRobots, one process.

Prints medians over interleaved timings (warm, compiled) of ``robot.dynamics(pose, velocity)``:

* the native 4-RRR (``Robot.default()``, compiled kernels) — the reference of every ratio;
* the same robot from its URDF (examples/robots/4-RRR-urdf.toml) and each example robot only the
  front end describes (the offset 4-RRR, the five-bar with a third leg, the 4-PRR), each
  (a) at the pose of its last call (the tree state kept: the projection alone) and (b) along a
  moving pose (the Newton inverse kinematics from the last solution included);
* one ``pin.constraintDynamics`` call on the URDF 4-RRR (proximal settings, the closures as 3D
  point contacts): the target of the projection is <= 3x of it;
* the IDC + optimal antibacklash control step (the model evaluation included) on the URDF 4-RRR
  along the default path: target <= 150 us.

Run: ``python benchmarks/bench_robots.py`` (needs ``pin``).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from antibacklash.control import IDC
from antibacklash.plants import RigidPlant
from antibacklash.robot import Robot, load_robot
from antibacklash.simulation import simulate
from antibacklash.trajectory import default_reference

ROBOTS = Path(__file__).resolve().parents[1] / "examples" / "robots"
#: The projection may take at most this multiple of one pin.constraintDynamics call.
TARGET_CD = 3.0
#: The IDC + optimal step on the URDF 4-RRR, us.
TARGET_STEP_US = 150.0


def interleaved_us(fns, repeat: int = 15, number: int = 300) -> list[float]:
    """Medians (us of process CPU time per call) of several functions timed in alternation (the
    same machine load; CPU time leaves out the waits of a shared machine)."""
    for fn in fns:
        fn()
    samples: list[list[float]] = [[] for _ in fns]
    for _ in range(repeat):
        for fn, out in zip(fns, samples):
            t0 = time.process_time()
            for _ in range(number):
                fn()
            out.append((time.process_time() - t0) / number * 1e6)
    return [statistics.median(s) for s in samples]


def _moving(robot, scale: float = 0.02):
    """A callable that evaluates (f, B) along a slow circle around home (a new pose each call)."""
    state = {"k": 0}
    vel = np.full(robot.m, 0.1)

    def call():
        k = state["k"] = state["k"] + 1
        a = 1e-3 * k
        pose = robot.home.copy()
        pose[0] += scale * np.cos(a)
        pose[1] += scale * np.sin(a)
        return robot.dynamics(pose, vel)
    return call


def _constraint_dynamics(robot):
    """pin.constraintDynamics on the robot's tree at a state near home (its closures as 3D
    point contacts, proximal settings that converge with the redundant planar rows)."""
    import pinocchio as pin

    model = robot.model
    data = model.createData()
    cms = pin.StdVec_RigidConstraintModel()
    cds = pin.StdVec_RigidConstraintData()
    for c in robot.describe()["closures"]:
        fa, fb = (model.frames[model.getFrameId(f)] for f in c["frames"])
        cm = pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, fa.parentJoint,
                                      fa.placement, fb.parentJoint, fb.placement,
                                      pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        cms.append(cm)
        cds.append(cm.createData())
    pin.initConstraintDynamics(model, data, cms, cds)
    pose = robot.home + 0.01
    q = robot.tree_configuration(pose)
    v = robot.velocity_map(pose) @ np.full(robot.m, 0.1)
    tau = np.zeros(model.nv)
    prox = pin.ProximalSettings(1e-14, 1e-10, 50)
    return lambda: pin.constraintDynamics(model, data, q, v, tau, cms, cds, prox)


def main() -> None:
    native = Robot.default()
    robots = {name: load_robot(ROBOTS / f"{name}.toml")
              for name in ("4-RRR-urdf", "4-RRR-offset", "five_bar_3leg", "4-PRR")}
    pose, vel = np.array([0.02, 0.01, 0.05]), np.array([0.1, -0.05, 0.2])
    labels = ["native 4-RRR"]
    fns = [lambda: native.dynamics(pose, vel)]
    for name, robot in robots.items():
        p = robot.home + 0.01
        v = np.full(robot.m, 0.1)
        labels += [f"{name} (same pose)", f"{name} (moving pose)"]
        fns += [lambda r=robot, p=p, v=v: r.dynamics(p, v), _moving(robot)]
    labels.append("pin.constraintDynamics (URDF 4-RRR)")
    fns.append(_constraint_dynamics(robots["4-RRR-urdf"]))
    meds = interleaved_us(fns)
    base, cd = meds[0], meds[-1]
    print("(f, B) per call, medians of interleaved timings in one process (x: ratio to the "
          f"native 4-RRR; cd: ratio to one constraintDynamics call, target <= {TARGET_CD:g}x "
          "for the projection):")
    for label, med in zip(labels, meds):
        print(f"  {label:40s} {med:8.1f} us  {med / base:6.1f}x  {med / cd:5.2f} cd")
    ref = default_reference().head(0.3)
    urdf = robots["4-RRR-urdf"]
    steps = []
    for robot in (native, urdf):
        res = simulate(RigidPlant(robot), IDC(robot, antibacklash="optimal"), ref)
        steps.append(float(np.median(res.step_time)) * 1e6)
    print(f"IDC + optimal control step along the default path (model included): native "
          f"{steps[0]:.1f} us, URDF 4-RRR {steps[1]:.1f} us ({steps[1] / steps[0]:.1f}x), "
          f"target <= {TARGET_STEP_US:g} us")


if __name__ == "__main__":
    main()
