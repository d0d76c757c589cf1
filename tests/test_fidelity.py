"""The paper's Steps 1-5 as written and as repaired, its claims apart from ours, the GPC penalty
study and the records of the backlash study (docs/design.md, sections 4, 6 and 10)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from property_examples import examples

from antibacklash.allocation import distribute, violation
from antibacklash.control import GPC
from antibacklash.errors import ConfigError
from antibacklash.reporting import run_experiment
from antibacklash.scenario import scenario_from_dict
from antibacklash.studies.paper import claims
from antibacklash.trajectory import default_reference

B_CASE = np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])


def test_paper_literal_follows_the_steps_as_written():
    """Step 4 picks the candidate nearest rl; Step 5 only checks it (no limits: no clipping)."""
    rng = np.random.default_rng(5)
    for _ in range(100):
        b = rng.normal(scale=3.0, size=3)
        rl = rng.choice([-1.0, 1.0], size=4) * rng.uniform(0.1, 2.0, size=4)
        a = distribute(B_CASE, b, rl, method="paper-literal")
        u1 = np.linalg.pinv(B_CASE) @ b
        N = a.N[:, 0]
        flagged = [i for i in range(4) if (rl[i] > 0 and u1[i] < rl[i]) or
                   (rl[i] < 0 and u1[i] > rl[i])]
        if not flagged:
            np.testing.assert_allclose(a.u, u1, atol=1e-12)
            continue
        cands = [u1 + N * (rl[i] - u1[i]) / N[i] for i in flagged]
        best = min(cands, key=lambda U: np.linalg.norm(rl - U))
        np.testing.assert_allclose(a.u, best, atol=1e-9)
        assert a.feasible == (violation(best, rl) <= 1e-9 * max(1.0, np.abs(best).max()))


def test_paper_literal_clips_to_the_limits_only():
    b = np.array([10.0, 10.0, 10.0])
    a = distribute(B_CASE, b, [1.0, 1.0, 1.0, 1.0], method="paper-literal", lb=-3.0, ub=3.0)
    assert not a.feasible and np.all(np.abs(a.u) <= 3.0)
    assert a.residual == pytest.approx(np.linalg.norm(B_CASE @ a.u - b)) and a.residual > 0


@settings(max_examples=examples(200), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1))
def test_repaired_paper_equals_optimal_on_every_feasible_problem(seed):
    """Structural: a candidate that meets every bound is the end of the feasible interval
    nearest 0 (one redundant drive: a 3 x 4 B of rank 3)."""
    rng = np.random.default_rng(seed)
    B = rng.normal(size=(3, 4))
    b = rng.normal(scale=5.0, size=3)
    rl = rng.choice([-1.0, 0.0, 1.0], size=4) * rng.uniform(0.0, 3.0, size=4)
    opt = distribute(B, b, rl, method="optimal")
    paper = distribute(B, b, rl, method="paper")
    if opt.feasible:
        assert paper.feasible
        np.testing.assert_allclose(paper.u, opt.u, rtol=0, atol=1e-9 * max(1, np.abs(opt.u).max()))


def test_the_literal_steps_miss_the_requirement_along_the_default_path(robot):
    ref = default_reference()
    rl = np.array([-1.0, 1.0, -1.0, 1.0])
    missed = worst = 0.0
    ks = range(0, len(ref.t), 10)
    for k in ks:
        f, B = robot.dynamics(ref.pose[k], ref.velocity[k])
        a = distribute(B, ref.acceleration[k] + f, rl, method="paper-literal")
        o = distribute(B, ref.acceleration[k] + f, rl, method="optimal")
        assert o.feasible
        missed += not a.feasible
        worst = max(worst, a.violation)
    assert missed > 0.9 * len(ks) and worst > 10.0


def test_gpc_qp_rejects_unload_rate(robot):
    with pytest.raises(ConfigError, match="unload_rate: has no effect with 'qp'"):
        GPC(robot, antibacklash="qp", unload_rate=1000.0)
    GPC(robot, antibacklash="preload", unload_rate=1000.0)  # there it acts


def _doc(qp_by_lam):
    runs = [{"controller": c, "antibacklash": ab, "max_error_xy_mm": e, "max_error_psi_mrad": 0.01,
             "energy_u2": en, "min_margin_nm": mm, "sign_changes": [0, 0, 0, 0],
             "infeasible_steps": 0}
            for c, ab, e, en, mm in (("idc", "none", 0.0127, 160.0, -13.0),
                                     ("idc", "optimal", 0.0126, 545.0, 0.0),
                                     ("gpc", "none", 0.0111, 157.0, -15.0),
                                     ("gpc", "qp", qp_by_lam[3e-12], 535.0, 0.0))]
    penalty = [row for lam, qp in qp_by_lam.items()
               for row in ({"lam": lam, "antibacklash": "none", "max_error_xy_mm": qp / 2},
                           {"lam": lam, "antibacklash": "qp", "max_error_xy_mm": qp})]
    return {"runs": runs, "gpc_penalty": penalty}


def test_the_qp_claim_states_the_range_of_penalties_where_it_holds():
    groups = claims(_doc({1e-12: 0.0111, 3e-12: 0.0203, 1e-11: 0.0276}))
    text = next(t for ok, t in groups["paper"] if "deficient-rank" in t)
    assert "holds for 3e-12, 1e-11 and fails for 1e-12" in text
    ours = [t for _, t in groups["ours"]]
    assert not any("deficient-rank" in t for t in ours)  # the paper's claim, not ours


def test_the_tracking_claim_is_made_on_the_exact_model_only():
    doc = _doc({3e-12: 0.0203})
    exact = [(ok, t) for ok, t in claims(doc)["ours"] if t.startswith("IDC with")]
    assert exact == [(True, "IDC with the exact model tracks within 0.05 mm (0.0127 mm)")]
    doc["runs"][0]["max_error_position_mm"] = 0.0311  # a task with z: the position error
    exact = [(ok, t) for ok, t in claims(doc)["ours"] if t.startswith("IDC with")]
    assert exact == [(True, "IDC with the exact model tracks within 0.05 mm (0.0311 mm "
                            "max |e_pos|)")]
    for scenario in ({"plant": {"type": "rigid", "mismatch": {"mass_scale": 1.05}}},
                     {"noise": {"pose": 1e-6}}, {"plant": {"type": "backlash"}}):
        doc["scenario"] = scenario  # a plant that is not the model: no claim of the exact model
        assert not any("tracks within" in t for _, t in claims(doc)["ours"]), scenario


def test_a_translation_task_is_judged_on_its_position_and_a_differing_plant_is_named():
    doc = _doc({3e-12: 0.0203})
    for r in doc["runs"]:
        r["max_error_position_mm"] = r["max_error_xy_mm"] * 1.5
    doc["robot"] = {"task": "translation"}
    doc["scenario"] = {"plant": {"type": "rigid", "mismatch": {"mass_scale": 1.05}}}
    doc["torque_agreement"] = [{"group": "none", "a": "idc none", "b": "gpc none",
                                "rms_relative": 0.134, "peak_difference_nm": 9.7}]
    groups = claims(doc)
    null = next(t for _, t in groups["ours"] if "null-space torque" in t)
    assert null == ("IDC optimal: the null-space torque leaves the tracking unchanged (max e_pos "
                    "x0.992, tolerance 5%)")  # no angle: the task has none
    agree = next((ok, t) for ok, t in groups["paper"] if "do not differ" in t)
    assert not agree[0] and agree[1].endswith(
        "; on a plant that is not the model (masses 1.05 times the model's), which IDC does not "
        "correct)")


@pytest.mark.slow
def test_the_experiment_records_claims_in_two_groups_and_the_penalty_study(tmp_path):
    sc = scenario_from_dict({"duration": 0.1, "runs": [
        {"type": "idc", "antibacklash": "none"}, {"type": "idc", "antibacklash": "optimal"},
        {"type": "idc", "antibacklash": "paper"}, {"type": "idc", "antibacklash": "paper-literal"},
        {"type": "gpc", "antibacklash": "none"}, {"type": "gpc", "antibacklash": "qp"}]})
    doc = run_experiment(sc, tmp_path, log=lambda text: None)
    assert set(doc["claims"]) == {"paper", "ours"}
    lams = {r["lam"] for r in doc["gpc_penalty"]}
    assert len(lams) >= 5 and {r["antibacklash"] for r in doc["gpc_penalty"]} == {"none", "qp"}
    readings = {r["antibacklash"]: r["max_difference_to_optimal_nm"] for r in doc["paper_steps"]}
    assert readings["paper"] == 0.0 and readings["paper-literal"] > 1.0
    text = (tmp_path / "summary.md").read_text()
    assert "## The paper's claims, measured" in text and "## Our claims" in text
    assert "as written and as repaired" in text and (tmp_path / "gpc_penalty.png").exists()
