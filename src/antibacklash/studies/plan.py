"""Plan the fastest backlash-free motion of a scenario (``antibacklash plan``, docs/design.md 12).

:func:`plan` compares, along the scenario's path with its sign requirement and torque limits:
``"scenario"`` (its own law), ``"scaled"`` (that law sped up by its ``max_scale``),
``"jerk-limited"`` (the fastest feasible ``smooth`` law), ``"time-optimal"`` (signs and limits)
and ``"time-optimal-box"`` (limits only, no sign requirement: the price of antibacklash in time
is the ratio of the two); and :data:`SMOOTH`, ``"time-optimal-smooth"``, the fastest law with
bounds on the drive torques' rates, their unloading rate and the path jerk
(:func:`~antibacklash.timing.smooth_optimal_law`, bounds from :func:`smooth_limits`), checked in
closed loop (:func:`closed_loop_check`; ``reserve="auto"``: :func:`reserve_search`) and on the
backlash plant (:func:`backlash_check`). :func:`plan_outputs` adds what the plan's folder shows
(:class:`PlanStudy`: the ``plan.json`` document, the planned scenarios, the maximum velocity
curves, each law's phase-plane profile and the feed-forward torques along the time-optimal law),
which :func:`antibacklash.reporting.write_plan` writes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..allocation import distribute
from ..errors import ArgumentError, ConfigError
from ..provenance import provenance
from ..robot.interface import effort_unit
from ..robot.units import in_effort_units
from ..scenario.specs import DEFAULT_RESERVE, PlanOptions
from ..timing import DEFAULT_GRID, check_law, drive_boxes, fastest_law, fastest_smooth_law, max_speed
from ..timing.along import path_dynamics
from ..timing.check import LawCheck
from ..timing.engagement import engaged_unload_rate
from ..timing.smooth import SmoothReport, smooth_optimal_law, torque_rates
from ..trajectory import Smooth, TimeLaw, Trapezoidal, smooth
from .stopping import ComparedByData, study_repr

__all__ = ["FAST_SMOOTH_FILE", "JERK_RAMP", "PLANNED_FILES", "RATE_PERIODS", "RESERVE_MAX",
           "RESERVE_TOL", "SCALE_SAFETY", "SMOOTH", "Plan", "PlanStudy", "PlannedTorques",
           "backlash_check", "closed_loop_check", "plan", "plan_outputs", "planned_scenario",
           "plan_options", "planned_document", "planned_torques", "reserve_search", "smooth_limits",
           "gear_of"]

#: A jerk-limited base law for a scenario whose law is not ``smooth``: its acceleration ramps in
#: this many seconds (``j_max = a_max / JERK_RAMP``).
JERK_RAMP = 0.02
#: The "scaled" law runs at this fraction of the scenario law's ``max_scale``.
SCALE_SAFETY = 0.998
#: The smooth time-optimal law's name in the plan.
SMOOTH = "time-optimal-smooth"
#: Its scenario file.
FAST_SMOOTH_FILE = "planned-fast-smooth.toml"
#: Default torque-rate bound of the smooth law: a drive crosses the whole range of its limits in
#: no fewer than this many control periods (``rate_i = (ub_i - lb_i) / (RATE_PERIODS period)``).
RATE_PERIODS = 5
#: ``reserve = "auto"`` searches reserves in [0, RESERVE_MAX] to RESERVE_TOL.
RESERVE_MAX = 0.5
RESERVE_TOL = 0.01


@dataclass
class Plan:
    """The laws of a plan by name and their checks against the scenario's limits."""

    laws: dict[str, TimeLaw] = field(default_factory=dict)
    checks: dict[str, LawCheck] = field(default_factory=dict)
    reserve: float = 0.0
    #: law name -> more plan.json keys of that entry (the smooth law's rates, reserve, checks)
    extra: dict[str, dict] = field(default_factory=dict)

    def entries(self) -> list[dict]:
        """plan.json's entries: name, duration, feasible, peak torque, min slack, max scale;
        for a law planned on a grid with a reserve (the time-optimal ones) also
        ``planned_slack_nm``, the margin of its samples against the boxes it was planned in
        (negative: how far it leaves them between grid points, what the reserve must cover),
        and ``grid_points`` of the bang-bang laws.

        Returns
        -------
        list of dict
        """
        return [{"name": name, "duration_s": c.duration, "feasible": c.feasible,
                 "peak_torque_nm": c.peak_torque_nm, "min_slack_nm": c.min_slack_nm,
                 "max_scale": c.max_scale, "first_infeasible_time": c.first_infeasible_time,
                 "drive": c.drive, "missing_nm": c.missing_nm, "law": repr(self.laws[name]),
                 **self.extra.get(name, {})}
                for name, c in self.checks.items()]


