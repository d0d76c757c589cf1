"""What a newcomer meets on the command line: output folders, one numbering, markers for what does
not apply, the plan's limits, the compile notice, the bare ``robot`` command, file modes."""

import hashlib
import importlib.metadata
import io
import json
import pickle
import stat
import sys

import pytest

from antibacklash import kernel_cache
from antibacklash.cli import main
from antibacklash.cli.main import _load_robot, build_parser, run_folder
from antibacklash.reporting.folder import OutputFolder

SCENARIO = """duration = 0.05
[[runs]]
type = "idc"
antibacklash = "none"
[[runs]]
type = "idc"
antibacklash = "optimal"
"""


def test_run_folder_follows_the_scenario():
    assert run_folder(None) == "out/run"
    assert run_folder("examples/scenario_5rrr.toml") == "out/scenario_5rrr"
    assert build_parser().parse_args(["run"]).out is None  # resolved by the command


@pytest.mark.slow
def test_run_outputs_number_from_1_mark_what_does_not_apply_and_list_the_report(
        tmp_path, capsys, monkeypatch):
    (tmp_path / "short.toml").write_text(SCENARIO)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "short.toml"]) == 0
    capsys.readouterr()
    out = tmp_path / "out" / "short"
    doc = json.loads((out / "summary.json").read_text())
    none, held = doc["runs"]
    assert none["infeasible_steps"] is None and held["infeasible_steps"] == 0
    assert none["duration_s"] == doc["scenario"]["duration_s"] == pytest.approx(0.051)
    assert sorted(p.name for p in (out / "runs").iterdir()) == ["01_idc_none", "02_idc_optimal"]
    assert "| - |" in (out / "summary.md").read_text()
    mode = stat.S_IMODE((out / "manifest.json").stat().st_mode)
    assert mode == stat.S_IMODE((out / "summary.json").stat().st_mode)
    assert main(["report", str(out)]) == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert "report.html" in manifest["files"]
    OutputFolder(out, "run").close(complete=True)  # as the next run there: the report goes
    assert not (out / "report.html").exists()
    assert main(["animate", "short.toml", "--run", "3", "--out", "a.gif"]) == 2
    assert "expected a run number 1..2" in capsys.readouterr().err


def test_bare_robot_command_prints_its_help(capsys):
    assert main(["robot"]) == 2
    err = capsys.readouterr().err
    assert "show" in err and err.strip().splitlines()[-1] == (
        "antibacklash: error: robot: give a subcommand (show); --help says more")
    assert "required" not in err


def test_robot_show_of_a_scenario_shows_its_robot(capsys):
    assert _load_robot("examples/scenario_5rrr.toml").n == 5
    assert ("examples/scenario_5rrr.toml is a scenario file: showing its robot file "
            "robots/5-RRR.toml") in capsys.readouterr().err
    assert _load_robot("examples/scenario.toml").n == 4
    assert "showing the built-in robot" in capsys.readouterr().err
    assert _load_robot("examples/robots/5-RRR.toml").n == 5
    assert capsys.readouterr().err == ""


def test_plan_limits_from_the_command_line(capsys):
    from antibacklash.cli.main import _with_limits

    args = build_parser().parse_args(["plan", "--lb", "-40", "--ub", "40"])
    scenario = _with_limits(args)
    assert scenario.lb == -40.0 and scenario.ub == 40.0
    assert main(["plan", "--lb", "1,2", "--ub", "40", "--out", "/nonexistent/x"]) == 2
    assert capsys.readouterr().err.strip() == (
        "antibacklash: error: --lb: expected a list of 4 numbers, got [1.0, 2.0]")
    assert main(["plan", "--lb", "x"]) == 2
    assert "expected a torque in N m" in capsys.readouterr().err


def test_compile_notice_only_for_a_cold_cache_and_not_quiet(tmp_path, monkeypatch):
    assert not kernel_cache.cache_is_cold()  # this checkout's kernels were loaded by now
    source = tmp_path / "kernels.py"
    source.write_text("")
    monkeypatch.delenv("NUMBA_DISABLE_JIT", raising=False)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "nowhere"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "nowhere"))
    assert kernel_cache.cache_is_cold(source, "dynamics_packed")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    tag = f"py{sys.version_info.major}{sys.version_info.minor}"
    index = cache / f"kernels.dynamics_packed-12.{tag}.nbi"

    def write_index(version, source_text):  # as Numba writes it: version, (stamp, overloads)
        with index.open("wb") as fh:
            pickle.dump(version, fh)
            fh.write(pickle.dumps((hashlib.sha256(source_text.encode()).digest(), {})))

    numba_version = importlib.metadata.version("numba")
    write_index(numba_version, "")
    assert not kernel_cache.cache_is_cold(source, "dynamics_packed")
    source.write_text("x = 1\n")  # the source changed: Numba compiles again
    assert kernel_cache.cache_is_cold(source, "dynamics_packed")
    write_index(numba_version, "x = 1\n")
    assert not kernel_cache.cache_is_cold(source, "dynamics_packed")
    write_index("0.1.0", "x = 1\n")  # another Numba's cache
    assert kernel_cache.cache_is_cold(source, "dynamics_packed")

    monkeypatch.setattr(kernel_cache, "cache_is_cold", lambda: True)
    for argv, shown in ((["/venv/bin/antibacklash", "backlash"], True),
                        (["-m"], True),
                        (["/venv/bin/antibacklash", "-q", "backlash"], False),
                        (["/venv/bin/antibacklash", "backlash", "--quiet"], False),
                        (["script.py"], False)):
        stream = io.StringIO()
        assert kernel_cache.notice_if_cold(argv, stream)
        assert stream.getvalue() == (kernel_cache.NOTICE + "\n" if shown else ""), argv
    monkeypatch.setattr(kernel_cache, "cache_is_cold", lambda: False)
    stream = io.StringIO()
    assert not kernel_cache.notice_if_cold(["antibacklash"], stream) and not stream.getvalue()


def test_backlash_progress_line_names_the_unload_rate():
    from antibacklash.studies.backlash_study import _log_run

    class Run:
        partial, message = False, ""
        info = {"controller": "idc", "antibacklash": "optimal", "unload_rate": 1000.0}

        def metrics(self):
            return {"controller": "idc", "antibacklash": "optimal", "max_error_xy_mm": 0.01,
                    "gap_crossings": [0, 0, 0, 0], "infeasible_steps": 0, "steps": 10,
                    "partial": False}

    lines = []
    _log_run(lines.append, 2, 9, 3.0, Run(), 0.5, False)
    Run.info = {"controller": "idc", "antibacklash": "optimal"}
    _log_run(lines.append, 3, 9, 3.0, Run(), 0.5, False)
    assert "IDC optimal + unload rate" in lines[0] and "unload" not in lines[1]
    assert lines[0].startswith("[2/9] ")
