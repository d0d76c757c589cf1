"""Scenario files and the ``antibacklash run`` command."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from antibacklash import ConfigError
from antibacklash.cli import main
from antibacklash.control import CONTROLLERS, GPC, IDC, SMC
from antibacklash.errors import ArgumentError, ScenarioError
from antibacklash.plants import BacklashPlant, MixedPlant, RigidPlant
from antibacklash.scenario import (
    PAPER_RUNS,
    Mismatch,
    PlantSpec,
    RunSpec,
    load_scenario,
    scenario_from_dict,
)
from antibacklash.studies.backlash_study import at_play, study_scenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_default_scenario_is_the_papers_experiment():
    sc = scenario_from_dict({})
    assert [(r.controller, r.settings) for r in sc.runs] == [
        (CONTROLLERS[r["type"]], CONTROLLERS[r["type"]].Settings(antibacklash=r["antibacklash"]))
        for r in PAPER_RUNS]
    assert list(sc.runs) == [dict(r) for r in PAPER_RUNS]  # each run's table, as a mapping
    assert sc.rl.tolist() == [-1.0, 1.0, -1.0, 1.0]
    assert sc.plant.plant is RigidPlant and sc.plant.settings == RigidPlant.Settings()
    assert sc.plant.to_dict() == {"type": "rigid"}
    assert len(sc.reference.t) == 1907


def test_example_scenario_loads():
    sc = load_scenario(EXAMPLES / "scenario.toml")
    assert [r["type"] for r in sc.runs] == ["idc", "idc", "gpc", "gpc"]
    assert sc.plant_robot().platform_mass == pytest.approx(5.0 * 1.05)
    assert sc.robot.platform_mass == 5.0
    assert sc.noise == {"pose": 1e-6, "velocity": 1e-4} and sc.seed == 1


@pytest.mark.parametrize("d, key, fragment", [
    ({"colour": 1}, "colour", "unknown key"),
    ({"controller": {"type": "pid"}}, "controller.type", "one of 'idc', 'smc', 'gpc'"),
    ({"controller": {"type": "idc", "antibacklash": "qp"}}, "controller.antibacklash", "one of"),
    ({"controller": {"type": "idc", "gain": 2}}, "controller.gain", "unknown key"),
    ({"controller": {"type": "idc", "kp": -1}}, "controller.kp", "expected a gain >= 0"),
    ({"runs": [{"type": "smc"}, {"antibacklash": "none"}]}, "runs[1].type", "missing key"),
    ({"rl": [1, 2, 3]}, "rl", "a list of 4 numbers"),
    ({"rl": [1, 1, 1, 1], "rl_margin": 2}, "rl_margin", "not both"),
    ({"plant": {"type": "elastic"}}, "plant.type", "one of"),
    ({"plant": {"mismatch": {"mass_scale": 0}}}, "plant.mismatch.mass_scale", "> 0"),
    ({"noise": {"seed": -1}}, "noise.seed", "integer >= 0"),
    ({"noise": {"pose": -1e-6}}, "noise.pose", ">= 0"),
    ({"law": {"type": "trapezoidal", "v_max": 0, "a_max": 1}}, "law.v_max", "> 0"),
    ({"robot": {"legs": [], "platform": {"mass": 1, "inertia": 1}}}, "robot.legs", "at least 3"),
    ({"robot": "missing.toml"}, "robot", "no such robot file"),
    ({"plan": {"reserve": 1.5}}, "plan.reserve", 'a fraction in [0, 1) or "auto"'),
    ({"plan": {"reserve": "fast"}}, "plan.reserve", 'a fraction in [0, 1) or "auto"'),
    ({"plan": {"jerk": 0}}, "plan.jerk", "> 0"),
    ({"plan": {"unload-rate": 700.0}}, "plan.unload-rate", "unknown key"),
])
def test_validation_names_the_key(d, key, fragment):
    with pytest.raises(ConfigError) as info:
        scenario_from_dict(d, source="s.toml")
    msg = str(info.value)
    assert msg.startswith(f"s.toml: {key}:"), msg
    assert fragment in msg


@pytest.mark.slow
def test_run_command_writes_all_outputs(tmp_path, capsys):
    scen = tmp_path / "short.toml"
    scen.write_text('duration = 0.25\n[[runs]]\ntype = "idc"\nantibacklash = "none"\n'
                    '[[runs]]\ntype = "idc"\nantibacklash = "optimal"\n'
                    '[[runs]]\ntype = "gpc"\nantibacklash = "qp"\n')
    out = tmp_path / "out"
    assert main(["run", str(scen), "--out", str(out)]) == 0
    for name in ("fig3_trajectory.png", "fig5_torques.png", "fig6_idc.png", "fig8_gpc.png",
                 "energy.png", "summary.json", "summary.md"):
        assert (out / name).stat().st_size > 0, name
    doc = json.loads((out / "summary.json").read_text())
    assert set(doc) == {"robot", "scenario", "runs", "torque_agreement", "paper_steps",
                        "gpc_penalty", "claims", "provenance", "results", "figures"}
    assert set(doc["figures"]) == {p.name for p in out.glob("*.png")}  # no fig7: no SMC run
    assert set(doc["claims"]) == {"paper", "ours"}
    assert doc["gpc_penalty"] == []  # the scenario has no GPC "none" run to compare against
    keys = {"controller", "antibacklash", "max_error_xy_mm", "rms_error_xy_mm",
            "max_error_psi_mrad", "energy_u2", "energy_mech", "sign_changes", "min_margin_nm",
            "infeasible_steps", "peak_torque_nm", "step_time_us_median"}
    for run in doc["runs"]:
        assert keys <= set(run)
    assert [(r["controller"], r["antibacklash"]) for r in doc["runs"]] == [
        ("idc", "none"), ("idc", "optimal"), ("gpc", "qp")]
    assert "| IDC | optimal |" in (out / "summary.md").read_text()
    assert "[3/3]" in capsys.readouterr().err  # progress


@pytest.mark.slow
def test_bad_scenario_is_one_line_exit_2(tmp_path):
    scen = tmp_path / "bad.toml"
    scen.write_text('[controller]\ntype = "idc"\nkp = "high"\n')
    proc = subprocess.run([sys.executable, "-m", "antibacklash.cli", "run", str(scen),
                           "--out", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "bad.toml" in proc.stderr and "controller" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_unreachable_scenario_path_is_one_line(tmp_path, capsys):
    scen = tmp_path / "far.toml"
    scen.write_text('[path]\ntype = "stadium"\nhalf_length = 0.3\nradius = 0.08\n')
    assert main(["run", str(scen), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "unreachable" in err and "leg" in err


@pytest.mark.slow
def test_interrupted_run_keeps_the_finished_runs(tmp_path):
    import signal
    import time

    scen = tmp_path / "long.toml"
    scen.write_text("".join(f'[[runs]]\ntype = "gpc"\nantibacklash = "{ab}"\n'
                            for ab in ["none", "qp"] * 6))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "antibacklash.cli", "run", str(scen), "--out",
                             str(out)], stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    for line in proc.stderr:  # wait for the second finished run, then press Ctrl-C
        if line.startswith("[2/12]"):
            break
    time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    doc = json.loads((out / "summary.json").read_text())
    assert doc["interrupted"] is True and 2 <= len(doc["runs"]) < 12
    assert (out / "summary.md").read_text().startswith("**PARTIAL: interrupted")


# ------------------------------------------------------------------------- typed specifications
def test_settings_replace_checks_the_new_values_with_the_fields_checks():
    base = IDC.Settings(antibacklash="optimal")
    new = base.replace(kp=2e4, unload_rate=500)
    assert new.kp.tolist() == [2e4] * 3 and new.unload_rate == 500.0
    assert base.kp.tolist() == [1e4] * 3 and base.unload_rate is None  # frozen, unchanged
    with pytest.raises(ConfigError) as bad:
        base.replace(kp=-1)
    assert (bad.value.key, bad.value.got) == ("kp", -1) and "gain >= 0" in str(bad.value)
    with pytest.raises(ConfigError, match="antibacklash: .*one of 'none'"):
        base.replace(antibacklash="qp")  # the cross-field check of the class, too
    with pytest.raises(ConfigError, match=r"^gain: unknown key \(allowed: antibacklash"):
        base.replace(gain=2)


def test_settings_compare_by_value():
    a, b = SMC.Settings(lam=25.0), SMC.Settings(lam=[25.0, 25.0, 25.0])
    assert a == b and hash(a) == hash(b) and a is not b
    assert a != SMC.Settings() and a != GPC.Settings(lam=25.0)
    assert a.changed() == {"lam": [25.0, 25.0, 25.0]} and SMC.Settings().changed() == {}
    assert SMC.Settings.from_dict(a.changed()) == a


def test_a_run_spec_is_a_controller_class_and_its_settings():
    spec = RunSpec.from_dict({"type": "gpc", "antibacklash": "qp", "lam": 1e-10}, path="runs[0]")
    assert spec.controller is GPC and spec.settings == GPC.Settings(antibacklash="qp", lam=1e-10)
    assert spec.to_dict() == {"type": "gpc", "antibacklash": "qp", "lam": 1e-10}
    assert spec["type"] == "gpc" and spec.get("horizon") is None and dict(spec) == spec.to_dict()
    varied = spec.replace(horizon=5)
    assert varied.settings.horizon == 5 and spec.settings.horizon == 10
    assert RunSpec.from_dict(varied.to_dict()) == varied and varied != spec
    with pytest.raises(ScenarioError, match=r"^runs\[2\]\.horizon: "):
        RunSpec.from_dict({"type": "gpc", "horizon": 0}, path="runs[2]")
    with pytest.raises(ArgumentError, match="expected GPCSettings"):
        RunSpec(GPC, IDC.Settings())
    sc = scenario_from_dict({"duration": 0.05, "runs": [spec.to_dict()]})
    first, second = sc.controller(sc.runs[0]), sc.controller(sc.runs[0])
    assert first is not second and first.settings is sc.runs[0].settings  # fresh, same settings


def test_a_plant_spec_is_a_plant_class_its_settings_and_the_mismatch():
    spec = PlantSpec.from_dict({"type": "mixed", "max_step": 1e-4,
                                "mismatch": {"mass_scale": 1.1}, "mixed": {"baumgarte": [5, 5]}})
    assert spec.plant is MixedPlant and spec.mismatch == Mismatch(mass_scale=1.1)
    assert spec.settings == MixedPlant.Settings(max_step=1e-4, baumgarte=(5.0, 5.0))
    assert spec.to_dict() == {"type": "mixed", "max_step": 1e-4, "mismatch": {"mass_scale": 1.1},
                              "mixed": {"baumgarte": (5.0, 5.0)}}
    assert PlantSpec.from_dict(spec.to_dict()) == spec
    model = scenario_from_dict({}).robot
    plant = spec.build(model)
    assert plant.settings is spec.settings
    assert plant.robot.platform_mass == pytest.approx(1.1 * model.platform_mass)
    # another plant class keeps the mismatch and the shared settings that were changed
    gear = spec.replace(plant=BacklashPlant, play_arcmin=4.0)
    assert gear.plant is BacklashPlant and gear.mismatch == spec.mismatch
    assert gear.settings == BacklashPlant.Settings(max_step=1e-4, play_arcmin=4.0)
    assert PlantSpec(RigidPlant).replace(plant=BacklashPlant).settings == BacklashPlant.Settings()
    with pytest.raises(ConfigError, match="^play_arcmin: "):
        gear.replace(play_arcmin=-1.0)
    with pytest.raises(ScenarioError, match=r"^plant\.backlash\.stiffness: "):
        PlantSpec.from_dict({"type": "backlash", "backlash": {"stiffness": 0}})


def test_scenario_replace_checks_and_records_what_it_changed():
    sc = scenario_from_dict({"duration": 0.05}, source="s.toml")
    assert sc.given == frozenset()
    with pytest.raises(AttributeError):
        sc.settle = 0.1  # frozen: vary it with replace
    varied = sc.replace(runs=[{"type": "idc", "antibacklash": "optimal"}], settle=0.02)
    assert varied.given == {"runs", "settle"} and sc.settle == 0.0
    assert varied.runs == (RunSpec(IDC, IDC.Settings(antibacklash="optimal")),)
    with pytest.raises(ScenarioError, match=r"^s\.toml: runs\[0\]\.kp: expected a gain"):
        sc.replace(runs=[{"type": "idc", "kp": -1}])
    with pytest.raises(ScenarioError, match=r"^s\.toml: settle: "):
        sc.replace(settle=-1.0)
    with pytest.raises(ArgumentError, match="reference"):
        sc.replace(reference=sc.reference)


def _specs(sc):
    return (sc.runs, sc.plant, sc.rl.tolist(), sc.settle, sc.noise, sc.seed, sc.plan_options)


@pytest.mark.parametrize("doc", [
    {},
    {"duration": 0.05, "settle": 0.01, "rl_margin": 2.0, "lb": -40.0, "ub": [40, 40, 40, 40],
     "runs": [{"type": "smc", "antibacklash": "optimal", "lam": [25, 30, 35],
               "unload_rate": 1000.0}, {"type": "gpc", "antibacklash": "preload"}],
     "plant": {"type": "backlash", "max_step": 2e-4, "mismatch": {"mass_scale": 0.95},
               "backlash": {"play_arcmin": [1, 2, 3, 4], "sensing": "motor"}},
     "noise": {"pose": 1e-6, "seed": 3}, "plan": {"reserve": "auto", "jerk": 5000.0}},
])
def test_a_written_scenario_loads_back_to_the_same_specs(doc, tmp_path):
    sc = scenario_from_dict(doc)
    file = tmp_path / "scenario.toml"
    sc.to_toml(file)
    again = load_scenario(file)
    assert _specs(again) == _specs(sc)
    assert again.robot.to_dict() == sc.robot.to_dict()
    assert again.reference.t.tolist() == sc.reference.t.tolist()


def test_a_varied_scenario_writes_the_settings_it_runs(tmp_path):
    sc = load_scenario(EXAMPLES / "scenario.toml")
    study, _ = study_scenario(sc.replace(runs=[{"type": "gpc", "antibacklash": "qp"}]))
    at = at_play(study, 7.0).replace(runs=[study.runs[0].replace(lam=2e-10)])
    file = tmp_path / "scenario.toml"
    at.to_toml(file)
    written = load_scenario(file)
    assert _specs(written) == _specs(at)
    assert written.plant.settings.play_arcmin == 7.0 and written.plant.plant is BacklashPlant
    assert written.plant.mismatch.mass_scale == 1.05  # the example's mismatch, kept
    assert written.runs[0].settings.lam == 2e-10 and written.settle == study.settle
