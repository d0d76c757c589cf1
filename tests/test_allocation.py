"""Tests of antibacklash.allocation (docs/design.md, section 4).

Property-based over random B (3 x n, n = 3..6, and 6 x 8, the spatial task of an eight-leg
Stewart platform; generic, rank-deficient, badly scaled), right-hand
sides (consistent or not), sign patterns, margins and limits. Independent references: the SVD
(numpy.linalg.pinv / svd), quadprog through qpsolvers, and the HiGHS linear program of SciPy.
"""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from property_examples import examples

from antibacklash.allocation import (
    FEASIBILITY_RTOL,
    METHODS,
    Allocation,
    complete_orthogonal_decomposition,
    distribute,
    violation,
)
from antibacklash.errors import InfeasibleAllocationError

PAPER_RL = np.array([-1.0, 1.0, -1.0, 1.0])
FAST = settings(max_examples=examples(150), deadline=None, suppress_health_check=[HealthCheck.too_slow])
SPATIAL = settings(max_examples=examples(60), deadline=None,
                   suppress_health_check=[HealthCheck.too_slow])
SLOW = settings(max_examples=examples(80), deadline=None, suppress_health_check=[HealthCheck.too_slow])


# ------------------------------------------------------------------------------------------
# Problem generation
# ------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Problem:
    B: np.ndarray
    b: np.ndarray
    rl: np.ndarray | None
    lb: object
    ub: object
    consistent: bool
    kind: str

    @property
    def n(self) -> int:
        return self.B.shape[1]


