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
:class:`scipy.spatial.transform.Rotation` does the conversion to angles, slerp and the logarithm
of rotations near pi; the rotation matrix, ``E^-1`` and the logarithm below 3 rad are closed
forms in NumPy (and, for the one pose of a control step, compiled with Numba), since the
controllers evaluate them at every step of a 1 kHz loop (one SciPy conversion costs more than
the rest of the orientation error together).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.spatial.transform import Rotation

__all__ = ["orientation_columns", "rotation_matrix", "rpy_from_matrix", "rotation_log", "log_error",
           "rpy_error", "slerp", "rpy_jacobian", "rpy_jacobian_derivative", "rpy_rates"]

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

    With ``c_, s_`` the cosines and sines of the angles::

        R = [[cz cy, cz sy sx - sz cx, cz sy cx + sz sx],
             [sz cy, sz sy sx + cz cx, sz sy cx - cz sx],
             [-sy,   cy sx,            cy cx]]

    Parameters
    ----------
    rpy : array_like, shape (..., 3)
        ``(rx, ry, rz)``, rad.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        Rotation from the platform frame to the world frame.
    """
    a = np.asarray(rpy, dtype=float)
    if a.shape[-1:] != (3,):
        raise ValueError(f"rpy: expected 3 angles (rx, ry, rz) on the last axis, got shape "
                         f"{a.shape}")
    c, s = np.cos(a), np.sin(a)
    cx, cy, cz = c[..., 0], c[..., 1], c[..., 2]
    sx, sy, sz = s[..., 0], s[..., 1], s[..., 2]
    rows = (np.stack((cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx), -1),
            np.stack((sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx), -1),
            np.stack((-sy, cy * sx, cy * cx), -1))
    return np.stack(rows, axis=-2)


#: Below this angle (rad) :func:`rotation_log` uses the closed form, above it SciPy.
_CLOSED_FORM = 3.0


def rotation_log(matrix) -> np.ndarray:
    """The rotation vector ``log(R)`` of rotation matrices (rad, ``|log R| <= pi``).

    ``v = vee(R - R^T) = 2 sin(theta) a``, ``cos(theta) = (tr R - 1) / 2``, so ``log R = theta
    a = theta / (2 sin theta) v`` (the factor 1/2 at theta = 0); rotations within 3 rad of
    the identity use it, the others SciPy's ``Rotation.as_rotvec``.

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        rad.
    """
    r = np.asarray(matrix, dtype=float)
    v = np.stack((r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0],
                  r[..., 1, 0] - r[..., 0, 1]), axis=-1)
    sin2 = np.linalg.norm(v, axis=-1)                       # 2 sin(theta)
    cos2 = r[..., 0, 0] + r[..., 1, 1] + r[..., 2, 2] - 1.0  # 2 cos(theta)
    theta = np.arctan2(sin2, cos2)
    factor = np.where(sin2 > 1e-12, theta / np.where(sin2 > 1e-12, sin2, 1.0), 0.5)
    out = factor[..., None] * v
    far = theta > _CLOSED_FORM
    if np.any(far):
        out[far] = Rotation.from_matrix(r[far].reshape(-1, 3, 3)).as_rotvec()
    return out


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
    rd, r = rotation_matrix(rpy_d), rotation_matrix(rpy)
    return rotation_log(np.swapaxes(rd, -1, -2) @ r)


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
    a = np.asarray(rpy, dtype=float)
    rate = _solve_e(a, np.asarray(omega, dtype=float))
    if alpha is None:
        return rate
    rhs = np.asarray(alpha, dtype=float) - np.einsum(
        "...ij,...j->...i", rpy_jacobian_derivative(a, rate), rate)
    return rate, _solve_e(a, rhs)


@njit(cache=True)
def _matrix_into(rpy, R):
    """:func:`rotation_matrix` of one pose, written into ``R`` (3, 3)."""
    cx, cy, cz = math.cos(rpy[0]), math.cos(rpy[1]), math.cos(rpy[2])
    sx, sy, sz = math.sin(rpy[0]), math.sin(rpy[1]), math.sin(rpy[2])
    R[0, 0], R[0, 1], R[0, 2] = cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx
    R[1, 0], R[1, 1], R[1, 2] = sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx
    R[2, 0], R[2, 1], R[2, 2] = -sy, cy * sx, cy * cx


@njit(cache=True)
def _rpy_error_into(rpy_d, rpy, out) -> bool:
    """:func:`rpy_error` of one pose, compiled, written into ``out`` (3,); False beyond the
    closed form's 3 rad (``out`` then meaningless)."""
    d = np.empty((3, 3))
    r = np.empty((3, 3))
    _matrix_into(rpy_d, d)
    _matrix_into(rpy, r)
    w = np.empty((3, 3))  # R R_d^T
    for i in range(3):
        for j in range(3):
            w[i, j] = r[i, 0] * d[j, 0] + r[i, 1] * d[j, 1] + r[i, 2] * d[j, 2]
    v0, v1, v2 = w[2, 1] - w[1, 2], w[0, 2] - w[2, 0], w[1, 0] - w[0, 1]   # 2 sin(theta) a
    sin2 = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    theta = math.atan2(sin2, w[0, 0] + w[1, 1] + w[2, 2] - 1.0)
    if theta > _CLOSED_FORM:
        return False
    f = theta / sin2 if sin2 > 1e-12 else 0.5
    wx, wy, wz = f * v0, f * v1, f * v2
    cy, sy = math.cos(rpy[1]), math.sin(rpy[1])
    cz, sz = math.cos(rpy[2]), math.sin(rpy[2])
    rx = (cz * wx + sz * wy) / cy
    out[0], out[1], out[2] = rx, -sz * wx + cz * wy, wz + sy * rx
    return True