def plan(scenario, *, reserve: float | str | None = None, grid: int | None = None, log=None,
         smooth_law: bool = True, rate: float | None = None, unload_rate: float | None = None,
         jerk: float | None = None, smooth_grid: int | None = None, backlash: bool = False,
         plays=None) -> Plan:
    """The laws of the module docstring for ``scenario`` (which needs finite ``lb`` and
    ``ub``), each checked against the scenario's full limits; the planned laws keep ``reserve``
    of every drive box free for feedback. With ``smooth_law``, also :data:`SMOOTH`, the smooth
    time-optimal law (:func:`~antibacklash.timing.smooth_optimal_law` with
    :func:`smooth_limits`), checked in closed loop (:func:`closed_loop_check`) and, with
    ``backlash``, on the backlash plant (:func:`backlash_check`). ``reserve``, ``rate``,
    ``unload_rate`` and ``jerk`` left None take the scenario's ``[plan]`` options
    (``scenario.plan_options``, :class:`~antibacklash.scenario.PlanOptions`), and their
    defaults where it gives none.

    Parameters
    ----------
    scenario : Scenario
    reserve : float or "auto", optional
        Fraction of every drive box kept free for feedback (default: the scenario's
        ``plan.reserve``, else 0.05). ``"auto"``: the smooth law's reserve is the smallest for
        which the closed-loop check passes (bisection to :data:`RESERVE_TOL`,
        :func:`reserve_search`); the other laws keep 0.05.
    grid : int, optional
        Grid points of the path for toppra.
    log : callable, optional
    smooth_law : bool
        Plan the smooth time-optimal law too.
    rate, unload_rate, jerk : float, optional
        Its torque-rate bound (N m/s), unloading-rate bound (N m/s) and path-jerk bound
        (m/s^3); default the scenario's ``plan.rate``, ``plan.unload_rate``, ``plan.jerk``, else
        those of :func:`smooth_limits`.
    smooth_grid : int, optional
        Grid points of the path for the smooth law.
    backlash : bool
        Check the smooth law on the backlash plant.
    plays : sequence of float, optional
        Gear plays of that check, arcmin (default the scenario's own).

    Returns
    -------
    Plan
    """
    if scenario.lb is None or scenario.ub is None:
        raise ConfigError("lb, ub", "finite torque limits", message=in_effort_units(
            "planning needs finite torque limits: give lb and ub (N m)", effort_unit(scenario.robot)))
    if isinstance(reserve, str) and reserve != "auto":
        raise ArgumentError(f"reserve: expected a fraction in [0, 1) or 'auto', got {reserve!r}")
    options = plan_options(scenario, reserve=reserve, rate=rate, unload_rate=unload_rate,
                           jerk=jerk)
    reserve, rate, unload_rate, jerk = (options.reserve, options.rate, options.unload_rate,
                                        options.jerk)
    auto = isinstance(reserve, str)
    ref = scenario.reference
    path, law, period = ref.path, ref.law, float(ref.period)
    robot, bounds = scenario.robot, scenario.bounds
    fixed = DEFAULT_RESERVE if auto else float(reserve)
    out = Plan(reserve=fixed)
    reserve = fixed
    unit = effort_unit(robot)  # N m for revolute drives, N for prismatic ones

    def check(name, candidate, checked=bounds, planned=None):
        out.laws[name] = candidate
        out.checks[name] = check_law(path, candidate, robot, checked, period=period,
                                     planned=planned)
        if log is not None:
            c = out.checks[name]
            log(f"{name:17s} {c.duration:7.3f} s  feasible {c.feasible!s:5s}  min slack "
                f"{c.min_slack_nm:7.3f} {unit}  peak |u| {max(c.peak_torque_nm):6.2f} {unit}"
                + ("" if c.planned_slack_nm is None else
                   f"  (between its grid points {c.planned_slack_nm:+.3g} {unit} against the "
                   f"boxes it was planned in)"))

    check("scenario", law)
    if isinstance(law, (Smooth, Trapezoidal)) and out.checks["scenario"].max_scale > 0:
        # max_scale is found on the path points of the law's own samples; the faster law is
        # sampled at other points: a 0.2 % smaller factor keeps it on the safe side of rounding
        check("scaled", law.scaled(SCALE_SAFETY * out.checks["scenario"].max_scale))
    base = law if isinstance(law, Smooth) else (
        smooth(law.v_max, law.a_max, law.a_max / JERK_RAMP) if isinstance(law, Trapezoidal)
        else smooth(0.5, 5.0, 5.0 / JERK_RAMP))
    check("jerk-limited", fastest_smooth_law(path, robot, bounds, base=base, reserve=reserve,
                                             period=period))
    # the bang-bang laws hold their (reserve-shrunk) boxes at the grid points; checked at the
    # samples also against those boxes: what the law loses between grid points
    points = DEFAULT_GRID if grid is None else int(grid)
    check("time-optimal", fastest_law(path, robot, bounds, reserve=reserve, grid=grid),
          planned=reserve)
    free = bounds.replace(rl=None)  # the limits alone: checked without the sign requirement
    check("time-optimal-box", fastest_law(path, robot, free, reserve=reserve, grid=grid), free,
          planned=reserve)
    for name in ("time-optimal", "time-optimal-box"):
        out.extra[name] = {"grid_points": points,
                           "planned_slack_nm": out.checks[name].planned_slack_nm}
    if smooth_law:
        _plan_smooth(out, scenario, check, "auto" if auto else reserve, log,
                     smooth_limits(scenario, rate=rate, unload_rate=unload_rate, jerk=jerk),
                     smooth_grid, backlash, plays)
    return out


