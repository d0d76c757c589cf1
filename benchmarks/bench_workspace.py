"""Speed of the backlash-free workspace map: ``margin_map`` of the default 4-RRR on a 200 x 200
x, y grid at psi = 0 (a = 5 m/s^2, |u| <= 40 N m, rl = [-1, 1, -1, 1] N m, zero velocity), the
median of five runs in one process and the cost per pose; then the same grid with the best of
the 16 sign patterns at each pose, with a velocity bound (4 corners of f) and, for comparison,
the generic path of any robot (its ``check_reach``/``dynamics`` per pose) on a 40 x 40 grid.

Target (2-core machine): <= 2 s for the 200 x 200 grid.

    python benchmarks/bench_workspace.py [--resolution 200] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from antibacklash import Robot
from antibacklash.workspace import margin_map, required_box


class _Generic:
    """The robot through the interface alone (``packed()`` None): the generic path."""

    def __init__(self, robot):
        self._robot = robot

    def __getattr__(self, name):
        return getattr(self._robot, name)

    def packed(self, *, rotor_inertia: bool = True):
        return None


def _grid(resolution: int, extent: float = 0.42) -> np.ndarray:
    axis = np.linspace(-extent, extent, resolution)
    X, Y = np.meshgrid(axis, axis)
    return np.stack([X, Y, np.zeros_like(X)], axis=-1)


def _median(call, repeat: int) -> float:
    walls = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        call()
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    robot = Robot.default()
    rl = [-1.0, 1.0, -1.0, 1.0]
    d = required_box(robot, 5.0)
    grid = _grid(args.resolution)
    poses = grid.shape[0] * grid.shape[1]
    margin_map(robot, _grid(5), d, lo=-40.0, hi=40.0, rl=rl)      # warm up (compiled kernels)
    result = margin_map(robot, grid, d, lo=-40.0, hi=40.0, rl=rl)
    wall = _median(lambda: margin_map(robot, grid, d, lo=-40.0, hi=40.0, rl=rl), args.repeat)
    cell = float((grid[0, 1, 0] - grid[0, 0, 0]) ** 2)
    print(f"margin_map, default 4-RRR, {args.resolution} x {args.resolution} grid "
          f"({poses} poses): median {wall:.3f} s (target <= 2 s), {wall / poses * 1e6:.2f} us "
          f"per pose")
    print(f"  reachable {result.reachable.sum() * cell:.4f} m^2, backlash-free at 5 m/s^2 "
          f"{result.inside.sum() * cell:.4f} m^2")
    best = _median(lambda: margin_map(robot, grid, d, lo=-40.0, hi=40.0), args.repeat)
    print(f"  best of the 16 patterns at each pose: median {best:.3f} s "
          f"({best / poses * 1e6:.2f} us per pose)")
    fast = _median(lambda: margin_map(robot, grid, d, lo=-40.0, hi=40.0, rl=rl, velocity=0.5),
                   args.repeat)
    print(f"  with a velocity bound of 0.5 m/s, rad/s (4 corners): median {fast:.3f} s "
          f"({fast / poses * 1e6:.2f} us per pose)")
    small = _grid(40)
    t0 = time.perf_counter()
    margin_map(_Generic(robot), small, d, lo=-40.0, hi=40.0, rl=rl)
    slow = time.perf_counter() - t0
    print(f"  the generic path (check_reach, dynamics per pose), 40 x 40: {slow:.3f} s "
          f"({slow / 1600 * 1e6:.1f} us per pose)")


if __name__ == "__main__":
    main()
