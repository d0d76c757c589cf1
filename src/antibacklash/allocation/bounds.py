r"""The drive bounds as one value: requirement, limits, their boxes (docs/design.md, section 4).

Each drive ``i`` may carry an antibacklash requirement ``rl_i = s_i r_i`` (N m; satisfied when
``s_i u_i >= r_i``, ``rl_i = 0`` for none) and hard limits ``lb_i <= u_i <= ub_i`` (N m,
infinite where absent). :class:`DriveBounds` holds the three, checked once, at construction,
and what follows from them:

* the boxes ``lo_i <= u_i <= hi_i`` (:func:`.rule.boxes_into`: ``lo_i = max(lb_i, rl_i)`` where
  ``rl_i > 0``, ``hi_i = min(ub_i, rl_i)`` where ``rl_i < 0``);
* how a torque sits in them: its worst violation, its slack per drive, the feasibility
  tolerance (:mod:`.rule`);
* the unload rule: with the previous torque ``u_prev`` and an unload rate ``rho`` (N m/s) over
  a period ``delta`` (s), a drive with a requirement may move toward its bound by at most
  ``rho delta`` per period,

  .. math:: s_i u_i \ge \max(r_i,\ s_i u_{prev,i} - \rho \delta),

  the tightened requirement and boxes of :meth:`DriveBounds.unloaded` (one compiled kernel,
  :func:`unload_into`, which the continuous distributions of :mod:`.continuity` call too).

Every error is a :class:`~antibacklash.errors.BoundsError` naming the entry and the drive (from
1). The arrays are read-only float64 (the instance's own copies); the compiled kernels take
them through private writeable references (Numba dispatches writeable arrays faster), so
nothing is copied per call.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..errors import BoundsError
from .rule import boxes_into, slack, tolerance, worst

__all__ = ["DriveBounds", "unload_boxes", "unload_into"]

_FLOAT = np.dtype(float)
_new = object.__new__
_empty = np.empty


# ------------------------------------------------------------------------ the unload rule
@njit(cache=True)
def unload_into(rl, lo, hi, u_prev, step, rl_out, lo_out, hi_out):
    """The unload rule: ``s_i u_i >= max(r_i, s_i u_prev_i - step)`` for each drive with a
    requirement (``rl_i != 0``; ``step`` in N m), as the tightened requirement ``rl_out``
    (``max(rl_i, u_prev_i - step)`` where ``rl_i > 0``, ``min(rl_i, u_prev_i + step)`` where
    ``rl_i < 0``) and the tightened boxes ``lo_out``/``hi_out`` of ``lo``/``hi`` (the boxes of
    ``rl_out`` within the same limits). Returns whether it tightened any box."""
    changed = False
    for i in range(rl.shape[0]):
        r = rl[i]
        rl_out[i] = r
        lo_out[i] = lo[i]
        hi_out[i] = hi[i]
        if r > 0.0:
            f = u_prev[i] - step
            if f > r:
                rl_out[i] = f
            if f > lo_out[i]:
                lo_out[i] = f
                changed = True
        elif r < 0.0:
            f = u_prev[i] + step
            if f < r:
                rl_out[i] = f
            if f < hi_out[i]:
                hi_out[i] = f
                changed = True
    return changed


@njit(cache=True)
def unload_boxes(rl, lo, hi, u_prev, unload, lo_out, hi_out):
    """The boxes of :func:`unload_into` alone (``unload`` the step, N m), written into
    ``lo_out``/``hi_out``; returns whether it tightened any box."""
    return unload_into(rl, lo, hi, u_prev, unload, np.empty(rl.shape[0]), lo_out, hi_out)


# ------------------------------------------------------------------------------ the checks
#: What :func:`_scan` found wrong (with the drive): nothing, or the first of these in this order.
_OK, _RL, _LB_NAN, _LB_INF, _UB_NAN, _UB_INF, _CROSSED = 0, 1, 2, 3, 4, 5, 6


@njit(cache=True)
def _scan(rl, lb, ub, cross):
    """``(what, drive)``: the first malformed entry (``rl`` not finite, then ``lb`` NaN, ``lb``
    +inf, ``ub`` NaN, ``ub`` -inf, each over all drives), then, with ``cross``, the first drive
    with ``lb > ub``; ``(_OK, -1)`` when none."""
    n = rl.shape[0]
    for i in range(n):
        if not math.isfinite(rl[i]):
            return _RL, i
    for i in range(n):
        if math.isnan(lb[i]):
            return _LB_NAN, i
    for i in range(n):
        if lb[i] == math.inf:
            return _LB_INF, i
    for i in range(n):
        if math.isnan(ub[i]):
            return _UB_NAN, i
    for i in range(n):
        if ub[i] == -math.inf:
            return _UB_INF, i
    if cross:
        for i in range(n):
            if lb[i] > ub[i]:
                return _CROSSED, i
    return _OK, -1


def _expected_rl(n: int | None) -> str:
    return (f"{n} finite values (rl_i = s_i r_i, N m)" if n is not None
            else "finite values (rl_i = s_i r_i, N m), one per drive")


def _requirement(rl, n: int | None) -> np.ndarray:
    """``rl`` as a new float array of n entries (their values checked by :func:`_scan`)."""
    try:
        a = np.array(rl, dtype=float)
    except (TypeError, ValueError):
        raise BoundsError("rl", _expected_rl(n), rl) from None
    if a.ndim != 1 or (n is not None and a.shape[0] != n):
        want = f"({n},)" if n is not None else "(n,)"
        raise BoundsError("rl", _expected_rl(n), rl,
                          message=f"expected shape {want} (one entry per drive), got shape "
                                  f"{a.shape}")
    return a


def _limit(value, n: int, name: str, default: float) -> np.ndarray:
    """``lb`` or ``ub`` (None, a scalar for every drive, or n values) as a new float array of n
    (its values checked by :func:`_scan`)."""
    if value is None:
        return _filled(n, default)
    if type(value) is float:
        return _filled(n, value)
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise BoundsError(name, f"a number or {n} numbers", value) from None
    if a.ndim == 0:
        return _filled(n, float(a))
    if a.shape != (n,):
        raise BoundsError(name, f"a number or {n} numbers", value,
                          message=f"expected a scalar or shape ({n},), got shape {a.shape}")
    return a


def _filled(n: int, value: float) -> np.ndarray:
    a = _empty(n)
    a.fill(value)  # (np.full costs several times more on arrays this small)
    return a


def _raise(what: int, i: int, rl, lb, ub, rla, lba, uba) -> None:
    """The :class:`~antibacklash.errors.BoundsError` of what :func:`_scan` found at drive i."""
    n = rla.shape[0]
    if what == _RL:
        v = float(rla[i])
        raise BoundsError("rl", _expected_rl(n), rl,
                          message=f"drive {i + 1} is {'NaN' if math.isnan(v) else repr(v)}; "
                                  "expected a finite rl_i = s_i r_i (N m)")
    if what in (_LB_NAN, _UB_NAN):
        name, value, none = ("lb", lb, "-inf") if what == _LB_NAN else ("ub", ub, "inf")
        raise BoundsError(name, f"a number or {n} numbers", value,
                          message=f"drive {i + 1} is NaN; expected a limit (N m, {none} for "
                                  "none)")
    if what in (_LB_INF, _UB_INF):
        name, forbidden = ("lb", math.inf) if what == _LB_INF else ("ub", -math.inf)
        raise BoundsError(name, f"a limit < {forbidden}" if name == "lb" else
                          f"a limit > {forbidden}",
                          message=f"drive {i + 1} is {forbidden}, a limit no torque can meet")
    raise BoundsError("ub", "limits with lb <= ub",
                      message=f"drive {i + 1}: lb = {lba[i]:g} N m exceeds ub = {uba[i]:g} N m")


def _drives(rl, lb, ub, n) -> int:
    """The number of drives: ``n``, else the length of ``rl`` or of an array limit."""
    if n is not None:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise BoundsError("n", "a number of drives >= 1", n)
        return int(n)
    if type(rl) is np.ndarray and rl.ndim == 1 and rl.shape[0] >= 1:
        return rl.shape[0]
    for name, value in (("rl", rl), ("lb", lb), ("ub", ub)):
        if value is None:
            continue
        try:
            shape = np.shape(value)
        except (TypeError, ValueError):
            shape = ()
        if len(shape) == 1 and shape[0] >= 1:
            return int(shape[0])
        if name == "rl":
            _requirement(rl, None)  # names what is wrong with it
    raise BoundsError("n", "the number of drives",
                      message="give n, rl or an array limit: scalar limits alone do not say how "
                              "many drives there are")


def _checked(rl, lb, ub, n, cross: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = _drives(rl, lb, ub, n)
    rla = _filled(n, 0.0) if rl is None else _requirement(rl, n)
    lba = _limit(lb, n, "lb", -math.inf)
    uba = _limit(ub, n, "ub", math.inf)
    what, i = _scan(rla, lba, uba, cross)
    if what != _OK:
        _raise(what, i, rl, lb, ub, rla, lba, uba)
    return rla, lba, uba


def entries(rl, lb, ub, n: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(rl, lb, ub)`` as new float arrays of n, each entry checked (no check across them).

    ``rl`` None: zeros (no requirement); ``lb``/``ub`` None: -/+ inf (no limit); a scalar limit
    applies to every drive. :class:`DriveBounds` adds the check ``lb <= ub``; :func:`.rule.boxes`
    uses this alone (its boxes may be empty).

    Parameters
    ----------
    rl : array_like or None
        N m.
    lb, ub : float, array_like or None
        N m.
    n : int, optional
        Number of drives (default: the length of ``rl`` or of an array limit).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)

    Raises
    ------
    BoundsError
        A malformed entry (naming it and the drive, from 1).
    """
    return _checked(rl, lb, ub, n, False)


