"""Speed of the controllers: median time per control step (model evaluation included) along the
default path, and the wall time of the whole default experiment (`antibacklash run`).

Targets (2-core machine): IDC + optimal <= 50 us, SMC + optimal <= 60 us, GPC (horizon 10) + qp
<= 500 us per step; the whole default `antibacklash run` <= 60 s.
"""

from __future__ import annotations

import statistics
import tempfile
import time

import numpy as np

from antibacklash import Robot
from antibacklash.control import GPC, IDC, SMC
from antibacklash.plants import RigidPlant
from antibacklash.reporting import run_experiment
from antibacklash.scenario import scenario_from_dict
from antibacklash.simulation import simulate
from antibacklash.trajectory import default_reference

CASES = [("IDC", IDC, "none", None), ("IDC", IDC, "optimal", 50), ("IDC", IDC, "paper", None),
         ("SMC", SMC, "none", None), ("SMC", SMC, "optimal", 60),
         ("GPC", GPC, "none", None), ("GPC", GPC, "qp", 500), ("GPC", GPC, "preload", None)]


def main() -> None:
    robot = Robot.default()
    ref = default_reference()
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
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        run_experiment(scenario_from_dict({}), out, log=lambda s: None)
        wall = time.perf_counter() - t0
    print(f"whole default experiment (8 runs, figures, summaries): {wall:.1f} s   target <= 60 s")


if __name__ == "__main__":
    main()
