"""Cost of the sign-pattern study (``antibacklash signs``), against the per-sample distribution.

:func:`antibacklash.allocation.patterns.rank` tests every pattern at the start of the path by a
feasibility test (the closed form for one redundant drive, the compiled QP in ``y2`` and one
HiGHS linear programme for more) and decomposes each sample's ``B`` once for every pattern it
evaluates. The reference here is the study as a loop of ``distribute(method="optimal")`` calls:
the least-violation distribution at the start for every pattern, then at every sample for each
pattern it keeps. Both must rank the same patterns in the same order with the same energies;
the script checks that and prints the median time of each (seconds) and their ratio.

Two problems: the default 4-RRR along the default path (3 x 4, every sample), and the eight-leg
Stewart platform of ``examples/scenario_stewart.toml`` (6 x 8, r = 2) on every ``--stride``-th
sample of its path (a reduced count, so that the run stays under a minute).

Run: ``python benchmarks/bench_signs.py [--repeat 3] [--stride 40]``.
"""

from __future__ import annotations

import argparse
import itertools
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from antibacklash.allocation import distribute
from antibacklash.allocation.distribution import _limits
from antibacklash.allocation.patterns import feed_forward, rank
from antibacklash.allocation.rule import boxes_of, slack, worst

ROOT = Path(__file__).resolve().parents[1]


def reference_rank(Bs, bs, t, period, margin, lb, ub):
    """The ranking by ``distribute`` alone (least violation at the start, then every sample)."""
    n, samples = Bs.shape[2], Bs.shape[0]
    found = []
    for signs in itertools.product((-1.0, 1.0), repeat=n):
        pattern = np.array(signs)
        rl = margin * pattern
        reach = distribute(Bs[0], np.zeros(Bs.shape[1]), pattern, "optimal").feasible
        if not reach and not distribute(Bs[0], bs[0], rl, "optimal", lb, ub).feasible:
            continue
        lo, hi = boxes_of(rl, lb, ub)
        count, least, e = 0, math.inf, 0.0
        for j in range(samples):
            a = distribute(Bs[j], bs[j], rl, "optimal", lb, ub)
            e += float(a.u @ a.u)
            count += bool(a.feasible)
            worst(a.u, lo, hi)
            least = min(least, float(slack(a.u, lo, hi)[rl != 0].min(initial=math.inf)))
        found.append((count != samples, e * period if count == samples else -count,
                      -pattern[-1], tuple(pattern), e * period, count))
    return sorted(found)


def _problem(scenario: str | None, stride: int):
    """The feed-forward of a scenario's path (read as ``antibacklash signs`` reads it: without
    its own requirement), every ``stride``-th sample."""
    import tomllib

    from antibacklash.scenario import robot_from_scenario, scenario_from_dict

    path = None if scenario is None else ROOT / scenario
    d = {} if path is None else tomllib.loads(path.read_text())
    base = ROOT if path is None else path.parent
    robot = robot_from_scenario(d, base, None)
    plain = {k: v for k, v in d.items() if k not in ("rl", "rl_margin")}
    scen = scenario_from_dict({**plain, "rl": [0.0] * robot.n}, base_dir=base)
    Bs, bs = feed_forward(robot, scen.reference)
    t = np.asarray(scen.reference.t, dtype=float)
    margin = float(d.get("rl_margin", 1.0))
    lb, ub = _limits(scen.lb, scen.ub, robot.n)
    return Bs[::stride], bs[::stride], t[::stride], float(scen.reference.period), margin, lb, ub


def _median(f, repeat: int) -> tuple[float, object]:
    times, got = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        got = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), got


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--stride", type=int, default=40, help="Stewart: every k-th sample")
    args = parser.parse_args(argv)
    print(f"python {platform.python_version()}, {platform.machine()}, median of {args.repeat}")
    print("| problem | samples | patterns kept | reference [s] | rank [s] | ratio |")
    print("|---|---|---|---|---|---|")
    same = True
    for name, scenario, stride in (("4-RRR (default)", None, 1),
                                   ("Stewart 6 x 8", "examples/scenario_stewart.toml",
                                    args.stride)):
        prob = _problem(scenario, stride)
        rank(*prob)  # compile and warm up
        t_ref, ref = _median(lambda p=prob: reference_rank(*p), args.repeat)
        t_new, new = _median(lambda p=prob: rank(*p), args.repeat)
        assert isinstance(ref, list) and isinstance(new, list)
        ok = [tuple(p.pattern) for p in new] == [r[3] for r in ref] and all(
            p.energy == r[4] and p.feasible_samples == r[5] for p, r in zip(new, ref))
        same &= ok
        print(f"| {name} | {len(prob[0])} | {len(new)} | {t_ref:.3f} | {t_new:.3f} | "
              f"{t_ref / t_new:.1f}x |" + ("" if ok else " RESULTS DIFFER"))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
