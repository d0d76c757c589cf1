"""Conformance of the antibacklash rule's compiled fast path with its general path.

The rule (:mod:`antibacklash.allocation.rule`) is written once; its scalar functions are compiled
with Numba and keep their pure-Python originals as ``.py_func``. The controllers' case (a
well-conditioned 3 x 4 ``B``) takes one compiled call (:mod:`antibacklash.allocation._fast`); the
general path takes ``u1`` and ``N`` from the complete orthogonal decomposition and calls the rule
from Python. Both must give the same allocation on the same problems, and every compiled function
the same numbers as its pure original.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from property_examples import examples

from antibacklash.allocation import DriveBounds, _fast, distribute, rule
from antibacklash.allocation.distribution import METHODS, _absent, _general

SETTINGS = settings(max_examples=examples(200), deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def problems_3x4(draw):
    """Well-conditioned 3 x 4 problems with sign requirements and, sometimes, limits."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    while True:
        B = rng.normal(size=(3, 4))
        if np.linalg.cond(B) < 50.0:
            break
    b = rng.normal(scale=5.0, size=3)
    scale = 1.0 + float(np.abs(np.linalg.pinv(B) @ b).max())
    rl = rng.choice([-1.0, 0.0, 1.0], size=4) * rng.uniform(0.0, 2.0, size=4) * scale
    which = draw(st.sampled_from(["none", "none", "both", "ub"]))
    lb = ub = None
    width = rng.uniform(0.3, 20.0, size=4) * scale
    if which == "both":
        lb, ub = -width, width * rng.uniform(0.5, 2.0, size=4)
    elif which == "ub":
        ub = width
    return B, b, rl, lb, ub


def _arrays(rl, lb, ub):
    lo, hi, _ = _absent(4)
    return (rl, lo if lb is None else np.asarray(lb, float), hi if ub is None else
            np.asarray(ub, float))


