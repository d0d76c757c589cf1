"""The pieces of the antibacklash rule (allocation/rule.py) against their definitions in NumPy.

Each piece is compared with a plain computation of what its docstring defines, on seeded random
problems with infinite limits, requirements of both signs, drives without a requirement and
drives the null space cannot move. The compiled functions are called as users call them.
"""

import numpy as np
import pytest
from scipy.optimize import linprog

from antibacklash.allocation import rule

CASES = 40


def problem(rng, n=4):
    """(u1, nv, rl, lb, ub, lo, hi): a random problem with every kind of drive."""
    u1 = rng.normal(scale=5.0, size=n)
    nv = rng.normal(size=n)
    nv /= np.linalg.norm(nv)
    rl = rng.choice([-1.0, 0.0, 1.0], size=n) * rng.uniform(0.2, 3.0, size=n)
    lb = np.where(rng.random(n) < 0.5, -np.inf, -rng.uniform(2.0, 20.0, size=n))
    ub = np.where(rng.random(n) < 0.5, np.inf, rng.uniform(2.0, 20.0, size=n))
    lo = np.where(rl > 0, np.maximum(lb, rl), lb)
    hi = np.where(rl < 0, np.minimum(ub, rl), ub)
    return u1, nv, rl, lb, ub, lo, hi


@pytest.fixture
def problems():
    rng = np.random.default_rng(20261215)
    return [problem(rng) for _ in range(CASES)]


def test_boxes_are_the_requirement_within_the_limits(problems):
    """lo_i = max(lb_i, rl_i) where rl_i > 0, hi_i = min(ub_i, rl_i) where rl_i < 0."""
    for _, _, rl, lb, ub, lo, hi in problems:
        got = rule.boxes(rl, lb, ub, 4)
        assert np.array_equal(got[0], lo) and np.array_equal(got[1], hi)
        assert got[0].dtype == float and got[1].dtype == float
        into = (np.empty(4), np.empty(4))
        rule.boxes_into(rl, lb, ub, *into)
        assert np.array_equal(into[0], lo) and np.array_equal(into[1], hi)


def test_boxes_of_absent_and_scalar_limits():
    rl = np.array([-1.0, 2.0, 0.0])
    lo, hi = rule.boxes(rl, None, None, 3)
    assert lo.tolist() == [-np.inf, 2.0, -np.inf] and hi.tolist() == [-1.0, np.inf, np.inf]
    lo, hi = rule.boxes(None, -5, 4, 3)
    assert lo.tolist() == [-5.0] * 3 and hi.tolist() == [4.0] * 3
    lo, hi = rule.boxes([-1, 2, 0], [-3, 3, -3], 1.5, 3)  # integers; a limit tighter than rl
    assert lo.tolist() == [-3.0, 3.0, -3.0] and hi.tolist() == [-1.0, 1.5, 1.5]


def test_worst_is_the_largest_miss_and_its_drive(problems):
    rng = np.random.default_rng(1)
    for u1, _, _, _, _, lo, hi in problems:
        u = u1 + rng.normal(scale=3.0, size=4)
        miss = np.maximum(lo - u, u - hi)
        v, at = rule.worst(u, lo, hi)
        if miss.max() > 0:
            assert v == miss.max() and at == int(np.argmax(miss))
        else:
            assert (v, at) == (0.0, -1)


def test_worst_inside_every_box_and_on_a_bound():
    lo, hi = np.array([-1.0, 0.5]), np.array([1.0, 2.0])
    assert rule.worst(np.array([0.0, 1.0]), lo, hi) == (0.0, -1)
    assert rule.worst(np.array([-1.0, 2.0]), lo, hi) == (0.0, -1)      # on its bounds: met
    assert rule.worst(np.array([1.5, 0.0]), lo, hi) == (0.5, 0)       # ties keep the first drive
    assert rule.worst(np.array([0.0, 2.25]), lo, hi) == (0.25, 1)


def test_slack_is_the_distance_to_the_nearer_bound(problems):
    for u1, _, _, _, _, lo, hi in problems:
        assert np.array_equal(rule.slack(u1, lo, hi), np.minimum(u1 - lo, hi - u1))
    assert rule.slack(np.array([0.5]), np.array([-np.inf]), np.array([np.inf]))[0] == np.inf


