"""An analytic robot of the robot interface, for the tests of the generic (NumPy) paths.

:class:`PointMassRobot`: a point mass (platform, task x, y; m = 2) pushed and pulled by n
massless prismatic legs from base anchors ``A_i``. Leg i's drive is its length
``L_i = |p - A_i|`` (m) and its effort a force ``u_i`` (N) along ``e_i = (p - A_i) / L_i``.
With a drive-side (rotor) mass ``D_i`` (kg) moving with each leg length, the kinetic energy is
``1/2 M |p'|^2 + 1/2 L'^T D L'`` with ``L' = J_a p'`` (``J_a`` rows ``e_i^T``), so

    M_r = M I + J_a^T D J_a,    M_r p'' + J_a^T D (J_a' p') - M g = J_a^T u,
    (J_a' p')_i = (|p'|^2 - (e_i . p')^2) / L_i,

and ``B = M_r^-1 J_a^T``, ``f = M_r^-1 (J_a^T D J_a' p' - M g)``. Without drive mass
``B = [e_1 .. e_n] / M`` and ``f = -g``.

:class:`RigidBodyRobot`: a rigid body (task "spatial": position p and roll-pitch-yaw angles,
m = 6) on n massless prismatic legs from base anchors ``A_i`` to body points ``r_i`` (body frame).
Leg i's length is ``L_i = |p + R r_i - A_i|``, its force ``u_i`` acts along
``e_i = (p + R r_i - A_i) / L_i`` at ``R r_i``. Newton-Euler in world coordinates, with
``omega = E(rpy) rpy'`` and ``I_w = R I_b R^T``:

    M p'' = sum u_i e_i + M g,      I_w omega' + omega x I_w omega = sum u_i (R r_i) x e_i,
    rpy'' = E^-1 (omega' - E' rpy'),

so ``B = [[W_f / M], [E^-1 I_w^-1 W_t]]`` (``W_f``, ``W_t`` the columns ``e_i`` and
``(R r_i) x e_i``), ``f = [-g, E^-1 (I_w^-1 (omega x I_w omega) + E' rpy')]``, exactly;
``J_a = [e_i^T, ((R r_i) x e_i)^T E]`` (``L' = J_a y'``) and ``M_r = diag(M I, E^T I_w E)``
with ``B = M_r^-1 J_a^T``.
"""

from __future__ import annotations

import math

import numpy as np

from antibacklash.errors import ArgumentError, UnreachablePoseError
from antibacklash.robot import TASKS, Drive


