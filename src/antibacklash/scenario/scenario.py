"""Scenario files: robot + path + controllers + plant + options in one validated TOML document.

Schema (every table optional; the defaults are the paper's experiment)::

    robot = "robot.toml"            # a robot file (relative to the scenario), or an inline
                                    # [robot] table with the robot schema; default Robot.default()
    period = 0.001                  # s
    rl = [-1.0, 1.0, -1.0, 1.0]     # N m, rl_i = s_i r_i; or
    rl_margin = 1.0                 # N m times the best sign pattern along the path (default 1)
    lb = -50.0                      # optional hard torque limits, N m (number or list)
    ub = 50.0
    duration = 0.5                  # s, optional: run only the first part of the path
    settle = 0.1                    # s of closed-loop rest before the path starts (default 0)

    [path] ... [law] ...            # antibacklash.trajectory.config (default: the stadium)

    [controller]                    # one run ...
    type = "idc"                    # "idc" | "smc" | "gpc"
    antibacklash = "optimal"        # idc/smc: none|paper|optimal|rate-qp|barrier; gpc: none|qp|preload
    kp = 1.0e4                      # any field of that controller's Settings (IDC.Settings, ...)

    [[runs]]                        # ... or several (same keys as [controller]); with neither,
    type = "gpc"                    # the paper's ten runs (PAPER_RUNS)
    antibacklash = "qp"

    [plant]
    type = "rigid"                  # "rigid" | "mixed" | "backlash" (antibacklash.plants.PLANTS)
    max_step = 5e-4                 # s, integration sub-step
    [plant.mismatch]                # the plant differs from the controller's model:
    mass_scale = 1.1                # every mass and inertia of the plant multiplied
    [plant.backlash]                # settings of the plant of that type (its Settings fields,
                                    # e.g. BacklashPlant.Settings; [plant.mixed] likewise)

    [noise]
    pose = 1e-6                     # sensor noise std, m / rad (number or 3 values)
    velocity = 1e-4                 # m/s, rad/s
    seed = 0

    [plan]                          # options of `antibacklash plan` (PlanOptions; the command
    reserve = "auto"                # line's flags override them): a fraction in [0, 1) of every
                                    # drive box kept for feedback (default 0.05), or "auto"
    rate = 8.0e4                    # N m/s, torque-rate bound of the smooth time-optimal law
    unload_rate = 700.0             # N m/s, its bound toward the sign bound
    jerk = 1.0e4                    # m/s^3, its path-jerk bound

Every error is a :class:`~antibacklash.errors.ScenarioError` naming the file and the key path.

The document is validated once, into a frozen :class:`Scenario` whose runs are
:class:`~antibacklash.scenario.specs.RunSpec` (a controller class and its settings) and whose
plant is a :class:`~antibacklash.scenario.specs.PlantSpec` (a plant class, its settings and the
mismatch); :meth:`Scenario.replace` and the specs' ``replace`` vary them, checked again, and
:meth:`Scenario.to_toml` writes them back (the document itself only for the path, law and
duration).
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import schema as sch
from ..allocation import DriveBounds, best_sign_pattern
from ..errors import ArgumentError, BoundsError, ConfigError, ScenarioError, UnreachablePoseError
from ..plants import PLANTS
from ..robot import Robot, load_robot
from ..simulation import simulate
from ..trajectory import Reference
from ..trajectory.config import reference_from_scenario
from .specs import PlanOptions, PlantSpec, RunSpec

_E = ScenarioError
#: The longest closed-loop rest before the path, s.
MAX_SETTLE = 60.0
TOP_KEYS = ("robot", "period", "rl", "rl_margin", "lb", "ub", "duration", "settle", "path", "law",
            "controller", "runs", "plant", "noise", "plan")

#: The paper's experiment: IDC/SMC/GPC without and with antibacklash; the paper's Steps 1-5 in
#: the repaired reading ("paper", IDC and SMC) and as written (IDC "paper-literal"); GPC
#: "preload" (beyond the paper).
PAPER_RUNS = (
    {"type": "idc", "antibacklash": "none"},
    {"type": "idc", "antibacklash": "optimal"},
    {"type": "idc", "antibacklash": "paper"},
    {"type": "idc", "antibacklash": "paper-literal"},
    {"type": "smc", "antibacklash": "none"},
    {"type": "smc", "antibacklash": "optimal"},
    {"type": "smc", "antibacklash": "paper"},
    {"type": "gpc", "antibacklash": "none"},
    {"type": "gpc", "antibacklash": "qp"},
    {"type": "gpc", "antibacklash": "preload"},
)

#: The section-3 case (no redundant drive): each law without antibacklash, and GPC with the
#: paper's box-constrained QP, which keeps the signs by changing the motion.
NON_REDUNDANT_RUNS = (
    {"type": "idc", "antibacklash": "none"},
    {"type": "smc", "antibacklash": "none"},
    {"type": "gpc", "antibacklash": "none"},
    {"type": "gpc", "antibacklash": "qp"},
)


def default_runs(robot) -> list[dict]:
    """The runs of a scenario without ``[controller]`` or ``[[runs]]``: :data:`PAPER_RUNS` for a
    once-redundant robot; without the paper's Steps 1-5 (defined for one redundant drive) for
    more; :data:`NON_REDUNDANT_RUNS` for a robot without redundancy, where no distribution can
    change a torque.

    Parameters
    ----------
    robot : Robot
        The scenario's robot.

    Returns
    -------
    list of dict
        Run tables (``type``, ``antibacklash``).
    """
    if robot.redundancy == 1:
        return [dict(r) for r in PAPER_RUNS]
    if robot.redundancy == 0:
        return [dict(r) for r in NON_REDUNDANT_RUNS]
    return [dict(r) for r in PAPER_RUNS if not r["antibacklash"].startswith("paper")]


#: The scenario fields a study may set with :meth:`Scenario.replace` and the document keys that
#: set each (``Scenario.given`` names the fields the document set).
_GIVEN_BY = {"robot": ("robot",), "rl": ("rl", "rl_margin"), "lb": ("lb",), "ub": ("ub",),
             "runs": ("controller", "runs"), "plant": ("plant",), "noise": ("noise",),
             "seed": ("noise",), "settle": ("settle",), "plan_options": ("plan",)}


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: what to simulate and how.

    ``robot`` is the controller's model (the plant's robot is ``plant.robot_for(robot)``: the
    model with the mismatch), ``reference`` the sampled path, ``runs`` the runs
    (:class:`~antibacklash.scenario.RunSpec`: a controller class and its settings),
    ``rl``/``lb``/``ub`` the torque requirement and limits, ``plant`` the plant
    (:class:`~antibacklash.scenario.PlantSpec`: a plant class, its settings and the mismatch),
    ``noise`` and ``seed`` the sensor noise, ``settle`` the rest before the path, s. ``given``
    names the fields the scenario document set (the others are the defaults); ``raw`` is the
    document itself, kept to write ``scenario.toml`` back out (path, law and duration as given).
    ``plan_options`` (:class:`~antibacklash.scenario.PlanOptions`, the ``[plan]`` table) are
    the options of ``antibacklash plan``; they change no run.

    Frozen: vary it with :meth:`replace`. Run and plant tables (mappings) given to the
    constructor are read as by a scenario file (:meth:`RunSpec.from_dict`,
    :meth:`PlantSpec.from_dict`).
    """

    robot: Robot
    reference: Reference
    runs: tuple[RunSpec, ...]
    rl: np.ndarray
    lb: object = None
    ub: object = None
    plant: PlantSpec = field(default_factory=lambda: PlantSpec(PLANTS["rigid"]))
    noise: dict = field(default_factory=dict)
    seed: int = 0
    settle: float = 0.0
    plan_options: PlanOptions = field(default_factory=PlanOptions)
    source: str | None = None
    raw: dict = field(default_factory=dict, repr=False)
    given: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        runs = tuple(r if isinstance(r, RunSpec) else RunSpec.from_dict(r, path=f"runs[{i}]")
                     for i, r in enumerate(self.runs))
        object.__setattr__(self, "runs", runs)
        if not isinstance(self.plant, PlantSpec):
            object.__setattr__(self, "plant", PlantSpec.from_dict(self.plant))
        if not isinstance(self.plan_options, PlanOptions):
            object.__setattr__(self, "plan_options", _plan_options(self.plan_options))

    def replace(self, **changes) -> Scenario:
        """This scenario with some fields changed, checked as a scenario file's values are:
        ``runs`` (run specs or tables) and ``plant`` (a spec or a ``[plant]`` table) against the
        robot, ``settle`` against the path. The changed fields join :attr:`given`.

        Parameters
        ----------
        **changes
            Any of ``robot``, ``rl``, ``lb``, ``ub``, ``runs``, ``plant``, ``noise``, ``seed``,
            ``settle``, ``plan_options`` (a :class:`PlanOptions` or a ``[plan]`` table); vary a
            run or the plant through its spec, e.g.
            ``scenario.replace(plant=scenario.plant.replace(play_arcmin=5.0))``.

        Returns
        -------
        Scenario

        Raises
        ------
        ScenarioError
            A bad value, under its key path (``runs[1].kp``, ``plant.backlash.stiffness``).
        ArgumentError
            A field that is not a scenario setting (``reference``, ``raw``, ...).
        """
        bad = sorted(set(changes) - set(_GIVEN_BY))
        if bad:
            raise ArgumentError(f"Scenario.replace: {', '.join(bad)} cannot be replaced (allowed: "
                                f"{', '.join(sorted(_GIVEN_BY))}); load another scenario document")
        try:
            if "settle" in changes:
                changes["settle"] = _settle(changes["settle"], self.reference)
            if "noise" in changes:
                changes["noise"] = _noise(changes["noise"])[0]
            if "seed" in changes:
                changes["seed"] = _noise({"seed": changes["seed"]})[1]
            if "plan_options" in changes:
                changes["plan_options"] = _plan_options(changes["plan_options"])
            new = dataclasses.replace(self, given=self.given | set(changes), **changes)
            if "runs" in changes:
                new._check_runs(None)
            if "plant" in changes:
                new._check_plant(None)
        except ConfigError as exc:
            raise (exc.with_source(self.source) if self.source and exc.source is None
                   else exc) from None
        return new

    def run(self, spec) -> RunSpec:
        """``spec`` as a run of this scenario: a :class:`RunSpec` as it is, a run table (mapping)
        read as by a scenario file.

        Parameters
        ----------
        spec : RunSpec or mapping

        Returns
        -------
        RunSpec
        """
        return spec if isinstance(spec, RunSpec) else RunSpec.from_dict(spec)

    def controller(self, spec):
        """Build a fresh controller of one run on the scenario's model and drive bounds.

        Parameters
        ----------
        spec : RunSpec or mapping
            One of :attr:`runs`, or a run table (``type``, ``antibacklash``, settings).

        Returns
        -------
        Controller
        """
        return self.run(spec).build(self.robot, bounds=self.bounds)

    @functools.cached_property
    def bounds(self) -> DriveBounds:
        """The drive bounds of every run: the requirement :attr:`rl` and the limits :attr:`lb`,
        :attr:`ub` as one checked :class:`~antibacklash.allocation.DriveBounds`."""
        return DriveBounds(self.rl, self.lb, self.ub, n=self.robot.n)

    def simulate(self, spec, **options):
        """Simulate one run on a fresh plant (RuntimeWarnings of partial runs are left to the
        caller; the result says ``partial``).

        Parameters
        ----------
        spec : RunSpec or mapping
            One of :attr:`runs`, or a run table.
        **options
            Passed to :func:`~antibacklash.simulation.simulate`.

        Returns
        -------
        Result
        """
        return simulate(self.make_plant(), self.controller(spec), self.reference,
                        noise=self.noise, seed=self.seed, settle=self.settle, **options)

    def check_reachable(self, margin: float | None = None):
        """The reference's reachability check (``Reference.check_reachable``) for the robot; an
        :class:`~antibacklash.errors.UnreachablePoseError` names the scenario file and the
        time, the pose and the leg.

        Parameters
        ----------
        margin : float, optional
            Smallest admissible leg transmission.

        Returns
        -------
        numpy.ndarray
            The transmission of every leg at every sample.

        Raises
        ------
        UnreachablePoseError
        """
        try:
            if margin is None:
                return self.reference.check_reachable(self.robot)
            return self.reference.check_reachable(self.robot, margin=margin)
        except UnreachablePoseError as exc:
            raise exc.with_source(self.source) from None

    def plant_robot(self) -> Robot:
        """The plant's robot: the model with the plant's mismatch (``plant.robot_for``).

        Returns
        -------
        Robot
        """
        return self.plant.robot_for(self.robot)

    def make_plant(self):
        """A fresh plant for one run (``plant.build(robot)``).

        Returns
        -------
        Plant
        """
        return self.plant.build(self.robot)

    def _check_runs(self, keys) -> None:
        """Build each run's controller once against the robot (what the robot rules out:
        ``"paper"`` on r != 1, an empty GPC box, per-drive lists of the wrong length); errors
        under ``keys[i]`` (default ``runs[i]``)."""
        for i, spec in enumerate(self.runs):
            try:
                self.controller(spec)
            except ConfigError as exc:
                raise exc.within(keys[i] if keys else f"runs[{i}]", _E) from None

    def _check_plant(self, key: str | None) -> None:
        """Build the plant once against the robot and the period (lengths, step); errors under
        ``key`` (default ``plant.<type>``)."""
        key = key or f"plant.{self.plant.name}"
        try:
            self.make_plant().substeps(self.reference.period)
        except ConfigError as exc:
            raise exc.within(key, _E) from None

    def describe(self) -> dict:
        """The scenario as plain data for summaries (path and law as their scenario tables, the
        plant as its ``[plant]`` table, :meth:`PlantSpec.to_dict`).

        Returns
        -------
        dict
        """
        path = getattr(self.reference, "path", None)
        law = getattr(self.reference, "law", None)
        return {"source": self.source, "period": float(self.reference.period),
                # simulated time, samples x period: the runs' duration_s (METRICS)
                "duration_s": float(len(self.reference.t) * self.reference.period),
                "samples": len(self.reference.t), "rl": self.rl.tolist(),
                "lb": _plain(self.lb), "ub": _plain(self.ub), "plant": self.plant.to_dict(),
                "noise": self.noise, "seed": self.seed, "settle": self.settle,
                "path": path.to_dict() if path is not None else None,
                "law": law.to_dict() if law is not None else None}

    def to_dict(self) -> dict:
        """The scenario-file form of this scenario: a document :func:`scenario_from_dict` (and
        ``antibacklash run``) turns into the same robot, reference, runs and plant.

        The robot is written inline, the requirement as ``rl``, every run in ``[[runs]]``, the
        plant and the ``[plan]`` options (those that differ from their defaults) from their
        specs (:meth:`RunSpec.to_dict`, :meth:`PlantSpec.to_dict`: what ran, also after
        :meth:`replace`); the path and law tables and the duration as the document gave them
        (the defaults when it gave none).

        Returns
        -------
        dict
            TOML-ready (plain numbers, strings, lists and tables).
        """
        d: dict = {"robot": self.robot.to_dict(), "period": float(self.reference.period),
                   "rl": self.rl.tolist()}
        for key in ("lb", "ub"):
            value = getattr(self, key)
            if value is not None:
                d[key] = _plain(value)
        for key in ("duration", "path", "law"):
            if key in self.raw:
                d[key] = self.raw[key]
        if self.settle:
            d["settle"] = float(self.settle)
        d["runs"] = [spec.to_dict() for spec in self.runs]
        d["plant"] = self.plant.to_dict()
        d["noise"] = {**self.noise, "seed": int(self.seed)}
        plan = self.plan_options.changed()
        if plan:
            d["plan"] = plan
        return _toml_ready(d)

    def to_toml(self, path=None) -> str:
        """:meth:`to_dict` as TOML text, also written to ``path`` when given.

        Parameters
        ----------
        path : path-like, optional
            The file to write.

        Returns
        -------
        str
            The TOML document.
        """
        head = ("# The scenario of this output, complete: `antibacklash run` on this file "
                "reproduces its runs.\n")
        return sch.write_toml(self.to_dict(), path, head=head)