def test_tolerance_is_relative_beyond_one_newton_metre():
    assert rule.tolerance(np.array([0.1, -0.5])) == rule.FEASIBILITY_RTOL
    assert rule.tolerance(np.array([3.0, -40.0])) == 40.0 * rule.FEASIBILITY_RTOL


def reference_interval(u1, nv, lo, hi):
    """[a, b] from the range of each movable drive (empty for an empty box lo_i > hi_i); fixed
    drives must meet their bounds."""
    a, b, ok = -np.inf, np.inf, True
    for i in range(len(u1)):
        if abs(nv[i]) <= rule.ZERO_N:
            ok = ok and lo[i] <= u1[i] <= hi[i]
            continue
        ends = ((lo[i] - u1[i]) / nv[i], (hi[i] - u1[i]) / nv[i])  # N_i < 0 swaps them
        a, b = max(a, ends[int(nv[i] < 0)]), min(b, ends[int(nv[i] > 0)])
    return a, b, ok


def test_interval_is_the_intersection_of_each_drives_range(problems):
    """lo <= u1 + N y2 <= hi for y2 in [a, b]; a drive with |N_i| <= ZERO_N only says whether it
    meets its bounds."""
    rng = np.random.default_rng(2)
    for u1, nv, _, _, _, lo, hi in problems:
        nv = nv.copy()
        if rng.random() < 0.3:
            nv[rng.integers(4)] = rng.choice([0.0, 0.5 * rule.ZERO_N, -0.5 * rule.ZERO_N])
        a, b, ok = rule.interval(u1, nv, lo, hi)
        want = reference_interval(u1, nv, lo, hi)
        assert np.allclose([a, b], want[:2], rtol=1e-12, atol=0) and ok == want[2]
        for y in np.linspace(a, b, 5) if a <= b and np.isfinite([a, b]).all() else []:
            u = u1 + nv * y
            movable = np.abs(nv) > rule.ZERO_N
            assert np.all(u[movable] >= lo[movable] - 1e-9) and np.all(u[movable] <= hi[movable] + 1e-9)


def test_interval_of_a_tiny_null_space_entry_and_of_a_fixed_drive_out_of_its_box():
    """|N_i| <= ZERO_N (exactly ZERO_N included) fixes the drive; a fixed drive exactly on a
    bound meets it."""
    for nz in (rule.ZERO_N, -rule.ZERO_N):
        assert rule.interval(np.array([0.0]), np.array([nz]), np.array([1.0]), np.array([2.0]))[2] is False
        assert rule.interval(np.array([3.0]), np.array([nz]), np.array([1.0]), np.array([2.0]))[2] is False
    for on in (1.0, 2.0):
        assert rule.interval(np.array([on]), np.array([0.0]), np.array([1.0]), np.array([2.0]))[2] is True
    lo, hi = np.array([1.0, -np.inf]), np.array([np.inf, -1.0])
    a, b, ok = rule.interval(np.array([0.0, 0.0]), np.array([rule.ZERO_N * 2, 1.0]), lo, hi)
    assert a == pytest.approx(1.0 / (2 * rule.ZERO_N)) and b == -1.0 and ok
    a, b, ok = rule.interval(np.array([0.0, 0.0]), np.array([rule.ZERO_N, 1.0]), lo, hi)
    assert (a, b, ok) == (-np.inf, -1.0, False)
    a, b, ok = rule.interval(np.array([2.0, 0.0]), np.array([-rule.ZERO_N, 1.0]), lo, hi)
    assert (a, b, ok) == (-np.inf, -1.0, True)


@pytest.mark.parametrize("a, b, want", [(-1.0, 2.0, 0.0), (0.0, 2.0, 0.0), (-3.0, 0.0, 0.0),
                                        (0.5, 2.0, 0.5), (-3.0, -0.25, -0.25)])
def test_nearest_zero_clips_zero_into_the_interval(a, b, want):
    assert rule.nearest_zero(a, b) == want