class PointMassRobot:
    """A point mass in the plane on n prismatic legs (see the module text)."""

    task = TASKS["planar-xy"]

    def __init__(self, anchors, mass: float = 2.0, drive_inertia=0.0, gravity=(0.0, 0.0),
                 name: str = "point mass", min_length: float = 0.05):
        self.anchors = np.asarray(anchors, dtype=float)
        self.mass = float(mass)
        self.drive_inertia = np.broadcast_to(np.asarray(drive_inertia, float),
                                             (len(self.anchors),)).copy()
        self.gravity = np.asarray(gravity, dtype=float)
        self.name = name
        self.min_length = min_length
        self.drives = tuple(Drive(f"leg{i + 1}", "prismatic") for i in range(len(self.anchors)))
        self.home = np.zeros(2)

    @classmethod
    def regular(cls, n: int, radius: float = 1.0, **kwargs) -> PointMassRobot:
        a = -0.5 * math.pi + 2 * math.pi * np.arange(n) / n + 0.3
        return cls(radius * np.column_stack((np.cos(a), np.sin(a))), **kwargs)

    m = property(lambda self: 2)
    n = property(lambda self: len(self.anchors))
    redundancy = property(lambda self: self.n - 2)

    # ------------------------------------------------------------------ kinematics
    def _legs(self, pose):
        p = np.asarray(pose, dtype=float)
        if p.shape != (2,) or not np.isfinite(p).all():
            raise ArgumentError(f"pose: expected 2 finite values (x, y), got {p}")
        d = p - self.anchors
        length = np.hypot(d[:, 0], d[:, 1])
        short = np.flatnonzero(length < self.min_length)
        if short.size:
            raise UnreachablePoseError([*p, 0.0], int(short[0]),
                                       f"leg shorter than {self.min_length} m")
        return length, d / length[:, None]

    def check_reach(self, pose) -> None:
        self._legs(pose)

    def drive_positions(self, pose) -> np.ndarray:
        return self._legs(pose)[0]

    def actuator_jacobian(self, pose) -> np.ndarray:
        return self._legs(pose)[1]

    def drive_velocity(self, pose, velocity) -> np.ndarray:
        return self.actuator_jacobian(pose) @ np.asarray(velocity, float)

    def forward_kinematics(self, drives, guess=None) -> np.ndarray:
        q = np.asarray(drives, dtype=float)
        y = np.array(self.home if guess is None else guess, dtype=float)
        for _ in range(50):
            length, e = self._legs(y)
            dy = np.linalg.lstsq(e, q - length, rcond=None)[0]
            y = y + dy
            if np.linalg.norm(dy) < 1e-13:
                return y
        raise UnreachablePoseError([*y, 0.0], None, "forward kinematics did not converge")

    def null_space(self, pose) -> np.ndarray:
        ja = self.actuator_jacobian(pose)
        if self.n == 3:  # cofactors: smooth in the pose, so its signs mean something
            cof = np.array([(-1) ** j * np.linalg.det(np.delete(ja, j, axis=0))
                            for j in range(3)])
            return (cof / np.linalg.norm(cof))[:, None]
        _, _, vt = np.linalg.svd(ja.T)
        return vt[2:].T.copy()

    def null_sign_pattern(self, pose, tol: float = 1e-9):
        if self.redundancy != 1:
            return None
        v = self.null_space(pose)[:, 0]
        return np.where(np.abs(v) > tol, np.sign(v), 0.0)

    # ------------------------------------------------------------------ dynamics
    def mass_matrix(self, pose) -> np.ndarray:
        e = self.actuator_jacobian(pose)
        return self.mass * np.eye(2) + e.T @ (self.drive_inertia[:, None] * e)

    def dynamics(self, pose, velocity):
        length, e = self._legs(pose)
        v = np.asarray(velocity, dtype=float)
        mr = self.mass * np.eye(2) + e.T @ (self.drive_inertia[:, None] * e)
        jd = (v @ v - (e @ v) ** 2) / length
        h = e.T @ (self.drive_inertia * jd) - self.mass * self.gravity
        solve = np.linalg.solve(mr, np.column_stack((e.T, h)))
        return solve[:, -1], solve[:, :-1]

    def acceleration(self, pose, velocity, u) -> np.ndarray:
        f, b = self.dynamics(pose, velocity)
        return b @ np.asarray(u, dtype=float) - f

    def kinetic_energy(self, pose, velocity) -> float:
        v = np.asarray(velocity, dtype=float)
        return 0.5 * float(v @ self.mass_matrix(pose) @ v)

    def link_side(self) -> PointMassRobot:
        if not self.drive_inertia.any():
            return self
        return PointMassRobot(self.anchors, self.mass, 0.0, self.gravity, self.name,
                              self.min_length)

    # ------------------------------------------------------------------ description
    def describe(self) -> dict:
        return {"type": "point-mass", "name": self.name, "m": 2, "n": self.n,
                "task": [c.name for c in self.task], "drive_kinds": ["prismatic"] * self.n,
                "source": None}

    def segments(self, pose) -> list[np.ndarray]:
        p = np.asarray(pose, dtype=float)
        return [np.stack((a, p)) for a in self.anchors]

    def packed(self, *, rotor_inertia: bool = True):
        return None


