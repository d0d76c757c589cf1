r"""The gear plant: gear backlash in every drive (docs/design.md, section 7).

The paper removes backlash but never simulates it; this plant does. Each drive i is a motor inertia
``J_m`` (reflected to the gear output) driven by the torque ``u_i``, coupled to link 1 of leg i
through a gear with total play ``2 alpha`` (at the output), torsional contact stiffness ``k`` and
damping ``c``; the motor may have viscous friction ``f_m``. With the motor angle ``theta_m``
(reflected to the output) and the link angle ``phi`` the gear's total deflection is

.. math:: \delta = \theta_m - \varphi ,

and the transmitted torque ``tau`` acts on the motor as ``-tau`` and on link 1 as ``+tau``::

    J_m theta_m'' = u - tau - f_m theta_m'
    M_r(y) y''    = J_a(y)^T tau - h(y, y')        (link-side inertia only)

The robot's ``rotor_inertia`` (the reflected motor inertia of the rigid model) moves to the motor
side: the link side is the robot with ``J1 - rotor_inertia``, and ``J_m`` defaults to
``rotor_inertia``, so for ``alpha -> 0`` and ``k -> infinity`` this plant tends to
:class:`~antibacklash.plants.RigidPlant` of the same robot.

Backlash laws (``model``)
-------------------------
``"physical"`` (default): the model of Nordin, Galic & Gutman, "New models for backlash and gear
play", Int. J. Adaptive Control and Signal Processing 11 (1997) 49-63. A backlash state
``b in [-alpha, alpha]`` (the position inside the play) splits the deflection into play and
elastic twist, ``delta = b + (delta - b)``, and

.. math::

    \tau = k (\delta - b) + c (\delta' - b'),\qquad
    b' = \begin{cases}
        \max(0, w) & b = -\alpha \\ w & |b| < \alpha \\ \min(0, w) & b = \alpha
    \end{cases},\qquad w = \delta' + \tfrac{k}{c}(\delta - b).

While the teeth are apart ``tau = 0`` exactly (the twist relaxes, ``k s + c s' = 0`` with
``s = delta - b``); on a flank ``tau = c w`` has the flank's sign, and the gear leaves the flank
when the torque would change sign instead of pulling. For ``c -> 0`` it becomes the dead-zone
model (and for ``c = 0`` or ``alpha = 0`` the plant uses the dead-zone law, which then coincides).

``"deadzone"``: the classical dead-zone spring-damper,
``tau = k dz(delta) + c delta'`` for ``|delta| > alpha``, else 0, with
``dz(delta) = delta - alpha sign(delta)``. Its damping term gives a *wrong-signed* (pulling)
torque while the gear separates (``delta' `` opposite to the flank): the flaw Nordin et al.
point out; kept as an option for comparison.

Contact state (``contact``, per drive): ``+1`` on the positive flank (``b = alpha``, or
``delta > alpha`` for the dead zone), ``-1`` on the negative flank, ``0`` teeth apart. A *gap
crossing* is a move from one flank to the other (``+1 -> -1`` or ``-1 -> +1``, through any time
apart); touching and leaving the same flank is not a crossing.

Integration and the step rule
-----------------------------
Classical RK4 over the state ``[y, y', theta_m, theta_m']`` with the contact modes held during a
step; every change of contact inside a step is located (interpolated switching function refined by
regula falsi) and the step split there, so impacts and separations are resolved far below the step
size and crossings that begin and end inside one control period are counted. The free relaxation
of the twist ``s`` is integrated exactly (``s(t) = s_0 exp(-k t / c)``), so the stiff rate ``k/c``
of the physical law puts no limit on the step. The step is limited by the contact modes: with the
inverse inertia matrix seen by the gears, ``W = diag(1 / J_m) + J_a M_r^{-1} J_a^T`` (link-side
``M_r``), the fastest contact eigenvalue is bounded by

.. math:: \Omega = \tfrac{\gamma}{2} + \sqrt{\gamma^2 / 4 + \omega^2},\qquad
    \omega^2 = \lambda_{max}(K^{1/2} W K^{1/2}),\quad \gamma = \lambda_{max}(C^{1/2} W C^{1/2})

(``K``, ``C`` the diagonal stiffness and damping; ``Omega = omega`` without damping), evaluated at
the home pose and at each reset pose (motor friction adds ``f_m / J_m`` to ``gamma``).
The rule: ``max_step <= 2 pi / (N Omega)``. Automatic (``max_step=None``):
``N = STEPS_PER_CONTACT_PERIOD = 20`` (``Omega dt = 0.31``: RK4 loses about 1.3e-5 of an undamped
contact oscillation's energy per step, 3e-4 per oscillation, against 0.7 per oscillation of
physical damping at 0.1 of critical), and never above the rigid plant's 0.5 ms. A given
``max_step`` must satisfy ``N >= MIN_STEPS_PER_CONTACT_PERIOD = 10`` (``Omega dt <= 0.63``; RK4
is stable to 2.8 but loses about 1 % of the oscillation's energy per period there), else
:class:`~antibacklash.errors.ConfigError` (a ``ValueError``). The control period is unchanged:
:meth:`BacklashPlant.step` sub-steps inside it.

Default parameters (a precision planetary gear)
-----------------------------------------------
The defaults describe the class of single-stage precision (servo) planetary gearboxes with a
frame of about 70-90 mm and a rated output torque of about 40-80 N m (the default path needs up
to about 14 N m per drive without and 30 N m with antibacklash preload). Catalogues of this class
list a torsional backlash of at most 3 arcmin for the standard grade (1 arcmin for reduced
backlash) and a torsional rigidity of roughly 5-10 N m/arcmin. Order-of-magnitude class values,
not a specific product:

* ``play = 3`` arcmin total (``2 alpha``; ``alpha = 4.36e-4`` rad), the standard grade;
* ``stiffness = 2.0e4`` N m/rad (5.8 N m/arcmin), the lower half of the class (a softer gear
  makes the play's effect more visible, not less);
* ``damping``: 0.1 of critical for the motor oscillating against a locked link,
  ``c = 2 * 0.1 * sqrt(k J_m) = 2.83`` N m s/rad (gear-mesh damping ratios of a few percent up to
  about 0.2 are the usual modelling range);
* ``motor_inertia = rotor_inertia`` of the robot (0.01 kg m^2 at the output for the default
  robot: the rigid model's reflected motor + gear inertia);
* ``motor_friction = 0``.

With these values (default robot) ``Omega = 1.57e3`` rad/s (250 Hz) at the home pose and the
automatic step is 0.2 ms (6 sub-steps per 1 ms control period).

Prismatic drives (a motor and a screw or rack with play on a linear axis) follow the same
equations in m and N: ``play_um`` (total play, um, default ``DEFAULT_PLAY_UM = 10``),
``stiffness`` in N/m (default ``J_m DEFAULT_GEAR_FREQUENCY^2``: the revolute default's gear
frequency, 1414 rad/s or 1.41 rad per 1 ms control period, with the drive's own motor mass),
``damping`` in N s/m, ``motor_inertia`` in kg, ``motor_friction`` in N s/m and ``encoder_um``.

Sensing (``sensing``)
---------------------
``"platform"`` (default): the controller receives the platform pose and velocity; ``"motor"``:
the forward kinematics of the motor angles, with an optional encoder resolution and a
compensation of the motor-to-link offset (``"none"``, ``"flank"``, ``"flank-twist"``,
``"gear-model"``): module :mod:`.sensing`, one class per compensation.

State
-----
The integrated state is one vector ``x = [y, y', theta_m, theta_m', phi]`` (6 + 3n; the link
angles ``phi`` are integrated along, see the kernels); :class:`StateLayout` names its slices.
The per-drive quantities the settings give (``alpha``, ``k``, ``c``, ``J_m``, ``f_m``, the law
per drive and the kernels' gear table) are derived once, :class:`DerivedGears`; everything else
the plant reads from ``self.settings``.

Start state (:meth:`BacklashPlant.reset`): motors at the link angles and velocities, every gear
centred in its play (``delta = b = 0``, teeth apart, no flank touched yet); the first contact is
therefore not a crossing. The controller's first torques take up the play within a few
milliseconds, one reason :func:`backlash_metrics` skips the first 50 ms.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from .. import schema as sch
from ..errors import ArgumentError, ConfigError, PlantError, ScenarioError, UnreachablePoseError
from ..robot import ParallelRobot, Robot
from . import _kernels as kn
from .base import Plant, PlantSettings
from .sensing import ARCMIN, COMPENSATIONS, SENSING, MotorEncoders, compensation

__all__ = [
    "ARCMIN",
    "BacklashPlant",
    "BacklashSettings",
    "DEFAULT_DAMPING_RATIO",
    "DerivedGears",
    "DEFAULT_GEAR_FREQUENCY",
    "DEFAULT_PLAY_ARCMIN",
    "DEFAULT_PLAY_UM",
    "DEFAULT_STIFFNESS",
    "METRICS_SKIP",
    "MIN_STEPS_PER_CONTACT_PERIOD",
    "MODELS",
    "PLANT_PARAMETERS",
    "STEPS_PER_CONTACT_PERIOD",
    "StateLayout",
    "UM",
    "backlash_metrics",
    "backlash_plant_from_dict",
    "contact_rate",
    "gear_inverse_inertia",
    "play_key",
    "play_unit",
]

#: Default total play 2 alpha, arcmin (standard-grade precision planetary gear).
DEFAULT_PLAY_ARCMIN = 3.0
#: Default torsional contact stiffness at the gear output, N m/rad (5.8 N m/arcmin).
DEFAULT_STIFFNESS = 2.0e4
#: Default total play 2 alpha of a prismatic drive, um (a ground ball screw or linear axis
#: without preload).
DEFAULT_PLAY_UM = 10.0
#: One micrometre in m.
UM = 1e-6
#: The revolute default's gear frequency, rad/s: ``sqrt(DEFAULT_STIFFNESS / J_m)`` of the motor
#: against a locked link for the default robot's ``J_m = 0.01`` kg m^2 (225 Hz; 1.41 rad per
#: 1 ms control period). A prismatic drive's default stiffness is ``J_m`` times its square.
DEFAULT_GEAR_FREQUENCY = math.sqrt(DEFAULT_STIFFNESS / 0.01)
_GEAR_FREQUENCY_SQUARED = DEFAULT_STIFFNESS / 0.01  # 1/s^2, exactly
#: Default damping as a fraction of critical for the motor against a locked link.
DEFAULT_DAMPING_RATIO = 0.1
#: Backlash laws accepted by ``model``.
MODELS = ("physical", "deadzone")
#: Automatic step: this many RK4 steps per period of the fastest contact mode.
STEPS_PER_CONTACT_PERIOD = 20
#: A given max_step must leave at least this many steps per period of the fastest contact mode.
MIN_STEPS_PER_CONTACT_PERIOD = 10
#: The automatic step never exceeds the rigid plant's default step, s.
RIGID_MAX_STEP = 5e-4
#: Start-up time excluded from the backlash metrics, s.
METRICS_SKIP = 0.05
#: Located contact changes per control period before switching at step ends only.
MAX_EVENTS_PER_PERIOD = 64

# ------------------------------------------------------------------------------- parameters
@dataclasses.dataclass(frozen=True, eq=False)
class BacklashSettings(PlantSettings):
    """Settings of :class:`BacklashPlant`; per-drive fields take a number (every drive) or a list
    of n numbers (one per drive)."""

    of = "backlash plant"
    play_arcmin: float | tuple = sch.setting(
        DEFAULT_PLAY_ARCMIN, sch.per_drive(nonnegative=True),
        "total play 2 alpha at the gear output of a revolute drive, arcmin (>= 0; per drive)")
    play_um: float | tuple = sch.setting(
        DEFAULT_PLAY_UM, sch.per_drive(nonnegative=True),
        "total play 2 alpha of a prismatic drive, um (>= 0; per drive)")
    stiffness: float | tuple | None = sch.setting(
        None, sch.optional(sch.per_drive(positive=True)),
        f"contact stiffness, N m/rad for a revolute drive, N/m for a prismatic one (> 0; per "
        f"drive); default {DEFAULT_STIFFNESS:g} N m/rad (revolute), J_m times "
        f"DEFAULT_GEAR_FREQUENCY^2 = {_GEAR_FREQUENCY_SQUARED:g} 1/s^2 (prismatic)")
    damping: float | tuple | None = sch.setting(
        None, sch.optional(sch.per_drive(nonnegative=True)),
        "contact damping, N m s/rad (revolute) or N s/m (prismatic) (>= 0; per drive); "
        "excludes damping_ratio")
    damping_ratio: float | tuple | None = sch.setting(
        None, sch.optional(sch.per_drive(nonnegative=True)),
        f"contact damping as a fraction of critical, c = 2 zeta sqrt(k J_m) (>= 0; per drive; "
        f"default {DEFAULT_DAMPING_RATIO}); excludes damping")
    motor_inertia: float | tuple | None = sch.setting(
        None, sch.optional(sch.per_drive(positive=True)),
        "motor inertia reflected to the output, kg m^2 (revolute) or kg (prismatic) (> 0; per "
        "drive); default the robot's drive-side inertia (rotor_inertia)")
    motor_friction: float | tuple = sch.setting(
        0.0, sch.per_drive(nonnegative=True),
        "motor viscous friction, N m s/rad (revolute) or N s/m (prismatic) (>= 0; per drive)")
    model: str = sch.setting("physical", sch.one_of(*MODELS),
                             "backlash law: 'physical' (Nordin et al. 1997) or 'deadzone'")
    max_step: float | None = sch.setting(None, sch.optional(sch.positive),
                                         "integration step, s (> 0); default from the step rule")
    sensing: str = sch.setting("platform", sch.one_of(*SENSING),
                               "what the controller measures: 'platform' (the pose itself) or "
                               "'motor' (forward kinematics of the motor angles)")
    encoder_arcmin: float | None = sch.setting(
        None, sch.optional(sch.positive),
        "motor encoder resolution at the gear output, arcmin (> 0; 'motor' sensing); "
        "default exact")
    encoder_um: float | None = sch.setting(
        None, sch.optional(sch.positive),
        "motor encoder resolution of a prismatic drive, um (> 0; 'motor' sensing); default exact")
    compensation: str = sch.setting(
        "none", sch.one_of(*COMPENSATIONS),
        "motor-to-link offset removed before the forward kinematics ('motor' sensing): 'none', "
        "'flank' (alpha sign(u)), 'flank-twist' (alpha sign(u) + u / k) or 'gear-model' "
        "(the deflections of the gears' model, from angles and velocities)")

    def check(self) -> None:
        if self.damping is not None and self.damping_ratio is not None:
            raise ConfigError("damping_ratio", "either damping or damping_ratio",
                              message="give either damping or damping_ratio, not both")


#: Keys of the ``[plant]`` table of a backlash plant: key -> (meaning, default).
PLANT_PARAMETERS = BacklashSettings.describe_keys()


def _resolution(st: BacklashSettings, prismatic) -> float | np.ndarray | None:
    """The encoders' resolution: rad for all-revolute drives (``encoder_arcmin``; None exact),
    else per drive, rad or m (``encoder_um`` for a prismatic drive; 0 exact)."""
    rotary = None if st.encoder_arcmin is None else st.encoder_arcmin * ARCMIN
    if not np.any(prismatic):
        return rotary
    linear = None if st.encoder_um is None else st.encoder_um * UM
    if rotary is None and linear is None:
        return None
    return np.where(prismatic, linear or 0.0, rotary or 0.0)


def play_unit(robot: ParallelRobot) -> str:
    """The unit of a play sweep on ``robot``'s drives: "arcmin" (revolute) or "um" (prismatic).

    Parameters
    ----------
    robot : ParallelRobot

    Returns
    -------
    str

    Raises
    ------
    ConfigError
        A robot with revolute and prismatic drives (give ``play_arcmin`` and ``play_um`` in its
        plant table instead of one sweep).
    """
    kinds = {d.kind for d in robot.drives}
    if kinds <= {"revolute"}:
        return "arcmin"
    if kinds == {"prismatic"}:
        return "um"
    raise ConfigError("play", "one drive kind", sorted(kinds),
                      message=f"{robot.name} has revolute and prismatic drives: a play sweep "
                              "takes one kind; set play_arcmin and play_um in the plant table")


def play_key(robot: ParallelRobot) -> str:
    """The backlash setting a play sweep on ``robot`` sets: ``play_arcmin`` (revolute drives,
    total play ``2 alpha`` in arcmin) or ``play_um`` (prismatic drives, um); see
    :func:`play_unit`.

    Parameters
    ----------
    robot : ParallelRobot

    Returns
    -------
    str
    """
    return f"play_{play_unit(robot)}"


def _per_drive(value, n: int, key: str) -> np.ndarray:
    """A checked per-drive setting (a number or n numbers) as an (n,) array."""
    if isinstance(value, tuple):
        if len(value) != n:
            raise ConfigError(key, f"a number or a list of {n} numbers (one per drive)",
                              list(value))
        return np.array(value, dtype=float)
    return np.full(n, float(value))


def contact_rate(robot: ParallelRobot, stiffness, damping, motor_inertia, pose=None,
                 motor_friction=0.0) -> float:
    r"""Bound ``Omega`` (rad/s) on the eigenvalues of the gears' contact modes at ``pose``.

    ``W = diag(1 / J_m) + J_a M_r^{-1} J_a^T`` (link-side ``M_r``), ``omega^2 = lambda_max(K^1/2 W
    K^1/2)``, ``gamma = lambda_max(C^1/2 W C^1/2) + max(f_m / J_m)``, ``Omega = gamma / 2 +
    sqrt(gamma^2 / 4 + omega^2)``: the largest ``|lambda|`` of ``lambda^2 + gamma lambda +
    omega^2 = 0``, which bounds every eigenvalue of the robot linearised at ``pose`` with all
    gears in contact (for an eigenvector x with x^T M x = 1, lambda^2 + c lambda + k = 0 with
    c <= gamma, k <= omega^2).

    Parameters
    ----------
    robot : Robot
    stiffness, damping, motor_inertia : float or array_like
        Gear stiffness (N m/rad), damping (N m s/rad) and motor inertia (kg m^2) per drive.
    pose : array_like, shape (m,), optional
        Where the link-side inertia is evaluated (default the robot's home pose).
    motor_friction : float or array_like
        Viscous motor friction, N m s/rad.

    Returns
    -------
    float
        Omega, rad/s.
    """
    n = robot.n
    k = np.broadcast_to(np.asarray(stiffness, float), (n,))
    c = np.broadcast_to(np.asarray(damping, float), (n,))
    jm = np.broadcast_to(np.asarray(motor_inertia, float), (n,))
    fm = np.broadcast_to(np.asarray(motor_friction, float), (n,))
    w = gear_inverse_inertia(robot, jm, pose)
    sk, sc = np.sqrt(k), np.sqrt(c)
    omega2 = float(np.linalg.eigvalsh(sk[:, None] * w * sk[None, :]).max())
    gamma = float(np.linalg.eigvalsh(sc[:, None] * w * sc[None, :]).max() + np.max(fm / jm))
    return 0.5 * gamma + math.sqrt(0.25 * gamma * gamma + omega2)


def link_inverse_inertia(link: ParallelRobot, pose, motor_inertia) -> np.ndarray:
    """``W = diag(1 / J_m) + J_a B`` of a link-side robot at ``pose``, ``B = M_r^-1 J_a^T``
    from its dynamics at rest: :func:`gear_inverse_inertia` for any robot (NumPy).

    Parameters
    ----------
    link : ParallelRobot
        The link side (``robot.link_side()``).
    pose : array_like, shape (m,)
        m and rad.
    motor_inertia : array_like, shape (n,)
        ``J_m``, kg m^2 (kg for a prismatic drive).

    Returns
    -------
    numpy.ndarray, shape (n, n)
    """
    pose = np.asarray(pose, dtype=float)
    _, b = link.dynamics(pose, np.zeros(link.m))
    return link.actuator_jacobian(pose) @ b + np.diag(1.0 / np.asarray(motor_inertia, float))


def gear_inverse_inertia(robot: ParallelRobot, motor_inertia, pose=None) -> np.ndarray:
    """``W = diag(1 / J_m) + J_a M_r^{-1} J_a^T`` at ``pose`` (link-side ``M_r``): the inverse
    inertia the gears see, 1/(kg m^2) (n, n).

    Parameters
    ----------
    robot : Robot
    motor_inertia : array_like, shape (n,)
        ``J_m``, kg m^2.
    pose : array_like, shape (m,), optional
        m and rad (default the robot's home pose).

    Returns
    -------
    numpy.ndarray, shape (n, n)
    """
    pose = np.asarray(robot.home if pose is None else pose, dtype=float)
    jm = np.ascontiguousarray(np.broadcast_to(np.asarray(motor_inertia, float), (robot.n,)))
    packed = robot.packed(rotor_inertia=False)
    if packed is None:
        return link_inverse_inertia(robot.link_side(), pose, jm)
    legs, plat = packed
    w, bad = kn.inverse_inertia(pose, legs, plat, jm)
    if bad >= 0:
        raise reach_error(robot, pose, bad)
    return w


def reach_error(robot: ParallelRobot, pose, leg: int) -> UnreachablePoseError:
    """The error of a pose where leg ``leg`` (0-based) does not reach: the robot's own
    (``unreachable_error`` of the n-RRR) where it has one.

    Parameters
    ----------
    robot : ParallelRobot
    pose : array_like, shape (m,)
    leg : int

    Returns
    -------
    UnreachablePoseError
    """
    own = getattr(robot, "unreachable_error", None)
    if own is not None:
        return own(pose, leg)
    return UnreachablePoseError(pose, leg, coordinates=tuple(c.name for c in robot.task))


# ------------------------------------------------------------------------------------ state
@dataclasses.dataclass(frozen=True)
class StateLayout:
    """The slices of the plant's state vector ``x = [y, y', theta_m, theta_m', phi]`` (2m + 3n),
    the layout of the compiled kernels (:func:`~antibacklash.plants._kernels.bl_period`).

    Attributes
    ----------
    pose, velocity : slice
        ``y`` (m coordinates, ``[x, y, psi]`` for the planar task; m, rad) and ``y'``.
    motor_angle, motor_velocity : slice
        ``theta_m`` (rad) and ``theta_m'`` (rad/s) per drive, reflected to the gear output.
    link_angle : slice
        ``phi`` (rad), the drive-side link angles, integrated along with ``phi' = J_a y'``.
    size : int
        ``2 m + 3 n``.
    """

    pose: slice
    velocity: slice
    motor_angle: slice
    motor_velocity: slice
    link_angle: slice
    size: int

    @classmethod
    def of(cls, n: int, m: int = 3) -> StateLayout:
        """The layout for ``n`` drives and ``m`` task coordinates.

        Parameters
        ----------
        n : int
            Number of drives.
        m : int
            Number of task coordinates (3 for the planar task).

        Returns
        -------
        StateLayout
        """
        o = 2 * m
        return cls(slice(0, m), slice(m, o), slice(o, o + n), slice(o + n, o + 2 * n),
                   slice(o + 2 * n, o + 3 * n), o + 3 * n)


@dataclasses.dataclass(frozen=True, eq=False)
class DerivedGears:
    """The per-drive quantities derived once from :class:`BacklashSettings` and the robot.

    Attributes
    ----------
    play : numpy.ndarray, shape (n,)
        Total play ``2 alpha`` in the drive's play unit: arcmin (revolute, ``play_arcmin``) or
        um (prismatic, ``play_um``).
    alpha : numpy.ndarray, shape (n,)
        Half play, rad (revolute) or m (prismatic).
    stiffness, damping : numpy.ndarray, shape (n,)
        ``k`` (N m/rad or N/m; default ``DEFAULT_STIFFNESS`` for a revolute drive,
        ``J_m DEFAULT_GEAR_FREQUENCY^2`` for a prismatic one) and ``c`` (N m s/rad or N s/m;
        from ``damping_ratio``, ``c = 2 zeta sqrt(k J_m)``, when ``damping`` is not given).
    motor_inertia, motor_friction : numpy.ndarray, shape (n,)
        ``J_m`` (kg m^2 or kg; default the robot's ``drive_inertia``) and ``f_m`` (N m s/rad or
        N s/m).
    deadzone : numpy.ndarray of bool, shape (n,)
        Drives on the dead-zone law (``model = "deadzone"``, or ``c = 0`` or ``alpha = 0``).
    table : numpy.ndarray, shape (n, NGCOL)
        The same in the column layout of the plants' kernels.
    legs, plat : numpy.ndarray or None
        The robot's link side in the kernels' layout (``robot.packed(rotor_inertia=False)``);
        None for a robot without a compiled form.
    link : ParallelRobot
        The robot's link side (``robot.link_side()``), which the generic path integrates.
    prismatic : numpy.ndarray of bool, shape (n,)
        The prismatic drives (their quantities in m, N/m, N s/m and kg).
    """

    play: np.ndarray
    alpha: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    motor_inertia: np.ndarray
    motor_friction: np.ndarray
    deadzone: np.ndarray
    table: np.ndarray
    legs: np.ndarray | None
    plat: np.ndarray | None
    link: ParallelRobot | None = None
    prismatic: np.ndarray | None = None

    @property
    def play_units(self) -> list[str]:
        """The play's unit per drive: "arcmin" (revolute) or "um" (prismatic)."""
        assert self.prismatic is not None  # set by DerivedGears.of
        return ["um" if p else "arcmin" for p in self.prismatic]

    @property
    def compiled(self) -> bool:
        """Whether the compiled kernels integrate the robot (it has a packed form)."""
        return self.legs is not None

    @classmethod
    def of(cls, robot: ParallelRobot, st: BacklashSettings) -> DerivedGears:
        """The quantities of settings ``st`` on ``robot`` (per-drive lists checked for length n).

        Parameters
        ----------
        robot : Robot
        st : BacklashSettings

        Returns
        -------
        DerivedGears

        Raises
        ------
        ConfigError
            A per-drive list of another length than n, naming the key.
        """
        n = robot.n
        prismatic = np.array([d.kind == "prismatic" for d in robot.drives], dtype=bool)
        play = np.where(prismatic, _per_drive(st.play_um, n, "play_um"),
                        _per_drive(st.play_arcmin, n, "play_arcmin"))
        jm = (np.array(robot.drive_inertia, dtype=float) if st.motor_inertia is None else
              _per_drive(st.motor_inertia, n, "motor_inertia"))
        if not (jm > 0).all():
            raise ConfigError("motor_inertia", "a motor inertia > 0 per drive",
                              message=f"{robot.name} has no drive-side inertia on drive "
                                      f"{int(np.argmin(jm > 0)) + 1}; give motor_inertia (kg m^2,"
                                      " or kg for a prismatic drive)")
        if st.stiffness is None:
            k = np.where(prismatic, jm * _GEAR_FREQUENCY_SQUARED, DEFAULT_STIFFNESS)
        else:
            k = _per_drive(st.stiffness, n, "stiffness")
        fm = _per_drive(st.motor_friction, n, "motor_friction")
        if st.damping is None:
            ratio = DEFAULT_DAMPING_RATIO if st.damping_ratio is None else st.damping_ratio
            c = 2.0 * _per_drive(ratio, n, "damping_ratio") * np.sqrt(k * jm)
        else:
            c = _per_drive(st.damping, n, "damping")
        alpha = 0.5 * play * np.where(prismatic, UM, ARCMIN)
        packed = robot.packed(rotor_inertia=False)
        legs, plat = packed if packed is not None else (None, None)
        table = np.empty((n, kn.NGCOL))
        table[:, kn.GA], table[:, kn.GK], table[:, kn.GC] = alpha, k, c
        table[:, kn.GJM], table[:, kn.GFM] = jm, fm
        dz = (st.model == "deadzone") | (c == 0.0) | (alpha == 0.0)
        table[:, kn.GDZ] = dz.astype(float)
        return cls(play, alpha, k, c, jm, fm, dz, table, legs, plat, robot.link_side(),
                   prismatic)


# ------------------------------------------------------------------------------------ plant
class BacklashPlant(Plant):
    """Motor inertia + gear with backlash per drive, link side rigid (see the module docstring).

    Parameters
    ----------
    robot : Robot
        The physical robot; its ``rotor_inertia`` is moved to the motor side.
    settings : BacklashSettings, optional
        Or its fields as keyword arguments:

        ``play_arcmin`` (total play ``2 alpha`` at the gear output, arcmin, >= 0; read back as
        ``alpha``, rad, half play, and ``play``, arcmin), ``play_um`` (the same for a prismatic
        drive, um; every other quantity of a prismatic drive in m, N/m, N s/m, kg),
        ``stiffness`` (``k``, N m/rad, > 0; default ``DEFAULT_STIFFNESS``, for a prismatic
        drive ``J_m DEFAULT_GEAR_FREQUENCY^2`` N/m),
        ``damping`` (``c``, N m s/rad, >= 0; default ``damping_ratio`` of critical),
        ``damping_ratio`` (``c = 2 zeta sqrt(k J_m)``, default ``DEFAULT_DAMPING_RATIO``; not
        with ``damping``), ``motor_inertia`` (``J_m`` reflected to the output, kg m^2, > 0;
        default the robot's ``rotor_inertia``), ``motor_friction`` (``f_m``, N m s/rad, >= 0),
        ``model`` (``"physical"`` or ``"deadzone"``), ``max_step`` (integration step, s;
        default from the step rule, ``STEPS_PER_CONTACT_PERIOD`` steps per contact period; a
        given value must leave at least ``MIN_STEPS_PER_CONTACT_PERIOD``), ``sensing``,
        ``encoder_arcmin`` and ``compensation`` (module :mod:`.sensing`). Per-drive values
        take a number or a list of n numbers.

    Attributes
    ----------
    derived : DerivedGears
        The per-drive quantities of the settings (``alpha``, ``stiffness``, ... read them).
    layout : StateLayout
        The slices of the state vector.
    encoders : MotorEncoders
        What ``"motor"`` sensing measures, with the compensation of the settings.

    Raises
    ------
    ConfigError
        A bad parameter (``ValueError`` subclass), naming it; also a ``max_step`` too large for
        the contact stiffness.
    """

    name = "backlash"
    Settings = BacklashSettings
    settings: BacklashSettings

    def __init__(self, robot: Robot, settings: BacklashSettings | None = None, /, **params):
        super().__init__(robot, settings, **params)
        st = self.settings
        n = robot.n
        g = self.derived = DerivedGears.of(robot, st)
        self.layout = StateLayout.of(n, robot.m)

        self.contact_rate_home = contact_rate(robot, g.stiffness, g.damping, g.motor_inertia,
                                              robot.home, g.motor_friction)
        rule = self.step_rule(self.contact_rate_home)
        if st.max_step is None:
            step = rule
        else:
            step = st.max_step
            limit = 2.0 * math.pi / (MIN_STEPS_PER_CONTACT_PERIOD * self.contact_rate_home)
            if step > limit:
                raise ConfigError("max_step", f"a step <= {limit:.4g} s", st.max_step,
                          message=(f"{step:.4g} s is too large for the gear contact stiffness: "
                                   f"the fastest contact mode ({self.contact_rate_home:.4g} rad/s, "
                                   f"period {2 * math.pi / self.contact_rate_home:.4g} s) needs "
                                   f"max_step <= 2 pi / ({MIN_STEPS_PER_CONTACT_PERIOD} Omega) = "
                                   f"{limit:.4g} s (automatic: {rule:.4g} s)"))
        self._max_step = step  # the setting, or the step rule (re-evaluated at each reset)
        resolution = _resolution(st, g.prismatic)
        self.encoders = MotorEncoders(robot, resolution, compensation(st.compensation, robot, g))
        self._x = np.zeros(self.layout.size)
        self._s = np.zeros(n)
        self._mode = np.zeros(n, dtype=np.int64)
        self._last = np.zeros(n, dtype=np.int64)
        self._crossings = np.zeros(n, dtype=np.int64)
        self._apart = np.zeros(n)
        self._period = 0.0
        self._delta = np.zeros(n)
        self._ddelta = np.zeros(n)
        self._b = np.zeros(n)
        self._tau = np.zeros(n)
        self.events = 0
        self.rk4_steps = 0
        self.reset(robot.home)

    # ------------------------------------------------------------------------------ settings
    @property
    def play(self) -> np.ndarray:
        """Total play ``2 alpha`` per drive, arcmin (revolute) or um (prismatic) (n,)."""
        return self.derived.play

    @property
    def alpha(self) -> np.ndarray:
        """Half play per drive, rad (revolute) or m (prismatic) (n,)."""
        return self.derived.alpha

    @property
    def stiffness(self) -> np.ndarray:
        """Contact stiffness ``k`` per drive, N m/rad (revolute) or N/m (prismatic) (n,)."""
        return self.derived.stiffness

    @property
    def damping(self) -> np.ndarray:
        """Contact damping ``c`` per drive, N m s/rad (revolute) or N s/m (prismatic) (n,)."""
        return self.derived.damping

    @property
    def motor_inertia(self) -> np.ndarray:
        """Motor inertia ``J_m`` per drive, reflected to the output, kg m^2 (revolute) or kg
        (prismatic) (n,)."""
        return self.derived.motor_inertia

    @property
    def motor_friction(self) -> np.ndarray:
        """Motor viscous friction ``f_m`` per drive, N m s/rad or N s/m (n,)."""
        return self.derived.motor_friction

    @property
    def model(self) -> str:
        """The backlash law (the ``model`` setting)."""
        return self.settings.model

    @property
    def sensing(self) -> str:
        """What the controller measures (the ``sensing`` setting)."""
        return self.settings.sensing

    @property
    def compensation(self) -> str:
        """The offset motor sensing removes (the ``compensation`` setting)."""
        return self.settings.compensation

    @property
    def encoder(self) -> float | np.ndarray | None:
        """Encoder resolution at the gear output, rad (None: exact); per drive (rad or m, 0
        exact) for a robot with prismatic drives."""
        return self.encoders.resolution

    @staticmethod
    def step_rule(rate: float) -> float:
        """Automatic step for a contact rate Omega: min(2 pi / (20 Omega), 0.5 ms).

        Parameters
        ----------
        rate : float
            Omega, rad/s.

        Returns
        -------
        float
            The integration step, s.
        """
        return min(2.0 * math.pi / (STEPS_PER_CONTACT_PERIOD * rate), RIGID_MAX_STEP)

    def parameters(self) -> dict:
        """The plant's parameters as used (plain types; per-drive lists), for summaries.

        Returns
        -------
        dict
        """
        g, st = self.derived, self.settings
        assert g.prismatic is not None
        if not g.prismatic.any():
            play = {"play_arcmin": g.play.tolist()}
        else:  # per kind present, n entries (None for a drive of the other kind)
            play = {f"play_{unit}": [v if u == unit else None
                                     for v, u in zip(g.play.tolist(), g.play_units)]
                    for unit in dict.fromkeys(g.play_units)}
            play["drive_kinds"] = [d.kind for d in self.robot.drives]
        out = {"type": self.name, "model": st.model,
               **play, "stiffness": g.stiffness.tolist(),
               "damping": g.damping.tolist(), "motor_inertia": g.motor_inertia.tolist(),
               "motor_friction": g.motor_friction.tolist(), "max_step": self.max_step,
               "sensing": st.sensing, "encoder_arcmin": st.encoder_arcmin,
               "compensation": st.compensation}
        if g.prismatic.any():
            out["encoder_um"] = st.encoder_um
        return out

    def __repr__(self) -> str:
        g = self.derived
        units = {"arcmin": ("arcmin", "N m/rad", "N m s/rad"), "um": ("um", "N/m", "N s/m")}
        kinds = list(dict.fromkeys(g.play_units))
        play, k, c = (units[kinds[0]] if len(kinds) == 1 else
                      ("arcmin|um", "N m/rad|N/m", "N m s/rad|N s/m"))
        return (f"BacklashPlant(model={self.settings.model!r}, play={_short(g.play)} {play}, "
                f"stiffness={_short(g.stiffness)} {k}, damping={_short(g.damping)} "
                f"{c}, max_step={self.max_step:.3g} s)")

    # ---------------------------------------------------------------------------------- state
    def reset(self, pose, velocity=None) -> None:
        """Robot at ``pose``/``velocity``; motors at the link angles/velocities; gears centred.

        Every gear starts in the middle of its play (``delta = b = 0``, teeth apart, no flank
        touched), except gears without play, which are springs and start on the +1 flank label.
        With the automatic step, the step rule is re-evaluated at ``pose`` (the smaller applies).

        Parameters
        ----------
        pose : array_like, shape (m,)
            m and rad.
        velocity : array_like, shape (m,), optional
            m/s and rad/s (default at rest).
        """
        super().reset(pose, velocity)
        g, lay = self.derived, self.layout
        if self.settings.max_step is None:
            rate = max(self.contact_rate_home,
                       contact_rate(self.robot, g.stiffness, g.damping, g.motor_inertia,
                                    self.pose, g.motor_friction))
            self._max_step = self.step_rule(rate)
        phi = self.robot.drive_positions(self.pose)
        phid = self.robot.actuator_jacobian(self.pose) @ self.velocity
        self._x[lay.pose], self._x[lay.velocity] = self.pose, self.velocity
        self._x[lay.motor_angle], self._x[lay.motor_velocity] = phi, phid
        self._x[lay.link_angle] = phi
        self._s[:] = 0.0
        self._mode[:] = np.where(g.deadzone & (g.alpha == 0.0), 1, 0)
        self._last[:] = 0
        self._crossings[:] = 0
        self._apart[:] = 0.0
        self._period = 0.0
        self._delta[:] = 0.0
        self._ddelta[:] = 0.0
        self._outputs()
        self.events = 0
        self.rk4_steps = 0
        self.encoders.reset(self.pose)

    def measured(self) -> tuple[np.ndarray, np.ndarray]:
        """The pose and velocity the controller receives (see *Sensing* in the module text):
        the platform's, or the forward kinematics of the (quantised, compensated) motor
        angles (:meth:`MotorEncoders.measure`).

        Returns
        -------
        tuple of numpy.ndarray
            Pose ``[x, y, psi]`` (m, m, rad) and velocity (m/s, m/s, rad/s).
        """
        if self.settings.sensing == "platform":
            return super().measured()
        lay = self.layout
        return self.encoders.measure(self._x[lay.motor_angle], self._x[lay.motor_velocity])

    def _outputs(self) -> None:
        kn.bl_outputs(self._mode, self._s, self._delta, self._ddelta, self.derived.table,
                      self._b, self._tau)

    @property
    def motor_angle(self) -> np.ndarray:
        """Motor angles reflected to the output, rad (n,)."""
        return self._x[self.layout.motor_angle].copy()

    @property
    def motor_velocity(self) -> np.ndarray:
        """Motor velocities reflected to the output, rad/s (n,)."""
        return self._x[self.layout.motor_velocity].copy()

    def set_motor_state(self, angle=None, velocity=None) -> None:
        """Overwrite motor angles and/or velocities (rad, rad/s; for tests and studies).

        The gear modes are re-derived from the new deflection on the next step (a gear pressed
        past its flank enters contact at once).

        Parameters
        ----------
        angle : array_like, shape (n,), optional
            Motor angles, rad.
        velocity : array_like, shape (n,), optional
            Motor velocities, rad/s.
        """
        n, lay, g = self.robot.n, self.layout, self.derived
        if angle is not None:
            self._x[lay.motor_angle] = np.broadcast_to(np.asarray(angle, float), (n,))
        if velocity is not None:
            self._x[lay.motor_velocity] = np.broadcast_to(np.asarray(velocity, float), (n,))
        self._update_relative()
        # physical law, teeth apart: keep the backlash position b inside the play, twist = rest
        b = np.clip(self._delta, -g.alpha, g.alpha)
        free = (self._mode == 0) & ~g.deadzone
        self._s[free] = (self._delta - b)[free]
        self._outputs()

    def _update_relative(self) -> None:
        g = self.derived
        relative = kn.bl_relative if g.compiled else kn.generic_relative
        bad = relative(self._x, g.legs if g.compiled else g.link, self._delta, self._ddelta)
        if bad >= 0:
            raise reach_error(self.robot, self._x[self.layout.pose], bad)

    @property
    def contact(self) -> np.ndarray:
        """Contact per drive: +1 positive flank, -1 negative flank, 0 teeth apart (n,)."""
        return self._mode.copy()

    @property
    def deflection(self) -> np.ndarray:
        """Total gear deflection delta = theta_m - phi (play + twist), rad (n,)."""
        return self._delta.copy()

    @property
    def backlash(self) -> np.ndarray:
        """Position in the play b in [-alpha, alpha], rad (n,).

        Physical law: the backlash state (``delta - s`` apart, ``+-alpha`` on a flank);
        dead-zone law: ``clip(delta, -alpha, alpha)``.
        """
        return self._b.copy()

    @property
    def torque(self) -> np.ndarray:
        """Transmitted torque tau per drive at the current state, N m (n,)."""
        return self._tau.copy()

    def drive_velocity(self) -> np.ndarray:
        """Motor velocities (the drives' rotor side), rad/s: the motors' power is u . this.

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        return self.motor_velocity

    def energy(self) -> float:
        """Mechanical energy, J: link-side and motor kinetic energy + elastic twist energy.

        ``1/2 y'^T M_r y' + sum 1/2 J_m theta_m'^2 + sum 1/2 k (delta - b)^2`` (link-only
        ``M_r``). Conserved for ``u = 0`` without damping and friction.

        Returns
        -------
        float
        """
        g = self.derived
        assert g.link is not None  # set by DerivedGears.of
        m_r = g.link.mass_matrix(self.pose)
        v = self.velocity
        twist = self._delta - self._b
        return float(0.5 * v @ m_r @ v + 0.5 * np.sum(g.motor_inertia * self.motor_velocity**2)
                     + 0.5 * np.sum(g.stiffness * twist**2))

    # ----------------------------------------------------------------------------- stepping
    def step(self, u, period: float):
        """Advance one control period with ``u`` held (sub-steps of at most ``max_step``).

        Parameters
        ----------
        u : array_like, shape (n,)
            Motor torques, N m.
        period : float
            s.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The platform pose and velocity at the end of the period.
        """
        u = self.torques(u)
        k = self.substeps(period)
        g, lay = self.derived, self.layout
        self.encoders.compensation.before_step(u, float(period), k, self._x[lay.motor_velocity],
                                               self.encoders.sensed)
        x_before = self._x.copy()
        period_kernel = kn.bl_period if g.compiled else kn.generic_period
        status, events, steps = period_kernel(
            self._x, self._s, self._mode, self._last, u, float(period), k, g.table,
            g.legs if g.compiled else g.link, g.plat, MAX_EVENTS_PER_PERIOD, self._crossings,
            self._apart, self._delta, self._ddelta, self._b, self._tau)
        self.events += events
        self.rk4_steps += steps
        if status == -2:
            self._x[:] = x_before
            raise PlantError("backlash plant: the contact logic made no progress in this "
                             "period (a gear chattering without end); reduce max_step")
        if status >= 0 or not np.isfinite(self._x).all():
            raise UnreachablePoseError(self._x[lay.pose], status if status >= 0 else None,
                                       "the plant left the workspace",
                                       coordinates=tuple(c.name for c in self.robot.task))
        self._period = float(period)
        self.pose, self.velocity = self._x[lay.pose].copy(), self._x[lay.velocity].copy()
        return self.pose.copy(), self.velocity.copy()

    # ------------------------------------------------------------------------------ logging
    def record(self) -> dict[str, np.ndarray]:
        """What the simulator stores per control step (state at the end of the last step).

        ``deflection`` delta = theta_m - phi (rad), ``backlash`` b (rad, position in the play),
        ``torque`` tau (N m), ``contact`` (+1 / -1 flank, 0 apart), ``crossings`` (moves from
        one flank to the other during the last period, counted inside the period), ``apart``
        (fraction of the last period with the teeth apart); each (n,).

        Returns
        -------
        dict of str to numpy.ndarray
            ``deflection``, ``contact``, ``crossings``, ``apart`` per drive, ...
        """
        apart = self._apart / self._period if self._period > 0 else (self._mode == 0) * 1.0
        return {"deflection": self._delta.copy(), "backlash": self._b.copy(),
                "torque": self._tau.copy(), "contact": self._mode.copy(),
                "crossings": self._crossings.copy(), "apart": apart}

    def metrics(self, log: Mapping, t) -> dict:
        """:func:`backlash_metrics` of a run's ``plant_log`` (rows of :meth:`record`); ``t`` is
        the time since :meth:`reset`, so the start-up time left out (``METRICS_SKIP``, the gears
        taking up their play from the centre) falls inside a settling rest when there is one,
        and every crossing along the path counts.

        Parameters
        ----------
        log : mapping
            The rows of :meth:`record`, stacked per key.
        t : array_like
            Times of the rows since :meth:`reset`, s.

        Returns
        -------
        dict
            ``contact_loss_fraction`` and ``gap_crossings`` per drive.
        """
        if np.size(log.get("contact", ())) == 0:  # a run that stopped before its first period
            return backlash_metrics(t, np.zeros((0, self.robot.n)))
        return backlash_metrics(t, log["contact"], crossings=log.get("crossings"),
                                apart=log.get("apart"))


def _short(a: np.ndarray) -> str:
    return f"{a[0]:.4g}" if np.all(a == a[0]) else "[" + ", ".join(f"{v:.4g}" for v in a) + "]"


# ---------------------------------------------------------------------------------- metrics
def backlash_metrics(t, contact, skip: float = METRICS_SKIP, *, crossings=None, apart=None) -> dict:
    """Per-drive loss of contact and gap crossings after the first ``skip`` seconds.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times, s (row k of the log describes the period starting at ``t[k]``).
    contact : array_like, shape (N, n)
        Contact per sample: +1 / -1 flank, 0 teeth apart.
    skip : float
        Start-up time left out, s (samples with ``t < skip``).
    crossings : array_like, shape (N, n), optional
        Flank-to-flank moves counted inside each period (sub-step accurate); without it they
        are counted from the sampled ``contact`` (a move that starts and ends within one
        period is then missed).
    apart : array_like, shape (N, n), optional
        Fraction of each period with the teeth apart; without it, the share of samples with
        ``contact == 0``.

    Returns
    -------
    dict
        ``contact_loss_fraction``: list of n floats, the share of time without contact after
        ``skip``; ``gap_crossings``: list of n ints, the moves from one flank to the other after
        ``skip``. Plain types (JSON-ready); zeros when no sample lies after ``skip``.
    """
    t = np.asarray(t, dtype=float).reshape(-1)
    c = np.asarray(contact)
    if c.ndim != 2:
        raise ArgumentError(f"contact: expected an (N, n) array, got shape {c.shape}")
    rows = min(len(t), len(c))
    t, c = t[:rows], c[:rows]
    keep = t >= skip - 1e-9 * max(1.0, abs(skip))
    n = c.shape[1]
    if apart is not None:
        a = np.asarray(apart, dtype=float)[:rows]
        loss = a[keep].mean(axis=0) if keep.any() else np.zeros(n)
    else:
        loss = (c[keep] == 0).mean(axis=0) if keep.any() else np.zeros(n)
    if crossings is not None:
        x = np.asarray(crossings)[:rows]
        count = x[keep].sum(axis=0)
    else:
        count = np.zeros(n, dtype=int)
        for i in range(n):
            flank = 0
            for k in range(rows):
                ck = int(np.sign(c[k, i]))
                if ck != 0:
                    if flank != 0 and ck != flank and keep[k]:
                        count[i] += 1
                    flank = ck
    return {"contact_loss_fraction": [float(v) for v in loss],
            "gap_crossings": [int(v) for v in count]}


def backlash_plant_from_dict(robot: Robot, d: Mapping | None, *, path: str = "plant.backlash",
                             error=ScenarioError) -> BacklashPlant:
    """A :class:`BacklashPlant` from a table of :class:`BacklashSettings` keys (errors name
    ``path.<key>``); the same as ``BacklashPlant.from_dict(robot, d, path=path, error=error)``.

    Parameters
    ----------
    robot : Robot
        The plant's robot.
    d : mapping or None
        The settings table.
    path : str
        Key path named in errors.
    error : type
        The error type raised for a bad key.

    Returns
    -------
    BacklashPlant
    """
    plant = BacklashPlant.from_dict(robot, d, path=path, error=error, ignore=())
    assert isinstance(plant, BacklashPlant)
    return plant