def plan_options(scenario, **given) -> PlanOptions:
    """The options a plan of ``scenario`` uses: its ``[plan]`` table
    (``scenario.plan_options``) with every option of ``given`` that is not None in its place
    (the command line's flags over the file), checked as the table's keys are.

    Parameters
    ----------
    scenario : Scenario
    **given
        ``reserve`` (a fraction in [0, 1) or ``"auto"``), ``rate``, ``unload_rate`` (N m/s) and
        ``jerk`` (m/s^3); None: the scenario's.

    Returns
    -------
    PlanOptions

    Raises
    ------
    ConfigError
        A bad value, under its name; an unknown option.
    """
    return scenario.plan_options.replace(**{k: v for k, v in given.items() if v is not None})


def _plan_smooth(out: Plan, scenario, check, reserve, log, limits: dict, grid, backlash: bool,
                 plays) -> None:
    """The smooth time-optimal law into the plan: planned (at ``reserve``, or searched),
    checked against the limits, in closed loop and (``backlash``) on the backlash plant."""
    import time

    ref = scenario.reference
    path, period, robot = ref.path, float(ref.period), scenario.robot
    reports: list[SmoothReport] = []

    def make(r):
        report = SmoothReport()
        law = smooth_optimal_law(path, robot, scenario.bounds, reserve=r, grid=grid,
                                 period=period, report=report, **limits)
        reports.append(report)
        return law

    t0 = time.perf_counter()
    if reserve == "auto":
        used, law, closed, trials = reserve_search(scenario, make, log=log)
    else:
        used, law = float(reserve), make(float(reserve))
        closed, trials = closed_loop_check(scenario, law), None
    searched = time.perf_counter() - t0
    check(SMOOTH, law, planned=used)
    _, peak_rate = torque_rates(path, law, robot, scenario.bounds, period=period)
    last = reports[-1]
    extra = {"reserve": used, "peak_torque_rate_nm_s": [float(v) for v in peak_rate],
             "rate_max_nm_s": _listed(limits["rate_max"]),
             "unload_rate_nm_s": _listed(limits["unload_rate"]), "jerk_max": limits["jerk_max"],
             "planning_s": last.total_s, "solver_s": last.solver_s,
             "solver_share": last.solver_share, "iterations": last.iterations,
             "closed_loop": closed, "planned_slack_nm": out.checks[SMOOTH].planned_slack_nm}
    if trials is not None:
        extra["reserve_search"] = {"trials": trials, "seconds": searched}
    if backlash:
        extra["backlash"] = backlash_check(scenario, law, plays, log=log)
    out.extra[SMOOTH] = extra
    if log is not None:
        rate_text = ", ".join(f"{v:.0f}" for v in peak_rate)
        log(f"{SMOOTH}: reserve {used:g}, planned in {last.total_s:.2f} s ({last.solver_share:.0%}"
            f" in the solver), feed-forward peak rate [{rate_text}] {effort_unit(robot)}/s, closed loop "
            f"{'ok' if closed['ok'] else 'FAILS'}")


