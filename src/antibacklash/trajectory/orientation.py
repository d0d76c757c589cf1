"""The platform orientation psi along a path, as a function of the path length (rad).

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
"""

from __future__ import annotations

import numpy as np

from .. import schema as sch
from ..errors import PathConfigError

__all__ = ["Orientation", "KINDS"]

KINDS = ("constant", "linear", "smooth")


class Orientation:
    """psi along a path: ``constant``, ``linear`` or ``smooth`` between values at segment ends.

    Use the constructors :meth:`constant`, :meth:`linear`, :meth:`smooth`.

    Parameters
    ----------
    kind : {"constant", "linear", "smooth"}
    values : float or sequence of float
        ``constant``: one value (rad). ``linear`` / ``smooth``: one value per segment end, i.e.
        ``len(segments) + 1`` values (checked when the path is built).
    """

    def __init__(self, kind: str, values):
        self.kind = sch.choice(kind, "psi.type", KINDS, error=PathConfigError)
        if kind == "constant":
            self.values = np.array([sch.number(values, "psi", error=PathConfigError)])
        else:
            vals = sch.vector(values, "psi.values", error=PathConfigError)
            if len(vals) < 2:
                raise PathConfigError("psi.values", "at least 2 values (one per segment end)",
                                      list(values))
            self.values = np.array(vals, dtype=float)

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

    @classmethod
    def smooth(cls, values) -> Orientation:
        """psi blended by ``h(u) = 10u^3 - 15u^4 + 6u^5`` inside each segment (C2 in s).

        Parameters
        ----------
        values : sequence of float
            rad, one per segment end.

        Returns
        -------
        Orientation
        """
        return cls("smooth", values)

    def knots(self, segments: int) -> np.ndarray:
        """The values at the ``segments + 1`` segment ends (rad).

        Parameters
        ----------
        segments : int

        Returns
        -------
        numpy.ndarray
        """
        if self.kind == "constant":
            return np.full(segments + 1, self.values[0])
        if len(self.values) != segments + 1:
            raise PathConfigError("psi.values", f"{segments + 1} values (one per segment end of "
                                  f"{segments} segments)", f"{len(self.values)} values")
        return self.values.copy()

    def evaluate(self, index, u, length):
        """psi, dpsi/ds and d2psi/ds2 inside segments.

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
        psi, psi_s, psi_ss : ndarray
            ``psi`` (rad), ``dpsi/ds`` (rad/m) and ``d2psi/ds2`` (rad/m^2), shaped like ``u``.
        """
        u = np.asarray(u, dtype=float)
        if self.kind == "constant":
            return np.full(u.shape, self.values[0]), np.zeros(u.shape), np.zeros(u.shape)
        v = self.values
        index = np.asarray(index)
        p0 = v[index]
        d = v[index + 1] - p0
        if self.kind == "linear":
            return p0 + d * u, d / length, np.zeros(u.shape)
        h = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        h1 = 30.0 * u**2 * (1.0 - u) ** 2
        h2 = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)
        return p0 + d * h, d * h1 / length, d * h2 / length**2

    def to_dict(self):
        """The scenario-file form: a number (constant) or ``{type, values}``.

        Returns
        -------
        float or dict
        """
        if self.kind == "constant":
            return float(self.values[0])
        return {"type": self.kind, "values": [float(x) for x in self.values]}

    def __repr__(self) -> str:
        if self.kind == "constant":
            return f"Orientation.constant({float(self.values[0])!r})"
        return f"Orientation.{self.kind}({self.values.tolist()})"
