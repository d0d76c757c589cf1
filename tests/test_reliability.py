"""Nothing lost, nothing silently accepted: bad files and folders, interruption, one run per
output folder (docs/design.md, section 11)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from antibacklash.cli import main
from antibacklash.errors import ArgumentError, UnreachablePoseError


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "antibacklash.cli", *map(str, args)],
                          capture_output=True, text=True, **kw)


@pytest.mark.slow
@pytest.mark.parametrize("command", ["run", "backlash", "plan", "path"])
def test_a_folder_or_a_binary_file_as_scenario_is_one_line(tmp_path, command):
    binary = tmp_path / "b.toml"
    binary.write_bytes(bytes(range(256)))
    for bad, says in ((tmp_path, "is a folder"), (binary, "not a text file")):
        proc = _cli(command, bad, "--out", tmp_path / "o")
        assert proc.returncode == 2, proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1 and says in proc.stderr
        assert str(bad) in proc.stderr


def test_a_binary_robot_or_sweep_file_is_one_line(tmp_path, capsys):
    binary = tmp_path / "b.toml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    assert main(["robot", "show", str(binary), "--out", str(tmp_path / "o")]) == 2
    assert main(["sweep", str(binary), "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all("not a text file" in line for line in err)


def test_an_output_folder_that_cannot_be_is_refused_before_any_work(tmp_path, capsys):
    afile = tmp_path / "f"
    afile.write_text("x")
    t0 = time.perf_counter()
    assert main(["run", "--out", str(afile)]) == 2
    assert main(["run", "--out", str(afile / "sub")]) == 2
    assert main(["backlash", "--out", str(afile)]) == 2
    assert time.perf_counter() - t0 < 5.0  # nothing was simulated
    err = capsys.readouterr().err
    assert "is a file, not a folder" in err and "lies under the file" in err
    assert main(["report", str(tmp_path), "--out", str(tmp_path)]) == 2
    assert "is a folder; give a file name" in capsys.readouterr().err


def test_lb_above_ub_is_a_validation_error(tmp_path, capsys):
    scen = tmp_path / "s.toml"
    scen.write_text("lb = [-1.0, 2.0, -1.0, -1.0]\nub = [1.0, 1.0, 1.0, 1.0]\n")
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 2
    assert "ub: drive 2: lb = 2 N m exceeds ub = 1 N m" in capsys.readouterr().err


def test_far_poses_and_non_finite_velocities_are_typed_errors(robot):
    with pytest.raises(UnreachablePoseError, match="leg 1"):
        robot.dynamics([2.0, 0.0, 0.0], np.zeros(3))
    with pytest.raises(ArgumentError, match="velocity: expected finite values"):
        robot.dynamics(np.zeros(3), [np.nan, 0.0, 0.0])


def _interrupt(args, sig, marker, tmp_path):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "antibacklash.cli", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    seen = ""
    deadline = time.time() + 120
    while marker not in seen and time.time() < deadline:
        line = proc.stderr.readline()
        if not line:
            break
        seen += line
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    return proc.returncode, seen + err


@pytest.mark.slow
@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_an_interrupted_run_writes_what_finished(tmp_path, sig, code):
    out = tmp_path / "o"
    rc, err = _interrupt(["run", "--out", out], sig, "[2/", tmp_path)
    assert rc == code, err
    doc = json.loads((out / "summary.json").read_text())
    assert doc["interrupted"] is True and 2 <= len(doc["runs"]) < 10
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["complete"] is False and "summary.json" in manifest["files"]
    assert (out / "summary.md").read_text().startswith("**PARTIAL: interrupted")


@pytest.mark.slow
def test_an_interrupted_backlash_study_writes_what_finished(tmp_path):
    out = tmp_path / "o"
    rc, err = _interrupt(["backlash", "--play", "1,2", "--out", out], signal.SIGINT, "[2/",
                         tmp_path)
    assert rc == 130, err
    doc = json.loads((out / "summary.json").read_text())
    assert doc["interrupted"] is True and 2 <= len(doc["runs"]) < 18


@pytest.mark.slow
def test_an_output_folder_never_mixes_two_runs(tmp_path):
    scen = tmp_path / "s.toml"
    scen.write_text('duration = 0.05\n[[runs]]\ntype = "idc"\nantibacklash = "none"\n'
                    '[[runs]]\ntype = "idc"\nantibacklash = "optimal"\n')
    out = tmp_path / "o"
    assert main(["backlash", str(scen), "--out", str(out)]) == 0
    assert (out / "deflection.png").exists()
    assert main(["run", str(scen), "--out", str(out)]) == 0
    assert not (out / "deflection.png").exists() and not (out / "tracking_idc.png").exists()
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["command"] == "run" and manifest["complete"] is True
    assert set(manifest["files"]) >= {"summary.json", "summary.md", "fig6_idc.png"}
    assert main(["report", str(out)]) == 0
    assert "deflection" not in (out / "report.html").read_text()


# ------------------------------------------------------------------------------ results.csv
def _results(tmp_path, text):
    path = tmp_path / "results.csv"
    path.write_text(text)
    return path


HEADER = "run_id,index,scenario_run,rl_margin,status,error,wall_s,cpu_s,energy_u2\n"
ROW = "aa11,0,0,1.0,ok,,0.1,0.1,2.5\n"


def test_a_results_header_that_differs_is_never_overwritten(tmp_path):
    from antibacklash.errors import SweepError
    from antibacklash.studies.sweep import ResultsFile

    lost = "run_id,index,scenario_run,status,error,wall_s,cpu_s,energy_u2\n"  # rl_margin lost
    path = _results(tmp_path, lost + ROW)
    before = path.read_text()
    with pytest.raises(FileExistsError):
        ResultsFile(path, ["rl_margin"])
    with pytest.raises(SweepError, match="another sweep's results"):
        ResultsFile(path, ["rl_margin"], resume=True)
    assert path.read_text() == before


def test_garbage_and_repeated_rows_are_reported_by_line_and_not_counted(tmp_path):
    from antibacklash.studies.sweep import ResultsFile

    path = _results(tmp_path, HEADER + ROW + "bb22,x,0,2.0,ok,,0.1,0.1,1.0\n" + ROW
                    + "cc33,2,0,3.0,fine,,0.1,0.1,1.0\n")
    rf = ResultsFile(path, ["rl_margin"], resume=True)
    assert rf.done == {"aa11"}
    reasons = {line: reason for line, _, reason in rf.rejected}
    assert set(reasons) == {3, 4, 5}
    assert "index 'x' is not an integer" in reasons[3] and "a repeat of line 2" in reasons[4]
    assert "status 'fine'" in reasons[5]
    rf.sort()
    kept = (tmp_path / "results.rejected.csv").read_text()
    assert "bb22,x" in kept and "cc33" in kept  # moved aside, not dropped
    assert path.read_text() == HEADER + ROW


@pytest.mark.parametrize("kind", ["binary", "folder"])
def test_a_results_file_that_is_no_text_file_is_named(tmp_path, kind):
    from antibacklash.errors import SweepError
    from antibacklash.studies.sweep import ResultsFile

    path = tmp_path / "results.csv"
    if kind == "binary":
        path.write_bytes(b"\xff\xfe\x00\x01binary")
    else:
        path.mkdir()
    with pytest.raises(SweepError, match=str(path)):
        ResultsFile(path, ["rl_margin"], resume=True)


# --------------------------------------------------------------------- bounds and acceptance
@pytest.mark.parametrize("text, says", [
    ("period = 1e-9\n", "exceed the limit of 2000000"),
    ("period = 10.0\n", "period: 10 s is longer than 0.1 s"),
    ('[path]\nsegments = [{type = "line", start = [0.0, 0.0], end = [1e6, 0.0]}]\n',
     "unreachable for leg"),  # the geometry is checked before 1e9 samples would be made
    ("[output]\nfigures = \"banana\"\n", "output: unknown key"),
])
def test_work_without_bounds_and_unused_keys_are_refused(tmp_path, capsys, text, says):
    scen = tmp_path / "s.toml"
    scen.write_text(text)
    t0 = time.perf_counter()
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 2
    assert time.perf_counter() - t0 < 10.0
    assert says in capsys.readouterr().err


def test_a_random_sweep_beyond_the_run_limit_is_refused(tmp_path, capsys):
    sweep = tmp_path / "w.toml"
    sweep.write_text('scenario = {}\n[random]\ncount = 100000000\nseed = 0\n'
                     '"law.v_max" = { range = [0.2, 0.5] }\n')
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "o")]) == 2
    assert "random.count: 100000000 samples exceed the limit" in capsys.readouterr().err


def test_duration_cuts_the_sampling():
    from antibacklash.trajectory import Path, trapezoidal

    whole = Path.stadium().sample(trapezoidal(0.5, 5.0), 1e-3)
    cut = Path.stadium().sample(trapezoidal(0.5, 5.0), 1e-3, duration=0.25)
    assert len(cut) == 251 and np.array_equal(cut.pose, whole.pose[:251])
    np.testing.assert_array_equal(cut.acceleration, whole.head(0.25).acceleration)


def test_the_path_command_validates_the_whole_scenario(tmp_path, capsys):
    scen = tmp_path / "s.toml"
    scen.write_text('colour = "red"\n')
    assert main(["path", str(scen), "--out", str(tmp_path / "o")]) == 2
    scen.write_text('[controller]\ntype = "idc"\nkp = "high"\n')
    assert main(["path", str(scen), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "colour: unknown key" in err and "controller.kp: expected a gain" in err


@pytest.mark.slow
def test_a_run_that_misses_its_limits_says_so_and_exits_1(tmp_path, capsys):
    scen = tmp_path / "s.toml"
    scen.write_text('duration = 0.1\nlb = -0.5\nub = 0.5\nrl = [-1.0, 1.0, -1.0, 1.0]\n'
                    '[controller]\ntype = "idc"\nantibacklash = "optimal"\n')
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 1
    assert "infeasible at 101 of 101 steps" in capsys.readouterr().err


@pytest.mark.slow
def test_a_run_without_antibacklash_is_judged_on_the_limits_alone(tmp_path, capsys):
    # its sign changes are reported, not a failure; leaving the torque limits is
    scen = tmp_path / "s.toml"
    body = ('duration = 0.1\nlb = {0}\nub = {1}\nrl = [-1.0, 1.0, -1.0, 1.0]\n'
            '[controller]\ntype = "idc"\nantibacklash = "none"\n')
    scen.write_text(body.format(-200.0, 200.0))
    assert main(["run", str(scen), "--out", str(tmp_path / "wide")]) == 0
    err = capsys.readouterr().err
    assert "IDC none" in err and " ok" in err
    scen.write_text(body.format(-0.5, 0.5))
    assert main(["run", str(scen), "--out", str(tmp_path / "tight")]) == 1
    assert "beyond the torque limits" in capsys.readouterr().err


def test_a_default_requirement_no_pattern_can_keep_names_the_best_and_where_it_fails(
        tmp_path, capsys):
    """Without rl the scenario takes the best sign pattern along its path; with limits that no
    pattern fits, it says so before simulating: the best pattern, its first infeasible time
    and drive, and what to change."""
    scen = tmp_path / "s.toml"
    scen.write_text('duration = 0.1\nlb = -0.5\nub = 0.5\n'
                    '[controller]\ntype = "idc"\nantibacklash = "optimal"\n')
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "rl: no sign pattern with a margin of 1 N m can be kept along the path within the " \
           "limits lb and ub: the best, [-1, +1, -1, +1], is missed first at t = 0.000 s by " \
           "drive 1" in err[0]
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


@pytest.mark.slow
def test_the_literal_steps_do_not_fail_the_experiment(tmp_path):
    scen = tmp_path / "s.toml"
    scen.write_text('duration = 0.1\n[[runs]]\ntype = "idc"\nantibacklash = "paper-literal"\n')
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 0


@pytest.mark.slow
def test_backlash_on_a_rigid_scenario_says_it_replaces_the_plant(tmp_path, capsys):
    scen = tmp_path / "s.toml"
    scen.write_text('duration = 0.05\n[plant]\ntype = "rigid"\n'
                    '[controller]\ntype = "idc"\nantibacklash = "optimal"\n')
    assert main(["backlash", str(scen), "--out", str(tmp_path / "o")]) == 0
    assert "plant.type = 'rigid' is replaced by the backlash plant" in capsys.readouterr().err


def test_qp_stays_on_the_solution_set_of_a_badly_conditioned_b():
    from antibacklash.allocation import distribute

    rng = np.random.default_rng(11)
    for _ in range(50):
        B = rng.normal(size=(3, 3)) * (10.0 ** rng.uniform(-5, 5, size=(3, 1)))
        b = B @ rng.normal(scale=5.0, size=3)
        a = distribute(B, b, np.sign(rng.normal(size=3)), "qp")
        np.testing.assert_allclose(a.u, a.u1 + a.N @ a.y2, rtol=0,
                                   atol=1e-12 * max(1.0, np.abs(a.u).max()))


@pytest.mark.slow
def test_an_interrupted_sweep_records_its_state_and_exits_130(tmp_path):
    pytest.importorskip("distributed")
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text('[scenario]\nduration = 0.8\n[scenario.controller]\ntype = "idc"\n'
                          '[grid]\nrl_margin = [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, '
                          '2.25, 2.5, 2.75, 3.0]\n'  # 24 runs: many still queued at the signal
                          '"controller.antibacklash" = ["none", "optimal"]\n')
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "antibacklash.cli", "sweep", str(sweep_file),
                             "--out", str(out), "--workers", "1"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, env=env)
    csv = out / "results.csv"
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and proc.poll() is None:
        if csv.exists() and csv.read_text().count("\n") - 1 >= 2:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "continue with --resume" in err
    state = json.loads((out / "sweep.json").read_text())
    assert state["state"] == "interrupted" and state["rows"] >= 2


def test_a_sweep_key_that_cannot_exist_is_caught_before_any_run(tmp_path, capsys):
    sweep = tmp_path / "w.toml"
    sweep.write_text('scenario = {}\n[grid]\n"runs[5].kp" = [1.0, 2.0]\n')
    t0 = time.perf_counter()
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "o")]) == 2
    assert time.perf_counter() - t0 < 10.0 and not (tmp_path / "o" / "results.csv").exists()
    assert "runs[5].kp: runs[5]: no such entry" in capsys.readouterr().err


def test_an_unreachable_path_names_the_scenario_file(tmp_path, capsys):
    scen = tmp_path / "far.toml"
    scen.write_text('[path]\ntype = "stadium"\ncenter = [0.3, 0.2]\n')
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"{scen}: path: t = " in err and "leg " in err


@pytest.mark.slow
def test_a_ctrl_c_while_the_figures_are_written_keeps_the_summaries(tmp_path, monkeypatch):
    from antibacklash.errors import RunsInterrupted
    from antibacklash.reporting import figures, run_experiment
    from antibacklash.scenario import scenario_from_dict

    sc = scenario_from_dict({"duration": 0.05, "controller": {"type": "idc"}})

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "energy_figure", interrupt)
    with pytest.raises(RunsInterrupted):
        run_experiment(sc, tmp_path, log=lambda text: None)
    assert json.loads((tmp_path / "summary.json").read_text())["runs"]
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["complete"] is False and "figures" in manifest["note"]


def test_a_non_writable_output_folder_is_refused(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys.modules["antibacklash.cli.main"].os, "access",
                        lambda path, mode: False)
    assert main(["run", "--out", str(tmp_path / "o")]) == 2
    assert "not writable" in capsys.readouterr().err


def test_a_ctrl_c_while_the_cluster_starts_is_one_line_and_130(tmp_path, monkeypatch, capsys):
    distributed = pytest.importorskip("distributed")

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(distributed, "LocalCluster", interrupted)
    sweep = tmp_path / "w.toml"
    sweep.write_text('scenario = {duration = 0.05}\n[grid]\nrl_margin = [0.5, 1.0]\n')
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "o"), "--workers", "1"]) == 130
    err = capsys.readouterr().err
    assert "interrupted while the local Dask cluster started" in err and "Traceback" not in err
    assert json.loads((tmp_path / "o" / "sweep.json").read_text())["state"] == "interrupted"


def test_reach_is_checked_on_the_geometry_before_the_sampling(tmp_path, capsys):
    scen = tmp_path / "slow.toml"
    scen.write_text('[path]\ntype = "stadium"\ncenter = [0.45, 0.0]\n'
                    '[law]\ntype = "trapezoidal"\nv_max = 0.0005\na_max = 0.01\n')
    t0 = time.perf_counter()
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 2
    assert time.perf_counter() - t0 < 3.0  # 1.8 million samples were not made
    err = capsys.readouterr().err
    assert "unreachable for leg" in err and f"{scen}: path: t = " in err


@pytest.mark.slow
@pytest.mark.parametrize("text", [
    '[path]\nsegments = [{type = "arc", center = [0.0, 0.0], radius = 1e-9, start_angle = 0.0, '
    'sweep = 6.283185307179586}]\n',
    '[law]\ntype = "trapezoidal"\nv_max = 1e9\na_max = 5.0\n',
])
def test_extreme_paths_and_laws_run_or_fail_with_one_line(tmp_path, text):
    scen = tmp_path / "x.toml"
    scen.write_text('duration = 0.2\n[controller]\ntype = "idc"\nantibacklash = "optimal"\n' + text)
    proc = _cli("run", scen, "--out", tmp_path / "o")
    assert proc.returncode in (0, 1, 2) and "Traceback" not in proc.stderr, proc.stderr