def _listed(value):
    return None if value is None else [float(v) for v in np.broadcast_to(value, np.shape(value))]


def smooth_limits(scenario, *, rate: float | None = None, unload_rate: float | None = None,
                  jerk: float | None = None) -> dict:
    r"""The bounds of the smooth time-optimal law for ``scenario``.

    * ``rate_max`` (N m/s per drive): ``rate``, else a drive crossing the whole range of its
      limits in :data:`RATE_PERIODS` control periods, ``(ub_i - lb_i) / (RATE_PERIODS delta)``;
    * ``unload_rate`` (N m/s per drive with a requirement): ``unload_rate``, else the smaller of
      the rate that keeps the scenario's gear engaged, ``|rl_i| sqrt(k_i / J_m,i)``
      (:func:`~antibacklash.timing.engagement.engaged_unload_rate`, with the stiffness and the
      motor inertia of its backlash plant, ``[plant.backlash]`` or the defaults) and the unload
      rate of the continuity method the controllers run (the ``unload_rate`` of the scenario's
      runs, else the backlash study's, 1000 N m/s): the law leaves that method a feasible
      distribution; none without a requirement;
    * ``jerk_max`` (m/s^3): ``jerk``, else none.

    Parameters
    ----------
    scenario : Scenario
    rate, unload_rate, jerk : float, optional

    Returns
    -------
    dict
        ``rate_max``, ``unload_rate`` (arrays or None) and ``jerk_max`` (float or None), the
        keyword arguments of ``smooth_optimal_law``.
    """
    bounds = scenario.bounds
    period = float(scenario.reference.period)
    rate_max = (np.asarray((bounds.ub - bounds.lb) / (RATE_PERIODS * period), float)
                if rate is None else np.full(scenario.robot.n, float(rate)))
    rl = np.asarray(scenario.rl, float)
    unload = None
    if unload_rate is not None:
        unload = np.full(scenario.robot.n, float(unload_rate))
    elif np.any(rl != 0):
        k, jm = gear_of(scenario)
        rule = engaged_unload_rate(k, jm, rl)
        method = [float(spec.get("unload_rate")) for spec in scenario.runs
                  if spec.get("unload_rate")] or [_study_unload_rate()]
        unload = np.where(rl != 0, np.minimum(rule, min(method)), min(method))
    return {"rate_max": rate_max, "unload_rate": unload,
            "jerk_max": None if jerk is None else float(jerk)}


def _study_unload_rate() -> float:
    from .backlash_study import UNLOAD_RATE

    return float(UNLOAD_RATE)


def gear_of(scenario) -> tuple[np.ndarray, np.ndarray]:
    """The gear stiffness (N m/rad; N/m for a prismatic drive) and motor inertia (kg m^2; kg)
    per drive of the scenario's backlash plant (its ``[plant.backlash]`` settings, else the
    defaults per drive kind; the motor inertia defaults to the robot's drive-side inertia,
    ``rotor_inertia`` of the n-RRR): :class:`~antibacklash.plants.gear.DerivedGears`.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
    """
    from ..plants import BacklashPlant
    from ..plants.gear import DerivedGears

    settings = scenario.plant.replace(plant=BacklashPlant).settings
    gears = DerivedGears.of(scenario.robot, settings)
    return gears.stiffness.copy(), gears.motor_inertia.copy()