def reference_least_violation(u1, nv, lo, hi):
    """min_y max_j (alpha_j + beta_j y) as a linear program in (y, t) (HiGHS)."""
    rows = []
    for i in range(len(u1)):
        if abs(nv[i]) <= rule.ZERO_N:
            continue
        if np.isfinite(lo[i]):
            rows.append((lo[i] - u1[i], -nv[i]))
        if np.isfinite(hi[i]):
            rows.append((u1[i] - hi[i], nv[i]))
    alpha, beta = np.array(rows).T
    res = linprog([0.0, 1.0], A_ub=np.column_stack([beta, -np.ones(len(rows))]), b_ub=-alpha,
                  bounds=[(None, None), (None, None)], method="highs")
    return res.x[0], res.x[1], alpha, beta


def test_least_violation_is_the_minimax_of_the_bounds(problems):
    """An empty interval: the y2 of least worst violation, against a linear program."""
    checked = 0
    for u1, nv, _, _, _, lo, hi in problems:
        a, b, _ = rule.interval(u1, nv, lo, hi)
        if a <= b:
            continue
        y_ref, level, alpha, beta = reference_least_violation(u1, nv, lo, hi)
        y = rule.least_violation(u1, nv, lo, hi)
        assert np.max(alpha + beta * y) == pytest.approx(level, rel=1e-9, abs=1e-12)
        assert y == pytest.approx(y_ref, rel=1e-7, abs=1e-9)
        assert rule.optimal_y2(u1, nv, lo, hi) == y
        checked += 1
    assert checked >= 5


def test_optimal_y2_is_the_feasible_point_nearest_zero(problems):
    checked = 0
    for u1, nv, _, _, _, lo, hi in problems:
        a, b, _ = reference_interval(u1, nv, lo, hi)
        if a > b:
            continue
        assert rule.optimal_y2(u1, nv, lo, hi) == pytest.approx(np.clip(0.0, a, b), abs=1e-12)
        checked += 1
    assert checked >= 5


def several_redundant(rng, n=5, r=2):
    """(u1, N, lo, hi): N with orthonormal columns, a drive N cannot move (a zero row, its box
    missed by u1), boxes with infinite sides."""
    u1, _, _, _, _, lo, hi = problem(rng, n)
    N = np.linalg.qr(rng.normal(size=(n, r)))[0]
    N[n - 1] = 0.0
    lo[n - 1], hi[n - 1] = u1[n - 1] + 1.0, np.inf
    return u1, N, lo, hi


def test_optimal_y2_qp_is_the_minimum_norm_y2_in_the_boxes():
    """Several redundant drives, feasible: min ||y2||^2 s.t. lo <= u1 + N y2 <= hi on the drives
    N moves, against quadprog."""
    import qpsolvers

    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(60):
        u1, N, lo, hi = several_redundant(rng)
        rows = slice(0, 4)
        G = np.vstack([N[rows], -N[rows]])
        h = np.concatenate([hi[rows] - u1[rows], u1[rows] - lo[rows]])
        keep = np.isfinite(h)
        want = qpsolvers.solve_qp(np.eye(2), np.zeros(2), G[keep], h[keep], solver="quadprog")
        if want is None:
            continue
        y2 = rule.optimal_y2_qp(u1, N, lo, hi)
        assert y2.dtype == float and y2.shape == (2,)
        assert np.allclose(y2, want, rtol=1e-7, atol=1e-9)
        checked += 1
    assert checked >= 10


def test_optimal_y2_qp_of_an_infeasible_box_has_the_least_worst_violation():
    """Several redundant drives, no y2 meets every bound: the worst violation is the least
    possible (a linear program in (y2, t))."""
    rng = np.random.default_rng(8)
    checked = 0
    for _ in range(60):
        u1, N, lo, hi = several_redundant(rng)
        u1 = 4.0 * u1
        rows = slice(0, 4)
        beta = np.vstack([-N[rows], N[rows]])
        alpha = np.concatenate([lo[rows] - u1[rows], u1[rows] - hi[rows]])
        keep = np.isfinite(alpha)
        beta, alpha = beta[keep], alpha[keep]
        res = linprog([0.0, 0.0, 1.0], A_ub=np.column_stack([beta, -np.ones(len(alpha))]),
                      b_ub=-alpha, bounds=[(None, None)] * 2 + [(0.0, None)], method="highs")
        if res.x[-1] <= 1e-6:
            continue
        y2 = rule.optimal_y2_qp(u1, N, lo, hi)
        assert np.max(alpha + beta @ y2) == pytest.approx(res.x[-1], rel=1e-6)
        checked += 1
    assert checked >= 10


