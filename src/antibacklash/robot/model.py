"""The n-RRR planar parallel robot: kinematics and the reduced dynamics (docs/design.md, section 3).

:class:`Robot` is built from the parameters of :mod:`.parameters` (schema, defaults, TOML); its
reduced model runs in the compiled kernels of :mod:`.kernels`, its mixed form lives in
:mod:`.mixed` (the methods of the same names delegate there).

Leg i joins the base point ``A_i`` to the platform anchor ``p_i`` (platform frame) by a driven
revolute joint (angle ``phi_i``, absolute), link 1 (``l1``), a passive elbow, link 2 (``l2``,
absolute angle ``theta_i``) and a passive joint at the platform. The loop closure of leg i is

    Phi_i(s) = A_i + l1 e(phi_i) + l2 e(theta_i) - E - R(psi) p_i = 0,    e(a) = [cos a, sin a].

Two forms of the dynamics are provided and cross-checked by the tests:

* mixed (Lagrange equations of mixed type) in ``s = [phi_1..n, theta_1..n, x, y, psi]``:
  ``M(s) s'' = g(s, s') + Phi_s(s)^T lambda + T u`` with ``T = [I_n; 0]``;
* reduced to the platform pose ``y = [x, y, psi]`` (paper eq. (1)):
  ``y'' = -f(y, y') + B(y) u``, ``B = M_r^-1 J_a^T``, ``M_r = R^T M R``, ``R = ds/dy``.

The reduced model is compiled per leg (:mod:`.kernels`), the mixed form vectorised over the legs
(NumPy); SI units (m, rad, kg, kg m^2, N m).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ArgumentError, ConfigError, RobotConfigError, UnreachablePoseError
from . import kernels as kn
from . import mixed
from .interface import TASKS, Coordinate, Drive
from .parameters import (
    LEG_KEYS,
    default_parameters,
    leg_tables,
    parameters_to_toml,
    read_parameters,
    scaled_parameters,
    validate_parameters,
)

HOME = np.zeros(3)
_dynamics_packed = kn.dynamics_packed  # bound once: Robot.dynamics runs every control period
_empty = np.empty


def _perp(v: np.ndarray) -> np.ndarray:
    """Rotate 2-vectors (last axis) by +90 degrees: perp([a, b]) = [-b, a]."""
    return np.stack((-v[..., 1], v[..., 0]), axis=-1)


@dataclass(frozen=True)
class LegState:
    """Kinematic quantities of all legs at one pose (arrays over legs).

    ``phi``, ``theta`` (n,) joint angles; ``e1``, ``e2`` (n, 2) unit vectors of link 1 and 2;
    ``rp`` (n, 2) anchor vectors R(psi) p_i in the base frame; ``sin_t`` (n,) = sin(theta - phi).
    """

    phi: np.ndarray
    theta: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    rp: np.ndarray
    sin_t: np.ndarray


class Robot:
    """An n-RRR planar parallel robot (n >= 3 legs, redundancy r = n - 3).

    Build one with :meth:`default`, :meth:`from_dict` or :meth:`from_toml`; the parameter schema is
    docs/design.md, section 3 and :meth:`to_dict` returns exactly its keys. It meets
    :class:`~antibacklash.robot.ParallelRobot`: task ``TASKS["planar"]`` (x, y, psi; m = 3),
    n revolute drives ``drive1..drive<n>``, and the compiled form :meth:`packed`.

    Attributes (arrays over the legs): ``base`` (n, 2), ``anchor`` (n, 2), ``l1``, ``l2``, ``m1``,
    ``m2``, ``c1``, ``c2``, ``i1``, ``i2``, ``rotor_inertia``, ``elbow``; ``platform_mass``,
    ``platform_inertia``, ``gravity`` (2,), ``name``; of the interface ``task``, ``drives``,
    ``home`` (the pose (0, 0, 0)), ``drive_inertia`` (= ``rotor_inertia``), ``source``.
    """

    # Per-leg parameter arrays, set in __init__ from LEG_KEYS (module :mod:`.parameters`).
    base: np.ndarray
    anchor: np.ndarray
    l1: np.ndarray
    l2: np.ndarray
    m1: np.ndarray
    m2: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    i1: np.ndarray
    i2: np.ndarray
    rotor_inertia: np.ndarray
    elbow: np.ndarray

    #: The task coordinates (x, y, psi): the n-RRR moves in the plane.
    task: tuple[Coordinate, ...] = TASKS["planar"]

    def __init__(self, params: dict, *, source: str | None = None):
        try:
            p = validate_parameters(params)
        except ConfigError as exc:
            raise (exc.with_source(source) if source else exc) from None
        self.name: str = p["name"]
        self.source = source
        self.gravity = np.array(p["gravity"], dtype=float)
        self.platform_mass = float(p["platform"]["mass"])
        self.platform_inertia = float(p["platform"]["inertia"])
        legs = p["legs"]
        self.n = len(legs)
        for key in LEG_KEYS:
            setattr(self, key, np.array([leg[key] for leg in legs], dtype=float))
        self.drives: tuple[Drive, ...] = tuple(Drive(f"drive{i + 1}", "revolute")
                                               for i in range(self.n))
        self._link_side: Robot | None = None
        #: The home pose (0, 0, 0), m and rad (read-only); the drive-side inertia, kg m^2.
        self.home = HOME.copy()
        self.home.flags.writeable = False
        self.drive_inertia: np.ndarray = self.rotor_inertia
        # Inertia of link 1 (+ rotor) about the drive axis, link 2 about its own centre of mass,
        # coupling coefficient h = m2 l1 c2 of the leg's kinetic energy (see mass_matrix).
        self._j1 = self.i1 + self.m1 * self.c1**2 + self.rotor_inertia + self.m2 * self.l1**2
        self._j2 = self.i2 + self.m2 * self.c2**2
        self._h = self.m2 * self.l1 * self.c2
        self._mp = np.array([self.platform_mass, self.platform_mass, self.platform_inertia])
        # Packed parameters of the compiled kernels (column layout in :mod:`.kernels`).
        packed = np.empty((self.n, kn.NCOL))
        packed[:, [kn.BX, kn.BY]] = self.base
        packed[:, [kn.AX, kn.AY]] = self.anchor
        packed[:, kn.L1], packed[:, kn.L2], packed[:, kn.ELBOW] = self.l1, self.l2, self.elbow
        packed[:, kn.J1], packed[:, kn.J2], packed[:, kn.H] = self._j1, self._j2, self._h
        packed[:, kn.G1] = self.m1 * self.c1 + self.m2 * self.l1
        packed[:, kn.G2] = self.m2 * self.c2
        packed.flags.writeable = False
        self._legs = packed
        self._plat = np.concatenate((self._mp, self.gravity))
        self._plat.flags.writeable = False
        # The model argument of dynamics_packed, and its output's layout: B (3, n), then f (3,).
        self._model = kn.pack_model(self._legs, self._plat)
        self._b_size, self._b_shape, self._out_size = 3 * self.n, (3, self.n), 3 * self.n + 3
        try:
            self.inverse_kinematics(HOME)
        except UnreachablePoseError as exc:
            leg = exc.leg if exc.leg is not None else 0  # leg_state always names the leg
            err = RobotConfigError(f"legs[{leg}]", "a robot that reaches the home pose (0, 0, 0)",
                                   message=f"home pose (0, 0, 0) is unreachable for leg {leg + 1}")
            raise (err.with_source(source) if source else err) from None

    # ------------------------------------------------------------------ construction and files
    @classmethod
    def default(cls) -> Robot:
        """The 4-RRR robot of docs/design.md, section 3 (the paper's once-redundant example).

        Returns
        -------
        Robot
        """
        return cls(default_parameters())

    @classmethod
    def symmetric(cls, n: int, *, base_radius: float = 0.5 * math.sqrt(2.0),
                  anchor_radius: float = 0.1, gravity=(0.0, 0.0), name: str | None = None,
                  start_angle: float = -0.75 * math.pi) -> Robot:
        """A symmetric n-RRR robot: the default robot's legs, ``n`` of them at equal angles.

        Leg ``i`` (from 0) has its base at ``base_radius (cos a_i, sin a_i)`` and its platform
        anchor at ``anchor_radius (cos a_i, sin a_i)`` (m) with ``a_i = start_angle + 2 pi i / n``
        (rad), and the default robot's links, masses and inertias; platform 5 kg, 0.05 kg m^2;
        ``gravity`` (m/s^2, in the plane of motion). ``symmetric(4)`` is :meth:`default`.

        Parameters
        ----------
        n : int
            Number of legs, >= 3 (redundancy n - 3).
        base_radius, anchor_radius : float
            Radii of the base joints and of the platform anchors, m.
        gravity : (2,) array_like
            Gravity in the plane, m/s^2.
        name : str, optional
            Default ``"<n>-RRR"``.
        start_angle : float
            Angle of leg 1, rad (default -3 pi / 4, the default robot's).

        Returns
        -------
        Robot
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 3:
            raise ArgumentError(f"n: expected an integer number of legs >= 3, got {n!r}")
        d = default_parameters()
        leg = d["legs"][0]
        legs = []
        for i in range(int(n)):
            a = start_angle + 2.0 * math.pi * i / n
            c, s = math.cos(a), math.sin(a)
            legs.append({**leg, "base": [base_radius * c, base_radius * s],
                         "anchor": [anchor_radius * c, anchor_radius * s]})
        d.update(name=name or f"{n}-RRR", gravity=[float(g) for g in gravity], legs=legs)
        return cls(d)

    @classmethod
    def from_dict(cls, d: dict, *, source: str | None = None) -> Robot:
        """Build a robot from a parameter dictionary (schema of docs/design.md, section 3).

        Parameters
        ----------
        d : dict
            The parameters (``name``, ``gravity``, ``platform``, ``legs``).
        source : str, optional
            The file they came from, named in errors.

        Returns
        -------
        Robot

        Raises
        ------
        RobotConfigError
            A missing or invalid key (the message names it).
        """
        return cls(d, source=source)

    @classmethod
    def from_toml(cls, path) -> Robot:
        """Read a robot TOML file; errors name the file and the key.

        Parameters
        ----------
        path : path-like
            A robot TOML file.

        Returns
        -------
        Robot

        Raises
        ------
        RobotConfigError
            A missing or invalid key, or a file that is not TOML.
        """
        d = read_parameters(path)
        return cls(d, source=str(path))

    def to_dict(self) -> dict:
        """The parameters as plain floats/lists, exactly the keys of the schema.

        Returns
        -------
        dict
            ``name``, ``gravity``, ``platform`` and ``legs``; :meth:`from_dict` rebuilds the robot.
        """
        legs = leg_tables({key: getattr(self, key) for key in LEG_KEYS}, self.n)
        return {
            "name": self.name,
            "gravity": [float(g) for g in self.gravity],
            "platform": {"mass": self.platform_mass, "inertia": self.platform_inertia},
            "legs": legs,
        }

    def to_toml(self, path=None) -> str:
        """The parameters as TOML text; also written to ``path`` when given.

        Parameters
        ----------
        path : path-like, optional
            The file to write.

        Returns
        -------
        str
            The TOML document.
        """
        return parameters_to_toml(self.to_dict(), path)

    def replace(self, **scale) -> Robot:
        """A copy with parameters scaled, e.g. ``replace(platform_mass=1.2, m2=0.9)``.

        Keys: ``platform_mass``, ``platform_inertia`` and any per-leg mass/inertia/length key; the
        value multiplies that parameter (for every leg). Used to build mismatched controller models.

        Parameters
        ----------
        **scale : float
            Factor per parameter name.

        Returns
        -------
        Robot
            The scaled copy.
        """
        d = scaled_parameters(self.to_dict(), **scale)
        return Robot(d)

    def __repr__(self) -> str:
        return f"Robot(name={self.name!r}, legs={self.n}, redundancy={self.redundancy})"

    @property
    def redundancy(self) -> int:
        """Degree of redundancy r = n - 3."""
        return self.n - 3

    # ---------------------------------------------------------------- the robot interface
    @property
    def m(self) -> int:
        """Task dimension: 3 (x, y, psi)."""
        return 3

    def drive_positions(self, pose) -> np.ndarray:
        """Drive angles phi (rad) at ``pose``: the first half of :meth:`inverse_kinematics`.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray, shape (n,)
            phi, rad.

        Raises
        ------
        UnreachablePoseError
            Naming the first leg that cannot reach its anchor.
        """
        return self.leg_state(pose).phi

    def check_reach(self, pose) -> None:
        """Check that every leg reaches its anchor at ``pose``.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Raises
        ------
        UnreachablePoseError
            Naming the first leg that cannot reach its anchor.
        """
        self.leg_state(pose)

    def link_side(self) -> Robot:
        """The same robot with zero rotor inertia (the link side a backlash plant drives).

        Returns
        -------
        Robot
            A copy with ``rotor_inertia`` 0 on every leg (itself when it is 0 already).
        """
        if not np.any(self.rotor_inertia):
            return self
        if self._link_side is None:  # a copy with the kernels' J1 less the rotor inertia
            side = copy.copy(self)
            side.rotor_inertia = np.zeros(self.n)
            side.drive_inertia = side.rotor_inertia
            side._j1 = self._j1 - self.rotor_inertia
            side._legs = self.packed(rotor_inertia=False)[0]
            side._model = kn.pack_model(side._legs, self._plat)
            side._link_side = side
            self._link_side = side
        return self._link_side

    def describe(self) -> dict:
        """A JSON-able summary of the robot.

        Returns
        -------
        dict
            ``type`` ("n-RRR"), ``name``, ``m``, ``n``, ``redundancy``, ``task`` (coordinate
            names), ``units``, ``drives`` (names), ``drive_kinds``, ``source`` (file or None).
        """
        return {"type": "n-RRR", "name": self.name, "m": self.m, "n": self.n,
                "redundancy": self.redundancy, "task": [c.name for c in self.task],
                "units": [c.unit for c in self.task], "drives": [d.name for d in self.drives],
                "drive_kinds": [d.kind for d in self.drives], "source": self.source}

    def segments(self, pose) -> list[np.ndarray]:
        """Polylines that draw the robot at ``pose``: each leg A-C-P, then the platform P_1..P_n.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        list of numpy.ndarray
            n arrays (3, 2) (base joint, elbow, anchor) and one (n + 1, 2) closed platform
            outline, m.
        """
        base, elbow, anchor = self.joint_positions(pose)
        legs = [np.stack((base[i], elbow[i], anchor[i])) for i in range(self.n)]
        return [*legs, np.vstack((anchor, anchor[:1]))]

    # ------------------------------------------------------------------------------ kinematics
    def anchors(self, pose) -> np.ndarray:
        """Anchor vectors R(psi) p_i in the base frame, (n, 2).

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray, shape (n, 2)
            m.
        """
        c, s = math.cos(pose[2]), math.sin(pose[2])
        a = self.anchor
        return np.stack((c * a[:, 0] - s * a[:, 1], s * a[:, 0] + c * a[:, 1]), axis=-1)

    def leg_state(self, pose) -> LegState:
        """Closed-form inverse kinematics of every leg at ``pose`` (all quantities over legs).

        With d = E + R(psi) p_i - A_i, |d| = D, the angle between link 1 and d is
        alpha = acos((l1^2 + D^2 - l2^2) / (2 l1 D)) and phi = atan2(d) + elbow * alpha.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        LegState
            phi, theta, the unit vectors of both links, R(psi) p_i and sin(theta - phi) per leg.

        Raises
        ------
        UnreachablePoseError
            Naming the first leg that cannot reach its anchor.
        """
        pose = _pose(pose)
        bad, phi, theta, e1, e2, rp, sin_t = kn.leg_kinematics(pose, self._legs)
        if bad >= 0:
            self._unreachable(pose, bad)
        return LegState(phi, theta, e1, e2, rp, sin_t)

    def _unreachable(self, pose, leg: int):
        raise self.unreachable_error(pose, leg)

    def unreachable_error(self, pose, leg: int) -> UnreachablePoseError:
        """The error for leg ``leg`` (0-based) failing to reach its anchor at ``pose``.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.
        leg : int
            0-based leg index.

        Returns
        -------
        UnreachablePoseError
        """
        d = np.asarray(pose[:2]) + self.anchors(pose)[leg] - self.base[leg]
        return UnreachablePoseError(pose, leg, f"the leg cannot span the distance "
                                    f"{np.hypot(*d):.4g} m (l1 = {self.l1[leg]:.4g} m, "
                                    f"l2 = {self.l2[leg]:.4g} m)")

    def packed(self, *, rotor_inertia: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """``(legs, plat)``: the parameters in the layout of the compiled kernels.

        ``legs`` (n, :data:`~antibacklash.robot.kernels.NCOL`) holds one row per leg (columns
        named in :mod:`antibacklash.robot.kernels`), ``plat = [m, m, I, g_x, g_y]``. Read-only.
        ``rotor_inertia=False`` gives the link side alone (``J1`` without the rotor inertia), as
        a plant that models the motor separately needs it.

        Parameters
        ----------
        rotor_inertia : bool
            Include the rotor inertia in ``J1``.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``legs`` and ``plat``.
        """
        if rotor_inertia:
            return self._legs, self._plat
        legs = self._legs.copy()
        legs[:, kn.J1] -= self.rotor_inertia
        legs.flags.writeable = False
        return legs, self._plat

    def inverse_kinematics(self, pose) -> tuple[np.ndarray, np.ndarray]:
        """Drive angles ``phi`` and absolute distal-link angles ``theta`` (rad) at ``pose``.

        Raises :class:`UnreachablePoseError` naming the leg when a leg cannot reach its anchor.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``phi`` and ``theta``, each (n,), rad.
        """
        st = self.leg_state(pose)
        return st.phi, st.theta

    def joint_positions(self, pose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Base joints A, elbows C and platform anchors P in the base frame, each (n, 2), m.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            A, C and P, each (n, 2), m.
        """
        st = self.leg_state(pose)
        elbow = self.base + self.l1[:, None] * st.e1
        return self.base.copy(), elbow, np.asarray(pose[:2], dtype=float) + st.rp

    def transmission(self, pose) -> np.ndarray:
        """Per-leg transmission measure |sin(theta_i - phi_i)| (0 at a leg singularity).

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray, shape (n,)
            |sin(theta_i - phi_i)| per leg (0: singular).
        """
        return np.abs(self.leg_state(pose).sin_t)

    def _jacobians(self, st: LegState) -> tuple[np.ndarray, np.ndarray]:
        """Rows of d(phi)/dy and d(theta)/dy, each (n, 3).

        Velocity closure: l1 perp(e1) phi' + l2 perp(e2) theta' = v_P = J_P y',
        J_P = [[1, 0, -(Rp)_y], [0, 1, (Rp)_x]]; dotting with e2 and e1 gives
        phi' = e2 . v_P / (l1 sin(theta - phi)),  theta' = -e1 . v_P / (l2 sin(theta - phi)).
        """
        return kn.jacobians(self._legs, st.e1, st.e2, st.rp, st.sin_t)

    def actuator_jacobian(self, pose) -> np.ndarray:
        """J_a = d(phi)/d(y), (n, 3): phi' = J_a y'.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            J_a with phi' = J_a y'.
        """
        return self._jacobians(self.leg_state(pose))[0]

    def velocity_map(self, pose) -> np.ndarray:
        """R = ds/dy, (2n + 3, 3): s' = R y' with s = [phi, theta, x, y, psi].

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray
        """
        ja, jt = self._jacobians(self.leg_state(pose))
        return np.vstack((ja, jt, np.eye(3)))

    def null_space(self, pose) -> np.ndarray:
        """Orthonormal basis of the null space of J_a^T (equivalently of B), (n, r).

        For r = 1 the vector is the generalised cross product of the three columns of J_a
        (cofactors, n_j = (-1)^j det(J_a^T without column j)), normalised: a smooth function of
        the pose, so its sign pattern is meaningful across the workspace. For r > 1 an SVD basis.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray, shape (n, r)
            Orthonormal columns N with B N = 0.
        """
        ja = self.actuator_jacobian(pose)
        if self.n == 4:
            cof = np.array([(-1) ** j * np.linalg.det(np.delete(ja, j, axis=0)) for j in range(4)])
            return (cof / np.linalg.norm(cof))[:, None]
        _, _, vt = np.linalg.svd(ja.T)
        return vt[3:].T.copy()

    def null_sign_pattern(self, pose, tol: float = 1e-9) -> np.ndarray | None:
        """Signs (+1/-1/0) of the null-space vector for r = 1 (None otherwise).

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.
        tol : float
            Components below it count as zero.

        Returns
        -------
        numpy.ndarray or None
            +1 / -1 / 0 per drive for r = 1; None for another redundancy.
        """
        if self.redundancy != 1:
            return None
        v = self.null_space(pose)[:, 0]
        return np.where(np.abs(v) > tol, np.sign(v), 0.0)

    def forward_kinematics(self, phi, guess=None, *, tol: float = 1e-12, max_iter: int = 50):
        """Platform pose from the drive angles (Gauss-Newton on all n drives).

        Iterates y <- y + lstsq(J_a(y), wrap(phi - phi(y))) from ``guess`` (default the home
        pose). Raises :class:`UnreachablePoseError` if it does not converge.

        Parameters
        ----------
        phi : array_like, shape (n,)
            Drive angles, rad.
        guess : array_like, shape (3,), optional
            Start of the Newton iteration (default the home pose).
        tol : float
            Tolerance on the drive angles, rad.
        max_iter : int
            Newton iterations at most.

        Returns
        -------
        numpy.ndarray, shape (3,)
            The pose (x, y, psi).
        """
        phi = np.asarray(phi, dtype=float)
        if phi.shape != (self.n,):
            raise ArgumentError(f"phi: expected {self.n} drive angles, got shape {phi.shape}")
        y = np.array(HOME if guess is None else guess, dtype=float)
        for _ in range(max_iter):
            st = self.leg_state(y)
            res = np.angle(np.exp(1j * (phi - st.phi)))
            ja, _ = self._jacobians(st)
            dy = np.linalg.lstsq(ja, res, rcond=None)[0]
            y = y + dy
            if np.linalg.norm(dy) < tol:
                return y
        raise UnreachablePoseError(y, None, "forward kinematics did not converge")

    # ------------------------------------------------------------------------- mixed dynamics
    # The mixed form (module :mod:`.mixed`): s = [phi, theta, x, y, psi], M s'' = g + Phi_s^T
    # lambda + T u, Phi(s) = 0.
    def coordinates(self, pose) -> np.ndarray:
        """Dependent coordinates s = [phi, theta, x, y, psi] at ``pose``, (2n + 3,).

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray, shape (2n + 3,)
            s = [phi, theta, x, y, psi].
        """
        return mixed.coordinates(self, pose)

    def split(self, s):
        """(phi, theta, pose) views of a dependent-coordinate vector s.

        Parameters
        ----------
        s : array_like, shape (2n + 3,)
            Mixed coordinates [phi, theta, x, y, psi], rad and m.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            phi (n,), theta (n,) and the pose (3,).
        """
        return mixed.split(self, s)

    def mass_matrix_mixed(self, s) -> np.ndarray:
        """M(s), (2n + 3) square, of the Lagrange equations of mixed type.

        Leg kinetic energy: 1/2 J1 phi'^2 + 1/2 J2 theta'^2 + h cos(theta - phi) phi' theta' with
        J1 = i1 + m1 c1^2 + rotor_inertia + m2 l1^2, J2 = i2 + m2 c2^2, h = m2 l1 c2; platform
        1/2 m (x'^2 + y'^2) + 1/2 I psi'^2.

        Parameters
        ----------
        s : array_like, shape (2n + 3,)
            Mixed coordinates [phi, theta, x, y, psi], rad and m.

        Returns
        -------
        numpy.ndarray, shape (2n + 3, 2n + 3)
        """
        return mixed.mass_matrix_mixed(self, s)

    def forces_mixed(self, s, sd) -> np.ndarray:
        """g(s, s'): centrifugal/Coriolis and gravity generalised forces, (2n + 3,).

        g_phi = h sin(theta - phi) theta'^2 + (m1 c1 + m2 l1) perp(e1) . g,
        g_theta = -h sin(theta - phi) phi'^2 + m2 c2 perp(e2) . g,  g_platform = [m g, 0].

        Parameters
        ----------
        s : array_like, shape (2n + 3,)
            Mixed coordinates [phi, theta, x, y, psi], rad and m.
        sd : array_like, shape (2n + 3,)
            Their time derivatives.

        Returns
        -------
        numpy.ndarray, shape (2n + 3,)
        """
        return mixed.forces_mixed(self, s, sd)

    def constraints(self, s) -> np.ndarray:
        """Phi(s), (2n,): leg i gives A_i + l1 e(phi_i) + l2 e(theta_i) - E - R(psi) p_i.

        Parameters
        ----------
        s : array_like, shape (2n + 3,)
            Mixed coordinates [phi, theta, x, y, psi], rad and m.

        Returns
        -------
        numpy.ndarray, shape (2n,)
            Phi(s), m (0 on the constraint manifold).
        """
        return mixed.constraints(self, s)

    def constraint_jacobian(self, s) -> np.ndarray:
        """Phi_s(s) = dPhi/ds, (2n, 2n + 3).

        Parameters
        ----------
        s : array_like, shape (2n + 3,)
            Mixed coordinates [phi, theta, x, y, psi], rad and m.

        Returns
        -------
        numpy.ndarray, shape (2n, 2n + 3)
            Phi_s.
        """
        return mixed.constraint_jacobian(self, s)

    def constraint_bias(self, s, sd) -> np.ndarray:
        """(d/dt Phi_s) s', (2n,): the velocity-product terms of the constraint acceleration.

        Leg i: -l1 e(phi) phi'^2 - l2 e(theta) theta'^2 + R(psi) p_i psi'^2.

        Parameters
        ----------
        s : array_like, shape (2n + 3,)
            Mixed coordinates [phi, theta, x, y, psi], rad and m.
        sd : array_like, shape (2n + 3,)
            Their time derivatives.

        Returns
        -------
        numpy.ndarray, shape (2n,)
        """
        return mixed.constraint_bias(self, s, sd)

    @property
    def input_matrix(self) -> np.ndarray:
        """T = [I_n; 0], (2n + 3, n): the drive torques act on the phi coordinates."""
        return mixed.input_matrix(self)

    def mixed_acceleration(self, s, sd, u, *, baumgarte: tuple[float, float] = (0.0, 0.0)):
        """Solve the index-1 form of the mixed equations for (s'', lambda).

            [M      Phi_s^T] [ s''   ]   [ g + T u                                   ]
            [Phi_s  0      ] [-lambda] = [ -(Phi_s)' s' - 2 a Phi_s s' - b^2 Phi     ]

        with Baumgarte parameters ``(a, b)`` (1/s) stabilising the constraint drift.

        Parameters
        ----------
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
        return mixed.mixed_acceleration(self, s, sd, u, baumgarte=baumgarte)

    # ----------------------------------------------------------------------- reduced dynamics
    def _reduced(self, pose, velocity):
        """M_r, h and J_a at a state, with M_r y'' + h = J_a^T u.

        M_r = R^T M R (block-wise over legs) and h = R^T (M s''_0 - g), where s''_0 = R' y' is the
        dependent acceleration for y'' = 0 (differentiated velocity closure):
        l1 perp(e1) phi''_0 + l2 perp(e2) theta''_0 = l1 e1 phi'^2 + l2 e2 theta'^2 - Rp psi'^2.
        """
        pose = _pose(pose)
        m_r, h, ja, bad = kn.reduced_terms(pose, _vec3(velocity, "velocity"), self._legs, self._plat)
        if bad >= 0:
            self._unreachable(pose, bad)
        return m_r, h, ja

    def mass_matrix(self, pose) -> np.ndarray:
        """Reduced mass matrix M_r = R^T M R (3 x 3, symmetric positive definite), kg / kg m^2.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.

        Returns
        -------
        numpy.ndarray, shape (3, 3)
            The reduced mass matrix M_r (kg, kg m^2).
        """
        return self._reduced(pose, np.zeros(3))[0]

    def dynamics(self, pose, velocity) -> tuple[np.ndarray, np.ndarray]:
        """(f, B) of the reduced model y'' = -f(y, y') + B(y) u (paper eq. (1)).

        f = M_r^-1 h (3,), B = M_r^-1 J_a^T (3, n), from one compiled call
        (:func:`~.kernels.dynamics_packed`) into one new array (B and f are views of it). The
        inputs are checked where it costs nothing: float arrays of shape (3,) go to the kernel
        as they are (anything else through ``numpy.asarray``, its shape checked), and the
        kernel checks that they are finite.
        The controllers call this every period, the timing study at every sample.

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.
        velocity : array_like, shape (3,)
            Platform velocity (x', y', psi'), m/s and rad/s.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``f`` (3,) and ``B`` (3, n): y'' = -f + B u.

        Raises
        ------
        ArgumentError
            A pose or velocity of another shape, or not finite.
        UnreachablePoseError
            A leg that cannot reach its anchor at ``pose``.
        """
        out = _empty(self._out_size)
        try:
            status = _dynamics_packed(pose, velocity, self._model, out)
        except TypeError:  # not float64 arrays in C order: converted (and checked) here
            pose, velocity = _pose(pose), _vec3(velocity, "velocity")
            status = _dynamics_packed(np.ascontiguousarray(pose), np.ascontiguousarray(velocity),
                                      self._model, out)
        if status != -1:
            self._state_error(pose, velocity, status)
        b = out[:self._b_size]
        b.shape = self._b_shape
        return out[self._b_size:], b

    def _state_error(self, pose, velocity, status: int):
        """Raise the error of a :func:`~.kernels.dynamics_packed` status (not -1)."""
        if status in (kn.POSE_LENGTH, kn.NONFINITE_POSE):
            _pose(pose)
        if status in (kn.VELOCITY_LENGTH, kn.NONFINITE_VELOCITY):
            _vec3(velocity, "velocity")
        self._unreachable(pose, status)

    def acceleration(self, pose, velocity, u) -> np.ndarray:
        """Platform acceleration y'' = M_r^-1 (J_a^T u - h) for drive torques u (N m).

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.
        velocity : array_like, shape (3,)
            Platform velocity (x', y', psi'), m/s and rad/s.
        u : array_like, shape (n,)
            Drive torques, N m.

        Returns
        -------
        numpy.ndarray, shape (3,)
            y'' = -f + B u, m/s^2 and rad/s^2.
        """
        pose = _pose(pose)
        acc, bad = kn.acceleration(pose, _vec3(velocity, "velocity"), self._torques(u), self._legs,
                                   self._plat)
        if bad >= 0:
            self._unreachable(pose, bad)
        return acc

    def _torques(self, u) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        if u.shape != (self.n,):
            raise ArgumentError(f"u: expected {self.n} drive torques, got shape {u.shape}")
        return u

    def kinetic_energy(self, pose, velocity) -> float:
        """T = 1/2 y'^T M_r y' (J).

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.
        velocity : array_like, shape (3,)
            Platform velocity (x', y', psi'), m/s and rad/s.

        Returns
        -------
        float
            J.
        """
        v = np.asarray(velocity, dtype=float)
        return 0.5 * float(v @ self.mass_matrix(pose) @ v)

    def drive_velocity(self, pose, velocity) -> np.ndarray:
        """phi' = J_a y' (rad/s).

        Parameters
        ----------
        pose : array_like, shape (3,)
            Platform pose (x, y, psi), m and rad.
        velocity : array_like, shape (3,)
            Platform velocity (x', y', psi'), m/s and rad/s.

        Returns
        -------
        numpy.ndarray, shape (n,)
            phi', rad/s.
        """
        return self.actuator_jacobian(pose) @ np.asarray(velocity, dtype=float)


def _vec3(v, name: str) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (3,):
        raise ArgumentError(f"{name}: expected [x, y, psi] (3 values), got shape {a.shape}")
    if not (math.isfinite(a[0]) and math.isfinite(a[1]) and math.isfinite(a[2])):
        raise ArgumentError(f"{name}: expected finite values, got {a.tolist()}")
    return a


def _pose(pose) -> np.ndarray:
    return _vec3(pose, "pose")
