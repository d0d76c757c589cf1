"""The package as a library for notebooks and papers: results saved and reloaded, tables,
figures on the caller's axes, provenance, reproducible output folders, the command-line
conventions (--version, -v/-q, --format)."""

import ast
import contextlib
import io
import json
import subprocess
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure

from antibacklash import __version__
from antibacklash.cli import main
from antibacklash.control import IDC
from antibacklash.errors import ArgumentError, ResultFileError
from antibacklash.plants import RigidPlant
from antibacklash.simulation import METRICS, Result, run_metrics, simulate
from antibacklash.trajectory import default_reference

SRC = Path(__file__).resolve().parents[1] / "src" / "antibacklash"
SHORT = ('duration = 0.2\n[[runs]]\ntype = "idc"\nantibacklash = "none"\n'
         '[[runs]]\ntype = "idc"\nantibacklash = "optimal"\n'
         '[[runs]]\ntype = "gpc"\nantibacklash = "qp"\n')


@pytest.fixture(scope="module")
def run_pair(robot):
    ref = default_reference().head(0.2)
    return {ab: simulate(RigidPlant(robot), IDC(robot, antibacklash=ab), ref)
            for ab in ("none", "optimal")}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """One ``antibacklash -q run`` of SHORT with its figures in png, pdf and svg: the folder the
    rerun, the animation, the report and the format tests read (none of them writes into it);
    what it wrote on stderr lies beside it, in ``stderr.txt``, for the quiet test."""
    root = tmp_path_factory.mktemp("short")
    scen = root / "short.toml"
    scen.write_text(SHORT)
    out = root / "first"
    err = io.StringIO()
    with contextlib.redirect_stderr(err):  # the command's log handler writes to sys.stderr
        assert main(["-q", "run", str(scen), "--out", str(out), "--format", "png,pdf,svg"]) == 0
    (root / "stderr.txt").write_text(err.getvalue())
    return out


def _metrics(doc_runs):
    """The run metrics that do not depend on the machine's speed."""
    return [{k: v for k, v in m.items() if k != "step_time_us_median"} for m in doc_runs]


# ------------------------------------------------------------------------------------ results
def test_a_saved_result_loads_back_with_the_same_arrays_and_metrics(run_pair, robot, tmp_path):
    res = run_pair["optimal"]
    folder = res.save(tmp_path / "r", robot=robot)
    again = Result.load(folder)
    for name in ("t", "pose", "velocity", "reference", "u", "u_min_norm", "y2", "feasible",
                 "violation", "drive_velocity", "step_time", "rl"):
        assert np.array_equal(getattr(again, name), getattr(res, name)), name
    assert again.period == res.period and again.partial is False
    assert again.metrics() == json.loads(json.dumps(res.metrics()))
    assert Result.load(folder / "result.npz").metrics() == again.metrics()  # the file works too
    meta = json.loads((folder / "result.json").read_text())
    assert meta["robot"] == robot.to_dict()
    assert meta["provenance"]["antibacklash"] == __version__


def test_load_names_the_file_it_cannot_read(tmp_path):
    with pytest.raises(ResultFileError, match="result.npz"):
        Result.load(tmp_path)
    np.savez(tmp_path / "result.npz", t=np.zeros(3))
    with pytest.raises(ResultFileError, match="missing pose"):
        Result.load(tmp_path)


def test_csv_and_dataframe_number_the_drives_from_one_with_units(run_pair, tmp_path):
    pd = pytest.importorskip("pandas")
    res = run_pair["optimal"]
    df = res.to_dataframe()
    assert isinstance(df, pd.DataFrame) and len(df) == len(res)
    assert [f"u{i}_Nm" for i in (1, 2, 3, 4)] == [c for c in df.columns if c[:1] == "u"
                                                   and c[1].isdigit()]
    assert "u0_Nm" not in df.columns and "y2_1_Nm" in df.columns
    assert np.array_equal(df["u3_Nm"].to_numpy(), res.u[:, 2])  # drive 3 is column 2
    assert np.allclose(df["err_psi_rad"], res.error[:, 2])
    assert df.attrs["units"]["u1_Nm"] == "N m" and df.attrs["units"]["t_s"] == "s"
    assert df.attrs["metrics"]["sign_changes"] == [0, 0, 0, 0]
    res.save(tmp_path)
    header = (tmp_path / "result.csv").read_text().splitlines()[0].split(",")
    assert header == list(df.columns)
    table = np.loadtxt(tmp_path / "result.csv", delimiter=",", skiprows=1)
    assert np.allclose(table[:, header.index("u4_Nm")], res.u[:, 3], rtol=1e-9, atol=1e-12)


def test_to_dataframe_without_pandas_says_how_to_install_it(run_pair, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match=r"antibacklash\[dataframe\]"):
        run_pair["none"].to_dataframe()


