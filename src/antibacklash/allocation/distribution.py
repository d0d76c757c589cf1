r"""Torque distribution ``B u = b`` with the antibacklash requirement (docs/design.md, section 4).

All solutions of ``B u = b`` (least-squares solutions when ``b`` is not in the range of ``B``)
are ``u = u1 + N y2`` (paper eq. (15)-(19)): ``u1`` the minimum-norm solution, ``N`` an
orthonormal null-space basis (``B N = 0``), ``y2`` free. Each drive ``i`` may carry

* an antibacklash requirement ``rl_i = s_i r_i`` (sign ``s_i``, margin ``r_i >= 0``, N m):
  drive ``i`` is satisfied when ``s_i u_i >= r_i``, i.e. ``u_i >= rl_i`` for ``rl_i > 0`` and
  ``u_i <= rl_i`` for ``rl_i < 0``; ``rl_i = 0`` means no requirement;
* hard torque limits ``lb_i <= u_i <= ub_i``.

Together they are the drive bounds, one :class:`~.bounds.DriveBounds` with one box per drive; the
*violation* of a torque vector is the worst amount (N m) by which it leaves these boxes.
:func:`distribute` is a short dispatcher: it checks the input, takes ``u1`` and ``N`` from the
compiled basis of a well-conditioned ``m x n`` system with ``n >= m`` (:mod:`._fast`, one
compiled call) or from the complete orthogonal decomposition (:func:`basis_of`), and applies the
method of :data:`METHODS`, each a function of the antibacklash rule (:mod:`.rule`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ArgumentError, InfeasibleAllocationError
from . import _fast, continuity, rule
from .bounds import DriveBounds
from .codes import MethodCode
from .decomposition import complete_orthogonal_decomposition
from .rule import FEASIBILITY_RTOL

__all__ = ["Allocation", "METHODS", "FEASIBILITY_RTOL", "distribute", "violation"]

_ON_INFEASIBLE = ("least-violation", "raise")
_FLOAT = np.dtype(float)
_LAYOUT: dict = {}  # (n, m) -> _fast.layout(n, m)
_SHAPE_3X4 = (3, 4)


@dataclass(frozen=True, eq=False)
class Allocation:
    """The result of :func:`distribute`.

    Attributes
    ----------
    u : ndarray, shape (n,)
        Drive torques (N m).
    u1 : ndarray, shape (n,)
        Minimum-norm (least-squares) solution of ``B u = b``, paper eq. (19) with ``y2 = 0``.
    N : ndarray, shape (n, n - rank)
        Orthonormal null-space basis of ``B`` (the paper's ``u2`` for one redundant drive).
    y2 : ndarray, shape (n - rank,)
        Free parameter: ``u = u1 + N y2`` (except after the clipping of the ``"paper"``
        method's Step 5, see :func:`distribute`).
    feasible : bool
        True when ``u`` meets every requirement ``rl`` and limit ``lb``/``ub`` (to
        :data:`FEASIBILITY_RTOL`) and solves ``B u = b`` (in the least-squares sense).
    violation : float
        Worst amount (N m) by which a requirement or limit is missed; 0.0 when ``feasible``.
    method : str
        The method that produced ``u``.
    rank : int
        Numerical rank of ``B``.
    residual : float
        ``||b - B u||``: ``||c2||`` of eq. (16) (0 for a consistent system) for every
        ``u = u1 + N y2``; larger only where the ``"paper"`` method clipped torques.
    """

    u: np.ndarray
    u1: np.ndarray
    N: np.ndarray
    y2: np.ndarray
    feasible: bool
    violation: float
    method: str
    rank: int
    residual: float

    @classmethod
    def of(cls, u: np.ndarray, u1: np.ndarray, N: np.ndarray, y2: np.ndarray,
           bounds: DriveBounds, method: str, rank: int, residual: float, *,
           judged: tuple[bool, float, int] | None = None) -> Allocation:
        """The allocation of the torque ``u`` on the basis ``u1``, ``N`` (``y2`` its null-space
        coordinates), judged against ``bounds`` (:meth:`~.bounds.DriveBounds.judge`: feasible
        within the tolerance, the violation 0.0 then): the one constructor of every allocation
        that does not come from a compiled call, :func:`distribute`'s general path and GPC's
        ``"qp"`` alike.

        Parameters
        ----------
        u, u1 : numpy.ndarray, shape (n,)
            N m.
        N : numpy.ndarray, shape (n, n - rank)
        y2 : numpy.ndarray, shape (n - rank,)
        bounds : DriveBounds
        method : str
        rank : int
        residual : float
            ``||b - B u||``.
        judged : (bool, float, int), optional
            ``(feasible, violation, drive)`` where the caller has it already (the paper's
            clipped Step 5: infeasible with the violation of ``U*``).

        Returns
        -------
        Allocation
        """
        feasible, viol, _ = bounds.judge(u) if judged is None else judged
        return cls(u, u1, N, y2, bool(feasible), float(viol), method, rank, float(residual))

    @classmethod
    def from_compiled(cls, out: np.ndarray, n: int, feasible: bool, violation: float,
                      residual: float, method: str, m: int = 3) -> Allocation:
        """The allocation of one compiled m x n call (:func:`._fast.solve`, ``out`` in its
        :func:`~._fast.layout` for ``n`` drives and ``m`` task coordinates, rank ``m``).

        The controllers' path, where a call costs a few microseconds, so its shape is the
        measured faster one (benchmarks/bench_allocation.py): the instance is filled without the
        frozen ``__init__`` (which costs about 1.3 us of nine ``object.__setattr__``), and
        ``u1``, ``N`` and ``y2``, which a control step rarely reads, become views into ``out``
        when first read (:meth:`__getattr__`), saving about 0.8 us of array views per call.
        They are fields like the others for every other use (``repr``, ``dataclasses.replace``,
        pickling).

        Parameters
        ----------
        out : numpy.ndarray
            The compiled call's output array (``y2``, ``u``, ``u1``, ``N`` at the offsets of
            :mod:`._fast`).
        feasible : bool
        violation : float
            N m.
        residual : float
            |B u - b|.
        method : str
            The distribution method's name.
        m : int
            Rows of ``B`` (the rank of the compiled basis).

        Returns
        -------
        Allocation
        """
        a = _new(cls)
        lay = _LAYOUT.get((n, m))
        if lay is None:
            lay = _layout(n, m)
        d = a.__dict__
        d["u"] = out[lay[1]:lay[2]]
        d["feasible"] = feasible
        d["violation"] = violation
        d["method"] = method
        d["rank"] = m
        d["residual"] = residual
        d["_out"] = out
        d["_lay"] = lay
        return a

    def __getattr__(self, name: str):
        # Called only for an attribute the instance does not hold: u1, N, y2 of an allocation
        # from the compiled path, made from its output array on first read.
        out = self.__dict__.get("_out")
        view = _LAZY.get(name)
        if out is None or view is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        value = self.__dict__[name] = view(out, self.__dict__["_lay"])
        return value

    def __getstate__(self) -> dict:
        return {f: getattr(self, f) for f in _FIELDS}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)


_new = object.__new__
_FIELDS = ("u", "u1", "N", "y2", "feasible", "violation", "method", "rank", "residual")
#: The fields an allocation of the compiled path makes from its output array when first read.
_LAZY = {"u1": lambda out, lay: out[lay[2]:lay[3]],
         "N": lambda out, lay: out[lay[3]:lay[4]].reshape(lay[2] - lay[1], lay[1]),
         "y2": lambda out, lay: out[lay[0]:lay[1]]}


def _layout(n: int, m: int = 3) -> tuple[int, ...]:
    got = _LAYOUT[n, m] = _fast.layout(n, m)
    return got


def _absent(n: int):
    """Arrays for absent ``lb``, ``ub`` and ``rl`` (those of :meth:`.DriveBounds.none`; never
    written: Numba takes writeable arrays faster than read-only ones)."""
    got = _ABSENT.get(n)
    if got is None:
        none = DriveBounds.none(n)
        got = _ABSENT[n] = (none._lb, none._ub, none._rl)
    return got


_ABSENT: dict = {}  # n -> (lb, ub, rl) of DriveBounds.none(n)


# --------------------------------------------------------------------------------------------
# Input checking
# --------------------------------------------------------------------------------------------

def _as_array(x, name: str) -> np.ndarray:
    if type(x) is np.ndarray and x.dtype is _FLOAT:
        return x
    try:
        return np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ArgumentError(f"{name}: expected an array of real numbers ({exc})") from None


def _finite(a: np.ndarray, name: str) -> np.ndarray:
    if not math.isfinite(a.sum()) and not np.isfinite(a).all():
        raise ArgumentError(f"{name}: contains NaN or infinite entries")
    return a


def _limits(lb, ub, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``lb`` and ``ub`` checked (:class:`~.bounds.DriveBounds`), as arrays of n."""
    bounds = DriveBounds.of(None, lb, ub, n)
    return bounds._lb, bounds._ub


def violation(u, rl=None, lb=None, ub=None) -> float:
    """Worst amount (N m) by which ``u`` misses a requirement ``rl`` or a limit ``lb``/``ub``.

    ``max_i max(lo_i - u_i, u_i - hi_i, 0)`` over the boxes of the drive bounds
    (:meth:`.DriveBounds.violation`).

    Parameters
    ----------
    u : array_like, shape (n,)
        Drive torques (N m).
    rl : array_like, shape (n,), or DriveBounds, optional
        As in :func:`distribute` (a :class:`~.bounds.DriveBounds` without ``lb``/``ub``).
    lb, ub : array_like, optional
        As in :func:`distribute`.

    Returns
    -------
    float
        0.0 when every bound holds exactly.
    """
    ua = _as_array(u, "u")
    if ua.ndim != 1:
        raise ArgumentError(f"u: expected a 1-D array, got shape {ua.shape}")
    return DriveBounds.of(rl, lb, ub, ua.shape[0]).violation(ua)


# --------------------------------------------------------------------------------------------
# The methods: y2 and u from u1, N and the boxes
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Problem:
    """What a method sees: the basis and the boxes (arrays of n) and the inputs they came from."""

    u1: np.ndarray
    N: np.ndarray
    rl: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    B: np.ndarray
    b: np.ndarray
    rank: int
    Q1: np.ndarray | None
    #: The drive bounds that ``rl``, ``lb``, ``ub``, ``lo`` and ``hi`` are the arrays of.
    bounds: DriveBounds
    #: The keyword options of :func:`distribute` a method may read (``u_prev``, ``unload``,
    #: ``smoothing``, ``barrier``), None where not given.
    options: dict = field(default_factory=dict)


def _min_norm(p: _Problem):
    """``u = u1`` (``y2 = 0``)."""
    return np.zeros(p.N.shape[1]), p.u1.copy(), None


def _optimal(p: _Problem):
    """The minimum-norm ``u`` in the boxes, else the least violation (:mod:`.rule`)."""
    y2, u = _optimal_on(p.u1, p.N, p.lo, p.hi)
    return y2, u, None


def _optimal_on(u1: np.ndarray, N: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """``(y2, u)`` of the ``"optimal"`` rule on a basis ``u1``, ``N`` and the boxes ``lo``/``hi``
    (arrays of n): the general path's method without the decomposition, for callers that reuse
    one basis under many boxes (:mod:`.patterns`)."""
    r = N.shape[1]
    if r == 0:
        return np.zeros(0), u1.copy()
    if r == 1:
        y = rule.optimal_y2(u1, np.ascontiguousarray(N[:, 0]), lo, hi)
        return np.array([y]), u1 + N[:, 0] * y
    y2 = rule.optimal_y2_qp(u1, N, lo, hi)
    return y2, u1 + N @ y2


def _paper(p: _Problem, literal: bool = False):
    """The paper's Steps 1-5 (:func:`~.rule.paper_steps`), one redundant drive at most."""
    r = p.N.shape[1]
    if r > 1:
        raise ArgumentError(f"method 'paper': the paper's Steps 1-5 are defined for one redundant "
                            f"drive (n - rank = 1), got n - rank = {r}; use method 'optimal'")
    nv = np.ascontiguousarray(p.N[:, 0]) if r else np.zeros(p.u1.shape[0])
    u = np.empty(p.u1.shape[0])
    y, v, at, clipped = rule.paper_steps(p.u1, nv, p.rl, p.lo, p.hi, p.lb, p.ub, u, literal)
    return np.array([y]) if r else np.zeros(0), u, ((v, at) if clipped else None)


def _paper_literal(p: _Problem):
    """The paper's Steps 1-5 as written (Step 5 checks and clips to the limits only)."""
    return _paper(p, literal=True)


def _qp(p: _Problem):
    """``min ||u||^2`` s.t. ``B u = b`` and the boxes over ``u``, by qpsolvers with DAQP."""
    import qpsolvers

    m, n = p.B.shape
    A_eq, b_eq = (p.B, p.b) if p.Q1 is None else (p.Q1 @ p.B, p.Q1 @ p.b)
    flo = np.flatnonzero(np.isfinite(p.lo))
    fhi = np.flatnonzero(np.isfinite(p.hi))
    G = h = None
    if flo.size or fhi.size:
        eye = np.eye(n)
        G = np.vstack([-eye[flo], eye[fhi]])
        h = np.concatenate([-p.lo[flo], p.hi[fhi]])
    if A_eq.shape[0] == 0:
        A_eq = b_eq = None
    x = qpsolvers.solve_qp(np.eye(n), np.zeros(n), G, h, A_eq, b_eq, solver="daqp",
                           primal_tol=1e-12)
    if x is None or not np.isfinite(x).all():  # no solution found: the least violation
        return _optimal(p)
    # The solver meets B u = b to its own tolerance; on a badly conditioned B that can leave u
    # visibly off the solution set. Its coordinates in the null space, u1 + N y2, are on it
    # exactly; a bound that this moves u across shows up honestly in the violation.
    y2 = p.N.T @ (np.asarray(x, dtype=float) - p.u1)
    return y2, p.u1 + p.N @ y2, None


#: The distribution methods by name: ``(code of the compiled path or None, function)``; the
#: code (:class:`~.codes.MethodCode`) is that of :func:`._fast.solve` (3 x n) or of
#: :func:`.continuity.solve_3x4` (3 x 4, ``"rate-qp"``, ``"barrier"``); ``"qp"`` has none.
METHODS: dict[str, tuple[MethodCode | None, Callable]] = {
    "min-norm": (MethodCode.MIN_NORM, _min_norm),
    "paper": (MethodCode.PAPER, _paper),
    "paper-literal": (MethodCode.PAPER_LITERAL, _paper_literal),
    "optimal": (MethodCode.OPTIMAL, _optimal),
    "qp": (None, _qp),
    "rate-qp": (MethodCode.RATE_QP, continuity.rate_qp),
    "barrier": (MethodCode.BARRIER, continuity.barrier),
}
#: The code of :func:`._fast.solve` of each method as the int the kernel takes, -1 for none.
_SOLVE = {name: (int(code) if code is not None and name not in continuity.FAST_3X4 else -1)
          for name, (code, _) in METHODS.items()}


# --------------------------------------------------------------------------------------------
# distribute
# --------------------------------------------------------------------------------------------

def distribute(B, b, rl=None, method: str = "optimal", lb=None, ub=None,
               on_infeasible: str = "least-violation", *, bounds: DriveBounds | None = None,
               u_prev=None, unload=None, smoothing=None, barrier=None) -> Allocation:
    r"""Distribute ``B u = b`` over the drives, keeping each drive's torque sign (antibacklash).

    Parameters
    ----------
    B : array_like, shape (m, n)
        Input matrix (``B(y)`` of ``y'' = -f + B u``, 3 x n for a planar robot).
    b : array_like, shape (m,)
        Right-hand side (``y_d'' + f`` for the feed-forward of inverse dynamics control).
    rl : array_like, shape (n,), or DriveBounds, optional
        Requirement per drive, ``rl_i = s_i r_i`` (N m): sign ``s_i`` and margin ``r_i``; drive
        ``i`` is satisfied when ``s_i u_i >= r_i``. A zero entry places no requirement. The
        paper's value is ``[-1, 1, -1, 1]``. With ``lb``/``ub`` the thin form of ``bounds``:
        ``DriveBounds(rl, lb, ub)`` is built for the call (a float array ``rl`` without limits
        goes to the compiled kernel as it is, which checks it). A
        :class:`~.bounds.DriveBounds` here is taken as ``bounds``.
    method : {"optimal", "paper", "paper-literal", "min-norm", "qp", "rate-qp", "barrier"}
        ``"min-norm"``: ``u = u1`` (the unconstrained reference; ``feasible`` tells whether it
        happens to meet ``rl``/``lb``/``ub``).

        ``"optimal"``: the minimum-norm ``u`` among all ``u1 + N y2`` meeting every requirement
        and limit. Since ``u1 ⟂ N``, ``||u||^2 = ||u1||^2 + ||y2||^2``. One redundant drive
        (``n - rank = 1``): closed form, each bounded drive gives a half-line (or interval) for
        the scalar ``y2``; intersect them and take the point nearest 0. More redundant drives:
        ``min ||y2||^2`` s.t. ``lo - u1 <= N y2 <= hi - u1`` with DAQP. No redundancy: ``u1``.
        When no ``y2`` meets everything: least violation. Drives that ``N`` cannot move
        (``N_i = 0``) keep ``u1_i`` whatever ``y2``; over the others ``y2`` minimises the worst
        violation (one redundant drive: a closed-form 1-D minimax with a unique minimiser; more:
        linear programs, a compiled dual simplex with HiGHS where it gives up,
        lexicographically, the worst violation first, then the worst of the bounds not forced
        to that level, and so on), with minimum norm among those.

        ``"paper"``: the five steps of the paper's section 2.3 for one redundant drive, with
        ``u2 = N[:, 0]``, in the *repaired* reading of Step 5 below:

        1. find the drives with ``u1(i)`` outside ``<rl_i, ub>`` (required positive) or
           ``<lb, rl_i>`` (required negative);
        2. for each, ``y2(i) = (rl(i) - u1(i)) / u2(i)``;
        3. ``U(i) = u1 + u2 y2(i)``;
        4. choose ``U*`` minimising ``||rl - U(i)||``;
        5. check ``U*`` against the bounds and apply the hard restrictions.

        Where the paper leaves a choice open, and what is done here:

        * no drive found in Step 1: ``U* = u1`` (``y2 = 0``);
        * drives with ``rl_i = 0`` carry no sign requirement and are not examined in Step 1;
          their limits ``lb``/``ub`` are checked in Step 5;
        * a drive with ``u2(i) = 0`` (up to rounding) cannot be moved and yields no candidate;
        * equal distances in Step 4 keep the lower drive index;
        * the chosen candidate still misses another bound (another drive's sign or margin, or a
          limit): Step 5's check rejects it and the next candidate in Step 4's order is checked;
          the first that meets every bound is the result (``feasible``);
        * no candidate meets every bound (or there is none): the hard restrictions of Step 5
          clip Step 4's choice ``U*`` into the torque limits ``[lb, ub]``, which a drive cannot
          exceed anyway. The result is flagged infeasible with the violation of ``U*``;
          clipping changes ``B u``, the lost part is reported in ``residual``, and ``y2`` is
          that of ``U*``. Sign requirements are not clipped: that would change the motion to
          meet a margin, which the paper does not do (it keeps ``B u = b`` exact).

        No redundancy (``n = rank``): Steps 2-4 have no candidates and Step 5 applies to
        ``u1``. More than one redundant drive is outside the paper's sequence and raises
        ``ValueError`` (use ``"optimal"``).

        Why the repaired reading equals ``"optimal"`` on every feasible problem: each candidate
        ``y2(i)`` puts drive ``i`` exactly on its bound, i.e. it is an end of that drive's
        half-line for ``y2``; a candidate that meets every bound lies in the feasible interval
        ``[a, b]`` and is the end of a half-line, so it is ``a`` or ``b``, and a violated drive
        exists only when 0 is outside ``[a, b]``, where the only violated drives' candidates in
        ``[a, b]`` are the end nearest 0: the ``"optimal"`` choice. This is structural, not a
        property of a path or a sign pattern.

        ``"paper-literal"``: Steps 1-5 as written: ``U*`` is Step 4's choice (the candidate
        nearest ``rl``), and Step 5 checks it and applies the hard restrictions, clipping into
        ``[lb, ub]`` only; a ``U*`` that misses another drive's sign or margin is returned
        flagged infeasible with its violation.

        ``"qp"``: ``min ||u||^2`` s.t. ``B u = b`` and the bounds, solved over ``u`` by
        qpsolvers with DAQP (a reference for ``"optimal"`` and a speed baseline). For a
        rank-deficient ``B`` the equality is the consistent reduced system
        ``Q_1 B u = c1`` (eq. (12)), i.e. all least-squares solutions. If the solver finds no
        solution the least-violation ``y2`` of ``"optimal"`` is used.

        ``"rate-qp"``: ``min ||u||^2 + w ||u - u_prev||^2`` over the boxes and the unload
        constraint ``s_i u_i >= s_i u_prev_i - unload`` (``w`` = ``smoothing``); the projection
        of ``y* = w N^T (u_prev - u1) / (1 + w)`` onto the feasible set (one redundant drive: a
        clamp into ``[a, b]``; more: DAQP). Where the unload constraint leaves no solution it is
        dropped, and where the boxes alone leave none, the least violation of ``"optimal"``.

        ``"barrier"``: ``min ||y2||^2 - mu sum_j log g_j`` over the slacks ``g_j > 0`` of the
        boxes (and of the unload constraint when given, with the same fallback), ``mu`` =
        ``barrier``: a point inside the feasible set that moves smoothly with ``u1``, ``N`` and
        the bounds (one redundant drive: safeguarded scalar Newton; more: damped Newton).
        See :mod:`.continuity`.
    lb, ub : float or array_like, shape (n,), optional
        Hard torque limits ``lb_i <= u_i <= ub_i`` (N m); infinite entries mean no limit.
    on_infeasible : {"least-violation", "raise"}
        What to do when the result misses a requirement or limit: return it with
        ``feasible=False`` (default) or raise
        :class:`~antibacklash.errors.InfeasibleAllocationError`.
    bounds : DriveBounds, optional
        The drive bounds (requirement, limits and their boxes), checked once when they were
        made: the controllers' form, which checks nothing of them per call. Not with ``rl``,
        ``lb``, ``ub``.
    u_prev : array_like, shape (n,), optional
        The previous torque (N m), read by ``"rate-qp"`` (its target) and ``"barrier"`` (the
        Newton start); the controllers pass the torque they applied last.
    unload : float, optional
        ``"rate-qp"``, ``"barrier"``: the largest step (N m per call, >= 0) of a drive with a
        requirement toward its bound from ``u_prev`` (a constraint, dropped where infeasible).
    smoothing : float, optional
        ``"rate-qp"``: the weight ``w >= 0`` of ``||u - u_prev||^2`` (default
        :data:`.continuity.DEFAULT_SMOOTHING`).
    barrier : float, optional
        ``"barrier"``: the barrier parameter ``mu > 0`` (N m^2, default
        :data:`.continuity.DEFAULT_BARRIER`).

    Returns
    -------
    Allocation
        ``u``, ``u1``, ``N``, ``y2``, ``feasible``, ``violation``, ``method``, ``rank``,
        ``residual``. ``u`` never contains NaN.

    Raises
    ------
    ArgumentError
        A ``ValueError``: malformed input (shapes, NaN or infinite entries, unknown method),
        and ``method="paper"`` with more than one redundant drive; malformed ``rl``, ``lb``,
        ``ub`` (``lb > ub``) as its subclass :class:`~antibacklash.errors.BoundsError`.
    InfeasibleAllocationError
        With ``on_infeasible="raise"``, when the result misses a requirement or limit.

    Notes
    -----
    An inconsistent ``b`` (rank-deficient ``B`` and ``b`` outside its range) is distributed over
    the least-squares solutions ``u1 + N y2``; their common residual ``||c2||`` is reported.

    Cost per call: a ``3 x 4`` ``B`` not close to rank deficiency (the default robot's) takes
    one compiled call of :mod:`._fast` for ``"optimal"``, ``"paper"`` and ``"min-norm"``, a few
    microseconds (``benchmarks/bench_allocation.py``). Everything else goes through the general
    path: the complete orthogonal decomposition, then the same rule (tens of microseconds, also
    where ``n - rank > 1`` and no ``y2`` meets every bound).
    """
    try:
        code = _SOLVE[method]
    except (KeyError, TypeError):
        raise ArgumentError(f"method: expected one of {', '.join(map(repr, METHODS))}, got "
                            f"{method!r}") from None
    if on_infeasible not in _ON_INFEASIBLE:
        raise ArgumentError(f"on_infeasible: expected one of "
                            f"{', '.join(map(repr, _ON_INFEASIBLE))}, got {on_infeasible!r}")
    Ba = B if type(B) is np.ndarray and B.dtype is _FLOAT else _as_array(B, "B")
    if Ba.ndim == 2 and not Ba.flags.c_contiguous:  # a view (B[:, :4]): the kernels' one layout
        Ba = np.ascontiguousarray(Ba)  # (the same numbers; no second compilation, ~10 s)
    ba = b if type(b) is np.ndarray and b.dtype is _FLOAT else _as_array(b, "b")
    shape = Ba.shape
    if len(shape) != 2 or shape[0] < 1 or shape[1] < 1:
        raise ArgumentError(f"B: expected a non-empty 2-D array (m x n), got shape {shape}")
    m, n = shape
    if ba.shape != (m,):
        raise ArgumentError(f"b: expected shape ({m},) to match B with {m} rows, got shape "
                            f"{ba.shape}")
    if bounds is None and type(rl) is DriveBounds:
        bounds, rl = rl, None
    if bounds is not None:  # the drive bounds, checked when they were made
        if type(bounds) is not DriveBounds or rl is not None or lb is not None or ub is not None:
            bounds = _given(bounds, rl, lb, ub)
        if bounds._n != n:
            raise ArgumentError(f"bounds: expected the bounds of {n} drives to match B with {n} "
                                f"columns, got {bounds._n}")
    elif lb is None and ub is None and type(rl) is np.ndarray and rl.dtype is _FLOAT and \
            rl.shape == (n,):
        pass  # the thin form's common case: the kernel checks rl (the general path builds them)
    else:
        bounds = DriveBounds.of(rl, lb, ub, n)
    if bounds is None:
        rla = rl
        lba, uba, _ = _ABSENT.get(n) or _absent(n)
    else:
        rla, lba, uba = bounds._rl, bounds._lb, bounds._ub

    if u_prev is None and unload is None and smoothing is None and barrier is None:
        options = _NO_OPTIONS
    else:
        options = _options(n, u_prev, unload, smoothing, barrier)
    if code >= 0:  # a method of the rule: the compiled m x n path
        if n >= m:
            out, ok, feasible, viol, at, residual = _fast.solve(Ba, ba, rla, lba, uba, code)
            if ok:  # the compiled basis applied (rank m, so n - m redundant drives)
                if not feasible and n - m >= 2 and code == _fast.OPTIMAL:  # least violation
                    feasible, viol, at = _optimal_qp_into(out, n, m)
                if not feasible and on_infeasible == "raise":
                    raise _infeasible(method, viol, at)
                return Allocation.from_compiled(out, n, feasible, viol, residual, method, m)
    elif shape == _SHAPE_3X4 and method in continuity.FAST_3X4:  # the compiled 3 x 4 path
        fast = continuity.FAST_3X4[method]
        prev = options["u_prev"]
        mu, w = continuity.parameters(fast, options)
        out, ok, feasible, viol, at, residual = continuity.solve_3x4(
            Ba, ba, rla, lba, uba, _absent(n)[2] if prev is None else prev, prev is not None,
            -1.0 if options["unload"] is None else options["unload"], fast, mu, w)
        if ok:
            if not feasible and on_infeasible == "raise":
                raise _infeasible(method, viol, at)
            return Allocation.from_compiled(out, 4, feasible, viol, residual, method)
    if bounds is None:
        _finite(Ba, "B")
        _finite(ba, "b")
        bounds = _requirement_only(rla, n)
    return _general(Ba, ba, bounds, method, on_infeasible, options=options)


def _requirement_only(rl: np.ndarray, n: int) -> DriveBounds:
    """``DriveBounds(rl)`` for the thin form's float array ``rl`` without limits, made once per
    value (the bounds are immutable, so the calls of the general path share them)."""
    key = rl.tobytes()
    got = _THIN.get(key)
    if got is None:
        got = DriveBounds(rl, n=n)  # checks rl (names a non-finite entry)
        if len(_THIN) >= 64:
            _THIN.clear()
        _THIN[key] = got
    return got


_THIN: dict[bytes, DriveBounds] = {}


def _given(bounds, rl, lb, ub) -> DriveBounds:
    """``bounds=`` checked: a :class:`~.bounds.DriveBounds`, without ``rl``/``lb``/``ub``."""
    if not isinstance(bounds, DriveBounds):
        raise ArgumentError(f"bounds: expected a DriveBounds, got {type(bounds).__name__}")
    if rl is not None or lb is not None or ub is not None:
        raise ArgumentError("bounds: give a DriveBounds or rl, lb, ub, not both")
    return bounds


_NO_OPTIONS: dict[str, Any] = {"u_prev": None, "unload": None, "smoothing": None, "barrier": None}


def _options(n: int, u_prev, unload, smoothing, barrier) -> dict:
    """The checked keyword options of :func:`distribute` (None where not given)."""
    if u_prev is None and unload is None and smoothing is None and barrier is None:
        return _NO_OPTIONS
    out: dict[str, Any] = dict(_NO_OPTIONS)
    if u_prev is not None:
        a = _finite(_as_array(u_prev, "u_prev"), "u_prev")
        if a.shape != (n,):
            raise ArgumentError(f"u_prev: expected shape ({n},) (one torque per drive), got "
                                f"shape {a.shape}")
        out["u_prev"] = np.ascontiguousarray(a)
    for key, value, ok, what in (("unload", unload, lambda v: v >= 0, ">= 0 N m"),
                                 ("smoothing", smoothing, lambda v: v >= 0, ">= 0"),
                                 ("barrier", barrier, lambda v: v > 0, "> 0 N m^2")):
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                             np.integer)):
            raise ArgumentError(f"{key}: expected a number {what}, got {value!r}")
        v = float(value)
        if not (math.isfinite(v) and ok(v)):
            raise ArgumentError(f"{key}: expected a finite number {what}, got {value!r}")
        out[key] = v
    return out


