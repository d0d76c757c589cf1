"""``antibacklash robot show``: output, figure, and one-line errors for bad robot files."""

import subprocess
import sys

import pytest

from antibacklash.cli import main
from antibacklash.robot import Robot


@pytest.mark.slow
def test_robot_show_prints_properties_and_writes_the_figure(tmp_path, capsys):
    assert main(["robot", "show", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "degree of redundancy r = 1" in out
    assert "+-[-1, +1, -1, +1]" in out
    png = tmp_path / "workspace.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_robot_show_reads_a_file(tmp_path, capsys):
    path = tmp_path / "robot.toml"
    Robot.default().to_toml(path)
    assert main(["robot", "show", str(path), "--out", str(tmp_path / "o")]) == 0
    assert "robot '4-RRR'" in capsys.readouterr().out


@pytest.mark.slow
def test_bad_robot_file_is_one_line_exit_2(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text(Robot.default().to_toml().replace("l1 = 0.45", "l1 = -0.45", 1))
    proc = subprocess.run([sys.executable, "-m", "antibacklash.cli", "robot", "show", str(path),
                           "--out", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "robot.toml" in lines[0] and "legs[0].l1" in lines[0] and "Traceback" not in proc.stderr


def test_missing_robot_file(tmp_path, capsys):
    assert main(["robot", "show", str(tmp_path / "nope.toml")]) == 2
    assert "nope.toml: no such file" in capsys.readouterr().err


@pytest.mark.slow
def test_robot_show_prints_one_description_for_every_robot(tmp_path, capsys):
    """A URDF robot's text is describe_robot's, as the n-RRR's is: it names its closures and
    its drive positions at home in the drives' units."""
    pytest.importorskip("pinocchio")
    from pathlib import Path

    from antibacklash.reporting.workspace import describe_robot
    from antibacklash.robot import load_robot

    robots = Path(__file__).resolve().parents[1] / "examples" / "robots"
    for name, unit in (("five_bar_3leg.toml", "rad"), ("4-PRR.toml", "m")):
        assert main(["robot", "show", str(robots / name), "--out", str(tmp_path / name)]) == 0
        out = capsys.readouterr().out
        text = describe_robot(load_robot(robots / name))
        assert out.startswith(text + "\n") and "closures: [" in text
        line = next(t for t in text.splitlines() if t.startswith("drive positions at home"))
        assert line.endswith(f"] {unit}")