def test_metrics_mapping_documents_every_metric(run_pair):
    assert set(run_metrics(run_pair["none"])) == set(METRICS)
    assert all(isinstance(unit, str) and text for unit, text in METRICS.values())


# ------------------------------------------------------------------------------------ figures
def test_no_library_module_chooses_the_matplotlib_backend():
    for path in SRC.rglob("*.py"):
        if "cli" in path.parts:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                assert not (node.func.attr == "use" and getattr(node.func.value, "id", "")
                            == "matplotlib"), path
            if isinstance(node, ast.ImportFrom) and node.module == "matplotlib":
                assert "pyplot" not in [a.name for a in node.names], path
            if isinstance(node, ast.Import):
                assert "matplotlib.pyplot" not in [a.name for a in node.names], path


def test_plots_draw_into_the_given_axes_and_save_only_with_a_path(run_pair, tmp_path,
                                                                 monkeypatch):
    monkeypatch.chdir(tmp_path)
    backend = matplotlib.get_backend()
    fig = Figure()
    ax1, ax2 = fig.subplots(2, 1)
    assert run_pair["optimal"].plot("torques", ax=ax1) is fig
    assert run_pair["optimal"].plot("tracking", ax=ax2) is fig
    assert len(ax1.get_lines()) >= 4 and "N m" in ax1.get_ylabel() and "$" in ax1.get_ylabel()
    assert "mm" in ax2.get_ylabel() and "$t$" in ax2.get_xlabel()
    legend = ax1.get_legend()
    assert legend is not None and legend.get_bbox_to_anchor().x0 > ax1.bbox.x1 - 1  # off the data
    alone = run_pair["none"].plot("orientation")
    assert isinstance(alone, Figure) and alone is not fig
    assert list(tmp_path.iterdir()) == []  # nothing saved without a path
    run_pair["none"].plot("torques", path=tmp_path / "u.svg", drives=[2, 4])
    assert (tmp_path / "u.svg").read_text().lstrip().startswith("<?xml")
    with pytest.raises(ArgumentError, match="kind"):
        run_pair["none"].plot("energy")
    with pytest.raises(ArgumentError, match="drives"):
        run_pair["none"].plot("torques", drives=[0])
    assert matplotlib.get_backend() == backend


def test_figure_functions_return_a_figure_and_take_fig_or_ax(run_pair, tmp_path):
    from antibacklash.reporting import figures

    free, held = run_pair["none"], run_pair["optimal"]
    given = Figure(layout="constrained")
    assert figures.torques_figure(free, held, fig=given) is given
    assert len(given.axes) == 4 and given.legends  # one legend for the figure, below the panels
    assert "Fig." not in given.get_suptitle()  # the figure number is the file name's
    fig = figures.tracking_figure([free, held], tmp_path / "t.pdf", title="IDC")
    assert isinstance(fig, Figure) and (tmp_path / "t.pdf").read_bytes()[:4] == b"%PDF"
    ax = Figure().add_subplot()
    doc = {"runs": [dict(m, play_arcmin=p) for p in (1.0, 2.0) for m in (free.metrics(),)]}
    assert figures.error_vs_play_figure(doc, ax=ax) is ax.figure
    assert "N$^2$m$^2$s" in figures.energy_figure([free, held]).axes[0].get_ylabel()


# ------------------------------------------------------------------------ output folders
@pytest.mark.slow
def test_a_rerun_of_the_saved_scenario_reproduces_its_metrics(short_run, tmp_path):
    first, second = short_run, tmp_path / "second"
    saved = first / "scenario.toml"
    tomllib.loads(saved.read_text())  # a TOML file
    assert main(["-q", "run", str(saved), "--out", str(second)]) == 0
    a = json.loads((first / "summary.json").read_text())
    b = json.loads((second / "summary.json").read_text())
    assert _metrics(a["runs"]) == _metrics(b["runs"]) and len(a["runs"]) == 3
    # every run's time series is in the folder, listed in the manifest, and loads back
    manifest = json.loads((first / "manifest.json").read_text())["files"]
    for name, m in zip(a["results"], a["runs"]):
        assert f"{name}/result.npz" in manifest
        loaded = Result.load(first / name).metrics()
        assert _metrics([loaded]) == _metrics([m])
    prov = a["provenance"]
    assert prov["antibacklash"] == __version__ and prov["command"].startswith("antibacklash -q run")
    assert set(prov["versions"]) >= {"numpy", "scipy", "numba", "daqp", "dask"}
    assert all(prov["versions"][k] for k in ("numpy", "scipy", "numba", "daqp", "dask"))
    assert isinstance(a["scenario"]["law"], dict) and isinstance(a["scenario"]["path"], dict)


