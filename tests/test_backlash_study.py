"""The backlash study on a short path: what antibacklash does to a plant with gear play."""

import argparse
import json

import pytest

from antibacklash.cli import main
from antibacklash.cli.main import plays as parse_plays
from antibacklash.scenario import scenario_from_dict
from antibacklash.studies.backlash_study import STUDY_RUNS, run_study

PLAYS = (1.0, 20.0)


@pytest.fixture(scope="module")
def study():
    # 0.45 s: acceleration, the first line and the start of the first half circle, where the
    # minimum-norm torques of every drive change sign.
    sc = scenario_from_dict({"duration": 0.45, "settle": 0.1}).replace(runs=STUDY_RUNS)
    out = {}
    for play, res in run_study(sc, PLAYS):
        assert not res.partial, res.message
        m = res.metrics()
        key = (m["controller"], m["antibacklash"], bool(res.info.get("unload_rate")))
        out[(play,) + key] = (m, res)
    return out


HOLDING = [("idc", "optimal", True), ("smc", "optimal", True), ("gpc", "preload", True)]
FREE = [("idc", "none", False), ("smc", "none", False), ("gpc", "none", False)]


@pytest.mark.slow
@pytest.mark.parametrize("play", PLAYS)
@pytest.mark.parametrize("run", HOLDING)
def test_antibacklash_keeps_every_gear_on_one_flank(study, play, run):
    """Counted from the start of the path, whose first acceleration step sets the motor-gear
    mode ringing while every drive sits on its 1 N m bound: the study's tunings leave that mode
    enough damping that no gear leaves its flank, SMC included."""
    m, _ = study[(play,) + run]
    assert m["min_margin_nm"] >= 0
    assert m["gap_crossings"] == [0, 0, 0, 0]


@pytest.mark.slow
@pytest.mark.parametrize("play", PLAYS)
@pytest.mark.parametrize("run", FREE)
def test_without_antibacklash_gears_cross_where_torques_change_sign(study, play, run):
    m, res = study[(play,) + run]
    for i, changes in enumerate(m["sign_changes"]):
        if changes:
            assert m["gap_crossings"][i] >= 1


@pytest.mark.slow
@pytest.mark.parametrize("ctl", ["idc", "smc"])
def test_error_with_antibacklash_is_no_larger_and_independent_of_play(study, ctl):
    held = {p: study[(p, ctl, "optimal", True)][0]["max_error_xy_mm"] for p in PLAYS}
    free = {p: study[(p, ctl, "none", False)][0]["max_error_xy_mm"] for p in PLAYS}
    for p in PLAYS:
        assert held[p] <= free[p]
    assert held[20.0] == pytest.approx(held[1.0], rel=0.10)
    assert free[20.0] > 1.5 * free[1.0]


@pytest.mark.slow
def test_static_requirement_alone_does_not_stop_the_crossings(study):
    """The paper's static sign requirement keeps the command's sign, not the gear's flank."""
    m, _ = study[(20.0, "idc", "optimal", False)]
    assert m["sign_changes"] == [0, 0, 0, 0]
    assert sum(m["gap_crossings"]) > 0


def test_parse_plays():
    assert parse_plays("1, 5,10") == [1.0, 5.0, 10.0]
    with pytest.raises(argparse.ArgumentTypeError, match="arcmin"):
        parse_plays("1,x")
    with pytest.raises(argparse.ArgumentTypeError, match=">= 0 arcmin"):
        parse_plays("-1")


@pytest.mark.slow
def test_backlash_command_writes_summary_and_figures(tmp_path, capsys):
    scen = tmp_path / "s.toml"
    scen.write_text('duration = 0.15\n[[runs]]\ntype = "idc"\nantibacklash = "none"\n'
                    '[[runs]]\ntype = "idc"\nantibacklash = "optimal"\nunload_rate = 1000.0\n')
    out = tmp_path / "out"
    assert main(["backlash", str(scen), "--out", str(out), "--play", "2,8"]) == 0
    doc = json.loads((out / "summary.json").read_text())
    assert [(r["play_arcmin"], r["antibacklash"]) for r in doc["runs"]] == [
        (2.0, "none"), (2.0, "optimal"), (8.0, "none"), (8.0, "optimal")]
    for r in doc["runs"]:
        assert len(r["gap_crossings"]) == 4 and len(r["contact_loss_fraction"]) == 4
    for name in ("summary.md", "tracking_idc.png", "deflection.png", "error_vs_play.png"):
        assert (out / name).stat().st_size > 0
    assert main(["backlash", str(scen), "--out", str(out), "--play", "a,b"]) == 2
    assert "--play" in capsys.readouterr().err
