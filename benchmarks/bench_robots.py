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
  along the default path: target <= 150 us;
* the spatial robots (examples/robots/stewart8.toml, the eight-leg Stewart platform, task
  spatial, 6 x 8 B; examples/robots/delta4.toml, the four-arm Delta, where present): (f, B) at
  a solved and along a moving pose, one ``pin.constraintDynamics`` call of the same model, and
  the IDC + optimal step along a small spatial motion around home (targets for the Stewart
  platform: (f, B) <= 200 us, the step <= 400 us).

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
#: The Stewart platform's (f, B) and IDC + optimal step, us.
TARGET_STEWART_US, TARGET_STEWART_STEP_US = 200.0, 400.0
#: The spatial robot files benchmarked when present (name, file).
SPATIAL = (("stewart8", "stewart8.toml"), ("delta4", "delta4.toml"))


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
    """A callable that evaluates (f, B) along a slow circle around home (a new pose each call;
    a spatial task also turns the platform about x and z)."""
    state = {"k": 0}
    vel = np.full(robot.m, 0.1)

    def call():
        k = state["k"] = state["k"] + 1
        a = 1e-3 * k
        pose = robot.home.copy()
        pose[0] += scale * np.cos(a)
        pose[1] += scale * np.sin(a)
        if robot.m == 6:
            pose[3] += scale * np.sin(a)
            pose[5] += scale * np.cos(a)
        return robot.dynamics(pose, vel)
    return call


def _spatial_reference(robot, duration: float = 0.3):
    """A small smooth motion around home (every coordinate on its own sine, 20 mm and 20 mrad),
    sampled at the default period, for the control step's timing."""
    from antibacklash.trajectory import Reference

    period = default_reference().period
    t = np.arange(0.0, duration, period)
    w = 2.0 * np.pi * (1.0 + np.arange(robot.m) / robot.m)
    amp = 0.02 * np.ones(robot.m)
    ph = w[None, :] * t[:, None]
    pose = robot.home + amp * (1.0 - np.cos(ph))
    vel = amp * w * np.sin(ph)
    acc = amp * w ** 2 * np.cos(ph)
    s = np.zeros_like(t)
    return Reference(t=t, pose=pose, velocity=vel, acceleration=acc, s=s, s_dot=s, s_ddot=s,
                     period=period, task=robot.task_name)


def _step_us(robot, ref, repeat: int = 5) -> tuple[float, float]:
    """The IDC + optimal control step (model evaluation included), us: the median of
    ``simulate``'s step times (wall clock, the robot shared with the rigid plant), and the
    median process CPU time of ``controller.step`` replaying the closed loop's measured states
    ``repeat`` times (a new pose every step)."""
    controller = IDC(robot, antibacklash="optimal")
    res = simulate(RigidPlant(robot), controller, ref)
    wall = float(np.median(res.step_time)) * 1e6
    controller.reset(ref)
    poses, vels = res.pose.copy(), res.velocity.copy()
    clock = time.process_time
    per = []
    for _ in range(repeat):
        for k in range(len(poses)):
            t0 = clock()
            controller.step(k, poses[k], vels[k])
            per.append(clock() - t0)
    return wall, statistics.median(per) * 1e6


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
    (w0, c0), (w1, c1) = (_step_us(robot, ref) for robot in (native, urdf))
    print(f"IDC + optimal control step along the default path (model included; simulate's "
          f"wall-clock median / CPU time per step): native {w0:.1f} / {c0:.1f} us, URDF 4-RRR "
          f"{w1:.1f} / {c1:.1f} us ({c1 / c0:.1f}x), target <= {TARGET_STEP_US:g} us")
    spatial(native)


def spatial(native) -> None:
    """The spatial robots' rows: (f, B) at a solved and a moving pose, one constraintDynamics
    call of the same model, the IDC + optimal step."""
    robots = {name: load_robot(ROBOTS / file) for name, file in SPATIAL
              if (ROBOTS / file).exists()}
    if not robots:
        return
    pose, vel = np.array([0.02, 0.01, 0.05]), np.array([0.1, -0.05, 0.2])
    labels, fns = ["native 4-RRR"], [lambda: native.dynamics(pose, vel)]
    for name, robot in robots.items():
        p = robot.home + 0.01
        v = np.full(robot.m, 0.1)
        labels += [f"{name} (same pose)", f"{name} (moving pose)",
                   f"pin.constraintDynamics ({name})"]
        fns += [lambda r=robot, p=p, v=v: r.dynamics(p, v), _moving(robot),
                _constraint_dynamics(robot)]
    meds = interleaved_us(fns, number=100)
    base = meds[0]
    print("spatial robots, (f, B) per call (x: ratio to the native 4-RRR; cd: ratio to one "
          "constraintDynamics call of the same model):")
    print(f"  {labels[0]:40s} {base:8.1f} us  {1.0:6.1f}x")
    cds = {}
    for i, name in enumerate(robots):
        same, moving, cd = meds[1 + 3 * i:4 + 3 * i]
        cds[name] = cd
        for label, med in zip(labels[1 + 3 * i:4 + 3 * i], (same, moving, cd)):
            print(f"  {label:40s} {med:8.1f} us  {med / base:6.1f}x  {med / cd:5.2f} cd")
    for name, robot in robots.items():
        wall, cpu = _step_us(robot, _spatial_reference(robot))
        target = (f", targets (f, B) <= {TARGET_STEWART_US:g} us, step <= "
                  f"{TARGET_STEWART_STEP_US:g} us" if name == "stewart8" else "")
        print(f"IDC + optimal control step, {name} ({robot.m} x {robot.n} B, a small motion "
              f"around home, model included; wall-clock median / CPU time per step): "
              f"{wall:.1f} / {cpu:.1f} us = {wall / cds[name]:.2f} cd{target}")


if __name__ == "__main__":
    main()
