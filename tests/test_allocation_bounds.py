"""The drive bounds as one value (antibacklash.allocation.bounds): checked once, with one error
type whose messages name the entry and the drive; the boxes of the rule; the unload rule as one
compiled kernel that the controllers' requirement and the continuous distributions share."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from antibacklash.allocation import METHODS, DriveBounds, MethodCode, _fast, continuity, distribute
from antibacklash.allocation import qp as daqp_qp
from antibacklash.allocation import rule
from antibacklash.allocation.bounds import unload_boxes, unload_into
from antibacklash.errors import ArgumentError, BoundsError, ConfigError

RL = np.array([-1.0, 1.0, -1.0, 1.0])


def _random(seed: int, n: int = 4):
    rng = np.random.default_rng(seed)
    rl = rng.choice([-1.0, 0.0, 1.0], size=n) * rng.uniform(0.2, 3.0, size=n)
    lb = np.where(rng.random(n) < 0.5, -np.inf, -rng.uniform(2.0, 20.0, size=n))
    ub = np.where(rng.random(n) < 0.5, np.inf, rng.uniform(2.0, 20.0, size=n))
    return rng, rl, lb, ub


# ------------------------------------------------------------------------ the value itself
def test_arrays_are_read_only_float64_and_the_boxes_are_the_rule():
    for seed in range(20):
        _, rl, lb, ub = _random(seed)
        b = DriveBounds(rl, lb, ub)
        lo, hi = rule.boxes(rl, lb, ub, 4)
        assert np.array_equal(b.lo, lo) and np.array_equal(b.hi, hi)
        assert b.boxes[0] is b.lo and b.boxes[1] is b.hi  # cached
        for a in (b.rl, b.lb, b.ub, b.lo, b.hi):
            assert a.dtype == np.float64 and a.flags.c_contiguous and not a.flags.writeable
        with pytest.raises(ValueError):
            b.rl[0] = 5.0
        with pytest.raises(AttributeError):
            b.n = 3  # type: ignore[misc]


def test_the_bounds_own_their_arrays():
    rl = RL.copy()
    b = DriveBounds(rl, ub=30.0)
    rl[0] = 7.0  # the caller's array changes, the bounds do not
    assert b.rl.tolist() == RL.tolist()
    assert b.lb.tolist() == [-np.inf] * 4 and b.ub.tolist() == [30.0] * 4 and b.n == 4


def test_equality_hash_replace_and_pickle():
    b = DriveBounds(RL, -40.0, 40.0)
    assert b == DriveBounds(RL.tolist(), [-40.0] * 4, 40) and hash(b) == hash(DriveBounds(RL, -40, 40))
    assert b != DriveBounds(RL, -40.0, 41.0)
    c = b.replace(ub=41.0)
    assert c.ub.tolist() == [41.0] * 4 and c.rl.tolist() == RL.tolist()
    d = pickle.loads(pickle.dumps(b))
    assert d == b and np.array_equal(d.lo, b.lo) and np.array_equal(d.hi, b.hi)
    assert DriveBounds.none(4) is DriveBounds.none(4)
    assert DriveBounds.none(4).lo.tolist() == [-np.inf] * 4
    assert DriveBounds.of(b) is b and DriveBounds.of(RL, None, 40.0) == DriveBounds(RL, ub=40.0)


@pytest.mark.parametrize("args, kwargs, key, text", [
    (([1.0, np.nan, 0.0, 0.0],), {}, "rl", "rl: drive 2 is NaN"),
    (([1.0, 0.0, np.inf, 0.0],), {}, "rl", "rl: drive 3 is inf"),
    (([1.0, 0.0],), {"n": 4}, "rl", "rl: expected shape (4,) (one entry per drive), got shape (2,)"),
    ((["a", 1, 1, 1],), {}, "rl", "rl: expected 4 finite values (rl_i = s_i r_i, N m)"),
    ((RL, [0.0, np.nan, 0.0, 0.0]), {}, "lb", "lb: drive 2 is NaN"),
    ((RL, None, [1.0, 1.0, 1.0, -np.inf]), {}, "ub", "ub: drive 4 is -inf, a limit no torque"),
    ((RL, np.inf), {}, "lb", "lb: drive 1 is inf, a limit no torque can meet"),
    ((RL, [0.0, 0.0, 5.0, 0.0], 2.0), {}, "ub", "ub: drive 3: lb = 5 N m exceeds ub = 2 N m"),
    ((RL, "x"), {}, "lb", "lb: expected a number or 4 numbers, got 'x'"),
    ((RL, np.ones(3)), {}, "lb", "lb: expected a scalar or shape (4,), got shape (3,)"),
    ((None, 1.0), {}, "n", "n: give n, rl or an array limit"),
])
def test_one_error_type_names_the_entry_and_the_drive(args, kwargs, key, text):
    with pytest.raises(BoundsError) as info:
        DriveBounds(*args, **kwargs)
    e = info.value
    assert isinstance(e, ConfigError) and isinstance(e, ArgumentError)
    assert e.key == key and str(e).startswith(text) and "\n" not in str(e)


def test_as_setting_reports_the_value_as_the_controllers_always_did():
    with pytest.raises(BoundsError) as info:
        DriveBounds([1.0, np.nan, 1.0, 1.0])
    assert str(info.value.as_setting()) == ("rl: expected 4 finite values (rl_i = s_i r_i, N m), "
                                            "got [1.0, nan, 1.0, 1.0]")
    with pytest.raises(BoundsError) as info:
        DriveBounds(RL, 5.0, 1.0)
    assert info.value.as_setting() is info.value  # no value to show: the message stays


def test_check_boxes_names_the_first_drive_that_misses_its_use():
    b = DriveBounds(RL, None, 0.5)
    with pytest.raises(BoundsError, match=r"^rl, lb, ub: drive 2 must lie in \[1, 0.5\] N m, an "
                                          r"empty box for qp$"):
        b.check_boxes(purpose=" for qp")
    with pytest.raises(BoundsError, match=r"^lb, ub: drive 1 needs finite torque limits \(its box "
                                          r"is \[-inf, -1\] N m\)$"):
        DriveBounds(RL, None, 40.0).check_boxes(finite=True)
    DriveBounds(RL, -40.0, 40.0).check_boxes(finite=True)


# ------------------------------------------------------------------- a torque in the boxes
def test_worst_slack_tolerance_and_judge_are_the_rule():
    rng = np.random.default_rng(3)
    for seed in range(20):
        _, rl, lb, ub = _random(seed)
        b = DriveBounds(rl, lb, ub)
        u = rng.normal(scale=10.0, size=4)
        lo, hi = rule.boxes(rl, lb, ub, 4)
        v, at = rule.worst(u, lo, hi)
        assert b.worst(u) == (v, at) and b.violation(u.tolist()) == v
        assert np.array_equal(b.slack(u), rule.slack(u, lo, hi))
        assert b.margin(u) == rule.slack(u, lo, hi).min()
        tol = 1e-9 * max(1.0, float(np.abs(u).max()))
        assert b.tolerance(u) == tol
        assert b.judge(u) == (v <= tol, 0.0 if v <= tol else v, at)


# ----------------------------------------------------------------------- the unload rule
def test_unloaded_is_the_controllers_floor_exactly():
    """s_i u_i >= max(r_i, s_i u_prev_i - rate delta): the tightened requirement, bit for bit the
    formula the controllers used, and its boxes those of the rule on that requirement."""
    for seed in range(40):
        rng, rl, lb, ub = _random(seed)
        b = DriveBounds(rl, lb, ub)
        u_prev = rl + rng.normal(scale=2.0, size=4)
        rate, period = float(rng.uniform(10.0, 2000.0)), 1e-3
        s = np.sign(rl)
        want = s * np.maximum(np.abs(rl), s * u_prev - rate * period)
        got = b.unloaded(u_prev, rate, period)
        assert np.array_equal(got.rl, want)
        assert np.array_equal(got.lb, b.lb) and np.array_equal(got.ub, b.ub)
        lo, hi = rule.boxes_of(np.ascontiguousarray(want), b._lb, b._ub)
        assert np.array_equal(got.lo, lo) and np.array_equal(got.hi, hi)
        blo, bhi = b.unload_boxes(u_prev, rate, period)
        assert np.array_equal(blo, lo) and np.array_equal(bhi, hi)


def test_the_continuous_distributions_use_the_same_unload_boxes():
    """continuity's unload constraint is the kernel of the bounds (one rule), and the compiled
    kernel gives the numbers of its pure original."""
    assert continuity.unload_boxes is unload_boxes
    for seed in range(40):
        rng, rl, lb, ub = _random(seed)
        b = DriveBounds(rl, lb, ub)
        u_prev = rl + rng.normal(scale=2.0, size=4)
        step = float(rng.uniform(0.0, 2.0))
        lo, hi = np.empty(4), np.empty(4)
        changed = unload_boxes(b._rl, b._lo, b._hi, u_prev, step, lo, hi)
        want = b.unloaded(u_prev, step, 1.0)
        assert np.array_equal(lo, want.lo) and np.array_equal(hi, want.hi)
        assert changed == (not (np.array_equal(lo, b.lo) and np.array_equal(hi, b.hi)))
        outs = [tuple(np.empty(4) for _ in range(3)) for _ in range(2)]
        got = unload_into(b._rl, b._lo, b._hi, u_prev, step, *outs[0])
        pure = unload_into.py_func(b._rl, b._lo, b._hi, u_prev, step, *outs[1])
        assert got == pure
        for x, y in zip(*outs):
            assert np.array_equal(x, y)


# ---------------------------------------------------------------------- distribute takes it
def test_distribute_with_bounds_is_the_thin_form_bit_for_bit():
    rng = np.random.default_rng(5)
    for n in (3, 4, 5):
        for _ in range(10):
            B = rng.normal(size=(3, n))
            b = rng.normal(scale=3.0, size=3)
            rl = np.resize(RL, n)
            for lb, ub in ((None, None), (-30.0, 30.0), (None, np.full(n, 8.0))):
                bounds = DriveBounds(rl, lb, ub)
                for method in ("optimal", "min-norm", "qp") + (("paper",) if n <= 4 else ()):
                    thin = distribute(B, b, rl, method, lb, ub)
                    given = distribute(B, b, method=method, bounds=bounds)
                    positional = distribute(B, b, bounds, method)
                    for a in (given, positional):
                        assert np.array_equal(a.u, thin.u) and a.feasible == thin.feasible
                        assert a.violation == thin.violation


def test_distribute_rejects_mixed_or_mismatched_bounds():
    B = np.random.default_rng(0).normal(size=(3, 4))
    with pytest.raises(ArgumentError, match="^bounds: give a DriveBounds or rl, lb, ub, not both"):
        distribute(B, np.ones(3), RL, bounds=DriveBounds(RL))
    with pytest.raises(ArgumentError, match="^bounds: expected the bounds of 4 drives"):
        distribute(B, np.ones(3), bounds=DriveBounds(np.ones(5)))
    with pytest.raises(ArgumentError, match="^bounds: expected a DriveBounds"):
        distribute(B, np.ones(3), bounds=RL)  # type: ignore[arg-type]


def test_method_codes_are_one_enum():
    codes = [c for c, _ in METHODS.values() if c is not None]
    assert all(isinstance(c, MethodCode) for c in codes) and len(set(codes)) == len(codes)
    assert (_fast.MIN_NORM, _fast.PAPER, _fast.OPTIMAL, _fast.PAPER_LITERAL) == (
        MethodCode.MIN_NORM, MethodCode.PAPER, MethodCode.OPTIMAL, MethodCode.PAPER_LITERAL)
    assert (continuity.RATE_QP, continuity.BARRIER) == (MethodCode.RATE_QP, MethodCode.BARRIER)
    assert all(type(c) is int for c in (_fast.OPTIMAL, continuity.BARRIER))  # what Numba takes
    assert continuity.FAST_3X4 == {"rate-qp": MethodCode.RATE_QP, "barrier": MethodCode.BARRIER}


def test_daqp_absent_bound_is_defined_once():
    assert daqp_qp.ABSENT == 1e30
    A = np.eye(2)
    x = daqp_qp.minimiser(np.eye(2), np.array([-3.0, 1.0]), A, np.array([1.0, daqp_qp.ABSENT]),
                          np.array([-daqp_qp.ABSENT, 0.5]), np.zeros(2, dtype=np.intc))
    assert x is not None and np.allclose(x, [1.0, 0.5])  # min |x|^2/2 - 3 x1 + x2, x1 <= 1, x2 >= .5
