"""The continuous distributions "rate-qp" and "barrier" (allocation/continuity.py).

Each is checked against an independent computation: "rate-qp" against the quadratic program
over ``u`` itself (qpsolvers with DAQP, equality ``B u = b``), "barrier" against its optimality
condition (the gradient of ``|y2|^2 + w |y2 - p|^2 - mu sum log g`` vanishes strictly inside the
boxes) and a bounded scalar minimisation; the compiled 3 x 4 path against the general one.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from property_examples import examples

from antibacklash.allocation import DriveBounds, continuity, distribute
from antibacklash.allocation.distribution import _absent, _general
from antibacklash.allocation.rule import boxes
from antibacklash.errors import ArgumentError

SETTINGS = settings(max_examples=examples(120), deadline=None, suppress_health_check=[HealthCheck.too_slow])
RL = np.array([-1.0, 1.0, -1.0, 1.0])


def _problem(seed: int, m: int = 3, n: int = 4):
    rng = np.random.default_rng(seed)
    while True:
        B = rng.normal(size=(m, n))
        if np.linalg.cond(B) < 30.0:
            break
    b = rng.normal(scale=4.0, size=m)
    rl = rng.choice([-1.0, 1.0], size=n) * rng.uniform(0.2, 2.0, size=n)
    u_prev = np.linalg.pinv(B) @ b + rng.normal(scale=3.0, size=n)
    return B, b, rl, u_prev


def _qp_over_u(B, b, rl, u_prev, w, unload=None):
    """min |u|^2 + w |u - u_prev|^2 s.t. B u = b, s_i u_i >= r_i (and the unload rows)."""
    import qpsolvers

    n = B.shape[1]
    s = np.sign(rl)
    G = [-np.diag(s)]
    h = [-np.abs(rl)]
    if unload is not None:
        G.append(-np.diag(s))
        h.append(-(s * u_prev - unload))
    return qpsolvers.solve_qp(2 * (1 + w) * np.eye(n), -2 * w * u_prev, np.vstack(G),
                              np.concatenate(h), B, b, solver="daqp", primal_tol=1e-12)


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.sampled_from([(3, 4), (3, 5), (2, 5)]),
       st.sampled_from([0.0, 1.0, 20.0]), st.sampled_from([None, 0.5, 3.0]))
def test_rate_qp_is_the_quadratic_program_over_u(seed, shape, w, unload):
    B, b, rl, u_prev = _problem(seed, *shape)
    a = distribute(B, b, rl, "rate-qp", u_prev=u_prev, unload=unload, smoothing=w)
    want = _qp_over_u(B, b, rl, u_prev, w, unload)
    if want is None and unload is not None:  # the unload rows infeasible: the static problem
        want = _qp_over_u(B, b, rl, u_prev, w)
    if want is None:  # no sign-keeping torque at all: least violation, flagged
        assert not a.feasible
        return
    scale = 1.0 + float(np.abs(want).max())
    np.testing.assert_allclose(a.u, want, atol=1e-6 * scale)
    assert a.feasible
    np.testing.assert_allclose(B @ a.u, b, atol=1e-9 * scale)


def _barrier_gradient(u1, N, lo, hi, y, u_prev, mu, w):
    """d/dy2 of |y2|^2 + w |y2 - p|^2 - mu sum log(slack), from u = u1 + N y2."""
    u = u1 + N @ y
    p = N.T @ (u_prev - u1)
    g = 2 * y + 2 * w * (y - p)
    for i in range(u.size):
        if np.isfinite(lo[i]):
            g -= mu * N[i] / (u[i] - lo[i])
        if np.isfinite(hi[i]):
            g += mu * N[i] / (hi[i] - u[i])
    return g


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.sampled_from([(3, 4), (3, 5), (2, 5)]),
       st.sampled_from([0.1, 0.5, 5.0]), st.sampled_from([0.0, 20.0]))
def test_barrier_is_strictly_inside_and_stationary(seed, shape, mu, w):
    B, b, rl, u_prev = _problem(seed, *shape)
    a = distribute(B, b, rl, "barrier", u_prev=u_prev, barrier=mu, smoothing=w)
    if not distribute(B, b, rl, "optimal").feasible:
        assert not a.feasible
        return
    lo, hi = boxes(rl, None, None, B.shape[1])
    slack = np.minimum(a.u - lo, hi - a.u)
    assert (slack > 0).all() and a.feasible
    grad = _barrier_gradient(a.u1, a.N, lo, hi, a.y2, u_prev, mu, w)
    assert np.abs(grad).max() <= 1e-6 * (1.0 + float(np.abs(a.u).max()))
    np.testing.assert_allclose(B @ a.u, b, atol=1e-9 * (1.0 + float(np.abs(a.u).max())))


def test_barrier_for_one_bound_is_the_closed_form():
    """One bound y2 >= t (drive 1, N = e1): 2 y = mu / (y - t), y = (t + sqrt(t^2 + 2 mu)) / 2."""
    B = np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    for t, mu in ((3.0, 0.5), (-2.0, 1.0), (0.0, 2.0)):
        a = distribute(B, np.zeros(3), [t, 0.0, 0.0, 0.0], "barrier", barrier=mu, smoothing=0.0)
        # rl = t > 0 is the bound u_1 >= t; rl <= 0 gives no lower bound (t < 0 is u_1 <= t)
        if t > 0:
            assert abs(a.u[0]) == pytest.approx((t + math.sqrt(t * t + 2 * mu)) / 2, rel=1e-10)


def test_without_a_previous_torque_rate_qp_is_optimal():
    B, b, rl, _ = _problem(7)
    np.testing.assert_allclose(distribute(B, b, rl, "rate-qp").u, distribute(B, b, rl).u,
                               atol=1e-12)


def test_the_unload_constraint_limits_the_step_toward_the_bound():
    B, b, _, _ = _problem(3)
    opt0 = distribute(B, b, None, "min-norm")
    rl = np.sign(opt0.N[:, 0])           # the null-space sign pattern: every drive can be held
    start = opt0.u1 + 100.0 * opt0.N[:, 0]  # far inside every box
    a = distribute(B, b, rl, "rate-qp", u_prev=start, unload=0.5, smoothing=0.0)
    s = np.sign(rl)
    assert a.feasible
    assert (s * (start - a.u) <= 0.5 + 1e-9).all()  # no drive unloaded by more than 0.5 N m
    assert (s * (start - a.u) >= 0.5 - 1e-9).any()  # and one by exactly that: the bound binds
    free = distribute(B, b, rl, "rate-qp", u_prev=start, smoothing=0.0)  # no unload: optimal
    np.testing.assert_allclose(free.u, distribute(B, b, rl).u, atol=1e-9)


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.sampled_from(["rate-qp", "barrier"]),
       st.sampled_from([None, 1.0]))
def test_fast_path_and_general_path_agree(seed, method, unload):
    B, b, rl, u_prev = _problem(seed)
    fast = distribute(B, b, rl, method, u_prev=u_prev, unload=unload)
    lb, ub, _ = _absent(4)
    options = {"u_prev": u_prev, "unload": unload, "smoothing": None, "barrier": None}
    general = _general(B, b, DriveBounds(rl, lb, ub), method, "least-violation",
                       closed_form=False, options=options)
    scale = 1.0 + float(np.abs(general.u).max())
    np.testing.assert_allclose(fast.u, general.u, atol=1e-8 * scale)
    assert fast.feasible == general.feasible


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.sampled_from([continuity.RATE_QP, continuity.BARRIER]))
def test_compiled_functions_equal_their_pure_originals(seed, code):
    B, b, rl, u_prev = _problem(seed)
    lb, ub, _ = _absent(4)
    got = continuity.solve_3x4(B, b, rl, lb, ub, u_prev, True, 1.0, code, 0.5, 20.0)
    want = continuity.solve_3x4.py_func(B, b, rl, lb, ub, u_prev, True, 1.0, code, 0.5, 20.0)
    for x, y in zip(got, want):
        np.testing.assert_allclose(np.asarray(x, float), np.asarray(y, float), rtol=1e-12,
                                   atol=1e-12)


@pytest.mark.parametrize("kw, word", [({"u_prev": [1.0, 2.0]}, "u_prev"),
                                      ({"u_prev": [1.0, np.nan, 0.0, 0.0]}, "u_prev"),
                                      ({"barrier": 0.0}, "barrier"),
                                      ({"smoothing": -1.0}, "smoothing"),
                                      ({"unload": "fast"}, "unload")])
def test_bad_options_name_themselves(kw, word):
    B, b, rl, _ = _problem(1)
    with pytest.raises(ArgumentError, match=word):
        distribute(B, b, rl, "rate-qp", **kw)


def test_an_empty_box_falls_back_to_least_violation():
    """Requirements no torque meets: the same least violation as "optimal", flagged."""
    B = np.array([[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    rl = [1.0, 1.0, 0.0, 0.0]                    # u1 + u2 = -5 with u1, u2 >= 1: impossible
    b = np.array([-5.0, 0.0, 0.0])
    opt = distribute(B, b, rl)
    for method in ("rate-qp", "barrier"):
        a = distribute(B, b, rl, method, u_prev=np.ones(4), unload=0.1)
        assert not a.feasible
        np.testing.assert_allclose(a.u, opt.u, atol=1e-9)
        assert a.violation == pytest.approx(opt.violation)


# ------------------------------------------------------------------------- in the controllers
@pytest.fixture(scope="module")
def short_reference():
    from antibacklash.trajectory import default_reference

    return default_reference()[1450:]


@pytest.mark.parametrize("cls_name, spec", [
    ("IDC", {"antibacklash": "rate-qp", "unload_rate": 1000.0}),
    ("SMC", {"antibacklash": "barrier"}),
    ("GPC", {"antibacklash": "preload", "distribution": "rate-qp", "unload_rate": 1000.0}),
    ("GPC", {"antibacklash": "preload", "distribution": "barrier"})])
def test_controllers_keep_signs_and_the_unload_step(robot, short_reference, cls_name, spec):
    """Every step meets rl, and no drive unloads toward its bound by more than unload_rate * delta
    (when set): the controllers pass the torque they applied last."""
    from antibacklash import control
    from antibacklash.plants import RigidPlant
    from antibacklash.simulation import simulate

    ctl = getattr(control, cls_name)(robot, rl=RL, **spec)
    res = simulate(RigidPlant(robot), ctl, short_reference)
    assert not res.partial, res.message
    assert res.feasible.all()
    assert (np.sign(RL) * res.u >= np.abs(RL) - 1e-9).all()
    if "unload_rate" in spec:
        step = spec["unload_rate"] * short_reference.period
        unload = np.sign(RL) * (res.u[:-1] - res.u[1:])
        assert unload.max() <= step + 1e-9
    assert res.metrics()["max_error_xy_mm"] < 0.1


def test_rate_qp_without_a_limiter_is_smoother_than_optimal_on_a_step(robot):
    """A required drive whose bound falls away: "optimal" drops to the bound in one step,
    "rate-qp" decays toward it by the factor w / (1 + w) per step (y* = w p / (1 + w))."""
    B = np.array([[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    b = np.zeros(3)
    rl = np.array([1.0, -1.0, 0.0, 0.0])
    prev = np.array([5.0, -5.0, 0.0, 0.0])  # y2 = 5 sqrt 2 along N = (1, -1, 0, 0) / sqrt 2
    w = 4.0
    a = distribute(B, b, rl, "rate-qp", u_prev=prev, smoothing=w)
    np.testing.assert_allclose(a.u, prev * w / (1 + w), atol=1e-12)
    np.testing.assert_allclose(distribute(B, b, rl).u, [1.0, -1.0, 0.0, 0.0], atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["rate-qp", "barrier"])
def test_a_twice_redundant_robot_keeps_its_signs(robot5, method):
    """The 5-RRR robot (r = 2): IDC on the last 0.2 s of the default path, the unload step as a
    constraint, every step feasible and no drive unloading faster than allowed."""
    from antibacklash.control import IDC
    from antibacklash.plants import RigidPlant
    from antibacklash.simulation import simulate
    from antibacklash.trajectory import default_reference

    ref = default_reference()[1700:]
    rl = np.array([-1.0, 1.0, -1.0, 1.0, 0.0])
    res = simulate(RigidPlant(robot5), IDC(robot5, antibacklash=method, rl=rl,
                                           unload_rate=1000.0), ref)
    assert not res.partial, res.message
    assert res.feasible.all()
    s = np.sign(rl)
    assert (s * res.u >= np.abs(rl) - 1e-8).all()
    assert (s * (res.u[:-1] - res.u[1:])).max() <= 1000.0 * ref.period + 1e-8
