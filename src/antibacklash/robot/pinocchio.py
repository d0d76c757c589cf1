"""Any parallel robot from a kinematic tree with loop closures (docs/design.md, section 3.2).

A :class:`PinocchioRobot` is a URDF (or MJCF) tree, a list of loop closures (frame pairs joined
by a point or a weld), the actuated joints, a platform frame and its task coordinates ``y``
(:data:`~antibacklash.robot.interface.TASKS`). At a tree state ``(q, v)``, with the joint-space
mass matrix ``M``, the bias ``h = C v + g``, the closure rows ``Jc`` (drift ``gc``) and the
platform rows ``Jy`` (drift ``gy``):

    [Jc; Jy] R = [0; I],   [Jc; Jy] a0 = -[gc; gy]   (v = R y',  q'' = R y'' + a0),
    M_r = R^T M R,  J_a = S R,  f = M_r^-1 R^T (M a0 + h),  B = M_r^-1 J_a^T,

so ``y'' = B u - f`` (u: drive efforts, N m or N). The independent closure rows are chosen once
per mechanism (a rank-revealing QR of ``Jc^T`` at the reference configuration); every row and
drift comes from one joint Jacobian and its time variation, vectorised over the closure frames.
The tree state of a pose is found by Newton on the closure residuals with the pose fixed, from
the previous solution (continuation keeps the assembly branch of the reference configuration).
A tree of 1-DoF revolute and prismatic joints without weld closures is evaluated whole in one
compiled call (:func:`_tree_dynamics`: the Newton iteration, the mass matrix by composite rigid
bodies, the bias by Newton-Euler, the drift and the projection), its state kept in buffers that
the call writes in place; other trees take Pinocchio's ``crba``, ``nonLinearEffects`` and
``computeJointJacobiansTimeVariation``.

Pinocchio (``pip install antibacklash[pinocchio]``, the ``pin`` wheel) is imported when a robot
is built, not with this module.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numba import njit

from ..errors import ArgumentError, RobotConfigError, UnreachablePoseError
from .interface import TASKS, Coordinate, Drive

__all__ = ["CLOSURE_KINDS", "Closure", "PinocchioRobot", "import_pinocchio"]

#: Loop-closure kinds: a point (3 rows: the two frames' origins coincide) or a weld (6 rows: the
#: frames coincide).
CLOSURE_KINDS = ("point", "weld")
_PIN_HINT = "the Pinocchio front end needs the 'pin' package: pip install 'antibacklash[pinocchio]'"


def import_pinocchio():
    """The ``pinocchio`` module, or a one-line error saying how to install it.

    Returns
    -------
    module

    Raises
    ------
    RobotConfigError
        ``pin`` is not installed.
    """
    try:
        import pinocchio
    except ImportError:
        raise RobotConfigError("type", "an installed 'pin' package", message=_PIN_HINT) from None
    return pinocchio


class Closure:
    """One loop closure: frames ``a`` and ``b`` of the tree joined by a ``kind`` joint.

    Parameters
    ----------
    a, b : str
        Frame names (URDF links or joints).
    kind : str
        ``"point"`` (the frame origins coincide: a spherical or, in a plane, a revolute joint)
        or ``"weld"`` (the frames coincide).
    """

    def __init__(self, a: str, b: str, kind: str = "point"):
        if kind not in CLOSURE_KINDS:
            raise ArgumentError(f"kind: expected one of {', '.join(CLOSURE_KINDS)}, got {kind!r}")
        self.a, self.b, self.kind = str(a), str(b), kind

    def __repr__(self) -> str:
        return f"Closure({self.a!r}, {self.b!r}, {self.kind!r})"


def _err(key: str, message: str, source: str | None) -> RobotConfigError:
    return RobotConfigError(key, "", source=source, message=message)


class PinocchioRobot:
    """A parallel robot given as a Pinocchio tree plus loop closures (the ParallelRobot protocol).

    Build one with :meth:`from_urdf`, :meth:`from_mjcf` or from a robot TOML file
    (:func:`antibacklash.robot.load_robot`).

    Parameters
    ----------
    model : pinocchio.Model
        The kinematic tree.
    actuated : sequence of str
        The actuated joints (1-DoF revolute or prismatic), in drive order.
    platform : str
        The frame that carries the task coordinates.
    task : str
        A key of :data:`~antibacklash.robot.interface.TASKS`: ``"planar"`` (x, y, psi: the
        platform moves in the x-y plane), ``"planar-xy"``, ``"translation"``, ``"spatial"``
        (x, y, z and roll-pitch-yaw angles rx, ry, rz of the platform frame).
    closures : sequence of Closure or (a, b) or (a, b, kind)
        The loop closures.
    gravity : array_like, optional
        Gravity in the base frame, m/s^2: 2 values (x, y) for a planar task, else 3; default 0.
    drive_inertia : float or array_like, optional
        Drive-side (rotor) inertia reflected through the gear per actuated joint (kg m^2 for a
        revolute drive, kg for a prismatic one), added to the joint's inertia (armature); 0.
    reference : mapping or array_like, optional
        The reference configuration (joint name to value, rad or m; others 0; or a full ``q``):
        the assembly branch of every loop.
    home : array_like, optional
        The home pose (m values); default the pose of the reference configuration closed.
    name : str, optional
        Default the model's name.
    source : str, optional
        The file it came from, named in errors.
    """

    #: The robot table it was loaded from (:func:`~antibacklash.robot.load_robot`), or None.
    table: dict | None = None

    def __init__(self, model, *, actuated: Sequence[str], platform: str, task: str,
                 closures: Sequence, gravity=None, drive_inertia=None, reference=None,
                 home=None, name: str | None = None, source: str | None = None):
        pin = import_pinocchio()
        self._pin = pin
        self.source = source
        self.name = str(name or model.name or "robot")
        self._model = model
        self._data = model.createData()
        self._build_args = dict(actuated=tuple(actuated), platform=platform, task=task,
                                closures=tuple(closures), gravity=gravity,
                                drive_inertia=drive_inertia, reference=reference, home=home,
                                name=name, source=source)
        if task not in TASKS:
            raise _err("task", f"unknown task {task!r} (expected one of {', '.join(TASKS)})",
                       source)
        self.task: tuple[Coordinate, ...] = TASKS[task]
        self.task_name = task
        self._planar = task in ("planar", "planar-xy")
        # ------------------------------------------------------------------ frames and joints
        self._closures = [c if isinstance(c, Closure) else Closure(*c) for c in closures]
        frames = [f.name for f in model.frames]
        for i, c in enumerate(self._closures):
            for f in (c.a, c.b):
                if f not in frames:
                    raise _err(f"closures[{i}].frames", f"frame {f!r} is not in the robot's tree",
                               source)
        if platform not in frames:
            raise _err("platform", f"frame {platform!r} is not in the robot's tree", source)
        self.platform = platform
        names = list(model.names)
        if not actuated:
            raise _err("actuated", "no actuated joint given", source)
        drives, act_v, act_q = [], [], []
        for j, jn in enumerate(actuated):
            if jn not in names:
                raise _err(f"actuated[{j}]", f"joint {jn!r} is not in the robot's tree", source)
            jid = names.index(jn)
            joint = model.joints[jid]
            short = joint.shortname()
            if joint.nv != 1 or joint.nq != 1:
                raise _err(f"actuated[{j}]", f"joint {jn!r} ({short}) is not a 1-DoF revolute "
                           "or prismatic joint", source)
            kind = "prismatic" if "JointModelP" in short else "revolute"
            drives.append(Drive(jn, kind))
            act_v.append(joint.idx_v)
            act_q.append(joint.idx_q)
        if len(set(actuated)) != len(actuated):
            raise _err("actuated", "a joint is named twice", source)
        self.drives: tuple[Drive, ...] = tuple(drives)
        self._act_v = np.array(act_v, dtype=int)
        self._act_q = np.array(act_q, dtype=int)
        # ------------------------------------------------------------------- gravity, inertia
        g = np.zeros(3) if gravity is None else np.asarray(gravity, dtype=float).ravel()
        if self._planar:
            if g.shape not in ((2,), (3,)) or (g.shape == (3,) and g[2] != 0.0):
                raise _err("gravity", "a planar robot takes gravity = [gx, gy] (m/s^2)", source)
        elif g.shape != (3,):
            raise _err("gravity", "expected gravity = [gx, gy, gz] (m/s^2)", source)
        if not np.all(np.isfinite(g)):
            raise _err("gravity", "expected finite values", source)
        g3 = np.zeros(3)
        g3[:g.size] = g
        model.gravity.linear = g3
        self.gravity = g3[:2].copy() if self._planar else g3.copy()
        n = len(drives)
        di = np.zeros(n) if drive_inertia is None else np.asarray(drive_inertia, dtype=float)
        if di.ndim == 0:
            di = np.full(n, float(di))
        if di.shape != (n,) or not np.all(np.isfinite(di)) or np.any(di < 0):
            raise _err("drive_inertia", f"expected a number or {n} values >= 0 (kg m^2 or kg), "
                       f"got {np.asarray(drive_inertia).tolist()}", source)
        self.drive_inertia = di
        armature = np.array(model.armature, dtype=float)
        armature[self._act_v] += di
        model.armature = armature
        # ------------------------------------------------------- frames used, vectorised masks
        self._setup_frames()
        # --------------------------------------------------------- reference, rows, checks
        m = len(self.task)
        self._q_ref = self._reference_q(reference)
        self._rows = np.arange(self._n_closure_rows)
        self._asel = self._selection()
        generic = 0
        for seed in range(3):
            qr = self._random_configuration(seed)
            generic = max(generic, _rank(self._closure_jacobian(qr)))
        q0 = self._close(self._q_ref)
        if q0 is None:
            raise _err("reference", "the loops cannot be closed from the reference "
                       f"configuration ({self._worst_loop(self._q_ref)})", source)
        jc = self._closure_jacobian(q0)
        rank = _rank(jc)
        if rank < generic and not self._overconstrained(q0, rank):
            raise _err("closures", f"the closure Jacobian loses rank at home (rank {rank} of "
                       f"{generic}): a singular assembly", source)
        # the independent closure rows, once: a rank-revealing QR of Jc^T
        import scipy.linalg

        _, _, piv = scipy.linalg.qr(jc.T, pivoting=True, mode="economic")
        self._rows = np.sort(piv[:rank]).astype(np.int64)
        self._asel = self._selection()
        if not self._platform_constrained():
            raise _err("platform", f"frame {platform!r} is not constrained by any closure "
                       "(no closure frame on it or beyond it in the tree)", source)
        dof = self._nv - rank
        if dof != m:
            raise _err("task", f"task {task!r} has {m} coordinates but the platform has {dof} "
                       f"degree{'s' if dof != 1 else ''} of freedom", source)
        self._pack()
        self._q = q0.copy()
        self._cache_key: bytes | None = None
        self._link_side: PinocchioRobot | None = None
        self._eval(q0)
        self.home = self._e_pose.copy() if home is None else np.asarray(home, dtype=float)
        if self.home.shape != (m,) or not np.all(np.isfinite(self.home)):
            raise _err("home", f"expected {m} values ({', '.join(c.name for c in self.task)})",
                       source)
        if _rank(self._e_a) < self._nv:
            raise _err("task", f"the platform's {task} coordinates do not determine the "
                       "mechanism at the reference configuration (a singular assembly)", source)
        try:
            q0 = self._solve(self.home, q0)
        except UnreachablePoseError as exc:
            raise _err("home", f"the home pose is not reachable: {exc.reason}", source) from None
        self._q_home = q0.copy()
        s = np.linalg.svd(self._e_a, compute_uv=False)
        self._home_conditioning = float(s[-1] / s[0])
        ja = self.actuator_jacobian(self.home)
        if _rank(ja) < m:
            raise _err("actuated", "the drives do not move the platform in every task "
                       f"direction at home (J_a rank {_rank(ja)} of {m})", source)

    # ----------------------------------------------------------------------- construction
    @classmethod
    def from_urdf(cls, path, **kwargs) -> PinocchioRobot:
        """Build from a URDF file (the tree; closures, drives and platform as keywords).

        Parameters
        ----------
        path : path-like
            The URDF file.
        **kwargs
            The keywords of :class:`PinocchioRobot` (``actuated``, ``platform``, ``task``,
            ``closures``, ...).

        Returns
        -------
        PinocchioRobot
        """
        return cls._from_file(path, "URDF", kwargs)

    @classmethod
    def from_mjcf(cls, path, **kwargs) -> PinocchioRobot:
        """Build from an MJCF file's tree (Pinocchio's reader keeps the first top-level body;
        give the closures here, joined by frames of its bodies or sites).

        Parameters
        ----------
        path : path-like
            The MJCF file.
        **kwargs
            The keywords of :class:`PinocchioRobot`.

        Returns
        -------
        PinocchioRobot
        """
        return cls._from_file(path, "MJCF", kwargs)

    @classmethod
    def _from_file(cls, path, kind: str, kwargs: dict) -> PinocchioRobot:
        """The tree of a URDF or MJCF file (Pinocchio's reader), a one-line error naming the
        file when it cannot be read."""
        pin = import_pinocchio()
        reader = {"URDF": pin.buildModelFromUrdf, "MJCF": pin.buildModelFromMJCF}[kind]
        source = kwargs.pop("source", str(path))
        try:
            model = reader(str(path))
        except (RuntimeError, ValueError, OSError) as exc:
            raise _err("file", f"cannot read the {kind} {str(path)!r}: "
                       f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}",
                       source) from None
        return cls(model, source=source, **kwargs)

    def __copy__(self) -> PinocchioRobot:
        # a copy of its own state buffers (the compiled tree writes them in place)
        return self._rebuilt()

    def __repr__(self) -> str:
        return (f"PinocchioRobot(name={self.name!r}, task={self.task_name!r}, drives={self.n}, "
                f"redundancy={self.redundancy})")

    # ------------------------------------------------------------------------- properties
    @property
    def m(self) -> int:
        """Number of task coordinates."""
        return len(self.task)

    @property
    def n(self) -> int:
        """Number of drives."""
        return len(self.drives)

    @property
    def redundancy(self) -> int:
        """Degree of redundancy r = n - m."""
        return self.n - self.m

    @property
    def model(self):
        """The Pinocchio model (the tree, with the drive inertia as armature and the gravity)."""
        return self._model

    @property
    def reference_configuration(self) -> np.ndarray:
        """The tree configuration q at the home pose (the assembly branch), (nq,)."""
        return self._q_home.copy()

    def packed(self, *, rotor_inertia: bool = True):
        """No compiled form: every user takes the generic path.

        Parameters
        ----------
        rotor_inertia : bool
            Unused.

        Returns
        -------
        None
        """
        return None

    def link_side(self) -> PinocchioRobot:
        """The same robot without the drive-side inertia (the backlash plant models the motor).

        Returns
        -------
        PinocchioRobot
        """
        if not np.any(self.drive_inertia):
            return self
        if self._link_side is None:
            self._link_side = self._rebuilt(drive_inertia=None)
        return self._link_side

    def replace(self, **scale) -> PinocchioRobot:
        """A copy with every mass and inertia scaled (a plant's mismatch).

        The keys of :data:`antibacklash.scenario.specs.MASS_KEYS` (``platform_mass``, ``m1``,
        ..., ``rotor_inertia``) are accepted with one common factor ``s``: every body's mass and
        rotational inertia (``m -> s m``, ``I -> s I``, the centres of mass kept) and the drive
        inertia are multiplied by ``s``.

        Parameters
        ----------
        **scale : float
            Factor per parameter name (all equal).

        Returns
        -------
        PinocchioRobot

        Raises
        ------
        ArgumentError
            Different factors for different keys.
        """
        factors = {float(v) for v in scale.values()}
        if not factors:
            return self
        if len(factors) > 1:
            raise ArgumentError("PinocchioRobot.replace: a URDF robot scales every mass and "
                                f"inertia by one factor, got {sorted(factors)}")
        s = factors.pop()
        pin = self._pin
        model = self._model.copy()
        for k in range(len(model.inertias)):
            it = model.inertias[k]
            model.inertias[k] = pin.Inertia(s * it.mass, it.lever.copy(), s * it.inertia)
        base = np.array(model.armature, dtype=float)
        base[self._act_v] -= self.drive_inertia
        model.armature = base
        args = dict(self._build_args)
        args["drive_inertia"] = s * self.drive_inertia
        args["reference"] = self._q_home.copy()
        args["home"] = self.home.copy()
        robot = PinocchioRobot(model, **args)
        robot.table = self.table
        return robot

    def to_dict(self) -> dict:
        """The robot table it was loaded from (``file`` an absolute path), for scenario files.

        Returns
        -------
        dict

        Raises
        ------
        ArgumentError
            A robot built in code, not from a robot table.
        """
        if self.table is None:
            raise ArgumentError(f"robot {self.name!r} was not loaded from a robot table; "
                                "load it with antibacklash.robot.load_robot")
        return dict(self.table)

    def _rebuilt(self, **changes) -> PinocchioRobot:
        model = self._model.copy()
        base = np.array(model.armature, dtype=float)
        base[self._act_v] -= self.drive_inertia
        model.armature = base
        args = {**self._build_args, "reference": self._q_home.copy(), "home": self.home.copy(),
                **changes}
        robot = PinocchioRobot(model, **args)
        robot.table = self.table
        return robot

    # ---------------------------------------------------------------- kinematics (internal)
    def _setup_frames(self) -> None:
        """The frames the closures and the task use, and the constant operators over them.

        Frame k (of K) has the support mask ``mask_k`` (the tree velocities that move it); with
        ``G_k = [[I, -[p_k]x], [0, I]]`` (p_k its origin in the world) its point and angular
        rows are ``stack_k = mask_k * (G_k J)``, J the world joint Jacobian (6, nv). Stacking
        them (6K, nv), the closure and task rows are one constant selection ``A_sel``.
        """
        model = self._model
        names = {self.platform, *[x for c in self._closures for x in (c.a, c.b)]}
        fid = {f: model.getFrameId(f) for f in names}
        order = sorted(fid, key=lambda f: fid[f])
        self._fids = [fid[f] for f in order]
        slot = {f: k for k, f in enumerate(order)}
        nv, k = model.nv, len(order)
        self._nv, self._k = nv, k
        self._euclid = model.nq == nv
        mask = np.zeros((k, nv))
        for i, f in enumerate(order):
            for s in model.supports[model.frames[fid[f]].parentJoint]:
                if s > 0:
                    jm = model.joints[s]
                    mask[i, jm.idx_v:jm.idx_v + jm.nv] = 1.0
        # rows 3i..3i+2: point rows of frame i; rows 3K + 3i..: its angular rows
        self._mask = mask
        self._mask6 = np.vstack((np.repeat(mask, 3, axis=0), np.repeat(mask, 3, axis=0)))
        g6 = np.zeros((6 * k, 6))
        for i in range(k):
            g6[3 * i:3 * i + 3, :3] = np.eye(3)
            g6[3 * k + 3 * i:3 * k + 3 * i + 3, 3:] = np.eye(3)
        self._g6 = g6
        # -[p]x = [[0, pz, -py], [-pz, 0, px], [py, -px, 0]]: entries (row, col, sign, p index)
        gi, gj, gs, gp = [], [], [], []
        for i in range(k):
            for r, c, sg, comp in ((0, 4, 1, 2), (0, 5, -1, 1), (1, 3, -1, 2), (1, 5, 1, 0),
                                   (2, 3, 1, 1), (2, 4, -1, 0)):
                gi.append(3 * i + r)
                gj.append(c)
                gs.append(float(sg))
                gp.append(3 * i + comp)
        self._gi, self._gj = np.array(gi), np.array(gj)
        self._gs, self._gp = np.array(gs), np.array(gp)
        self._ia = np.array([slot[c.a] for c in self._closures], dtype=int)
        self._ib = np.array([slot[c.b] for c in self._closures], dtype=int)
        self._weld = np.array([c.kind == "weld" for c in self._closures], dtype=bool)
        self._has_weld = bool(self._weld.any())
        self._ip = slot[self.platform]
        nc = len(self._closures)
        self._n_closure_rows = 3 * nc + 3 * int(self._weld.sum())
        # closure rows (all): point i: rows of a - rows of b; then the welds' angular rows
        dfull = np.zeros((self._n_closure_rows, 6 * k))
        for i in range(nc):
            a, b = self._ia[i], self._ib[i]
            for r in range(3):
                dfull[3 * i + r, 3 * a + r] += 1.0
                dfull[3 * i + r, 3 * b + r] -= 1.0
        row = 3 * nc
        for iw in np.flatnonzero(self._weld):
            a, b = int(self._ia[iw]), int(self._ib[iw])
            for r in range(3):
                dfull[row + r, 3 * k + 3 * a + r] += 1.0
                dfull[row + r, 3 * k + 3 * b + r] -= 1.0
            row += 3
        self._dfull = dfull
        self._dpos = dfull[:3 * nc, :3 * k].copy()  # the point residuals from the positions
        ip = self._ip
        task_rows = {"planar": [3 * ip, 3 * ip + 1, 3 * k + 3 * ip + 2],
                     "planar-xy": [3 * ip, 3 * ip + 1],
                     "translation": [3 * ip, 3 * ip + 1, 3 * ip + 2],
                     "spatial": [3 * ip, 3 * ip + 1, 3 * ip + 2, 3 * k + 3 * ip,
                                 3 * k + 3 * ip + 1, 3 * k + 3 * ip + 2]}[self.task_name]
        tsel = np.zeros((len(task_rows), 6 * k))
        tsel[np.arange(len(task_rows)), task_rows] = 1.0
        self._tsel = tsel
        self._angle = np.array([c.kind == "angle" for c in self.task], dtype=bool)
        sel = np.zeros((nv, self.n))
        sel[self._act_v, np.arange(self.n)] = 1.0
        self._sel = sel
        self._zero_m = np.zeros(len(self.task))
        self._e_q: np.ndarray | None = None
        self._tree = self._packed_tree(fid, order)
        self._ck: tuple | None = None  # the compiled tree (_pack), once the rows are chosen

    def _reference_q(self, reference) -> np.ndarray:
        model = self._model
        q = self._pin.neutral(model)
        if reference is None:
            return q
        if isinstance(reference, Mapping):
            names = list(model.names)
            for jn, val in reference.items():
                if jn not in names:
                    raise _err(f"reference.{jn}", f"joint {jn!r} is not in the robot's tree",
                               self.source)
                jm = model.joints[names.index(jn)]
                vals = np.atleast_1d(np.asarray(val, dtype=float))
                if vals.size != jm.nq or not np.all(np.isfinite(vals)):
                    raise _err(f"reference.{jn}", f"expected {jm.nq} finite value(s)",
                               self.source)
                q[jm.idx_q:jm.idx_q + jm.nq] = vals
            return q
        q = np.array(reference, dtype=float)
        if q.shape != (model.nq,) or not np.all(np.isfinite(q)):
            raise _err("reference", f"expected a table of joint values or {model.nq} values",
                       self.source)
        return q

    def _selection(self) -> np.ndarray:
        """A_sel (rows of [Jc; Jy] from the stacked frame rows), with the chosen closure rows."""
        return np.vstack((self._dfull[self._rows], self._tsel))

    def _random_configuration(self, seed: int) -> np.ndarray:
        pin, model = self._pin, self._model
        rng = np.random.default_rng(seed)
        q = pin.neutral(model)
        dq = rng.uniform(-np.pi, np.pi, model.nv)
        return pin.integrate(model, q, dq)

    def _eval(self, q) -> None:
        """Kinematics at q: frame positions, the stacked rows, the pose and [Jc; Jy]."""
        pin, model, data = self._pin, self._model, self._data
        if self._tree is not None:
            jint, jflt, fint, fflt = self._tree
            pos, rot, stack, a = _kinematics_kernel(q, jint, jflt, fint, fflt, self._mask6,
                                                    self._asel, self._ip)
        else:
            pin.computeJointJacobians(model, data, q)
            upd = pin.updateFramePlacement
            pos = np.array([upd(model, data, f).translation for f in self._fids])
            rot = upd(model, data, self._fids[self._ip]).rotation
            stack, a = _rows_kernel(data.J, pos, self._g6, self._gi, self._gj, self._gs,
                                    self._gp, self._mask6, self._asel)
        pose = self._task_pose(pos[self._ip], rot)
        einv = None
        if self.task_name == "spatial":
            einv = np.linalg.inv(pin.rpy.computeRpyJacobian(pose[3:], pin.WORLD))
            a[-3:] = einv @ a[-3:]
        self._e_q, self._e_pos, self._e_stack, self._e_pose = q, pos, stack, pose
        self._e_a, self._e_einv = a, einv
        self._e_res = None
        self._e_dyn: tuple | None = None  # the pose-only terms of (f, B), when asked

    def _packed_tree(self, fid, order):
        """The tree as arrays for :func:`_kinematics_kernel` (1-DoF revolute and prismatic
        joints about any axis, nq = nv, no weld), checked against Pinocchio; else None."""
        pin, model = self._pin, self._model
        if not self._euclid or self._has_weld:
            return None
        nj = model.njoints
        jint = np.zeros((nj, 3), dtype=np.int64)
        jflt = np.zeros((nj, 15))
        axes = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}
        for j in range(1, nj):
            jm = model.joints[j]
            short = jm.shortname()
            if short.startswith("JointModelR") or short.startswith("JointModelP"):
                tail = short[len("JointModelR"):]
                kind = 0 if short.startswith("JointModelR") else 1
            else:
                return None
            if tail in axes:
                axis = axes[tail]
            elif tail in ("evoluteUnaligned", "rismaticUnaligned"):
                try:
                    axis = tuple(float(x) for x in jm.extract().axis)
                except (AttributeError, RuntimeError, TypeError):
                    return None
            else:
                return None
            if jm.nq != 1 or jm.nv != 1:
                return None
            jint[j] = (model.parents[j], kind, jm.idx_q)
            pl = model.jointPlacements[j]
            jflt[j, :3] = axis
            jflt[j, 3:12] = pl.rotation.ravel()
            jflt[j, 12:] = pl.translation
        fint = np.array([model.frames[fid[f]].parentJoint for f in order], dtype=np.int64)
        fflt = np.zeros((len(order), 12))
        for i, f in enumerate(order):
            pl = model.frames[fid[f]].placement
            fflt[i, :9] = pl.rotation.ravel()
            fflt[i, 9:] = pl.translation
        tree = (jint, jflt, fint, fflt)
        # the same kinematics as Pinocchio's, else Pinocchio's own
        data = model.createData()
        for seed in range(2):
            q = self._random_configuration(seed)
            pin.computeJointJacobians(model, data, q)
            upd = pin.updateFramePlacement
            ref = np.array([upd(model, data, f).translation for f in self._fids])
            rref = upd(model, data, self._fids[self._ip]).rotation
            pos, rot, _, _ = _kinematics_kernel(q, jint, jflt, fint, fflt, self._mask6,
                                                np.zeros((0, 6 * self._k)), self._ip)
            if not (np.allclose(pos, ref, rtol=0, atol=1e-12) and
                    np.allclose(rot, rref, rtol=0, atol=1e-12)):
                return None
        return tree

    def _pack(self) -> None:
        """The compiled tree (:func:`_tree_dynamics`): the constants in ci and cf, the state
        buffers st and si and views of st's parts; none for a tree that _packed_tree does not
        take, or one whose inertias Pinocchio does not keep per joint as mass, lever and
        rotational inertia."""
        self._ck = None
        if self._tree is None:
            return
        model = self._model
        jint, jflt, fint, fflt = self._tree
        nj, nv, k, m, n = model.njoints, self._nv, self._k, len(self.task), self.n
        rp, rm = np.full(nv, -1, dtype=np.int64), np.full(nv, -1, dtype=np.int64)
        for i, row in enumerate(self._asel):
            plus, minus = np.flatnonzero(row == 1.0), np.flatnonzero(row == -1.0)
            if plus.size != 1 or minus.size > 1 or np.count_nonzero(row) != plus.size + \
                    minus.size:
                return
            rp[i] = plus[0]
            if minus.size:
                rm[i] = minus[0]
        task = {"planar": 0, "planar-xy": 1, "translation": 2, "spatial": 3}[self.task_name]
        sizes = _st_sizes(nj, nv, k, m, n)
        offs = np.concatenate(([0], np.cumsum(sizes))).astype(np.int64)
        ci = np.concatenate((np.array([nj, nv, k, m, n, len(self._rows), task, self._ip],
                                      dtype=np.int64), offs, jint.ravel(), fint, rp, rm,
                             self._act_v.astype(np.int64), self._angle.astype(np.int64)))
        inert = np.zeros((nj, 13))
        for j in range(1, nj):
            it = model.inertias[j]
            inert[j, 0] = it.mass
            inert[j, 1:4] = it.lever
            inert[j, 4:] = np.asarray(it.inertia).ravel()
        cf = np.concatenate((jflt.ravel(), fflt.ravel(), inert.ravel(),
                             np.asarray(model.armature, dtype=float), self._mask.ravel(),
                             np.asarray(model.gravity.linear, dtype=float), [1e-13]))
        st = np.zeros(int(offs[-1]))
        si = np.zeros(_SI_PIV + nv, dtype=np.int64)
        part = {name: st[offs[i]:offs[i + 1]] for i, name in enumerate(_ST_PARTS)}
        self._bq, self._bpose = part["q"], part["pose"]
        self._bpos, self._ba = part["pos"].reshape(k, 3), part["a"].reshape(nv, nv)
        self._beinv = part["einv"].reshape(3, 3) if task == 3 else None
        self._bb, self._bf = part["b"].reshape(m, n), part["f"]
        self._ck = (ci, cf, st, si, (m,))

    def _adopt(self) -> None:
        """The state of the compiled tree's buffers (q, its kinematics) as the evaluated one."""
        self._q = self._e_q = self._bq
        self._e_pos, self._e_pose, self._e_a = self._bpos, self._bpose, self._ba
        self._e_einv = self._beinv
        self._e_stack = None  # by _eval when the Pinocchio path asks
        self._e_res = None
        self._e_dyn = None

    def _closure_residual(self) -> np.ndarray:
        """All closure residuals at the evaluated q: p_a - p_b, and for welds the rotation
        error R_b log3(R_b^T R_a) (rad, world)."""
        res = self._dpos @ self._e_pos.ravel()
        if self._has_weld:
            pin, model, data = self._pin, self._model, self._data
            extra = []
            for i in np.flatnonzero(self._weld):
                ra = pin.updateFramePlacement(model, data, self._fids[self._ia[i]]).rotation.copy()
                rb = pin.updateFramePlacement(model, data, self._fids[self._ib[i]]).rotation
                extra.append(rb @ pin.log3(rb.T @ ra))
            res = np.concatenate((res, *extra))
        return res

    def _closure_jacobian(self, q) -> np.ndarray:
        """All closure rows (before the row choice) at q."""
        self._eval(q)
        return self._dfull @ self._e_stack

    def _task_pose(self, p, rot) -> np.ndarray:
        t = self.task_name
        if t == "planar":
            return np.array([p[0], p[1], math.atan2(rot[1, 0], rot[0, 0])])
        if t == "planar-xy":
            return p[:2].copy()
        if t == "translation":
            return p.copy()
        return np.concatenate((p, self._pin.rpy.matrixToRpy(rot)))

    def _task_error(self, pose, target) -> np.ndarray:
        e = pose - target
        if self._angle.any():
            e[self._angle] = (e[self._angle] + math.pi) % (2.0 * math.pi) - math.pi
        return e

    def _step(self, q, dq) -> np.ndarray:
        return q + dq if self._euclid else self._pin.integrate(self._model, q, dq)

    def _close(self, q, *, tol: float = 1e-13, max_iter: int = 60):
        """Close the loops from q with the tree's joints free (least-norm Newton steps)."""
        for _ in range(max_iter):
            jc = self._closure_jacobian(q)
            res = self._closure_residual()
            if np.max(np.abs(res)) < tol:
                return q
            q = self._step(q, -np.linalg.lstsq(jc, res, rcond=None)[0])
        return None

    def _overconstrained(self, q0, rank: int) -> bool:
        """Whether the closure rows lose rank at every assembled configuration near ``q0``
        (an overconstrained mechanism, such as a fourth parallelogram arm repeating the
        others' orientation constraint), not only at ``q0`` (a singular assembly): the loops
        are closed again from small steps along the closures' null space (tangent motions);
        False when none closes (an isolated assembly)."""
        jc = self._closure_jacobian(q0)
        _, _, vt = np.linalg.svd(jc)
        tangent = vt[rank:]
        rng = np.random.default_rng(0)
        near = []
        for _ in range(3):
            dq = 0.02 * rng.standard_normal(len(tangent)) @ tangent
            qn = self._close(self._step(q0, dq))
            if qn is not None:
                near.append(_rank(self._closure_jacobian(qn)))
        return bool(near) and max(near) == rank

    def _worst_loop(self, q) -> str:
        self._eval(q)
        gap = np.linalg.norm((self._dpos @ self._e_pos.ravel()).reshape(-1, 3), axis=1)
        i = int(np.argmax(gap))
        c = self._closures[i]
        return f"closure loop {i + 1} ({c.a} - {c.b}) leaves a gap of {gap[i]:.3g} m"

    def _platform_constrained(self) -> bool:
        """Whether a closure frame sits on the platform's body or beyond it in the tree."""
        model = self._model
        jp = model.frames[self._fids[self._ip]].parentJoint
        for c in self._closures:
            for f in (c.a, c.b):
                if jp in list(model.supports[model.frames[model.getFrameId(f)].parentJoint]):
                    return True
        return False

    def _solve(self, pose, start=None, *, tol: float = 1e-13, max_iter: int = 25) -> np.ndarray:
        """Tree configuration q at ``pose``: Newton on [closures; task(q) - pose] from
        ``start`` (default the last solution, whose kinematics are kept: its step is the
        predictor R dy); raises UnreachablePoseError naming the loop that does not close."""
        q = self._q if start is None else start
        target = pose if type(pose) is np.ndarray else np.asarray(pose, dtype=float)
        if self._ck is not None:  # the whole Newton in one compiled call
            ci, cf, st, si, _ = self._ck
            if _tree_solve(ci, cf, st, si, target, q, q is self._bq, max_iter) == 1:
                self._adopt()
                return self._bq
            self._e_q = None  # st's kinematics dropped (its q kept)
        welds = self._has_weld
        for _ in range(max_iter):
            if self._e_q is not q:
                self._eval(q)
            full = self._closure_residual() if welds else _EMPTY
            try:
                err, dq, dq_max = _newton_kernel(self._e_a, self._e_pos, self._dpos, self._rows,
                                                 self._e_pose, target, self._angle, full, welds,
                                                 tol)
            except np.linalg.LinAlgError:
                break
            if not math.isfinite(err):
                break
            if err < tol:
                self._q = q
                return q
            if not dq_max <= 2.0:  # also NaN: no assembly near
                break
            q = self._step(q, -dq)
        if start is None and hasattr(self, "_q_home"):
            # no convergence from the last solution: from the home assembly, in steps
            qc = self._continue_from_home(pose)
            if qc is not None:
                self._q = qc
                return qc
        raise self._unreachable(pose, q)

    def _continue_from_home(self, pose):
        q = self._q_home
        err = self._task_error(np.array(pose, dtype=float), self.home)
        steps = 10
        for k in range(1, steps + 1):
            try:
                q = self._solve(self.home + err * (k / steps), q)
            except UnreachablePoseError:
                return None
        return q

    def _pose_error(self, pose, reason: str) -> UnreachablePoseError:
        """The error at ``pose``, its values named by the task's coordinates (x, y, z, ...)."""
        return UnreachablePoseError(np.asarray(pose, dtype=float).ravel(), None, reason,
                                    coordinates=tuple(c.name for c in self.task))

    def _unreachable(self, pose, q) -> UnreachablePoseError:
        try:
            reason = self._worst_loop(q) + " (no assembly on the reference branch)"
        except (ValueError, RuntimeError, np.linalg.LinAlgError):
            reason = "the loops do not close (no assembly on the reference branch)"
        self._e_q = None
        return self._pose_error(pose, reason)

    def _state(self, pose) -> np.ndarray:
        """q at ``pose`` (its kinematics evaluated), cached for the last pose asked."""
        if type(pose) is np.ndarray and pose.dtype == np.float64 and pose.ndim == 1:
            key = pose.tobytes()  # a pose solved before was checked then
            if key == self._cache_key and self._e_q is self._q:
                return self._q  # type: ignore[return-value]
        p = _vector(pose, self.m, "pose")
        key = p.tobytes()
        if key == self._cache_key and self._e_q is self._q:
            return self._q  # type: ignore[return-value]
        q = self._solve(p)
        self._cache_key = key
        return q

    # --------------------------------------------------------------- public kinematics
    def tree_configuration(self, pose) -> np.ndarray:
        """The tree configuration q at ``pose`` (the assembly branch kept by continuation).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        numpy.ndarray, shape (nq,)
            rad and m.

        Raises
        ------
        UnreachablePoseError
            Naming the loop that does not close.
        """
        return self._state(pose).copy()

    def drive_positions(self, pose) -> np.ndarray:
        """Inverse kinematics of the drives: the actuated joints' positions at ``pose``.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        numpy.ndarray, shape (n,)
            rad (revolute) or m (prismatic).

        Raises
        ------
        UnreachablePoseError
            Naming the loop that does not close.
        """
        return self._state(pose)[self._act_q].copy()

    def check_reach(self, pose) -> None:
        """Raise if ``pose`` cannot be reached (a loop that does not close, or a singular pose).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Raises
        ------
        UnreachablePoseError
            Naming the closure loop (frames) or the singularity.
        """
        self._state(pose)
        s = np.linalg.svd(self._e_a, compute_uv=False)
        if s[-1] <= 1e-9 * s[0]:
            raise self._pose_error(pose, "a parallel singularity (the closure and task rows "
                                   "[Jc; Jy] lose rank)")

    def transmission(self, pose) -> np.ndarray:
        """Transmission per drive: the conditioning of [Jc; Jy] relative to home, in [0, 1].

        ``t = (s_min / s_max)(pose) / (s_min / s_max)(home)`` (singular values of the closure
        and task rows), clipped to 1: 1 at home, 0 at a singularity of the mechanism. The
        same for every drive (the n-RRR's per-leg ``|sin(theta - phi)|`` has no analogue in a
        general tree).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        numpy.ndarray, shape (n,)

        Raises
        ------
        UnreachablePoseError
            Naming the loop that does not close.
        """
        self._state(pose)
        s = np.linalg.svd(self._e_a, compute_uv=False)
        return np.full(self.n, min(1.0, float(s[-1] / s[0]) / self._home_conditioning))

    def _inverse(self) -> np.ndarray:
        """[Jc; Jy]^-1 at the evaluated q (its last m columns are R = dq/dy)."""
        return np.linalg.inv(self._e_a)

    def actuator_jacobian(self, pose) -> np.ndarray:
        """J_a = S R (n, m): drive velocities = J_a y'.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        numpy.ndarray, shape (n, m)
        """
        self._state(pose)
        return self._inverse()[self._act_v, self._nv - self.m:]

    def velocity_map(self, pose) -> np.ndarray:
        """R = dq/dy (nv, m): the tree's joint velocities v = R y'.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        numpy.ndarray, shape (nv, m)
        """
        self._state(pose)
        return self._inverse()[:, self._nv - self.m:]

    def drive_velocity(self, pose, velocity) -> np.ndarray:
        """Drive velocities J_a y' (rad/s or m/s).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).
        velocity : array_like, shape (m,)
            Their rates (m/s, rad/s).

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        return self.actuator_jacobian(pose) @ _vector(velocity, self.m, "velocity")

    def forward_kinematics(self, drives, guess=None, *, tol: float = 1e-12,
                           max_iter: int = 50) -> np.ndarray:
        """The pose from the drive positions: Gauss-Newton on [closures; S q - drives].

        Parameters
        ----------
        drives : array_like, shape (n,)
            Drive positions, rad or m.
        guess : array_like, shape (m,), optional
            A pose near the answer (default the last solution).
        tol : float
            Tolerance on the residuals.
        max_iter : int
            Iterations at most.

        Returns
        -------
        numpy.ndarray, shape (m,)

        Raises
        ------
        UnreachablePoseError
            It does not converge.
        """
        d = _vector(drives, self.n, "drives")
        q = self._state(guess) if guess is not None else self._q
        nc = len(self._rows)
        for _ in range(max_iter):
            if self._e_q is not q:
                self._eval(q)
            res = np.concatenate((self._closure_residual()[self._rows], q[self._act_q] - d))
            if np.max(np.abs(res)) < tol:
                return self._e_pose.copy()
            jac = np.vstack((self._e_a[:nc], self._sel.T))
            q = self._step(q, -np.linalg.lstsq(jac, res, rcond=None)[0])
        raise self._pose_error(self._e_pose, "forward kinematics did not converge")

    # ---------------------------------------------------------------------- dynamics
    def dynamics(self, pose, velocity) -> tuple[np.ndarray, np.ndarray]:
        """(f, B) of y'' = B u - f (drive-side inertia included).

        ``M_r = R^T M R``, ``f = M_r^-1 R^T (M a0 + h)``, ``B = M_r^-1 (S R)^T`` with
        ``[Jc; Jy] R = [0; I]`` and ``[Jc; Jy] a0 = -[gc; gy]`` (docs/design.md, section 3.2),
        compiled (Numba) between Pinocchio's ``computeJointJacobiansTimeVariation``, ``rnea``
        and ``crba``.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).
        velocity : array_like, shape (m,)
            Their rates (m/s, rad/s).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``f`` (m,) in m/s^2 and rad/s^2 and ``B`` (m, n).

        Raises
        ------
        UnreachablePoseError
            Naming the loop that does not close.
        """
        ck = self._ck
        if ck is None:
            m = self.m
            yd = velocity
            if type(yd) is not np.ndarray or yd.dtype != np.float64 or yd.shape != (m,):
                yd = _vector(velocity, m, "velocity")
            return self._dynamics_pin(pose, yd, velocity)
        ci, cf, st, si, shape = ck
        yd = velocity
        if type(yd) is not np.ndarray or yd.dtype is not _F64 or yd.shape != shape:
            yd = _vector(velocity, shape[0], "velocity")  # else checked in the kernel
        p = pose
        if type(p) is not np.ndarray or p.dtype is not _F64 or p.shape != shape:
            p = _vector(pose, shape[0], "pose")  # else checked in the kernel
        q = self._q
        status = _tree_dynamics(ci, cf, st, si, p, yd, q, q is self._bq, 25)
        if status != 1 and status != 4:
            if status == 2:
                _vector(pose, shape[0], "pose")  # raises for a pose that is not finite
            self._e_q = None
            self._cache_key = None
            self._state(p)  # the Newton of _solve, from home if need be; else it raises
            status = _tree_dynamics(ci, cf, st, si, p, yd, self._q, False, 25)
            if status != 1 and status != 4:
                raise self._pose_error(p, "a parallel singularity (the reduced mass matrix "
                                       "is singular)")
        if self._e_pos is not self._bpos or self._e_q is not self._bq:
            self._adopt()
        self._cache_key = p.tobytes()
        if status == 4:
            _vector(velocity, shape[0], "velocity")  # raises for a velocity that is not finite
        return self._bf.copy(), self._bb.copy()

    def _dynamics_pin(self, pose, yd, velocity) -> tuple[np.ndarray, np.ndarray]:
        """(f, B) by Pinocchio's crba, computeJointJacobiansTimeVariation and nonLinearEffects
        between compiled projections (a tree that _pack does not take)."""
        pin, model, data = self._pin, self._model, self._data
        q = self._state(pose)
        if self._e_stack is None:
            self._eval(q)
        terms = self._e_dyn
        spatial = self._e_einv is not None
        if terms is None:  # once per pose: R, W = M_r^-1 R^T, B and the drift map
            mass = pin.crba(model, data, q)     # armature included
            terms = self._e_dyn = _pose_terms_kernel(
                self._e_a, mass, self._act_v, self.m, self._asel,
                self._e_einv if spatial else _EYE3, spatial)
        r, w, b, pdrift, prpy = terms
        v = r @ yd
        pin.computeJointJacobiansTimeVariation(model, data, q, v)
        if spatial:  # rpy'' = E^-1 (alpha - E' rpy')
            de = pin.rpy.computeRpyJacobianTimeDerivative(self._e_pose[3:], yd[3:], pin.WORLD)
            extra = prpy @ (de @ yd[3:])
        else:
            extra = self._zero_m
        bias = pin.nonLinearEffects(model, data, q, v)   # h = C v + g
        f = _f_kernel(data.dJ, self._mask, self._e_pos, self._e_stack, v, yd, pdrift, w, bias,
                      extra)
        if f[0] != f[0]:
            _vector(velocity, self.m, "velocity")  # raises for a velocity that is not finite
        return f, b.copy()

    def acceleration(self, pose, velocity, u) -> np.ndarray:
        """y'' = B u - f for drive efforts u (N m or N).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).
        velocity : array_like, shape (m,)
            Their rates (m/s, rad/s).
        u : array_like, shape (n,)
            Drive efforts, N m (revolute) or N (prismatic).

        Returns
        -------
        numpy.ndarray, shape (m,)
        """
        f, b = self.dynamics(pose, velocity)
        return b @ _vector(u, self.n, "u") - f

    def mass_matrix(self, pose) -> np.ndarray:
        """Reduced mass matrix M_r = R^T M R (m, m), kg / kg m^2.

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        numpy.ndarray, shape (m, m)
        """
        q = self._state(pose)
        r = self._inverse()[:, self._nv - self.m:]
        return r.T @ self._pin.crba(self._model, self._data, q) @ r

    def kinetic_energy(self, pose, velocity) -> float:
        """T = 1/2 y'^T M_r y' (J).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).
        velocity : array_like, shape (m,)
            Their rates (m/s, rad/s).

        Returns
        -------
        float
        """
        v = _vector(velocity, self.m, "velocity")
        return 0.5 * float(v @ self.mass_matrix(pose) @ v)

    def null_space(self, pose) -> np.ndarray:
        """Orthonormal basis N (n, r) of the null space of J_a^T (B N = 0); for r = 1 the
        generalised cross product of J_a's columns (a smooth sign across the workspace).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        numpy.ndarray, shape (n, r)
        """
        ja = self.actuator_jacobian(pose)
        if self.redundancy == 1:
            cof = np.array([(-1) ** j * np.linalg.det(np.delete(ja, j, axis=0))
                            for j in range(self.n)])
            return (cof / np.linalg.norm(cof))[:, None]
        _, _, vt = np.linalg.svd(ja.T)
        return vt[self.m:].T.copy()

    def null_sign_pattern(self, pose, tol: float = 1e-9) -> np.ndarray | None:
        """Signs (+1/-1/0) of the null-space vector for r = 1 (None otherwise).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).
        tol : float
            Components below it count as zero.

        Returns
        -------
        numpy.ndarray or None
        """
        if self.redundancy != 1:
            return None
        v = self.null_space(pose)[:, 0]
        return np.where(np.abs(v) > tol, np.sign(v), 0.0)

    # -------------------------------------------------------------------- description
    def describe(self) -> dict[str, Any]:
        """JSON-able summary: type, name, source file, m, n, task and drives.

        Returns
        -------
        dict
        """
        return {"type": "urdf", "name": self.name, "source": self.source, "m": self.m,
                "n": self.n, "redundancy": self.redundancy, "task": self.task_name,
                "coordinates": [c.name for c in self.task],
                "drives": [{"name": d.name, "kind": d.kind} for d in self.drives],
                "platform": self.platform,
                "closures": [{"frames": [c.a, c.b], "kind": c.kind} for c in self._closures],
                "gravity": self.gravity.tolist(), "drive_inertia": self.drive_inertia.tolist(),
                "home": self.home.tolist()}

    def segments(self, pose) -> list[np.ndarray]:
        """Polylines for drawing, m: one per chain of the tree (joint origins from the root to
        each leaf), and one per closure (its two frames' origins).

        Parameters
        ----------
        pose : array_like, shape (m,)
            Task coordinates (m, rad).

        Returns
        -------
        list of numpy.ndarray
            (k, 2) for a planar task, else (k, 3).
        """
        q = self._state(pose)
        pin, model, data = self._pin, self._model, self._data
        pin.framesForwardKinematics(model, data, q)
        dim = 2 if self._planar else 3
        children = set(model.parents[1:])
        lines = []
        for j in range(1, model.njoints):
            if j in children:
                continue
            chain = [s for s in model.supports[j]]
            pts = [data.oMi[s].translation[:dim] for s in chain]
            ends = [data.oMf[f].translation[:dim] for f in range(len(model.frames))
                    if model.frames[f].parentJoint == j and
                    model.frames[f].type == pin.FrameType.BODY]
            if ends:
                far = max(ends, key=lambda p: float(np.linalg.norm(p - pts[-1])))
                pts.append(far)
            lines.append(np.array(pts))
        for c in self._closures:
            a = data.oMf[model.getFrameId(c.a)].translation[:dim]
            b = data.oMf[model.getFrameId(c.b)].translation[:dim]
            lines.append(np.array([a, b]))
        return lines


# ------------------------------------------------------------------ the compiled projection
@njit(cache=True, error_model="numpy")
def _rows_kernel(jac, pos, g6, gi, gj, gs, gp, mask6, asel):
    """The stacked frame rows mask * (G J) (G_k = [[I, -[p_k]x], [0, I]]) and A_sel of them."""
    flat = pos.ravel()
    for t in range(gi.size):
        g6[gi[t], gj[t]] = gs[t] * flat[gp[t]]
    stack = mask6 * (g6 @ np.ascontiguousarray(jac))
    return stack, asel @ stack


@njit(cache=True, inline="always")
def _mm3(a, b, out):
    """out = a b for 3 x 3 matrices (no BLAS call for so small a product)."""
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j]


@njit(cache=True, inline="always")
def _mv3(a, x, out):
    """out = a x for a 3 x 3 matrix."""
    for i in range(3):
        out[i] = a[i, 0] * x[0] + a[i, 1] * x[1] + a[i, 2] * x[2]


@njit(cache=True)
def _placements(q, jint, jflt, fint, fflt, ip, orot, opos, jac, pos, rot):
    """Forward kinematics of a tree of 1-DoF revolute and prismatic joints into the given
    arrays (every entry written): Pinocchio's ``oMi[j] = oMi[parent] jointPlacement[j] X_j(q)``
    as rotations ``orot`` and origins ``opos``, the world joint Jacobian ``jac`` (6 x nv: the
    world origin's velocity ``p x w`` or the axis ``w``, then ``w`` for a revolute joint, 0 for
    a prismatic one; Rodrigues' formula for ``X_j``), the frames' origins ``pos`` and the
    platform's rotation ``rot``."""
    nj, k = jint.shape[0], fint.size
    rp3 = np.empty((3, 3))
    rj = np.empty((3, 3))
    pl = np.empty((3, 3))
    tmp = np.empty(3)
    w = np.empty(3)
    for i in range(3):
        for b in range(3):
            orot[0, i, b] = 1.0 if i == b else 0.0
        opos[0, i] = 0.0
    for j in range(1, nj):
        par, kind, iq = jint[j, 0], jint[j, 1], jint[j, 2]
        u = jflt[j, :3]
        for x in range(3):
            for b in range(3):
                pl[x, b] = jflt[j, 3 + 3 * x + b]
        _mm3(orot[par], pl, rp3)
        _mv3(orot[par], jflt[j, 12:], tmp)
        p = opos[j]
        for x in range(3):
            p[x] = opos[par, x] + tmp[x]
        _mv3(rp3, u, w)
        if kind == 0:
            c, s = math.cos(q[iq]), math.sin(q[iq])
            ux, uy, uz = u[0], u[1], u[2]
            t = 1.0 - c
            rj[0, 0] = c + ux * ux * t
            rj[0, 1] = ux * uy * t - uz * s
            rj[0, 2] = ux * uz * t + uy * s
            rj[1, 0] = uy * ux * t + uz * s
            rj[1, 1] = c + uy * uy * t
            rj[1, 2] = uy * uz * t - ux * s
            rj[2, 0] = uz * ux * t - uy * s
            rj[2, 1] = uz * uy * t + ux * s
            rj[2, 2] = c + uz * uz * t
            _mm3(rp3, rj, orot[j])
            jac[0, iq] = p[1] * w[2] - p[2] * w[1]   # p x w: the world origin's velocity
            jac[1, iq] = p[2] * w[0] - p[0] * w[2]
            jac[2, iq] = p[0] * w[1] - p[1] * w[0]
            for x in range(3):
                jac[3 + x, iq] = w[x]
        else:
            orot[j] = rp3
            for x in range(3):
                p[x] += w[x] * q[iq]
                jac[x, iq] = w[x]
                jac[3 + x, iq] = 0.0
    for i in range(k):
        j = fint[i]
        _mv3(orot[j], fflt[i, 9:], tmp)
        for x in range(3):
            pos[i, x] = opos[j, x] + tmp[x]
    for x in range(3):
        for b in range(3):
            pl[x, b] = fflt[ip, 3 * x + b]
    _mm3(orot[fint[ip]], pl, rot)


@njit(cache=True, error_model="numpy")
def _kinematics_kernel(q, jint, jflt, fint, fflt, mask6, asel, ip):
    """Forward kinematics of a tree of 1-DoF revolute and prismatic joints (Pinocchio's
    ``oMi[j] = oMi[parent] jointPlacement[j] X_j(q)``), the frames' origins, the platform's
    rotation, the stacked frame rows (point rows ``w_j x (p_k - p_j)`` or the axis, angular
    rows ``w_j``, masked by the frame's support) and A_sel of them."""
    nj = jint.shape[0]
    nv = q.size
    k = fint.size
    orot = np.empty((nj, 3, 3))
    opos = np.empty((nj, 3))
    jac = np.empty((6, nv))
    pos = np.empty((k, 3))
    rot = np.empty((3, 3))
    _placements(q, jint, jflt, fint, fflt, ip, orot, opos, jac, pos, rot)
    stack = np.empty((6 * k, nv))
    for i in range(k):
        pk = pos[i]
        for c in range(nv):
            stack[3 * i, c] = mask6[3 * i, c] * (jac[0, c] + jac[4, c] * pk[2] - jac[5, c] * pk[1])
            stack[3 * i + 1, c] = mask6[3 * i, c] * (jac[1, c] + jac[5, c] * pk[0] -
                                                     jac[3, c] * pk[2])
            stack[3 * i + 2, c] = mask6[3 * i, c] * (jac[2, c] + jac[3, c] * pk[1] -
                                                     jac[4, c] * pk[0])
            for a in range(3):
                stack[3 * k + 3 * i + a, c] = mask6[3 * i, c] * jac[3 + a, c]
    return pos, rot, stack, asel @ stack


@njit(cache=True, error_model="numpy")
def _newton_kernel(a, pos, dpos, rows, pose, target, angle, full, welds, tol):
    """One Newton step of [closures; task - target]: (max |residual|, the step)."""
    res_c = full if welds else dpos @ pos.ravel()
    nr = rows.size
    m = target.size
    res = np.empty(nr + m)
    for i in range(nr):
        res[i] = res_c[rows[i]]
    for i in range(m):
        e = pose[i] - target[i]
        if angle[i]:
            e = (e + np.pi) % (2.0 * np.pi) - np.pi
        res[nr + i] = e
    err = np.max(np.abs(res))
    if err < tol or not np.isfinite(err):
        return err, np.zeros(nr + m), 0.0
    dq = np.linalg.solve(a, res)
    return err, dq, np.max(np.abs(dq))


@njit(cache=True, error_model="numpy")
def _pose_terms_kernel(a, mass, act, m, asel, einv, spatial):
    """The pose-only terms of (f, B): R (the last m columns of [Jc; Jy]^-1), W = M_r^-1 R^T,
    B = M_r^-1 (S R)^T (M_r = R^T M R) and the drift map P = -W M [Jc; Jy]^-1 A_sel' with
    A_sel' the selection, its rpy rows by E^-1 (f = W h + P d for the stacked frame drift d)."""
    ainv = np.linalg.inv(a)
    nv = a.shape[0]
    n = act.size
    r = np.ascontiguousarray(ainv[:, nv - m:])
    rt = np.ascontiguousarray(r.T)
    mass = np.ascontiguousarray(mass)
    mr = rt @ (mass @ r)
    rhs = np.empty((m, n + nv))
    for j in range(n):
        rhs[:, j] = r[act[j]]
    rhs[:, n:] = rt
    sol = np.linalg.solve(mr, rhs)
    w = np.ascontiguousarray(sol[:, n:])
    sel = asel.copy()
    if spatial:
        sel[nv - 3:] = einv @ asel[nv - 3:]
    pm = -((w @ mass) @ ainv)
    return (r, w, np.ascontiguousarray(sol[:, :n]), pm @ sel,
            np.ascontiguousarray(pm[:, nv - 3:]) @ einv)


@njit(cache=True, error_model="numpy")
def _f_kernel(djac, mask, pos, stack, v, yd, pdrift, w, bias, extra):
    """f = W h + P d - extra (:func:`_pose_terms_kernel`) with the stacked frame drift d: per
    frame k the point drift dJ_lin vm + (dJ_ang vm) x p_k + w x p' (vm = mask_k v) and the
    angular drift dJ_ang vm; NaN where the velocity yd is not finite."""
    k = pos.shape[0]
    nv = v.size
    djac = np.ascontiguousarray(djac)
    drift = np.empty(6 * k)
    sv = stack @ v
    vm = np.empty(nv)
    for i in range(k):
        for c in range(nv):
            vm[c] = mask[i, c] * v[c]
        dv = djac @ vm
        p = pos[i]
        om = sv[3 * k + 3 * i:3 * k + 3 * i + 3]
        pd = sv[3 * i:3 * i + 3]
        drift[3 * i] = dv[0] + dv[4] * p[2] - dv[5] * p[1] + om[1] * pd[2] - om[2] * pd[1]
        drift[3 * i + 1] = dv[1] + dv[5] * p[0] - dv[3] * p[2] + om[2] * pd[0] - om[0] * pd[2]
        drift[3 * i + 2] = dv[2] + dv[3] * p[1] - dv[4] * p[0] + om[0] * pd[1] - om[1] * pd[0]
        drift[3 * k + 3 * i] = dv[3]
        drift[3 * k + 3 * i + 1] = dv[4]
        drift[3 * k + 3 * i + 2] = dv[5]
    f = w @ bias + pdrift @ drift - extra
    for x in yd:
        if not math.isfinite(x):
            f[:] = np.nan
    return f


# ------------------------------------------------------------ the compiled tree, one call
# A tree of 1-DoF revolute and prismatic joints without weld closures is evaluated whole here:
# its constants are packed in two arrays (ci: integers, cf: floats; PinocchioRobot._pack) and
# the state of the last pose lies in one float buffer st (its parts at the offsets ci[8:]) and
# one integer buffer si, written in place: a call unboxes five arrays and boxes none.
_ST_PARTS = ("q", "q0", "pose", "target", "orot", "opos", "jac", "pos", "rot", "a", "lu", "einv",
             "r", "w", "b", "pm", "mass", "f", "ib")
_SI_KIN, _SI_TERMS, _SI_PIV = 0, 1, 2   # si: st holds a pose's kinematics; its (f, B) terms
_CI_HDR = 8 + len(_ST_PARTS) + 1         # the sizes, then the offsets of the parts of st


def _st_sizes(nj: int, nv: int, k: int, m: int, n: int) -> tuple[int, ...]:
    return (nv, nv, m, m, 9 * nj, 3 * nj, 6 * nv, 3 * k, 9, nv * nv, nv * nv, 9, nv * m, m * nv,
            m * n, m * nv, nv * nv, m, 36 * nj)


@njit(cache=True)
def _st(ci, st):
    """Views of the state buffer's parts (in the order of _ST_PARTS)."""
    nj, nv, k, m, n = ci[0], ci[1], ci[2], ci[3], ci[4]
    o = ci[8:_CI_HDR]
    return (st[o[0]:o[1]], st[o[1]:o[2]], st[o[2]:o[3]], st[o[3]:o[4]],
            st[o[4]:o[5]].reshape((nj, 3, 3)), st[o[5]:o[6]].reshape((nj, 3)),
            st[o[6]:o[7]].reshape((6, nv)), st[o[7]:o[8]].reshape((k, 3)),
            st[o[8]:o[9]].reshape((3, 3)), st[o[9]:o[10]].reshape((nv, nv)),
            st[o[10]:o[11]].reshape((nv, nv)), st[o[11]:o[12]].reshape((3, 3)),
            st[o[12]:o[13]].reshape((nv, m)), st[o[13]:o[14]].reshape((m, nv)),
            st[o[14]:o[15]].reshape((m, n)), st[o[15]:o[16]].reshape((m, nv)),
            st[o[16]:o[17]].reshape((nv, nv)), st[o[17]:o[18]],
            st[o[18]:o[19]].reshape((nj, 6, 6)))


@njit(cache=True)
def _consts(ci, cf):
    """Views of the packed constants: joints (parent, kind, index), frames' joints, the rows
    of [Jc; Jy] as (plus, minus) stacked rows, drive indices, angle flags; joint axes and
    placements, frame placements, inertias, armature, support masks, gravity, tolerance."""
    nj, nv, k, m, n = ci[0], ci[1], ci[2], ci[3], ci[4]
    o = _CI_HDR
    jint = ci[o:o + 3 * nj].reshape((nj, 3))
    o += 3 * nj
    fint = ci[o:o + k]
    o += k
    rp = ci[o:o + nv]
    rm = ci[o + nv:o + 2 * nv]
    act = ci[o + 2 * nv:o + 2 * nv + n]
    ang = ci[o + 2 * nv + n:o + 2 * nv + n + m]
    jflt = cf[:15 * nj].reshape((nj, 15))
    o = 15 * nj
    fflt = cf[o:o + 12 * k].reshape((k, 12))
    o += 12 * k
    inert = cf[o:o + 13 * nj].reshape((nj, 13))
    o += 13 * nj
    arm = cf[o:o + nv]
    o += nv
    mask = cf[o:o + k * nv].reshape((k, nv))
    o += k * nv
    return jint, fint, rp, rm, act, ang, jflt, fflt, inert, arm, mask, cf[o:o + 3], cf[o + 3]


@njit(cache=True)
def _lu_factor(a, piv):
    """In place: P a = L U (partial pivoting, unit L below the diagonal); False if singular."""
    n = a.shape[0]
    for kk in range(n):
        p = kk
        big = abs(a[kk, kk])
        for i in range(kk + 1, n):
            if abs(a[i, kk]) > big:
                big = abs(a[i, kk])
                p = i
        piv[kk] = p
        if not big > 0.0:
            return False
        if p != kk:
            for j in range(n):
                t = a[kk, j]
                a[kk, j] = a[p, j]
                a[p, j] = t
        inv = 1.0 / a[kk, kk]
        for i in range(kk + 1, n):
            lik = a[i, kk] * inv
            a[i, kk] = lik
            if lik != 0.0:
                for j in range(kk + 1, n):
                    a[i, j] -= lik * a[kk, j]
    return True


@njit(cache=True)
def _lu_solve(lu, piv, b):
    """b <- a^-1 b with _lu_factor's factors of a."""
    n = lu.shape[0]
    for kk in range(n):
        p = piv[kk]
        if p != kk:
            t = b[kk]
            b[kk] = b[p]
            b[p] = t
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= lu[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= lu[i, j] * b[j]
        b[i] = s / lu[i, i]


@njit(cache=True)
def _lu_solve_t(lu, piv, b):
    """b <- a^-T b with _lu_factor's factors of a (a^T = U^T L^T P)."""
    n = lu.shape[0]
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= lu[j, i] * b[j]
        b[i] = s / lu[i, i]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= lu[j, i] * b[j]
        b[i] = s
    for kk in range(n - 1, -1, -1):
        p = piv[kk]
        if p != kk:
            t = b[kk]
            b[kk] = b[p]
            b[p] = t


@njit(cache=True)
def _tree_eval(ci, parts, cons, target):
    """The kinematics at st's q into st: joint placements, the world joint Jacobian, the
    frames' origins, the platform's rotation, [Jc; Jy] (its rpy rows by E^-1 for a spatial
    task: omega = E rpy') and the pose. Returns max |[closures; pose - target]| (inf if NaN)."""
    nv, k, m, nr, task, ip = ci[1], ci[2], ci[3], ci[5], ci[6], ci[7]
    q, _, pose, _, orot, opos, jac, pos, rot, a, _, einv = parts[:12]
    jint, fint, rp, rm, _, ang, jflt, fflt = cons[:8]
    mask = cons[10]
    _placements(q, jint, jflt, fint, fflt, ip, orot, opos, jac, pos, rot)
    for i in range(nv):
        ai = a[i]
        for c in range(nv):
            ai[c] = 0.0
        for sgn in range(2):
            srow = rp[i] if sgn == 0 else rm[i]
            if srow < 0:
                continue
            sg = 1.0 if sgn == 0 else -1.0
            if srow < 3 * k:  # a point row: mask (J_lin + J_ang x p)
                fi, comp = srow // 3, srow % 3
                mk = mask[fi]
                p0, p1, p2 = pos[fi, 0], pos[fi, 1], pos[fi, 2]
                if comp == 0:
                    for c in range(nv):
                        ai[c] += sg * mk[c] * (jac[0, c] + jac[4, c] * p2 - jac[5, c] * p1)
                elif comp == 1:
                    for c in range(nv):
                        ai[c] += sg * mk[c] * (jac[1, c] + jac[5, c] * p0 - jac[3, c] * p2)
                else:
                    for c in range(nv):
                        ai[c] += sg * mk[c] * (jac[2, c] + jac[3, c] * p1 - jac[4, c] * p0)
            else:  # an angular row: mask J_ang
                fi = (srow - 3 * k) // 3
                mk = mask[fi]
                jr = jac[3 + (srow - 3 * k) % 3]
                for c in range(nv):
                    ai[c] += sg * mk[c] * jr[c]
    pose[0] = pos[ip, 0]
    pose[1] = pos[ip, 1]
    if task == 0:
        pose[2] = math.atan2(rot[1, 0], rot[0, 0])
    elif task >= 2:
        pose[2] = pos[ip, 2]
    if task == 3:  # roll-pitch-yaw as pin.rpy.matrixToRpy (R = Rz Ry Rx), pitch in [-pi/2, pi/2]
        pose[5] = math.atan2(rot[1, 0], rot[0, 0])
        pose[4] = math.atan2(-rot[2, 0], math.sqrt(rot[0, 0] ** 2 + rot[1, 0] ** 2))
        pose[3] = math.atan2(rot[2, 1], rot[2, 2])
        cp, sp = math.cos(pose[4]), math.sin(pose[4])
        cy, sy = math.cos(pose[5]), math.sin(pose[5])
        einv[0, 0], einv[0, 1], einv[0, 2] = cy / cp, sy / cp, 0.0
        einv[1, 0], einv[1, 1], einv[1, 2] = -sy, cy, 0.0
        einv[2, 0], einv[2, 1], einv[2, 2] = cy * sp / cp, sy * sp / cp, 1.0
        for c in range(nv):
            w0, w1, w2 = a[nv - 3, c], a[nv - 2, c], a[nv - 1, c]
            for x in range(3):
                a[nv - 3 + x, c] = einv[x, 0] * w0 + einv[x, 1] * w1 + einv[x, 2] * w2
    posf = pos.ravel()
    err = 0.0
    for i in range(nr):
        e = abs(posf[rp[i]] - posf[rm[i]])
        if not e <= err:
            err = e
    for i in range(m):
        e = pose[i] - target[i]
        if ang[i]:
            e = (e + np.pi) % (2.0 * np.pi) - np.pi
        e = abs(e)
        if not e <= err:
            err = e
    return err if math.isfinite(err) else np.inf


@njit(cache=True)
def _tree_solve(ci, cf, st, si, target, start, warm, max_iter):
    """:func:`_tree_solve_v` on the views of st and the constants."""
    return _tree_solve_v(ci, _st(ci, st), _consts(ci, cf), si, target, start, warm, max_iter)


@njit(cache=True)
def _tree_solve_v(ci, parts, cons, si, target, start, warm, max_iter):
    """Newton on [closures; task(q) - target] (the pose kept by st when it holds target), from
    st's q and its factored [Jc; Jy] (warm) or from start. Returns 1 (st holds the solution and
    its kinematics), 0 (no convergence: st's kinematics dropped, q restored) or 2 (target not
    finite). The first step from a solved pose is the predictor R (target - pose)."""
    nv, m, nr = ci[1], ci[3], ci[5]
    q, q0, pose, tgt, _, _, _, pos, _, a, lu = parts[:11]
    rp, rm, ang = cons[2], cons[3], cons[5]
    tol = cons[12]
    piv = si[_SI_PIV:_SI_PIV + nv]
    for i in range(m):
        if not math.isfinite(target[i]):
            return 2
    if warm and si[_SI_KIN] == 1:
        same = True
        for i in range(m):
            if tgt[i] != target[i]:
                same = False
        if same:
            return 1
        have_lu = True
        # the residual at the solved pose: its closures (below tol), the pose error
        posf = pos.ravel()
        err = 0.0
        for i in range(nr):
            e = abs(posf[rp[i]] - posf[rm[i]])
            if e > err:
                err = e
        for i in range(m):
            e = pose[i] - target[i]
            if ang[i]:
                e = (e + np.pi) % (2.0 * np.pi) - np.pi
            if abs(e) > err:
                err = abs(e)
    else:
        for i in range(nv):
            q[i] = start[i]
        err = _tree_eval(ci, parts, cons, target)
        have_lu = False
    for i in range(nv):
        q0[i] = q[i]
    for i in range(m):
        tgt[i] = target[i]
    si[_SI_TERMS] = 0
    res = np.empty(nv)
    ok = False
    for _ in range(max_iter + 1):
        if err < tol:
            ok = True
            break
        if not err < np.inf:
            break
        if not have_lu:
            lu[:, :] = a
            if not _lu_factor(lu, piv):
                break
        posf = pos.ravel()
        for i in range(nr):
            res[i] = posf[rp[i]] - posf[rm[i]]
        for i in range(m):
            e = pose[i] - target[i]
            if ang[i]:
                e = (e + np.pi) % (2.0 * np.pi) - np.pi
            res[nr + i] = e
        _lu_solve(lu, piv, res)
        big = 0.0
        for i in range(nv):
            if not abs(res[i]) <= big:
                big = abs(res[i])
        if not big <= 2.0:
            break
        for i in range(nv):
            q[i] -= res[i]
        err = _tree_eval(ci, parts, cons, target)
        have_lu = False
    if not ok:
        for i in range(nv):
            q[i] = q0[i]
        si[_SI_KIN] = 0
        return 0
    if not have_lu:
        lu[:, :] = a
        if not _lu_factor(lu, piv):
            si[_SI_KIN] = 0
            return 0
    si[_SI_KIN] = 1
    return 1


@njit(cache=True)
def _body_inertia(inert, orot, opos, j, out):
    """out (6, 6) = body j's spatial inertia in the world at the origin, for V = (v, w) (v the
    velocity of the body's point at the origin): [[m I, -m [c]x], [m [c]x, I_w + m (|c|^2 I
    - c c^T)]] with c its centre of mass and I_w = R I_c R^T."""
    mass = inert[j, 0]
    c0 = opos[j, 0] + orot[j, 0, 0] * inert[j, 1] + orot[j, 0, 1] * inert[j, 2] + \
        orot[j, 0, 2] * inert[j, 3]
    c1 = opos[j, 1] + orot[j, 1, 0] * inert[j, 1] + orot[j, 1, 1] * inert[j, 2] + \
        orot[j, 1, 2] * inert[j, 3]
    c2 = opos[j, 2] + orot[j, 2, 0] * inert[j, 1] + orot[j, 2, 1] * inert[j, 2] + \
        orot[j, 2, 2] * inert[j, 3]
    for x in range(6):
        for y in range(6):
            out[x, y] = 0.0
    for x in range(3):
        out[x, x] = mass
    out[0, 4], out[0, 5], out[1, 3] = mass * c2, -mass * c1, -mass * c2
    out[1, 5], out[2, 3], out[2, 4] = mass * c0, mass * c1, -mass * c0
    for x in range(3):
        for y in range(3):
            out[3 + y, x] = out[x, 3 + y]
    cc = c0 * c0 + c1 * c1 + c2 * c2
    cv = (c0, c1, c2)
    for x in range(3):   # row x of R I_c, then of (R I_c) R^T
        ra, rb, rc = orot[j, x, 0], orot[j, x, 1], orot[j, x, 2]
        r0 = ra * inert[j, 4] + rb * inert[j, 7] + rc * inert[j, 10]
        r1 = ra * inert[j, 5] + rb * inert[j, 8] + rc * inert[j, 11]
        r2 = ra * inert[j, 6] + rb * inert[j, 9] + rc * inert[j, 12]
        for y in range(3):
            s = r0 * orot[j, y, 0] + r1 * orot[j, y, 1] + r2 * orot[j, y, 2]
            out[3 + x, 3 + y] = s - mass * cv[x] * cv[y] + (mass * cc if x == y else 0.0)


@njit(cache=True, inline="always")
def _mv6(a, x, out):
    """out = a x for a 6 x 6 matrix."""
    for i in range(6):
        s = 0.0
        for j in range(6):
            s += a[i, j] * x[j]
        out[i] = s


@njit(cache=True)
def _tree_terms(ci, parts, cons, si):
    """The pose-only terms of (f, B) at st's pose: M (composite rigid bodies, armature on the
    diagonal), R = [Jc; Jy]^-1 [0; I], W = M_r^-1 R^T, B = M_r^-1 (S R)^T (M_r = R^T M R) and
    the drift map P = -W M [Jc; Jy]^-1."""
    nj, nv, m, n = ci[0], ci[1], ci[3], ci[4]
    orot, opos, jac, lu = parts[4], parts[5], parts[6], parts[10]
    r, w, b, pm, mass = parts[12], parts[13], parts[14], parts[15], parts[16]
    jint, act, inert, arm = cons[0], cons[4], cons[8], cons[9]
    piv = si[_SI_PIV:_SI_PIV + nv]
    # composite inertias (6 x 6, world, at the origin), summed from the leaves
    ib = parts[18]
    for j in range(1, nj):
        _body_inertia(inert, orot, opos, j, ib[j])
    ic = ib.copy()
    for j in range(nj - 1, 0, -1):
        par = jint[j, 0]
        if par > 0:
            ic[par] += ic[j]
    fj = np.empty(6)
    for j in range(1, nj):
        iv = jint[j, 2]
        for y in range(6):
            s = 0.0
            for x in range(6):
                s += ic[j, y, x] * jac[x, iv]
            fj[y] = s
        i = j
        while i > 0:
            ii = jint[i, 2]
            s = 0.0
            for y in range(6):
                s += jac[y, ii] * fj[y]
            mass[ii, iv] = s
            mass[iv, ii] = s
            i = jint[i, 0]
    for i in range(nv):
        mass[i, i] += arm[i]
    # R: the last m columns of [Jc; Jy]^-1
    x = np.empty(nv)
    for c in range(m):
        for i in range(nv):
            x[i] = 0.0
        x[nv - m + c] = 1.0
        _lu_solve(lu, piv, x)
        for i in range(nv):
            r[i, c] = x[i]
    mr_ = np.zeros((nv, m))                           # M R
    for i in range(nv):
        for kk in range(nv):
            mik = mass[i, kk]
            if mik != 0.0:
                for c in range(m):
                    mr_[i, c] += mik * r[kk, c]
    mred = np.zeros((m, m))                           # M_r = R^T M R
    for i in range(m):
        for c in range(i, m):
            s = 0.0
            for kk in range(nv):
                s += r[kk, i] * mr_[kk, c]
            mred[i, c] = s
            mred[c, i] = s
    pm_piv = np.empty(m, dtype=np.int64)
    if not _lu_factor(mred, pm_piv):
        return False
    y = np.empty(m)
    for j in range(n):
        for i in range(m):
            y[i] = r[act[j], i]
        _lu_solve(mred, pm_piv, y)
        for i in range(m):
            b[i, j] = y[i]
    for j in range(nv):
        for i in range(m):
            y[i] = r[j, i]
        _lu_solve(mred, pm_piv, y)
        for i in range(m):
            w[i, j] = y[i]
    for i in range(m):                                # P = -W M [Jc; Jy]^-1
        for c in range(nv):
            s = 0.0
            for kk in range(nv):
                s += w[i, kk] * mass[kk, c]
            x[c] = -s
        _lu_solve_t(lu, piv, x)
        for c in range(nv):
            pm[i, c] = x[c]
    si[_SI_TERMS] = 1
    return True


@njit(cache=True)
def _tree_dynamics(ci, cf, st, si, target, yd, start, warm, max_iter):
    """(f, B) of y'' = B u - f at (target, yd) into st's f and b: the pose solved
    (:func:`_tree_solve`), its terms (:func:`_tree_terms`) once per pose, then with v = R y'
    the bodies' velocities V_j = V_p + S_j v_j and drift accelerations A_j = A_p + V_j x S_j v_j
    (the classical acceleration of a frame point p: a + alpha x p + w x p'), the bias
    h = C v + g by Newton-Euler (F_j = I_j (A_j - g) + V_j x* I_j V_j summed to the root) and
    f = W h + P d with d the rows' drift (rpy rows: E^-1 (alpha - E' rpy')).
    Returns _tree_solve's status (3: a singular reduced mass matrix; 4: solved, f NaN for
    a velocity that is not finite)."""
    nj, nv, k, m, task = ci[0], ci[1], ci[2], ci[3], ci[6]
    parts = _st(ci, st)
    cons = _consts(ci, cf)
    status = _tree_solve_v(ci, parts, cons, si, target, start, warm, max_iter)
    if status != 1:
        return status
    if si[_SI_TERMS] != 1:
        if not _tree_terms(ci, parts, cons, si):
            return 3
    pose, jac, pos, r, w, pm, f = parts[2], parts[6], parts[7], parts[12], parts[13], \
        parts[15], parts[17]
    einv, ib = parts[11], parts[18]
    jint, fint, rp, rm = cons[:4]
    grav = cons[11]
    finite = True
    for i in range(m):
        if not math.isfinite(yd[i]):
            finite = False
    if not finite:
        for i in range(m):
            f[i] = np.nan
        return 4
    v = np.zeros(nv)
    for i in range(nv):
        for c in range(m):
            v[i] += r[i, c] * yd[c]
    vel = np.zeros((nj, 6))     # V_j = (velocity of the world origin, w), world
    acc = np.zeros((nj, 6))     # A_j with v' = 0 (the drift), world
    frc = np.zeros((nj, 6))
    iv6 = np.empty(6)
    ag = np.zeros(6)
    for j in range(1, nj):
        par, iv = jint[j, 0], jint[j, 2]
        qd = v[iv]
        vp = vel[par]
        vj = vel[j]
        for x in range(6):
            vj[x] = vp[x] + jac[x, iv] * qd
        s0, s1, s2 = jac[0, iv] * qd, jac[1, iv] * qd, jac[2, iv] * qd
        t0, t1, t2 = jac[3, iv] * qd, jac[4, iv] * qd, jac[5, iv] * qd
        # V_j x (S qd) = (w x s + v x t, w x t)
        a_ = acc[j]
        ap = acc[par]
        a_[0] = ap[0] + vj[4] * s2 - vj[5] * s1 + vj[1] * t2 - vj[2] * t1
        a_[1] = ap[1] + vj[5] * s0 - vj[3] * s2 + vj[2] * t0 - vj[0] * t2
        a_[2] = ap[2] + vj[3] * s1 - vj[4] * s0 + vj[0] * t1 - vj[1] * t0
        a_[3] = ap[3] + vj[4] * t2 - vj[5] * t1
        a_[4] = ap[4] + vj[5] * t0 - vj[3] * t2
        a_[5] = ap[5] + vj[3] * t1 - vj[4] * t0
        for x in range(3):
            ag[x] = a_[x] - grav[x]
            ag[3 + x] = a_[3 + x]
        fj = frc[j]
        _mv6(ib[j], ag, fj)
        _mv6(ib[j], vj, iv6)
        # V x* F = (w x f, w x n + v x f)
        f0, f1, f2, n0, n1, n2 = iv6[0], iv6[1], iv6[2], iv6[3], iv6[4], iv6[5]
        fj[0] += vj[4] * f2 - vj[5] * f1
        fj[1] += vj[5] * f0 - vj[3] * f2
        fj[2] += vj[3] * f1 - vj[4] * f0
        fj[3] += vj[4] * n2 - vj[5] * n1 + vj[1] * f2 - vj[2] * f1
        fj[4] += vj[5] * n0 - vj[3] * n2 + vj[2] * f0 - vj[0] * f2
        fj[5] += vj[3] * n1 - vj[4] * n0 + vj[0] * f1 - vj[1] * f0
    h = np.empty(nv)
    for j in range(nj - 1, 0, -1):
        par, iv = jint[j, 0], jint[j, 2]
        s = 0.0
        for x in range(6):
            s += jac[x, iv] * frc[j, x]
        h[iv] = s
        if par > 0:
            for x in range(6):
                frc[par, x] += frc[j, x]
    # the drift of the rows: classical accelerations of the frames' points, angular ones
    g = np.empty(nv)
    for i in range(nv):
        val = 0.0
        for sgn in range(2):
            srow = rp[i] if sgn == 0 else rm[i]
            if srow < 0:
                continue
            if srow < 3 * k:
                fi, comp = srow // 3, srow % 3
                vb, ab = vel[fint[fi]], acc[fint[fi]]
                p0, p1, p2 = pos[fi, 0], pos[fi, 1], pos[fi, 2]
                pd0 = vb[0] + vb[4] * p2 - vb[5] * p1
                pd1 = vb[1] + vb[5] * p0 - vb[3] * p2
                pd2 = vb[2] + vb[3] * p1 - vb[4] * p0
                if comp == 0:
                    d = ab[0] + ab[4] * p2 - ab[5] * p1 + vb[4] * pd2 - vb[5] * pd1
                elif comp == 1:
                    d = ab[1] + ab[5] * p0 - ab[3] * p2 + vb[5] * pd0 - vb[3] * pd2
                else:
                    d = ab[2] + ab[3] * p1 - ab[4] * p0 + vb[3] * pd1 - vb[4] * pd0
            else:
                fi = (srow - 3 * k) // 3
                d = acc[fint[fi], 3 + (srow - 3 * k) % 3]
            val += d if sgn == 0 else -d
        g[i] = val
    if task == 3:  # rpy'' = E^-1 (alpha - E' rpy')
        cp, sp = math.cos(pose[4]), math.sin(pose[4])
        cy, sy = math.cos(pose[5]), math.sin(pose[5])
        dp, dy = yd[4], yd[5]
        dr = yd[3]
        c0 = (-sp * cy * dp - cp * sy * dy) * dr - cy * dy * dp
        c1 = (cp * cy * dy - sp * sy * dp) * dr - sy * dy * dp
        c2 = -cp * dp * dr
        a0, a1, a2 = g[nv - 3] - c0, g[nv - 2] - c1, g[nv - 1] - c2
        for x in range(3):
            g[nv - 3 + x] = einv[x, 0] * a0 + einv[x, 1] * a1 + einv[x, 2] * a2
    for i in range(m):
        s = 0.0
        for c in range(nv):
            s += w[i, c] * h[c] + pm[i, c] * g[c]
        f[i] = s
    return 1


_EYE3, _EMPTY = np.eye(3), np.zeros(0)
_F64 = np.dtype(np.float64)  # the dtype of float arrays (a singleton; others take _vector)


def _rank(a) -> int:
    if a.size == 0:
        return 0
    s = np.linalg.svd(a, compute_uv=False)
    return int(np.sum(s > 1e-9 * max(1.0, s[0])))


def _vector(v, size: int, name: str) -> np.ndarray:
    if type(v) is np.ndarray and v.dtype == np.float64 and v.shape == (size,) and \
            math.isfinite(v.sum()):
        return v  # the common case, checked cheaply (a sum of finite values is finite)
    a = np.asarray(v, dtype=float)
    if a.shape != (size,):
        raise ArgumentError(f"{name}: expected {size} values, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ArgumentError(f"{name}: expected finite values, got {a.tolist()}")
    return a
