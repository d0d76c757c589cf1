"""The method comparison on the backlash plant (studies/methods.py, reporting/methods_writer.py)."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from antibacklash.allocation.rule import boxes
from antibacklash.control import default_rl
from antibacklash.reporting.figures import method_comparison_figure, sensing_figure
from antibacklash.reporting.methods_writer import run_method_comparison
from antibacklash.scenario import load_scenario
from antibacklash.studies.methods import (
    checks,
    compare_methods,
    feedforward,
    increments,
    smoothest_d2u,
)


@pytest.fixture(scope="module")
def short():
    sc = load_scenario(None)
    return replace(sc, reference=sc.reference[:250])


def test_increments_are_the_first_and_second_differences():
    u = np.array([[0.0, 0.0], [1.0, 0.0], [3.0, -1.0], [3.0, -1.0]])
    du, d2u, rms = increments(u)
    assert du == 2.0 and d2u == 2.0  # steps 1, 2, 0 of drive 1; second differences 1, -2
    assert rms == pytest.approx(np.sqrt(np.mean(np.diff(u, 2, axis=0) ** 2)))


@pytest.mark.slow
def test_rows_cover_the_grid_and_none_is_simulated_once_per_margin(short):
    rows = compare_methods(short, (3.0,), (0.5, 1.0), controllers=["IDC soft"],
                           methods=["none", "rate-qp"], sensings=["platform", "motor + flank"])
    assert len(rows) == 2 * 2 * 2
    none = [r for r in rows if r["method"] == "none" and r["sensing"] == "platform"]
    assert [r["margin_nm"] for r in none] == [0.5, 1.0]
    assert none[0]["max_error_xy_mm"] == none[1]["max_error_xy_mm"]  # rl does not change min-norm
    held = [r for r in rows if r["method"] == "rate-qp"]
    assert all(r["infeasible_steps"] == 0 and not r["partial"] for r in held)
    assert all(r["min_margin_nm"] >= -1e-9 for r in held)  # slack beyond the margin
    ck = checks(rows, feedforward(short, (0.5, 1.0), ["optimal", "rate-qp"]))
    assert {c["method"] for c in ck["sensing"]} == {"none", "rate-qp"}
    fig = method_comparison_figure(rows)
    assert len(fig.axes) == 2
    fig2 = sensing_figure(rows)
    assert len([a for a in fig2.axes if a.get_visible()]) == 2
    fig3 = sensing_figure(rows, methods=["rate-qp"])
    assert [a.get_title() for a in fig3.axes if a.get_visible()] == ["IDC soft rate-qp"]


def test_feedforward_measures_each_method_along_the_path(short):
    ff = feedforward(short, (1.0,), ["none", "optimal", "rate-qp", "barrier"])
    by = {f["method"]: f for f in ff}
    assert by["none"]["max_d2u_null_nm"] == 0.0  # min-norm has no null-space part
    for m in ("optimal", "rate-qp", "barrier"):
        assert by[m]["min_slack_nm"] >= -1e-9  # every sign kept with its margin
        assert by[m]["energy_u2"] >= by["none"]["energy_u2"]
    assert by["barrier"]["min_slack_nm"] > 0.0  # strictly inside


def test_no_method_is_smoother_than_the_linear_programs_bound(short):
    """The least max |delta^2 u| over every distribution that keeps the signs (HiGHS over the
    whole path) is attained by torques that meet B u = b and the boxes, and no method's
    feed-forward beats it."""
    margin = 1.0
    bound, u = smoothest_d2u(short, margin)
    lo, hi = boxes(default_rl(short.robot, margin), short.lb, short.ub, short.robot.n)
    for k in range(len(u)):
        f, B = short.robot.dynamics(short.reference.pose[k], short.reference.velocity[k])
        np.testing.assert_allclose(B @ u[k], short.reference.acceleration[k] + f, atol=1e-6)
    assert (u >= lo - 1e-7).all() and (u <= hi + 1e-7).all()
    assert increments(u)[1] == pytest.approx(bound, rel=1e-6, abs=1e-9)
    assert bound > 0.1  # the path's acceleration steps force a step of the torques
    null_bound, _ = smoothest_d2u(short, margin, null_space=True)
    for f in feedforward(short, (margin,), ["optimal", "rate-qp", "barrier"]):
        assert f["max_d2u_nm"] >= bound - 1e-6, f["method"]
        assert f["max_d2u_null_nm"] >= null_bound - 1e-6, f["method"]


@pytest.mark.slow
def test_the_command_writes_its_folder(tmp_path, short):
    """run_method_comparison writes summary.json, summary.md and the figures it lists."""
    out = tmp_path / "cmp"
    doc = run_method_comparison(short, out, [3.0], [1.0], log=lambda _t: None,
                                controllers=["IDC soft"], methods=["optimal", "rate-qp"],
                                sensings=["platform", "motor"])
    listed = json.loads((out / "manifest.json").read_text())["files"]
    assert {"summary.json", "summary.md", "methods_platform.png", "methods_motor.png",
            "sensing.png"} <= set(listed)
    assert len(doc["runs"]) == 4
    assert "## Continuity" in (out / "summary.md").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("arg", ["-1", "x", "0"])
def test_a_bad_margin_is_a_usage_error(arg, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "antibacklash.cli", "backlash",
                           "--compare-methods", f"--margin={arg}", "--out", str(tmp_path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "--margin" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.slow
@pytest.mark.parametrize("method", ["rate-qp + unload rate", "barrier + unload rate", "rate-qp",
                                    "barrier"])
def test_the_studys_smc_keeps_every_flank_with_a_margin_below_1_nm(short, method):
    """The path's first acceleration step (about 22 N m in one period) sets the 225 Hz
    motor-gear mode ringing. The study's SMC gains (Lambda = P = 25/s) leave that mode its
    damping, so the transmitted torque of a drive held at its bound keeps its sign with 0.5 and
    1 N m margins, at 1' (the play a gear lifted off its flank crosses soonest) and at 20'; the
    drive energy stays within 1.1x of optimal + unload rate."""
    rows = compare_methods(short, (1.0, 20.0), (0.5, 1.0), controllers=["SMC"],
                           methods=["optimal + unload rate", method], sensings=["platform"])
    ref = {(r["play_arcmin"], r["margin_nm"]): r for r in rows
           if r["method"] == "optimal + unload rate"}
    for r in rows:
        assert not r["partial"] and r["infeasible_steps"] == 0
        assert r["gap_crossings"] == 0, (r["method"], r["play_arcmin"], r["margin_nm"])
        assert r["min_margin_nm"] >= -1e-9
        assert r["energy_u2"] <= 1.1 * ref[(r["play_arcmin"], r["margin_nm"])]["energy_u2"]
        assert r["max_error_xy_mm"] < 0.01  # IDC: 0.015 mm


def test_the_margin_curves_sum_the_crossings_and_take_the_largest_error_over_the_plays():
    """The comparison figure draws what margin_curves computes: per margin, the crossings summed
    over the plays and the largest error over them; a margin with one partial run is partial."""
    from antibacklash.studies.methods import margin_curves

    def r(play, margin, crossings, error, partial=False, sensing="platform"):
        return {"controller": "IDC", "method": "optimal", "sensing": sensing,
                "play_arcmin": play, "margin_nm": margin, "gap_crossings": crossings,
                "max_error_xy_mm": error, "partial": partial}

    rows = [r(1.0, 1.0, 2, 0.1), r(5.0, 1.0, 3, 0.4, True), r(1.0, 0.5, 0, 0.2),
            r(5.0, 0.5, 1, 0.05), r(1.0, 0.5, 7, 9.0, sensing="motor")]
    c = margin_curves(rows)[("IDC", "optimal")]
    assert c["margins"] == [0.5, 1.0]
    assert c["crossings"] == [1, 5]
    assert c["max_error_xy_mm"] == [0.2, 0.4]
    assert c["partial"] == [False, True]
    assert margin_curves(rows, "motor")[("IDC", "optimal")]["crossings"] == [7]