def _optimal_qp_into(out: np.ndarray, n: int, m: int = 3) -> tuple[bool, float, int]:
    """The ``"optimal"`` rule for ``r >= 2`` on a compiled basis (``out`` in the layout of
    :func:`._fast.layout` for ``n`` drives and ``m`` rows): ``y2`` of
    :func:`~.rule.optimal_y2_qp` and ``u = u1 + N y2`` written into ``out``; returns
    ``(feasible, violation, drive)``."""
    lay = _LAYOUT.get((n, m))
    y0, iu, iu1, inv, ilo, ihi, size = _layout(n, m) if lay is None else lay
    u1, lo, hi = out[iu1:inv], out[ilo:ihi], out[ihi:size]
    N = out[inv:ilo].reshape(n, iu)
    y2 = rule.optimal_y2_qp(u1, N, lo, hi)
    out[y0:iu] = y2
    u = out[iu:iu1]
    np.add(u1, N @ y2, out=u)
    viol, at = rule.worst(u, lo, hi)
    feasible = viol <= rule.tolerance(u)
    return feasible, (0.0 if feasible else viol), at


def basis_of(Ba: np.ndarray, ba: np.ndarray, closed_form: bool = True):
    """``(u1, N, rank, residual, Q1)`` of ``B u = b`` as :func:`distribute` takes them: the
    compiled basis of a well-conditioned ``m x n`` ``B`` with ``n >= m`` (:func:`._fast.basis`,
    ``closed_form``), else the complete orthogonal decomposition (``Q1``: the first ``rank`` rows
    of its ``Q`` where ``B`` is rank deficient, else None; ``residual`` ``||c2||``)."""
    m, n = Ba.shape
    ok, u1, N = (_fast.basis(Ba, ba) if closed_form and n >= m else (False, None, None))
    if ok:
        assert u1 is not None and N is not None  # the compiled basis gives both when ok
        return u1, N, m, 0.0, None
    cod = complete_orthogonal_decomposition(Ba)
    u1, residual = cod.solve(ba)
    rank = cod.rank
    return u1, cod.N, rank, residual, (None if rank == m else cod.Q[:rank])