def test_optimal_y2_qp_without_a_bound_it_can_move():
    N = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    lo, hi = np.array([-np.inf, -np.inf, 2.0]), np.array([np.inf, np.inf, np.inf])
    assert rule.optimal_y2_qp(np.array([1.0, 2.0, 0.0]), N, lo, hi).tolist() == [0.0, 0.0]


def test_least_violation_leaves_out_the_drives_it_cannot_move():
    """|N_i| <= ZERO_N (also exactly ZERO_N, either sign, and before the others): that drive's
    bounds are not lines of the minimax; with no line at all y2 = 0."""
    rng = np.random.default_rng(9)
    checked = 0
    for _ in range(80):
        u1, nv, _, _, _, lo, hi = problem(rng)
        nv[0] = rng.choice([0.0, rule.ZERO_N, -rule.ZERO_N])
        lo[0], hi[0] = u1[0] + 50.0, np.inf   # violated by far: would dominate if it counted
        a, b, _ = rule.interval(u1, nv, lo, hi)
        if a <= b:
            continue
        y_ref, level, alpha, beta = reference_least_violation(u1, nv, lo, hi)
        assert rule.least_violation(u1, nv, lo, hi) == pytest.approx(y_ref, rel=1e-7, abs=1e-9)
        checked += 1
    assert checked >= 5
    assert rule.least_violation(np.array([1.0, 2.0]), np.zeros(2), np.array([3.0, 3.0]),
                                np.array([np.inf, np.inf])) == 0.0


def reference_paper(u1, nv, rl, lo, hi, lb, ub, literal):
    """The paper's Steps 1-5 as docs/design.md section 4 states them (see rule.paper_steps)."""
    a, b, fixed_ok = reference_interval(u1, nv, lo, hi)
    q = nv @ (rl - u1)
    cands = []                                               # (d, drive, y2(i)) in drive order
    for i in range(len(u1)):
        r = rl[i]
        out = (r > 0 and (u1[i] < r or u1[i] > ub[i])) or (r < 0 and (u1[i] > r or u1[i] < lb[i]))
        if out and abs(nv[i]) > rule.ZERO_N:
            t = (r - u1[i]) / nv[i]
            cands.append((abs(t - q), i, t))
    order = sorted(cands)                                    # by |y2(i) - q|, ties: lower drive
    passing = [t for _, _, t in order if not literal and fixed_ok
               and a - rule.Y_RTOL * (1 + abs(t)) <= t <= b + rule.Y_RTOL * (1 + abs(t))]
    clip = not passing
    y = passing[0] if passing else (order[0][2] if order else 0.0)
    u = u1 + nv * y
    miss = np.maximum(lo - u, u - hi)
    v, at = (miss.max(), int(np.argmax(miss))) if miss.max() > 0 else (0.0, -1)
    if not clip or v <= rule.FEASIBILITY_RTOL * max(1.0, np.abs(u).max()):
        return y, v, at, False, u
    clipped_u = np.clip(u, lb, ub)
    return y, v, at, bool(np.any(clipped_u != u)), clipped_u


@pytest.mark.parametrize("literal", [False, True])
def test_paper_steps_follow_steps_1_to_5(literal):
    """Step 1 (drives outside <rl_i, ub> or <lb, rl_i>), Step 2 (y2(i) puts drive i on rl_i),
    Step 4 (order by |y2(i) - q|, q = N^T (rl - u1)), Step 5 (the first candidate inside every
    box, repaired; or U* checked and clipped into [lb, ub]), against a plain implementation."""
    rng = np.random.default_rng(10 + literal)
    kinds = set()
    for _ in range(200):
        u1, nv, rl, lb, ub, lo, hi = problem(rng)
        j = rng.integers(4)
        edge = rng.integers(6)
        if edge == 0:
            nv[j] = rng.choice([0.0, rule.ZERO_N, -rule.ZERO_N])
        elif edge == 1 and rl[j] != 0:
            u1[j] = rl[j]                              # on its requirement: met (Step 1)
        elif edge == 2:
            u1[j] = ub[j] if np.isfinite(ub[j]) else u1[j]   # on a limit: met
        elif edge == 3:
            u1[j] = lb[j] if np.isfinite(lb[j]) else u1[j]
        u = np.empty(4)
        got = rule.paper_steps(u1, nv, rl, lo, hi, lb, ub, u, literal)
        want = reference_paper(u1, nv, rl, lo, hi, lb, ub, literal)
        assert got[0] == pytest.approx(want[0], rel=1e-12, abs=1e-12)
        assert got[1] == pytest.approx(want[1], rel=1e-9, abs=1e-12) and got[2] == want[2]
        assert got[3] == want[3]
        assert np.allclose(u, want[4], rtol=1e-12, atol=1e-12)
        kinds.add((want[1] > 0, want[3]))
    assert kinds == {(False, False), (True, False), (True, True)}  # met, missed, clipped