@SETTINGS
@given(problems_3x4(), st.sampled_from(["optimal", "paper", "min-norm"]))
def test_fast_path_and_general_path_agree(problem, method):
    B, b, rl, lb, ub = problem
    rla, lba, uba = _arrays(rl, lb, ub)
    ok = _fast.solve(B, b, rla, lba, uba, int(METHODS[method][0]))[1]
    assert ok  # well conditioned: the fast path applies
    fast = distribute(B, b, rl, method, lb, ub)
    general = _general(B, b, DriveBounds(rla, lba, uba), method, "least-violation",
                       closed_form=False)
    scale = 1.0 + float(np.abs(general.u).max())
    np.testing.assert_allclose(fast.u, general.u, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(fast.u1, general.u1, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(fast.N, general.N, rtol=0, atol=1e-9)  # same sign of N too
    np.testing.assert_allclose(fast.y2, general.y2, rtol=0, atol=1e-9 * scale)
    assert fast.feasible == general.feasible
    assert fast.violation == pytest.approx(general.violation, abs=1e-9 * scale)
    assert fast.residual == pytest.approx(general.residual, abs=1e-9 * scale)
    assert (fast.method, fast.rank) == (general.method, general.rank) == (method, 3)


@st.composite
def problems_3xn(draw):
    """Well-conditioned m x n problems (3 x n with n = 3, 5..8; the spatial 6 x 8 and 6 x 7, and
    5 x 6, 2 x 3) with sign requirements and, sometimes, limits."""
    m, n = draw(st.sampled_from([(3, 3), (3, 5), (3, 6), (3, 7), (3, 8), (6, 8), (6, 7), (5, 6),
                                 (2, 3)]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    while True:
        B = rng.normal(size=(m, n))
        if np.linalg.cond(B) < 50.0:
            break
    b = rng.normal(scale=5.0, size=m)
    scale = 1.0 + float(np.abs(np.linalg.pinv(B) @ b).max())
    rl = rng.choice([-1.0, 0.0, 1.0], size=n) * rng.uniform(0.0, 1.0, size=n) * scale
    lb = ub = None
    if draw(st.booleans()):
        width = rng.uniform(0.5, 20.0, size=n) * scale
        lb, ub = -width, width * rng.uniform(0.5, 2.0, size=n)
    return B, b, rl, lb, ub


@SETTINGS
@given(problems_3xn(), st.sampled_from(["optimal", "min-norm", "paper"]))
def test_compiled_path_for_any_number_of_legs_agrees_with_the_decomposition(problem, method):
    """The Householder basis (any m x n but 3 x 4) gives the decomposition's u1 and null space
    (as the projector N N^T: a basis of dimension >= 2 is not unique; one null vector with the
    decomposition's sign), and the same torques."""
    B, b, rl, lb, ub = problem
    m, n = B.shape
    if method == "paper" and n - m > 1:
        with pytest.raises(ValueError, match="one redundant drive"):
            distribute(B, b, rl, method, lb, ub)
        return
    lo, hi, _ = _absent(n)
    rla, lba, uba = rl, lo if lb is None else lb, hi if ub is None else ub
    assert _fast.solve(B, b, rla, lba, uba, int(METHODS[method][0]))[1]  # the compiled basis applies
    fast = distribute(B, b, rl, method, lb, ub)
    general = _general(B, b, DriveBounds(rla, lba, uba), method, "least-violation",
                       closed_form=False)
    scale = 1.0 + float(np.abs(general.u).max())
    np.testing.assert_allclose(fast.u1, general.u1, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(fast.N @ fast.N.T, general.N @ general.N.T, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.N.T @ fast.N, np.eye(n - m), rtol=0, atol=1e-12)
    if n - m == 1:
        np.testing.assert_allclose(fast.N, general.N, rtol=0, atol=1e-9)
    np.testing.assert_allclose(B @ fast.N, 0.0, rtol=0, atol=1e-12 * np.abs(B).max())
    np.testing.assert_allclose(fast.u, fast.u1 + fast.N @ fast.y2, rtol=0, atol=1e-9 * scale)
    assert fast.feasible == general.feasible
    if fast.feasible:  # the minimum-norm feasible u is unique
        np.testing.assert_allclose(fast.u, general.u, rtol=0, atol=1e-7 * scale)
    assert fast.violation == pytest.approx(general.violation, abs=1e-7 * scale)
    assert (fast.method, fast.rank) == (general.method, general.rank) == (method, m)


def _rule_inputs(rng, n):
    u1 = rng.normal(scale=5.0, size=n)
    nv = rng.normal(size=n)
    nv[rng.random(n) < 0.15] = 0.0  # drives the null space cannot move
    nv /= max(np.linalg.norm(nv), 1e-300)
    rl = rng.choice([-1.0, 0.0, 1.0], size=n) * rng.uniform(0.0, 3.0, size=n)
    lb = np.where(rng.random(n) < 0.5, -rng.uniform(1.0, 20.0, size=n), -math.inf)
    ub = np.where(rng.random(n) < 0.5, rng.uniform(1.0, 20.0, size=n), math.inf)
    return u1, nv, rl, lb, ub


def _same(a, b):
    a, b = np.atleast_1d(np.asarray(a, float)), np.atleast_1d(np.asarray(b, float))
    np.testing.assert_array_equal(a, b)


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.integers(3, 8))
def test_every_compiled_rule_function_equals_its_pure_original(seed, n):
    rng = np.random.default_rng(seed)
    u1, nv, rl, lb, ub = _rule_inputs(rng, n)
    lo, hi = rule.boxes_of(rl, lb, ub)
    for x, y in zip((lo, hi), rule.boxes_of.py_func(rl, lb, ub)):
        _same(x, y)
    for f in (rule.interval, rule.least_violation, rule.optimal_y2):
        for x, y in zip(np.atleast_1d(f(u1, nv, lo, hi)), np.atleast_1d(f.py_func(u1, nv, lo, hi))):
            _same(x, y)
    a, b, _ = rule.interval(u1, nv, lo, hi)
    if a <= b:
        _same(rule.nearest_zero(a, b), rule.nearest_zero.py_func(a, b))
    u_fast, u_pure = np.empty(n), np.empty(n)
    got = rule.paper_steps(u1, nv, rl, lo, hi, lb, ub, u_fast)
    want = rule.paper_steps.py_func(u1, nv, rl, lo, hi, lb, ub, u_pure)
    _same(u_fast, u_pure)
    for x, y in zip(got, want):
        _same(x, y)
    for f in (rule.worst, rule.slack):
        for x, y in zip(np.atleast_1d(f(u1, lo, hi)), np.atleast_1d(f.py_func(u1, lo, hi))):
            _same(x, y)
    B = rng.normal(size=(3, n))
    b = rng.normal(size=3)
    for x, y in zip(_fast.basis(B, b), _fast.basis.py_func(B, b)):
        _same(x, y)
    if n <= 4:
        for code in (_fast.MIN_NORM, _fast.PAPER, _fast.OPTIMAL):
            for x, y in zip(_fast.solve(B, b, rl, lb, ub, code),
                            _fast.solve.py_func(B, b, rl, lb, ub, code)):
                _same(x, y)


def test_the_interval_rule_on_a_worked_case():
    """u1 = [0, 0], N = [1, -1] / sqrt 2, requirements u_1 >= 1 and u_2 >= 1: y2 >= sqrt 2 from
    drive 1 and y2 <= -sqrt 2 from drive 2, an empty interval; least violation at y2 = 0."""
    s = math.sqrt(0.5)
    u1, nv = np.zeros(2), np.array([s, -s])
    lo, hi = np.array([1.0, 1.0]), np.full(2, math.inf)
    a, b, fixed_ok = rule.interval(u1, nv, lo, hi)
    assert a == pytest.approx(math.sqrt(2)) and b == pytest.approx(-math.sqrt(2)) and fixed_ok
    assert rule.least_violation(u1, nv, lo, hi) == pytest.approx(0.0)
    lo2 = np.array([1.0, -math.inf])  # drive 1 alone: y2 >= sqrt 2, nearest 0 is sqrt 2
    assert rule.optimal_y2(u1, nv, lo2, hi) == pytest.approx(math.sqrt(2))


def test_the_active_set_qp_never_adds_a_row_beyond_the_dimension():
    """A badly scaled 3 x 6 problem whose rounding left a tiny nonzero primal step with r rows
    already active: the pure original (bounds-checked) runs through and the compiled method
    agrees with it."""
    B = np.array([[4.02640794e-02, -1.06030277e+01, -2.48512717e+04, 3.96664832e+01,
                   6.73572028e+01, 4.25261405e+02],
                  [-6.23411310e-02, 4.68036528e+00, -3.15121691e+03, -2.03619584e+01,
                   2.33831142e+01, -4.71777030e+01],
                  [3.28013806e-05, -3.04427898e-04, 2.18374094e+00, -6.70776972e-04,
                   -3.59881331e-02, 5.96266368e-02]])
    b = np.array([-1.36215237e+05, 5.30712184e+03, 8.00672189e+00])
    rl = np.array([-926.83439415, 0.0, 977.09998296, 345.09490642, 0.0, -332.74948459])
    ok, u1, N = _fast.basis(B, b)
    assert ok
    lo, hi = rule.boxes_of(rl, np.full(6, -math.inf), np.full(6, math.inf))
    y_pure, ok_pure = rule.min_norm_y2.py_func(u1, N, lo, hi)
    y_fast, ok_fast = rule.min_norm_y2(u1, N, lo, hi)
    assert ok_pure == ok_fast
    np.testing.assert_allclose(y_fast, y_pure, rtol=1e-12)
