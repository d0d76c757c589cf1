r"""The dynamics along a path, linear in ``(s'', s'^2)`` (docs/design.md, section 12).

Along ``y(s)``, ``y' = y_s s'`` and ``y'' = y_s s'' + y_ss s'^2``. The reduced model's ``f`` is
quadratic in the velocity plus gravity: ``f(y, y_s s') = f_0(y) + s'^2 (f(y, y_s) - f_0(y))`` with
``f_0 = f(y, 0)``. So the platform force of paper eq. (1), ``b = y'' + f = B u``, is

.. math:: b(s) = y_s\, s'' + (y_{ss} + f_2)\, s'^2 + f_0,\qquad f_2 = f(y, y_s) - f_0,

linear in ``u = s''`` and ``x = s'^2``: the constraint form of time-optimal path
parameterisation by reachability analysis (TOPP-RA).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PathDynamics:
    """Coefficients of ``b = a s'' + c2 s'^2 + c0`` at the path lengths ``s`` (m), and ``B``.

    ``a``, ``c2``, ``c0`` have shape (N, 3); ``B`` (N, 3, n); ``pose`` (N, 3).
    """

    s: np.ndarray
    pose: np.ndarray
    a: np.ndarray
    c2: np.ndarray
    c0: np.ndarray
    B: np.ndarray

    def force(self, sdd, sd) -> np.ndarray:
        """``b`` at every point for path accelerations ``s''`` and speeds ``s'`` (N, 3)."""
        sdd = np.asarray(sdd, dtype=float)[:, None]
        sd = np.asarray(sd, dtype=float)[:, None]
        return self.a * sdd + self.c2 * sd**2 + self.c0


def path_dynamics(robot, path, s, lo_segment=None, hi_segment=None) -> PathDynamics:
    """:class:`PathDynamics` of ``robot`` along ``path`` at path lengths ``s`` (m)."""
    s = np.asarray(s, dtype=float)
    pose, d1, d2 = path.geometry(s, lo_segment, hi_segment)
    N = s.size
    a = np.empty((N, 3))
    c2 = np.empty((N, 3))
    c0 = np.empty((N, 3))
    B = np.empty((N, 3, robot.n))
    zero = np.zeros(3)
    for k in range(N):
        f0, Bk = robot.dynamics(pose[k], zero)
        f1, _ = robot.dynamics(pose[k], d1[k])
        a[k] = d1[k]
        c2[k] = d2[k] + f1 - f0
        c0[k] = f0
        B[k] = Bk
    return PathDynamics(s=s, pose=pose, a=a, c2=c2, c0=c0, B=B)
