"""The figures say what a reader would otherwise misread: a run drawn exactly over another is
named, one play is not a column of dots, small ranges get linear axes with plain labels, the
workspace's colour bar leaves the other panel alone and every joint is inside the axes."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from matplotlib.figure import Figure

from antibacklash import Robot
from antibacklash.reporting import figures
from antibacklash.reporting.workspace import workspace_figure
from antibacklash.scenario import load_scenario


@pytest.fixture(scope="module")
def idc_runs():
    """IDC none, optimal and paper over the first 0.3 s of the default experiment."""
    sc = load_scenario(None)
    sc = replace(sc, reference=sc.reference[:300])
    return [sc.simulate(spec) for spec in sc.runs[:3]]


def test_a_run_exactly_over_another_is_drawn_beneath_and_named(idc_runs):
    none, optimal, paper = idc_runs
    assert [r.info["antibacklash"] for r in idc_runs] == ["none", "optimal", "paper"]
    assert np.array_equal(optimal.u, paper.u)  # the repaired Steps 1-5 give the optimal torques
    fig = figures.tracking_figure(idc_runs, title="IDC")
    top = fig.axes[0]
    note = top.get_title(loc="left")
    assert "IDC, paper (wide pale line) lies on IDC, optimal, exactly" in note
    assert "optimal torques" in note and "IDC, none" not in note  # none differs in e_psi
    lines = {ln.get_label(): ln for ln in top.get_lines()}
    assert lines["IDC, paper"].get_linewidth() > 3 * lines["IDC, optimal"].get_linewidth()
    assert lines["IDC, paper"].get_zorder() < lines["IDC, optimal"].get_zorder()
    # two runs that differ draw as before, without a note
    assert figures.tracking_figure([none, optimal]).axes[0].get_title(loc="left") == ""


def test_error_against_play_with_one_play_shows_one_point_per_run(idc_runs):
    metrics = [dict(r.metrics(), play_arcmin=3.0) for r in idc_runs[:2]]
    ax = Figure().add_subplot()
    figures.error_vs_play_figure({"runs": metrics}, ax=ax)
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert len(labels) == 2 and all(label.startswith("IDC") for label in labels)
    assert "3 arcmin" in ax.get_title()
    lo, hi = ax.get_xlim()
    assert lo < 0 < 1 < hi and hi - lo < 3  # the points spread over the axis, not on one x
    # several plays: the plays are the ticks
    ax = Figure().add_subplot()
    doc = {"runs": [dict(m, play_arcmin=p) for p in (1.0, 5.0, 20.0) for m in metrics]}
    figures.error_vs_play_figure(doc, ax=ax)
    assert list(ax.get_xticks()) == [1.0, 5.0, 20.0]


def _rows(errors_by_play, sensing="platform"):
    return [{"controller": "IDC", "method": "rate-qp", "sensing": sensing, "margin_nm": 1.0,
             "partial": False, "play_arcmin": p, "max_error_xy_mm": e}
            for p, e in errors_by_play.items()]


def test_sensing_axes_are_linear_with_plain_labels_below_a_decade():
    narrow = _rows({1.0: 0.014843, 5.0: 0.014913}) + _rows({1.0: 0.01484, 5.0: 0.0149}, "motor")
    ax = figures.sensing_figure(narrow).axes[0]
    assert ax.get_yscale() == "linear"
    ax.figure.draw_without_rendering()
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels and not any("10^" in s or "times" in s for s in labels)
    wide = _rows({1.0: 0.004, 5.0: 0.2}) + _rows({1.0: 0.01, 5.0: 0.5}, "motor")
    ax = figures.sensing_figure(wide).axes[0]
    assert ax.get_yscale() == "log"
    ax.figure.draw_without_rendering()
    labels = [t.get_text() for t in ax.get_yticklabels() + ax.get_yticklabels(minor=True)]
    assert "0.01" in labels and "0.1" in labels and not any("10^" in s for s in labels)
    one = figures.sensing_figure(_rows({1.0: 0.0149}) + _rows({1.0: 0.0150}, "motor")).axes[0]
    assert list(one.get_xticks()) == [1.0] and one.get_xlim() == (0.0, 2.0)


def test_energy_figure_names_both_panels(idc_runs):
    fig = figures.energy_figure(idc_runs)
    assert fig.get_suptitle() == "Drive energy and mechanical work per run"
    assert "mechanical work" in fig.axes[1].get_ylabel()


@pytest.mark.parametrize("legs", [4])
def test_workspace_colour_bar_is_below_and_every_joint_inside(legs):
    robot = Robot.default() if legs == 4 else Robot.symmetric(5)
    fig = workspace_figure(robot, resolution=41)
    fig.draw_without_rendering()
    left, right, bar = fig.axes[0], fig.axes[1], fig.axes[2]
    assert bar.get_label() == "<colorbar>"
    lb, rb, bb = (a.get_window_extent() for a in (left, right, bar))
    assert bb.y1 < lb.y0  # below its panel
    assert bb.x1 < rb.x0  # and clear of the other panel (its y label included)
    base, elbow, anchor = robot.joint_positions(np.zeros(3))
    for ax in (left, right):
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        for p in np.vstack((base, elbow, anchor)):
            assert x0 < p[0] < x1 and y0 < p[1] < y1
