"""Path segments: straight lines, circular arcs in the plane or in any plane of space, helices
(docs/design.md, section 5).

Every segment is parameterised by its own arc length ``s`` in ``[0, length]`` (m) and gives exactly

* the position ``p(s)`` (m),
* the unit tangent ``t(s) = dp/ds``,
* the left normal ``n(s) = perp(t(s)) = [-t_y, t_x]``,
* the signed curvature ``kappa(s)`` (1/m, > 0 when the segment turns counter-clockwise), so that
  ``d^2 p / ds^2 = kappa(s) n(s)`` (Frenet).

With a time law ``s(t)`` this gives the exact derivatives of the platform point,

    p'(t) = t(s) s',        p''(t) = t(s) s'' + kappa(s) n(s) s'^2.

All evaluation methods accept a scalar or an array of path lengths; array input returns arrays with
the path length as the first axis (``(N, 2)`` for points and vectors, ``(N,)`` for curvature).

In space (``dim = 3``: a :class:`Line` with 3-element points, :class:`Arc3`, :class:`Helix`) the
curvature is the unsigned ``|d^2 p/ds^2|`` and ``n`` the principal normal;
:meth:`Segment.curvature_vector` gives ``d^2 p / ds^2 = kappa n`` in either case, so that
``p''(t) = t(s) s'' + (d^2 p/ds^2) s'^2``; points and vectors are ``(N, 3)``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from .. import schema as sch
from ..errors import PathConfigError

__all__ = ["Segment", "Line", "Arc", "Arc3", "Helix"]


def _perp(v: np.ndarray) -> np.ndarray:
    """Rotate 2-vectors (last axis) by +90 degrees: ``perp([a, b]) = [-b, a]``."""
    return np.stack((-v[..., 1], v[..., 0]), axis=-1)


def _point(value, name: str, length: int | None = 2) -> np.ndarray:
    if isinstance(value, np.ndarray) and value.ndim == 1:
        value = value.tolist()
    if length is None:  # a point in the plane or in space
        if (isinstance(value, (list, tuple, np.ndarray)) and len(value) not in (2, 3)):
            raise PathConfigError(name, "a list of 2 (x, y) or 3 (x, y, z) numbers", value)
        length = len(value) if isinstance(value, (list, tuple, np.ndarray)) else 2
    return np.array(sch.vector(value, name, length, error=PathConfigError), dtype=float)


def _axis(value, name: str) -> np.ndarray:
    """A unit 3-vector from a non-zero direction."""
    v = _point(value, name, 3)
    norm = float(np.linalg.norm(v))
    if not norm > 1e-12:
        raise PathConfigError(name, "a non-zero direction (3 numbers)", [float(x) for x in v])
    return v / norm


def plane_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The in-plane axes ``(a, b)`` of the plane with unit ``normal``: ``a`` is the world x axis
    projected onto the plane (the y axis when the normal is along x), ``b = normal x a``, so the
    angle about the normal runs counter-clockwise seen from its tip (right-hand rule); for the
    normal +z they are the x and y axes of the plane.

    Parameters
    ----------
    normal : numpy.ndarray, shape (3,)
        Unit normal.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Unit vectors, orthogonal to each other and to ``normal``.
    """
    ref = np.array([1.0, 0.0, 0.0])
    if abs(float(normal @ ref)) > 1.0 - 1e-9:
        ref = np.array([0.0, 1.0, 0.0])
    a = ref - (ref @ normal) * normal
    a = a / np.linalg.norm(a)
    return a, np.cross(normal, a)


