"""The platform orientation along a path: psi (rad) in the plane, roll-pitch-yaw angles in space.

Values ``psi_0 .. psi_m`` are given at the ends of the ``m`` segments (``psi_k`` where segment ``k``
starts, ``psi_m`` at the end of the path). Inside segment ``k``, with ``u = (s - s_k) / L_k`` in
``[0, 1]`` and ``d_k = psi_{k+1} - psi_k``:

* ``constant``: ``psi = psi_0`` everywhere;
* ``linear``:   ``psi = psi_k + d_k u`` (``dpsi/ds = d_k / L_k``, ``d2psi/ds2 = 0``); the slope
  jumps where two segments meet unless ``d_k / L_k`` is the same on both sides, so
  :class:`~.path.Path` requires a stop at such a junction;
* ``smooth``:   ``psi = psi_k + d_k h(u)`` with the quintic blend ``h(u) = 10u^3 - 15u^4 + 6u^5``
  (``h'(0) = h'(1) = h''(0) = h''(1) = 0``), so psi is twice continuously differentiable in ``s``
  across junctions and needs no stops.

With a time law ``s(t)``: ``psi' = psi_s s'`` and ``psi'' = psi_s s'' + psi_ss s'^2``.

A path in space takes a :class:`SpatialOrientation` instead: roll-pitch-yaw angles at the
segment ends, interpolated on SO(3) (slerp or the same quintic blend of one rotation), whose
angle rates follow from the angular velocity, ``rpy' = E(rpy)^-1 omega``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence

import numpy as np

from .. import schema as sch
from ..errors import PathConfigError

__all__ = ["Orientation", "SpatialOrientation", "KINDS", "SPATIAL_KINDS"]

KINDS = ("constant", "linear", "smooth")


def _quintic(u: np.ndarray):
    """The blend ``h(u) = 10u^3 - 15u^4 + 6u^5`` and its derivatives ``h'(u)``, ``h''(u)``."""
    h = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
    h1 = 30.0 * u**2 * (1.0 - u) ** 2
    h2 = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)
    return h, h1, h2