def test_optimal_y2_qp_of_an_infeasible_box_is_the_minimum_norm_at_its_violations():
    """No y2 of smaller norm violates no bound more than the result does (quadprog): the last
    step of the lexicographic least violation."""
    import qpsolvers

    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(60):
        u1, N, lo, hi = several_redundant(rng)
        u1 = 4.0 * u1
        rows = slice(0, 4)
        beta = np.vstack([-N[rows], N[rows]])
        alpha = np.concatenate([lo[rows] - u1[rows], u1[rows] - hi[rows]])
        keep = np.isfinite(alpha)
        beta, alpha = beta[keep], alpha[keep]
        y2 = rule.optimal_y2_qp(u1, N, lo, hi)
        level = np.maximum(alpha + beta @ y2, 0.0)
        if level.max() <= 1e-6:
            continue
        smaller = qpsolvers.solve_qp(np.eye(2), np.zeros(2), beta, level - alpha + 1e-9,
                                     solver="quadprog")
        assert smaller is not None
        assert np.linalg.norm(y2) <= np.linalg.norm(smaller) + 1e-6 * max(1.0, np.linalg.norm(y2))
        checked += 1
    assert checked >= 10


@pytest.mark.parametrize("literal", [False, True])
@pytest.mark.parametrize("n0", [0.0, rule.ZERO_N, -rule.ZERO_N])
def test_paper_a_violating_drive_the_null_space_cannot_move_gives_no_candidate(literal, n0):
    """Step 2 needs u2(i) != 0: a drive with |N_i| <= ZERO_N that misses its requirement gives
    no y2(i); without any candidate U* = u1, and the miss is reported."""
    u1, nv, rl = np.array([0.0, 0.0]), np.array([n0, 1.0]), np.array([1.0, 0.0])
    lo, hi = rule.boxes(rl, None, None, 2)
    lb, ub = np.full(2, -np.inf), np.full(2, np.inf)
    u = np.empty(2)
    assert rule.paper_steps(u1, nv, rl, lo, hi, lb, ub, u, literal) == (0.0, 1.0, 0, False)
    assert u.tolist() == [0.0, 0.0]


@pytest.mark.parametrize("side", ["lb", "ub"])
def test_paper_clipping_reports_only_torques_it_moved(side):
    """Step 5's hard restrictions: a drive exactly on its limit is not clipped (U* misses another
    drive's requirement, so the clipping step runs)."""
    u1 = np.array([-5.0 if side == "lb" else 5.0, 0.0, 0.0])
    nv = np.array([0.0, 0.6, -0.8])
    rl = np.array([0.0, 1.0, 1.0])
    lb = np.array([-5.0 if side == "lb" else -np.inf, -np.inf, -np.inf])
    ub = np.array([5.0 if side == "ub" else np.inf, np.inf, np.inf])
    lo, hi = rule.boxes(rl, lb, ub, 3)
    u = np.empty(3)
    y, v, at, clipped = rule.paper_steps(u1, nv, rl, lo, hi, lb, ub, u, True)
    assert v > 0 and not clipped and u[0] == u1[0]


def _gi_problem(rng, n):
    r = n - 3
    N = np.linalg.qr(rng.normal(size=(n, r)))[0]
    N[rng.random(n) < 0.1] = 0.0  # a drive the null space cannot move
    u1 = rng.normal(scale=3.0, size=n)
    rl = rng.choice([-1.0, 0.0, 1.0], size=n) * rng.uniform(0.1, 2.0, size=n)
    lb = np.where(rng.random(n) < 0.5, -rng.uniform(2.0, 10.0, size=n), -np.inf)
    ub = np.where(rng.random(n) < 0.5, rng.uniform(2.0, 10.0, size=n), np.inf)
    lo, hi = rule.boxes_of(rl, lb, ub)
    return u1, N, lo, hi