class Segment(ABC):
    """A curve parameterised by arc length, ``s in [0, length]``, in the plane (``dim = 2``) or
    in space (``dim = 3``)."""

    #: 2 for a planar segment (points x, y), 3 for one in space (x, y, z).
    dim: int = 2

    @property
    @abstractmethod
    def length(self) -> float:
        """Arc length (m), > 0."""

    @abstractmethod
    def position(self, s):
        """Point ``p(s)`` in the base frame (m): ``(2,)`` for a scalar ``s``, else ``(N, 2)``.

        Parameters
        ----------
        s : float or array_like
            Arc length along the segment, m (0 <= s <= length).

        Returns
        -------
        numpy.ndarray, shape (2,) or (N, 2)
        """

    @abstractmethod
    def tangent(self, s):
        """Unit tangent ``t(s) = dp/ds``.

        Parameters
        ----------
        s : float or array_like
            Arc length along the segment, m (0 <= s <= length).

        Returns
        -------
        numpy.ndarray, shape (2,) or (N, 2)
        """

    @abstractmethod
    def curvature(self, s):
        """Signed curvature ``kappa(s)`` (1/m): ``d^2 p/ds^2 = kappa n``, > 0 turning CCW.

        Parameters
        ----------
        s : float or array_like
            Arc length along the segment, m (0 <= s <= length).

        Returns
        -------
        float or numpy.ndarray
            1/m, shaped like ``s``.
        """

    @abstractmethod
    def to_dict(self) -> dict:
        """Parameters as plain floats, the keys of the scenario file's segment table.

        Returns
        -------
        dict
        """

    def curvature_vector(self, s):
        """``d^2 p / ds^2 = kappa(s) n(s)`` (1/m).

        Parameters
        ----------
        s : float or array_like
            Arc length along the segment, m (0 <= s <= length).

        Returns
        -------
        numpy.ndarray, shape (dim,) or (N, dim)
        """
        return np.asarray(self.curvature(s))[..., None] * self.normal(s)

    def normal(self, s):
        """Left unit normal ``n(s) = perp(t(s)) = [-t_y, t_x]``.

        Parameters
        ----------
        s : float or array_like
            Arc length along the segment, m (0 <= s <= length).

        Returns
        -------
        numpy.ndarray, shape (2,) or (N, 2)
        """
        return _perp(self.tangent(s))

    @property
    def start(self) -> np.ndarray:
        """First point ``p(0)`` (m)."""
        return self.position(0.0)

    @property
    def end(self) -> np.ndarray:
        """Last point ``p(length)`` (m)."""
        return self.position(self.length)

    @property
    def start_tangent(self) -> np.ndarray:
        """Unit tangent at the first point."""
        return self.tangent(0.0)

    @property
    def end_tangent(self) -> np.ndarray:
        """Unit tangent at the last point."""
        return self.tangent(self.length)


class Line(Segment):
    """A straight segment from ``start`` to ``end`` (m), in the plane (2-element points) or in
    space (3-element points).

    ``p(s) = p0 + t s`` with ``t = (p1 - p0) / |p1 - p0|``, ``kappa = 0``.

    Raises
    ------
    PathConfigError
        If a point is not two (or three) finite numbers, the points differ in length, or the
        segment has zero length.
    """

    def __init__(self, start, end):
        self._p0 = _point(start, "start", None)
        self._p1 = _point(end, "end", len(self._p0))
        self.dim = len(self._p0)
        d = self._p1 - self._p0
        self._length = float(math.hypot(d[0], d[1]) if self.dim == 2 else np.linalg.norm(d))
        if not self._length > 0.0:
            raise PathConfigError("end", "a point different from start (a line of length > 0)",
                                  [float(v) for v in end])
        self._t = d / self._length

    @property
    def length(self) -> float:
        return self._length

    def position(self, s):
        s = np.asarray(s, dtype=float)
        return self._p0 + s[..., None] * self._t

    def tangent(self, s):
        s = np.asarray(s, dtype=float)
        return np.broadcast_to(self._t, s.shape + (self.dim,)).copy()

    def curvature(self, s):
        return np.zeros(np.shape(s))

    def normal(self, s):
        if self.dim == 2:
            return super().normal(s)
        return np.zeros(np.shape(s) + (3,))  # no principal normal on a straight line

    def curvature_vector(self, s):
        if self.dim == 2:
            return super().curvature_vector(s)
        return np.zeros(np.shape(s) + (3,))

    @property
    def start(self) -> np.ndarray:
        return self._p0.copy()

    @property
    def end(self) -> np.ndarray:
        return self._p1.copy()

    def to_dict(self) -> dict:
        return {"type": "line", "start": [float(v) for v in self._p0],
                "end": [float(v) for v in self._p1]}

    def __repr__(self) -> str:
        return f"Line(start={self._p0.tolist()}, end={self._p1.tolist()})"


def _sweep(value) -> float:
    """A signed swept angle (rad), ``0 < |sweep| <= 2 pi``."""
    sweep = sch.number(value, "sweep", error=PathConfigError)
    if not 0.0 < abs(sweep) <= 2.0 * math.pi + 1e-12:
        raise PathConfigError("sweep", "a signed angle with 0 < |sweep| <= 2 pi rad", value)
    return sweep


