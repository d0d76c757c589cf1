"""The animation: frame sampling, torque-sign colours, run choice, GIF and MP4 writers."""

import sys

import numpy as np
import pytest
from PIL import Image

from antibacklash.cli import main
from antibacklash.reporting.animation import (
    NEGATIVE,
    POSITIVE,
    AnimationError,
    animate,
    choose_run,
    frame_indices,
    sign_colors,
)
from antibacklash.scenario import scenario_from_dict

SCENARIO = """duration = 0.12
[[runs]]
type = "idc"
antibacklash = "none"
[[runs]]
type = "idc"
antibacklash = "optimal"
"""


@pytest.fixture
def scenario_file(tmp_path):
    path = tmp_path / "scenario.toml"
    path.write_text(SCENARIO)
    return path


def test_frame_indices_play_in_real_time():
    idx, fps = frame_indices(1001, 0.001, 25.0)
    assert fps == pytest.approx(25.0) and idx[1] == 40 and idx[-1] == 1000
    idx, fps = frame_indices(5, 0.1, 25.0)  # coarser than the frame rate: every sample
    assert list(idx) == [0, 1, 2, 3, 4] and fps == pytest.approx(10.0)


def test_sign_colors():
    assert sign_colors([2.0, -0.5, 0.05, -0.05], 0.1) == [POSITIVE, NEGATIVE] + ["#9a9a9a"] * 2


@pytest.mark.slow
def test_choose_run():
    sc = scenario_from_dict({"runs": [{"type": "idc", "antibacklash": "none"},
                                      {"type": "smc", "antibacklash": "optimal"}]})
    assert choose_run(sc) == 1 and choose_run(sc, 0) == 0
    with pytest.raises(AnimationError, match="0..1"):
        choose_run(sc, 2)
    assert choose_run(scenario_from_dict({"controller": {"type": "idc"}})) == 0


def _rgb(hex_color):
    return np.array([int(hex_color[i:i + 2], 16) for i in (1, 3, 5)])


@pytest.mark.slow
def test_cli_animate_gif(scenario_file, tmp_path, capsys):
    out = tmp_path / "robot.gif"
    assert main(["animate", str(scenario_file), "--out", str(out)]) == 0
    # the first run with antibacklash, numbered from 1 as in the progress lines and runs/ folders
    assert "(run 2," in capsys.readouterr().out
    with Image.open(out) as im:
        assert im.n_frames == len(frame_indices(121, 0.001, 25.0)[0])
        assert im.info["duration"] == 40
        pixels = np.asarray(im.convert("RGB")).reshape(-1, 3).astype(int)
    for color in (POSITIVE, NEGATIVE):  # both torque signs appear in the first frame
        assert (np.abs(pixels - _rgb(color)).sum(axis=1) < 40).sum() > 50


def test_unsupported_type_and_missing_ffmpeg(scenario_file, tmp_path, capsys, monkeypatch):
    assert main(["animate", str(scenario_file), "--out", str(tmp_path / "a.avi")]) == 2
    assert "unsupported animation file type '.avi'" in capsys.readouterr().err
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    assert main(["animate", str(scenario_file), "--out", str(tmp_path / "a.mp4")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "imageio-ffmpeg" in err
    assert main(["animate", str(scenario_file), "--out", str(tmp_path / "a.gif"),
                 "--run", "7"]) == 2


def test_mp4(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    sc = scenario_from_dict({"duration": 0.08, "controller": {"type": "idc",
                                                              "antibacklash": "optimal"}})
    path, result, k = animate(sc, tmp_path / "robot.mp4")
    assert k == 0 and not result.partial
    data = path.read_bytes()
    assert len(data) > 1000 and data[4:8] == b"ftyp"