@st.composite
def matrices(draw, n=None, m=3):
    """B (m x n; n = m..m + 3 unless given): generic, rank-deficient or badly scaled."""
    n = draw(st.integers(m, m + 3)) if n is None else n
    kind = draw(st.sampled_from(["generic", "generic", "rank-deficient", "badly-scaled"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    if kind == "rank-deficient":
        k = draw(st.integers(0, m - 1))
        B = rng.normal(size=(m, k)) @ rng.normal(size=(k, n)) if k else np.zeros((m, n))
    else:
        B = rng.normal(size=(m, n))
        if kind == "badly-scaled":
            B = (10.0 ** rng.uniform(-3, 3, size=(m, 1))) * B * (10.0 ** rng.uniform(-3, 3, size=n))
    return B, kind, rng


@st.composite
def problems(draw, n=None, limits=True, m=3):
    """Distribution problems with an m x n B (3 x n by default; 6 x 8 for the Stewart
    platform's spatial task)."""
    B, kind, rng = draw(matrices(n, m))
    n = B.shape[1]
    rank = np.linalg.matrix_rank(B)
    consistent = rank == m or draw(st.booleans())
    if consistent:
        b = B @ rng.normal(scale=5.0, size=n)
        if rank == m:
            b = rng.normal(scale=5.0, size=m) * np.abs(B).max(axis=1)
    else:
        b = rng.normal(scale=5.0, size=m)
    scale = 1.0 + float(np.abs(np.linalg.pinv(B) @ b).max())
    pattern = draw(st.sampled_from(["paper", "random", "none"]))
    if pattern == "paper" and n == 4:
        rl = PAPER_RL * draw(st.sampled_from([0.5, 1.0, 3.0]))
    elif pattern == "none":
        rl = None
    else:
        rl = rng.choice([-1.0, 0.0, 1.0], size=n) * rng.uniform(0.0, 2.0, size=n) * scale
    lb = ub = None
    if limits:
        which = draw(st.sampled_from(["none", "none", "both", "ub", "scalar"]))
        width = rng.uniform(0.5, 20.0, size=n) * scale
        if which == "both":
            lb, ub = -width, width * rng.uniform(0.5, 2.0, size=n)
        elif which == "ub":
            ub = width
        elif which == "scalar":
            lb, ub = -float(width[0]), float(width[1])
    return Problem(B, b, rl, lb, ub, consistent, kind)


def boxes(p: Problem):
    """Independent lo/hi per drive from rl, lb, ub."""
    n = p.n
    lo = np.full(n, -np.inf) if p.lb is None else np.broadcast_to(np.asarray(p.lb, float), n).copy()
    hi = np.full(n, np.inf) if p.ub is None else np.broadcast_to(np.asarray(p.ub, float), n).copy()
    if p.rl is not None:
        lo = np.where(p.rl > 0, np.maximum(lo, p.rl), lo)
        hi = np.where(p.rl < 0, np.minimum(hi, p.rl), hi)
    return lo, hi


def tol(u) -> float:
    return FEASIBILITY_RTOL * max(1.0, float(np.max(np.abs(u))))


def ls_set(B, b):
    """All least-squares solutions as ``V1^T u = c`` (orthonormal rows), from the SVD."""
    U, s, Vt = np.linalg.svd(B)
    k = int(np.sum(s > max(B.shape) * np.finfo(float).eps * (s[0] if s.size else 0.0)))
    return Vt[:k], (U[:, :k].T @ b) / s[:k], k


def reference_qp(p: Problem):
    """``min ||u||^2`` over the least-squares solutions within the boxes, by quadprog."""
    import qpsolvers

    A, c, k = ls_set(p.B, p.b)
    lo, hi = boxes(p)
    n = p.n
    rows_lo = np.flatnonzero(np.isfinite(lo))
    rows_hi = np.flatnonzero(np.isfinite(hi))
    G = np.vstack([-np.eye(n)[rows_lo], np.eye(n)[rows_hi]])
    h = np.concatenate([-lo[rows_lo], hi[rows_hi]])
    if G.shape[0] == 0:
        G = h = None
    return qpsolvers.solve_qp(np.eye(n), np.zeros(n), G, h, A if k else None, c if k else None,
                              solver="quadprog")


def reference_least_violation(p: Problem) -> float:
    """``min t`` s.t. ``u`` a least-squares solution and ``lo - t <= u <= hi + t``, ``t >= 0``."""
    from scipy.optimize import linprog

    A, c, k = ls_set(p.B, p.b)
    lo, hi = boxes(p)
    n = p.n
    rows = []
    rhs = []
    for i in range(n):
        if np.isfinite(lo[i]):
            row = np.zeros(n + 1)
            row[i] = -1.0
            row[n] = -1.0
            rows.append(row)
            rhs.append(-lo[i])
        if np.isfinite(hi[i]):
            row = np.zeros(n + 1)
            row[i] = 1.0
            row[n] = -1.0
            rows.append(row)
            rhs.append(hi[i])
    if not rows:
        return 0.0
    cost = np.zeros(n + 1)
    cost[n] = 1.0
    res = linprog(cost, A_ub=np.array(rows), b_ub=np.array(rhs),
                  A_eq=np.hstack([A, np.zeros((k, 1))]) if k else None, b_eq=c if k else None,
                  bounds=[(None, None)] * n + [(0.0, None)], method="highs")
    assert res.status == 0, res.message
    return float(res.x[n])


def call(p: Problem, method: str, **kw) -> Allocation:
    return distribute(p.B, p.b, p.rl, method=method, lb=p.lb, ub=p.ub, **kw)


def redundancy(B) -> int:
    return B.shape[1] - np.linalg.matrix_rank(B)


def methods_for(p: Problem):
    return [m for m in METHODS if not m.startswith("paper") or redundancy(p.B) <= 1]


def rel_residual(B, u, b) -> float:
    return float(np.linalg.norm(B @ u - b)) / (
        float(np.linalg.norm(B)) * float(np.linalg.norm(u)) + float(np.linalg.norm(b)) + 1e-300)


# ------------------------------------------------------------------------------------------
# Complete orthogonal decomposition
# ------------------------------------------------------------------------------------------

@FAST
@given(matrices(), st.integers(0, 2**32 - 1))
def test_decomposition_null_basis_min_norm_and_residual(mat, seed):
    B, kind, _ = mat
    m, n = B.shape
    b = np.random.default_rng(seed).normal(size=m)
    cod = complete_orthogonal_decomposition(B)
    assert cod.rank == np.linalg.matrix_rank(B)
    N = cod.N
    assert N.shape == (n, n - cod.rank)
    np.testing.assert_allclose(N.T @ N, np.eye(n - cod.rank), atol=1e-12)
    assert np.linalg.norm(B @ N) <= 1e-12 * max(np.linalg.norm(B), 1e-300) + 1e-300
    # Factors: Q A P = R, [R11 R12] K = [W 0], Q and K orthogonal, W lower triangular.
    k = cod.rank
    np.testing.assert_allclose(cod.Q @ cod.Q.T, np.eye(m), atol=1e-12)
    np.testing.assert_allclose(cod.K @ cod.K.T, np.eye(n), atol=1e-12)
    np.testing.assert_allclose(cod.Q @ B @ cod.P, cod.R, atol=1e-12 * np.abs(B).max() + 1e-300)
    WK = cod.R[:k] @ cod.K
    np.testing.assert_allclose(WK[:, :k], cod.W, atol=1e-12 * np.abs(B).max() + 1e-300)
    np.testing.assert_allclose(WK[:, k:], 0.0, atol=1e-12 * np.abs(B).max() + 1e-300)
    assert np.allclose(np.triu(cod.W, 1), 0.0)
    # Minimum-norm least-squares solution = pseudo-inverse solution; residual ||c2||.
    u1, residual = cod.solve(b)
    ref = np.linalg.pinv(B) @ b
    cond = np.linalg.cond(B[:, :]) if k == min(m, n) else 1.0 / np.finfo(float).eps
    rtol = max(1e-9, 1e-13 * min(cond, 1e6))
    np.testing.assert_allclose(u1, ref, rtol=0, atol=rtol * (np.linalg.norm(ref) + 1e-300))
    scale = np.linalg.norm(B) * np.linalg.norm(ref) + np.linalg.norm(b)
    assert residual == pytest.approx(np.linalg.norm(B @ ref - b), rel=1e-7, abs=1e-12 * scale)
    np.testing.assert_allclose(cod.pinv @ b, u1, atol=1e-12 * (np.linalg.norm(u1) + 1e-300))


def test_decomposition_orientation_and_small_cases():
    rng = np.random.default_rng(7)
    for _ in range(20):
        B = rng.normal(size=(3, 4))
        N = complete_orthogonal_decomposition(B).N
        assert np.linalg.det(np.vstack([B, N.T])) > 0.0
    cod = complete_orthogonal_decomposition(np.zeros((3, 4)))
    assert cod.rank == 0
    u1, residual = cod.solve([1.0, 2.0, 2.0])
    assert np.all(u1 == 0.0) and residual == pytest.approx(3.0)
    np.testing.assert_allclose(cod.N.T @ cod.N, np.eye(4))
    # Inconsistent right-hand side of a rank-deficient matrix: residual = ||c2|| > 0.
    B = np.array([[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    u1, residual = complete_orthogonal_decomposition(B).solve([1.0, 3.0, 1.0])
    np.testing.assert_allclose(u1, [2.0, 0.0, 1.0, 0.0], atol=1e-15)
    assert residual == pytest.approx(np.sqrt(2.0))


def test_decomposition_bad_input():
    with pytest.raises(ValueError, match="A:"):
        complete_orthogonal_decomposition([1.0, 2.0])
    with pytest.raises(ValueError, match="A:.*NaN"):
        complete_orthogonal_decomposition([[1.0, np.nan], [0.0, 1.0]])
    with pytest.raises(ValueError, match="tol"):
        complete_orthogonal_decomposition(np.eye(2), tol=-1.0)
    with pytest.raises(ValueError, match="b:"):
        complete_orthogonal_decomposition(np.eye(3)).solve([1.0, 2.0])


# ------------------------------------------------------------------------------------------
# distribute: properties of every method
# ------------------------------------------------------------------------------------------

@pytest.mark.slow
@FAST
@given(problems())
def test_every_method_solves_the_equation_and_reports_honestly(p):
    check_every_method(p)


@pytest.mark.slow
@settings(max_examples=examples(25), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems(n=8, m=6))
def test_every_method_solves_the_6x8_equation_and_reports_honestly(p):
    check_every_method(p)


def check_every_method(p: Problem) -> None:
    """Every method: u = u1 + N y2 solves B u = b (least squares), flags and violations true."""
    rank = np.linalg.matrix_rank(p.B)
    for method in methods_for(p):
        a = call(p, method)
        n, r = p.n, p.n - a.rank
        assert a.method == method and a.rank == rank
        assert a.u.shape == (n,) and a.u1.shape == (n,) and a.N.shape == (n, r)
        assert a.y2.shape == (r,)
        for arr in (a.u, a.u1, a.N, a.y2):
            assert np.isfinite(arr).all()
        assert np.isfinite(a.violation) and np.isfinite(a.residual)
        # Only the paper's Step 5 may leave u1 + N y2 (clipping at lb/ub), and only when infeasible.
        clipped = not np.allclose(a.u, a.u1 + a.N @ a.y2, rtol=0,
                                  atol=1e-9 * max(1.0, np.abs(a.u).max()))
        assert not clipped or (method.startswith("paper") and not a.feasible)
        if not clipped:
            # u = u1 + N y2, a (least-squares) solution of B u = b.
            if p.consistent:
                assert rel_residual(p.B, a.u, p.b) <= 1e-9
                assert a.residual <= 1e-9 * (np.linalg.norm(p.B) * np.linalg.norm(a.u)
                                             + np.linalg.norm(p.b))
            else:
                u_ls = np.linalg.pinv(p.B) @ p.b
                assert np.linalg.norm(p.B @ a.u - p.b) == pytest.approx(
                    np.linalg.norm(p.B @ u_ls - p.b), rel=1e-6)
                assert a.residual == pytest.approx(np.linalg.norm(p.B @ u_ls - p.b), rel=1e-6)
        else:
            assert a.residual == pytest.approx(np.linalg.norm(p.B @ a.u - p.b), rel=1e-9)
        # The flag and the violation tell the truth.
        lo, hi = boxes(p)
        if a.feasible:
            assert a.violation == 0.0
            assert np.all(a.u >= lo - tol(a.u)) and np.all(a.u <= hi + tol(a.u))
            if p.rl is not None:
                s, margin = np.sign(p.rl), np.abs(p.rl)
                assert np.all(s * a.u >= margin - tol(a.u))
        else:
            assert a.violation > 0.0
            if not clipped:
                assert a.violation == pytest.approx(violation(a.u, p.rl, p.lb, p.ub), rel=1e-12)
        try:
            with_raise = call(p, method, on_infeasible="raise")
        except InfeasibleAllocationError:
            assert not a.feasible
        else:
            assert a.feasible and with_raise.feasible
            np.testing.assert_array_equal(with_raise.u, a.u)


@FAST
@given(problems(limits=False))
def test_min_norm_is_the_pseudo_inverse_solution(p):
    a = call(p, "min-norm")
    ref = np.linalg.pinv(p.B) @ p.b
    cond = np.linalg.cond(p.B) if np.linalg.matrix_rank(p.B) == 3 else 1.0
    rtol = max(1e-9, 1e-13 * cond)
    np.testing.assert_allclose(a.u, ref, rtol=0, atol=rtol * (np.linalg.norm(ref) + 1e-300))
    np.testing.assert_array_equal(a.u, a.u1)
    assert np.all(a.y2 == 0.0)
    # N: orthonormal null-space basis.
    r = a.N.shape[1]
    np.testing.assert_allclose(a.N.T @ a.N, np.eye(r), atol=1e-10)
    assert np.linalg.norm(p.B @ a.N) <= 1e-10 * np.linalg.norm(p.B) + 1e-300


@SLOW
@given(problems())
def test_optimal_has_the_norm_of_an_independent_qp_and_never_exceeds_paper(p):
    check_optimal_against_the_independent_qp(p)


@SPATIAL
@given(problems(n=8, m=6))
def test_optimal_6x8_has_the_norm_of_an_independent_qp(p):
    """The spatial case (m = 6 task coordinates, n = 8 drives, r = 2: the Stewart platform)."""
    check_optimal_against_the_independent_qp(p)


def check_optimal_against_the_independent_qp(p: Problem) -> None:
    """optimal (and qp) against quadprog's min ||u||^2 over the least-squares solutions in the
    boxes; infeasible: the least violation of HiGHS's LP; never worse than paper (r = 1)."""
    a = call(p, "optimal")
    x = reference_qp(p)
    if a.feasible:
        if x is not None:  # quadprog may give up on a feasible but degenerate problem
            assert np.linalg.norm(a.u) == pytest.approx(np.linalg.norm(x), rel=1e-7, abs=1e-12)
    else:
        # No torque vector meets the bounds: the independent QP finds none either.
        assert x is None or violation(x, p.rl, p.lb, p.ub) > tol(x)
        t_star = reference_least_violation(p)
        assert a.violation == pytest.approx(t_star, rel=1e-6, abs=tol(a.u))
    if redundancy(p.B) == 1:
        paper = call(p, "paper")
        if paper.feasible:
            assert a.feasible
            assert np.linalg.norm(a.u) <= np.linalg.norm(paper.u) * (1 + 1e-12) + 1e-12
        if a.feasible is False:
            assert not paper.feasible
            assert a.violation <= paper.violation * (1 + 1e-9) + 1e-12
    qp = call(p, "qp")
    assert qp.feasible == a.feasible
    if a.feasible:
        assert np.linalg.norm(qp.u) == pytest.approx(np.linalg.norm(a.u), rel=1e-7, abs=1e-12)


@FAST
@given(problems(n=4, limits=False))
def test_optimal_y2_is_the_feasible_point_nearest_zero(p):
    a = call(p, "optimal")
    if a.rank != 3 or p.rl is None:
        return
    lo, hi = boxes(p)
    u_of = lambda y: a.u1 + a.N[:, 0] * y  # noqa: E731
    y = float(a.y2[0])
    if violation(a.u1, p.rl) == 0.0:
        assert y == 0.0
    if a.feasible:
        # Any y2 closer to 0 (on the same side) misses a bound by more than rounding.
        for frac in (0.5, 0.9, 0.999):
            if y != 0.0:
                assert violation(u_of(frac * y), p.rl) > 0.0
    else:
        # Least violation: no other y2 on a grid does better.
        grid = y + np.linspace(-1.0, 1.0, 41) * (1.0 + abs(y))
        best = min(violation(u_of(g), p.rl) for g in grid)
        assert a.violation <= best * (1 + 1e-9) + 1e-12


@FAST
@given(problems(n=4))
def test_paper_puts_one_violating_drive_exactly_on_its_bound(p):
    if redundancy(p.B) != 1:
        return
    a = call(p, "paper")
    y = float(a.y2[0])
    U = a.u1 + a.N[:, 0] * y
    if p.rl is None or violation(a.u1, p.rl, None, None) == 0.0 and y == 0.0:
        return
    if y != 0.0:
        # Step 2: y2 = (rl(i) - u1(i)) / u2(i) for a drive i flagged in Step 1.
        flagged = ((p.rl > 0) & (a.u1 < p.rl)) | ((p.rl < 0) & (a.u1 > p.rl))
        if p.ub is not None:
            flagged |= (p.rl > 0) & (a.u1 > np.broadcast_to(p.ub, p.n))
        if p.lb is not None:
            flagged |= (p.rl < 0) & (a.u1 < np.broadcast_to(p.lb, p.n))
        on_bound = np.isclose(U, p.rl, rtol=1e-9, atol=1e-9) & flagged
        assert on_bound.any()
    if a.feasible:
        np.testing.assert_allclose(a.u, U, atol=1e-12 * max(1.0, np.abs(U).max()))


def test_paper_follows_the_steps_on_a_constructed_case():
    # B with null vector along [1, 1, 1, -1] / 2 (the sign fixed by det([B; N^T]) > 0).
    B = np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])
    rng = np.random.default_rng(3)
    for _ in range(50):
        b = rng.normal(scale=3.0, size=3)
        rl = rng.choice([-1.0, 1.0], size=4) * rng.uniform(0.1, 2.0, size=4)
        a = distribute(B, b, rl, method="paper")
        u1 = np.linalg.pinv(B) @ b
        N = a.N[:, 0]
        # Steps 1-4 written out independently.
        flagged = [i for i in range(4) if (rl[i] > 0 and u1[i] < rl[i]) or
                   (rl[i] < 0 and u1[i] > rl[i])]
        cands = [u1 + N * (rl[i] - u1[i]) / N[i] for i in flagged]
        cands.sort(key=lambda U: np.linalg.norm(rl - U))
        ok = [U for U in cands if violation(U, rl) <= tol(U)]
        if not flagged:
            np.testing.assert_allclose(a.u, u1, atol=1e-12)
        elif ok:
            assert a.feasible
            np.testing.assert_allclose(a.u, ok[0], atol=1e-9)
        else:
            assert not a.feasible
            np.testing.assert_allclose(a.u, cands[0], atol=1e-9)


def test_paper_clips_at_the_hard_limits_when_no_candidate_fits():
    B = np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])
    b = np.array([10.0, 10.0, 10.0])
    a = distribute(B, b, [1.0, 1.0, 1.0, 1.0], method="paper", lb=-3.0, ub=3.0)
    assert not a.feasible and a.violation > 0.0
    assert np.all(a.u <= 3.0) and np.all(a.u >= -3.0)
    assert a.residual == pytest.approx(np.linalg.norm(B @ a.u - b))
    assert a.residual > 0.0
    opt = distribute(B, b, [1.0, 1.0, 1.0, 1.0], lb=-3.0, ub=3.0)
    assert not opt.feasible and opt.violation <= a.violation
    with pytest.raises(InfeasibleAllocationError):
        distribute(B, b, [1.0, 1.0, 1.0, 1.0], method="paper", lb=-3.0, ub=3.0,
                   on_infeasible="raise")


@FAST
@given(problems(n=4, limits=False))
def test_closed_form_3x4_path_agrees_with_the_decomposition(p):
    # [B; 0] has the same solutions but goes through the general (decomposition) path.
    assume(np.linalg.matrix_rank(p.B) == 3)
    B4 = np.vstack([p.B, np.zeros(4)])
    b4 = np.append(p.b, 0.0)
    for method in ("min-norm", "optimal", "paper"):
        a = call(p, method)
        g = distribute(B4, b4, p.rl, method=method)
        assert g.rank == 3 and a.rank == 3
        scale = max(1.0, np.abs(g.u).max())
        cond = np.linalg.cond(p.B)
        np.testing.assert_allclose(a.u1, g.u1, atol=max(1e-12, 1e-15 * cond) * scale)
        np.testing.assert_allclose(a.N @ a.N.T, g.N @ g.N.T, atol=max(1e-12, 1e-15 * cond))
        np.testing.assert_allclose(a.u, g.u, atol=max(1e-9, 1e-14 * cond) * scale)
        assert a.feasible == g.feasible
    cod = complete_orthogonal_decomposition(p.B)
    np.testing.assert_allclose(call(p, "min-norm").N, cod.N,
                               atol=max(1e-12, 1e-15 * np.linalg.cond(p.B)))


@pytest.mark.slow
@FAST
@given(problems(), st.sampled_from(["box", "sign"]))
def test_infeasible_requirements_are_flagged_never_nan(p, how):
    n = p.n
    assume(np.linalg.norm(p.b) > 1e-6 * (1.0 + np.linalg.norm(p.B)))
    if how == "box":
        # u = 0 is the only torque allowed, and it is not a least-squares solution.
        assume(np.linalg.norm(p.B.T @ p.b) > 1e-6 * np.linalg.norm(p.B) * np.linalg.norm(p.b))
        lb, ub, rl = 0.0, 0.0, None
    else:
        # A sign requirement that contradicts a limit on drive 0.
        rl = np.zeros(n)
        rl[0] = 2.0
        lb, ub = None, np.full(n, 1.0)
    q = dataclasses.replace(p, rl=rl, lb=lb, ub=ub)
    for method in methods_for(q):
        a = call(q, method)
        assert not a.feasible and a.violation > 0.0
        assert np.isfinite(a.u).all() and np.isfinite(a.y2).all()
        with pytest.raises(InfeasibleAllocationError, match=method):
            call(q, method, on_infeasible="raise")
    t_star = reference_least_violation(q)
    a = call(q, "optimal")
    assert a.violation == pytest.approx(t_star, rel=1e-6, abs=tol(a.u))


# ------------------------------------------------------------------------------------------
# Result type and input checking
# ------------------------------------------------------------------------------------------

def test_allocation_is_frozen_and_complete():
    rng = np.random.default_rng(0)
    B = rng.normal(size=(3, 4))
    a = distribute(B, rng.normal(size=3), PAPER_RL)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.u = np.zeros(4)
    assert [f.name for f in dataclasses.fields(Allocation)] == [
        "u", "u1", "N", "y2", "feasible", "violation", "method", "rank", "residual"]
    assert "u1=" in repr(a) and "N=" in repr(a)
    b = pickle.loads(pickle.dumps(a))
    np.testing.assert_array_equal(b.u1, a.u1)
    np.testing.assert_array_equal(b.N, a.N)
    c = dataclasses.replace(a, method="x")
    np.testing.assert_array_equal(c.y2, a.y2)
    with pytest.raises(AttributeError):
        a.no_such_field  # noqa: B018


@pytest.mark.slow
def test_no_requirement_gives_min_norm():
    rng = np.random.default_rng(1)
    B = rng.normal(size=(3, 5))
    b = rng.normal(size=3)
    for method in ("optimal", "qp", "min-norm"):
        a = distribute(B, b, method=method)
        np.testing.assert_allclose(a.u, np.linalg.pinv(B) @ b, atol=1e-12)
        assert a.feasible and a.violation == 0.0
    a = distribute(B[:, :4], b, np.zeros(4), method="paper")
    np.testing.assert_allclose(a.u, np.linalg.pinv(B[:, :4]) @ b, atol=1e-12)


def test_violation_function():
    assert violation([1.0, -1.0], [0.5, -0.5]) == 0.0
    assert violation([0.2, -1.0], [0.5, -0.5]) == pytest.approx(0.3)
    assert violation([5.0, -1.0], None, lb=-2.0, ub=4.0) == pytest.approx(1.0)
    assert violation([0.0, 0.0]) == 0.0
    with pytest.raises(ValueError, match="^u:"):
        violation([[0.0, 0.0]])


B34 = np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])