def _toml_ready(v):
    """Plain Python types for TOML (NumPy scalars and arrays to numbers and lists)."""
    if isinstance(v, Mapping):
        return {str(k): _toml_ready(x) for k, x in v.items() if x is not None}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_toml_ready(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v


def _plain(v):
    if v is None:
        return None
    return np.asarray(v, dtype=float).tolist()


def load_scenario(path=None, *, robot_file=None) -> Scenario:
    """Read and validate a scenario file (None: the paper's experiment).

    ``robot_file`` overrides the scenario's robot. Errors name the file and the key.

    Parameters
    ----------
    path : path-like, optional
        The scenario TOML file.
    robot_file : path-like, optional

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        Naming the file and the key.
    """
    if path is None:
        d, source, base = {}, None, Path.cwd()
    else:
        d, source, base = sch.read_toml(path), str(path), Path(path).parent
    return scenario_from_dict(d, source=source, base_dir=base, robot_file=robot_file)


def scenario_from_dict(d: Mapping, *, source: str | None = None, base_dir=None,
                       robot_file=None) -> Scenario:
    """Validate a scenario dictionary (the TOML document).

    Parameters
    ----------
    d : mapping
        The scenario document.
    source : str, optional
        The file it came from, named in errors.
    base_dir : path-like, optional
        Folder of relative file names (default the working folder).
    robot_file : path-like, optional
        Overrides the scenario's robot.

    Returns
    -------
    Scenario
    """
    try:
        return _build(d, source, Path(base_dir or Path.cwd()), robot_file)
    except ConfigError as exc:
        raise (exc.with_source(source) if source and exc.source is None else exc) from None
    except UnreachablePoseError as exc:  # the path's geometry, checked before its sampling
        raise (exc.with_source(source) if source and exc.source is None else exc) from None


def path_rl(robot, reference, margin: float, lb=None, ub=None) -> np.ndarray:
    """The default requirement of a scenario: ``margin`` times the best sign pattern along its
    path (:func:`~antibacklash.allocation.sign_patterns`: the feasible pattern of least drive
    energy). Without a feasible pattern: a :class:`~antibacklash.errors.ConfigError` naming the
    best pattern's first infeasible time and drive, except on a robot without redundancy, which
    cannot choose its torques: there the default is the pattern its feed-forward keeps at the
    most samples (GPC ``"qp"`` then keeps it by changing the motion, the paper's section 3)."""
    m = margin if margin > 0 else 1.0
    best = best_sign_pattern(robot, reference, m, lb, ub)
    if not best.feasible and robot.redundancy > 0:
        t, drive = best.first_infeasible or (float("nan"), 0)
        signs = ", ".join(f"{int(v):+d}" for v in best.pattern)
        given = [k for k, v in (("lb", lb), ("ub", ub)) if v is not None]
        within = f" within the limits {' and '.join(given)}" if given else ""
        raise _E("rl", "a sign pattern the path allows",
                 message=f"no sign pattern with a margin of {m:g} N m can be kept along the "
                         f"path{within}: the best, [{signs}], is missed first at t = {t:.3f} s "
                         f"by drive {drive} ({best.feasible_samples} of {best.samples} samples "
                         "feasible); give rl explicitly, a smaller rl_margin"
                         + (" or wider limits" if given else ""))
    return margin * best.pattern


def _build(d, source, base_dir: Path, robot_file) -> Scenario:
    sch.check_keys(d, (), TOP_KEYS, error=_E)
    robot = robot_from_scenario(d, base_dir, robot_file)
    reference = reference_from_scenario(d, robot=robot)
    if "rl" in d and "rl_margin" in d:
        raise _E("rl_margin", "either rl or rl_margin", message="give either rl or rl_margin, not both")
    lb = _limit(d, "lb", robot.n)
    ub = _limit(d, "ub", robot.n)
    try:  # the drive bounds check lb <= ub (the requirement, once known, by the controllers)
        DriveBounds(None, lb, ub, n=robot.n)
    except BoundsError as exc:
        raise exc.within("", _E) from None
    if "rl" in d:
        rl = np.array(sch.vector(d["rl"], "rl", robot.n, error=_E))
    else:
        margin = sch.number(d.get("rl_margin", 1.0), "rl_margin", nonnegative=True, error=_E)
        rl = path_rl(robot, reference, margin, lb, ub)
    if "controller" in d and "runs" in d:
        raise _E("runs", "either [controller] or [[runs]]",
                 message="give either a [controller] table or [[runs]], not both")
    if "controller" in d:
        runs = [RunSpec.from_dict(d["controller"], path="controller")]
    elif "runs" in d:
        if not isinstance(d["runs"], list) or not d["runs"]:
            raise _E("runs", "a non-empty list of run tables", d["runs"])
        runs = [RunSpec.from_dict(r, path=f"runs[{i}]") for i, r in enumerate(d["runs"])]
    else:
        runs = [RunSpec.from_dict(r) for r in default_runs(robot)]
    plant = PlantSpec.from_dict(d.get("plant", {}))
    noise, seed = _noise(d.get("noise", {}))
    settle = _settle(d.get("settle", 0.0), reference)
    plan_options = _plan_options(d.get("plan", {}))
    given = frozenset(name for name, keys in _GIVEN_BY.items() if any(k in d for k in keys))
    scen = Scenario(robot=robot, reference=reference, runs=tuple(runs), rl=rl, lb=lb, ub=ub,
                    plant=plant, noise=noise, seed=seed, settle=settle,
                    plan_options=plan_options, source=source,
                    raw=dict(d), given=given | ({"robot"} if robot_file is not None else set()))
    # what the robot rules out, checked once here: each run's controller and the plant built
    # from their specs against the robot (lengths, "paper" on r != 1, the gear's step)
    scen._check_runs(["controller"] if "controller" in d else None)
    subtable = isinstance(d.get("plant"), Mapping) and plant.name in d["plant"]
    scen._check_plant(f"plant.{plant.name}" if subtable else "plant")
    return scen


def robot_from_scenario(d, base_dir: Path, robot_file=None) -> Robot:
    """The scenario's robot: ``robot_file`` if given, else its ``robot`` key, else the default.

    A robot file or ``[robot]`` table of any kind (:func:`~antibacklash.robot.load_robot`: the
    n-RRR schema, or ``type = "urdf"`` with its ``file`` relative to the scenario's folder).

    Parameters
    ----------
    d : mapping
        The scenario document.
    base_dir : pathlib.Path
        Folder that relative robot files are taken from.
    robot_file : path-like, optional

    Returns
    -------
    Robot
    """
    if robot_file is not None:
        return load_robot(robot_file)
    value = d.get("robot")
    if value is None:
        return Robot.default()
    if isinstance(value, str):
        file = Path(value)
        if not file.is_absolute():
            file = base_dir / file
        if not value.strip() or not file.exists():
            raise _E("robot", "an existing robot file", value, message=f"no such robot file {value!r}")
        if not file.is_file():
            raise _E("robot", "a robot file", value, message=f"{value!r} is not a file")
        return load_robot(file)
    if isinstance(value, Mapping):
        try:
            return load_robot(dict(value), base_dir=base_dir)
        except ConfigError as exc:
            raise _E(f"robot.{exc.key}", exc.expected, exc.got, message=exc._message) from None
    raise _E("robot", "a robot file name or a [robot] table", value)


def _limit(d, key: str, n: int):
    if key not in d:
        return None
    v = d[key]
    if isinstance(v, list):
        return np.array(sch.vector(v, key, n, error=_E))
    return sch.number(v, key, error=_E)


def _settle(value, reference) -> float:
    """The rest before the path, s: a number in [0, MAX_SETTLE], nonzero only on a path that
    starts at rest."""
    settle = sch.number(value, "settle", nonnegative=True, error=_E)
    if settle > MAX_SETTLE:
        raise _E("settle", f"a rest <= {MAX_SETTLE:g} s", settle,
                 message=f"{settle:g} s of rest exceed the limit of {MAX_SETTLE:g} s")
    if settle and np.abs(reference.velocity[0]).max() > 1e-12:
        raise _E("settle", "a path that starts at rest",
                 message="a settling rest needs a path that starts at rest")
    return settle


def _plan_options(value) -> PlanOptions:
    """The ``[plan]`` table (or a :class:`PlanOptions`) as checked options; errors under
    ``plan.<key>``."""
    if isinstance(value, PlanOptions):
        return value
    return PlanOptions.from_dict(value, path="plan", error=_E)


def _noise(nz):
    sch.check_keys(nz, (), ("pose", "velocity", "seed"), path="noise", error=_E)
    out = {}
    for key in ("pose", "velocity"):
        if key in nz:
            v = nz[key]
            vals = sch.vector(v, f"noise.{key}", 3, error=_E) if isinstance(v, list) else \
                sch.number(v, f"noise.{key}", nonnegative=True, error=_E)
            if np.any(np.asarray(vals) < 0):
                raise _E(f"noise.{key}", "standard deviations >= 0", v)
            out[key] = vals
    seed = nz.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise _E("noise.seed", "an integer >= 0", seed)
    return out, seed