def test_qp_rows_are_the_bounded_drives_the_null_space_moves():
    """Rows lo_i - u1_i <= N_i y2 <= hi_i - u1_i of the drives with a finite bound and a nonzero
    row of N (an infinite side as -/+1e30), and the scale max(1, |u1|, |finite bounds|)."""
    rng = np.random.default_rng(7)
    for _ in range(CASES):
        n = int(rng.integers(5, 9))
        u1, N, lo, hi = _gi_problem(rng, n)
        A, up, low, scale = rule.qp_rows(u1, N, lo, hi)
        keep = (np.abs(N).max(axis=1) > rule.ZERO_N) & (np.isfinite(lo) | np.isfinite(hi))
        np.testing.assert_array_equal(A, N[keep])
        np.testing.assert_array_equal(low, np.where(np.isfinite(lo[keep]), lo[keep] - u1[keep],
                                                    -1e30))
        np.testing.assert_array_equal(up, np.where(np.isfinite(hi[keep]), hi[keep] - u1[keep],
                                                   1e30))
        finite = np.concatenate([(lo - u1)[keep & np.isfinite(lo)],
                                 (hi - u1)[keep & np.isfinite(hi)]])
        assert scale == max(1.0, np.abs(u1).max(), np.abs(finite).max(initial=0.0))


def test_min_norm_y2_is_the_minimiser_of_quadprog_and_infeasible_where_hiGHS_finds_no_point():
    """The dual active-set method (Goldfarb-Idnani, Hessian I) against quadprog on
    min ||y2||^2 s.t. lo - u1 <= N y2 <= hi - u1, for r = 2..5; infeasible exactly where a
    HiGHS linear program finds no point. A drive N cannot move is no row of the QP (no y2
    changes it; the caller's check of u sees its box)."""
    import qpsolvers

    rng = np.random.default_rng(11)
    feasible = infeasible = 0
    for _ in range(3 * CASES):
        n = int(rng.integers(5, 9))
        r = n - 3
        u1, N, lo, hi = _gi_problem(rng, n)
        y2, ok = rule.min_norm_y2(u1, N, lo, hi)
        movable = np.abs(N).max(axis=1) > rule.ZERO_N
        flo, fhi = np.isfinite(lo) & movable, np.isfinite(hi) & movable
        G = np.vstack([-N[flo], N[fhi]])
        h = np.concatenate([u1[flo] - lo[flo], hi[fhi] - u1[fhi]])
        lp = linprog(np.zeros(r), A_ub=G, b_ub=h, bounds=[(None, None)] * r, method="highs")
        assert ok == (lp.status == 0)
        if not ok:
            infeasible += 1
            continue
        feasible += 1
        assert (G @ y2 - h).max() <= 1e-9 * (1.0 + np.abs(h).max())
        want = qpsolvers.solve_qp(np.eye(r), np.zeros(r), G, h, solver="quadprog")
        if want is not None:
            np.testing.assert_allclose(y2, want, rtol=0, atol=1e-7 * (1.0 + np.abs(want).max()))
    assert feasible > 20 and infeasible > 5  # both kinds were tested


def test_min_norm_y2_without_a_violated_bound_is_zero_and_one_bound_is_met_exactly():
    """y2 = 0 when u1 meets every box; a single violated lower bound l on drive i gives the
    projection y2 = (l - u1_i) N_i / ||N_i||^2, which puts drive i exactly on its bound."""
    rng = np.random.default_rng(3)
    N = np.linalg.qr(rng.normal(size=(6, 3)))[0]
    u1 = np.zeros(6)
    lo, hi = np.full(6, -1.0), np.full(6, 1.0)
    y2, ok = rule.min_norm_y2(u1, N, lo, hi)
    assert ok and not y2.any()
    lo = np.full(6, -np.inf)
    lo[2] = 0.5
    y2, ok = rule.min_norm_y2(u1, N, lo, np.full(6, np.inf))
    assert ok
    np.testing.assert_allclose(y2, 0.5 * N[2] / (N[2] @ N[2]), rtol=1e-12)
    assert N[2] @ y2 == pytest.approx(0.5, rel=1e-12)


