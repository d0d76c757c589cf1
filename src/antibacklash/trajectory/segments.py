"""Path segments in the plane: straight lines and circular arcs (docs/design.md, section 5).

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
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from .. import schema as sch
from ..errors import PathConfigError

__all__ = ["Segment", "Line", "Arc"]


def _perp(v: np.ndarray) -> np.ndarray:
    """Rotate 2-vectors (last axis) by +90 degrees: ``perp([a, b]) = [-b, a]``."""
    return np.stack((-v[..., 1], v[..., 0]), axis=-1)


def _point(value, name: str) -> np.ndarray:
    return np.array(sch.vector(value, name, 2, error=PathConfigError), dtype=float)


class Segment(ABC):
    """A planar curve parameterised by arc length, ``s in [0, length]``."""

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
    """A straight segment from ``start`` to ``end`` (m).

    ``p(s) = p0 + t s`` with ``t = (p1 - p0) / |p1 - p0|``, ``kappa = 0``.

    Raises
    ------
    PathConfigError
        If a point is not two finite numbers or the segment has zero length.
    """

    def __init__(self, start, end):
        self._p0 = _point(start, "start")
        self._p1 = _point(end, "end")
        d = self._p1 - self._p0
        self._length = float(math.hypot(d[0], d[1]))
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
        return np.broadcast_to(self._t, s.shape + (2,)).copy()

    def curvature(self, s):
        return np.zeros(np.shape(s))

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


class Arc(Segment):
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
        self._c = _point(center, "center")
        self._r = sch.number(radius, "radius", positive=True, error=PathConfigError)
        self._a0 = sch.number(start_angle, "start_angle", error=PathConfigError)
        self._sweep = sch.number(sweep, "sweep", error=PathConfigError)
        if not 0.0 < abs(self._sweep) <= 2.0 * math.pi + 1e-12:
            raise PathConfigError("sweep", "a signed angle with 0 < |sweep| <= 2 pi rad", sweep)
        self._sigma = 1.0 if self._sweep > 0 else -1.0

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
        """Polar angle of the first point (rad)."""
        return self._a0

    @property
    def sweep(self) -> float:
        """Signed swept angle (rad), > 0 CCW."""
        return self._sweep

    @property
    def length(self) -> float:
        return self._r * abs(self._sweep)

    def angle(self, s):
        """Polar angle ``a(s) = start_angle + sign(sweep) s / r`` (rad).

        Parameters
        ----------
        s : float or array_like
            Arc length along the segment, m (0 <= s <= length).

        Returns
        -------
        float or numpy.ndarray
            rad, shaped like ``s``.
        """
        return self._a0 + self._sigma * np.asarray(s, dtype=float) / self._r

    def position(self, s):
        a = self.angle(s)
        return self._c + self._r * np.stack((np.cos(a), np.sin(a)), axis=-1)

    def tangent(self, s):
        a = self.angle(s)
        return self._sigma * np.stack((-np.sin(a), np.cos(a)), axis=-1)

    def curvature(self, s):
        return np.full(np.shape(s), self._sigma / self._r)

    def to_dict(self) -> dict:
        return {"type": "arc", "center": [float(v) for v in self._c], "radius": self._r,
                "start_angle": self._a0, "sweep": self._sweep}

    def __repr__(self) -> str:
        return (f"Arc(center={self._c.tolist()}, radius={self._r!r}, "
                f"start_angle={self._a0!r}, sweep={self._sweep!r})")
