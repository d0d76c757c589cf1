"""Plan the fastest backlash-free motion of a scenario (``antibacklash plan``, docs/design.md 12).

:func:`plan` compares, along the scenario's path with its sign requirement and torque limits:
``"scenario"`` (its own law), ``"scaled"`` (that law sped up by its ``max_scale``),
``"jerk-limited"`` (the fastest feasible ``smooth`` law), ``"time-optimal"`` (signs and limits)
and ``"time-optimal-box"`` (limits only, no sign requirement: the price of antibacklash in time
is the ratio of the two).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError
from ..timing import check_law, fastest_law, fastest_smooth_law
from ..timing.check import LawCheck
from ..trajectory import Smooth, TimeLaw, Trapezoidal, smooth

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
    robot, rl, lb, ub = scenario.robot, np.asarray(scenario.rl, float), scenario.lb, scenario.ub
    out = Plan(reserve=reserve)

    def check(name, candidate, requirement=rl):
        out.laws[name] = candidate
        out.checks[name] = check_law(path, candidate, robot, requirement, lb, ub, period)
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
    check("jerk-limited", fastest_smooth_law(path, robot, rl, lb, ub, base, reserve=reserve,
                                             period=period))
    check("time-optimal", fastest_law(path, robot, rl, lb, ub, reserve=reserve, grid=grid))
    free = np.zeros_like(rl)  # the limits alone: checked without the sign requirement
    check("time-optimal-box", fastest_law(path, robot, free, lb, ub, reserve=reserve, grid=grid),
          free)
    return out
