"""The backlash the paper removes: IDC, SMC and GPC on the gear-backlash plant, over the play.

:func:`run_study` runs, at each play, every controller without and with antibacklash on
:class:`~antibacklash.plants.BacklashPlant`; :func:`study_summary` is its ``summary.json``
(the experiment's run fields plus ``play_arcmin``, ``contact_loss_fraction`` and
``gap_crossings``). :func:`backlash_study` does both and returns a :class:`BacklashStudy`
(the runs, the summary, the data of the figures), which ``antibacklash backlash``
(:func:`antibacklash.reporting.write_study`) writes with ``summary.md`` and the figures:
tracking errors per controller, gear deflection against time with the play band and the
crossings, and the maximum tracking error against the play.

Study settings (:data:`STUDY_RUNS`), beyond the rigid-plant experiment, for two reasons measured
on this plant (stiffness 2e4 N m/rad, 0.01 kg m^2 motor: a 225 Hz motor-gear mode, 0.1 of
critical damping):

* A commanded torque that steps toward zero makes the compliant gear overshoot onto the other
  flank, even when the command keeps its sign. The antibacklash runs therefore also limit how fast
  a drive may unload toward its bound (``unload_rate`` = margin per control period,
  1000 N m/s for 1 N m at 1 ms), raising the other drives through the null space instead; the
  static requirement of the paper is run as well (``unload_rate`` absent) for comparison.
* Each run starts with 0.1 s of closed-loop rest at the start pose (``settle``, unless the
  scenario sets it): the gears start
  centred in their play and take it up under the controllers' load before the motion, as on a
  real machine; otherwise the first milliseconds, where every gear crosses half its play, would
  dominate the maximum tracking error.
* The rigid-plant tunings of SMC (one-step perturbation estimate, Lambda = 100/s, P = 200/s)
  and GPC (lam = 3e-12) excite that mode and diverge within tens of milliseconds; the study uses
  GPC with lam = 1e-10 and SMC (:data:`_SMC`) with a 50 ms filter on the perturbation estimate
  and Lambda = P = 25/s, for this reason: the sliding surface and the reaching law give the error
  ``e'' + (Lambda + P) e' + Lambda P e = 0``, a velocity feedback ``Lambda + P`` on the platform.
  In the gear mode the link side swings against the motor (by their inertia ratio, about 1 %),
  so that feedback acts on the motor as a negative damping of up to ``(Lambda + P) / 2`` on the
  mode's decay rate. Measured after the path's first acceleration step (22 N m in one period on
  drive 0; envelope of ``tau - u``), the ringing decays at 97/s without feedback, 92/s with
  Lambda = P = 25/s and 40/s with Lambda = 100/s, P = 100/s. At 40/s the ringing lasts long
  enough to swing the transmitted torque of a drive held at its 1 N m bound through zero (2
  crossings at 1' with every method with an unload rate, 200-1400 at 10' and 20' for
  ``"rate-qp"`` and ``"barrier"`` without one; the drive's command keeps its sign with the
  margin, the ringing reaches it through the platform and through the loop's own response: that
  drive's command swings by about 4 N m at the mode's period), and at rest the
  loop keeps the gears held by their bound torque bouncing in a contact limit cycle (10', 1 N m:
  teeth apart 4-64 % of the last 50 ms of the rest, and 1 crossing); at 92/s no gear crosses,
  at any play from 1' to 20' and any margin from 0.25 N m, with ``"optimal"`` + unload rate and
  with ``"rate-qp"`` and ``"barrier"``, with or without one. The switching term is too small to matter
  (``K = 1e-6`` m/s per step is about 1e-3 m/s^2, some 5e-3 N m), and the tracking comes from the
  perturbation estimate, not the gains (4.2 um against 4.1 um at Lambda = P = 100/s).
"""

from __future__ import annotations

import logging
import time
import warnings
from dataclasses import dataclass, field
from typing import Any

