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

from ..errors import PathConfigError
from ..trajectory.reference import rows_for_task


@dataclass(frozen=True)
class PathDynamics:
    """Coefficients of ``b = a s'' + c2 s'^2 + c0`` at the path lengths ``s`` (m), and ``B``.

    ``a``, ``c2``, ``c0`` have shape (N, m); ``B`` (N, m, n); ``pose`` (N, m), in the robot's
    task coordinates (m = 3 for the planar x, y, psi; 2 for x, y; 3 for x, y, z; 6 for x, y, z,
    rx, ry, rz)
    """

    s: np.ndarray
    pose: np.ndarray
    a: np.ndarray
    c2: np.ndarray
    c0: np.ndarray
    B: np.ndarray

    def force(self, sdd, sd) -> np.ndarray:
        """``b`` at every point for path accelerations ``s''`` and speeds ``s'`` (N, m)."""
        sdd = np.asarray(sdd, dtype=float)[:, None]
        sd = np.asarray(sd, dtype=float)[:, None]
        return self.a * sdd + self.c2 * sd**2 + self.c0


def path_dynamics(robot, path, s, lo_segment=None, hi_segment=None) -> PathDynamics:
    """:class:`PathDynamics` of ``robot`` along ``path`` at path lengths ``s`` (m).

    A planar path (x, y, psi) serves a robot whose task is planar, or (x, y) for a path that
    keeps psi = 0 (:class:`~antibacklash.errors.PathConfigError` otherwise); a path in space
    (x, y, z with or without the roll-pitch-yaw angles) serves a translation or spatial task
    (:func:`~antibacklash.trajectory.reference.rows_for_task`).
    """
    s = np.asarray(s, dtype=float)
    pose, d1, d2 = path.geometry(s, lo_segment, hi_segment)
    names = tuple(c.name for c in robot.task)
    own = tuple(getattr(path, "coordinates", ("x", "y", "psi")))
    if own != ("x", "y", "psi"):  # a path in space: its poses and derivatives in the task's
        pose, d1, d2 = (rows_for_task(a, own, robot.task) for a in (pose, d1, d2))
    elif names != ("x", "y", "psi"):
        if names != ("x", "y"):
            raise PathConfigError("path", "a robot whose task is planar (x, y, psi) or x, y",
                                  message=f"the paths are planar (x, y, psi); a robot with the "
                                          f"task ({', '.join(names)}) cannot follow them")
        if np.abs(pose[:, 2]).max(initial=0.0) > 0 or np.abs(d1[:, 2]).max(initial=0.0) > 0:
            raise PathConfigError("path.psi", "a zero orientation schedule for a robot with the "
                                  "task (x, y)",
                                  message="the robot moves only x and y, but the path turns the "
                                          "platform; set psi = 0")
        pose, d1, d2 = pose[:, :2], d1[:, :2], d2[:, :2]
    N = s.size
    dim = robot.m
    a = np.empty((N, dim))
    c2 = np.empty((N, dim))
    c0 = np.empty((N, dim))
    B = np.empty((N, dim, robot.n))
    zero = np.zeros(dim)
    for k in range(N):
        f0, Bk = robot.dynamics(pose[k], zero)
        f1, _ = robot.dynamics(pose[k], d1[k])
        a[k] = d1[k]
        c2[k] = d2[k] + f1 - f0
        c0[k] = f0
        B[k] = Bk
    return PathDynamics(s=s, pose=pose, a=a, c2=c2, c0=c0, B=B)
