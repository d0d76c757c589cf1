"""Speed of the controllers: median time per control step (model evaluation included) along the
default path, the same for symmetric 3-, 4-, 5- and 6-RRR robots, and the wall time of the whole
default experiment (`antibacklash run`).

Targets (2-core machine): IDC + optimal <= 50 us, SMC + optimal <= 60 us, GPC (horizon 10) + qp
<= 500 us per step; the whole default `antibacklash run` <= 60 s; on every n-RRR (n = 3..6,
`Robot.symmetric(n)` with the best sign pattern of the default path as rl) each of IDC + optimal,
SMC + optimal and GPC + qp within 2x of the 4-RRR's time per step, measured in one process.
`--legs-only` prints only that table.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
import warnings

import numpy as np

from antibacklash import Robot
from antibacklash.allocation import sign_patterns
from antibacklash.control import GPC, IDC, SMC
from antibacklash.plants import RigidPlant
from antibacklash.reporting import run_experiment
from antibacklash.scenario import scenario_from_dict
from antibacklash.simulation import simulate
from antibacklash.trajectory import default_reference

CASES = [("IDC", IDC, "none", None), ("IDC", IDC, "optimal", 50), ("IDC", IDC, "paper", None),
         ("SMC", SMC, "none", None), ("SMC", SMC, "optimal", 60),
         ("GPC", GPC, "none", None), ("GPC", GPC, "qp", 500), ("GPC", GPC, "preload", None)]


LEG_CASES = [("IDC", IDC, "optimal"), ("SMC", SMC, "optimal"), ("GPC", GPC, "qp")]


def per_legs(ref, legs=(3, 4, 5, 6), repeats: int = 5) -> None:
    """Per-step medians of IDC/SMC + optimal and GPC + qp on symmetric n-RRR robots, the robots
    interleaved in each repeat (so that a slow spell of a shared machine falls on all of them)."""
    times: dict[tuple[str, int], list[float]] = {}
    partial: set[tuple[str, int]] = set()
    robots = {}
    for n in legs:
        robot = Robot.symmetric(n)
        robots[n] = robot, sign_patterns(robot, ref)[0].rl
        simulate(RigidPlant(robot), IDC(robot, antibacklash="optimal", rl=robots[n][1]),
                 ref.head(0.05))  # compile and warm up
    for _ in range(repeats):
        for n in legs:
            robot, rl = robots[n]
            for label, cls, ab in LEG_CASES:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)  # a run that stops early
                    res = simulate(RigidPlant(robot), cls(robot, antibacklash=ab, rl=rl), ref)
                times.setdefault((label, n), []).append(float(np.median(res.step_time)) * 1e6)
                if res.partial:
                    partial.add((label, n))
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"per control step on symmetric n-RRR robots (best sign pattern of the path as rl), "
          f"medians of {repeats} interleaved runs, x = ratio to the 4-RRR (target <= 2x):")
    print("  " + " " * 14 + "".join(f"{f'{n}-RRR':>18s}" for n in legs))
    for label, _, ab in LEG_CASES:
        cells = "".join(f"{med[label, n]:8.1f}{'*' if (label, n) in partial else ' '}us "
                        f"{med[label, n] / med[label, 4]:4.2f}x" for n in legs)
        print(f"  {label + ' + ' + ab:14s}{cells}")
    if partial:
        print("  * the run stopped early (diverged): a robot without redundancy cannot keep a "
              "sign pattern the path's torques do not have; the time is that of the steps run")


def main() -> None:
    robot = Robot.default()
    ref = default_reference()
    if "--legs-only" in sys.argv:
        per_legs(ref)
        return
    simulate(RigidPlant(robot), IDC(robot, antibacklash="optimal"), ref.head(0.05))  # warm up
    print(f"per control step along the default path ({len(ref.t)} steps), medians of 3 runs:")
    base = {}
    for label, cls, ab, target in CASES:
        meds = []
        for _ in range(3):
            res = simulate(RigidPlant(robot), cls(robot, antibacklash=ab), ref)
            meds.append(float(np.median(res.step_time)) * 1e6)
        med = statistics.median(meds)
        base.setdefault(label, med)
        goal = f"target <= {target} us" if target else ""
        print(f"  {label} + {ab:8s} {med:8.1f} us   ({med / base[label]:.2f}x {label} none)  {goal}")
    per_legs(ref)
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        run_experiment(scenario_from_dict({}), out, log=lambda s: None)
        wall = time.perf_counter() - t0
    print(f"whole default experiment (every run, the GPC penalty study, figures, summaries): "
          f"{wall:.1f} s   target <= 60 s")


if __name__ == "__main__":
    main()
