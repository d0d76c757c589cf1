"""The smooth time-optimal law (docs/design.md, section 12): its torques keep the signs and limits
at every sample (an independent LP per sample), a distribution within the rate and unloading
bounds exists along it (one LP over the whole law), the engagement rule against an independent
simulation of a compliant gear, and the reserve search verified by a closed-loop run."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import linprog
from scipy.sparse import coo_matrix

from antibacklash import Robot
from antibacklash.allocation import boxes
from antibacklash.errors import ArgumentError
from antibacklash.timing import (
    check_law,
    engaged_unload_rate,
    fastest_law,
    smooth_optimal_law,
)
from antibacklash.timing.along import path_dynamics
from antibacklash.timing.smooth import SmoothReport
from antibacklash.trajectory import Path

RL = np.array([-1.0, 1.0, -1.0, 1.0])
PERIOD = 1e-3


@pytest.fixture(scope="module")
def short():
    """A short stadium (two lines, two half circles: four curvature jumps) and its smooth law."""
    robot, path = Robot.default(), Path.stadium(half_length=0.03, radius=0.03)
    report = SmoothReport()
    law = smooth_optimal_law(path, robot, RL, -40.0, 40.0, rate_max=8000.0, unload_rate=1000.0,
                             jerk_max=2000.0, reserve=0.05, grid=120, report=report)
    return robot, path, law, report


def test_the_smooth_law_keeps_signs_and_limits_at_every_sample(short):
    robot, path, law, report = short
    ref = path.sample(law, PERIOD)
    dyn = path_dynamics(robot, path, ref.s)
    b = dyn.force(ref.s_ddot, ref.s_dot)
    lo, hi = boxes(RL, -40.0, 40.0, 4)
    for k in range(0, len(ref.t), 5):
        res = linprog(np.zeros(4), A_eq=dyn.B[k], b_eq=b[k], bounds=list(zip(lo, hi)),
                      method="highs")
        assert res.status == 0, f"t = {ref.t[k]:.3f} s: no distribution in the boxes"
    c = check_law(path, law, robot, RL, -40.0, 40.0)
    assert c.feasible and c.min_slack_nm > 0.5  # the 5 % reserve (about 1 N m) is kept
    assert report.iterations >= 2 and report.converged
    assert 0.0 < report.solver_s <= report.total_s


def test_a_distribution_within_the_rate_bounds_exists_along_the_law(short):
    """One LP over every sample: u_k in the boxes with B u_k = b_k, |u_{k+1} - u_k| <= rate *
    period and s_i (u_{k+1} - u_k) >= -unload * period for the drives with a sign. The bounds
    hold within 25 % per period (the knots of the grid are not the samples)."""
    robot, path, law, _ = short
    ref = path.sample(law, PERIOD)
    dyn = path_dynamics(robot, path, ref.s)
    b = dyn.force(ref.s_ddot, ref.s_dot)
    K, n = len(ref.t), 4
    lo, hi = boxes(RL, -40.0, 40.0, n)
    rate, unload = 1.25 * 8000.0 * PERIOD, 1.25 * 1000.0 * PERIOD
    eq_r, eq_c, eq_v = [], [], []
    for k in range(K):
        for j in range(3):
            for i in range(n):
                eq_r.append(3 * k + j), eq_c.append(n * k + i), eq_v.append(dyn.B[k, j, i])
    A_eq = coo_matrix((eq_v, (eq_r, eq_c)), shape=(3 * K, n * K))
    rows, cols, vals, rhs = [], [], [], []
    r = 0
    for k in range(K - 1):
        for i in range(n):
            for sign, bound in ((1.0, rate), (-1.0, rate), (-np.sign(RL[i]), unload)):
                rows += [r, r]
                cols += [n * (k + 1) + i, n * k + i]
                vals += [sign, -sign]
                rhs.append(bound)
                r += 1
    A_ub = coo_matrix((vals, (rows, cols)), shape=(r, n * K))
    res = linprog(np.zeros(n * K), A_ub=A_ub, b_ub=rhs, A_eq=A_eq, b_eq=b.ravel(),
                  bounds=list(zip(np.tile(lo, K), np.tile(hi, K))), method="highs")
    assert res.status == 0, res.message


def test_the_smooth_law_is_slower_than_the_time_optimal_one(short):
    robot, path, law, _ = short
    bang = fastest_law(path, robot, RL, -40.0, 40.0, reserve=0.05, grid=120)
    t_smooth, t_bang = path.duration(law), path.duration(bang)
    assert t_bang < t_smooth < 2.0 * t_bang


@pytest.mark.slow
def test_looser_bounds_give_a_law_no_slower(short):
    robot, path, law, _ = short
    looser = smooth_optimal_law(path, robot, RL, -40.0, 40.0, rate_max=16000.0,
                                unload_rate=2000.0, jerk_max=4000.0, reserve=0.05, grid=120)
    assert path.duration(looser) <= path.duration(law) + 1e-3


def test_bad_bounds_are_named():
    robot, path = Robot.default(), Path.stadium(half_length=0.03, radius=0.03)
    with pytest.raises(ArgumentError, match="rate_max"):
        smooth_optimal_law(path, robot, RL, -40.0, 40.0, rate_max=-1.0)
    with pytest.raises(ArgumentError, match="jerk_max"):
        smooth_optimal_law(path, robot, RL, -40.0, 40.0, jerk_max=0.0)
    with pytest.raises(ArgumentError, match="unload_rate"):
        smooth_optimal_law(path, robot, RL, -40.0, 40.0, unload_rate=float("inf"))


def _gear_torque(rate, k=2.0e4, jm=0.01, zeta=0.0, start=10.0, margin=1.0, dt=1e-5):
    """The transmitted torque of a motor inertia on a gear spring (link locked, teeth in
    contact, ``J_m twist'' = u - k twist - c twist'``): the command ramps from ``start`` down to
    ``margin`` at ``rate`` and holds; exact steps of the linear system (matrix exponential,
    first-order hold of the command)."""
    c = 2.0 * zeta * np.sqrt(k * jm)
    t_ramp = (start - margin) / rate
    t = np.arange(0.0, t_ramp + 0.012, dt)
    u = start - rate * np.minimum(t, t_ramp)
    # augmented state [twist, twist rate, u, u'] with u piecewise linear (u' held per step)
    A = np.array([[0.0, 1.0, 0.0, 0.0], [-k / jm, -c / jm, 1.0 / jm, 0.0],
                  [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]])
    Phi = expm(A * dt)
    x = np.array([start / k, 0.0])
    out = np.empty(t.size)
    for j in range(t.size):
        out[j] = k * x[0] + c * x[1]
        if j + 1 < t.size:
            du = (u[j + 1] - u[j]) / dt
            x = (Phi @ np.array([x[0], x[1], u[j], du]))[:2]
    return out


def test_the_engagement_rule_keeps_the_transmitted_torque_on_its_flank():
    rho = engaged_unload_rate(2.0e4, 0.01, [-1.0, 1.0, 0.0, 2.0])
    assert rho == pytest.approx([707.107, 707.107, 0.0, 1414.21], rel=1e-5)
    w0 = np.sqrt(2.0e4 / 0.01)
    # any ramp length at the rule: the gear torque touches zero at most (the worst ramp lasts
    # half a period of the gear mode), undamped; below the rule it stays on its flank
    for t_ramp in (np.pi / w0, 0.37 * np.pi / w0, 1.6 * np.pi / w0, 0.02):
        start = 1.0 + rho[0] * t_ramp
        assert _gear_torque(0.98 * rho[0], start=start).min() > 0.0
        assert _gear_torque(rho[0], start=start).min() > -1e-3
    # faster unloading takes the teeth off the flank (the spring would pull): the worst ramp
    worst = 1.0 + 1.5 * rho[0] * np.pi / w0
    assert _gear_torque(1.5 * rho[0], start=worst).min() < -0.4
    # damping only helps
    assert (_gear_torque(1.5 * rho[0], start=worst, zeta=0.1).min()
            > _gear_torque(1.5 * rho[0], start=worst).min())
    with pytest.raises(ArgumentError, match="stiffness"):
        engaged_unload_rate(0.0, 0.01, 1.0)


@pytest.mark.slow
def test_the_reserve_search_result_holds_in_closed_loop(tmp_path):
    from antibacklash.scenario import load_scenario
    from antibacklash.studies.plan import (
        RESERVE_TOL,
        closed_loop_check,
        reserve_search,
        smooth_limits,
    )

    scen = tmp_path / "s.toml"
    scen.write_text('lb = -40.0\nub = 40.0\nrl = [-1.0, 1.0, -1.0, 1.0]\n[path]\ntype = "stadium"\nhalf_length = 0.03\n'
                    'radius = 0.03\n[[runs]]\ntype = "idc"\nantibacklash = "optimal"\n')
    scenario = load_scenario(scen)
    limits = smooth_limits(scenario)
    ref = scenario.reference

    def make(r):
        return smooth_optimal_law(ref.path, scenario.robot, scenario.bounds, reserve=r,
                                  grid=100, **limits)

    found, law, closed, trials = reserve_search(scenario, make)
    assert closed["ok"] and closed["runs"]
    again = closed_loop_check(scenario, law)  # a fresh run of the found law
    assert again["ok"] and again["runs"][0]["infeasible_steps"] == 0
    assert not any(again["runs"][0]["sign_changes"])
    if found >= RESERVE_TOL:  # a reserve just below the found one fails
        below = [t for t in trials if t["reserve"] < found]
        assert below and not max(below, key=lambda t: t["reserve"])["ok"]
        assert found - max(t["reserve"] for t in below) <= RESERVE_TOL + 1e-9


def test_the_stewart_smooth_law_is_its_last_feasible_iterate():
    """The eight-leg Stewart platform (forces of +-600 N, B of 6 x 8): the convex programme in
    torques scaled to their boxes is solved (the unscaled one stalled in Clarabel, "insufficient
    progress", or not, from one process to the next) and the law is the last SCP iterate (not
    the start, which ignores the unloading bound)."""
    import tomllib

    from antibacklash.scenario import scenario_from_dict
    from antibacklash.studies.plan import smooth_limits

    examples = Path_examples()
    with open(examples / "scenario_stewart.toml", "rb") as f:
        doc = tomllib.load(f)
    doc.pop("rl_margin")  # its best sign pattern times 20 N, given (the search takes a minute)
    doc["rl"] = [20.0, 20.0, -20.0, -20.0, 20.0, 20.0, -20.0, -20.0]
    scenario = scenario_from_dict(doc, base_dir=examples)
    ref = scenario.reference
    limits = smooth_limits(scenario)

    report = SmoothReport()
    law = smooth_optimal_law(ref.path, scenario.robot, scenario.bounds, reserve=0.05,
                             grid=40, period=float(ref.period), report=report, **limits)
    assert report.iterations >= 1 and report.durations
    # the law is the SCP solution: its duration is the last accepted iterate's (the tabulation
    # into half-period phases moves it by up to 10 % on this coarse grid), not the start's
    assert ref.path.duration(law) == pytest.approx(min(report.durations), rel=0.1)
    # no faster than the time-optimal law without rate bounds (0.379 s on the 300-point grid),
    # far from the slow constant-speed start (about 9 s)
    assert 0.37 < ref.path.duration(law) < 1.5


def Path_examples():
    from pathlib import Path as _P

    return _P(__file__).resolve().parents[1] / "examples"
