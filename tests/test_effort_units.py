"""The drives' effort unit in every output (antibacklash.robot.units): a robot with prismatic
drives (the 4-PRR) writes forces in N under keys that say so (``peak_force_n``,
``min_margin_n``) and texts that say N, never N m; a revolute robot's outputs keep their keys and
texts; every reader takes both forms."""

import json
import logging
import re
from pathlib import Path

import pytest

from antibacklash.robot.units import (
    EFFORT_UNITS,
    canonical_document,
    canonical_key,
    effort_document,
    effort_key,
    in_effort_units,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

# what a text written in N m leaves behind: the unit, the key token, the CSV column suffix, the
# energy unit of u.u, the word torque
_REVOLUTE = re.compile(r"N m\b|\b\w+_nm\b|\w+_nm_\w+|_Nm\b|N²m²|N\^2 m\^2|\b[Tt]orques?\b")


# ------------------------------------------------------------------------------ the mapping
@pytest.mark.parametrize("key", ["peak_torque_nm", "peak_torque_nm_3", "min_margin_nm",
                                 "margin_nm", "y2_1_Nm", "violation_Nm", "u_min_norm2_Nm",
                                 "peak_torque_rate_nm_s", "max_difference_to_optimal_nm"])
def test_every_key_form_reads_back_to_its_canonical_key(key):
    for unit in EFFORT_UNITS:
        written = effort_key(key, unit)
        assert canonical_key(written) == (key, unit)
        assert effort_key(written, unit) == written  # converted once is converted
    assert effort_key(key, "N m") == key
    assert effort_key("peak_torque_nm", "N") == "peak_force_n"
    assert effort_key("min_margin_nm", "N m or N") == "min_margin_nm_or_n"


@pytest.mark.parametrize("key", ["energy_u2", "torque_agreement", "n", "rl", "max_error_xy_mm",
                                 "play_um", "sign_changes_2"])
def test_keys_without_an_effort_unit_stay(key):
    for unit in EFFORT_UNITS:
        assert effort_key(key, unit) == key and canonical_key(key) == (key, "N m")


def test_texts_say_the_unit_once():
    text = ("rl = [-5.0, 5.0] N m. | energy u.u [N²m²s] | peak torque [N m] | lam [m²/(N m)²]"
            " | stiffness [N m/rad] | rate 1000 N m/s | `min_margin_nm` | fig5_torques.png")
    assert in_effort_units(text, "N m") == text
    prismatic = in_effort_units(text, "N")
    assert prismatic == ("rl = [-5.0, 5.0] N. | energy u.u [N²s] | peak force [N] | lam [m²/N²]"
                         " | stiffness [N/m] | rate 1000 N/s | `min_margin_n` | fig5_torques.png")
    for unit in EFFORT_UNITS:
        once = in_effort_units(text, unit)
        assert in_effort_units(once, unit) == once
    assert "[N m or N]" in in_effort_units(text, "N m or N")
    with pytest.raises(ValueError, match="effort unit"):
        in_effort_units(text, "kN")


def test_a_document_round_trips_and_a_revolute_one_is_untouched():
    doc = {"runs": [{"peak_torque_nm": [1.0, 2.0], "min_margin_nm": 0.0, "energy_u2": 3.0}],
           "claims": {"paper": [{"claim": "min margin 0 N m", "holds": True}]},
           "file": "robots/4-PRR.toml"}
    assert effort_document(doc, "N m") is doc
    written = effort_document(doc, "N")
    assert written["runs"][0] == {"peak_force_n": [1.0, 2.0], "min_margin_n": 0.0,
                                  "energy_u2": 3.0}
    assert written["claims"]["paper"][0]["claim"] == "min margin 0 N"
    back, unit = canonical_document(written)
    assert unit == "N" and back["runs"] == doc["runs"] and back["file"] == doc["file"]
    assert canonical_document(doc) == (doc, "N m")


def test_the_users_texts_are_never_rewritten():
    name, path = "torque N m rig", "runs/torque_nm test/robot N m.toml"
    doc = {"robot": {"name": name, "peak_torque_nm": 1.0}, "scenario": {"source": path},
           "provenance": {"command": f"antibacklash run '{path}'"},
           "claims": [{"claim": f"{name}: peak torque 3 N m; min_margin_nm 0 ({path})"}]}
    written = effort_document(doc, "N")
    assert written["robot"] == {"name": name, "peak_force_n": 1.0}
    assert written["scenario"] == doc["scenario"] and written["provenance"] == doc["provenance"]
    assert written["claims"][0]["claim"] == f"{name}: peak force 3 N; min_margin_n 0 ({path})"
    text = f"# {name}\n\nrobot `{path}`: torques in N m"
    assert in_effort_units(text, "N", {name, path}) == f"# {name}\n\nrobot `{path}`: forces in N"
    # nothing to keep: texts the rewrite leaves, or a bare unit or word (a drive's description)
    assert in_effort_units(text, "N", {"N", "N m", "torques"}) == in_effort_units(text, "N")
    assert in_effort_units(text, "N m", {name}) == text


def test_figure_texts_follow_the_unit():
    from matplotlib.figure import Figure

    from antibacklash.reporting.figures import in_effort_units as figure_units

    fig = Figure()
    ax = fig.add_subplot()
    ax.plot([0, 1], [0, 1], label="feed-forward torque")
    ax.set_ylabel("$u_{1}$ [N m]")
    ax.legend()
    fig.suptitle("Drive torques")
    ax.set_title("torque N m rig")
    figure_units(fig, "N", {"torque N m rig"})
    assert ax.get_ylabel() == "$u_{1}$ [N]" and fig.get_suptitle() == "Drive forces"
    assert ax.get_title() == "torque N m rig"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["feed-forward force"]


# ------------------------------------------------------------------- every command, 4-PRR
# the user's own texts: a robot name and a file that hold "torque" and "N m", kept as written
_NAME = "4-PRR torque N m rig"
_ROBOT_FILE = "torque N m robots/4-PRR_nm.toml"

_SCENARIO = """
robot = "ROBOT"
period = 0.001
rl_margin = 5.0                 # N
ub = 400.0
lb = -400.0

[[path.segments]]
type = "line"
start = [0.0, 0.0]
end = [0.01, 0.0]

[law]
type = "smooth"
v_max = 0.3
a_max = 3.0
j_max = 150.0

[[runs]]
type = "idc"
antibacklash = "optimal"

[plant]
type = "rigid"
max_step = 5e-4
"""


@pytest.fixture(scope="module")
def prismatic(tmp_path_factory):
    """The output folders of run, signs, plan, backlash and a two-point sweep of a short 4-PRR
    scenario, and its HTML reports."""
    pytest.importorskip("pinocchio")
    distributed = pytest.importorskip("distributed")
    from antibacklash.cli import main
    from antibacklash.reporting.report import write_report
    from antibacklash.studies.sweep import load_sweep, run_sweep

    root = tmp_path_factory.mktemp("prr")
    robot = root / _ROBOT_FILE
    robot.parent.mkdir()
    table = (EXAMPLES / "robots" / "4-PRR.toml").read_text()
    urdf = (EXAMPLES / "robots" / "4-PRR.urdf").as_posix()
    robot.write_text(table.replace('name = "4-PRR"', f'name = "{_NAME}"')
                     .replace('file = "4-PRR.urdf"', f'file = "{urdf}"'))
    scenario = root / "scenario.toml"
    scenario.write_text(_SCENARIO.replace("ROBOT", robot.as_posix()))
    out = {name: root / name for name in ("run", "signs", "plan", "backlash", "sweep")}
    assert main(["-q", "run", str(scenario), "--out", str(out["run"])]) == 0
    assert main(["-q", "signs", str(scenario), "--out", str(out["signs"])]) == 0
    assert main(["-q", "plan", str(scenario), "--no-smooth", "--out", str(out["plan"])]) == 0
    assert main(["-q", "backlash", str(scenario), "--play", "20",
                 "--out", str(out["backlash"])]) == 0
    sweep = root / "sweep.toml"
    sweep.write_text('scenario = "scenario.toml"\n[grid]\nrl_margin = [4.0, 6.0]\n[figure]\n'
                     'metrics = ["min_margin_n", "peak_force_n", "energy_u2"]\n')
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        run_sweep(load_sweep(sweep), out["sweep"], client=client, progress=False)
    for name in ("run", "backlash", "sweep"):
        write_report(out[name])
    return out


@pytest.mark.slow
def test_prismatic_outputs_say_n_and_never_n_m(prismatic):
    files = [p for folder in prismatic.values() for p in folder.rglob("*")
             if p.suffix in (".json", ".md", ".csv", ".html", ".toml")]
    assert len(files) > 20
    named = []  # the files that name the robot: by its own name, never a rewritten one
    for file in files:
        text = file.read_text()
        named += [file.name] if _NAME in text else []
        assert "4-PRR force N rig" not in text and "force N robots" not in text, file
        text = text.replace(_NAME, "").replace(_ROBOT_FILE, "")
        if file.suffix == ".html":  # its embedded figures are base64: only the words count
            text = re.sub(r"data:image/[a-z]+;base64,[A-Za-z0-9+/=]+", "", text)
        found = sorted(set(_REVOLUTE.findall(text)))
        assert not found, f"{file}: {found}"
    assert {"summary.json", "summary.md", "signs.json", "result.json"} <= set(named), named
    run = json.loads((prismatic["run"] / "summary.json").read_text())
    assert run["robot"]["name"] == _NAME
    assert json.loads((prismatic["signs"] / "signs.json").read_text())["robot"] == _NAME
    assert {"peak_force_n", "min_margin_n"} <= set(run["runs"][0])
    assert run["runs"][0]["min_margin_n"] >= 0 and len(run["runs"][0]["peak_force_n"]) == 4
    md = (prismatic["run"] / "summary.md").read_text()
    assert "min margin [N]" in md and "peak force [N]" in md and "energy u.u [N²s]" in md
    plan = json.loads((prismatic["plan"] / "plan.json").read_text())
    assert "peak_force_n" in json.dumps(plan) and "min_slack_n" in json.dumps(plan)
    assert "margin_n" in json.loads((prismatic["signs"] / "signs.json").read_text())
    backlash = json.loads((prismatic["backlash"] / "summary.json").read_text())
    assert "min_margin_n" in backlash["runs"][0] and "play_um" in backlash["runs"][0]
    header = (prismatic["sweep"] / "results.csv").read_text().splitlines()[0].split(",")
    assert {"min_margin_n", "peak_force_n_1", "peak_force_n_4"} <= set(header)
    csv = (prismatic["run"] / "runs" / "01_idc_optimal" / "result.csv").read_text()
    assert {"u1_N", "y2_1_N", "violation_N"} <= set(csv.splitlines()[0].split(","))
    report = (prismatic["run"] / "report.html").read_text()
    assert "min margin [N]" in report and "peak |u_i| [N]" in report and "rl [N]" in report


@pytest.mark.slow
def test_readers_take_the_prismatic_form(prismatic):
    from antibacklash.reporting import sweep_figure
    from antibacklash.simulation import Result
    from antibacklash.studies.sweep import read_results

    res = Result.load(prismatic["run"] / "runs" / "01_idc_optimal")
    assert res.metrics()["min_margin_nm"] >= 0  # in memory the canonical key, the value in N
    columns, rows = read_results(prismatic["sweep"] / "results.csv")
    # the sweep file names its metrics in the revolute form; the figure finds the N columns
    fig = sweep_figure(columns, rows, ["rl_margin"], metrics=["min_margin_nm", "peak_torque_nm",
                                                               "energy_u2"])
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert any("min margin [N]" in t for t in labels) and any("[N²s]" in t for t in labels)
    assert not any("N m" in t for ax in fig.axes for t in (ax.get_xlabel(), ax.get_ylabel()))


def test_revolute_outputs_keep_their_names(tmp_path):
    from antibacklash.cli import main

    assert main(["-q", "signs", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "signs.json").read_text())
    assert "margin_nm" in doc and doc["margin_nm"] == 1.0
