"""Any n-RRR robot: the compiled distribution for every n, sign patterns along a path, the
default requirement, the claims by redundancy and the paper's section-3 case (no redundancy)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

from antibacklash import Robot
from antibacklash.allocation import feed_forward, sign_patterns
from antibacklash.cli import main
from antibacklash.control import GPC, IDC, default_rl
from antibacklash.errors import ConfigError
from antibacklash.scenario import load_scenario, scenario_from_dict
from antibacklash.studies.paper import claims
from antibacklash.trajectory import default_reference

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_symmetric_four_legs_is_the_default_robot():
    a, b = Robot.symmetric(4).packed(), Robot.default().packed()
    np.testing.assert_allclose(a[0], b[0], atol=1e-15)
    np.testing.assert_allclose(a[1], b[1], atol=1e-15)
    with pytest.raises(ValueError, match="legs >= 3"):
        Robot.symmetric(2)


def _lp_feasible(B, b, rl) -> bool:
    """An independent feasibility test: some u with B u = b and s_i u_i >= r_i (HiGHS)."""
    n = B.shape[1]
    s = np.sign(rl)
    res = linprog(np.zeros(n), A_ub=-np.diag(s), b_ub=-np.abs(rl), A_eq=B, b_eq=b,
                  bounds=[(None, None)] * n, method="highs")
    return res.status == 0


@pytest.mark.slow
@pytest.mark.parametrize("n", [4, 5])
def test_sign_patterns_agree_with_an_independent_lp_sample_by_sample(n):
    robot = Robot.symmetric(n)
    ref = default_reference()[::40]
    Bs, bs = feed_forward(robot, ref)
    ranked = sign_patterns(robot, ref, 1.0)
    assert ranked[0].feasible
    for p in ranked:
        count = sum(_lp_feasible(Bs[k], bs[k], p.rl) for k in range(len(ref.t)))
        assert count == p.feasible_samples, p.pattern
        if not p.feasible:
            t, drive = p.first_infeasible
            k = int(np.flatnonzero(np.isclose(ref.t, t))[0])
            assert not _lp_feasible(Bs[k], bs[k], p.rl) and 1 <= drive <= n
    energies = [p.energy for p in ranked if p.feasible]
    assert energies == sorted(energies)


def test_on_the_default_path_the_best_pattern_is_the_home_null_space_pattern():
    robot = Robot.default()
    best = sign_patterns(robot, default_reference(), 1.0)[0]
    np.testing.assert_array_equal(best.rl, [-1.0, 1.0, -1.0, 1.0])
    np.testing.assert_array_equal(best.rl, default_rl(robot))
    np.testing.assert_array_equal(load_scenario().rl, [-1.0, 1.0, -1.0, 1.0])
    assert best.ratio > 1.0 and best.min_slack == 0.0  # the optimal torque touches its bound


def test_the_five_legged_scenario_keeps_every_sign_with_its_default_pattern():
    scen = load_scenario(EXAMPLES / "scenario_5rrr.toml")
    assert scen.robot.n == 5 and not any(r["antibacklash"].startswith("paper") for r in scen.runs)
    np.testing.assert_array_equal(scen.rl, sign_patterns(scen.robot, scen.reference)[0].rl)
    m = scen.simulate({"type": "idc", "antibacklash": "optimal"}).metrics()
    assert m["infeasible_steps"] == 0 and not any(m["sign_changes"])
    assert m["min_margin_nm"] >= -1e-9


def test_a_controller_without_rl_on_a_robot_with_more_redundancy_takes_the_home_pattern():
    robot = Robot.symmetric(6)
    ctl = IDC(robot, antibacklash="optimal")
    assert ctl.rl.shape == (6,) and np.all(np.abs(ctl.rl) == 1.0)
    f, B = robot.dynamics(np.zeros(3), np.zeros(3))
    assert _lp_feasible(B, f, ctl.rl)


def test_a_robot_without_redundancy_needs_rl_only_where_it_is_used():
    robot = Robot.symmetric(3)
    assert not IDC(robot).rl.any()  # "none": nothing to choose and nothing required
    with pytest.raises(ConfigError, match=r"no redundant drive.*sign_patterns"):
        GPC(robot, antibacklash="qp")


def test_the_compiled_distribution_serves_every_number_of_legs():
    from antibacklash.allocation import _fast, distribute
    for n in range(3, 9):
        robot = Robot.symmetric(n)
        f, B = robot.dynamics(np.array([0.05, 0.02, 0.1]), np.array([0.1, -0.2, 0.3]))
        rl = np.where(np.arange(n) % 2, 1.0, -1.0)
        got = _fast.solve(B, f, rl, np.full(n, -math.inf), np.full(n, math.inf), _fast.OPTIMAL)
        assert got[1], n  # the compiled basis applies
        a = distribute(B, f, rl)
        np.testing.assert_allclose(B @ a.u, f, atol=1e-9 * np.abs(f).max())


def _section3(margin=0.5):
    doc = {"robot": str(EXAMPLES / "robots" / "3-RRR.toml"), "rl_margin": margin,
           "path": {"type": "stadium", "half_length": 0.05, "radius": 0.05},
           "law": {"type": "smooth", "v_max": 0.4, "a_max": 4.0, "j_max": 100.0}}
    return scenario_from_dict(doc)


@pytest.mark.slow
def test_the_section_3_case_gpc_qp_keeps_every_sign_and_pays_in_tracking():
    scen = _section3()
    assert scen.robot.redundancy == 0
    assert [(r["type"], r["antibacklash"]) for r in scen.runs] == [
        ("idc", "none"), ("smc", "none"), ("gpc", "none"), ("gpc", "qp")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        runs = [scen.simulate(s).metrics() for s in scen.runs if s["type"] != "smc"]
    none, qp = runs[1], runs[2]
    assert any(none["sign_changes"]) and not any(qp["sign_changes"])
    assert qp["max_error_xy_mm"] > 10 * none["max_error_xy_mm"]
    doc = {"robot": scen.robot.to_dict(), "runs": runs}
    got = claims(doc)
    texts = [t for _, t in got["paper"]]
    assert all(ok for ok, _ in got["paper"]), texts
    assert any("section 3" in t and "GPC qp" in t for t in texts)
    assert not any("deficient-rank" in t or "rises severalfold" in t for t in texts)
    # the same runs on a robot said to be redundant: the redundant robot's claims appear
    doc4 = {"robot": Robot.default().to_dict(), "runs": runs}
    assert any("rises severalfold" in t for _, t in claims(doc4)["paper"])


def test_the_signs_command_lists_the_paper_pattern_first(tmp_path, capsys):
    assert main(["signs", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.startswith("| 1 |")]
    assert rows and "[-1, +1, -1, +1] | 1907 of 1907" in rows[0]
    assert (tmp_path / "signs.json").exists()
    assert main(["signs", "--margin", "0", "--out", str(tmp_path)]) == 2


@pytest.mark.slow
def test_robot_show_numbers_the_legs_from_one(tmp_path, capsys):
    assert main(["robot", "show", str(EXAMPLES / "robots" / "5-RRR.toml"), "--out",
                 str(tmp_path)]) == 0
    table = [line.split()[0] for line in capsys.readouterr().out.splitlines()[3:8]]
    assert table == ["1", "2", "3", "4", "5"]
