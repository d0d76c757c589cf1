"""Scenario files and the ``antibacklash run`` command."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from antibacklash import ConfigError
from antibacklash.cli import main
from antibacklash.scenario import PAPER_RUNS, load_scenario, scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_default_scenario_is_the_papers_experiment():
    sc = scenario_from_dict({})
    assert sc.runs == [dict(r) for r in PAPER_RUNS]
    assert sc.rl.tolist() == [-1.0, 1.0, -1.0, 1.0]
    assert sc.plant == {"type": "rigid"}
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
])
def test_validation_names_the_key(d, key, fragment):
    with pytest.raises(ConfigError) as info:
        scenario_from_dict(d, source="s.toml")
    msg = str(info.value)
    assert msg.startswith(f"s.toml: {key}:"), msg
    assert fragment in msg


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
