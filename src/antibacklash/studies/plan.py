"""Plan the fastest backlash-free motion of a scenario (``antibacklash plan``, docs/design.md 12).

:func:`plan` compares, along the scenario's path with its sign requirement and torque limits:
``"scenario"`` (its own law), ``"scaled"`` (that law sped up by its ``max_scale``),
``"jerk-limited"`` (the fastest feasible ``smooth`` law), ``"time-optimal"`` (signs and limits)
and ``"time-optimal-box"`` (limits only, no sign requirement: the price of antibacklash in time
is the ratio of the two). :func:`plan_outputs` adds what the plan's folder shows
(:class:`PlanStudy`: the ``plan.json`` document, the planned scenarios, the maximum velocity
curves, each law's phase-plane profile and the feed-forward torques along the time-optimal law),
which :func:`antibacklash.reporting.write_plan` writes.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from ..allocation import distribute
from ..errors import ConfigError
from ..provenance import provenance
from ..simulation.result import same_data
from ..timing import check_law, drive_boxes, fastest_law, fastest_smooth_law, max_speed
from ..timing.along import path_dynamics
from ..timing.check import LawCheck
from ..trajectory import Smooth, TimeLaw, Trapezoidal, smooth
from .stopping import study_repr

__all__ = ["JERK_RAMP", "PLANNED_FILES", "SCALE_SAFETY", "Plan", "PlanStudy", "PlannedTorques",
           "plan", "plan_outputs", "planned_torques"]

#: A jerk-limited base law for a scenario whose law is not ``smooth``: its acceleration ramps in
#: this many seconds (``j_max = a_max / JERK_RAMP``).
JERK_RAMP = 0.02
#: The "scaled" law runs at this fraction of the scenario law's ``max_scale``.
SCALE_SAFETY = 0.998


@dataclass
class Plan:
    """The laws of a plan by name and their checks against the scenario's limits."""

    laws: dict[str, TimeLaw] = field(default_factory=dict)
    checks: dict[str, LawCheck] = field(default_factory=dict)
    reserve: float = 0.0

    def entries(self) -> list[dict]:
        """plan.json's entries: name, duration, feasible, peak torque, min slack, max scale.

        Returns
        -------
        list of dict
        """
        return [{"name": name, "duration_s": c.duration, "feasible": c.feasible,
                 "peak_torque_nm": c.peak_torque_nm, "min_slack_nm": c.min_slack_nm,
                 "max_scale": c.max_scale, "first_infeasible_time": c.first_infeasible_time,
                 "drive": c.drive, "missing_nm": c.missing_nm, "law": repr(self.laws[name])}
                for name, c in self.checks.items()]


def plan(scenario, *, reserve: float = 0.05, grid: int | None = None, log=None) -> Plan:
    """The five laws of the module docstring for ``scenario`` (which needs finite ``lb`` and
    ``ub``), each checked against the scenario's full limits; the planned laws keep ``reserve``
    of every drive box free for feedback.

    Parameters
    ----------
    scenario : Scenario
    reserve : float
        Fraction of every drive box kept free for feedback.
    grid : int, optional
        Grid points of the path for toppra.
    log : callable, optional

    Returns
    -------
    Plan
    """
    if scenario.lb is None or scenario.ub is None:
        raise ConfigError("lb, ub", "finite torque limits",
                          message="planning needs finite torque limits: give lb and ub (N m)")
    ref = scenario.reference
    path, law, period = ref.path, ref.law, float(ref.period)
    robot, bounds = scenario.robot, scenario.bounds
    out = Plan(reserve=reserve)

    def check(name, candidate, checked=bounds):
        out.laws[name] = candidate
        out.checks[name] = check_law(path, candidate, robot, checked, period=period)
        if log is not None:
            c = out.checks[name]
            log(f"{name:17s} {c.duration:7.3f} s  feasible {c.feasible!s:5s}  min slack "
                f"{c.min_slack_nm:7.3f} N m  peak |u| {max(c.peak_torque_nm):6.2f} N m")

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
    check("time-optimal", fastest_law(path, robot, bounds, reserve=reserve, grid=grid))
    free = bounds.replace(rl=None)  # the limits alone: checked without the sign requirement
    check("time-optimal-box", fastest_law(path, robot, free, reserve=reserve, grid=grid), free)
    return out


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


@dataclass(eq=False, repr=False)  # by data, short (as the StudyResult classes)
class PlanStudy:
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

    def __eq__(self, other) -> bool:
        """The same data, field by field (``same_data``)."""
        if type(other) is not type(self):
            return NotImplemented
        return all(same_data(getattr(self, f.name), getattr(other, f.name))
                   for f in fields(self))

    __hash__ = None  # type: ignore[assignment]  # mutable, compared by value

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
            document = scenario.to_dict()  # what the scenario runs, from its specs
            document.pop("duration", None)  # the whole path, at the planned law
            document["law"] = result.laws[name].to_dict()
            planned[file] = document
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
    return PlanStudy(scenario, result, doc, planned, curves, profiles, torques)
