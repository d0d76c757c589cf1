r"""The mixed form of the robot's dynamics: Lagrange equations of mixed type (docs/design.md, 3).

In the dependent coordinates ``s = [phi_1..n, theta_1..n, x, y, psi]`` (2n + 3) the robot is

.. math:: M(s) s'' = g(s, s') + \Phi_s(s)^T \lambda + T u,\qquad \Phi(s) = 0,\qquad
    T = [I_n; 0]

with the loop closure of leg i ``Phi_i(s) = A_i + l1 e(phi_i) + l2 e(theta_i) - E - R(psi) p_i``.
Written in NumPy independently of the compiled reduced model (:mod:`antibacklash.robot.kernels`),
it is the cross-check of that model and the equations of :class:`~antibacklash.plants.MixedPlant`.
Each function takes the :class:`~antibacklash.robot.Robot` first; the robot's methods of the same
names (``mass_matrix_mixed``, ``constraints``, ...) call them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .model import Robot

__all__ = ["constraint_bias", "constraint_jacobian", "constraints", "coordinates",
           "forces_mixed", "input_matrix", "mass_matrix_mixed", "mixed_acceleration", "split"]


def coordinates(robot: Robot, pose) -> np.ndarray:
    """Dependent coordinates s = [phi, theta, x, y, psi] at ``pose``, (2n + 3,).

    Parameters
    ----------
    robot : Robot
    pose : array_like, shape (3,)
        Platform pose (x, y, psi), m and rad.

    Returns
    -------
    numpy.ndarray, shape (2n + 3,)
        s = [phi, theta, x, y, psi].
    """
    phi, theta = robot.inverse_kinematics(pose)
    return np.concatenate((phi, theta, np.asarray(pose, dtype=float)))


def split(robot: Robot, s):
    """(phi, theta, pose) views of a dependent-coordinate vector s.

    Parameters
    ----------
    robot : Robot
    s : array_like, shape (2n + 3,)
        Mixed coordinates [phi, theta, x, y, psi], rad and m.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        phi (n,), theta (n,) and the pose (3,).
    """
    n = robot.n
    return s[:n], s[n:2 * n], s[2 * n:]


def mass_matrix_mixed(robot: Robot, s) -> np.ndarray:
    """M(s), (2n + 3) square, of the Lagrange equations of mixed type.

    Leg kinetic energy: 1/2 J1 phi'^2 + 1/2 J2 theta'^2 + h cos(theta - phi) phi' theta' with
    J1 = i1 + m1 c1^2 + rotor_inertia + m2 l1^2, J2 = i2 + m2 c2^2, h = m2 l1 c2; platform
    1/2 m (x'^2 + y'^2) + 1/2 I psi'^2.

    Parameters
    ----------
    robot : Robot
    s : array_like, shape (2n + 3,)
        Mixed coordinates [phi, theta, x, y, psi], rad and m.

    Returns
    -------
    numpy.ndarray, shape (2n + 3, 2n + 3)
    """
    n = robot.n
    phi, theta, _ = split(robot, np.asarray(s, dtype=float))
    m = np.zeros((2 * n + 3, 2 * n + 3))
    idx = np.arange(n)
    m[idx, idx] = robot._j1
    m[n + idx, n + idx] = robot._j2
    c = robot._h * np.cos(theta - phi)
    m[idx, n + idx] = c
    m[n + idx, idx] = c
    m[2 * n:, 2 * n:] = np.diag(robot._mp)
    return m


def forces_mixed(robot: Robot, s, sd) -> np.ndarray:
    """g(s, s'): centrifugal/Coriolis and gravity generalised forces, (2n + 3,).

    g_phi = h sin(theta - phi) theta'^2 + (m1 c1 + m2 l1) perp(e1) . g,
    g_theta = -h sin(theta - phi) phi'^2 + m2 c2 perp(e2) . g,  g_platform = [m g, 0].

    Parameters
    ----------
    robot : Robot
    s : array_like, shape (2n + 3,)
        Mixed coordinates [phi, theta, x, y, psi], rad and m.
    sd : array_like, shape (2n + 3,)
        Their time derivatives.

    Returns
    -------
    numpy.ndarray, shape (2n + 3,)
    """
    n = robot.n
    phi, theta, _ = split(robot, np.asarray(s, dtype=float))
    phid, thetad, _ = split(robot, np.asarray(sd, dtype=float))
    hs = robot._h * np.sin(theta - phi)
    out = np.empty(2 * n + 3)
    out[:n] = hs * thetad**2
    out[n:2 * n] = -hs * phid**2
    gx, gy = robot.gravity
    out[2 * n:] = (robot.platform_mass * gx, robot.platform_mass * gy, 0.0)
    if gx or gy:
        out[:n] += (robot.m1 * robot.c1 + robot.m2 * robot.l1) * (-np.sin(phi) * gx
                                                                  + np.cos(phi) * gy)
        out[n:2 * n] += robot.m2 * robot.c2 * (-np.sin(theta) * gx + np.cos(theta) * gy)
    return out


def constraints(robot: Robot, s) -> np.ndarray:
    """Phi(s), (2n,): leg i gives A_i + l1 e(phi_i) + l2 e(theta_i) - E - R(psi) p_i.

    Parameters
    ----------
    robot : Robot
    s : array_like, shape (2n + 3,)
        Mixed coordinates [phi, theta, x, y, psi], rad and m.

    Returns
    -------
    numpy.ndarray, shape (2n,)
        Phi(s), m (0 on the constraint manifold).
    """
    phi, theta, pose = split(robot, np.asarray(s, dtype=float))
    e1 = np.stack((np.cos(phi), np.sin(phi)), axis=-1)
    e2 = np.stack((np.cos(theta), np.sin(theta)), axis=-1)
    r = (robot.base + robot.l1[:, None] * e1 + robot.l2[:, None] * e2 - pose[:2]
         - robot.anchors(pose))
    return r.reshape(-1)


def constraint_jacobian(robot: Robot, s) -> np.ndarray:
    """Phi_s(s) = dPhi/ds, (2n, 2n + 3).

    Parameters
    ----------
    robot : Robot
    s : array_like, shape (2n + 3,)
        Mixed coordinates [phi, theta, x, y, psi], rad and m.

    Returns
    -------
    numpy.ndarray, shape (2n, 2n + 3)
        Phi_s.
    """
    n = robot.n
    phi, theta, pose = split(robot, np.asarray(s, dtype=float))
    jac = np.zeros((2 * n, 2 * n + 3))
    rows = 2 * np.arange(n)
    jac[rows, np.arange(n)] = -robot.l1 * np.sin(phi)
    jac[rows + 1, np.arange(n)] = robot.l1 * np.cos(phi)
    jac[rows, n + np.arange(n)] = -robot.l2 * np.sin(theta)
    jac[rows + 1, n + np.arange(n)] = robot.l2 * np.cos(theta)
    jac[rows, 2 * n] = -1.0
    jac[rows + 1, 2 * n + 1] = -1.0
    rp = robot.anchors(pose)
    jac[rows, 2 * n + 2] = rp[:, 1]
    jac[rows + 1, 2 * n + 2] = -rp[:, 0]
    return jac


def constraint_bias(robot: Robot, s, sd) -> np.ndarray:
    """(d/dt Phi_s) s', (2n,): the velocity-product terms of the constraint acceleration.

    Leg i: -l1 e(phi) phi'^2 - l2 e(theta) theta'^2 + R(psi) p_i psi'^2.

    Parameters
    ----------
    robot : Robot
    s : array_like, shape (2n + 3,)
        Mixed coordinates [phi, theta, x, y, psi], rad and m.
    sd : array_like, shape (2n + 3,)
        Their time derivatives.

    Returns
    -------
    numpy.ndarray, shape (2n,)
    """
    phi, theta, pose = split(robot, np.asarray(s, dtype=float))
    phid, thetad, posed = split(robot, np.asarray(sd, dtype=float))
    e1 = np.stack((np.cos(phi), np.sin(phi)), axis=-1)
    e2 = np.stack((np.cos(theta), np.sin(theta)), axis=-1)
    r = (-robot.l1[:, None] * e1 * (phid**2)[:, None]
         - robot.l2[:, None] * e2 * (thetad**2)[:, None]
         + robot.anchors(pose) * posed[2] ** 2)
    return r.reshape(-1)


def input_matrix(robot: Robot) -> np.ndarray:
    """T = [I_n; 0], (2n + 3, n): the drive torques act on the phi coordinates.

    Parameters
    ----------
    robot : Robot

    Returns
    -------
    numpy.ndarray, shape (2n + 3, n)
    """
    return np.vstack((np.eye(robot.n), np.zeros((robot.n + 3, robot.n))))


def mixed_acceleration(robot: Robot, s, sd, u, *,
                       baumgarte: tuple[float, float] = (0.0, 0.0)):
    """Solve the index-1 form of the mixed equations for (s'', lambda).

        [M      Phi_s^T] [ s''   ]   [ g + T u                                   ]
        [Phi_s  0      ] [-lambda] = [ -(Phi_s)' s' - 2 a Phi_s s' - b^2 Phi     ]

    with Baumgarte parameters ``(a, b)`` (1/s) stabilising the constraint drift.

    Parameters
    ----------
    robot : Robot
    s : array_like, shape (2n + 3,)
        Mixed coordinates [phi, theta, x, y, psi], rad and m.
    sd : array_like, shape (2n + 3,)
        Their time derivatives.
    u : array_like, shape (n,)
        Drive torques, N m.
    baumgarte : (float, float)
        Baumgarte gains (alpha, beta) of the constraint stabilisation.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        s'' (2n + 3,) and the multipliers lambda (2n,).
    """
    n = robot.n
    s = np.asarray(s, dtype=float)
    sd = np.asarray(sd, dtype=float)
    m = mass_matrix_mixed(robot, s)
    phi_s = constraint_jacobian(robot, s)
    rhs_q = forces_mixed(robot, s, sd)
    rhs_q[:n] += u
    a, b = baumgarte
    rhs_c = (-constraint_bias(robot, s, sd) - 2 * a * (phi_s @ sd)
             - b * b * constraints(robot, s))
    k = np.block([[m, phi_s.T], [phi_s, np.zeros((2 * n, 2 * n))]])
    sol = np.linalg.solve(k, np.concatenate((rhs_q, rhs_c)))
    return sol[:2 * n + 3], -sol[2 * n + 3:]