class _Knots(ABC):
    """Values at the ends of a path's segments, each of shape :attr:`shape`: one for the whole
    path (``constant``) or one per segment end (every other kind of :attr:`KINDS`).

    The mechanism that :class:`Orientation` (scalar psi) and :class:`SpatialOrientation`
    (roll-pitch-yaw angles, shape ``(3,)``) share: reading the values, their ``segments + 1``
    knots, the scenario-file form, the repr and the evaluation of a constant; a subclass
    interpolates between the knots (``_between``).
    """

    #: The kinds of schedule; ``constant`` first.
    KINDS: tuple[str, ...] = ()
    #: The shape of one value: ``()`` for psi, ``(3,)`` for roll-pitch-yaw angles.
    shape: tuple[int, ...] = ()
    #: What the values are called in errors ("values", "orientations").
    noun = "values"
    #: The key of a constant's value under :attr:`key` (None: the key itself).
    constant_key: str | None = "value"
    #: What a list of values holds, for errors.
    items = "numbers"

    def __init__(self, kind: str, values, key: str):
        self.kind = sch.choice(kind, sch.join(key, "type"), self.KINDS, error=PathConfigError)
        if isinstance(values, np.ndarray):
            values = values.tolist()
        #: The key named in errors.
        self.key = key
        #: The key of the values in errors (``values`` or ``values_deg`` of a file).
        self.values_key = sch.join(key, "values")
        if kind == "constant":
            one = key if self.constant_key is None else sch.join(key, self.constant_key)
            self.values = np.array([self._value(values, one)])
            return
        if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
            raise PathConfigError(self.values_key, f"a list of {self.items}", values)
        rows = [self._value(v, sch.join(self.values_key, i)) for i, v in enumerate(values)]
        if len(rows) < 2:
            raise PathConfigError(self.values_key, f"at least 2 {self.noun} (one per segment "
                                  "end)", np.array(rows).tolist())
        self.values = np.array(rows, dtype=float)

    def _value(self, value, key: str):
        """One value of :attr:`shape` at ``key``: a number or a list of numbers."""
        if not self.shape:
            return sch.number(value, key, error=PathConfigError)
        return sch.vector(value, key, self.shape[0], error=PathConfigError)

    @classmethod
    def smooth(cls, values):
        """The values at the segment ends blended by the quintic ``h(u) = 10u^3 - 15u^4 + 6u^5``
        inside each segment: zero rate and acceleration at every segment end, C2 in s.

        Parameters
        ----------
        values : sequence
            rad, one per segment end (psi: numbers; in space: ``(rx, ry, rz)`` each).

        Returns
        -------
        Orientation or SpatialOrientation
            Of the class it is called on.
        """
        return cls("smooth", values)

    def evaluate(self, index, u, length):
        """The values and their first two derivatives in the path length inside segments:
        psi, dpsi/ds, d2psi/ds2 (rad, rad/m, rad/m^2) or the roll-pitch-yaw angles and theirs.

        Parameters
        ----------
        index : int array
            Segment index of each sample.
        u : float array
            Fraction ``(s - s_k) / L_k`` in ``[0, 1]``.
        length : float array
            ``L_k`` of each sample's segment (m).

        Returns
        -------
        value, value_s, value_ss : ndarray
            Each ``u.shape + shape`` (``u.shape`` for psi, ``u.shape + (3,)`` in space).
        """
        u = np.asarray(u, dtype=float)
        if self.kind == "constant":
            shape = u.shape + self.shape
            return np.broadcast_to(self.values[0], shape).copy(), np.zeros(shape), np.zeros(shape)
        return self._between(np.asarray(index), u, length)

    @abstractmethod
    def _between(self, index, u, length):
        """:meth:`evaluate` of a kind other than ``constant``, at arrays ``index`` and ``u``."""

    def knots(self, segments: int) -> np.ndarray:
        """The values at the ``segments + 1`` segment ends (rad), ``(segments + 1,) + shape``.

        Parameters
        ----------
        segments : int

        Returns
        -------
        numpy.ndarray
        """
        if self.kind == "constant":
            return np.repeat(self.values, segments + 1, axis=0)
        if len(self.values) != segments + 1:
            raise PathConfigError(self.values_key,
                                  f"{segments + 1} {self.noun} (one per segment end of "
                                  f"{segments} segments)", f"{len(self.values)} {self.noun}")
        return self.values.copy()

    def to_dict(self):
        """The scenario-file form: ``{type, values}``; a constant as its own class writes it.

        Returns
        -------
        float or dict
        """
        if self.kind == "constant":
            return self._constant_dict()
        return {"type": self.kind, "values": self.values.tolist()}

    def _constant_dict(self):
        return {"type": "constant", "value": self.values[0].tolist()}

    def __repr__(self) -> str:
        values = self.values[0] if self.kind == "constant" else self.values
        return f"{type(self).__name__}.{self.kind}({values.tolist()!r})"


class Orientation(_Knots):
    """psi along a path: ``constant``, ``linear`` or ``smooth`` between values at segment ends.

    Use the constructors :meth:`constant`, :meth:`linear`, :meth:`smooth`.

    Parameters
    ----------
    kind : {"constant", "linear", "smooth"}
    values : float or sequence of float
        ``constant``: one value (rad). ``linear`` / ``smooth``: one value per segment end, i.e.
        ``len(segments) + 1`` values (checked when the path is built).
    """

    KINDS = KINDS
    constant_key = None

    def __init__(self, kind: str, values):
        super().__init__(kind, values, "psi")

    @classmethod
    def constant(cls, value: float = 0.0) -> Orientation:
        """psi = value (rad) along the whole path.

        Parameters
        ----------
        value : float
            rad.

        Returns
        -------
        Orientation
        """
        return cls("constant", value)

    @classmethod
    def linear(cls, values) -> Orientation:
        """psi linear in the path length inside each segment, ``values`` at the segment ends.

        Parameters
        ----------
        values : sequence of float
            rad, one per segment end.

        Returns
        -------
        Orientation
        """
        return cls("linear", values)

    def _between(self, index, u, length):
        """psi, dpsi/ds, d2psi/ds2: linear or blended between the knots."""
        v = self.values
        p0 = v[index]
        d = v[index + 1] - p0
        if self.kind == "linear":
            return p0 + d * u, d / length, np.zeros(u.shape)
        h, h1, h2 = _quintic(u)
        return p0 + d * h, d * h1 / length, d * h2 / length**2

    def _constant_dict(self):
        return float(self.values[0])


#: The kinds of :class:`SpatialOrientation`.
SPATIAL_KINDS = ("constant", "slerp", "smooth")