@pytest.mark.parametrize("kwargs, match", [
    (dict(B=np.ones(4), b=np.ones(3)), "^B:"),
    (dict(B=np.ones((3, 0)), b=np.ones(3)), "^B:"),
    (dict(B=B34, b=np.ones(2)), "^b:"),
    (dict(B=B34, b=np.ones((3, 1))), "^b:"),
    (dict(B=[[1.0, "x", 0, 0]] * 3, b=np.ones(3)), "^B:"),
    (dict(B=np.where(B34 == 1.0, np.nan, B34), b=np.ones(3)), "^B:.*NaN"),
    (dict(B=np.where(B34 == 1.0, np.inf, B34), b=np.ones(3)), "^B:.*infinite"),
    (dict(B=np.full((3, 4), 1e300), b=np.ones(3)), None),  # finite but huge: accepted
    (dict(B=B34, b=[1.0, np.nan, 0.0]), "^b:.*NaN"),
    (dict(B=B34, b=np.ones(3), rl=np.ones(3)), "^rl:"),
    (dict(B=B34, b=np.ones(3), rl=[1.0, np.nan, 0.0, 0.0]), "^rl:.*NaN"),
    (dict(B=B34, b=np.ones(3), rl=np.array([1.0, np.nan, 0.0, 0.0])), "^rl:.*NaN"),
    (dict(B=B34, b=np.ones(3), rl=[[1.0, 1.0, 0.0, 0.0]]), "^rl:"),
    (dict(B=B34, b=np.ones(3), rl=[1.0, np.inf, 0.0, 0.0]), "^rl:"),
    (dict(B=B34, b=np.ones(3), lb=np.ones(3)), "^lb:"),
    (dict(B=B34, b=np.ones(3), ub=[1.0, np.nan, 1.0, 1.0]), "^ub:.*NaN"),
    (dict(B=B34, b=np.ones(3), lb=np.inf), "^lb:"),
    (dict(B=B34, b=np.ones(3), ub=-np.inf), "^ub:"),
    (dict(B=B34, b=np.ones(3), lb=2.0, ub=1.0), "lb.*exceeds"),
    (dict(B=B34, b=np.ones(3), method="fastest"), "^method:"),
    (dict(B=B34, b=np.ones(3), on_infeasible="ignore"), "^on_infeasible:"),
    (dict(B=B34, b=np.ones(3), rl=PAPER_RL, on_infeasible="ignore"), "^on_infeasible:"),
    (dict(B=B34, b=np.ones(3), rl=PAPER_RL, method="Optimal"), "^method:"),
    (dict(B=np.hstack([B34, B34[:, :1]]), b=np.ones(3), rl=np.ones(5), method="paper"),
     "method 'paper'.*n - rank = 2"),
])
def test_bad_input_raises_clear_value_errors(kwargs, match):
    kwargs = dict(kwargs)
    B, b = kwargs.pop("B"), kwargs.pop("b")
    if match is None:
        distribute(B, b, **kwargs)
        return
    with pytest.raises(ValueError, match=match):
        distribute(B, b, **kwargs)