from ..errors import RunsInterrupted
from ..plants import BacklashPlant, play_key, play_unit
from ..plants.gear import UM
from ..plants.sensing import ARCMIN
from ..provenance import provenance
from ..robot.interface import robot_document
from ..simulation import jsonable
from .paper import run_state
from .progress import bar, tracking_text
from .stopping import StudyResult, stop_signals

logger = logging.getLogger(__name__)

DEFAULT_PLAYS = (1.0, 5.0, 10.0, 20.0)
SETTLE = 0.1  # s of closed-loop rest before the path starts: the gears take up their play
UNLOAD_RATE = 1000.0  # N m/s: 1 N m margin per 1 ms period
#: The study's SMC tuning (see the module text): a loop that leaves the motor-gear mode its damping.
_SMC = {"lam": 25.0, "p": 25.0, "psi_filter": 0.05}
#: GPC's lam on the default robot; :func:`study_scenario` puts :func:`gpc_penalty` in its place.
_GPC = {"lam": 1e-10}
#: The study's GPC torque penalty relative to the robot's authority, lam / (delta^4 tr S), S the
#: position rows' B^T B at the start pose (:func:`gpc_penalty`).
GPC_PENALTY_RATIO = 550.0

#: The study's runs (controller specifications as in scenario files).
STUDY_RUNS = (
    {"type": "idc", "antibacklash": "none"},
    {"type": "idc", "antibacklash": "optimal", "unload_rate": UNLOAD_RATE},
    {"type": "idc", "antibacklash": "optimal"},
    {"type": "smc", "antibacklash": "none", **_SMC},
    {"type": "smc", "antibacklash": "optimal", "unload_rate": UNLOAD_RATE, **_SMC},
    {"type": "smc", "antibacklash": "optimal", **_SMC},
    {"type": "gpc", "antibacklash": "none", **_GPC},
    {"type": "gpc", "antibacklash": "qp", **_GPC},
    {"type": "gpc", "antibacklash": "preload", "unload_rate": UNLOAD_RATE, **_GPC},
)


def study_scenario(scenario, plays=None):
    """The scenario of the study: the study's runs (:data:`STUDY_RUNS`) unless the scenario names
    its own (``[controller]`` or ``[[runs]]``), :data:`SETTLE` unless it sets ``settle``; and the
    plays, arcmin (default: the scenario's own play).

    Parameters
    ----------
    scenario : Scenario
    plays : sequence of float, optional
        arcmin.

    Returns
    -------
    (Scenario, list of float)
    """
    changes: dict[str, Any] = {}
    lam = gpc_penalty(scenario.robot, scenario.reference)
    runs = (tuple({**r, "lam": lam} if r["type"] == "gpc" else r for r in STUDY_RUNS)
            if "runs" not in scenario.given else scenario.runs)
    tuned = tuple(backlash_tuning(scenario.run(spec), lam) for spec in runs)
    if "runs" not in scenario.given or tuned != tuple(scenario.runs):
        changes["runs"] = tuned
    if "settle" not in scenario.given:
        changes["settle"] = SETTLE
    if plays is None:
        settings = scenario.plant.replace(plant=BacklashPlant).settings
        plays = [float(getattr(settings, play_key(scenario.robot)))]
    return (scenario.replace(**changes) if changes else scenario), list(plays)


def play_of(m: dict) -> tuple[float, str]:
    """A study record's total gear play and its unit: ``play_arcmin`` (revolute drives) or
    ``play_um`` (prismatic drives, um).

    Parameters
    ----------
    m : dict
        A run's record of the study (:func:`study_summary`) or of the methods comparison.

    Returns
    -------
    (float, str)
        The play and ``"arcmin"`` or ``"um"``.
    """
    if "play_um" in m:
        return m["play_um"], "um"
    return m["play_arcmin"], "arcmin"


def play_text(play: float, unit: str) -> str:
    """A play for tables and log lines: ``3'`` (arcmin) or ``10 um``.

    Parameters
    ----------
    play : float
        Total gear play in ``unit``.
    unit : str
        ``"arcmin"`` or ``"um"``.

    Returns
    -------
    str
    """
    return f"{play:g}'" if unit == "arcmin" else f"{play:g} um"


