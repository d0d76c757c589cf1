"""Backlash-free motion within the motors' limits (docs/design.md, section 12): the feasible
platform forces against an independent LP, the check of a law, the time-optimal law through
toppra and its independent check at every sample, the plan command."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.optimize import linprog

from antibacklash import Robot
from antibacklash.allocation import boxes
from antibacklash.cli import main
from antibacklash.errors import ArgumentError, PathConfigError
from antibacklash.scenario import load_scenario
from antibacklash.timing import check_law, fastest_law, feasible_forces
from antibacklash.timing.along import path_dynamics
from antibacklash.trajectory import Path, Tabulated, trapezoidal

RL = np.array([-1.0, 1.0, -1.0, 1.0])


def _lp_feasible(B, b, lo, hi) -> bool:
    res = linprog(np.zeros(B.shape[1]), A_eq=B, b_eq=b, bounds=list(zip(lo, hi)), method="highs")
    return res.status == 0


@pytest.mark.parametrize("legs", [3, 4, 5, 6])
def test_feasible_forces_match_an_lp_inside_and_outside(legs):
    robot = _robot(legs)
    rng = np.random.default_rng(legs)
    rl = np.sign(rng.normal(size=legs)) * (legs > 3)
    checked = {True: 0, False: 0}
    for _ in range(60):
        pose = rng.uniform(-1, 1, 3) * [0.08, 0.05, 0.1]
        F, g = feasible_forces(robot, pose, rl, -30.0, 30.0)
        _, B = robot.dynamics(pose, np.zeros(3))
        lo, hi = boxes(rl, -30.0, 30.0, legs)
        for scale in (5.0, 40.0):
            b = rng.normal(scale=scale, size=3)
            inside = bool(np.all(F @ b <= g + 1e-9 * max(1.0, np.abs(g).max())))
            assert inside == _lp_feasible(B, b, lo, hi)
            checked[inside] += 1
    assert checked[True] > 10 and checked[False] > 10  # both sides were tried


def _robot(legs: int) -> Robot:
    d = Robot.default().to_dict()
    if legs == 3:
        d["legs"] = d["legs"][:3]
    for k in range(4, legs):
        extra = dict(d["legs"][0])
        angle = 2 * np.pi * (k + 0.5) / legs
        extra.update(base=[0.7 * np.cos(angle), 0.7 * np.sin(angle)],
                     anchor=[0.08 * np.cos(angle), 0.08 * np.sin(angle)])
        d["legs"].append(extra)
    return Robot.from_dict(d)


def test_feasible_forces_need_finite_limits(robot):
    with pytest.raises(ArgumentError, match="drive 1 needs finite torque limits"):
        feasible_forces(robot, np.zeros(3), RL, None, 40.0)


@pytest.mark.slow
def test_the_default_law_checks_feasible_and_can_run_faster(robot):
    c = check_law(Path.stadium(), trapezoidal(0.5, 5.0), robot, RL, -40.0, 40.0)
    assert c.feasible and c.min_slack_nm > 0 and c.max_scale > 1.0
    slow = check_law(Path.stadium(), trapezoidal(0.5 * 3, 5.0 * 9), robot, RL, -40.0, 40.0)
    assert not slow.feasible and slow.first_infeasible_time is not None
    assert 1 <= slow.drive <= 4 and slow.missing_nm > 0


@pytest.fixture(scope="module")
def optimal(robot):
    return fastest_law(Path.stadium(), robot, RL, -40.0, 40.0, reserve=0.05)


@pytest.mark.slow
def test_fastest_law_is_faster_and_feasible_at_every_sample_by_an_independent_lp(robot, optimal):
    path = Path.stadium()
    assert isinstance(optimal, Tabulated)
    assert path.duration(optimal) < path.duration(trapezoidal(0.5, 5.0))
    ref = path.sample(optimal, 1e-3)
    dyn = path_dynamics(robot, path, ref.s)
    b = dyn.force(ref.s_ddot, ref.s_dot)
    np.testing.assert_allclose(b, ref.acceleration + np.array(
        [robot.dynamics(p, v)[0] for p, v in zip(ref.pose, ref.velocity)]), atol=1e-6)
    lo, hi = boxes(RL, -40.0, 40.0, 4)
    for k in range(len(ref.t)):
        assert _lp_feasible(dyn.B[k], b[k], lo, hi), ref.t[k]


def test_the_sign_requirement_costs_time(robot, optimal):
    box = fastest_law(Path.stadium(), robot, np.zeros(4), -40.0, 40.0, reserve=0.05)
    assert Path.stadium().duration(box) < Path.stadium().duration(optimal)


def test_no_null_space_means_the_sign_requirement_is_infeasible():
    from antibacklash.errors import InfeasibleAllocationError

    robot = _robot(3)
    with pytest.raises(InfeasibleAllocationError, match="at s = "):
        fastest_law(Path.stadium(), robot, np.array([-1.0, 1.0, -1.0]) * 5.0, -6.0, 6.0)


@pytest.mark.slow
def test_plan_writes_laws_and_runnable_scenarios(tmp_path):
    scen = tmp_path / "s.toml"
    scen.write_text("lb = -40.0\nub = 40.0\n")
    out = tmp_path / "plan"
    assert main(["plan", str(scen), "--out", str(out)]) == 0
    doc = json.loads((out / "plan.json").read_text())
    by = {e["name"]: e for e in doc["laws"]}
    assert set(by) == {"scenario", "scaled", "jerk-limited", "time-optimal", "time-optimal-box",
                       "time-optimal-smooth"}
    smooth = by["time-optimal-smooth"]
    assert smooth["feasible"] and smooth["reserve"] == 0.05
    assert by["time-optimal"]["duration_s"] < smooth["duration_s"] < by["jerk-limited"][
        "duration_s"]
    assert {r["antibacklash"] for r in smooth["closed_loop"]["runs"]} == {"optimal"}
    fast = load_scenario(out / "planned-fast-smooth.toml")  # the default runs, the smooth law
    assert fast.reference.t[-1] == pytest.approx(smooth["duration_s"], abs=2e-3)
    assert len(fast.runs) == 10 and (out / "smooth_law.png").stat().st_size > 0
    assert by["time-optimal-box"]["duration_s"] <= by["time-optimal"]["duration_s"]
    assert by["time-optimal"]["duration_s"] < by["scenario"]["duration_s"]
    for name in ("scenario", "jerk-limited", "time-optimal", "time-optimal-box"):
        assert by[name]["feasible"], name
    sc = load_scenario(out / "planned.toml")
    assert isinstance(sc.reference.law, Tabulated)
    assert sc.reference.t[-1] == pytest.approx(by["time-optimal"]["duration_s"], abs=2e-3)
    assert load_scenario(out / "planned-smooth.toml").reference.t[-1] == pytest.approx(
        by["jerk-limited"]["duration_s"], abs=2e-3)
    for name in ("phase_plane.png", "planned_torques.png"):
        assert (out / name).stat().st_size > 0


def test_plan_reserve_must_be_a_fraction_or_auto(tmp_path, capsys):
    assert main(["plan", "--reserve", "often", "--out", str(tmp_path)]) == 2
    assert "'auto'" in capsys.readouterr().err


def test_plan_options_come_from_the_scenario_and_the_flags_override_them(tmp_path, capsys,
                                                                         monkeypatch):
    import antibacklash.studies.plan as study
    from antibacklash.errors import ArgumentError

    calls = []

    def planned(scenario, **options):  # the options plan() is given, then stop
        calls.append(study.plan_options(scenario, reserve=options["reserve"],
                                        rate=options["rate"], jerk=options["jerk"],
                                        unload_rate=options["unload_rate"]))
        raise ArgumentError("stop here")

    monkeypatch.setattr(study, "plan", planned)
    scen = tmp_path / "s.toml"
    head = ("lb = -40.0\nub = 40.0\nrl = [-1.0, 1.0, -1.0, 1.0]\n"
            '[path]\ntype = "stadium"\nhalf_length = 0.01\nradius = 0.01\n')
    scen.write_text(head + '[plan]\nreserve = "auto"\nrate = 1.0e4\njerk = 5000.0\n')
    out = str(tmp_path / "out")
    assert main(["plan", str(scen), "--out", out]) == 2
    assert main(["plan", str(scen), "--reserve", "0.2", "--jerk", "3000", "--out", out]) == 2
    assert main(["plan", str(scen), "--lb", "-30", "--unload-rate", "500", "--out", out]) == 2
    file, flags, limits = calls
    assert (file.reserve, file.rate, file.jerk, file.unload_rate) == ("auto", 1e4, 5000.0, None)
    assert (flags.reserve, flags.rate, flags.jerk) == (0.2, 1e4, 3000.0)
    assert (limits.reserve, limits.unload_rate) == ("auto", 500.0)
    capsys.readouterr()
    scen.write_text(head + "[plan]\nreserve = 1.5\n")
    assert main(["plan", str(scen), "--out", out]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "s.toml: plan.reserve: expected a fraction in [0, 1)" in err


def test_plan_needs_finite_limits(tmp_path, capsys):
    assert main(["plan", "--out", str(tmp_path)]) == 2
    assert "finite torque limits" in capsys.readouterr().err


def test_a_tabulated_law_belongs_to_its_path():
    law = Tabulated([([1.0], [0.2], 0.1)])
    with pytest.raises(PathConfigError, match="belongs to another path"):
        Path.stadium().sample(law, 1e-3)


def test_fastest_law_holds_on_sections_of_one_length(robot):
    """Out along +x, stop, up along +y, the same length: the two sections' tables differ, and the
    sampled law (each section its own table) keeps the sign requirement and the limits."""
    from antibacklash.trajectory import Line

    path = Path([Line((-0.05, -0.05), (0.05, -0.05)), Line((0.05, -0.05), (0.05, 0.05))],
                stops=[1])
    law = fastest_law(path, robot, RL, -40.0, 40.0, reserve=0.05, grid=60)
    first, second = (p.duration for p in law.sections)
    assert abs(first - second) > 0.01
    assert path.duration(law) == pytest.approx(first + second)
    check = check_law(path, law, robot, RL, -40.0, 40.0, period=4e-3, planned=0.05)
    assert check.feasible, check
    # the margin against the boxes it was planned in: the same as checking within those boxes
    inner = check_law(path, law, robot, RL, -40.0, 40.0, period=4e-3, reserve=0.05)
    assert check.planned_slack_nm == pytest.approx(inner.min_slack_nm, abs=1e-9)
    assert check.min_slack_nm > check.planned_slack_nm


def test_fastest_law_holds_its_boxes_across_the_junctions_of_segments(robot):
    """The stadium's lines and arcs meet with a jump of curvature: on a coarse grid (15 mm) the
    law sampled finely next to every junction keeps the forces in the zonotope of the boxes it
    was planned in (a junction is a grid point with the rows of both sides; inside an interval
    the constant ``s''`` would meet the other side's curvature, missing by 4.7 N here)."""
    from antibacklash.timing.forces import drive_boxes, zonotope

    path = Path.stadium()
    law = fastest_law(path, robot, RL, -40.0, 40.0, reserve=0.05, grid=60)
    ref = path.sample(law, 2e-4)
    near = np.min(np.abs(ref.s[:, None] - path.boundaries[None, 1:-1]), axis=1) < 0.01
    dyn = path_dynamics(robot, path, ref.s[near])
    b = dyn.force(ref.s_ddot[near], ref.s_dot[near])
    lo, hi = drive_boxes(4, RL, -40.0, 40.0, reserve=0.05)
    assert near.sum() > 100
    for k in range(int(near.sum())):
        F, h = zonotope(dyn.B[k], lo, hi)
        assert np.max(F @ b[k] - h) < 0.01, dyn.s[k]


@pytest.mark.slow
@pytest.mark.parametrize("legs", [5, 6])
def test_fastest_law_for_more_redundant_robots(legs):
    robot = _robot(legs)
    rl = np.array([-1.0, 1.0, -1.0, 1.0] + [1.0] * (legs - 4))
    law = fastest_law(Path.stadium(), robot, rl, -40.0, 40.0, reserve=0.05)
    check = check_law(Path.stadium(), law, robot, rl, -40.0, 40.0)
    assert check.feasible and Path.stadium().duration(law) < 1.906


def test_degenerate_generators_still_give_the_exact_set():
    """Parallel columns (two drives acting alike) and a point box span no facet."""
    from antibacklash.timing import zonotope

    B = np.array([[1.0, 2.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    lo, hi = np.array([-1.0, -1.0, 0.5, -2.0]), np.array([1.0, 1.0, 0.5, 2.0])
    F, h = zonotope(B, lo, hi)
    rng = np.random.default_rng(7)
    inside = 0
    for _ in range(300):
        b = rng.uniform(-4, 4, 3)
        if rng.random() < 0.5:
            b[1] = 0.5  # in the plane of the flat zonogon (drive 3's point box)
        ok = bool(np.all(F @ b <= h + 1e-9))
        assert ok == _lp_feasible(B, b, lo, hi), b
        inside += ok
    assert inside > 20
    # and a rank-3 set with a pair of parallel columns
    B3 = np.array([[1.0, 2.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    lo3, hi3 = np.array([-1.0, -1.0, -1.0, -2.0]), np.array([1.0, 1.0, 0.5, 2.0])
    F3, h3 = zonotope(B3, lo3, hi3)
    for _ in range(300):
        b = rng.uniform(-4, 4, 3)
        assert bool(np.all(F3 @ b <= h3 + 1e-9)) == _lp_feasible(B3, b, lo3, hi3), b


def test_the_timing_functions_take_drive_bounds(robot):
    """A DriveBounds where rl, lb, ub were: the same zonotope, check and curve."""
    from antibacklash.allocation import DriveBounds
    from antibacklash.timing import drive_boxes, max_speed

    bounds = DriveBounds(RL, -40.0, 40.0)
    pose = np.array([0.01, -0.02, 0.05])
    for a, b in zip(feasible_forces(robot, pose, bounds, reserve=0.1),
                    feasible_forces(robot, pose, RL, -40.0, 40.0, reserve=0.1)):
        assert np.array_equal(a, b)
    for a, b in zip(drive_boxes(bounds, reserve=0.1), drive_boxes(4, RL, -40.0, 40.0, 0.1)):
        assert np.array_equal(a, b)
    law = trapezoidal(0.5, 5.0)
    path = Path.stadium()
    assert check_law(path, law, robot, bounds, period=4e-3) == check_law(
        path, law, robot, RL, -40.0, 40.0, 4e-3)
    s = np.linspace(0.0, path.length, 7)
    assert np.array_equal(max_speed(path, robot, bounds, s=s),
                          max_speed(path, robot, RL, -40.0, 40.0, s))
    with pytest.raises(ArgumentError, match="not both"):
        feasible_forces(robot, pose, bounds, -40.0)
