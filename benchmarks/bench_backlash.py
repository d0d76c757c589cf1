"""Speed of the gear-backlash plant: cost of one 1 ms control period and the closed-loop real-time
factor with IDC on the default path (docs/design.md, section 7).

Prints, for the default BacklashPlant (3 arcmin, 2e4 N m/rad, automatic step):

* the median cost of one period with the gears preloaded (no contact changes), and of the same
  period with motor-side sensing (one measurement: the forward kinematics of the motor angles)
  without and with the ``"gear-model"`` compensation (its model advanced in the step), with
  their ratios;
* in closed loop with IDC (``antibacklash="none"`` and ``"optimal"``): the median and mean cost of
  the plant's period (contact changes included), the RK4 steps and contact changes per period,
  and the real-time factor of the whole loop (simulated time / wall time, best of 3);
* the same loop on the rigid plant, measured in the same run, as the baseline.

Target: the backlash plant's period well under 200 us (aim < 100 us), loop >= 5x real time.
Without ``antibacklash.control`` an inline PD + feed-forward controller stands in for IDC.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from antibacklash.plants import RigidPlant
from antibacklash.plants.gear import BacklashPlant
from antibacklash.robot import HOME, Robot
from antibacklash.trajectory import default_reference

PERIOD = 1e-3


def timed(plant):
    """The plant with its step() timed: (plant, list that receives the wall time of each step)."""
    times: list[float] = []
    step = plant.step

    def timed_step(u, period):
        t0 = time.perf_counter()
        out = step(u, period)
        times.append(time.perf_counter() - t0)
        return out

    plant.step = timed_step
    return plant, times


def closed_loop(robot, ref, plant, antibacklash: str):
    """One run of the default path; returns the wall time (s)."""
    try:
        from antibacklash.control import IDC
        from antibacklash.simulation import simulate
    except ImportError:  # before the controllers exist: PD + feed-forward, minimum norm
        return _inline_loop(robot, ref, plant)
    controller = IDC(robot, antibacklash=antibacklash)
    t0 = time.perf_counter()
    simulate(plant, controller, ref)
    return time.perf_counter() - t0


def _inline_loop(robot, ref, plant, kp=1.0e4, kd=200.0):
    from antibacklash.allocation import distribute

    t0 = time.perf_counter()
    plant.reset(ref.pose[0], ref.velocity[0])
    pose, vel = plant.pose.copy(), plant.velocity.copy()
    for k in range(len(ref.t)):
        f, b = robot.dynamics(pose, vel)
        q = ref.acceleration[k] + kd * (ref.velocity[k] - vel) + kp * (ref.pose[k] - pose)
        u = distribute(b, q + f, method="min-norm").u
        pose, vel = plant.step(u, PERIOD)
        plant.record()
    return time.perf_counter() - t0


def preloaded_period_us(robot, repeat: int = 20, number: int = 200, **settings) -> float:
    """Median cost of one period (``step``, and ``measured`` when the plant senses the motors)
    with the gears preloaded, us."""
    plant = BacklashPlant(robot, **settings)
    plant.reset(HOME)
    u = 2.0 * robot.null_space(HOME)[:, 0]
    motor = plant.sensing == "motor"
    for _ in range(300):  # take up the play, let the impacts die out
        plant.step(u, PERIOD)
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            plant.step(u, PERIOD)
            if motor:
                plant.measured()
        samples.append((time.perf_counter() - t0) / number * 1e6)
    return statistics.median(samples)


def main() -> None:
    robot = Robot.default()
    ref = default_reference(PERIOD)
    sim_time = len(ref.t) * PERIOD
    probe = BacklashPlant(robot)
    print(f"{probe!r}")
    print(f"contact rate Omega = {probe.contact_rate_home:.4g} rad/s, "
          f"{probe.substeps(PERIOD)} RK4 sub-steps per {PERIOD * 1e3:g} ms period")
    closed_loop(robot, ref, BacklashPlant(robot), "none")  # compile / warm up
    t_pre = preloaded_period_us(robot)
    print(f"backlash plant, one period, gears preloaded       median {t_pre:7.1f} us   "
          f"(target well under 200 us, aim < 100 us)")
    t_motor = preloaded_period_us(robot, sensing="motor")
    t_gear = preloaded_period_us(robot, sensing="motor", compensation="gear-model")
    print(f"  the same, motor sensing (+ measured)              median {t_motor:7.1f} us   "
          f"({t_motor / t_pre:.2f}x)")
    print(f"  the same, motor sensing + gear model (+ measured) median {t_gear:7.1f} us   "
          f"({t_gear / t_pre:.2f}x; the model {t_gear / t_motor:.2f}x motor sensing alone)")
    for ab in ("none", "optimal"):
        for kind in ("rigid", "backlash"):
            walls, costs, plant = [], [], None
            for _ in range(3):
                plant, times = timed(RigidPlant(robot) if kind == "rigid" else BacklashPlant(robot))
                walls.append(closed_loop(robot, ref, plant, ab))
                costs.extend(times)
            cost = np.array(costs) * 1e6
            rtf = sim_time / min(walls)
            line = (f"IDC antibacklash={ab:8s} {kind:8s} plant period median "
                    f"{np.median(cost):7.1f} us  mean {cost.mean():7.1f} us   "
                    f"loop {rtf:5.1f}x real time")
            if kind == "backlash":
                periods = len(ref.t)
                line += (f"   ({plant.rk4_steps / periods:.1f} RK4 steps, "
                         f"{plant.events / periods:.2f} contact changes per period)")
            print(line)
    print("target: backlash plant loop >= 5x real time (the rigid loop is the same run's baseline)")


if __name__ == "__main__":
    main()