#: The study's tunings on the backlash plant, by controller (see the module text).
BACKLASH_TUNINGS: dict[str, dict[str, Any]] = {"smc": _SMC, "gpc": {}}


def gpc_penalty(robot, reference) -> float:
    """The study's GPC torque penalty for a robot: ``lam = GPC_PENALTY_RATIO delta^4 tr S``,
    two significant digits, with ``S = B_p^T B_p`` from the position rows ``B_p`` of the
    model's ``x'' = f + B u`` at the start pose and ``delta`` the control period.

    GPC weighs ``lam U^T U`` against the predicted errors, whose Hessian block is ``B^T Q B /
    delta^4`` (eq. (24)): the loop's bandwidth sets the ratio ``lam / (delta^4 sigma(S))``, not
    ``lam`` itself. A fixed ``lam`` on a robot with more authority (the five-bar of
    ``examples/scenario_five_bar.toml``: ``tr S`` = 4.7 against 0.18 (m/s^2 / N m)^2 for the
    default 4-RRR) makes a loop stiff enough to drive the motor-gear mode into a contact limit
    cycle (868 crossings per gear at 3' with lam = 1e-10); at the ratio of the default robot
    (1e-10) it gives 2.6e-9 and no crossings.

    Parameters
    ----------
    robot : Robot
        The controllers' model.
    reference : Reference
        The sampled path (its first pose and its period, s).

    Returns
    -------
    float
        ``lam``, m^2 / (N m)^2.
    """
    import numpy as np

    from ..robot.interface import position_mask

    pose = np.asarray(reference.pose[0], dtype=float)[: robot.m]
    _, b = robot.dynamics(pose, np.zeros(robot.m))
    bp = np.asarray(b)[position_mask(robot.task)]
    lam = GPC_PENALTY_RATIO * reference.period**4 * float(np.trace(bp.T @ bp))
    return float(f"{lam:.1e}")


def backlash_tuning(spec, lam: float | None = None):
    """A scenario's own run with the study's backlash-plant tuning (:data:`BACKLASH_TUNINGS`) in
    every setting the run leaves at its rigid-plant default; the settings it sets stay its own.

    The defaults of SMC (``Lambda = 100``/s, ``P = 200``/s, one-step perturbation estimate) and
    GPC (``lam = 3e-12`` m^2/(N m)^2) are tuned on the rigid plant; on the backlash plant their
    velocity feedback ``Lambda + P`` (SMC, ``e'' + (Lambda + P) e' + Lambda P e = 0``) and
    their bandwidth (GPC) take the damping of the motor-gear mode and the loop diverges within
    tens of milliseconds of the settling rest (the five-bar of
    ``examples/scenario_five_bar.toml`` at step 41), as the study's own runs
    (:data:`STUDY_RUNS`) would without these tunings.

    Parameters
    ----------
    spec : RunSpec
        One of the scenario's runs.
    lam : float, optional
        The GPC torque penalty, m^2 / (N m)^2 (:func:`gpc_penalty`).

    Returns
    -------
    RunSpec
        ``spec`` itself where nothing is left to tune (IDC, or every tuned setting given).
    """
    tuning = dict(BACKLASH_TUNINGS.get(spec.name, {}))
    if spec.name == "gpc" and lam is not None:
        tuning["lam"] = lam
    changed = spec.settings.changed()
    todo = {k: v for k, v in tuning.items() if k not in changed}
    return spec.replace(**todo) if todo else spec


def run_label(m: dict) -> str:
    """A run's label in the study's tables and figures, e.g. ``IDC optimal + unload rate``.

    Parameters
    ----------
    m : dict
        A run's metrics (``controller``, ``antibacklash``, ``unload_rate``).

    Returns
    -------
    str
    """
    tag = m["antibacklash"]
    if m.get("unload_rate"):
        tag += " + unload rate"
    return f"{m['controller'].upper()} {tag}"


