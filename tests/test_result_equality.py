"""Result and the study results: a short repr, equality by their data (docs/design.md, 8)."""

import dataclasses

import numpy as np
import pytest

from antibacklash.scenario import scenario_from_dict
from antibacklash.simulation import Result, same_data
from antibacklash.studies.paper import experiment


@pytest.fixture(scope="module")
def study():
    sc = scenario_from_dict({"duration": 0.2, "runs": [{"type": "idc", "antibacklash": "optimal"},
                                                       {"type": "gpc", "antibacklash": "none"}]})
    return sc, experiment(sc)


def test_result_repr_is_a_short_summary(study):
    _, exp = study
    res = exp.runs[0]
    text = repr(res)
    assert len(text) < 200 and "\n" not in text
    for part in ("IDC optimal", "4-drive", "201 steps", "0.201 s", "N m", "mm"):
        assert part in text, part
    assert str(res) == text


def test_result_equality_compares_the_data(study, tmp_path):
    sc, exp = study
    a, b = exp.runs
    assert a == a and a != b
    again = experiment(sc)  # a second run of the same scenario: the same data, other timings
    assert again.runs[0] == a
    assert Result.load(a.save(tmp_path / "a")) == a
    moved = dataclasses.replace(a, u=a.u.copy())
    moved.u[100, 2] += 1e-9
    assert moved != a
    assert dataclasses.replace(a, partial=True) != a
    assert (a == "x") is False
    with pytest.raises(TypeError):
        hash(a)


def test_study_results_compare_and_print_short(study):
    sc, exp = study
    again = experiment(sc)
    assert again == exp
    assert dataclasses.replace(exp, runs=exp.runs[:1]) != exp
    text = repr(exp)
    assert text.startswith("Experiment(") and "2 runs" in text and len(text) < 200


def test_same_data_on_nested_values():
    assert same_data({"a": [1.0, np.nan], "wall_s": 1}, {"a": [1, np.nan], "wall_s": 2})
    assert not same_data({"a": np.zeros(3)}, {"a": np.zeros(4)})
    assert not same_data([True], [1])
    assert not same_data({"a": 1}, {"b": 1})


def test_plan_study_compares_and_prints_short():
    from antibacklash.studies.plan import Plan, PlanStudy, PlannedTorques

    t = np.linspace(0.0, 1.0, 5)
    torques = PlannedTorques(t=t, u=np.ones((5, 4)), lo=-np.ones((5, 4)), hi=np.ones((5, 4)),
                             lb=np.full(4, -40.0), ub=np.full(4, 40.0))
    a = PlanStudy(scenario=None, plan=Plan(), document={"provenance": {"date": "x"}, "a": 1},
                  torques=torques)
    b = dataclasses.replace(a, document={"provenance": {"date": "y"}, "a": 1},
                            torques=dataclasses.replace(torques, u=torques.u.copy()))
    assert a == b  # the provenance aside
    b.torques.u[2, 1] = 2.0
    assert a != b
    assert repr(a).startswith("PlanStudy(") and len(repr(a)) < 200
