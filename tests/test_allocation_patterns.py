"""The sign-pattern study's feasibility test and shared bases (allocation/patterns.py) against the
least-violation distribution they stand for: on random problems of every shape (6 x 8 among
them) the test says ``feasible`` exactly where ``distribute(method="optimal")`` does, and the
ranking on random feed-forwards is that of a loop of ``distribute`` calls, energies included."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from property_examples import examples

from antibacklash.allocation import distribute
from antibacklash.allocation.patterns import _admissible, _basis, _reachable, rank, sign_patterns
from antibacklash.allocation.rule import boxes_of
from antibacklash.errors import ArgumentError

SHAPES = [(6, 8), (6, 9), (6, 7), (4, 7), (3, 6), (2, 5), (3, 4), (5, 5)]


def _problem(seed: int, m: int, n: int):
    rng = np.random.default_rng(seed)
    B = rng.normal(size=(m, n))
    if seed % 7 == 0 and n > m:  # a rank-deficient B: one row repeated
        B[-1] = B[0]
    b = rng.normal(size=m) * rng.choice([0.0, 1.0, 5.0])
    rl = rng.choice([-1.0, 1.0], size=n) * rng.uniform(0.1, 2.0)
    if seed % 5 == 0:
        rl[rng.integers(n)] = 0.0  # a drive without a requirement
    lim = rng.choice([math.inf, 3.0, 10.0])
    return B, b, rl, np.full(n, -lim), np.full(n, lim)


@settings(max_examples=examples(120), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**31 - 1), st.sampled_from(SHAPES))
def test_the_feasibility_test_agrees_with_the_least_violation_distribution(seed, shape):
    B, b, rl, lb, ub = _problem(seed, *shape)
    u1, N = _basis(B, b)
    expected = distribute(B, b, rl, "optimal", lb, ub).feasible
    assert _admissible(u1, N, *boxes_of(rl, lb, ub)) == expected


@pytest.mark.parametrize("shape", [(4, 7), (2, 5)])
def test_reachability_agrees_with_the_least_violation_distribution(shape):
    m, n = shape
    rng = np.random.default_rng(n)
    for _ in range(2):
        B = rng.normal(size=(m, n))
        for signs in itertools.product((-1.0, 1.0), repeat=n):
            pattern = np.array(signs)
            expected = distribute(B, np.zeros(m), pattern, "optimal").feasible
            assert _reachable(B, pattern) == expected, pattern


def _reference(Bs, bs, margin, lb, ub):
    """(pattern, feasible samples, energy sum ||u||^2) by distribute alone, in rank's order."""
    n = Bs.shape[2]
    found = []
    for signs in itertools.product((-1.0, 1.0), repeat=n):
        pattern = np.array(signs)
        rl = margin * pattern
        if not distribute(Bs[0], np.zeros(Bs.shape[1]), pattern, "optimal").feasible and \
                not distribute(Bs[0], bs[0], rl, "optimal", lb, ub).feasible:
            continue
        got = [distribute(B, b, rl, "optimal", lb, ub) for B, b in zip(Bs, bs)]
        count = sum(a.feasible for a in got)
        e = sum(float(a.u @ a.u) for a in got)
        found.append((count != len(Bs), e if count == len(Bs) else -count, -pattern[-1],
                      tuple(pattern), count, e))
    return [(f[3], f[4], f[5]) for f in sorted(found)]