def at_play(scenario, play: float):
    """The scenario on the backlash plant with the total gear play ``play`` (arcmin for revolute
    drives, ``play_arcmin``; um for prismatic ones, ``play_um``: :func:`~antibacklash.plants.
    play_key`); the other gear parameters from its ``[plant.backlash]`` table.

    Parameters
    ----------
    scenario : Scenario
    play : float
        Total gear play, arcmin or um.

    Returns
    -------
    Scenario
    """
    return scenario.replace(plant=scenario.plant.replace(
        plant=BacklashPlant, **{play_key(scenario.robot): float(play)}))


def run_study(scenario, plays, *, log=None, progress=None) -> list[tuple[float, object]]:
    """Simulate every run of ``scenario`` on the backlash plant at each play (arcmin).

    Parameters
    ----------
    scenario : Scenario
        The study's scenario (:func:`study_scenario`).
    plays : sequence of float
        Total gear plays, arcmin.
    log : callable, optional
        ``log(text)``: one line per run.
    progress : bool, optional
        A progress bar over the runs (default: only on a terminal, :func:`.progress.bar`).

    Returns
    -------
    list of (float, Result)
        (play, result) pairs, in the order run.

    Raises
    ------
    RunsInterrupted
        On Ctrl-C or SIGTERM: the current run stops at its next check (kept, partial), with the
        pairs so far.
    """
    out: list[tuple[float, object]] = []
    total = len(plays) * len(scenario.runs)
    done = 0
    with stop_signals() as stop, bar(total, "backlash study", progress) as runs_bar:
        for play in plays:
            scenario_at = at_play(scenario, play)
            for spec in scenario.runs:
                done += 1
                t0 = time.perf_counter()
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    res = scenario_at.simulate(spec, should_stop=stop)
                runs_bar.update(1)
                out.append((play, res))
                _log_run(log, done, total, play, res, time.perf_counter() - t0,
                         (scenario.lb, scenario.ub))
                if stop():
                    if log is not None:
                        log(f"interrupted: keeping the {done} runs of {total} done so far")
                    raise RunsInterrupted(out, stop.signum)
    return out


def _log_run(log, done, total, play, res, seconds, limits) -> None:
    if log is not None:
        m = res.metrics()
        state = run_state(res, limits)
        unit = "um" if "play_um" in res.info.get("plant_parameters", {}) else "arcmin"
        label = run_label({**m, "unload_rate": res.info.get("unload_rate")})
        log(f"[{done}/{total}] play {play_text(play, unit)} {label:28s} {seconds:5.1f} s"
            f"  {tracking_text(m)}  crossings {m['gap_crossings']}  {state}")


def study_summary(scenario, results) -> dict:
    """summary.json: the experiment's layout, each run with its play, its gear metrics and the
    parameters of the backlash plant that ran (stiffness, damping, motor inertia, step).

    Parameters
    ----------
    scenario : Scenario
    results : sequence of (float, Result)

    Returns
    -------
    dict
    """
    runs = []
    key = play_key(scenario.robot)
    for play, res in results:
        m = res.metrics()
        m[key] = play
        m["unload_rate"] = res.info.get("unload_rate")
        m["plant_parameters"] = res.info.get("plant_parameters")
        runs.append(m)
    described = scenario.describe()
    # the plant the study ran (at each of its plays)
    described["plant"] = scenario.plant.replace(plant=BacklashPlant).to_dict()
    return jsonable({"robot": robot_document(scenario.robot), "scenario": described, "runs": runs,
                     "provenance": provenance()})


def half_play(play: float, unit: str = "arcmin") -> float:
    """The half play ``alpha = play / 2`` of a gear, rad (m for a prismatic drive), from its
    total play in arcmin (um) (the band ``+-alpha`` of the deflection figure).

    Parameters
    ----------
    play : float
        Total gear play ``2 alpha``, arcmin or um.
    unit : str
        ``"arcmin"`` (revolute) or ``"um"`` (prismatic).

    Returns
    -------
    float
        ``alpha``, rad or m.
    """
    return 0.5 * play * (UM if unit == "um" else ARCMIN)


#: The controllers whose runs the study's tracking figures show, in order.
TRACKED = ("idc", "smc", "gpc")


