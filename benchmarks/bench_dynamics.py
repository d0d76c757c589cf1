"""Speed of the robot model: robot.dynamics and one rigid-plant control period.

Prints medians over repeated timings (warm, compiled) for the default robot, and the rigid plant's
real-time factor at a 1 ms control period with the default integration settings.
Targets (2-core machine): dynamics <= 20 us median; rigid plant >= 10x real time.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from antibacklash.plants import RigidPlant
from antibacklash.robot import Robot


def median_us(fn, repeat: int = 30, number: int = 2000) -> float:
    fn()  # compile / warm up
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        samples.append((time.perf_counter() - t0) / number * 1e6)
    return statistics.median(samples)


def main() -> None:
    robot = Robot.default()
    pose = np.array([0.05, -0.03, 0.02])
    vel = np.array([0.3, -0.2, 0.1])
    u = np.array([1.0, -1.0, 1.0, -1.0])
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
    print(f"robot.dynamics (default 4-RRR)           median {t_dyn:8.2f} us   target <= 20 us")
    print(f"robot.acceleration                       median {t_acc:8.2f} us")
    print(f"mixed form (11x11 solve, NumPy)          median {t_mixed:8.2f} us   "
          f"({t_mixed / t_acc:.1f}x the reduced form)")
    print(f"rigid plant, one 1 ms period ({plant.substeps(period)} RK4 steps) median "
          f"{t_period:8.2f} us   real-time factor {rtf:.1f}x   target >= 10x")


if __name__ == "__main__":
    main()