def _general(Ba, ba, bounds: DriveBounds, method: str, on_infeasible: str, *,
             closed_form: bool = True, options: dict | None = None) -> Allocation:
    """The general path of :func:`distribute` (checked arrays and bounds): ``u1`` and ``N`` from
    the compiled basis of a well-conditioned m x n ``B`` (``closed_form``) or the complete
    orthogonal decomposition, then the method of :data:`METHODS`."""
    m, n = Ba.shape
    solve = METHODS[method][1]
    _finite(Ba, "B")
    _finite(ba, "b")
    u1, N, rank, residual, Q1 = basis_of(Ba, ba, closed_form)
    problem = _Problem(u1=u1, N=N, rl=bounds._rl, lb=bounds._lb, ub=bounds._ub, lo=bounds._lo,
                       hi=bounds._hi, B=Ba, b=ba, rank=rank, Q1=Q1, bounds=bounds,
                       options=_NO_OPTIONS if options is None else options)
    y2, u, clipped = solve(problem)
    judged = None
    if clipped is not None:  # the paper's Step 5 cut U* back into the limits
        judged = (False, clipped[0], clipped[1])
        residual = float(np.linalg.norm(ba - Ba @ u))
    else:
        judged = bounds.judge(u)
    if not judged[0] and on_infeasible == "raise":
        raise _infeasible(method, judged[1], judged[2])
    return Allocation.of(u, u1, N, y2, bounds, method, rank, residual, judged=judged)


def _infeasible(method: str, viol: float, at: int) -> InfeasibleAllocationError:
    return InfeasibleAllocationError(
        f"method {method!r}: no torque vector meets every requirement and limit; worst violation "
        f"{viol:.6g} N m at drive {at + 1}")