class SpatialOrientation(_Knots):
    """The platform orientation along a path in space: roll-pitch-yaw angles at the segment
    ends, interpolated on SO(3) (docs/design.md, section 5).

    With ``R_k = R(rpy_k)`` (:func:`~.rotation.rotation_matrix`) at the start of segment ``k``,
    ``w_k = log(R_k^T R_{k+1})`` and ``u = (s - s_k) / L_k``:

        R(s) = R_k Exp(h(u) w_k),      omega_s = (h'(u) / L_k) R_k w_k,
        omega_ss = (h''(u) / L_k^2) R_k w_k,

    the world angular velocity per unit path length (rad/m) and its derivative; ``h(u) = u``
    (``slerp``: the shortest rotation at a constant rate, whose rate jumps at a junction unless
    it is a stop or the rates agree) or the quintic blend ``10u^3 - 15u^4 + 6u^5`` (``smooth``:
    zero angular rate and acceleration at every segment end, no stops needed). The angles follow
    as ``rpy(s) = rpy(R(s))``, ``rpy_s = E^-1 omega_s``, ``rpy_ss = E^-1 (omega_ss - E_s rpy_s)``
    (:func:`~.rotation.rpy_rates`), so with a time law ``rpy' = rpy_s s' = E^-1 omega`` and
    ``rpy'' = rpy_s s'' + rpy_ss s'^2``.

    Parameters
    ----------
    kind : {"constant", "slerp", "smooth"}
    values : array_like
        ``constant``: one orientation ``(rx, ry, rz)`` (rad). ``slerp`` / ``smooth``: one per
        segment end, ``len(segments) + 1`` of them (checked when the path is built).
    key : str
        The key named in errors.
    """

    KINDS = SPATIAL_KINDS
    shape = (3,)
    noun = "orientations"
    items = "orientations [rx, ry, rz]"

    def __init__(self, kind: str, values, key: str = "orientation"):
        super().__init__(kind, values, key)

    @classmethod
    def constant(cls, rpy=(0.0, 0.0, 0.0)) -> SpatialOrientation:
        """One orientation ``(rx, ry, rz)`` (rad) along the whole path.

        Parameters
        ----------
        rpy : (3,) array_like
            rad.

        Returns
        -------
        SpatialOrientation
        """
        return cls("constant", rpy)

    @classmethod
    def slerp(cls, values) -> SpatialOrientation:
        """Slerp between orientations at the segment ends (a constant angular rate in s).

        Parameters
        ----------
        values : sequence of (3,) array_like
            rad, one per segment end.

        Returns
        -------
        SpatialOrientation
        """
        return cls("slerp", values)

    def _steps(self):
        """``R_k`` and the world rotation vectors ``a_k = R_k log(R_k^T R_{k+1})`` (rad)."""
        from scipy.spatial.transform import Rotation

        from .rotation import SEQUENCE

        rot = Rotation.from_euler(SEQUENCE, self.values)
        w = (rot[:-1].inv() * rot[1:]).as_rotvec()
        return rot, rot[:-1].apply(w), w

    def rates(self, lengths) -> np.ndarray:
        """World angular velocity per unit path length at the start and the end of each
        segment, ``(segments, 2, 3)`` (rad/m): what must agree at a junction without a stop.

        Parameters
        ----------
        lengths : array_like
            Segment lengths, m.

        Returns
        -------
        numpy.ndarray
        """
        lengths = np.asarray(lengths, dtype=float)
        if self.kind != "slerp":  # zero at every segment end
            return np.zeros((len(lengths), 2, 3))
        _, a, _ = self._steps()
        rate = a / lengths[:, None]
        return np.stack((rate, rate), axis=1)

    def _between(self, index, u, length):
        """rpy, d rpy/ds, d2 rpy/ds2 from the rotation between the knots (class notes)."""
        from scipy.spatial.transform import Rotation

        from .rotation import SEQUENCE, rpy_rates

        index = index.reshape(-1)
        uf = u.reshape(-1)
        length = np.broadcast_to(np.asarray(length, dtype=float), u.shape).reshape(-1)
        rot, a, w = self._steps()
        h, h1, h2 = ((uf, np.ones(uf.shape), np.zeros(uf.shape)) if self.kind == "slerp"
                     else _quintic(uf))
        r = rot[index] * Rotation.from_rotvec(h[:, None] * w[index])
        rpy = r.as_euler(SEQUENCE)
        omega = (h1 / length)[:, None] * a[index]
        alpha = (h2 / length**2)[:, None] * a[index]
        rate, acc = rpy_rates(rpy, omega, alpha)
        shape = u.shape + (3,)
        return rpy.reshape(shape), rate.reshape(shape), acc.reshape(shape)
