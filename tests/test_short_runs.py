"""A run cut short (``duration``, ``Reference.head``, a sweep's ``duration``) is the whole run up to
the cut: the reference keeps moving past the cut for the controllers' look-ahead (SMC's next
sample, GPC's prediction horizon), the metrics cover [0, duration] (docs/design.md, section 5)."""

import dataclasses

import numpy as np
import pytest

from antibacklash.control import GPC, IDC, SMC
from antibacklash.plants import RigidPlant
from antibacklash.scenario import scenario_from_dict
from antibacklash.simulation import Result, simulate
from antibacklash.studies.paper import run_all
from antibacklash.trajectory import Path, default_reference, trapezoidal

CUT = 0.6  # s: in the middle of the stadium's first arc, the path at full speed

LAWS = [(IDC, "optimal"), (SMC, "optimal"), (GPC, "none"), (GPC, "preload")]


@pytest.fixture(scope="module")
def full_runs(robot):
    ref = default_reference()
    return ref, {(c.__name__, m): simulate(RigidPlant(robot), c(robot, antibacklash=m), ref)
                 for c, m in LAWS}


def window(result: Result, count: int) -> Result:
    """The first ``count`` samples of a run, with the plant's metrics of those samples."""
    arrays = {f.name: getattr(result, f.name)[:count] for f in dataclasses.fields(result)
              if isinstance(getattr(result, f.name), np.ndarray) and f.name != "rl"}
    return dataclasses.replace(result, **arrays)


def assert_same_run(cut: Result, full: Result):
    n = len(cut)
    part = window(full, n)
    for name in ("pose", "velocity", "reference", "u", "u_min_norm", "y2", "violation"):
        np.testing.assert_allclose(getattr(cut, name), getattr(part, name), rtol=1e-9,
                                   atol=1e-12, err_msg=name)
    np.testing.assert_array_equal(cut.feasible, part.feasible)
    mc, mf = cut.metrics(), part.metrics()
    assert set(mc) == set(mf)
    for key in set(mc) - {"step_time_us_median"}:
        if isinstance(mc[key], float):
            assert mc[key] == pytest.approx(mf[key], rel=1e-9, abs=1e-12), key
        else:
            assert mc[key] == mf[key], key


@pytest.mark.parametrize("law", LAWS, ids=[f"{c.__name__}-{m}" for c, m in LAWS])
def test_head_run_is_the_full_run_over_its_window(robot, full_runs, law):
    ref, full = full_runs
    cls, method = law
    short = ref.head(CUT)
    assert len(short) == 601 and short.duration == pytest.approx(CUT)
    cut = simulate(RigidPlant(robot), cls(robot, antibacklash=method), short)
    assert not cut.partial
    assert cut.metrics()["duration_s"] == pytest.approx(601e-3)
    assert_same_run(cut, full[(cls.__name__, method)])


def test_scenario_duration_keeps_the_motion_going_for_the_look_ahead(full_runs):
    """The scenario route (and so a sweep's ``duration``): the issue's figures at 0.6 s were a
    253 N m SMC peak and a 0.45 mm GPC error against a reference stopping dead at the cut."""
    _, full = full_runs
    sc = scenario_from_dict({"duration": CUT, "runs": [{"type": c.__name__.lower(),
                                                         "antibacklash": m} for c, m in LAWS]})
    assert len(sc.reference) == 601 and sc.reference.lookahead is not None
    for (cls, method), res in zip(LAWS, run_all(sc)):
        assert_same_run(res, full[(cls.__name__, method)])
    smc, gpc = full[("SMC", "optimal")], full[("GPC", "none")]
    m = {k: window(r, 601).metrics() for k, r in (("smc", smc), ("gpc", gpc))}
    assert max(m["smc"]["peak_torque_nm"]) < 30.0
    assert m["gpc"]["max_error_xy_mm"] < 0.02


def test_lookahead_follows_cuts_and_slices():
    path, law = Path.stadium(), trapezoidal(0.5, 5.0)
    full = path.sample(law, 1e-3)
    assert full.lookahead is None
    cut = path.sample(law, 1e-3, duration=CUT)
    assert len(cut) == 601 and len(cut.lookahead) == len(full) - 601
    ext = cut.extended()
    assert ext.lookahead is None
    for name in ("t", "pose", "velocity", "acceleration", "s", "s_dot", "s_ddot"):
        np.testing.assert_array_equal(getattr(ext, name), getattr(full, name))
    # a cut of a cut, a slice with a step, the slice at the end
    again = cut.head(0.1)
    np.testing.assert_array_equal(again.extended().pose, full.pose)
    strided = full[:600:10]
    np.testing.assert_array_equal(strided.extended().t, full.t[::10])
    assert full[:].lookahead is None and full[len(full):].lookahead is None
    # the samples after the cut are neither in the length, the duration nor the CSV
    assert cut.duration == pytest.approx(CUT) and cut.table().shape == (601, 13)