def planned_document(scenario, law, *, keep_runs: bool = True) -> dict:
    """The scenario (a TOML table) with ``law`` over the whole path, robot inline; without
    ``keep_runs`` and runs the scenario did not give, without ``runs`` (so that ``run`` takes
    the default runs and ``backlash`` the study's).

    Parameters
    ----------
    scenario : Scenario
    law : TimeLaw
    keep_runs : bool

    Returns
    -------
    dict
    """
    document = scenario.to_dict()  # what the scenario runs, from its specs
    document.pop("duration", None)  # the whole path, at the planned law
    document["law"] = law.to_dict()
    if not keep_runs and "runs" not in scenario.given:
        document.pop("runs", None)
    return document


def planned_scenario(scenario, law):
    """The scenario with ``law`` (:func:`planned_document` without runs it did not give).

    Parameters
    ----------
    scenario : Scenario
    law : TimeLaw

    Returns
    -------
    Scenario
    """
    from ..scenario import scenario_from_dict

    return scenario_from_dict(planned_document(scenario, law, keep_runs=False),
                              source=scenario.source)


def _checked_runs(scenario) -> list:
    """The runs a closed-loop check simulates: IDC and SMC with an antibacklash method (not
    the paper's Steps as written, expected to miss)."""
    from .paper import EXPECTED_TO_MISS

    return [spec for spec in scenario.runs
            if spec["type"] in ("idc", "smc") and spec.get("antibacklash", "none") != "none"
            and spec.get("antibacklash") not in EXPECTED_TO_MISS
            and spec.get("antibacklash") != "paper"]


def closed_loop_check(scenario, law) -> dict:
    """Simulate ``law`` in closed loop: the scenario's IDC and SMC runs with an antibacklash
    method (``"paper"`` and ``"paper-literal"`` left out; the default runs when the scenario
    gives none), on its plant. A run passes with 0 infeasible steps, 0 sign changes, every
    ``|u_i|`` within the limits and not partial.

    Parameters
    ----------
    scenario : Scenario
    law : TimeLaw

    Returns
    -------
    dict
        ``ok`` and ``runs`` (per run: ``controller``, ``antibacklash``, ``infeasible_steps``,
        ``sign_changes``, ``peak_torque_nm``, ``partial``, ``ok``).
    """
    import warnings

    planned = planned_scenario(scenario, law)
    limit = np.maximum(np.abs(np.asarray(planned.bounds.lb, float)),
                       np.abs(np.asarray(planned.bounds.ub, float)))
    runs = []
    for spec in _checked_runs(planned):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            m = planned.simulate(spec).metrics()
        within = bool(np.all(np.asarray(m["peak_torque_nm"]) <= limit + 1e-9))
        ok = (not m["partial"] and m["infeasible_steps"] == 0 and not any(m["sign_changes"])
              and within)
        runs.append({"controller": m["controller"], "antibacklash": m["antibacklash"],
                     "infeasible_steps": m["infeasible_steps"],
                     "sign_changes": m["sign_changes"], "peak_torque_nm": m["peak_torque_nm"],
                     "partial": m["partial"], "ok": bool(ok)})
    return {"ok": all(r["ok"] for r in runs), "runs": runs}


def reserve_search(scenario, make, *, log=None, start: float = DEFAULT_RESERVE):
    """The smallest reserve (to :data:`RESERVE_TOL`, up to :data:`RESERVE_MAX`) whose law
    ``make(reserve)`` passes :func:`closed_loop_check`: from ``start``, halving down to a
    failure or doubling up to a pass, then bisection (the check is taken to pass for every
    larger reserve once it passes).

    Parameters
    ----------
    scenario : Scenario
    make : callable
        ``make(reserve) -> TimeLaw``; may raise ``InfeasibleAllocationError`` (a failure).
    log : callable, optional
    start : float
        The first reserve tried.

    Returns
    -------
    (float, TimeLaw, dict, list of dict)
        The reserve, its law, its closed-loop check and every trial (``reserve``, ``ok``,
        ``duration_s``). When no reserve up to :data:`RESERVE_MAX` passes: the largest tried,
        with its failing check.
    """
    from ..errors import InfeasibleAllocationError

    trials: list[dict] = []
    results: dict[float, tuple] = {}

    def test(r):
        r = round(float(r), 6)
        if r not in results:
            try:
                law = make(r)
                closed = closed_loop_check(scenario, law)
                duration = float(scenario.reference.path.duration(law))
            except InfeasibleAllocationError:
                law, closed, duration = None, {"ok": False, "runs": []}, None
            results[r] = (law, closed)
            trials.append({"reserve": r, "ok": closed["ok"], "duration_s": duration})
            if log is not None:
                log(f"reserve {r:.4f}: closed loop {'ok' if closed['ok'] else 'fails'}"
                    + ("" if duration is None else f" ({duration:.3f} s)"))
        return results[r][1]["ok"]

    lo, hi = None, None
    r = start
    if test(r):
        hi = r
        while hi > RESERVE_TOL:
            r = hi / 2.0
            if test(r):
                hi = r
            else:
                lo = r
                break
        if lo is None:
            lo = 0.0
            if test(0.0):
                hi = 0.0
    else:
        lo = r
        while hi is None:
            r = min(2.0 * lo, RESERVE_MAX)
            if test(r):
                hi = r
            elif r >= RESERVE_MAX:
                law, closed = results[round(r, 6)]
                return r, law if law is not None else make(lo), closed, trials
            else:
                lo = r
    while hi - lo > RESERVE_TOL:
        mid = 0.5 * (lo + hi)
        if test(mid):
            hi = mid
        else:
            lo = mid
    law, closed = results[round(hi, 6)]
    return round(hi, 6), law, closed, trials


