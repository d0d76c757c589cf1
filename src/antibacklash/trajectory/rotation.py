"""Orientation of a spatial platform: roll-pitch-yaw angles, rotations and their SO(3) error.

The task ``"spatial"`` describes the platform orientation by roll-pitch-yaw angles
``rpy = (rx, ry, rz)`` (rad) as Pinocchio's ``pin.rpy`` uses them, rotations about the fixed
(world) axes x, then y, then z:

    R(rpy) = Rz(rz) Ry(ry) Rx(rx).

The world angular velocity is ``omega = E(rpy) rpy'`` with

    E(rpy) = [[cos rz cos ry, -sin rz, 0],
              [sin rz cos ry,  cos rz, 0],
              [-sin ry,        0,      1]],     det E = cos ry,

(:func:`rpy_jacobian`, Pinocchio's ``computeRpyJacobian(rpy, WORLD)``), so the angles are
singular at ``ry = +-pi/2`` (rx and rz then turn about the same axis); the example paths keep
``|ry| < 30 deg``. The orientation error of a pose is not a difference of angles but the rotation
vector of ``R_d^T R`` (the SO(3) logarithm, rad, in the desired frame; :func:`log_error`); the
controllers take it into the rate space of the angles by :func:`rpy_error`.

Every function is vectorised over leading axes (rows of poses). SciPy's
:class:`scipy.spatial.transform.Rotation` does the conversions, logarithms and slerp.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["rotation_matrix", "rpy_from_matrix", "log_error", "rpy_error", "slerp",
           "rpy_jacobian", "rpy_jacobian_derivative", "rpy_rates"]

#: The Euler sequence of ``pin.rpy`` in SciPy's notation: extrinsic x, y, z.
SEQUENCE = "xyz"


def _rotations(rpy) -> tuple[Rotation, tuple[int, ...]]:
    a = np.asarray(rpy, dtype=float)
    if a.shape[-1:] != (3,):
        raise ValueError(f"rpy: expected 3 angles (rx, ry, rz) on the last axis, got shape "
                         f"{a.shape}")
    return Rotation.from_euler(SEQUENCE, a.reshape(-1, 3)), a.shape[:-1]


def rotation_matrix(rpy) -> np.ndarray:
    """The rotation matrix ``R = Rz(rz) Ry(ry) Rx(rx)`` of roll-pitch-yaw angles.

    Parameters
    ----------
    rpy : array_like, shape (..., 3)
        ``(rx, ry, rz)``, rad.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        Rotation from the platform frame to the world frame.
    """
    rot, lead = _rotations(rpy)
    return rot.as_matrix().reshape(lead + (3, 3))


def rpy_from_matrix(matrix) -> np.ndarray:
    """Roll-pitch-yaw angles of a rotation matrix, the inverse of :func:`rotation_matrix`.

    ``ry`` in ``[-pi/2, pi/2]``, ``rx`` and ``rz`` in ``(-pi, pi]`` (``pin.rpy.matrixToRpy``).

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``(rx, ry, rz)``, rad.
    """
    r = np.asarray(matrix, dtype=float)
    if r.shape[-2:] != (3, 3):
        raise ValueError(f"matrix: expected 3 x 3 matrices on the last axes, got shape {r.shape}")
    rot = Rotation.from_matrix(r.reshape(-1, 3, 3))
    return rot.as_euler(SEQUENCE).reshape(r.shape[:-2] + (3,))


def log_error(rpy_d, rpy) -> np.ndarray:
    """The orientation error: the rotation vector of ``R_d^T R`` (the SO(3) logarithm).

    ``R = R_d Exp(e)``: ``e`` is the rotation, in the desired platform frame, that takes the
    desired orientation to the actual one; ``|e|`` (rad, at most pi) is the angle between them.

    Parameters
    ----------
    rpy_d : array_like, shape (..., 3)
        Desired roll-pitch-yaw angles, rad.
    rpy : array_like, shape (..., 3)
        Actual roll-pitch-yaw angles, rad (broadcast against ``rpy_d``).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``e = log(R_d^T R)``, rad.
    """
    a, b = np.broadcast_arrays(np.asarray(rpy_d, dtype=float), np.asarray(rpy, dtype=float))
    rd, lead = _rotations(a)
    r, _ = _rotations(b)
    return (rd.inv() * r).as_rotvec().reshape(lead + (3,))


def rpy_jacobian(rpy) -> np.ndarray:
    """``E(rpy)`` with ``omega = E rpy'``, the world angular velocity (module notes).

    Parameters
    ----------
    rpy : array_like, shape (..., 3)
        ``(rx, ry, rz)``, rad.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        Dimensionless; singular at ``ry = +-pi/2`` (``det E = cos ry``).
    """
    a = np.asarray(rpy, dtype=float)
    cy, sy = np.cos(a[..., 1]), np.sin(a[..., 1])
    cz, sz = np.cos(a[..., 2]), np.sin(a[..., 2])
    zero, one = np.zeros_like(cy), np.ones_like(cy)
    rows = (np.stack((cz * cy, -sz, zero), -1), np.stack((sz * cy, cz, zero), -1),
            np.stack((-sy, zero, one), -1))
    return np.stack(rows, axis=-2)


def rpy_jacobian_derivative(rpy, rpy_dot) -> np.ndarray:
    """The time derivative ``E'`` of :func:`rpy_jacobian` along ``rpy'``.

    ``omega' = E rpy'' + E' rpy'`` (Pinocchio's ``computeRpyJacobianTimeDerivative(rpy, rpy',
    WORLD)``).

    Parameters
    ----------
    rpy : array_like, shape (..., 3)
        rad.
    rpy_dot : array_like, shape (..., 3)
        rad/s.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        1/s.
    """
    a = np.asarray(rpy, dtype=float)
    d = np.asarray(rpy_dot, dtype=float)
    cy, sy = np.cos(a[..., 1]), np.sin(a[..., 1])
    cz, sz = np.cos(a[..., 2]), np.sin(a[..., 2])
    dy, dz = d[..., 1], d[..., 2]
    zero = np.zeros_like(cy + dy)
    rows = (np.stack((-sz * cy * dz - cz * sy * dy, -cz * dz, zero), -1),
            np.stack((cz * cy * dz - sz * sy * dy, -sz * dz, zero), -1),
            np.stack((-cy * dy, zero, zero), -1))
    return np.stack(rows, axis=-2)


def rpy_rates(rpy, omega, alpha=None):
    """Angle rates from the world angular velocity (and acceleration):
    ``rpy' = E^-1 omega``, ``rpy'' = E^-1 (alpha - E' rpy')``.

    Parameters
    ----------
    rpy : array_like, shape (..., 3)
        rad.
    omega : array_like, shape (..., 3)
        World angular velocity, rad/s (or per unit of any other parameter, rad/m).
    alpha : array_like, shape (..., 3), optional
        World angular acceleration, rad/s^2.

    Returns
    -------
    numpy.ndarray or (numpy.ndarray, numpy.ndarray)
        ``rpy'`` (rad/s), and ``rpy''`` (rad/s^2) when ``alpha`` is given.
    """
    e = rpy_jacobian(rpy)
    rate = np.linalg.solve(e, np.asarray(omega, dtype=float)[..., None])[..., 0]
    if alpha is None:
        return rate
    rhs = np.asarray(alpha, dtype=float) - np.einsum(
        "...ij,...j->...i", rpy_jacobian_derivative(rpy, rate), rate)
    return rate, np.linalg.solve(e, rhs[..., None])[..., 0]


def rpy_error(rpy_d, rpy) -> np.ndarray:
    """The SO(3) error in the rate space of the angles: ``E(rpy)^-1 R_d log(R_d^T R)``.

    ``R_d log(R_d^T R) = log(R R_d^T)`` is the error as a world rotation vector; ``E^-1`` takes it
    to the angles, so that for a small error it equals ``rpy - rpy_d`` to first order, without
    the wrap of an angle difference at +-pi and exactly along the rotation's axis. The
    controllers' orientation feedback (docs/design.md, section 6).

    Parameters
    ----------
    rpy_d : array_like, shape (..., 3)
        Desired angles, rad.
    rpy : array_like, shape (..., 3)
        Actual angles, rad.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        rad.
    """
    e = log_error(rpy_d, rpy)
    world = np.einsum("...ij,...j->...i", rotation_matrix(rpy_d), e)
    return rpy_rates(np.broadcast_to(np.asarray(rpy, dtype=float), world.shape), world)


def slerp(rpy_a, rpy_b, u) -> np.ndarray:
    """Spherical linear interpolation between two orientations:
    ``R(u) = R_a Exp(u log(R_a^T R_b))``, the shortest rotation at a constant angular rate.

    Parameters
    ----------
    rpy_a, rpy_b : array_like, shape (3,)
        The orientations at ``u = 0`` and ``u = 1``, rad.
    u : float or array_like
        Fractions in ``[0, 1]``.

    Returns
    -------
    numpy.ndarray, shape (3,) or u.shape + (3,)
        Roll-pitch-yaw angles, rad.
    """
    from scipy.spatial.transform import Slerp

    ends = Rotation.from_euler(SEQUENCE, np.stack((np.asarray(rpy_a, float),
                                                   np.asarray(rpy_b, float))))
    u = np.asarray(u, dtype=float)
    out = Slerp([0.0, 1.0], ends)(np.clip(u.reshape(-1), 0.0, 1.0)).as_euler(SEQUENCE)
    return out.reshape(u.shape + (3,))