def _readonly(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v


# ---------------------------------------------------------------------------- DriveBounds
class DriveBounds:
    r"""The drive bounds: requirement ``rl``, limits ``lb``/``ub`` and their boxes, checked once.

    Parameters
    ----------
    rl : array_like, shape (n,), optional
        Requirement per drive, ``rl_i = s_i r_i`` (N m): sign ``s_i``, margin ``r_i``; 0 (and
        None for all) means no requirement. Finite.
    lb, ub : float or array_like, shape (n,), optional
        Hard torque limits ``lb_i <= u_i <= ub_i`` (N m); a scalar applies to every drive,
        infinite entries (and None) mean no limit. ``lb <= ub`` drive by drive.
    n : int, optional
        Number of drives (default: the length of ``rl`` or of an array limit).

    Attributes
    ----------
    n : int
    rl, lb, ub : numpy.ndarray, shape (n,)
        Read-only float64 (``lb`` -inf and ``ub`` +inf where absent).
    lo, hi : numpy.ndarray, shape (n,)
        The boxes, read-only float64: ``lo_i = max(lb_i, rl_i)`` where ``rl_i > 0``,
        ``hi_i = min(ub_i, rl_i)`` where ``rl_i < 0``, the limits elsewhere. A box may be empty
        (``lo_i > hi_i``: a requirement beyond a limit); :meth:`check_boxes` rejects that where
        a use needs it.

    Raises
    ------
    BoundsError
        A malformed entry or ``lb > ub``, naming the entry and the drive (from 1).

    Examples
    --------
    >>> b = DriveBounds([-1.0, 1.0, -1.0, 1.0], ub=30.0)
    >>> b.lo.tolist(), b.hi.tolist()
    ([-inf, 1.0, -inf, 1.0], [-1.0, 30.0, -1.0, 30.0])
    """

    __slots__ = ("_n", "_rl", "_lb", "_ub", "_lo", "_hi", "_views")

    _n: int
    _rl: np.ndarray
    _lb: np.ndarray
    _ub: np.ndarray
    _lo: np.ndarray
    _hi: np.ndarray
    _views: tuple[np.ndarray, ...]

    def __init__(self, rl=None, lb=None, ub=None, *, n: int | None = None):
        rla, lba, uba = _checked(rl, lb, ub, n, True)
        lo, hi = _empty(rla.shape[0]), _empty(rla.shape[0])
        boxes_into(rla, lba, uba, lo, hi)
        _fill(self, rla, lba, uba, lo, hi)

    # -------------------------------------------------------------- construction helpers
    @classmethod
    def of(cls, rl=None, lb=None, ub=None, n: int | None = None) -> DriveBounds:
        """``rl`` itself when it is a :class:`DriveBounds` (then without ``lb``/``ub``), else
        ``DriveBounds(rl, lb, ub, n=n)``: what the functions that take either call.

        Parameters
        ----------
        rl : DriveBounds, array_like or None
        lb, ub : float, array_like or None
        n : int, optional
            Number of drives, checked against a given :class:`DriveBounds`.

        Returns
        -------
        DriveBounds
        """
        if isinstance(rl, DriveBounds):
            if lb is not None or ub is not None:
                raise BoundsError("lb, ub", "no limits beside a DriveBounds",
                                  message="give a DriveBounds or rl, lb, ub, not both")
            if n is not None and rl.n != n:
                raise BoundsError("bounds", f"bounds of {n} drives",
                                  message=f"expected bounds of {n} drives, got {rl.n}")
            return rl
        if rl is None and lb is None and ub is None and n is not None:
            return cls.none(n)
        return cls(rl, lb, ub, n=n)

    @classmethod
    def none(cls, n: int) -> DriveBounds:
        """No requirement and no limit on any of ``n`` drives (one shared instance per n).

        Parameters
        ----------
        n : int

        Returns
        -------
        DriveBounds
        """
        got = _NONE.get(n)
        if got is None:
            got = _NONE[n] = cls(n=n)
        return got

    def replace(self, **changes) -> DriveBounds:
        """A copy with ``rl``, ``lb`` or ``ub`` changed (checked again).

        Parameters
        ----------
        **changes
            ``rl=``, ``lb=``, ``ub=``.

        Returns
        -------
        DriveBounds
        """
        unknown = sorted(set(changes) - {"rl", "lb", "ub"})
        if unknown:
            raise BoundsError(unknown[0], "one of rl, lb, ub",
                              message="DriveBounds has the fields rl, lb and ub")
        return DriveBounds(changes.get("rl", self._rl), changes.get("lb", self._lb),
                           changes.get("ub", self._ub), n=self.n)

    # --------------------------------------------------------------------- the values
    def _view(self) -> tuple[np.ndarray, ...]:
        try:
            return self._views
        except AttributeError:  # made on first read
            views = self._views = tuple(_readonly(a) for a in (self._rl, self._lb, self._ub,
                                                               self._lo, self._hi))
            return views

    @property
    def n(self) -> int:
        """Number of drives."""
        return self._n

    @property
    def rl(self) -> np.ndarray:
        """Requirement ``rl_i = s_i r_i`` per drive, N m (read-only)."""
        return self._view()[0]

    @property
    def lb(self) -> np.ndarray:
        """Lower torque limits, N m, -inf where absent (read-only)."""
        return self._view()[1]

    @property
    def ub(self) -> np.ndarray:
        """Upper torque limits, N m, +inf where absent (read-only)."""
        return self._view()[2]

    @property
    def lo(self) -> np.ndarray:
        """Lower end of each drive's box, N m (read-only)."""
        return self._view()[3]

    @property
    def hi(self) -> np.ndarray:
        """Upper end of each drive's box, N m (read-only)."""
        return self._view()[4]

    @property
    def boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lo, hi)``, N m (read-only)."""
        views = self._view()
        return views[3], views[4]

    @property
    def has_limits(self) -> bool:
        """Whether some drive has a finite limit ``lb_i`` or ``ub_i``."""
        return bool(np.isfinite(self._lb).any() or np.isfinite(self._ub).any())

    # ---------------------------------------------------------- a torque in the boxes
    def worst(self, u) -> tuple[float, int]:
        """``(violation, drive)``: the worst amount (N m) by which ``u`` leaves its boxes,
        ``max_i max(lo_i - u_i, u_i - hi_i, 0)``, and its drive (0-based; -1 if none).

        Parameters
        ----------
        u : array_like, shape (n,)
            Drive torques, N m.

        Returns
        -------
        (float, int)
        """
        v, at = worst(self._torque(u), self._lo, self._hi)
        return float(v), int(at)

    def violation(self, u) -> float:
        """The worst violation of :meth:`worst`, N m (0.0 when every bound holds exactly).

        Parameters
        ----------
        u : array_like, shape (n,)

        Returns
        -------
        float
        """
        return self.worst(u)[0]

    def slack(self, u) -> np.ndarray:
        """Per drive ``min(u_i - lo_i, hi_i - u_i)`` (N m): > 0 inside the box, < 0 outside,
        +inf for a drive without bounds.

        Parameters
        ----------
        u : array_like, shape (n,)

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        return slack(self._torque(u), self._lo, self._hi)

    def margin(self, u) -> float:
        """The smallest slack of :meth:`slack` over the drives, N m (+inf without bounds).

        Parameters
        ----------
        u : array_like, shape (n,)

        Returns
        -------
        float
        """
        return float(self.slack(u).min())

    def tolerance(self, u) -> float:
        """The feasibility tolerance for ``u``: ``FEASIBILITY_RTOL * max(1, max|u_i|)``, N m.

        Parameters
        ----------
        u : array_like, shape (n,)

        Returns
        -------
        float
        """
        return float(tolerance(self._torque(u)))

    def judge(self, u) -> tuple[bool, float, int]:
        """``(feasible, violation, drive)`` of ``u``: feasible when its worst violation is within
        :meth:`tolerance`, the violation (N m) then 0.0, and the drive of :meth:`worst`.

        Parameters
        ----------
        u : array_like, shape (n,)

        Returns
        -------
        (bool, float, int)
        """
        ua = self._torque(u)
        v, at = worst(ua, self._lo, self._hi)
        feasible = v <= tolerance(ua)
        return bool(feasible), (0.0 if feasible else float(v)), int(at)

    def _torque(self, u) -> np.ndarray:
        if type(u) is np.ndarray and u.dtype is _FLOAT and u.shape == (self._n,):
            return u
        a = np.ascontiguousarray(u, dtype=float)
        if a.shape != (self.n,):
            raise BoundsError("u", f"{self.n} torques (one per drive)",
                              message=f"expected shape ({self.n},), got shape {a.shape}")
        return a

    # ---------------------------------------------------------------- the unload rule
    def unloaded(self, u_prev, rate: float, period: float) -> DriveBounds:
        r"""The bounds of a step after the torque ``u_prev``, unloading at most ``rate``:
        ``s_i u_i >= max(r_i, s_i u_prev_i - rate period)`` for each drive with a requirement
        (:func:`unload_into`); the limits stay.

        Parameters
        ----------
        u_prev : numpy.ndarray, shape (n,)
            The torque applied last, N m.
        rate : float
            Unload rate, N m/s.
        period : float
            Control period, s.

        Returns
        -------
        DriveBounds
            Its ``rl`` the tightened requirement, its boxes the tightened boxes (not checked
            again: they follow from checked bounds).
        """
        n = self._n
        rl, lo, hi = _empty(n), _empty(n), _empty(n)  # (a compiled call returning new arrays
        # costs several microseconds more than one that fills them)
        unload_into(self._rl, self._lo, self._hi, self._torque(u_prev), rate * period, rl, lo,
                    hi)
        out = _new(DriveBounds)
        out._n = self._n
        out._rl = rl
        out._lb = self._lb
        out._ub = self._ub
        out._lo = lo
        out._hi = hi
        return out

    def unload_boxes(self, u_prev, rate: float, period: float) -> tuple[np.ndarray, np.ndarray]:
        """The boxes of :meth:`unloaded`, ``(lo, hi)``, N m.

        Parameters
        ----------
        u_prev : numpy.ndarray, shape (n,)
            N m.
        rate : float
            N m/s.
        period : float
            s.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
        """
        return self.unloaded(u_prev, rate, period).boxes

    # ---------------------------------------------------------- what a use requires
    def check_boxes(self, *, finite: bool = False, purpose: str = "") -> None:
        """Raise unless every box is non-empty (and, with ``finite``, finite), drive by drive.

        Parameters
        ----------
        finite : bool
            Require finite ends (a drive without a limit on its free side has an infinite box).
        purpose : str
            Appended to the message of an empty box (``" for the qp method"``).

        Raises
        ------
        BoundsError
            Naming the first drive (from 1) that misses it and its box.
        """
        lo, hi = self._lo, self._hi
        for i in range(self.n):
            if finite and not (math.isfinite(lo[i]) and math.isfinite(hi[i])):
                raise BoundsError("lb, ub", "finite torque limits",
                                  message=f"drive {i + 1} needs finite torque limits (its box "
                                          f"is [{lo[i]:g}, {hi[i]:g}] N m)")
            if lo[i] > hi[i]:
                raise BoundsError("rl, lb, ub", "a non-empty torque box per drive",
                                  message=f"drive {i + 1} must lie in [{lo[i]:g}, {hi[i]:g}] "
                                          f"N m, an empty box{purpose}")

    # ------------------------------------------------------------------- value object
    def __eq__(self, other) -> bool:
        if not isinstance(other, DriveBounds):
            return NotImplemented
        return (self.n == other.n and np.array_equal(self._rl, other._rl)
                and np.array_equal(self._lb, other._lb) and np.array_equal(self._ub, other._ub))

    def __hash__(self) -> int:
        return hash((self._rl.tobytes(), self._lb.tobytes(), self._ub.tobytes()))

    def __reduce__(self):
        return (_rebuild, (self._rl.copy(), self._lb.copy(), self._ub.copy(), self._lo.copy(),
                           self._hi.copy()))

    def __repr__(self) -> str:
        def show(a):
            return [float(v) for v in a]
        return f"DriveBounds(rl={show(self._rl)}, lb={show(self._lb)}, ub={show(self._ub)})"


def _fill(b: DriveBounds, rl, lb, ub, lo, hi) -> None:
    b._n = rl.shape[0]
    b._rl = rl
    b._lb = lb
    b._ub = ub
    b._lo = lo
    b._hi = hi


def _rebuild(rl, lb, ub, lo, hi) -> DriveBounds:
    out = _new(DriveBounds)
    _fill(out, rl, lb, ub, lo, hi)
    return out


_NONE: dict[int, DriveBounds] = {}