def backlash_check(scenario, law, plays=None, *, log=None) -> dict:
    """Simulate ``law`` on the backlash plant: the backlash study's runs (its runs unless the
    scenario gives its own, :func:`~.backlash_study.study_scenario`) of IDC and SMC with an
    antibacklash method, at each play (arcmin; default the scenario's own), and count the gap
    crossings per drive. ``engaged``: every run with the continuity method (an
    ``unload_rate``) crosses no gap at any play.

    Parameters
    ----------
    scenario : Scenario
    law : TimeLaw
    plays : sequence of float, optional
    log : callable, optional

    Returns
    -------
    dict
        ``plays``, ``engaged``, the engagement rule's unload rate per drive
        (``engaged_unload_rate_nm_s``) and ``runs`` (per run and play: ``play_arcmin``,
        ``run``, ``gap_crossings``, ``infeasible_steps``, ``partial``).
    """
    import warnings

    from .backlash_study import at_play, run_label, study_scenario

    studied, plays = study_scenario(planned_scenario(scenario, law), plays)
    runs = [spec for spec in _checked_runs(studied)]
    out = []
    for play in plays:
        at = at_play(studied, play)
        for spec in runs:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                m = at.simulate(spec).metrics()
            m["unload_rate"] = spec.get("unload_rate")
            entry = {"play_arcmin": float(play), "run": run_label(m),
                     "unload_rate": spec.get("unload_rate"),
                     "gap_crossings": m["gap_crossings"],
                     "infeasible_steps": m["infeasible_steps"], "partial": m["partial"]}
            out.append(entry)
            if log is not None:
                log(f"backlash {play:g}': {entry['run']:28s} crossings {entry['gap_crossings']}"
                    f"  infeasible {entry['infeasible_steps']}")
    held = [e for e in out if e["unload_rate"]]
    k, jm = gear_of(scenario)
    rule = engaged_unload_rate(k, jm, scenario.rl)
    return {"plays": [float(p) for p in plays],
            "engaged": bool(held) and all(not any(e["gap_crossings"]) and not e["partial"]
                                          for e in held),
            "engaged_unload_rate_nm_s": [float(v) for v in rule], "runs": out}


#: The planned scenario files: law name -> file name.
PLANNED_FILES = (("time-optimal", "planned.toml"), ("jerk-limited", "planned-smooth.toml"))


@dataclass
class PlannedTorques:
    """The feed-forward torques along a planned law: ``u`` (N m, one row per sample at times
    ``t``, s) distributed with ``"optimal"``; the drive boxes ``lo``, ``hi`` of the requirement
    and the limits, and the limits ``lb``, ``ub`` (N m, per drive)."""

    t: np.ndarray
    u: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    lb: np.ndarray
    ub: np.ndarray


