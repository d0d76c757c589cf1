"""The studies and their outputs on a robot of the interface that is not the n-RRR: the analytic
point mass on three prismatic legs (m = 2, tests/analytic_robots.py): the backlash study, the
methods comparison, the report, the animation, the workspace figure and the robot description."""

from __future__ import annotations

import json

import numpy as np
import pytest
from analytic_robots import PointMassRobot

from antibacklash.errors import ArgumentError
from antibacklash.reporting.animation import animate_result, leg_frames
from antibacklash.reporting.backlash_writer import run_backlash_study
from antibacklash.reporting.methods_writer import run_method_comparison
from antibacklash.reporting.report import write_report
from antibacklash.reporting.workspace import describe_robot, workspace_figure
from antibacklash.scenario import Scenario
from antibacklash.studies.workspace import robot_properties, workspace_map
from antibacklash.trajectory import Line, Path, trapezoidal


@pytest.fixture(scope="module")
def robot():
    return PointMassRobot.regular(3, drive_inertia=0.05)


@pytest.fixture(scope="module")
def scenario(robot):
    """A 10 mm line (0.09 s) after 50 ms of rest, IDC without and with antibacklash."""
    ref = Path([Line((0.0, -0.08), (0.01, -0.08))]).sample(trapezoidal(0.5, 5.0), 1e-3)
    return Scenario(robot=robot, reference=ref, rl=-2.0 * np.ones(3), settle=0.05,
                    runs=({"type": "idc", "antibacklash": "none"},
                          {"type": "idc", "antibacklash": "optimal", "unload_rate": 1000.0}),
                    given=frozenset({"runs", "settle"}))


def test_the_backlash_study_and_its_report_name_the_play_in_um(scenario, tmp_path):
    doc = run_backlash_study(scenario, tmp_path / "bl", plays=[5.0], log=lambda _: None)
    free, held = doc["runs"]
    assert free["play_um"] == held["play_um"] == 5.0 and "play_arcmin" not in held
    assert held["gap_crossings"] == [0, 0, 0] and sum(free["gap_crossings"]) > 0
    assert held["plant_parameters"]["play_um"] == [5.0] * 3
    md = (tmp_path / "bl" / "summary.md").read_text()
    assert "| play [um] |" in md and "arcmin" not in md and "N m" not in md
    assert {"deflection.png", "error_vs_play.png", "tracking_idc.png"} <= {
        p.name for p in (tmp_path / "bl").iterdir()}
    assert not (tmp_path / "bl" / "scenario.toml").exists()  # a robot built in code has no file
    html = write_report(tmp_path / "bl").read_text()
    assert "play [µm]" in html and "no drawing" in html


def test_the_methods_comparison_runs_on_prismatic_drives(scenario, tmp_path):
    doc = run_method_comparison(scenario, tmp_path / "mc", [5.0], [2.0], log=lambda _: None,
                                controllers=["IDC"], methods=["none", "optimal + unload rate"],
                                sensings=["platform"])
    rows = {r["method"]: r for r in doc["runs"]}
    assert rows["optimal + unload rate"]["gap_crossings"] == 0
    assert rows["none"]["gap_crossings"] > 0 and rows["none"]["play_um"] == 5.0
    summary = json.loads((tmp_path / "mc" / "summary.json").read_text())
    assert summary["robot"]["type"] == "point-mass"
    assert "Plays [5.0] um" in (tmp_path / "mc" / "summary.md").read_text()
    assert write_report(tmp_path / "mc").exists()


def test_animation_workspace_and_description_work_through_the_interface(robot, scenario,
                                                                         tmp_path):
    base, middle, end = leg_frames(robot, np.array([0.1, 0.0]))
    np.testing.assert_allclose(base, robot.anchors)
    np.testing.assert_allclose(end, np.tile([0.1, 0.0], (3, 1)))
    run = scenario.simulate(scenario.runs[1])
    gif = animate_result(robot, run, tmp_path / "run.gif", fps=20, dpi=30, progress=False)
    assert gif.stat().st_size > 0
    wm = workspace_map(robot, resolution=15)
    inside = wm.same_pattern[7, 7]  # the home pose: inside the anchors' triangle
    assert inside == 1.0 and np.isnan(wm.transmission).sum() < wm.transmission.size
    # the kinematic isotropy of three legs 120 degrees apart at the centre is 1
    assert robot_properties(robot).transmission == pytest.approx([1.0] * 3)
    text = describe_robot(robot)
    assert "prismatic, N" in text and "(kg, kg)" in text and "1 N):" in text
    fig = workspace_figure(robot, resolution=15)
    assert "workspace in x, y" in fig.get_suptitle()
    with pytest.raises(ArgumentError, match="no orientation psi"):
        workspace_map(robot, psi=0.1, resolution=5)
