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
    type = "gpc"                    # the paper's eight runs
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

Every error is a :class:`~antibacklash.errors.ScenarioError` naming the file and the key path.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import _schema as sch
from ..allocation import DriveBounds, sign_patterns
from ..control import CONTROLLERS
from ..errors import BoundsError, ConfigError, ScenarioError, UnreachablePoseError
from ..plants import PLANTS
from ..robot import Robot
from ..simulation import simulate
from ..trajectory import Reference
from ..trajectory.config import reference_from_scenario

_E = ScenarioError
#: The longest closed-loop rest before the path, s.
MAX_SETTLE = 60.0
TOP_KEYS = ("robot", "period", "rl", "rl_margin", "lb", "ub", "duration", "settle", "path", "law",
            "controller", "runs", "plant", "noise")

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


@dataclass
class Scenario:
    """A validated scenario: what to simulate and how.

    ``robot`` is the controller's model (and the plant's, unless ``mismatch`` scales the plant),
    ``reference`` the sampled path, ``runs`` the controller specifications
    (``{"type", "antibacklash", **parameters}``), ``rl``/``lb``/``ub`` the torque requirement and
    limits, ``plant`` the plant specification, ``noise`` and ``seed`` the sensor noise.
    """

    robot: Robot
    reference: Reference
    runs: list[dict]
    rl: np.ndarray
    lb: object = None
    ub: object = None
    plant: dict = field(default_factory=lambda: {"type": "rigid"})
    noise: dict = field(default_factory=dict)
    seed: int = 0
    settle: float = 0.0
    source: str | None = None
    raw: dict = field(default_factory=dict)

    def controller(self, spec: dict):
        """Build the controller of one run specification.

        Parameters
        ----------
        spec : dict
            ``type``, ``antibacklash`` and the controller's settings.

        Returns
        -------
        Controller
        """
        params = {k: v for k, v in spec.items() if k != "type"}
        return CONTROLLERS[spec["type"]](self.robot, rl=self.rl, lb=self.lb, ub=self.ub, **params)

    def simulate(self, spec: dict, **options):
        """Simulate one run specification on a fresh plant (RuntimeWarnings of partial runs are
        left to the caller; the result says ``partial``).

        Parameters
        ----------
        spec : dict
            One run specification.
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
        """The plant's robot: the model, scaled by ``plant.mismatch`` if given.

        Returns
        -------
        Robot
        """
        mismatch = self.plant.get("mismatch") or {}
        if not mismatch:
            return self.robot
        scale = mismatch.get("mass_scale", 1.0)
        keys = ("platform_mass", "platform_inertia", "m1", "m2", "i1", "i2", "rotor_inertia")
        return self.robot.replace(**{k: scale for k in keys})

    def make_plant(self):
        """A fresh plant of the scenario's type for one run, from ``[plant.<type>]`` (and
        ``plant.max_step``); errors name ``plant.<type>.<key>``.

        Returns
        -------
        Plant
        """
        cls = PLANTS[self.plant["type"]]
        table = dict(self.plant.get(cls.name, {}))
        if "max_step" in self.plant:
            table["max_step"] = self.plant["max_step"]
        return cls.from_dict(self.plant_robot(), table, path=f"plant.{cls.name}", error=_E,
                             ignore=())

    def describe(self) -> dict:
        """The scenario as plain data for summaries (path and law as their scenario tables).

        Returns
        -------
        dict
        """
        path = getattr(self.reference, "path", None)
        law = getattr(self.reference, "law", None)
        return {"source": self.source, "period": float(self.reference.period),
                "duration_s": float(self.reference.t[-1] - self.reference.t[0]),
                "samples": len(self.reference.t), "rl": self.rl.tolist(),
                "lb": _plain(self.lb), "ub": _plain(self.ub), "plant": self.plant,
                "noise": self.noise, "seed": self.seed, "settle": self.settle,
                "path": path.to_dict() if path is not None else None,
                "law": law.to_dict() if law is not None else None}

    def to_dict(self) -> dict:
        """The scenario-file form of this scenario: a document :func:`scenario_from_dict` (and
        ``antibacklash run``) turns into the same robot, reference, runs and plant.

        The robot is written inline, the requirement as ``rl``, every run in ``[[runs]]``; the
        path and law tables as the file gave them (the defaults when it gave none).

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
        d["runs"] = [dict(spec) for spec in self.runs]
        d["plant"] = dict(self.plant)
        d["noise"] = {**self.noise, "seed": int(self.seed)}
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
        import tomli_w

        head = ("# The scenario of this output, complete: `antibacklash run` on this file "
                "reproduces its runs.\n")
        text = head + tomli_w.dumps(self.to_dict())
        if path is not None:
            Path(path).write_text(text)
        return text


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
    best = sign_patterns(robot, reference, m, lb, ub)[0]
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
        runs = [_run(d["controller"], "controller")]
    elif "runs" in d:
        if not isinstance(d["runs"], list) or not d["runs"]:
            raise _E("runs", "a non-empty list of run tables", d["runs"])
        runs = [_run(r, f"runs[{i}]") for i, r in enumerate(d["runs"])]
    else:
        runs = default_runs(robot)
    plant = _plant(d.get("plant", {}))
    noise, seed = _noise(d.get("noise", {}))
    settle = sch.number(d.get("settle", 0.0), "settle", nonnegative=True, error=_E)
    if settle > MAX_SETTLE:
        raise _E("settle", f"a rest <= {MAX_SETTLE:g} s", settle,
                 message=f"{settle:g} s of rest exceed the limit of {MAX_SETTLE:g} s")
    if settle and np.abs(reference.velocity[0]).max() > 1e-12:
        raise _E("settle", "a path that starts at rest",
                 message="a settling rest needs a path that starts at rest")
    scen = Scenario(robot=robot, reference=reference, runs=runs, rl=rl, lb=lb, ub=ub, plant=plant,
                    noise=noise, seed=seed, settle=settle, source=source, raw=dict(d))
    for i, spec in enumerate(runs):  # build each controller once: what the robot rules out
        key = "controller" if "controller" in d else f"runs[{i}]"
        try:
            scen.controller(spec)
        except ConfigError as exc:
            raise exc.within(key, _E) from None
    plant = scen.make_plant()  # and the plant: its settings against the robot (lengths, step)
    try:
        plant.substeps(reference.period)
    except ConfigError as exc:
        raise exc.within(f"plant.{plant.name}" if plant.name in scen.plant else "plant", _E) \
            from None
    return scen


