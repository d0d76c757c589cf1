r"""Whether a box of platform accelerations lies in the zonotope of feasible forces, and its margin
(docs/design.md, section 13).

With the drive boxes ``lo_i <= u_i <= hi_i`` of a sign pattern (the requirement ``rl_i = s_i r``
and the torque limits, :class:`~antibacklash.allocation.DriveBounds`), the platform forces a
distribution can produce at a pose are the zonotope (paper eq. (1): ``y'' = B u - f``)

.. math:: Z = \{ B u : lo \le u \le hi \} = \{ b : n_S^T b \le h^+_S,\ -n_S^T b \le h^-_S \},

one pair of facets per (m - 1)-subset ``S`` of the columns of ``B`` whose generalised cross
product ``n_S`` (the cofactors of the m x (m - 1) matrix ``B_S``) is not zero, with the support
values ``h^\pm_S = \sum_i max(\pm w_i lo_i, \pm w_i hi_i)``, ``w_i = n_S^T B_i``
(:func:`antibacklash.timing.forces.zonotope` writes the same facets). An acceleration ``y''``
needs the force ``b = y'' + f``. The required box ``|y''_j| <= d_j`` (:func:`required_box`, m/s^2
and rad/s^2) scaled by ``s >= 0`` lies in ``Z`` iff its ``2^m`` vertices do, i.e. iff for every
facet ``n^T f + s |n|^T d <= h``; the largest such scale is

.. math:: s^* = \min_{S, \pm} \frac{h^\pm_S \mp n_S^T f}{|n_S|^T d}.

``s^* >= 1``: the asked box fits (the pose is in the backlash-free workspace at that
acceleration); ``0 <= s^* < 1``: only the box scaled by ``s^*``; ``s^* < 0``: not even ``y'' = 0``
(``f`` lies outside ``Z``). The scale is homogeneous: ``s^*(k d) = s^*(d) / k`` for any ``k > 0``
(with or without gravity and velocity terms: the box is scaled about ``f``). The test is exact
(no sampling of directions): a box is inside a convex set iff its vertices are.

The limiting drive is the one whose bound moves the limiting facet most: on the facet ``S`` the
drives outside ``S`` sit at a bound (``hi_i`` where ``\pm w_i > 0``), and moving drive i's bound by
``delta`` (N m) moves the facet by ``|w_i| delta``, so the margin grows fastest, by
``|w_i| / (|n_S|^T d)`` per N m, for the drive with the largest ``|w_i|``. Its bound is named
``"ub"`` or ``"lb"`` (a torque limit) or ``"rl"`` (its sign requirement, :data:`BOUND_NAMES`).

A velocity bound ``|y'_j| <= v_j`` enters through ``f(y, y')`` (Coriolis and centripetal terms,
quadratic in ``y'``: ``f(y, -y') = f(y, y')``): the margin is the worst over the corners of the
velocity box (``2^(k-1)`` distinct ones for ``k`` non-zero bounds). A quadratic form can be
largest inside a box along a direction where it is concave, so this is the worst case over the
corners, the extreme speeds, not a bound over every velocity of the box.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..allocation import DriveBounds
from ..errors import ArgumentError
from ..timing.forces import PARALLEL_RTOL

__all__ = ["BOUND_NAMES", "Margin", "all_patterns", "evaluate", "facet_normals", "margin",
           "pattern_boxes", "required_box", "velocity_corners"]

#: The bound a limiting drive sits at, by code: 1 its upper torque limit ``ub``, -1 its lower
#: torque limit ``lb``, 0 its sign requirement ``rl`` (``u_i >= rl_i`` for ``rl_i > 0``,
#: ``u_i <= rl_i`` for ``rl_i < 0``).
BOUND_NAMES = {1: "ub", -1: "lb", 0: "rl"}


def _number(value, name: str, *, positive: bool) -> float:
    if isinstance(value, bool):
        value = None
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (math.isfinite(x) and (x > 0 if positive else x >= 0)):
        want = "a finite number > 0" if positive else "a finite number >= 0"
        raise ArgumentError(f"{name}: expected {want}, got {value!r}")
    return x


def required_box(robot, accel: float, angular: float | None = None) -> np.ndarray:
    r"""The half widths ``d`` of the required acceleration box ``|y''_j| <= d_j``.

    ``d_j = a`` for a position coordinate (m/s^2) and ``d_j = alpha`` for an angle (rad/s^2;
    0, i.e. ``psi'' = 0`` allowed only, by default).

    Parameters
    ----------
    robot : ParallelRobot
        The robot (its ``task``).
    accel : float
        ``a > 0``, m/s^2.
    angular : float, optional
        ``alpha >= 0``, rad/s^2 (default 0).

    Returns
    -------
    numpy.ndarray, shape (m,)
        ``d``, m/s^2 and rad/s^2.

    Raises
    ------
    ArgumentError
        ``accel`` not > 0 or ``angular`` not >= 0 (or not finite).
    """
    a = _number(accel, "accel", positive=True)
    alpha = 0.0 if angular is None else _number(angular, "angular", positive=False)
    return np.array([a if c.kind == "position" else alpha for c in robot.task], dtype=float)


def velocity_corners(robot, velocity=None) -> np.ndarray:
    r"""The corners of the velocity box ``|y'_j| <= v_j`` that give distinct ``f(y, y')``.

    ``f`` is quadratic in ``y'`` (``f(y, -y') = f(y, y')``), so of each pair of opposite corners
    one is kept: the first non-zero bound positive. Zero velocity (one row of zeros) by default.

    Parameters
    ----------
    robot : ParallelRobot
    velocity : float or array_like, shape (m,), optional
        ``v`` (m/s, rad/s), >= 0; a scalar for every coordinate.

    Returns
    -------
    numpy.ndarray, shape (C, m)
        The corners, ``C = 2^(k - 1)`` for ``k >= 1`` non-zero bounds.

    Raises
    ------
    ArgumentError
        A bound < 0, not finite, or of another shape.
    """
    m = robot.m
    if velocity is None:
        return np.zeros((1, m))
    try:
        v = np.broadcast_to(np.asarray(velocity, dtype=float), (m,)).copy()
    except (TypeError, ValueError):
        raise ArgumentError(f"velocity: expected a bound >= 0 (m/s, rad/s) or {m} of them, "
                            f"got {velocity!r}") from None
    if not np.all(np.isfinite(v) & (v >= 0)):
        raise ArgumentError(f"velocity: expected bounds >= 0 (m/s, rad/s), got {velocity!r}")
    free = np.flatnonzero(v > 0)
    if free.size == 0:
        return np.zeros((1, m))
    signs = np.array([(1.0, *s) for s in itertools.product((1.0, -1.0), repeat=free.size - 1)])
    corners = np.zeros((len(signs), m))
    corners[:, free] = signs * v[free]
    return corners


def all_patterns(n: int) -> np.ndarray:
    """Every sign pattern of n drives, ``(2^n, n)`` of +-1: ``[+1, ..., +1]`` first, in the order
    of :func:`itertools.product` over ``(+1, -1)``.

    Parameters
    ----------
    n : int

    Returns
    -------
    numpy.ndarray, shape (2^n, n)
    """
    return np.array(list(itertools.product((1.0, -1.0), repeat=n))).reshape(-1, n)


def pattern_boxes(patterns, lo, hi, requirement: float = 1.0):
    r"""The drive boxes of each pattern ``s`` with the requirement ``rl = r s`` and the limits.

    ``lo_i = max(lb_i, rl_i)`` where ``rl_i > 0``, ``hi_i = min(ub_i, rl_i)`` where ``rl_i < 0``
    (:class:`~antibacklash.allocation.DriveBounds`); a row of ``patterns`` may hold 0 (no
    requirement) and may already be an ``rl`` (then ``requirement`` 1).

    Parameters
    ----------
    patterns : array_like, shape (k, n)
        Signs (or requirements ``rl / r``).
    lo, hi : float or array_like, shape (n,)
        Finite torque limits ``lb``, ``ub`` (N m).
    requirement : float
        The margin ``r > 0`` (N m).

    Returns
    -------
    tuple of numpy.ndarray, each (k, n)
        ``rl``, the boxes ``box_lo``, ``box_hi`` (N m; ``box_lo > box_hi``: the pattern is
        impossible within the limits) and the codes (:data:`BOUND_NAMES`) of their ends
        ``lo_code``, ``hi_code``.
    """
    s = np.atleast_2d(np.asarray(patterns, dtype=float))
    rl = requirement * s
    lb = np.broadcast_to(np.asarray(lo, dtype=float), s.shape[-1:])
    ub = np.broadcast_to(np.asarray(hi, dtype=float), s.shape[-1:])
    box_lo = np.where(rl > 0, np.maximum(lb, rl), lb)
    box_hi = np.where(rl < 0, np.minimum(ub, rl), ub)
    lo_code = np.where((rl > 0) & (rl > lb), 0, -1).astype(np.int8)
    hi_code = np.where((rl < 0) & (rl < ub), 0, 1).astype(np.int8)
    return rl, box_lo, box_hi, lo_code, hi_code


def facet_normals(B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""The facet normals ``n_S`` of the zonotopes of ``B``, one per (m - 1)-subset ``S`` of its
    columns: ``(n_S)_j = (-1)^j det(B_S without row j)`` (orthogonal to every column in ``S``).

    Parameters
    ----------
    B : numpy.ndarray, shape (P, m, n)
        ``B`` at P poses.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``subsets`` (K, m - 1) of column indices and ``N`` (P, K, m), zero where the columns
        of ``S`` are (numerically) dependent: their norm at most :data:`PARALLEL_RTOL
        <antibacklash.timing.forces.PARALLEL_RTOL>` times the product of the columns' norms.
    """
    P, m, n = B.shape
    subsets = np.array(list(itertools.combinations(range(n), m - 1)), dtype=np.intp)
    subsets = subsets.reshape(-1, m - 1)
    A = np.moveaxis(B[:, :, subsets], 2, 1)           # (P, K, m, m - 1)
    N = np.empty((P, len(subsets), m))
    rows = np.arange(m)
    for j in range(m):
        N[:, :, j] = (-1.0) ** j * _det(A[:, :, rows != j, :])
    scale = np.prod(np.linalg.norm(B, axis=1)[:, subsets], axis=2)   # (P, K)
    with np.errstate(invalid="ignore"):
        dependent = ~(np.linalg.norm(N, axis=2) > PARALLEL_RTOL * scale) | ~(scale > 0)
    N[dependent] = 0.0
    return subsets, N


def _det(a: np.ndarray) -> np.ndarray:
    """Determinants of a stack of k x k matrices (``(..., k, k)``), written out for k <= 3
    (LAPACK's LU per 2 x 2 matrix costs far more than the products)."""
    k = a.shape[-1]
    if k == 1:
        return a[..., 0, 0]
    if k == 2:
        return a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    if k == 3:
        return (a[..., 0, 0] * (a[..., 1, 1] * a[..., 2, 2] - a[..., 1, 2] * a[..., 2, 1])
                - a[..., 0, 1] * (a[..., 1, 0] * a[..., 2, 2] - a[..., 1, 2] * a[..., 2, 0])
                + a[..., 0, 2] * (a[..., 1, 0] * a[..., 2, 1] - a[..., 1, 1] * a[..., 2, 0]))
    return np.linalg.det(a)


@dataclass(frozen=True)
class Evaluation:
    """What :func:`evaluate` finds at P poses (arrays of P).

    ``margin`` ``s^*`` (-inf where no pattern is possible within the limits, +inf where no facet
    limits the box); ``pattern`` the index of the pattern used; ``drive`` the limiting drive
    (from 0; -1 where none); ``bound`` its bound's code (:data:`BOUND_NAMES`); ``facet`` the
    index of the limiting subset (-1 where none); ``side`` +1 or -1 (the facet ``+-n_S``);
    ``corner`` the index of the worst velocity corner; ``normals`` (P, m) the limiting facet's
    unit outward normal.
    """

    margin: np.ndarray
    pattern: np.ndarray
    drive: np.ndarray
    bound: np.ndarray
    facet: np.ndarray
    side: np.ndarray
    corner: np.ndarray
    normals: np.ndarray


def _ratio(slack: np.ndarray, den: np.ndarray) -> np.ndarray:
    """``slack / den``, with ``den = 0`` (the facet parallel to the box: a zero normal, or one
    along coordinates the box does not extend in) as +inf where ``slack >= 0``, else -inf."""
    with np.errstate(divide="ignore", invalid="ignore"):
        r = slack / den
    zero = den <= 0.0
    if np.any(zero):
        r = np.where(zero, np.where(slack >= 0.0, np.inf, -np.inf), r)
    return r


def evaluate(B, F, d, box_lo, box_hi, lo_code, hi_code, *, chunk_bytes: float = 64e6) -> Evaluation:
    r"""The margin :math:`s^*` (module text) at P poses, the best of k patterns at each.

    Parameters
    ----------
    B : numpy.ndarray, shape (P, m, n)
    F : numpy.ndarray, shape (P, C, m)
        ``f`` at each pose for each velocity corner (m/s^2, rad/s^2).
    d : numpy.ndarray, shape (m,)
        The box's half widths (m/s^2, rad/s^2).
    box_lo, box_hi : numpy.ndarray, shape (k, n)
        The drive boxes of the patterns (N m), from :func:`pattern_boxes`.
    lo_code, hi_code : numpy.ndarray, shape (k, n)
        The codes of their ends (:data:`BOUND_NAMES`).
    chunk_bytes : float
        Working memory per chunk of poses.

    Returns
    -------
    Evaluation
    """
    B = np.asarray(B, dtype=float)
    F = np.asarray(F, dtype=float)
    P, m, n = B.shape
    C = F.shape[1]
    k = box_lo.shape[0]
    K = math.comb(n, m - 1)
    step = max(1, int(chunk_bytes // (8 * K * max(k, 2 * C) * 4)))
    out = {name: np.empty(P, dtype=t) for name, t in
           (("margin", float), ("pattern", np.intp), ("drive", np.intp), ("bound", np.int8),
            ("facet", np.intp), ("side", np.int8), ("corner", np.intp))}
    normals = np.zeros((P, m))
    empty = np.any(box_lo > box_hi, axis=1)                       # impossible patterns
    centre, half = 0.5 * (box_lo + box_hi), 0.5 * (box_hi - box_lo)
    absd = np.abs(np.asarray(d, dtype=float))
    for a in range(0, P, step):
        b = min(P, a + step)
        _, N = facet_normals(B[a:b])                              # (p, K, m)
        W = np.einsum("pkm,pmn->pkn", N, B[a:b])                  # w_i = n_S . B_i
        aW = np.abs(W)
        sc, sr = W @ centre.T, aW @ half.T                        # (p, K, k)
        den = np.abs(N) @ absd                                    # (p, K)
        nf = np.einsum("pkm,pcm->pck", N, F[a:b])                 # (p, C, K)
        best = np.full((b - a, k), np.inf)
        for c in range(C):
            up = _ratio(sc + sr - nf[:, c, :, None], den[:, :, None])
            down = _ratio(-sc + sr + nf[:, c, :, None], den[:, :, None])
            best = np.minimum(best, np.minimum(up.min(axis=1), down.min(axis=1)))
        best[:, empty] = -np.inf
        pat = np.argmax(best, axis=1)                             # the best pattern (first)
        p_idx = np.arange(b - a)
        cs, rs = centre[pat], half[pat]                           # (p, n)
        hc = np.einsum("pkn,pn->pk", W, cs)
        hr = np.einsum("pkn,pn->pk", aW, rs)
        ratios = np.stack([_ratio(hc[:, None] + hr[:, None] - nf, den[:, None]),
                           _ratio(-hc[:, None] + hr[:, None] + nf, den[:, None])], axis=-1)
        flat = ratios.reshape(b - a, -1).argmin(axis=1)           # (C, K, 2) raveled
        corner, facet, side = np.unravel_index(flat, (C, K, 2))
        sign = np.where(side == 0, 1.0, -1.0)
        wk = W[p_idx, facet] * sign[:, None]                      # (p, n)
        drive = np.argmax(np.abs(wk), axis=1)
        upper = wk[p_idx, drive] > 0
        code = np.where(upper, hi_code[pat, drive], lo_code[pat, drive])
        value = best[p_idx, pat]
        none = ~np.isfinite(value)
        nk = N[p_idx, facet] * sign[:, None]
        size = np.linalg.norm(nk, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            normals[a:b] = np.where(size[:, None] > 0, nk / size[:, None], 0.0)
        out["margin"][a:b] = value
        out["pattern"][a:b] = pat
        out["drive"][a:b] = np.where(none, -1, drive)
        out["bound"][a:b] = np.where(none, 0, code)
        out["facet"][a:b] = np.where(none, -1, facet)
        out["side"][a:b] = np.where(side == 0, 1, -1)
        out["corner"][a:b] = corner
    return Evaluation(normals=normals, **out)


def _limits_of(robot, lo, hi, rl):
    """The checked patterns and boxes: the given ``rl`` alone, or every pattern with ``r``."""
    n = robot.n
    limits = DriveBounds(None, lo, hi, n=n)
    limits.check_boxes(finite=True, purpose="the backlash-free workspace")
    if rl is not None:
        bounds = DriveBounds(rl, lo, hi, n=n)
        bounds.check_boxes(finite=True, purpose="the backlash-free workspace")
        return pattern_boxes(bounds.rl[None], limits.lb, limits.ub, 1.0)
    return None


@dataclass(frozen=True)
class Margin:
    """The margin of a required acceleration box at one pose (:func:`margin`).

    Attributes
    ----------
    value : float
        ``s^*`` (-): the box scaled by it still fits; >= 1: the asked box fits; < 0: not even
        ``y'' = 0``; -inf where no pattern is possible within the limits.
    drive : int
        The limiting drive, from 0 (-1 where none limits).
    bound : str
        Its bound: ``"ub"``, ``"lb"`` (torque limits) or ``"rl"`` (its sign requirement).
    pattern : numpy.ndarray, shape (n,)
        The sign pattern used (+-1, 0 where a drive has no requirement).
    rl : numpy.ndarray, shape (n,)
        The requirement used, N m.
    facet : tuple of int
        The drives (from 0) whose columns of ``B`` span the limiting facet.
    normal : numpy.ndarray, shape (m,)
        Its unit outward normal in force space.
    velocity : numpy.ndarray, shape (m,)
        The worst velocity corner, m/s and rad/s.
    """

    value: float
    drive: int
    bound: str
    pattern: np.ndarray
    rl: np.ndarray
    facet: tuple[int, ...]
    normal: np.ndarray
    velocity: np.ndarray

    @property
    def fits(self) -> bool:
        """Whether the asked box fits (``value >= 1``)."""
        return bool(self.value >= 1.0)


def margin(robot, pose, box, *, lo, hi, rl=None, velocity=None,
           requirement: float = 1.0) -> Margin:
    r"""The largest scale ``s^*`` of the acceleration box ``|y''_j| <= s d_j`` whose vertices all
    have a sign-keeping distribution within the limits at ``pose`` (module text):

    .. math:: s^* = \min_{S, \pm} (h^\pm_S \mp n_S^T f) / (|n_S|^T d),

    the best over every pattern ``s`` (``rl = r s``) when ``rl`` is None, else for ``rl``.

    Parameters
    ----------
    robot : ParallelRobot
        Any robot of the interface (m = 2 .. 6).
    pose : array_like, shape (m,)
        m and rad.
    box : array_like, shape (m,)
        Half widths ``d`` of the box (m/s^2, rad/s^2; :func:`required_box`).
    lo, hi : float or array_like, shape (n,)
        Finite torque limits ``lb <= u <= ub`` (N m).
    rl : array_like, shape (n,), optional
        The requirement ``rl_i = s_i r_i`` (N m); default: the best pattern with ``requirement``.
    velocity : float or array_like, shape (m,), optional
        Velocity bound ``|y'_j| <= v_j`` (m/s, rad/s): the worst over its corners
        (:func:`velocity_corners`); zero velocity by default.
    requirement : float
        ``r > 0`` of every pattern when ``rl`` is None (N m).

    Returns
    -------
    Margin

    Raises
    ------
    ArgumentError
        A box of another shape or with a negative or non-finite half width, a bad velocity.
    BoundsError
        Limits that are not finite, or an ``rl`` beyond them.
    UnreachablePoseError
        Where the robot does not reach.
    """
    d = _box(robot, box)
    corners = velocity_corners(robot, velocity)
    rl_, box_lo, box_hi, lo_code, hi_code = _patterns(robot, lo, hi, rl, requirement)
    pose = np.asarray(pose, dtype=float)
    robot.check_reach(pose)
    F = np.empty((1, len(corners), robot.m))
    B = None
    for c, v in enumerate(corners):
        f, B = robot.dynamics(pose, v)
        F[0, c] = f
    assert B is not None
    ev = evaluate(np.asarray(B, dtype=float)[None], F, d, box_lo, box_hi, lo_code, hi_code)
    p, k = int(ev.pattern[0]), int(ev.facet[0])
    facet = (() if k < 0 else
             tuple(int(i) for i in list(itertools.combinations(range(robot.n), robot.m - 1))[k]))
    return Margin(value=float(ev.margin[0]), drive=int(ev.drive[0]),
                  bound=BOUND_NAMES[int(ev.bound[0])], pattern=np.sign(rl_[p]), rl=rl_[p].copy(),
                  facet=facet, normal=ev.normals[0].copy(), velocity=corners[ev.corner[0]].copy())


def _box(robot, box) -> np.ndarray:
    try:
        d = np.asarray(box, dtype=float)
    except (TypeError, ValueError):
        d = np.array([np.nan])
    if d.shape != (robot.m,) or not np.all(np.isfinite(d) & (d >= 0)) or not np.any(d > 0):
        raise ArgumentError(f"box: expected {robot.m} half widths >= 0, not all 0 (m/s^2, "
                            f"rad/s^2; required_box), got {box!r}")
    return d


def _patterns(robot, lo, hi, rl, requirement: float):
    """``pattern_boxes`` of the given ``rl`` or of every pattern with ``requirement``."""
    given = _limits_of(robot, lo, hi, rl)
    if given is not None:
        return given
    r = _number(requirement, "requirement", positive=True)
    limits = DriveBounds(None, lo, hi, n=robot.n)
    return pattern_boxes(all_patterns(robot.n), limits.lb, limits.ub, r)