@pytest.mark.parametrize("shape", [(5, 7), (4, 6)])  # r = 2: 6 x 8 in the feasibility test
def test_the_ranking_is_that_of_the_least_violation_distribution(shape):
    m, n = shape
    rng = np.random.default_rng(m * n)
    k = 3 if n == 7 else 6
    # a slowly varying feed-forward: B and b drift from a random start
    B0, dB = rng.normal(size=(m, n)), rng.normal(size=(m, n)) * 0.05
    b0, db = rng.normal(size=m) * 2.0, rng.normal(size=m)
    Bs = np.array([B0 + j * dB for j in range(k)])
    bs = np.array([b0 + j * db for j in range(k)])
    lb, ub = np.full(n, -8.0), np.full(n, 8.0)
    ranked = rank(Bs, bs, np.arange(k) * 0.01, 0.01, 0.5, lb, ub)
    ref = _reference(Bs, bs, 0.5, lb, ub)
    assert [tuple(p.pattern) for p in ranked] == [r[0] for r in ref]
    assert [p.feasible_samples for p in ranked] == [r[1] for r in ref]
    # the same distributions: energies equal up to the summation order of u1 + N y2
    assert [p.energy for p in ranked] == pytest.approx([r[2] * 0.01 for r in ref], rel=1e-13)
    best = rank(Bs, bs, np.arange(k) * 0.01, 0.01, 0.5, lb, ub, best=True)[0]
    assert best.describe() == ranked[0].describe()
    for p in ranked[:4]:  # one pattern alone is evaluated as in the whole ranking
        alone = rank(Bs, bs, np.arange(k) * 0.01, 0.01, 0.5, lb, ub, patterns=[p.pattern])
        assert [a.describe() for a in alone] == [p.describe()]


def test_the_compiled_ranking_of_two_redundant_drives_is_the_least_violation_one():
    """3 x 5 (a 5-RRR: r = 2, the compiled kernels' case): each pattern's feasible samples are
    those where a linear programme in ``u`` (HiGHS, ``B u = b`` in the boxes) finds a point, and
    its energy, least slack and first missing drive are those of ``distribute`` at every sample,
    whose ``u`` is the least-violation point where the pattern cannot be kept (not ``u1``)."""
    from scipy.optimize import linprog

    from antibacklash.allocation.rule import slack, worst

    m, n, k = 3, 5, 4
    rng = np.random.default_rng(305)
    B0, dB = rng.normal(size=(m, n)), rng.normal(size=(m, n)) * 0.05
    b0, db = rng.normal(size=m) * 2.0, rng.normal(size=m)
    Bs = np.array([B0 + j * dB for j in range(k)])
    bs = np.array([b0 + j * db for j in range(k)])
    lb, ub = np.full(n, -8.0), np.full(n, 8.0)
    ranked = rank(Bs, bs, np.arange(k) * 0.01, 0.01, 0.5, lb, ub)
    assert sum(not p.feasible for p in ranked) >= 3  # patterns missed at some samples
    for p in ranked:
        lo, hi = boxes_of(p.rl, lb, ub)
        lp = [linprog(np.zeros(n), A_eq=B, b_eq=b, bounds=list(zip(lo, hi)), method="highs")
              for B, b in zip(Bs, bs)]
        assert p.feasible_samples == sum(res.status == 0 for res in lp), p.pattern
        got = [distribute(B, b, p.rl, "optimal", lb, ub) for B, b in zip(Bs, bs)]
        assert p.energy == pytest.approx(0.01 * sum(float(a.u @ a.u) for a in got), rel=1e-12)
        least = min(float(slack(a.u, lo, hi).min()) for a in got)
        assert p.min_slack == pytest.approx(0.0 if -1e-9 < least < 0.0 else least, abs=1e-9)
        missed = [j for j, a in enumerate(got) if not a.feasible]
        if missed:
            drive = worst(got[missed[0]].u, lo, hi)[1] + 1
            assert p.first_infeasible == (missed[0] * 0.01, drive)
    best = rank(Bs, bs, np.arange(k) * 0.01, 0.01, 0.5, lb, ub, best=True)[0]
    assert best.describe() == ranked[0].describe()
    for p in ranked[:4]:  # one pattern alone is evaluated as in the whole ranking
        alone = rank(Bs, bs, np.arange(k) * 0.01, 0.01, 0.5, lb, ub, patterns=[p.pattern])
        assert [a.describe() for a in alone] == [p.describe()]


def test_a_pattern_that_is_not_n_signs_is_refused_with_one_line():
    from antibacklash import Robot
    from antibacklash.trajectory import default_reference

    with pytest.raises(ArgumentError, match=r"patterns: expected 4 signs \(\+1 or -1\)"):
        sign_patterns(Robot.default(), default_reference().head(0.01), patterns=[[1, 0, 1, -1]])
