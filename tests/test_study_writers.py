"""Studies return their results, reporting writes them (docs/design.md, section 10): the
summary a study computes is the one its folder holds, an interruption is written once and then
re-raised, and the old module paths still hold the moved names."""

from __future__ import annotations

import ast
import importlib
import json
import signal
import sys
from pathlib import Path

import pytest

from antibacklash.errors import AntibacklashDeprecationWarning, RunsInterrupted
from antibacklash.reporting import write_experiment_folder, write_then_reraise
from antibacklash.scenario import scenario_from_dict
from antibacklash.studies.paper import Experiment, experiment, summary

SRC = Path(__file__).resolve().parents[1] / "src" / "antibacklash"
SCENARIO = {"duration": 0.05, "runs": [{"type": "idc", "antibacklash": "none"},
                                       {"type": "idc", "antibacklash": "optimal"}]}
#: What reporting may not import (pyproject.toml, the forbidden contract).
FORBIDDEN = ("antibacklash.simulation.loop", "antibacklash.control", "antibacklash.plants",
             "antibacklash.allocation", "antibacklash.timing")


@pytest.fixture(scope="module")
def study():
    return experiment(scenario_from_dict(SCENARIO), log=lambda text: None)


def test_the_experiment_computes_its_summary_and_the_writer_adds_only_file_names(study,
                                                                                  tmp_path):
    assert isinstance(study, Experiment) and not study.interrupted
    assert [m["antibacklash"] for m in study.summary["runs"]] == ["none", "optimal"]
    assert study.penalty == []  # no GPC runs: no penalty study
    assert study.claims()["ours"]  # measured on the summary, not on the folder
    doc = write_experiment_folder(study, tmp_path)
    assert json.loads((tmp_path / "summary.json").read_text()) == doc
    added = set(doc) - set(study.summary)
    assert added == {"results", "figures"}
    assert {k: doc[k] for k in study.summary} == study.summary
    assert doc["results"] == ["runs/01_idc_none", "runs/02_idc_optimal"]
    assert json.loads((tmp_path / "manifest.json").read_text())["complete"] is True


def test_an_interrupted_study_is_written_then_its_interruption_raised(study, tmp_path):
    runs = study.runs[:1]
    sc = study.scenario
    stopped = Experiment(sc, runs, None, summary(sc, runs), interrupted=True,
                         signum=signal.SIGTERM)
    with pytest.raises(RunsInterrupted) as info:
        write_then_reraise(stopped, write_experiment_folder, tmp_path / "a")
    assert info.value.signum == signal.SIGTERM and info.value.results == runs
    doc = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert doc["interrupted"] is True and len(doc["runs"]) == 1
    assert (tmp_path / "a" / "summary.md").read_text().startswith(
        "**PARTIAL: interrupted after 1 of 2 runs.**")
    manifest = json.loads((tmp_path / "a" / "manifest.json").read_text())
    assert manifest["complete"] is False and "interrupted" in manifest["note"]
    # stopped before any run finished: nothing to write, the interruption is raised at once
    empty = Experiment(sc, [], None, {}, interrupted=True, signum=signal.SIGINT)
    with pytest.raises(RunsInterrupted) as info:
        write_then_reraise(empty, write_experiment_folder, tmp_path / "b")
    assert info.value.signum == signal.SIGINT and not (tmp_path / "b").exists()


def test_a_complete_study_is_written_and_nothing_raised(study, tmp_path):
    doc = write_then_reraise(study, write_experiment_folder, tmp_path)
    assert "interrupted" not in doc


@pytest.mark.parametrize("old, new, names", [
    ("antibacklash.studies.backlash", "antibacklash.studies.backlash_study",
     ["run_study", "study_scenario", "study_summary", "at_play", "run_label", "STUDY_RUNS",
      "DEFAULT_PLAYS", "SETTLE", "UNLOAD_RATE"]),
    ("antibacklash.reporting.outputs", "antibacklash.reporting.experiment_writer",
     ["run_experiment", "write_experiment", "summary_markdown", "FIGURE_OF"]),
    ("antibacklash.reporting.outputs", "antibacklash.reporting.backlash_writer",
     ["run_backlash_study", "write_study", "study_markdown"]),
    ("antibacklash.reporting.outputs", "antibacklash.reporting.plan_writer", ["write_plan"]),
    ("antibacklash.reporting.methods", "antibacklash.reporting.methods_writer",
     ["run_method_comparison", "write_method_comparison", "methods_markdown"]),
    ("antibacklash.reporting.methods", "antibacklash.studies.methods",
     ["checks", "NEW_METHODS", "REFERENCE"]),
    ("antibacklash.reporting.sweep", "antibacklash.reporting.sweep_writer",
     ["sweep_figure", "write_sweep_figure", "metric_values", "key_label", "FIGURE_NAME"]),
])
def test_the_old_module_paths_hold_the_moved_names(old, new, names):
    sys.modules.pop(old, None)
    with pytest.warns(AntibacklashDeprecationWarning, match="removed in antibacklash"):
        before = importlib.import_module(old)
    after = importlib.import_module(new)
    for name in names:
        assert getattr(before, name) is getattr(after, name), name
    assert not (SRC.parent / Path(*old.split("."))).with_suffix(".py").exists(), \
        f"{old}: the deprecation table serves it; no file is left at the old path"


def test_the_comparisons_vocabularies_keep_their_old_names():
    from antibacklash.studies import methods

    with pytest.warns(AntibacklashDeprecationWarning, match="COMPARED_METHODS"):
        assert methods.METHODS is methods.COMPARED_METHODS
    with pytest.warns(AntibacklashDeprecationWarning, match="STUDY_CONTROLLERS"):
        assert methods.CONTROLLERS is methods.STUDY_CONTROLLERS
    assert set(methods.COMPARED_METHODS) >= {"none", "optimal", "optimal + unload rate"}


def _imports(file: Path) -> set[str]:
    """The modules a file imports (absolute names; relative imports resolved)."""
    package = "antibacklash." + ".".join(file.relative_to(SRC).with_suffix("").parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(file.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package.rsplit(".", node.level - 1)[0] if node.level else ""
            mod = ".".join(p for p in (base, node.module) if p) if node.level else node.module
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
    return out


@pytest.mark.parametrize("file", sorted((SRC / "reporting").glob("*.py")), ids=lambda p: p.name)
def test_reporting_imports_no_simulation_loop_controller_plant_allocation_or_timing(file):
    bad = sorted(m for m in _imports(file)
                 if any(m == f or m.startswith(f + ".") for f in FORBIDDEN))
    assert not bad, f"{file.name} imports {bad}"