def _solve_e(rpy: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``E(rpy)^-1 w`` in closed form: the first two rows of E are ``Rz(rz) [cy rx', ry']``, so
    ``rx' = (cz w_x + sz w_y) / cy``, ``ry' = -sz w_x + cz w_y``, ``rz' = w_z + sy rx'``."""
    cy, sy = np.cos(rpy[..., 1]), np.sin(rpy[..., 1])
    cz, sz = np.cos(rpy[..., 2]), np.sin(rpy[..., 2])
    wx, wy, wz = w[..., 0], w[..., 1], w[..., 2]
    rx = (cz * wx + sz * wy) / cy
    return np.stack((rx, -sz * wx + cz * wy, wz + sy * rx), axis=-1)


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
    a, b = np.asarray(rpy_d, dtype=float), np.asarray(rpy, dtype=float)
    if a.shape == b.shape == (3,):  # one pose, a step of a controller: compiled
        one = np.empty(3)
        if _rpy_error_into(a, b, one):
            return one
    rd, r = rotation_matrix(a), rotation_matrix(b)
    world = rotation_log(r @ np.swapaxes(rd, -1, -2))  # log(R R_d^T) = R_d log(R_d^T R)
    return _solve_e(np.broadcast_to(np.asarray(rpy, dtype=float), world.shape), world)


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


def orientation_columns(task) -> slice | None:
    """The columns of the roll-pitch-yaw angles ``(rx, ry, rz)`` in a task, or None.

    Parameters
    ----------
    task : sequence of Coordinate or str
        The robot's task coordinates (or their names).

    Returns
    -------
    slice or None
        ``slice(3, 6)`` for the task "spatial"; None for a task without them (planar: psi is
        one angle about a fixed axis, its difference is its error).
    """
    names = tuple(getattr(c, "name", c) for c in task)
    for j in range(len(names) - 2):
        if names[j:j + 3] == ("rx", "ry", "rz"):
            return slice(j, j + 3)
    return None