@dataclass(eq=False, repr=False)  # StudyResult's: by data, short
class BacklashStudy(StudyResult):
    """The backlash study of a scenario: its runs at each play and the ``summary.json`` document.

    ``scenario`` is the study's scenario (:func:`study_scenario`, the plant's play varied per
    run), ``runs`` the (play, Result) pairs in the order run, ``plays`` the plays asked for
    (arcmin) and ``summary`` the document of :func:`study_summary`.
    """

    scenario: Any
    runs: list[tuple[float, Any]]
    plays: list[float]
    summary: dict = field(default_factory=dict)

    @property
    def finished(self) -> list[tuple[float, Any]]:
        """The (play, Result) pairs done."""
        return self.runs

    def played(self) -> list[float]:
        """The plays that ran, in order.

        Returns
        -------
        list of float
            arcmin.
        """
        return list(dict.fromkeys(p for p, _ in self.runs))

    def scenario_at(self, play: float):
        """The scenario that reproduces the runs at ``play`` (:func:`at_play`).

        Parameters
        ----------
        play : float
            Total gear play, arcmin.

        Returns
        -------
        Scenario
        """
        return at_play(self.scenario, play)

    def top_play(self) -> float:
        """The largest play that ran: the tracking and deflection figures show it.

        Returns
        -------
        float
            arcmin.
        """
        return max(p for p, _ in self.runs)

    def tracking(self) -> dict[str, list]:
        """The runs at the largest play by controller (those of :data:`TRACKED` present).

        Returns
        -------
        dict
            Controller type -> list of Result.
        """
        top = self.top_play()
        at_top = [r for p, r in self.runs if p == top]
        out = {}
        for ctl in TRACKED:
            runs = [r for r in at_top if r.info.get("controller") == ctl]
            if runs:
                out[ctl] = runs
        return out

    def deflection_pairs(self) -> list[tuple[float, Any]]:
        """The first run without and the first with antibacklash at the largest play, those
        whose plant logged the gear deflection.

        Returns
        -------
        list of (float, Result)
            (play, run) pairs.
        """
        top = self.top_play()
        at_top = [r for p, r in self.runs if p == top]
        free = next((r for r in at_top if r.info.get("antibacklash") == "none"), None)
        held = next((r for r in at_top if r.info.get("antibacklash") != "none"), None)
        return [(top, r) for r in (free, held) if r is not None and "deflection" in r.plant_log]


def backlash_study(scenario, plays=None, *, log=None, progress=None) -> BacklashStudy:
    """The backlash study of a scenario (:func:`study_scenario`) at each play (arcmin; default
    the scenario's): every run simulated (:func:`run_study`) and summarised
    (:func:`study_summary`). A Ctrl-C or SIGTERM ends it at the next safe point: the result holds
    the runs so far, ``interrupted`` set.

    Parameters
    ----------
    scenario : Scenario
    plays : sequence of float, optional
        Total gear plays, arcmin.
    log : callable, optional
        ``log(text)`` for the progress lines (default: this module's logger, level INFO).
    progress : bool, optional
        A progress bar over the runs (default: only on a terminal).

    Returns
    -------
    BacklashStudy
    """
    log = logger.info if log is None else log
    if "plant" in scenario.given and scenario.plant.name != BacklashPlant.name:
        log(f"note: the scenario's plant.type = {scenario.plant.name!r} is replaced by the backlash plant "
            "(the plant this study is about)")
    scenario, plays = study_scenario(scenario, plays)
    scenario.check_reachable()
    log(f"backlash study: {len(scenario.runs)} runs x {len(plays)} plays "
        f"({', '.join(f'{p:g}' for p in plays)} {play_unit(scenario.robot)})")
    interrupted, signum = False, None
    try:
        results = run_study(scenario, plays, log=log, progress=progress)
    except RunsInterrupted as stop:
        results, interrupted, signum = list(stop.results), True, stop.signum
    return BacklashStudy(scenario, results, list(plays),
                         study_summary(scenario, results) if results else {},
                         interrupted=interrupted, signum=signum)