def test_min_norm_y2_drops_rows_that_stop_binding():
    """Problems with many violated bounds on directions far from orthogonal (two-sided boxes,
    large u1): the dual method adds rows and drops those whose multiplier reaches zero; the
    result is still quadprog's minimiser."""
    import qpsolvers

    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(2 * CASES):
        r = int(rng.integers(2, 6))
        n = r + 3 + int(rng.integers(0, 3))
        N = rng.normal(size=(n, r))
        N[:, 0] += 2.0 * rng.normal(size=n)  # correlated rows
        N = np.linalg.qr(N)[0]
        u1 = rng.normal(scale=6.0, size=n)
        inside = u1 + N @ rng.normal(scale=4.0, size=r)  # a feasible point
        lo = inside - rng.uniform(0.0, 1.0, size=n)
        hi = inside + rng.uniform(0.0, 1.0, size=n)
        y2, ok = rule.min_norm_y2(u1, N, lo, hi)
        G = np.vstack([-N, N])
        h = np.concatenate([u1 - lo, hi - u1])
        want = qpsolvers.solve_qp(np.eye(r), np.zeros(r), G, h, solver="quadprog")
        if want is None:
            continue
        assert ok
        np.testing.assert_allclose(y2, want, rtol=0, atol=1e-7 * (1.0 + np.abs(want).max()))
        checked += 1
    assert checked > 30


def test_the_least_violation_programme_is_linprogs_bit_for_bit():
    """``rule.min_last`` (SciPy's HiGHS called directly) gives the point and the row multipliers
    of ``linprog(method="highs")`` exactly, and fails where linprog's status is not 0, on the
    programmes of the lexicographic least violation (some rows fixed at a level, zero rows,
    infeasible and unbounded ones among them)."""
    rng = np.random.default_rng(24)
    failed = 0
    for case in range(CASES * 2):
        r, k = int(rng.integers(1, 4)), int(rng.integers(2, 12))
        beta = rng.normal(size=(k, r))
        if case % 3 == 0:
            beta[rng.integers(k)] = 0.0  # a bound no y2 moves
        free = rng.random(k) < 0.7
        A = np.hstack([beta, -free[:, None].astype(float)])
        b = np.where(free, 0.0, rng.random(k)) - rng.normal(size=k) * (1e3 if case % 5 else 1)
        res = linprog(np.r_[np.zeros(r), 1.0], A_ub=A, b_ub=b,
                      bounds=[(None, None)] * r + [(0.0, None)], method="highs")
        got = rule.min_last(A, b)
        if res.status != 0:
            failed += 1
            assert got is None, case
            continue
        assert got is not None, case
        assert np.array_equal(got[0], res.x) and np.array_equal(got[1], res.ineqlin.marginals)
    assert 0 < failed < CASES


def infeasible_redundant(rng, n, r):
    """(u1, N, lo, hi) for ``r`` redundant drives of ``n``: orthonormal N with some zero rows,
    sign requirements within limits (some absent), u1 large enough that the boxes are often out
    of reach."""
    N = np.linalg.qr(rng.normal(size=(n, r)))[0]
    N[rng.random(n) < 0.1] = 0.0
    u1 = rng.normal(scale=rng.choice([1.0, 5.0, 50.0]), size=n)
    rl = rng.choice([-1.0, 0.0, 1.0], size=n) * rng.uniform(0.2, 3.0, size=n)
    limit = rng.uniform(2.0, 20.0, size=n)
    lb = np.where(rng.random(n) < 0.3, -np.inf, -limit)
    ub = np.where(rng.random(n) < 0.3, np.inf, limit)
    lo, hi = rule.boxes(rl, lb, ub, n)
    return u1, N, lo, hi


