"""Speed of the robot model: robot.dynamics against MuJoCo's mj_forward, and one rigid-plant period.

Prints medians over repeated timings (warm, compiled) for the default robot at one state:

* ``robot.dynamics`` (f and B of y'' = -f + B u, inputs checked) and MuJoCo's ``mj_forward`` on
  the same robot (the MJCF of :func:`mjcf`: the four legs as hinge chains, the platform on two
  slides and a hinge, the loops closed by ``connect`` equalities, rotor inertia as armature), timed
  interleaved in this one process, and their ratio;
* ``robot.acceleration``, the mixed form's saddle-point solve (NumPy) and the rigid plant's
  real-time factor at a 1 ms control period with the default integration settings.

Targets: robot.dynamics <= 0.5x mj_forward (docs/design.md, section 3); rigid plant >= 10x real
time. Without ``mujoco`` installed the ratio is skipped.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from antibacklash.plants import RigidPlant
from antibacklash.robot import HOME, Robot

#: robot.dynamics may take at most this fraction of mj_forward's time.
TARGET_RATIO = 0.5


def median_us(fn, repeat: int = 30, number: int = 2000) -> float:
    fn()  # compile / warm up
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        samples.append((time.perf_counter() - t0) / number * 1e6)
    return statistics.median(samples)


def interleaved_us(fns, repeat: int = 41, number: int = 2000) -> list[float]:
    """Medians (us per call) of several functions timed in alternation (the same machine load)."""
    for fn in fns:
        fn()
    samples: list[list[float]] = [[] for _ in fns]
    for _ in range(repeat):
        for fn, out in zip(fns, samples):
            t0 = time.perf_counter()
            for _ in range(number):
                fn()
            out.append((time.perf_counter() - t0) / number * 1e6)
    return [statistics.median(s) for s in samples]


def mjcf(robot: Robot) -> str:
    """The robot as an MJCF model, assembled at the home pose (``qpos = 0`` is the home pose).

    Leg i: a hinge at ``A_i`` (link 1, armature ``rotor_inertia``), a hinge at the elbow (link 2),
    and a ``connect`` equality of link 2's end to the platform; the platform moves on slides x, y
    and a hinge psi. Planar inertias as in the robot (the out-of-plane ones do not enter).
    """
    phi, theta = robot.inverse_kinematics(HOME)
    legs, loops = [], []
    for i in range(robot.n):
        (bx, by), l1, l2 = robot.base[i], robot.l1[i], robot.l2[i]
        legs.append(f"""
    <body name="link1_{i}" pos="{bx} {by} 0" axisangle="0 0 1 {phi[i]}">
      <joint type="hinge" axis="0 0 1" armature="{robot.rotor_inertia[i]}"/>
      <inertial pos="{robot.c1[i]} 0 0" mass="{robot.m1[i]}"
                diaginertia="1e-6 {robot.i1[i]} {robot.i1[i]}"/>
      <body name="link2_{i}" pos="{l1} 0 0" axisangle="0 0 1 {theta[i] - phi[i]}">
        <joint type="hinge" axis="0 0 1"/>
        <inertial pos="{robot.c2[i]} 0 0" mass="{robot.m2[i]}"
                  diaginertia="1e-6 {robot.i2[i]} {robot.i2[i]}"/>
      </body>
    </body>""")
        loops.append(f'<connect body1="link2_{i}" body2="platform" anchor="{l2} 0 0"/>')
    gx, gy = robot.gravity
    inertia = robot.platform_inertia
    return f"""<mujoco model="{robot.name}">
  <compiler angle="radian"/>
  <option gravity="{gx} {gy} 0" timestep="0.001"/>
  <worldbody>{"".join(legs)}
    <body name="platform">
      <joint type="slide" axis="1 0 0"/><joint type="slide" axis="0 1 0"/>
      <joint type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{robot.platform_mass}"
                diaginertia="{inertia} {inertia} {inertia}"/>
    </body>
  </worldbody>
  <equality>{"".join(loops)}</equality>
</mujoco>"""


def mujoco_state(robot: Robot, model, data, pose, velocity) -> None:
    """Set MuJoCo's ``qpos``/``qvel`` to the robot's state (joint angles relative to home)."""
    n = robot.n
    phi, theta = robot.inverse_kinematics(pose)
    phi0, theta0 = robot.inverse_kinematics(HOME)
    sd = robot.velocity_map(pose) @ velocity
    for i in range(n):
        data.qpos[2 * i] = phi[i] - phi0[i]
        data.qpos[2 * i + 1] = (theta[i] - phi[i]) - (theta0[i] - phi0[i])
        data.qvel[2 * i] = sd[i]
        data.qvel[2 * i + 1] = sd[n + i] - sd[i]
    data.qpos[2 * n:] = pose
    data.qvel[2 * n:] = velocity


def main() -> None:
    robot = Robot.default()
    pose = np.array([0.05, -0.03, 0.02])
    vel = np.array([0.3, -0.2, 0.1])
    u = np.array([1.0, -1.0, 1.0, -1.0])
    try:
        import mujoco
    except ImportError:
        mujoco = None
    if mujoco is not None:
        model = mujoco.MjModel.from_xml_string(mjcf(robot))
        data = mujoco.MjData(model)
        mujoco_state(robot, model, data, pose, vel)
        mujoco.mj_forward(model, data)
        closure = float(np.abs(data.efc_pos[:data.nefc]).max())
        t_dyn, t_mj = interleaved_us([lambda: robot.dynamics(pose, vel),
                                      lambda: mujoco.mj_forward(model, data)])
    else:
        t_dyn = median_us(lambda: robot.dynamics(pose, vel))
    t_acc = median_us(lambda: robot.acceleration(pose, vel, u))
    # NumPy reference for the same quantity: the mixed form's 11 x 11 saddle-point solve.
    s = robot.coordinates(pose)
    sd = robot.velocity_map(pose) @ vel
    t_mixed = median_us(lambda: robot.mixed_acceleration(s, sd, u), repeat=10, number=300)

    plant = RigidPlant(robot)
    period = 1e-3

    def one_period():
        plant.reset(pose, vel)
        plant.step(u, period)

    t_period = median_us(one_period)
    rtf = period * 1e6 / t_period
    print(f"robot.dynamics (default 4-RRR)           median {t_dyn:8.2f} us")
    if mujoco is not None:
        print(f"mujoco.mj_forward (same robot, {model.nv} dof, {data.nefc} constraint rows; loop "
              f"closure {closure:.1e} m) median {t_mj:8.2f} us")
        print(f"ratio robot.dynamics / mj_forward        {t_dyn / t_mj:8.2f}x    "
              f"target <= {TARGET_RATIO}x   (mujoco {mujoco.__version__}, interleaved)")
    else:
        print("mujoco is not installed: no ratio to mj_forward")
    print(f"robot.acceleration                       median {t_acc:8.2f} us")
    print(f"mixed form (11x11 solve, NumPy)          median {t_mixed:8.2f} us   "
          f"({t_mixed / t_acc:.1f}x the reduced form)")
    print(f"rigid plant, one 1 ms period ({plant.substeps(period)} RK4 steps) median "
          f"{t_period:8.2f} us   real-time factor {rtf:.1f}x   target >= 10x")


if __name__ == "__main__":
    main()
