"""Parameter sweeps: the sweep file, results.csv, Dask execution, resume and the figure."""

import logging
import os
import signal
import subprocess
import sys
import time

import pytest

from antibacklash.cli import main
from antibacklash.errors import ScenarioError
from antibacklash.reporting import sweep_figure, write_sweep_figure
from antibacklash.studies.sweep import (
    ResultsFile,
    SweepError,
    load_sweep,
    parse_key,
    read_results,
    run_sweep,
    set_key,
    sweep_from_dict,
)
from antibacklash.studies.sweep.results import TIMING_COLUMNS, format_value, parse_value

distributed = pytest.importorskip("distributed")

BASE = {"duration": 0.1, "controller": {"type": "idc", "antibacklash": "optimal"}}
FOUR = {"scenario": BASE, "grid": {"rl_margin": [0.5, 1.0],
                                   "controller.antibacklash": ["none", "optimal"]}}


@pytest.fixture(scope="module")
def client2():
    """One 2-worker LocalCluster (processes) shared by the tests of this module."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        yield client


def _client1():
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                       dashboard_address=":0", silence_logs=logging.ERROR)
    return cluster, distributed.Client(cluster)


def _rows(path):
    return read_results(path)[1]


def _metrics(rows):
    """run_id -> the row without the timing columns."""
    return {r["run_id"]: {k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows}


# -------------------------------------------------------------------------- sweep file
def test_parse_and_set_key():
    assert parse_key("runs[1].kp") == ["runs", 1, "kp"]
    assert parse_key("plant.backlash.play_arcmin") == ["plant", "backlash", "play_arcmin"]
    d = {"runs": [{"type": "idc"}, {"type": "smc"}]}
    set_key(d, "runs[1].kp", 5.0)
    set_key(d, "plant.mismatch.mass_scale", 1.1)
    assert d["runs"][1]["kp"] == 5.0 and d["plant"] == {"mismatch": {"mass_scale": 1.1}}
    with pytest.raises(ScenarioError, match="no such entry"):
        set_key(d, "runs[2].kp", 1.0)
    with pytest.raises(ScenarioError, match="malformed key path"):
        parse_key("law..v_max")
    with pytest.raises(ScenarioError, match="a table at runs"):
        set_key({"runs": [1]}, "runs.kp", 1.0)


def test_grid_points_and_ids():
    sw = sweep_from_dict(FOUR)
    assert len(sw) == 4 and sw.keys == ["rl_margin", "controller.antibacklash"]
    assert [p.params for p in sw.points][:2] == [
        {"rl_margin": 0.5, "controller.antibacklash": "none"},
        {"rl_margin": 0.5, "controller.antibacklash": "optimal"}]
    assert len({p.run_id for p in sw.points}) == 4
    other = sweep_from_dict({"scenario": BASE, "grid": {
        "controller": {"antibacklash": ["optimal", "none"]}, "rl_margin": [1.0, 0.5]}})
    assert {p.run_id for p in other.points} == {p.run_id for p in sw.points}  # ids from values
    d = sw.scenario_dict(sw.points[3])
    assert d["rl_margin"] == 1.0 and d["controller"]["antibacklash"] == "optimal"
    assert BASE["controller"]["antibacklash"] == "optimal" and "rl_margin" not in BASE


def test_random_points_are_seeded():
    doc = {"scenario": BASE, "set": {"law.type": "trapezoidal", "law.a_max": 5.0}, "random": {
        "count": 20, "seed": 3, "law.v_max": {"range": [0.2, 0.5]},
        "noise.seed": {"integers": [0, 3]}, "plant.mismatch.mass_scale": {"range": [0.9, 1.1],
                                                                         "log": True},
        "controller.antibacklash": {"choice": ["none", "optimal"]}}}
    a, b = sweep_from_dict(doc), sweep_from_dict(doc)
    assert [p.params for p in a.points] == [p.params for p in b.points]
    c = sweep_from_dict({**doc, "random": {**doc["random"], "seed": 4}})
    assert [p.params for p in a.points] != [p.params for p in c.points]
    vals = [p.params for p in a.points]
    assert all(0.2 <= v["law.v_max"] <= 0.5 and v["noise.seed"] in range(4)
               and 0.9 <= v["plant.mismatch.mass_scale"] <= 1.1 for v in vals)
    assert {v["controller.antibacklash"] for v in vals} == {"none", "optimal"}


@pytest.mark.parametrize("doc, where", [
    ({"scenario": BASE}, "grid"),
    ({"scenario": BASE, "grid": {"rl_marg": [1.0]}}, "grid.rl_marg"),
    ({"scenario": BASE, "grid": {"rl_margin": []}}, "grid.rl_margin"),
    ({"scenario": BASE, "grid": {"rl_margin": 1.0}}, "grid.rl_margin"),
    ({"scenario": BASE, "grid": {"rl_margin": [1.0, 1.0]}}, "grid.rl_margin[1]"),
    ({"scenario": BASE, "grid": {"law": [{}], "law.v_max": [1.0]}}, "grid.law.v_max"),
    ({"scenario": BASE, "random": {"count": 2, "law.v_max": {"range": [2, 1]}}},
     "random.law.v_max.range"),
    ({"scenario": BASE, "random": {"count": 0, "law.v_max": {"range": [1, 2]}}}, "random.count"),
    ({"scenario": BASE, "random": {"count": 2, "law.v_max": {"between": [1, 2]}}},
     "random.law.v_max"),
    ({"scenario": BASE, "grid": {"rl_margin": [1.0]}, "figure": {"x": "law.v_max",
                                                                 "y": "rl_margin"}}, "figure.x"),
    ({"scenario": BASE, "grid": {"controller.kpp": [1.0]}}, "controller.kpp"),
    ({"scenario": {**BASE, "period": -1.0}, "grid": {"rl_margin": [1.0]}}, "scenario.period"),
    ({"scenario": BASE, "grid": {"rl_margin": [1.0]}, "extra": 1}, "extra"),
    ({"scenario": BASE, "grid": {"plan.reserve": [0.1, 0.2]}}, "grid.plan.reserve"),
])
def test_sweep_validation_names_the_key(doc, where):
    with pytest.raises(ScenarioError) as info:
        sweep_from_dict(doc, source="study.toml")
    assert str(info.value).startswith(f"study.toml: {where}")


def test_load_sweep_with_a_scenario_file(tmp_path):
    (tmp_path / "base.toml").write_text('duration = 0.1\n[controller]\ntype = "idc"\n')
    (tmp_path / "s.toml").write_text('scenario = "base.toml"\n[grid]\nlaw.v_max = [0.3, 0.5]\n'
                                     '[set]\nlaw = { type = "trapezoidal", v_max = 0.5, '
                                     'a_max = 5.0 }\n')
    with pytest.raises(ScenarioError, match="overlaps"):
        load_sweep(tmp_path / "s.toml")
    (tmp_path / "s.toml").write_text('scenario = "base.toml"\n[grid]\n"law.v_max" = [0.3, 0.5]\n'
                                     '[set]\nlaw.type = "trapezoidal"\nlaw.a_max = 5.0\n')
    sw = load_sweep(tmp_path / "s.toml")
    assert sw.base["law"] == {"type": "trapezoidal", "a_max": 5.0} and len(sw) == 2
    (tmp_path / "s.toml").write_text('scenario = "missing.toml"\n[grid]\nrl_margin = [1.0]\n')
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_sweep(tmp_path / "s.toml")


# ------------------------------------------------------------------------- results.csv
def test_values_round_trip():
    for v in (None, True, False, 3, -2, 0.1, 1e-300, 2.0 / 3.0, "optimal", [1, 2.5], {"a": 1}):
        assert parse_value(format_value(v)) == v


def test_results_file_appends_whole_rows_and_repairs(tmp_path):
    path = tmp_path / "results.csv"
    rf = ResultsFile(path, ["rl_margin"])
    rf.append([{"run_id": "a", "index": 1, "scenario_run": 0, "rl_margin": 1.0,
                "status": "ok", "error": "", "wall_s": 0.1, "energy_u2": 2.5}])
    rf.append([{"run_id": "b", "index": 0, "scenario_run": None, "rl_margin": 0.5,
                "status": "error", "error": 'bad, "quoted" value', "wall_s": 0.0}])
    rf.append([{"run_id": "c", "index": 2, "scenario_run": 0, "rl_margin": 2.0, "status": "ok",
                "error": "", "wall_s": 0.1, "energy_u2": 1.0, "gap_crossings_1": 3}])
    cols, rows = read_results(path)
    assert cols[-2:] == ["energy_u2", "gap_crossings_1"] and len(rows) == 3
    assert rows[1]["error"] == 'bad, "quoted" value' and rows[1]["energy_u2"] is None
    with pytest.raises(FileExistsError):
        ResultsFile(path, ["rl_margin"])
    with pytest.raises(SweepError, match="another sweep"):
        ResultsFile(path, ["law.v_max"], resume=True)
    with path.open("a") as fh:  # a write cut off in the middle of a line
        fh.write("d,3,0,4.0,o")
    rf = ResultsFile(path, ["rl_margin"], resume=True)
    assert rf.done == {"a", "b", "c"} and path.read_text().endswith("\n")
    rf.sort()
    assert [r["run_id"] for r in _rows(path)] == ["b", "a", "c"]


# ------------------------------------------------------------------------ running on Dask
@pytest.fixture(scope="module")
def four(client2, tmp_path_factory):
    out = tmp_path_factory.mktemp("four")
    sweep = sweep_from_dict(FOUR)
    outcome = run_sweep(sweep, out, client=client2, progress=False)
    write_sweep_figure(outcome, sweep)
    return out, outcome


@pytest.mark.slow
def test_four_runs_on_two_workers(four):
    out, outcome = four
    rows = _rows(out)
    assert len(rows) == 4 and outcome.ok == 4 and outcome.complete
    assert [r["index"] for r in rows] == [0, 1, 2, 3]
    assert {r["status"] for r in rows} == {"ok"}
    ab = {(r["rl_margin"], r["controller.antibacklash"]): r for r in rows}
    assert ab[(1.0, "optimal")]["antibacklash"] == "optimal"
    assert ab[(1.0, "optimal")]["sign_changes_1"] == 0 and "sign_changes_4" in rows[0]
    assert ab[(1.0, "optimal")]["min_margin_nm"] >= 0 > ab[(1.0, "none")]["min_margin_nm"]
    assert (out / "sweep.json").exists() and (out / "sweep.png").exists()


@pytest.mark.slow
def test_one_worker_gives_identical_metrics(four, tmp_path):
    out, _ = four
    cluster, client = _client1()
    try:
        run_sweep(sweep_from_dict(FOUR), tmp_path, client=client, progress=False)
    finally:
        client.close()
        cluster.close()
    assert _metrics(_rows(tmp_path)) == _metrics(_rows(out))


@pytest.mark.slow
def test_failing_run_is_recorded(client2, tmp_path):
    doc = {"scenario": BASE, "grid": {"path.radius": [0.08, 0.6],
                                      "law.v_max": [0.5, -1.0]},
           "set": {"law": {"type": "trapezoidal", "a_max": 5.0}}}
    outcome = run_sweep(sweep_from_dict(doc), tmp_path, client=client2, progress=False)
    rows = {(r["path.radius"], r["law.v_max"]): r for r in _rows(tmp_path)}
    assert len(rows) == 4 and outcome.failed == 3 and outcome.ok == 1
    assert rows[(0.08, 0.5)]["status"] == "ok" and rows[(0.08, 0.5)]["max_error_xy_mm"] > 0
    assert "unreachable" in rows[(0.6, 0.5)]["error"]
    assert rows[(0.08, -1.0)]["error"].startswith("law.v_max: expected a number > 0")
    with pytest.raises(SweepError, match="resume that sweep") as info:
        run_sweep(sweep_from_dict(doc), tmp_path, client=client2, progress=False)
    assert info.value.resumable and "--" not in str(info.value)  # the library names no CLI flag
    again = run_sweep(sweep_from_dict(doc), tmp_path, client=client2, progress=False,
                      resume=True)
    assert again.ran == 0 and again.skipped == 4 and len(_rows(tmp_path)) == 4


@pytest.mark.slow
def test_resume_refuses_a_changed_base(client2, four, tmp_path):
    out, _ = four
    other = sweep_from_dict({**FOUR, "scenario": {**BASE, "duration": 0.05}})
    with pytest.raises(SweepError, match="base scenario"):
        run_sweep(other, out, client=client2, progress=False, resume=True)


@pytest.mark.slow
def test_interrupted_sweep_resumes_every_run_once(client2, tmp_path):
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(
        'per_run_seed = true\n[scenario]\nduration = 0.8\n[scenario.controller]\ntype = "idc"\n'
        '[scenario.noise]\npose = 1e-7\n[grid]\n"controller.antibacklash" = ["none", "optimal"]\n'
        'rl_margin = [0.5, 1.0, 1.5]\n')
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "antibacklash.cli", "sweep", str(sweep_file),
                             "--out", str(out), "--workers", "1"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True, env=env)
    csv = out / "results.csv"
    deadline = time.monotonic() + 90
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if csv.exists() and csv.read_text().count("\n") - 1 >= 2:
                break
            time.sleep(0.02)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    recorded = csv.read_text()
    assert recorded.endswith("\n")
    assert 2 <= recorded.count("\n") - 1 < 6, "the sweep was not interrupted in the middle"
    outcome = run_sweep(load_sweep(sweep_file), out, client=client2, progress=False, resume=True)
    rows = _rows(out)
    assert outcome.skipped >= 2 and outcome.skipped + outcome.ran == 6
    assert sorted(r["index"] for r in rows) == list(range(6))
    assert len({r["run_id"] for r in rows}) == 6 and {r["status"] for r in rows} == {"ok"}


@pytest.mark.slow
def test_cli_sweep_on_a_running_scheduler(client2, tmp_path, capsys):
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text('[scenario]\nduration = 0.05\n[[scenario.runs]]\ntype = "idc"\n'
                          'antibacklash = "none"\n[[scenario.runs]]\ntype = "idc"\n'
                          'antibacklash = "optimal"\n[grid]\nrl_margin = [0.5, 1.0]\n')
    address = client2.scheduler.address
    rc = main(["sweep", str(sweep_file), "--out", str(tmp_path / "o"), "--scheduler", address])
    assert rc == 0
    rows = _rows(tmp_path / "o")
    assert len(rows) == 4 and sorted({r["scenario_run"] for r in rows}) == [0, 1]
    assert "4 ok" in capsys.readouterr().out
    rc = main(["sweep", str(sweep_file), "--out", str(tmp_path / "o"), "--scheduler", address])
    assert rc == 2 and "--resume" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text('[scenario]\nduration = 0.05\n[scenario.controller]\ntype = "idc"\n'
                   '[grid]\n"controller.kpp" = [1.0, 2.0]\n')
    assert main(["sweep", str(bad), "--out", str(tmp_path / "b")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "controller.kpp: " in err


# ---------------------------------------------------------------------------- figure
def _synthetic(keys_values, failed=()):
    import itertools

    keys = list(keys_values)
    rows = []
    for i, combo in enumerate(itertools.product(*keys_values.values())):
        p = dict(zip(keys, combo))
        status = "error" if i in failed else "ok"
        rows.append({"run_id": str(i), "index": i, "scenario_run": 0, **p, "status": status,
                     "max_error_xy_mm": None if status == "error" else 0.01 * (i + 1),
                     "energy_u2": None if status == "error" else 100.0 + i,
                     "gap_crossings_1": 2, "gap_crossings_2": i})
    columns = list(rows[0])
    return columns, rows, keys


@pytest.mark.slow
@pytest.mark.parametrize("grid", [
    {"a": [1.0, 2.0, 3.0], "b": [0.5, 1.0], "c": ["none", "optimal"]},   # heatmaps
    {"a": [1.0, 2.0, 3.0], "c": ["none", "optimal"]},                   # lines
    {"c": ["none", "optimal", "paper"]},                                # bars
    {"a": [1.0, 2.0], "b": [0.5, 1.0], "d": [1, 2], "c": ["x", "y"]},  # scatter per key
])
def test_sweep_figure_modes(tmp_path, grid):
    columns, rows, keys = _synthetic(grid, failed=(1,))
    fig = sweep_figure(columns, rows, keys, tmp_path / "f.png",
                       metrics=["max_error_xy_mm", "gap_crossings", "missing"])
    assert fig is not None and len(fig.axes) >= 2
    assert (tmp_path / "f.png").stat().st_size > 1000
