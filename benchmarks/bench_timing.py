"""Speed of the time-optimal backlash-free law: ``fastest_law`` on the default robot and path with
1000 grid points (lb = -40, ub = 40 N m, rl = [-1, 1, -1, 1] N m), and the share of the time
spent building the constraints (the model and the zonotope at every grid point) against the time
in toppra. Medians of five runs in one process. Then the smooth time-optimal law
(``smooth_optimal_law`` with the plan's default bounds: torque rate 16000 N m/s, unloading
707 N m/s, reserve 0.05, 300 grid points), its planning time and the share in the solver
(Clarabel), once (the closed-loop reserve search of ``plan --reserve auto`` is not included).

Targets (2-core machine): <= 1 s (bang-bang), <= 10 s (smooth).

    python benchmarks/bench_timing.py [--grid 1000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from antibacklash import Robot
from antibacklash.timing import SmoothReport, check_law, fastest_law, smooth_optimal_law
from antibacklash.trajectory import Path, trapezoidal


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    robot, path = Robot.default(), Path.stadium()
    rl = np.array([-1.0, 1.0, -1.0, 1.0])
    fastest_law(path, robot, rl, -40.0, 40.0, grid=50)  # warm up (imports, compiled kernels)
    walls, parts = [], []
    law = None
    for _ in range(args.repeat):
        spent: dict = {}
        t0 = time.perf_counter()
        law = fastest_law(path, robot, rl, -40.0, 40.0, grid=args.grid, timings=spent)
        walls.append(time.perf_counter() - t0)
        parts.append(spent)
    wall = statistics.median(walls)
    cons = statistics.median(p["constraints"] for p in parts)
    top = statistics.median(p["toppra"] for p in parts)
    print(f"fastest_law, default robot and path, {args.grid} grid points: median {wall:.3f} s "
          f"(target <= 1 s)")
    print(f"  building the constraints {cons:.3f} s ({cons / wall:.0%}), toppra {top:.3f} s "
          f"({top / wall:.0%}), rest {wall - cons - top:.3f} s")
    t0 = time.perf_counter()
    check = check_law(path, trapezoidal(0.5, 5.0), robot, rl, -40.0, 40.0)
    print(f"check_law of the default law (1907 samples, with max_scale): "
          f"{time.perf_counter() - t0:.3f} s")
    print(f"durations: default law {path.duration(trapezoidal(0.5, 5.0)):.3f} s, its max_scale "
          f"{check.max_scale:.3f}; time-optimal {path.duration(law):.3f} s")
    report = SmoothReport()
    t0 = time.perf_counter()
    smooth = smooth_optimal_law(path, robot, rl, -40.0, 40.0, rate_max=16000.0,
                                unload_rate=707.1, reserve=0.05, report=report)
    wall = time.perf_counter() - t0
    print(f"smooth_optimal_law, default robot and path: {wall:.2f} s (target <= 10 s), "
          f"{report.iterations + 1} convex subproblems, solver {report.solver_s:.2f} s "
          f"({report.solver_s / wall:.0%}), building {report.build_s:.2f} s; duration "
          f"{path.duration(smooth):.3f} s")


if __name__ == "__main__":
    main()
