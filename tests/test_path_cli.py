"""``antibacklash path``: the Fig. 3 figure and the CSV, and one-line errors with exit code 2."""

import subprocess
import sys
from pathlib import Path as FilePath

import numpy as np
import pytest

from antibacklash.cli import main
from antibacklash.reporting import plot_reference
from antibacklash.robot import Robot
from antibacklash.scenario import load_scenario
from antibacklash.trajectory import Reference, default_reference

EXAMPLE = FilePath(__file__).resolve().parents[1] / "examples" / "path.toml"
PNG = b"\x89PNG\r\n\x1a\n"

SEGMENTS = """
[[path.segments]]
type = "line"
start = [-0.1, -0.08]
end = [0.1, -0.08]
[[path.segments]]
type = "arc"
center = [0.1, 0.0]
radius = {radius}
start_angle_deg = -90
sweep_deg = 180
"""


def one_line_error(capsys):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


@pytest.mark.slow
def test_default_path_writes_figure_and_csv(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["path", "--out", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert (out / "fig3_trajectory.png").read_bytes()[:8] == PNG
    csv = out / "reference.csv"
    header = csv.read_text().splitlines()[0].split(",")
    # the unit as the name's suffix, as in result.csv
    assert header[:4] == ["t_s", "s_m", "s_dot_m_s", "s_ddot_m_s2"]
    assert header[-1] == "psi_ddot_rad_s2" and len(header) == 13
    ref = Reference.from_csv(csv)
    expect = default_reference()
    assert len(ref) == len(expect)
    np.testing.assert_allclose(ref.pose, expect.pose, atol=1e-12)


@pytest.mark.slow
def test_example_scenario_and_robot_file(tmp_path, capsys):
    robot = tmp_path / "robot.toml"
    Robot.default().to_toml(robot)
    assert main(["path", str(EXAMPLE), "--robot", str(robot), "--out", str(tmp_path)]) == 0
    assert "stops [3, 4]" in capsys.readouterr().out
    assert (tmp_path / "fig3_trajectory.png").read_bytes()[:8] == PNG


def test_bad_scenario_is_one_line_exit_2(tmp_path, capsys):
    scn = tmp_path / "scn.toml"
    scn.write_text(SEGMENTS.format(radius=-1))
    assert main(["path", str(scn), "--out", str(tmp_path / "o")]) == 2
    line = one_line_error(capsys)
    assert "scn.toml" in line and "path.segments[1].radius: expected a number > 0, got -1" in line
    assert not (tmp_path / "o").exists()


def test_unreachable_path_is_one_line_exit_2(tmp_path, capsys):
    scn = tmp_path / "far.toml"
    scn.write_text('[path]\ntype = "stadium"\ncenter = [0.45, 0.0]\n')
    assert main(["path", str(scn), "--out", str(tmp_path / "o")]) == 2
    line = one_line_error(capsys)
    assert "unreachable" in line and "leg" in line and "t = " in line
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("text, needle", [
    ("[path\n", "not valid TOML"),
    ('[law]\ntype = "smooth"\nv_max = 0.5\na_max = 5.0\n', "law.j_max: missing key"),
    ("period = 0\n", "period: expected a number > 0"),
])
def test_other_bad_scenarios(tmp_path, capsys, text, needle):
    scn = tmp_path / "s.toml"
    scn.write_text(text)
    assert main(["path", str(scn), "--out", str(tmp_path)]) == 2
    assert needle in one_line_error(capsys)


def test_missing_scenario_file(tmp_path, capsys):
    assert main(["path", str(tmp_path / "nope.toml")]) == 2
    assert "nope.toml: no such file" in one_line_error(capsys)


@pytest.mark.slow
def test_unreachable_path_from_a_subprocess_has_no_traceback(tmp_path):
    scn = tmp_path / "far.toml"
    scn.write_text('[path]\ntype = "stadium"\ncenter = [0.45, 0.0]\n')
    proc = subprocess.run([sys.executable, "-m", "antibacklash.cli", "path", str(scn), "--out",
                           str(tmp_path / "o")], capture_output=True, text=True)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


@pytest.mark.parametrize("turning", [False, True], ids=["constant psi", "turning"])
def test_figure_is_labelled(robot, turning):
    if turning:
        scenario = load_scenario(EXAMPLE)
        ref, robot = scenario.reference, scenario.robot
        assert np.ptp(ref.pose[:, 2]) > 0
    else:
        ref = default_reference()
        assert not ref.pose[:, 2].any()
    fig = plot_reference(ref, robot)
    axes = fig.get_axes()
    columns = 3 if turning else 2  # the orientation's column only where the platform turns
    assert len(axes) == 1 + 3 * columns  # the plane and 3 rows of time plots
    for ax in axes:  # units on every axis; a legend where a panel has several curves
        assert "[" in ax.get_ylabel()
        assert (ax.get_legend() is not None) == (len(ax.get_lines()) > 1), ax.get_ylabel()
    assert axes[0].get_xlabel() == "$x$ [m]"
    assert sum("time $t$ [s]" == ax.get_xlabel() for ax in axes) == columns
    assert any("angle $\\psi$" in ax.get_ylabel() for ax in axes) == turning
    assert ("orientation constant: $\\psi$ = 0 rad" in fig._suptitle.get_text()) != turning