@dataclass(eq=False, repr=False)  # ComparedByData's: by data, short
class PlanStudy(ComparedByData):
    """A plan with what its folder shows.

    ``plan`` the :class:`Plan`; ``document`` plan.json; ``planned`` file name -> the scenario
    (a TOML table) with a planned law; ``curves`` label -> (s, s'_max) of the maximum velocity
    curves (m, m/s); ``profiles`` law name -> (s, s', duration) of its samples (m, m/s, s);
    ``torques`` the :class:`PlannedTorques` along the time-optimal law (None without one).
    """

    scenario: Any
    plan: Plan
    document: dict
    planned: dict[str, dict] = field(default_factory=dict)
    curves: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    profiles: dict[str, tuple[np.ndarray, np.ndarray, float]] = field(default_factory=dict)
    torques: PlannedTorques | None = None
    #: The feed-forward torques along the smooth time-optimal law (None without one).
    smooth_torques: PlannedTorques | None = None

    def __repr__(self) -> str:
        laws = ", ".join(f"{name} {c.duration:.4g} s" for name, c in self.plan.checks.items())
        return f"{study_repr(self)[:-1]}, laws: {laws})" if laws else study_repr(self)


def planned_torques(scenario, law) -> PlannedTorques:
    """The feed-forward torques along ``law`` on the scenario's path: at each sample the path
    dynamics ``B u = b`` (:func:`~antibacklash.timing.along.path_dynamics`, ``b`` its force at
    ``s''``, ``s'``) distributed with ``"optimal"`` under the scenario's requirement and limits.

    Parameters
    ----------
    scenario : Scenario
    law : TimeLaw

    Returns
    -------
    PlannedTorques
    """
    path_, period, robot = scenario.reference.path, float(scenario.reference.period), scenario.robot
    planned = path_.sample(law, period)
    dyn = path_dynamics(robot, path_, planned.s)
    b = dyn.force(planned.s_ddot, planned.s_dot)
    bounds = scenario.bounds
    lo, hi = drive_boxes(robot.n, bounds)
    u = np.array([distribute(dyn.B[k], b[k], method="optimal", bounds=bounds).u
                  for k in range(len(planned.t))])
    return PlannedTorques(planned.t, u, lo, hi, bounds.lb, bounds.ub)


def plan_outputs(scenario, result: Plan, *, phase_points: int = 300) -> PlanStudy:
    """What the folder of a plan shows (:class:`PlanStudy`).

    plan.json holds the reserve, the limits and requirement, each law's check
    (:meth:`Plan.entries`), ``antibacklash_time_ratio`` (time-optimal with the sign requirement
    over limits only) and the provenance. The maximum velocity curves are sampled at
    ``phase_points`` points of the path, with the signs and limits and with the limits only.

    Parameters
    ----------
    scenario : Scenario
    result : Plan
        From :func:`plan`.
    phase_points : int
        Points of the maximum velocity curves.

    Returns
    -------
    PlanStudy
    """
    ref = scenario.reference
    path_, period = ref.path, float(ref.period)
    described = scenario.describe()
    doc = {"reserve": result.reserve, "lb": described["lb"], "ub": described["ub"],
           "rl": described["rl"], "laws": result.entries()}
    best, box = result.checks.get("time-optimal"), result.checks.get("time-optimal-box")
    if best is not None and box is not None and box.duration > 0:
        doc["antibacklash_time_ratio"] = best.duration / box.duration
    doc["provenance"] = provenance()
    planned = {}
    for name, file in PLANNED_FILES:
        if name in result.laws:
            planned[file] = planned_document(scenario, result.laws[name])
    if SMOOTH in result.laws:  # runnable by run (default runs) and backlash (the study's)
        planned[FAST_SMOOTH_FILE] = planned_document(scenario, result.laws[SMOOTH],
                                                     keep_runs=False)
    s = np.linspace(0.0, path_.length, phase_points)
    bounds = scenario.bounds
    curves = {"signs and limits": (s, max_speed(path_, scenario.robot, bounds, s=s)),
              "limits only": (s, max_speed(path_, scenario.robot, bounds.replace(rl=None), s=s))}
    profiles = {}
    for name, law in result.laws.items():
        sampled = path_.sample(law, period)
        profiles[name] = (sampled.s, sampled.s_dot, float(sampled.t[-1]))
    torques = (planned_torques(scenario, result.laws["time-optimal"])
               if "time-optimal" in result.laws else None)
    smooth_torques = (planned_torques(scenario, result.laws[SMOOTH]) if SMOOTH in result.laws
                      else None)
    return PlanStudy(scenario, result, doc, planned, curves, profiles, torques, smooth_torques)
