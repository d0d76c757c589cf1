r"""Sign patterns: which drive signs a path allows, and which costs least (docs/design.md, section 4).

The antibacklash requirement ``rl = r s`` asks each drive ``i`` to keep the sign ``s_i`` with the
margin ``r`` (N m). Which of the ``2^n`` patterns ``s`` can be kept along a path is a property of
the robot and the path: at every sample ``k`` of the reference the feed-forward torques solve
``B_k u = y_d''(t_k) + f(y_d, y_d')`` (paper eq. (1)), all of them ``u = u1_k + N_k y2``, and the
pattern is feasible at ``k`` when some ``y2`` puts every drive in its box (the exact test of the
antibacklash rule: an interval for one redundant drive, the small QP in ``y2`` for more, the sign
of ``u1_k`` itself without redundancy). :func:`sign_patterns` runs that test for every pattern
at every sample, in one compiled loop per pattern, and ranks the feasible patterns by the drive
energy ``sum_k ||u_k||^2 delta`` of the ``"optimal"`` distribution (N^2 m^2 s).

A pattern that no null-space direction can reach (no ``y2`` with ``s_i (N y2)_i > 0`` for every
``i`` at the start of the path) and that the start's feed-forward torques do not already meet is
infeasible at the first sample and is skipped: for one redundant drive only the two patterns
``±sign(N)`` remain, for ``r`` redundant drives at most ``2 sum_{j<r} C(n-1, j)``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..errors import ArgumentError
from . import _fast
from .bounds import DriveBounds
from .distribution import _limits, _optimal_on, _optimal_qp_into, basis_of, distribute
from .qp import ABSENT
from .rule import boxes_of, min_last, min_norm_y2, qp_rows, slack, tolerance, worst

__all__ = ["SignPattern", "best_sign_pattern", "feed_forward", "sign_patterns"]


@dataclass(frozen=True)
class SignPattern:
    """One sign pattern along a reference (an entry of :func:`sign_patterns`).

    Attributes
    ----------
    pattern : ndarray, shape (n,)
        The signs ``s_i`` (+1 or -1), drive 1 first.
    rl : ndarray, shape (n,)
        The requirement ``margin * pattern`` (N m): pass it as ``rl``.
    feasible : bool
        True when the pattern can be kept at every sample.
    feasible_samples, samples : int
        Samples where it can be kept, of all samples.
    min_slack : float
        Smallest ``min_i (s_i u_i - margin)`` of the ``"optimal"`` distribution over the samples
        (N m; 0 where a drive sits on its bound, negative where the pattern is missed).
    energy : float
        ``sum_k ||u_k||^2 delta`` of the ``"optimal"`` distribution (N^2 m^2 s), over all samples.
    ratio : float
        ``energy`` over the energy of the unconstrained (minimum-norm) torques.
    first_infeasible : tuple of (float, int) or None
        Time (s) of the first sample where the pattern cannot be kept and the drive (from 1) that
        misses it there; None when feasible.
    """

    pattern: np.ndarray
    rl: np.ndarray
    feasible: bool
    feasible_samples: int
    samples: int
    min_slack: float
    energy: float
    ratio: float
    first_infeasible: tuple[float, int] | None

    def describe(self) -> dict:
        """Plain types for reports.

        Returns
        -------
        dict
            The attributes as lists, floats and ints (``first_infeasible`` as ``[t, drive]``).
        """
        return {"pattern": [int(s) for s in self.pattern], "rl": [float(v) for v in self.rl],
                "feasible": self.feasible, "feasible_samples": self.feasible_samples,
                "samples": self.samples, "min_slack": self.min_slack, "energy": self.energy,
                "ratio": self.ratio, "first_infeasible": (None if self.first_infeasible is None
                                                          else list(self.first_infeasible))}


def feed_forward(robot, reference) -> tuple[np.ndarray, np.ndarray]:
    """``(B, b)`` at every sample: ``B_k = B(y_d)`` (K, m, n) and ``b_k = y_d'' + f(y_d, y_d')``
    (K, m), the feed-forward ``B_k u = b_k`` of the reference (paper eq. (1)), in the robot's
    task coordinates (:meth:`~antibacklash.trajectory.Reference.for_task`).

    Parameters
    ----------
    robot : ParallelRobot
        The robot (n drives, m task coordinates).
    reference : Reference
        The sampled path.

    Returns
    -------
    tuple of numpy.ndarray
        ``B`` (K, m, n), 1/(kg m) etc. as in :meth:`~antibacklash.Robot.dynamics`, and ``b``
        (K, m), m/s^2 and rad/s^2.
    """
    reference = reference.for_task(robot.task)
    k = len(reference.t)
    Bs = np.empty((k, robot.m, robot.n))
    bs = np.empty((k, robot.m))
    for i in range(k):
        f, B = robot.dynamics(reference.pose[i], reference.velocity[i])
        Bs[i] = B
        bs[i] = reference.acceleration[i] + f
    return Bs, bs


@njit(cache=True)
def _along_from(Bs, bs, rl, lb, ub, j0, count, first, drive, least, e, e1):
    """:func:`_along` from sample ``j0`` on, with the sums so far: ``(feasible samples, first
    infeasible sample, its drive, min slack, sum ||u||^2, sum ||u1||^2, ok, stop)``; ``stop`` is
    the first sample (or -1) where the compiled QP in ``y2`` (``r >= 2``) found no point, whose
    least-violation distribution the caller computes (:func:`_along`) before it goes on from
    ``stop + 1``."""
    k = Bs.shape[0]
    n = Bs.shape[2]
    _, o_u, o_u1, o_nv, _, _, _ = _fast.layout(n)
    lo, hi = boxes_of(rl, lb, ub)
    for j in range(j0, k):
        out, ok, feasible, _v, at, _res = _fast.solve(Bs[j], bs[j], rl, lb, ub, _fast.OPTIMAL)
        if not ok:
            return count, first, drive, least, e, e1, False, -1
        if not feasible and n - 3 >= 2:  # u = u1 there: not the rule's point
            return count, first, drive, least, e, e1, True, j
        u = out[o_u:o_u1]
        u1 = out[o_u1:o_nv]
        for i in range(n):
            e += u[i] * u[i]
            e1 += u1[i] * u1[i]
        if feasible:
            count += 1
        elif first < 0:
            first = j
            drive = worst(u, lo, hi)[1]
        s = slack(u, lo, hi)
        for i in range(n):
            if rl[i] != 0.0 and s[i] < least:
                least = s[i]
    return count, first, drive, least, e, e1, True, -1


def _compiled(B, b, rl, lb, ub):
    """``(ok, feasible, out)`` of the ``"optimal"`` distribution of a 3 x n ``B`` as
    :func:`~.distribution.distribute` computes it: the compiled call (:func:`._fast.solve`) and,
    with ``r >= 2`` where its QP in ``y2`` finds no point, the least violation on its basis
    (:func:`~.distribution._optimal_qp_into`); ``ok`` False where the compiled basis does not
    apply."""
    out, ok, feasible, *_ = _fast.solve(B, b, rl, lb, ub, _fast.OPTIMAL)
    n = B.shape[1]
    if ok and not feasible and n - 3 >= 2:
        feasible = _optimal_qp_into(out, n)[0]
    return bool(ok), bool(feasible), out


def _along(Bs, bs, rl, lb, ub, until_infeasible: bool = False):
    """``(feasible samples, first infeasible sample, its drive, min slack, sum ||u||^2,
    sum ||u1||^2, ok)`` of the ``"optimal"`` distribution at every sample of a 3 x n
    feed-forward, each sample's ``u`` that of :func:`~.distribution.distribute`: the compiled
    loop (:func:`_along_from`) and, at a sample where the QP in ``y2`` of ``r >= 2`` redundant
    drives finds no point, the least-violation distribution (:func:`_compiled`). ``ok`` False
    where the compiled basis did not apply (a sample near a singularity).
    ``until_infeasible``: stop at the first infeasible sample (the sums then cover the samples
    up to it)."""
    n = Bs.shape[2]
    _, o_u, o_u1, o_nv, _, _, _ = _fast.layout(n)
    lo, hi = boxes_of(rl, lb, ub)
    count, first, drive, least, e, e1, j = 0, -1, -1, math.inf, 0.0, 0.0, 0
    while True:
        count, first, drive, least, e, e1, ok, stop = _along_from(
            Bs, bs, rl, lb, ub, j, count, first, drive, least, e, e1)
        if not ok or stop < 0:
            return count, first, drive, least, e, e1, ok
        ok, feasible, out = _compiled(Bs[stop], bs[stop], rl, lb, ub)
        if not ok:  # pragma: no cover - _along_from took this basis
            return count, first, drive, least, e, e1, False
        u, u1 = out[o_u:o_u1], out[o_u1:o_nv]
        for i in range(n):  # the kernel's order of the sums
            e += u[i] * u[i]
            e1 += u1[i] * u1[i]
        if feasible:
            count += 1
        elif first < 0:
            first, drive = stop, worst(u, lo, hi)[1]
        s = slack(u, lo, hi)
        for i in range(n):
            if rl[i] != 0.0 and s[i] < least:
                least = s[i]
        if until_infeasible and not feasible:
            return count, first, drive, least, e, e1, True
        j = stop + 1


def _admissible(u1: np.ndarray, N: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
    r"""Whether some ``y2`` puts ``u = u1 + N y2`` in the boxes ``lo <= u <= hi`` (within the
    feasibility tolerance of the antibacklash rule): the ``feasible`` flag of the ``"optimal"``
    distribution on this basis without its least-violation point.

    One redundant drive or none: the closed form (the interval of :func:`~.rule.interval`, else
    the 1-D minimax), as the rule does. More: the minimum-norm QP in ``y2`` where it succeeds
    (compiled, a feasible problem); else one HiGHS linear programme, the least worst violation
    ``t* = min t`` s.t. ``lo_i - t <= u1_i + N_i y2 <= hi_i + t`` over the drives ``y2`` moves
    (the first programme of the lexicographic least violation), judged as the rule judges ``u``.
    """
    r = N.shape[1]
    if r <= 1:
        u = _optimal_on(u1, N, lo, hi)[1]
    else:
        y2, ok = min_norm_y2(u1, N, lo, hi)
        if ok:
            u = u1 + N @ y2
        else:
            u = u1 + N @ _least_worst(u1, N, lo, hi)
    return bool(worst(u, lo, hi)[0] <= tolerance(u))


def _least_worst(u1: np.ndarray, N: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The ``y2`` of least worst violation of the boxes (one linear programme, HiGHS as
    ``linprog`` calls it: :func:`~.rule.min_last`); zeros where no bounded drive moves with
    ``y2`` or HiGHS gives no point."""
    r = N.shape[1]
    Nr, up, low, _scale = qp_rows(u1, N, lo, hi)
    flo, fup = low > -ABSENT, up < ABSENT
    if not (flo.any() or fup.any()):
        return np.zeros(r)
    # rows  N y2 - t <= up  and  -N y2 - t <= -low
    a_ub = np.vstack([np.hstack([Nr[fup], -np.ones((int(fup.sum()), 1))]),
                      np.hstack([-Nr[flo], -np.ones((int(flo.sum()), 1))])])
    b_ub = np.concatenate([up[fup], -low[flo]])
    got = min_last(a_ub, b_ub)
    if got is None or not np.isfinite(got[0]).all():
        return np.zeros(r)
    return np.asarray(got[0][:r], dtype=float)


def _basis(B: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(u1, N)`` of ``B u = b`` as :func:`~.distribution.distribute` takes them
    (:func:`~.distribution.basis_of`)."""
    u1, N = basis_of(B, b)[:2]
    return u1, N


def _reachable(B: np.ndarray, pattern: np.ndarray, N: np.ndarray | None = None) -> bool:
    """Whether some null-space direction ``N y2`` has the signs of ``pattern`` (all strict) at
    ``B``: the requirement ``s_i u_i >= 1`` is feasible on ``B u = 0`` (``N`` the null-space
    basis of a non-3-row ``B`` where the caller has it)."""
    m, n = B.shape
    lb, ub = np.full(n, -math.inf), np.full(n, math.inf)
    if m != 3:  # the compiled basis is that of a 3 x n B
        if N is None:
            N = _basis(B, np.zeros(m))[1]
        lo, hi = boxes_of(pattern.astype(float), lb, ub)
        return _admissible(np.zeros(n), N, lo, hi)
    ok, feasible, _ = _compiled(B, np.zeros(3), pattern.astype(float), lb, ub)
    return ok and feasible


def sign_patterns(robot, reference, margin: float = 1.0, lb=None, ub=None, patterns=None
                  ) -> list[SignPattern]:
    r"""Every admissible sign pattern along ``reference``, the best first.

    For each pattern ``s`` in ``{-1, +1}^n`` the requirement ``rl = margin * s`` is tested at
    every sample of the feed-forward ``B_k u = y_d'' + f`` (:func:`feed_forward`) by the exact
    feasibility test of the antibacklash rule, with the limits ``lb``/``ub``. Patterns that no
    null-space direction can reach and that the first sample's feed-forward does not meet are
    skipped (see the module text).

    Parameters
    ----------
    robot : ParallelRobot
        The robot (n drives).
    reference : Reference
        The sampled path (poses, velocities, accelerations), in the robot's task coordinates
        (a planar path for an (x, y) robot: its x and y).
    margin : float
        Margin ``r > 0`` of every requirement (N m).
    lb, ub : float or array_like, optional
        Hard torque limits (N m).
    patterns : iterable of array_like, shape (n,), optional
        The patterns to test (entries +1 or -1), each evaluated as in the whole ranking; default
        all ``2^n``.

    Returns
    -------
    list of SignPattern
        Feasible patterns by increasing drive energy of the ``"optimal"`` distribution, then the
        infeasible ones by decreasing number of feasible samples. Ties keep the pattern whose
        last drive is positive first (then the lexicographic order of the signs). The first
        entry's ``rl`` is the requirement to pass to a controller.

    Raises
    ------
    ArgumentError
        ``margin`` not a finite number > 0, limits of the wrong shape, or a pattern that is not
        n signs.
    """
    chosen = None if patterns is None else [_pattern(p, robot.n) for p in patterns]
    Bs, bs, t, period, margin, lba, uba = _prepared(robot, reference, margin, lb, ub)
    return rank(Bs, bs, t, period, margin, lba, uba, patterns=chosen)


def _pattern(p, n: int) -> tuple[float, ...]:
    """A pattern of :func:`sign_patterns`, checked: n entries, each +1 or -1."""
    a = np.asarray(p, dtype=float)
    if a.shape != (n,) or not np.all(np.abs(a) == 1.0):
        raise ArgumentError(f"patterns: expected {n} signs (+1 or -1) per pattern, got "
                            f"{np.asarray(p).tolist()!r}")
    return tuple(float(v) for v in a)


def _prepared(robot, reference, margin, lb, ub):
    """The arguments of :func:`rank` for :func:`sign_patterns` (``margin`` and limits checked)."""
    if isinstance(margin, bool) or not isinstance(margin, (int, float)) or not (
            math.isfinite(margin) and margin > 0):
        raise ArgumentError(f"margin: expected a number > 0 (N m), got {margin!r}")
    lba, uba = _limits(lb, ub, robot.n)
    Bs, bs = feed_forward(robot, reference)
    return (Bs, bs, np.asarray(reference.t, dtype=float), float(reference.period), margin, lba,
            uba)


def best_sign_pattern(robot, reference, margin: float = 1.0, lb=None, ub=None) -> SignPattern:
    r"""The first entry of :func:`sign_patterns`: the feasible pattern of least drive energy
    ``sum_k ||u_k||^2 delta`` (N^2 m^2 s), found without ranking the others.

    A pattern is dropped at the first sample where the feasibility test of the antibacklash rule
    (some ``y2`` with ``lo <= u1_k + N_k y2 <= hi``) fails; only the patterns kept at every
    sample are distributed in full. Where no pattern is feasible the whole ranking decides (the
    pattern kept at the most samples).

    Parameters
    ----------
    robot : ParallelRobot
        The robot (n drives).
    reference : Reference
        The sampled path, in the robot's task coordinates.
    margin : float
        Margin ``r > 0`` of every requirement (N m).
    lb, ub : float or array_like, optional
        Hard torque limits (N m).

    Returns
    -------
    SignPattern
        Equal to ``sign_patterns(robot, reference, margin, lb, ub)[0]``.

    Raises
    ------
    ArgumentError
        ``margin`` not a finite number > 0, or limits of the wrong shape.
    """
    Bs, bs, t, period, margin, lba, uba = _prepared(robot, reference, margin, lb, ub)
    return rank(Bs, bs, t, period, margin, lba, uba, best=True)[0]


def rank(Bs, bs, t, period: float, margin: float, lb, ub, best: bool = False,
         patterns=None) -> list[SignPattern]:
    """:func:`sign_patterns` on the feed-forward ``(Bs, bs)`` of samples at times ``t`` (s), ``lb``
    and ``ub`` arrays of n (infinite: no limit). ``best``: only the feasible patterns (the list
    starts with the same entry), each pattern dropped at its first infeasible sample; the full
    ranking where none is feasible. ``patterns``: the sign tuples to test (default all)."""
    n = Bs.shape[2]
    samples = Bs.shape[0]
    compiled = Bs.shape[1] == 3  # the compiled kernels take a 3 x n B
    redundant = n - Bs.shape[1] >= 1  # a null space to reach a pattern with (B has full rank)
    found = []
    bases: list | None = None  # (u1, N) of every sample (general path), shared by the patterns
    start = None if compiled or not redundant else _basis(Bs[0], bs[0])
    for signs in (itertools.product((-1.0, 1.0), repeat=n) if patterns is None else patterns):
        pattern = np.array(signs)
        rl = margin * pattern
        if redundant and not _reachable(Bs[0], pattern, None if start is None else start[1]):
            if compiled:
                meets = all(_compiled(Bs[0], bs[0], rl, lb, ub)[:2])
            else:
                assert start is not None  # the general path's basis at the start
                meets = _admissible(start[0], start[1], *boxes_of(rl, lb, ub))
            if not meets:
                continue
        count, first, drive, least, e, e1, ok = (_along(Bs, bs, rl, lb, ub, best) if compiled
                                                 else (0, -1, -1, 0.0, 0.0, 0.0, False))
        if ok and best and count != samples:
            continue  # dropped at its first infeasible sample
        if not ok:
            if compiled:
                count, first, drive, least, e, e1 = _along_general(Bs, bs, rl, lb, ub)
            else:
                if bases is None:
                    bases = [_basis(Bs[j], bs[j]) for j in range(samples)]
                if best and not _kept(bases, rl, lb, ub):
                    continue
                count, first, drive, least, e, e1 = _along_bases(bases, rl, lb, ub)
        feasible = count == samples
        found.append(SignPattern(
            pattern=pattern, rl=rl, feasible=feasible, feasible_samples=int(count),
            samples=samples, min_slack=0.0 if -1e-9 < least < 0.0 else float(least),
            energy=e * period,
            ratio=(e / e1) if e1 > 0 else (1.0 if e == 0 else math.inf),
            first_infeasible=None if feasible else (float(t[first]), int(drive) + 1)))

    def key(p: SignPattern):
        return (not p.feasible, p.energy if p.feasible else -p.feasible_samples,
                -p.pattern[-1], tuple(p.pattern))

    if best and not any(p.feasible for p in found):
        return rank(Bs, bs, t, period, margin, lb, ub, patterns=patterns)
    return sorted(found, key=key)


def _kept(bases, rl, lb, ub) -> bool:
    """Whether the requirement ``rl`` can be kept at every sample of ``bases`` (``(u1, N)`` each,
    :func:`_admissible`), stopping at the first where it cannot."""
    lo, hi = DriveBounds.of(rl, lb, ub, len(rl)).boxes
    return all(_admissible(u1, N, lo, hi) for u1, N in bases)


def _along_general(Bs, bs, rl, lb, ub):
    """:func:`_along` through :func:`~.distribution.distribute` (any sample the compiled basis
    does not take: near a singularity)."""
    lo, hi = boxes_of(rl, lb, ub)
    count, first, drive, least, e, e1 = 0, -1, -1, math.inf, 0.0, 0.0
    for j in range(Bs.shape[0]):
        a = distribute(Bs[j], bs[j], rl, "optimal", lb, ub)
        e += float(a.u @ a.u)
        e1 += float(a.u1 @ a.u1)
        if a.feasible:
            count += 1
        elif first < 0:
            first, drive = j, worst(a.u, lo, hi)[1]
        least = min(least, float(slack(a.u, lo, hi)[rl != 0].min(initial=math.inf)))
    return count, first, drive, least, e, e1



def _along_bases(bases, rl, lb, ub):
    """:func:`_along_general` on the bases ``(u1, N)`` of the samples (a non-3-row ``B``): the
    ``"optimal"`` rule of the general path of :func:`~.distribution.distribute` at each sample,
    the decomposition done once for every pattern."""
    bounds = DriveBounds.of(rl, lb, ub, len(rl))
    blo, bhi = bounds.boxes
    lo, hi = boxes_of(rl, lb, ub)
    count, first, drive, least, e, e1 = 0, -1, -1, math.inf, 0.0, 0.0
    for j, (u1, N) in enumerate(bases):
        u = _optimal_on(u1, N, blo, bhi)[1]
        e += float(u @ u)
        e1 += float(u1 @ u1)
        if bounds.judge(u)[0]:
            count += 1
        elif first < 0:
            first, drive = j, worst(u, lo, hi)[1]
        least = min(least, float(slack(u, lo, hi)[rl != 0].min(initial=math.inf)))
    return count, first, drive, least, e, e1