class Unpacked:
    """A robot seen only through the interface: every member of ``robot`` except its compiled
    form (``packed()`` is None), so the plants take their generic NumPy paths."""

    def __init__(self, robot):
        self._robot = robot

    def __getattr__(self, name):
        return getattr(self._robot, name)

    def packed(self, *, rotor_inertia: bool = True):
        return None

    def link_side(self):
        return Unpacked(self._robot.link_side())


def rotation_matrix(rpy) -> np.ndarray:
    """R = Rz(rz) Ry(ry) Rx(rx) of one pose (written out, independent of the package)."""
    cx, cy, cz = (math.cos(v) for v in rpy)
    sx, sy, sz = (math.sin(v) for v in rpy)
    return np.array([[cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
                     [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
                     [-sy, cy * sx, cy * cx]])


def rpy_jacobian(rpy) -> np.ndarray:
    """E with omega = E rpy' (world angular velocity) of one pose."""
    cy, sy, cz, sz = math.cos(rpy[1]), math.sin(rpy[1]), math.cos(rpy[2]), math.sin(rpy[2])
    return np.array([[cz * cy, -sz, 0.0], [sz * cy, cz, 0.0], [-sy, 0.0, 1.0]])


def rpy_jacobian_derivative(rpy, rate) -> np.ndarray:
    """dE/dt along rpy' = rate."""
    cy, sy, cz, sz = math.cos(rpy[1]), math.sin(rpy[1]), math.cos(rpy[2]), math.sin(rpy[2])
    dy, dz = rate[1], rate[2]
    return np.array([[-sz * cy * dz - cz * sy * dy, -cz * dz, 0.0],
                     [cz * cy * dz - sz * sy * dy, -sz * dz, 0.0],
                     [-cy * dy, 0.0, 0.0]])


def _cross(a, b):
    """Row-wise (or 1-D) cross products, without np.cross's overhead."""
    return np.stack((a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]), axis=-1)


class RigidBodyRobot:
    """A rigid body in space on n prismatic legs (see the module text); task "spatial"."""

    task = TASKS["spatial"]

    def __init__(self, base, body, mass: float = 5.0, inertia=(0.05, 0.05, 0.08),
                 gravity=(0.0, 0.0, 0.0), home=(0.0, 0.0, 0.5, 0.0, 0.0, 0.0),
                 name: str = "rigid body", min_length: float = 0.05):
        self.base = np.asarray(base, dtype=float)
        self.body = np.asarray(body, dtype=float)
        self.mass = float(mass)
        self.inertia = np.diag(np.asarray(inertia, dtype=float))
        self.gravity = np.asarray(gravity, dtype=float)
        self.home = np.asarray(home, dtype=float)
        self.name = name
        self.min_length = min_length
        self.drive_inertia = np.zeros(len(self.base))
        self.drives = tuple(Drive(f"leg{i + 1}", "prismatic") for i in range(len(self.base)))

    @classmethod
    def eight_legs(cls, **kwargs) -> RigidBodyRobot:
        """Eight legs, anchors on two circles at irregular angles and heights (rank 6)."""
        a = 2 * math.pi * np.arange(8) / 8 + np.array([0.1, -0.2, 0.25, 0.0, -0.1, 0.3, -0.25, 0.15])
        b = a + np.array([0.6, -0.5, 0.7, -0.6, 0.5, -0.7, 0.55, -0.45])
        zb = np.array([0.0, 0.05, -0.03, 0.02, 0.04, -0.05, 0.01, -0.02])
        zp = np.array([0.02, -0.03, 0.04, -0.01, 0.03, -0.04, 0.0, 0.05])
        base = np.column_stack((0.6 * np.cos(a), 0.6 * np.sin(a), zb))
        body = np.column_stack((0.2 * np.cos(b), 0.2 * np.sin(b), zp))
        return cls(base, body, **kwargs)

    m = property(lambda self: 6)
    n = property(lambda self: len(self.base))
    redundancy = property(lambda self: self.n - 6)

    # ------------------------------------------------------------------ kinematics
    def _legs(self, pose):
        y = np.asarray(pose, dtype=float)
        if y.shape != (6,) or not np.isfinite(y).all():
            raise ArgumentError(f"pose: expected 6 finite values (x, y, z, rx, ry, rz), got {y}")
        rot = rotation_matrix(y[3:])
        arm = self.body @ rot.T                       # R r_i, (n, 3)
        d = y[:3] + arm - self.base
        length = np.sqrt(np.einsum("ij,ij->i", d, d))
        short = np.flatnonzero(length < self.min_length)
        if short.size:
            raise UnreachablePoseError(y, int(short[0]), f"leg shorter than {self.min_length} m")
        return length, d / length[:, None], arm, rot

    def _wrench(self, pose):
        _, e, arm, rot = self._legs(pose)
        return e.T, _cross(arm, e).T, rot

    def check_reach(self, pose) -> None:
        self._legs(pose)

    def drive_positions(self, pose) -> np.ndarray:
        return self._legs(pose)[0]

    def actuator_jacobian(self, pose) -> np.ndarray:
        wf, wt, _ = self._wrench(pose)
        return np.hstack((wf.T, wt.T @ rpy_jacobian(np.asarray(pose, float)[3:])))

    def drive_velocity(self, pose, velocity) -> np.ndarray:
        return self.actuator_jacobian(pose) @ np.asarray(velocity, float)

    def forward_kinematics(self, drives, guess=None) -> np.ndarray:
        q = np.asarray(drives, dtype=float)
        y = np.array(self.home if guess is None else guess, dtype=float)
        for _ in range(50):
            dy = np.linalg.lstsq(self.actuator_jacobian(y), q - self.drive_positions(y),
                                 rcond=None)[0]
            y = y + dy
            if np.linalg.norm(dy) < 1e-13:
                return y
        raise UnreachablePoseError(y, None, "forward kinematics did not converge")

    def null_space(self, pose) -> np.ndarray:
        wf, wt, _ = self._wrench(pose)
        _, _, vt = np.linalg.svd(np.vstack((wf, wt)))
        return vt[6:].T.copy()

    def null_sign_pattern(self, pose, tol: float = 1e-9):
        if self.redundancy != 1:
            return None
        v = self.null_space(pose)[:, 0]
        return np.where(np.abs(v) > tol, np.sign(v), 0.0)

    # ------------------------------------------------------------------ dynamics
    def mass_matrix(self, pose) -> np.ndarray:
        y = np.asarray(pose, dtype=float)
        rot = rotation_matrix(y[3:])
        e = rpy_jacobian(y[3:])
        out = np.zeros((6, 6))
        out[:3, :3] = self.mass * np.eye(3)
        out[3:, 3:] = e.T @ rot @ self.inertia @ rot.T @ e
        return out

    def dynamics(self, pose, velocity):
        y, v = np.asarray(pose, dtype=float), np.asarray(velocity, dtype=float)
        wf, wt, rot = self._wrench(y)
        e = rpy_jacobian(y[3:])
        iw = rot @ self.inertia @ rot.T
        omega = e @ v[3:]
        rhs = np.linalg.solve(iw, np.column_stack((wt, _cross(omega, iw @ omega))))
        rhs[:, -1] += rpy_jacobian_derivative(y[3:], v[3:]) @ v[3:]
        rot_part = np.linalg.solve(e, rhs)
        b = np.vstack((wf / self.mass, rot_part[:, :-1]))
        return np.concatenate((-self.gravity, rot_part[:, -1])), b

    def acceleration(self, pose, velocity, u) -> np.ndarray:
        f, b = self.dynamics(pose, velocity)
        return b @ np.asarray(u, dtype=float) - f

    def kinetic_energy(self, pose, velocity) -> float:
        v = np.asarray(velocity, dtype=float)
        return 0.5 * float(v @ self.mass_matrix(pose) @ v)

    def link_side(self) -> RigidBodyRobot:
        return self

    # ------------------------------------------------------------------ description
    def describe(self) -> dict:
        return {"type": "rigid-body", "name": self.name, "m": 6, "n": self.n,
                "task": [c.name for c in self.task], "drive_kinds": ["prismatic"] * self.n,
                "source": None}

    def segments(self, pose) -> list[np.ndarray]:
        y = np.asarray(pose, dtype=float)
        ends = y[:3] + self.body @ rotation_matrix(y[3:]).T
        return [np.stack((a, p)) for a, p in zip(self.base, ends)]

    def packed(self, *, rotor_inertia: bool = True):
        return None


def _rpy_matrix(rpy) -> np.ndarray:
    """R = Rz(rz) Ry(ry) Rx(rx) (the roll-pitch-yaw angles of Pinocchio's ``pin.rpy``)."""
    rx, ry, rz = (float(v) for v in rpy)
    cx, sx, cy, sy, cz, sz = (math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry),
                              math.cos(rz), math.sin(rz))
    return np.array([[cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
                     [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
                     [-sy, cy * sx, cy * cx]])


class PlatformRobot:
    """A rigid platform in space on n prismatic legs, for the drawings (kinematics only).

    Leg i runs from the base anchor ``a_i`` to the platform anchor ``p + R b_i`` (R of the
    roll-pitch-yaw angles); its drive is its length. Task ``"spatial"`` (x, y, z, rx, ry, rz;
    m = 6) or, with ``task="translation"``, a point-like platform that does not turn (m = 3).
    ``segments(pose)`` gives one (2, 3) polyline per leg, base to platform, as a URDF robot's
    do for a task other than the planar ones.
    """

    def __init__(self, base, platform, task: str = "spatial", name: str = "hexapod",
                 height: float = 0.5):
        self.base = np.asarray(base, dtype=float)
        self.anchors = np.asarray(platform, dtype=float)
        self.task = TASKS[task]
        self.name = name
        self.drives = tuple(Drive(f"leg{i + 1}", "prismatic") for i in range(len(self.base)))
        self.home = np.zeros(len(self.task))
        self.home[2] = height
        self.gravity = np.array([0.0, 0.0, -9.81])

    @classmethod
    def stewart(cls, n: int = 8, task: str = "spatial", **kwargs) -> PlatformRobot:
        """Base anchors on a circle of 0.5 m at z = 0, platform anchors on one of 0.2 m,
        turned by 30 deg (an eight-leg layout for n = 8)."""
        a = 2 * math.pi * np.arange(n) / n
        base = np.column_stack((0.5 * np.cos(a), 0.5 * np.sin(a), np.zeros(n)))
        b = a + math.pi / 6
        plat = np.column_stack((0.2 * np.cos(b), 0.2 * np.sin(b), np.zeros(n)))
        return cls(base, plat, task, **kwargs)

    m = property(lambda self: len(self.task))
    n = property(lambda self: len(self.base))
    redundancy = property(lambda self: self.n - self.m)

    def _tips(self, pose) -> np.ndarray:
        y = np.asarray(pose, dtype=float)
        if y.shape != (self.m,) or not np.isfinite(y).all():
            raise ArgumentError(f"pose: expected {self.m} finite values, got {y}")
        rot = _rpy_matrix(y[3:6]) if self.m == 6 else np.eye(3)
        return y[:3] + self.anchors @ rot.T

    def drive_positions(self, pose) -> np.ndarray:
        return np.linalg.norm(self._tips(pose) - self.base, axis=1)

    def describe(self) -> dict:
        return {"type": "platform", "name": self.name, "m": self.m, "n": self.n,
                "task": [c.name for c in self.task], "drive_kinds": ["prismatic"] * self.n,
                "source": None}

    def segments(self, pose) -> list[np.ndarray]:
        return [np.stack((a, tip)) for a, tip in zip(self.base, self._tips(pose))]

    def packed(self, *, rotor_inertia: bool = True):
        return None