def test_unbounded_limits_are_no_limits():
    rng = np.random.default_rng(2)
    for n in (4, 5):
        B = rng.normal(size=(3, n))
        b = rng.normal(size=3)
        rl = np.resize(PAPER_RL, n)
        for method in ("optimal", "qp"):
            a = distribute(B, b, rl, method=method, lb=-np.inf, ub=np.inf)
            c = distribute(B, b, rl, method=method)
            np.testing.assert_allclose(a.u, c.u, atol=1e-9)
        a = distribute(B, b, None, lb=-np.inf, ub=np.inf)
        np.testing.assert_allclose(a.u, np.linalg.pinv(B) @ b, atol=1e-12)


@pytest.mark.parametrize("extra", [0, 1])
def test_a_drive_the_null_space_cannot_move(extra):
    # Column 0 is independent of the others: N has a zero first component, u_0 = b_0.
    B = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])
    if extra:
        B = np.hstack([B, [[0.0], [1.0], [-1.0]]])
    n = B.shape[1]
    b = np.array([2.0, 1.0, -1.0])
    a = distribute(B, b, method="min-norm")
    assert np.all(np.abs(a.N[0]) < 1e-15)
    ok = np.array([1.0, 0.5, -0.5, 0.5, 0.0][:n])
    bad = ok * np.where(np.arange(n) == 0, -1.0, 1.0)
    methods = ["optimal", "qp"] + (["paper"] if n == 4 else [])
    for method in methods:
        good = distribute(B, b, ok, method=method)
        assert good.feasible and good.u[0] == pytest.approx(2.0)
        worse = distribute(B, b, bad, method=method)
        # Drive 0 must be <= -1 but is held at 2 by the equation: violation 3 at best.
        assert not worse.feasible and worse.u[0] == pytest.approx(2.0)
        assert worse.violation >= 3.0 - 1e-12
        if method != "paper":
            assert worse.violation == pytest.approx(3.0)
            np.testing.assert_allclose(worse.u[1:], good.u[1:], atol=1e-9)