def robot_from_scenario(d, base_dir: Path, robot_file=None) -> Robot:
    """The scenario's robot: ``robot_file`` if given, else its ``robot`` key, else the default.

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
        return Robot.from_toml(robot_file)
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
        return Robot.from_toml(file)
    if isinstance(value, Mapping):
        try:
            return Robot.from_dict(dict(value))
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


def _run(spec, path: str) -> dict:
    if not isinstance(spec, Mapping):
        raise _E(path, "a table", spec)
    if "type" not in spec:
        raise _E(f"{path}.type", "a controller type", message="missing key (idc, smc or gpc)")
    kind = sch.choice(spec["type"], f"{path}.type", tuple(CONTROLLERS), error=_E)
    CONTROLLERS[kind].Settings.from_dict(spec, path=path, error=_E, ignore=("type",))
    return dict(spec)


def _plant(p) -> dict:
    sch.check_keys(p, (), ("type", "max_step", "mismatch", *PLANTS), path="plant", error=_E)
    out = {"type": sch.choice(p.get("type", "rigid"), "plant.type", tuple(PLANTS), error=_E)}
    if "max_step" in p:
        out["max_step"] = sch.number(p["max_step"], "plant.max_step", positive=True, error=_E)
    if "mismatch" in p:
        sch.check_keys(p["mismatch"], (), ("mass_scale",), path="plant.mismatch", error=_E)
        out["mismatch"] = {k: sch.number(v, f"plant.mismatch.{k}", positive=True, error=_E)
                           for k, v in p["mismatch"].items()}
    for name in PLANTS:  # the settings table of the plant type
        if name in p:
            if out["type"] != name:
                raise _E(f"plant.{name}", f'plant.type = "{name}"',
                         message=f'{name} parameters need plant.type = "{name}"')
            if not isinstance(p[name], Mapping):
                raise _E(f"plant.{name}", "a table", p[name])
            out[name] = dict(p[name])
    return out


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