class _Circular(Segment):
    """A curve winding about a centre at the angle ``a(s) = a0 + sigma s / k`` (rad), ``k`` the
    path length per rad of winding (m): ``k = r`` on a circle, ``sqrt(r^2 + h^2)`` on a helix
    rising ``h`` per rad; the point ``c + r e(a)`` with ``e(a)`` the unit radial vector of the
    subclass (``[cos a, sin a]`` in the plane), moving at ``(sigma r / k) e'(a)``."""

    def _circle(self, center, radius, start_angle) -> None:
        self._c = _point(center, "center", self.dim)
        self._r = sch.number(radius, "radius", positive=True, error=PathConfigError)
        self._a0 = sch.number(start_angle, "start_angle", error=PathConfigError)

    def _wind(self, rise: float, winding: float) -> None:
        """``rise`` along the axis per rad (m), ``winding`` the signed angle swept (rad)."""
        self._h = rise
        self._k = math.hypot(self._r, rise)  # exactly r when rise = 0
        self._sigma = 1.0 if winding > 0 else -1.0
        self._length = self._k * abs(winding)

    @property
    def center(self) -> np.ndarray:
        """Centre of the circle (m)."""
        return self._c.copy()

    @property
    def radius(self) -> float:
        """Radius (m)."""
        return self._r

    @property
    def start_angle(self) -> float:
        """Angle of the first point about the centre (rad)."""
        return self._a0

    @property
    def length(self) -> float:
        return self._length

    def angle(self, s):
        """Angle ``a(s) = start_angle + sigma s / k`` about the centre (rad): ``sigma`` the sign
        of the sweep (or of the turns), ``k = r`` on an arc, ``sqrt(r^2 + h^2)`` on a helix.

        Parameters
        ----------
        s : float or array_like
            Arc length along the segment, m (0 <= s <= length).

        Returns
        -------
        float or numpy.ndarray
            rad, shaped like ``s``.
        """
        return self._a0 + self._sigma * np.asarray(s, dtype=float) / self._k

    @abstractmethod
    def _radial(self, a):
        """The unit radial vectors ``e(a)`` at angles ``a`` (last axis: dim)."""

    @abstractmethod
    def _side(self, a):
        """Their derivatives ``e'(a)``."""

    def position(self, s):
        return self._c + self._r * self._radial(self.angle(s))

    def tangent(self, s):
        return (self._sigma * self._r / self._k) * self._side(self.angle(s))


class Arc(_Circular):
    """A circular arc (m, rad).

    Parameters
    ----------
    center : (2,) array_like
        Centre of the circle (m).
    radius : float
        Radius ``r > 0`` (m).
    start_angle : float
        Polar angle of the first point about the centre (rad, CCW from the x axis).
    sweep : float
        Signed swept angle (rad): > 0 counter-clockwise, < 0 clockwise, ``0 < |sweep| <= 2 pi``.

    Notes
    -----
    With ``sigma = sign(sweep)`` and ``a(s) = start_angle + sigma s / r``:

        p(s) = c + r [cos a, sin a],   t(s) = sigma [-sin a, cos a],   kappa = sigma / r,

    so ``kappa n = -(p - c) / r^2`` points to the centre. Length ``r |sweep|``.
    """

    def __init__(self, center, radius, start_angle, sweep):
        self._circle(center, radius, start_angle)
        self._sweep = _sweep(sweep)
        self._wind(0.0, self._sweep)

    @property
    def sweep(self) -> float:
        """Signed swept angle (rad), > 0 CCW."""
        return self._sweep

    def _radial(self, a):
        return np.stack((np.cos(a), np.sin(a)), axis=-1)

    def _side(self, a):
        return np.stack((-np.sin(a), np.cos(a)), axis=-1)

    def curvature(self, s):
        return np.full(np.shape(s), self._sigma / self._r)

    def to_dict(self) -> dict:
        return {"type": "arc", "center": [float(v) for v in self._c], "radius": self._r,
                "start_angle": self._a0, "sweep": self._sweep}

    def __repr__(self) -> str:
        return (f"Arc(center={self._c.tolist()}, radius={self._r!r}, "
                f"start_angle={self._a0!r}, sweep={self._sweep!r})")


class _Circular3(_Circular):
    """A curve winding about an axis ``n`` in space: ``p = c + r (cos a A + sin a B) + h (s / k)
    n`` with ``a = a0 + sigma s / k``, ``k = sqrt(r^2 + h^2)`` (m per rad of winding) and
    ``(A, B)`` the in-plane axes of :func:`plane_axes`."""

    dim = 3

    def _setup(self, center, radius, axis, start_angle, rise: float, winding: float):
        self._circle(center, radius, start_angle)
        self._n = axis
        self._u, self._v = plane_axes(axis)
        self._wind(rise, winding)

    def _radial(self, a):
        a = np.asarray(a)[..., None]
        return np.cos(a) * self._u + np.sin(a) * self._v

    def _side(self, a):
        a = np.asarray(a)[..., None]
        return -np.sin(a) * self._u + np.cos(a) * self._v

    def position(self, s):
        s = np.asarray(s, dtype=float)
        return super().position(s) + (self._h / self._k) * s[..., None] * self._n

    def tangent(self, s):
        return super().tangent(s) + (self._h / self._k) * self._n

    def curvature(self, s):
        return np.full(np.shape(s), self._r / self._k**2)

    def normal(self, s):
        return -self._radial(self.angle(s))

    def curvature_vector(self, s):
        return -(self._r / self._k**2) * self._radial(self.angle(s))