@pytest.mark.slow
def test_a_rerun_reproduces_the_backlash_study_at_each_play(tmp_path):
    scen = tmp_path / "bl.toml"
    scen.write_text('duration = 0.08\nsettle = 0.02\n[[runs]]\ntype = "idc"\n'
                    'antibacklash = "optimal"\nunload_rate = 1000.0\n')
    out = tmp_path / "bl"
    assert main(["-q", "backlash", str(scen), "--play", "1,4", "--out", str(out)]) in (0, 1)
    doc = json.loads((out / "summary.json").read_text())
    for name, play in (("scenario.toml", 1.0), ("scenario_play4.toml", 4.0)):
        again = tmp_path / f"again-{play:g}"
        main(["-q", "run", str(out / name), "--out", str(again)])
        rerun = json.loads((again / "summary.json").read_text())["runs"]
        study = [{k: v for k, v in m.items() if k not in ("play_arcmin", "unload_rate",
                                                          "plant_parameters")}
                 for m in doc["runs"] if m["play_arcmin"] == play]
        assert _metrics(rerun) == _metrics(study), name


@pytest.mark.slow
def test_animate_draws_a_saved_run_without_simulating(short_run, tmp_path, monkeypatch):
    from antibacklash.scenario import Scenario

    out = short_run

    def no_simulation(*args, **kwargs):
        raise AssertionError("simulated again")
    monkeypatch.setattr(Scenario, "simulate", no_simulation)
    gif = tmp_path / "saved.gif"
    assert main(["-q", "animate", "--result", str(out / "runs" / "02_idc_optimal"),
                 "--out", str(gif), "--fps", "10"]) == 0
    assert gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    assert main(["animate", "--result", str(tmp_path), "--out", str(gif)]) == 2


def test_sweep_json_and_report_carry_the_provenance(tmp_path):
    distributed = pytest.importorskip("distributed")
    import logging

    from antibacklash.reporting.report import build_report
    from antibacklash.studies.sweep import run_sweep, sweep_from_dict

    sweep = sweep_from_dict({"scenario": {"duration": 0.03, "controller": {"type": "idc"}},
                             "grid": {"rl_margin": [0.5, 1.0]}})
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        run_sweep(sweep, tmp_path, client=client, progress=False)
    doc = json.loads((tmp_path / "sweep.json").read_text())
    assert doc["provenance"]["antibacklash"] == __version__
    assert tomllib.loads((tmp_path / "scenario.toml").read_text())["runs"][0]["type"] == "idc"
    text = build_report(tmp_path)
    assert "Provenance" in text and doc["provenance"]["versions"]["numba"] in text


@pytest.mark.slow
def test_report_headers_are_readable_with_units_and_hold_no_reprs(short_run):
    from antibacklash.reporting.report import build_report

    text = build_report(short_run)
    assert "max |e_xy| [mm]" in text and "energy u.u [N²m²s]" in text
    assert ">max_error_xy_mm<" not in text  # the raw key only as a tooltip
    assert "Path(" not in text and "trapezoidal(" not in text
    assert "Provenance" in text and "antibacklash -q run" in text


# ------------------------------------------------------------------------ command line
def test_version_comes_from_the_installed_metadata(capsys):
    assert __version__ == metadata.version("antibacklash")
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"antibacklash {__version__}"
    proc = subprocess.run([sys.executable, "-m", "antibacklash", "--version"],
                          capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == f"antibacklash {__version__}"


@pytest.mark.slow
def test_quiet_and_verbose_set_the_level_of_the_library_log(short_run, tmp_path, capsys):
    scen = tmp_path / "short.toml"
    scen.write_text(SHORT)
    assert main(["run", str(scen), "--out", str(tmp_path / "a")]) == 0
    assert "[1/3] IDC" in capsys.readouterr().err  # the progress lines, through logging
    quiet = (short_run.parent / "stderr.txt").read_text()  # `-q run` of the same scenario
    assert "[1/3]" not in quiet
    assert main(["run", str(scen), "-q", "--out", str(tmp_path / "b")]) == 0  # after it too
    assert "[1/3]" not in capsys.readouterr().err
    import logging
    assert not logging.getLogger("antibacklash").handlers  # the command's handler is gone


@pytest.mark.slow
def test_format_writes_each_figure_in_each_type(short_run, tmp_path):
    out = short_run  # written with --format png,pdf,svg
    for stem in ("fig3_trajectory", "fig5_torques", "fig6_idc", "energy"):
        for kind in ("png", "pdf", "svg"):
            assert (out / f"{stem}.{kind}").stat().st_size > 0, (stem, kind)
    listed = (out / "summary.md").read_text().split("Figures: ")[1].split("\n")[0]
    for name in (p.name for p in out.iterdir() if p.suffix in (".png", ".pdf", ".svg")):
        assert f"`{name}`" in listed, name  # the summary names each figure written, no other
    assert listed.count("`") == 2 * len([p for p in out.iterdir()
                                         if p.suffix in (".png", ".pdf", ".svg")])
    scen = tmp_path / "short.toml"
    scen.write_text(SHORT)
    assert main(["run", str(scen), "--out", str(tmp_path / "o"), "--format", "bmp"]) == 2
