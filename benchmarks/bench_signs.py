"""Cost of the sign-pattern study (``antibacklash signs``), against the per-sample distribution.

:func:`antibacklash.allocation.patterns.rank` tests every pattern at the start of the path by a
feasibility test (the closed form for one redundant drive, the compiled QP in ``y2`` and one
HiGHS linear programme for more) and decomposes each sample's ``B`` once for every pattern it
evaluates. The reference here is the study as it was: the least-violation distribution
``distribute(method="optimal")`` as the test at the start for every pattern, then one call per
sample for each pattern it keeps (a non-3-row ``B``; the compiled 3 x n loop is unchanged, so
the default robot's ratio shows that nothing regressed). Both must rank the same patterns in
the same order with the same energies; the script checks that and prints the median time of
each (seconds) and their ratio.

The column "rank, linprog" is the study as it is with its least-violation linear programmes
solved through ``scipy.optimize.linprog`` (as they were before
:func:`antibacklash.allocation.rule.min_last` called SciPy's HiGHS directly): the same process,
the same results (checked), the time before and after.

Two problems: the default 4-RRR along the default path (3 x 4, every sample), and the eight-leg
Stewart platform of ``examples/scenario_stewart.toml`` (6 x 8, r = 2) on every ``--stride``-th
sample of its path (a reduced count, so that the run stays under a minute).

Run: ``python benchmarks/bench_signs.py [--repeat 3] [--stride 100]``.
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

from antibacklash.allocation import _fast, distribute, rule
from antibacklash.allocation.distribution import _limits
from antibacklash.allocation.patterns import _along, _along_general, feed_forward, rank

ROOT = Path(__file__).resolve().parents[1]


def reference_rank(Bs, bs, t, period, margin, lb, ub):
    """The ranking as it was computed before: the least-violation distribution of
    ``distribute`` as the feasibility test at the start for every pattern, and a decomposition
    per sample and pattern (a non-3-row ``B``); the compiled 3 x n loop as it is."""
    m, n = Bs.shape[1], Bs.shape[2]
    samples = Bs.shape[0]
    compiled = m == 3
    found = []
    for signs in itertools.product((-1.0, 1.0), repeat=n):
        pattern = np.array(signs)
        rl = margin * pattern
        free = np.full(n, -math.inf), np.full(n, math.inf)
        if compiled:
            got = _fast.solve(Bs[0], np.zeros(3), pattern, *free, _fast.OPTIMAL)
            reach = bool(got[1] and got[2])
        else:
            reach = distribute(Bs[0], np.zeros(m), pattern, "optimal", *free).feasible
        if not reach:
            if compiled:
                got = _fast.solve(Bs[0], bs[0], rl, lb, ub, _fast.OPTIMAL)
                meets = got[1] and got[2]
            else:
                meets = distribute(Bs[0], bs[0], rl, "optimal", lb, ub).feasible
            if not meets:
                continue
        count, _, _, _, e, _, ok = (_along(Bs, bs, rl, lb, ub) if compiled
                                    else (0, -1, -1, 0.0, 0.0, 0.0, False))
        if not ok:
            count, _, _, _, e, _ = _along_general(Bs, bs, rl, lb, ub)
        found.append((count != samples, e * period if count == samples else -count,
                      -pattern[-1], tuple(pattern), e * period, count))
    return sorted(found)


def _through_linprog(f):
    """``f()`` with the least-violation linear programmes solved by ``scipy.optimize.linprog``
    (the fallback of :class:`~antibacklash.allocation.rule._MinLast`)."""
    saved = list(rule._MIN_LAST)
    slow = rule._MinLast()
    slow.core = None
    rule._MIN_LAST[:] = [slow]
    try:
        return f()
    finally:
        rule._MIN_LAST[:] = saved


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
    parser.add_argument("--stride", type=int, default=100, help="Stewart: every k-th sample")
    args = parser.parse_args(argv)
    print(f"python {platform.python_version()}, {platform.machine()}, median of {args.repeat}")
    print("| problem | samples | patterns kept | reference [s] | rank, linprog [s] | rank [s] | "
          "ratio to reference | ratio to linprog |")
    print("|---|---|---|---|---|---|---|---|")
    same = True
    for name, scenario, stride in (("4-RRR (default)", None, 1),
                                   ("Stewart 6 x 8", "examples/scenario_stewart.toml",
                                    args.stride)):
        prob = _problem(scenario, stride)
        rank(*prob)  # compile and warm up
        t_ref, ref = _median(lambda p=prob: reference_rank(*p), args.repeat)
        t_lp, old = _median(lambda p=prob: _through_linprog(lambda: rank(*p)), args.repeat)
        t_new, new = _median(lambda p=prob: rank(*p), args.repeat)
        assert isinstance(ref, list) and isinstance(new, list) and isinstance(old, list)
        ok = [tuple(p.pattern) for p in new] == [r[3] for r in ref] and all(
            p.energy == r[4] and p.feasible_samples == r[5] for p, r in zip(new, ref))
        ok &= [p.describe() for p in new] == [p.describe() for p in old]
        same &= ok
        print(f"| {name} | {len(prob[0])} | {len(new)} | {t_ref:.3f} | {t_lp:.3f} | "
              f"{t_new:.3f} | {t_ref / t_new:.1f}x | {t_lp / t_new:.1f}x |"
              + ("" if ok else " RESULTS DIFFER"))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