def test_min_last_simplex_is_an_optimum_with_its_multipliers():
    """The compiled dual simplex gives linprog's least ``x_last``, a point meeting every row,
    and multipliers >= 0 that prove it (``e_last + A^T lambda - mu e_last = 0``, ``mu >= 0``, zero
    off the rows it meets exactly), on the least-violation programmes (rows fixed at a level)."""
    rng = np.random.default_rng(2412)
    solved = 0
    for case in range(CASES * 2):
        r, k = int(rng.integers(2, 5)), int(rng.integers(5, 14))
        beta = rng.normal(size=(k, r))
        free = rng.random(k) < 0.7
        free[0] = True
        A = np.hstack([beta, -free[:, None].astype(float)])
        b = np.where(free, 0.0, 0.5) - rng.normal(size=k) * (1e3 if case % 5 else 1)
        res = linprog(np.r_[np.zeros(r), 1.0], A_ub=A, b_ub=b,
                      bounds=[(None, None)] * r + [(0.0, None)], method="highs")
        scale = max(1.0, float(np.abs(b).max()))
        x, duals, ok = rule.min_last_simplex(A, b, scale)
        assert ok == (res.status == 0), case
        if not ok:
            continue
        solved += 1
        assert x[-1] == pytest.approx(res.x[-1], rel=1e-9, abs=1e-11 * scale)
        assert np.all(A @ x <= b + 1e-10 * scale) and x[-1] >= -1e-10 * scale
        assert np.all(duals >= 0.0)
        grad = A.T @ duals
        grad[-1] += 1.0
        assert np.allclose(grad[:-1], 0.0, atol=1e-9) and -1e-9 <= grad[-1] <= 1.0 + 1e-9
        assert np.all(duals * (b - A @ x) <= 1e-9 * scale)
    assert solved >= CASES


@pytest.mark.parametrize("n, r", [(5, 2), (6, 3), (8, 2), (8, 3)])
def test_the_compiled_least_violation_is_the_highs_chains(monkeypatch, n, r):
    """Infeasible boxes with several redundant drives: the compiled lexicographic least violation
    (dual simplex, then the active-set QP) gives the y2 of the HiGHS chain
    (``SIMPLEX = False``): the same least worst violation, the same level of every bound (the
    lexicographic levels) and the same u."""
    rng = np.random.default_rng(1000 * n + r)
    checked = 0
    while checked < 30:
        u1, N, lo, hi = infeasible_redundant(rng, n, r)
        if rule.min_norm_y2(u1, N, lo, hi)[1]:
            continue  # a feasible box
        Nr, up, low, scale = rule.qp_rows(u1, N, lo, hi)
        if Nr.shape[0] == 0:
            continue
        beta, alpha = rule.violation_rows(Nr, up, low)
        got = rule.optimal_y2_qp(u1, N, lo, hi)
        monkeypatch.setattr(rule, "SIMPLEX", False)
        want = rule.optimal_y2_qp(u1, N, lo, hi)
        monkeypatch.setattr(rule, "SIMPLEX", True)
        g_got, g_want = alpha + beta @ got, alpha + beta @ want
        assert g_got.max() == pytest.approx(g_want.max(), rel=1e-9, abs=1e-11 * scale)
        assert np.allclose(np.maximum(g_got, 0.0), np.maximum(g_want, 0.0), rtol=1e-7,
                           atol=1e-9 * scale)
        u_want = u1 + N @ want
        assert np.allclose(u1 + N @ got, u_want, rtol=0.0,
                           atol=1e-7 * max(1.0, np.abs(u_want).max()))
        checked += 1


def test_the_least_violation_falls_back_to_highs_where_no_bound_sees_a_direction():
    """Three redundant drives, two bounded drives: the rows do not span R^3, the dual simplex
    gives up (no starting basis) and the HiGHS chain gives the least worst violation."""
    rng = np.random.default_rng(3)
    N = np.linalg.qr(rng.normal(size=(6, 3)))[0]
    u1 = np.zeros(6)
    lo, hi = np.full(6, -np.inf), np.full(6, np.inf)
    # drives 0 and 1 must be far apart along the same row of N: infeasible
    N[1] = N[0]
    lo[0], hi[1] = 5.0, -5.0
    Nr, up, low, scale = rule.qp_rows(u1, N, lo, hi)
    beta, alpha = rule.violation_rows(Nr, up, low)
    A = np.hstack([beta, -np.ones((beta.shape[0], 1))])
    assert not rule.min_last_simplex(A, -alpha, scale)[2]
    y2 = rule.optimal_y2_qp(u1, N, lo, hi)
    assert np.max(alpha + beta @ y2) == pytest.approx(5.0, rel=1e-9)
    assert np.linalg.norm(y2) == pytest.approx(0.0, abs=1e-9)