class Arc3(_Circular3):
    """A circular arc in any plane of space (m, rad).

    Parameters
    ----------
    center : (3,) array_like
        Centre of the circle (m).
    radius : float
        Radius ``r > 0`` (m).
    normal : (3,) array_like
        Normal of the arc's plane (any length > 0; it is normalised).
    start_angle : float
        Angle of the first point about the normal (rad), from the in-plane axis ``A``
        (:func:`plane_axes`: the world x axis projected onto the plane, the y axis when the
        normal is along x).
    sweep : float
        Signed swept angle (rad), ``0 < |sweep| <= 2 pi``: > 0 counter-clockwise seen from the tip
        of the normal (right-hand rule).

    Notes
    -----
    With ``(A, B)`` the in-plane axes, ``sigma = sign(sweep)`` and ``a(s) = start_angle + sigma s /
    r``: ``p(s) = c + r (cos a A + sin a B)``, ``t(s) = sigma (-sin a A + cos a B)``,
    ``d^2 p/ds^2 = -(p - c) / r^2``. Length ``r |sweep|``. With the normal ``[0, 0, 1]`` it is
    the planar :class:`Arc` at the centre's height.
    """

    def __init__(self, center, radius, normal, start_angle, sweep):
        axis = _axis(normal, "normal")
        self._sweep = _sweep(sweep)
        self._setup(center, radius, axis, start_angle, 0.0, self._sweep)

    @property
    def sweep(self) -> float:
        """Signed swept angle (rad), > 0 counter-clockwise about the normal."""
        return self._sweep

    def to_dict(self) -> dict:
        return {"type": "arc3", "center": [float(v) for v in self._c], "radius": self._r,
                "normal": [float(v) for v in self._n], "start_angle": self._a0,
                "sweep": self._sweep}

    def __repr__(self) -> str:
        return (f"Arc3(center={self._c.tolist()}, radius={self._r!r}, normal={self._n.tolist()}, "
                f"start_angle={self._a0!r}, sweep={self._sweep!r})")


class Helix(_Circular3):
    """A circular helix about an axis (m, rad).

    Parameters
    ----------
    center : (3,) array_like
        The point of the axis at the height of the first point (m).
    radius : float
        Radius ``r > 0`` (m).
    axis : (3,) array_like
        Direction of the axis (any length > 0; it is normalised); the helix rises along it.
    pitch : float
        Rise along the axis per turn (m), signed (< 0: it descends); 0 gives a circle.
    turns : float
        Signed number of turns, ``turns != 0``: > 0 counter-clockwise about the axis (right-hand
        rule), < 0 clockwise.
    start_angle : float, default 0
        Angle of the first point about the axis (rad), from the in-plane axis ``A`` of
        :func:`plane_axes`.

    Notes
    -----
    With ``h = pitch / (2 pi)``, ``k = sqrt(r^2 + h^2)``, ``sigma = sign(turns)`` and ``a(s) =
    start_angle + sigma s / k``:

        p(s) = c + r (cos a A + sin a B) + h (s / k) n,
        t(s) = (sigma r / k) (-sin a A + cos a B) + (h / k) n,
        d^2 p/ds^2 = -(r / k^2) (cos a A + sin a B),

    length ``2 pi |turns| k``, constant curvature ``r / k^2``.
    """

    def __init__(self, center, radius, axis, pitch, turns, start_angle=0.0):
        unit = _axis(axis, "axis")
        self._pitch = sch.number(pitch, "pitch", error=PathConfigError)
        self._turns = sch.number(turns, "turns", error=PathConfigError)
        if self._turns == 0.0:
            raise PathConfigError("turns", "a signed number of turns != 0", turns)
        self._setup(center, radius, unit, start_angle, self._pitch / (2.0 * math.pi),
                    2.0 * math.pi * self._turns)

    @property
    def pitch(self) -> float:
        """Rise along the axis per turn (m)."""
        return self._pitch

    @property
    def turns(self) -> float:
        """Signed number of turns."""
        return self._turns

    def to_dict(self) -> dict:
        return {"type": "helix", "center": [float(v) for v in self._c], "radius": self._r,
                "axis": [float(v) for v in self._n], "pitch": self._pitch,
                "turns": self._turns, "start_angle": self._a0}

    def __repr__(self) -> str:
        return (f"Helix(center={self._c.tolist()}, radius={self._r!r}, axis={self._n.tolist()}, "
                f"pitch={self._pitch!r}, turns={self._turns!r}, start_angle={self._a0!r})")
