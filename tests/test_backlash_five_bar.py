"""The backlash study of a scenario that names its own runs, on a robot of m = 2 (the five-bar
with a third leg of examples/scenario_five_bar.toml), on a short path: the study's backlash-plant
tunings reach those runs, and SMC and GPC with antibacklash stay bounded with every gear held."""

import tomllib
from pathlib import Path

import pytest

from antibacklash.scenario import scenario_from_dict
from antibacklash.studies.backlash_study import at_play, gpc_penalty, study_scenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PLAY = 3.0  # arcmin, the scenario's plant default


@pytest.fixture(scope="module")
def five_bar():
    doc = tomllib.loads((EXAMPLES / "scenario_five_bar.toml").read_text())
    # 0.2 s of the path after 0.1 s of rest: the first acceleration and the start of the line
    doc["runs"] = [{"type": "smc", "antibacklash": "optimal"},
                   {"type": "gpc", "antibacklash": "preload", "horizon": 10}]
    doc["duration"] = 0.2
    sc = scenario_from_dict(doc, base_dir=EXAMPLES)
    return sc


def test_study_tunes_the_scenarios_own_runs(five_bar):
    sc, _ = study_scenario(five_bar)
    smc, gpc = (spec.settings for spec in sc.runs)
    assert smc.psi_filter == 0.05 and list(smc.lam)[:2] == [25.0, 25.0]
    assert gpc.lam == gpc_penalty(five_bar.robot, five_bar.reference) > 1e-10
    assert gpc.horizon == 10  # the run's own setting stays


def test_rigid_plant_tunings_diverge_in_the_rest(five_bar):
    # the cause: the scenario's runs as written (rigid-plant defaults) on the backlash plant
    sc = at_play(five_bar.replace(settle=0.1), PLAY)
    for spec in sc.runs:
        with pytest.warns(RuntimeWarning, match="diverged"):
            res = sc.simulate(spec)
        assert res.partial and "diverged" in res.message


@pytest.mark.parametrize("i", [0, 1], ids=["smc-optimal", "gpc-preload"])
def test_antibacklash_stays_bounded_and_holds_every_gear(five_bar, i):
    sc, _ = study_scenario(five_bar)
    sc = at_play(sc, PLAY)
    res = sc.simulate(sc.runs[i])
    assert not res.partial, res.message
    m = res.metrics()
    assert m["max_error_xy_mm"] < 0.5
    assert m["gap_crossings"] == [0, 0, 0]
    assert m["contact_loss_fraction"] == [0.0, 0.0, 0.0]