# ------------------------------------------------------------------------------------------
# The default robot along the default path (paper section 4)
# ------------------------------------------------------------------------------------------

def _default_problems():
    robot_mod = pytest.importorskip("antibacklash.robot")
    try:
        from antibacklash.trajectory import default_reference
    except ImportError:
        traj = pytest.importorskip("antibacklash.trajectory.path")
        default_reference = traj.default_reference
    robot = robot_mod.Robot.default()
    ref = default_reference()
    out = []
    for k in range(len(ref.pose)):
        f, B = robot.dynamics(ref.pose[k], ref.velocity[k])
        out.append((np.asarray(B, float), np.asarray(ref.acceleration[k] + f, float)))
    return out


@pytest.fixture(scope="module")
def default_path_problems():
    return _default_problems()


@pytest.mark.parametrize("method", ["optimal", "paper"])
def test_default_robot_default_path_meets_rl_at_every_sample(default_path_problems, method):
    s, margin = np.sign(PAPER_RL), np.abs(PAPER_RL)
    norms = []
    for B, b in default_path_problems:
        a = distribute(B, b, PAPER_RL, method=method)
        assert a.feasible, a
        assert np.all(s * a.u >= margin - tol(a.u))
        assert rel_residual(B, a.u, b) <= 1e-12
        norms.append(np.linalg.norm(a.u))
    # The minimum-norm solution alone does not keep the signs somewhere on the path.
    assert any(not distribute(B, b, PAPER_RL, method="min-norm").feasible
               for B, b in default_path_problems)
    assert len(norms) == len(default_path_problems) > 100
