"""What every path controller shares: the model, the antibacklash settings, the reference.

A controller is built once, :meth:`Controller.reset` binds it to a reference, and
:meth:`Controller.step` maps the measured state at sample k to the drive torques, returned as an
:class:`~antibacklash.allocation.Allocation` (``u``, the unconstrained torque ``u1`` the same step
would have had, ``y2``, ``feasible``, ``violation``).
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np

from .. import schema as sch
from ..allocation import Allocation, DriveBounds, distribute
from ..allocation.patterns import rank as rank_patterns
from ..errors import BoundsError, ConfigError
from ..robot import Robot


def default_rl(robot: Robot, margin: float = 1.0, lb=None, ub=None) -> np.ndarray:
    """The requirement rl = margin * (best sign pattern at rest at the home pose), N m.

    The best pattern is the first of :func:`~antibacklash.allocation.sign_patterns` on the one
    sample "at rest at the home pose" (feed-forward ``B u = f(home, 0)``, the gravity load): the
    feasible pattern of least drive energy, ties to the one whose last drive is positive. For a
    once-redundant robot these are the sign patterns of the home null-space vector, so for the
    default robot this is the paper's rl = [-1, 1, -1, 1]. For a path, the pattern that suits it
    is ``sign_patterns(robot, reference, margin)[0].rl``. A robot without redundancy cannot
    choose a pattern: give ``rl``.

    Parameters
    ----------
    robot : Robot
        The robot.
    margin : float
        |r_i|, N m.
    lb, ub : float or array_like, optional
        Hard torque limits, N m.

    Returns
    -------
    numpy.ndarray, shape (n,)
        rl_i = s_i * margin, N m.

    Raises
    ------
    ConfigError
        On a robot without redundancy, or when no pattern is feasible at rest at home.
    """
    if robot.redundancy < 1:
        raise ConfigError("rl", "explicit values",
                          message=f"{robot.name} has no redundant drive, so no internal torque can "
                                  "choose the drive signs; give rl explicitly (for a path, "
                                  "sign_patterns(robot, reference, margin)[0].rl is the pattern "
                                  "its torques keep longest)")
    f, b = robot.dynamics(robot.home, np.zeros(robot.m))
    limited = _setting_bounds(None, lb, ub, robot.n)
    ranked = rank_patterns(b[None], f[None], np.zeros(1), 1.0, margin if margin > 0 else 1.0,
                           np.array(limited.lb), np.array(limited.ub))
    if not ranked or not ranked[0].feasible:
        raise ConfigError("rl", "explicit values",
                          message=f"no sign pattern with a margin of {margin:g} N m is feasible "
                                  "at rest at the home pose; give rl explicitly")
    return margin * ranked[0].pattern


def _setting_bounds(rl, lb, ub, n: int) -> DriveBounds:
    """``DriveBounds(rl, lb, ub, n=n)``, a malformed value reported as a setting
    (``rl: expected 4 finite values (rl_i = s_i r_i, N m), got [1, 2]``)."""
    try:
        return DriveBounds(rl, lb, ub, n=n)
    except BoundsError as exc:
        raise exc.as_setting() from None


def check_rl(rl, n: int) -> np.ndarray:
    """rl as a float array of n finite entries (a copy; :class:`DriveBounds` checks it).

    Parameters
    ----------
    rl : array_like
        N m.
    n : int

    Returns
    -------
    numpy.ndarray
    """
    return np.array(_setting_bounds(rl, None, None, n).rl)


def limits(value, n: int, name: str, default: float) -> np.ndarray:
    """A torque limit (scalar or n values) as an array of n entries, N m (a copy;
    :class:`DriveBounds` checks it; ``default`` where ``value`` is None).

    Parameters
    ----------
    value : float, array_like or None
    n : int
    name : {"lb", "ub"}
    default : float

    Returns
    -------
    numpy.ndarray
    """
    if value is None:
        return np.full(n, default)
    bounds = _setting_bounds(None, value if name == "lb" else None,
                             value if name == "ub" else None, n)
    return np.array(bounds.lb if name == "lb" else bounds.ub)


def gains(value, key: str) -> np.ndarray:
    """A gain >= 0 for every task coordinate (as three values, x, y, psi, for the planar task),
    or one per coordinate (2 to 6 of them).

    Parameters
    ----------
    value : float or array_like
        The gain(s).
    key : str
        The setting's name, for errors.

    Returns
    -------
    numpy.ndarray
        (3,) for a single number, else the values given; :func:`per_coordinate` fits them to a
        robot's task.
    """
    a = np.asarray(value, dtype=float) if _numeric(value) else np.full(3, np.nan)
    if a.ndim == 0 or a.shape == (1,):
        a = np.full(3, float(a.reshape(-1)[0]))
    elif a.ndim != 1 or not 2 <= a.size <= 6:
        a = np.full(3, np.nan)
    else:
        a = a.copy()
    if not (np.isfinite(a).all() and (a >= 0).all()):
        raise ConfigError(key, "a gain >= 0 or one per task coordinate (x, y, psi)", value)
    return a


def _numeric(value) -> bool:
    try:
        np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


#: The weight of a task coordinate by its kind when no weight is given (GPC's ``q``): 1 for a
#: position (1/m^2), 0.01 for an angle (1/rad^2: 1 mrad weighs like 0.1 mm).
KIND_WEIGHTS = {"position": 1.0, "angle": 0.01}


def kind_weights(task) -> np.ndarray:
    """The default weight of each task coordinate by its kind (:data:`KIND_WEIGHTS`).

    Parameters
    ----------
    task : sequence of Coordinate
        The robot's task coordinates.

    Returns
    -------
    numpy.ndarray, shape (m,)
        ``[1, 1, 0.01]`` for the planar task (x, y, psi).
    """
    return np.array([KIND_WEIGHTS[c.kind] for c in task])


def per_coordinate(value: np.ndarray, task, key: str, default=None) -> np.ndarray:
    """A per-coordinate setting fitted to a robot's task: ``m`` values as they are, equal values
    (a single number) repeated m times, and the planar default ``default(TASKS["planar"])``
    replaced by ``default(task)`` (also for a task of three other coordinates: the
    translation x, y, z takes ``[1, 1, 1]``, not the planar ``[1, 1, 0.01]``).

    Parameters
    ----------
    value : numpy.ndarray
        The checked setting (:func:`gains`).
    task : sequence of Coordinate
        The robot's task coordinates (m of them).
    key : str
        The setting's name, for errors.
    default : callable, optional
        Task -> default values (:func:`kind_weights`).

    Returns
    -------
    numpy.ndarray, shape (m,)

    Raises
    ------
    ConfigError
        Values of another count than m (and not all equal), naming the coordinates.
    """
    m = len(task)
    a = np.asarray(value, dtype=float)
    if default is not None:  # first: a task of 3 other coordinates (x, y, z) takes its own
        from ..robot import TASKS

        if np.array_equal(a, default(TASKS["planar"])):
            return default(task)
    if a.shape == (m,):
        return a
    if a.size and np.all(a == a.reshape(-1)[0]):
        return np.full(m, float(a.reshape(-1)[0]))
    names = ", ".join(c.name for c in task)
    got = [int(v) if float(v).is_integer() else float(v) for v in a.reshape(-1)]
    raise ConfigError(key, f"one value or {m} of them, one per task coordinate ({names})", got)


def _rate(value, key: str) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
            np.isfinite(value) and value > 0):
        raise ConfigError(key, "a rate > 0 N m/s (or None)", value)
    return float(value)


@dataclasses.dataclass(frozen=True, eq=False)
class ControllerSettings(sch.Settings):
    """Settings every controller has; each controller's subclass adds its own fields.

    ``antibacklash``: the method (one of the controller's ``METHODS``, see docs/design.md,
    section 6 for the table of names and what each maps to in ``distribute``).
    ``unload_rate``: beyond the paper, the fastest rate (N m/s) at which a drive with a
    requirement may move its torque toward its bound (None: the paper's static requirement).
    ``smoothing``, ``barrier``: the parameters of the distributions ``"rate-qp"`` and
    ``"barrier"`` (:mod:`antibacklash.allocation.continuity`; None: their defaults).
    """

    #: The antibacklash method names this controller accepts.
    METHODS: ClassVar[tuple[str, ...]] = ()
    of = "controller"

    antibacklash: str = sch.setting("none", None, "antibacklash method")
    unload_rate: float | None = sch.setting(None, _rate, "fastest unloading toward a bound, N m/s")
    smoothing: float | None = sch.setting(None, sch.optional(sch.nonnegative),
                                          "weight w of |u - u_prev|^2 in 'rate-qp' (default 20)")
    barrier: float | None = sch.setting(None, sch.optional(sch.positive),
                                        "barrier parameter mu of 'barrier', N m^2 (default 0.5)")

    def check(self) -> None:
        if self.antibacklash not in self.METHODS:
            raise ConfigError("antibacklash", "one of " + ", ".join(map(repr, self.METHODS)),
                              self.antibacklash,
                              message=f"{self.of} takes one of {', '.join(map(repr, self.METHODS))}"
                                      f", got {self.antibacklash!r}")


class SettingField:
    """A controller attribute that reads the settings field of its name (``self.settings.kp``
    as ``self.kp``): no copy of a setting under a second name. Read-only: a controller with
    other settings is a new controller (``type(c)(model, c.settings.replace(...))``)."""

    name: str

    def __set_name__(self, owner, name: str) -> None:
        self.name = name

    def __get__(self, obj, objtype=None) -> Any:
        if obj is None:
            return self
        return getattr(obj.settings, self.name)

    def __set__(self, obj, value) -> None:
        raise AttributeError(f"{self.name} is a setting of {type(obj).__name__}; build a "
                             f"controller with settings.replace({self.name}=...)")


class Controller(ABC):
    """Base of IDC, SMC and GPC.

    Parameters
    ----------
    model : Robot
        The controller's own model (may differ from the plant's robot: model mismatch).
    settings : Controller.Settings, optional
        The controller's settings; or give them as keyword arguments (``**params``: the fields
        of ``Settings``, e.g. ``antibacklash="optimal"``, ``kp=1e4``), not both.
    bounds : DriveBounds, optional
        The drive bounds: requirement and limits (checked when they were made). Or give them as
        ``rl``, ``lb``, ``ub``, not both.
    rl : array_like, optional
        Requirement per drive, rl_i = s_i r_i (N m). Default :func:`default_rl` (1 N m margin with
        the best sign pattern at rest at the home pose; on a robot without redundancy, no
        requirement for ``"none"`` and an error otherwise). Used to measure feasibility even with
        ``"none"``.
    lb, ub : float or array_like, optional
        Hard torque limits (N m).

    Other Parameters
    ----------------
    antibacklash : str
        Antibacklash method (a settings field); the allowed names depend on the controller
        (``METHODS``).
    unload_rate : float, optional
        A settings field. Beyond the paper: the fastest rate (N m/s) at which a drive with a
        requirement may move its torque toward its bound. Each step then requires s_i u_i >= max(r_i,
        s_i u_i(k-1) - unload_rate * delta), still one interval per drive for y2
        (:meth:`~antibacklash.allocation.DriveBounds.unloaded`). A commanded
        torque that drops by a step toward zero makes a compliant gear overshoot onto the other
        flank; limiting the drop (and raising the other drives through the null space instead)
        keeps the transmitted torque on its side. Default None: the paper's static requirement.

    Attributes
    ----------
    settings : ControllerSettings
        What the controller reads its settings from (also as attributes of the same names,
        :class:`SettingField`: ``antibacklash``, ``unload_rate``, ...).
    bounds : DriveBounds
        The drive bounds (``rl``, ``lb``, ``ub``, ``lo``, ``hi`` read from them).
    """

    #: The controller's name in scenario files (``type``) and summaries.
    name: ClassVar[str] = "controller"
    #: The settings dataclass of this controller.
    Settings: ClassVar[type[ControllerSettings]] = ControllerSettings
    #: The antibacklash method names this controller accepts (``Settings.METHODS``).
    METHODS: ClassVar[tuple[str, ...]] = ()

    antibacklash = SettingField()
    unload_rate = SettingField()

    def __init__(self, model: Robot, settings: ControllerSettings | None = None, /, *,
                 bounds: DriveBounds | None = None, rl=None, lb=None, ub=None, **params):
        settings = self.Settings.given(settings, params, type(self).__name__)
        if settings.antibacklash.startswith("paper") and model.redundancy != 1:
            raise ConfigError("antibacklash", "a method for this robot",
                              message=f"{settings.antibacklash!r} (the paper's five steps) needs "
                                      f"one redundant drive, this robot has {model.redundancy}; "
                                      "use 'optimal'")
        self.settings = settings
        self.model = model
        #: The drive bounds: requirement and limits, and their boxes (N m).
        self.bounds = self._bounds(model, settings, bounds, rl, lb, ub)
        self.reference = None
        self.period: float | None = None
        self._last_u: np.ndarray | None = None
        #: The distribution method of each step (set by the controller).
        self.method: str | None = None

    @staticmethod
    def _bounds(model: Robot, settings: ControllerSettings, bounds, rl, lb, ub) -> DriveBounds:
        if bounds is not None:
            if rl is not None or lb is not None or ub is not None:
                raise ConfigError("bounds", "a DriveBounds or rl, lb, ub",
                                  message="give a DriveBounds or rl, lb, ub, not both")
            if not isinstance(bounds, DriveBounds):
                raise ConfigError("bounds", "a DriveBounds", bounds)
            if bounds.n != model.n:
                raise ConfigError("bounds", f"the bounds of {model.n} drives",
                                  message=f"expected the bounds of {model.n} drives, got "
                                          f"{bounds.n}")
            return bounds
        if rl is None:
            if model.redundancy == 0 and settings.antibacklash == "none":
                return _setting_bounds(None, lb, ub, model.n)  # nothing to choose or require
            rl = default_rl(model, 1.0, lb, ub)
        return _setting_bounds(rl, lb, ub, model.n)

    @property
    def rl(self) -> np.ndarray:
        """Requirement per drive rl_i = s_i r_i, N m (read-only, of :attr:`bounds`)."""
        return self.bounds.rl

    @property
    def lb(self) -> np.ndarray | None:
        """Lower torque limits, N m; None where no drive has one."""
        return self.bounds.lb if np.isfinite(self.bounds.lb).any() else None

    @property
    def ub(self) -> np.ndarray | None:
        """Upper torque limits, N m; None where no drive has one."""
        return self.bounds.ub if np.isfinite(self.bounds.ub).any() else None

    @property
    def lo(self) -> np.ndarray:
        """Lower end of each drive's torque box (requirement and limits together), N m."""
        return self.bounds.lo

    @property
    def hi(self) -> np.ndarray:
        """Upper end of each drive's torque box, N m."""
        return self.bounds.hi

    #: Distribution methods that take the previous torque and the unload step themselves
    #: (``distribute(..., u_prev=, unload=)``: one problem, with its own fallback).
    STATEFUL: ClassVar[frozenset[str]] = frozenset({"rate-qp", "barrier"})

    def step_bounds(self, method: str | None = None) -> DriveBounds:
        """The drive bounds of this step: :attr:`bounds`, unloaded after the torque applied last
        when ``unload_rate`` is set (:meth:`~antibacklash.allocation.DriveBounds.unloaded`; not
        for a ``method`` of :attr:`STATEFUL`, which takes the unload step as a constraint).

        Parameters
        ----------
        method : str, optional
            The distribution method of this step.

        Returns
        -------
        DriveBounds
        """
        st = self.settings
        if (st.unload_rate is None or self._last_u is None or st.antibacklash == "none"
                or method in self.STATEFUL):
            return self.bounds
        assert self.period is not None  # set by reset(), which also clears _last_u
        return self.bounds.unloaded(self._last_u, st.unload_rate, self.period)

    def requirement(self, method: str | None = None) -> np.ndarray:
        """The requirement of this step: the ``rl`` of :meth:`step_bounds`.

        Parameters
        ----------
        method : str, optional
            The distribution method of this step.

        Returns
        -------
        numpy.ndarray, shape (n,)
            N m.
        """
        return self.step_bounds(method).rl

    def state(self, method: str) -> dict:
        """The keyword options of ``distribute`` for ``method``: for :attr:`STATEFUL` methods
        the torque applied last (``u_prev``), the unload step ``unload_rate * period`` (N m) and
        the method's parameter; none for the others.

        Parameters
        ----------
        method : str
            The distribution method of this step.

        Returns
        -------
        dict
            Keyword arguments for :func:`~antibacklash.allocation.distribute`.
        """
        if method not in self.STATEFUL:
            return {}
        st = self.settings
        rate = st.unload_rate
        unload = None if rate is None else rate * float(self.period or 0.0)
        return {"u_prev": self._last_u, "unload": unload, "smoothing": st.smoothing,
                "barrier": st.barrier}

    def allocate(self, B, b) -> Allocation:
        """``B u = b`` distributed by :attr:`method` with this step's bounds
        (:meth:`step_bounds`) and state (:meth:`state`), remembered as the torque applied
        (:meth:`applied`).

        Parameters
        ----------
        B : numpy.ndarray, shape (m, n)
        b : numpy.ndarray, shape (m,)

        Returns
        -------
        Allocation
        """
        m = self.method
        assert m is not None, "the controller sets its distribution method"
        # the static bounds without an unload rate (step_bounds' first case, without its call);
        # a DriveBounds in the place of rl is distribute's bounds
        bounds = self.bounds if self.settings.unload_rate is None else self.step_bounds(m)
        return self.applied(distribute(B, b, bounds, m, **self.state(m)))

    def applied(self, alloc: Allocation) -> Allocation:
        """Remember the torque of this step (for ``unload_rate``) and pass the allocation on.

        Parameters
        ----------
        alloc : Allocation
            The distribution of this step.

        Returns
        -------
        Allocation
            ``alloc``.
        """
        self._last_u = alloc.u
        return alloc

    def reset(self, reference) -> None:
        """Bind to a reference (arrays ``pose``, ``velocity``, ``acceleration``, ``period``).

        The samples of its ``lookahead`` (a reference cut short) follow the last one for
        ``desired``, so a look-ahead past the cut reads the motion that goes on.

        Parameters
        ----------
        reference : Reference
            The path to follow (a planar path is taken in the model's task coordinates,
            :meth:`~antibacklash.trajectory.Reference.for_task`).
        """
        for_task = getattr(reference, "for_task", None)
        if for_task is not None:
            reference = for_task(self.model.task)
        self.reference = reference
        self.period = float(reference.period)
        whole = reference.extended() if hasattr(reference, "extended") else reference
        self._ref = (whole.pose, whole.velocity, whole.acceleration, len(whole.t) - 1)
        self._last_u = None

    def desired(self, k: int):
        """(y_d, y_d', y_d'') at sample k, held at the last sample beyond the end (of the
        reference's look-ahead, if it has one).

        Parameters
        ----------
        k : int
            Sample index.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            Desired pose, velocity and acceleration, each (m,).
        """
        pose, vel, acc, last = self._ref
        if k > last:
            k = last
        return pose[k], vel[k], acc[k]

    @abstractmethod
    def step(self, k: int, pose, velocity) -> Allocation:
        """Drive torques for sample k from the measured pose and velocity.

        Parameters
        ----------
        k : int
            Sample index.
        pose : numpy.ndarray, shape (m,)
            Measured pose, m and rad.
        velocity : numpy.ndarray, shape (m,)
            Measured velocity, m/s and rad/s.

        Returns
        -------
        Allocation
            The torques ``u`` and how they were distributed.
        """

    def describe(self) -> dict:
        """Parameters for reports (plain types), from :attr:`settings`.

        Returns
        -------
        dict
            ``controller``, ``antibacklash``, ``rl`` and the settings that are set (an optional
            one left at None, such as ``unload_rate``, is left out), in the settings' order.
        """
        settings = self.settings.to_dict()
        out: dict[str, Any] = {"controller": self.name,
                               "antibacklash": settings.pop("antibacklash"),
                               "rl": [float(v) for v in self.rl]}
        out.update((key, value) for key, value in settings.items() if value is not None)
        return out
