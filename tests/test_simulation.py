"""The closed-loop simulator: results, partial runs, noise, mismatch, the two plants."""

import json
import warnings

import numpy as np
import pytest

from antibacklash.control import IDC, SMC
from antibacklash.errors import ArgumentError
from antibacklash.plants import MixedPlant, RigidPlant
from antibacklash.simulation import simulate
from antibacklash.trajectory import default_reference


@pytest.fixture(scope="module")
def ref():
    return default_reference().head(0.3)


def test_result_arrays_and_identity(robot, ref):
    res = simulate(RigidPlant(robot), IDC(robot, antibacklash="optimal"), ref)
    n = len(ref.t)
    assert res.u.shape == (n, 4) and res.pose.shape == (n, 3) and res.y2.shape == (n, 1)
    assert np.allclose(res.error, res.pose - ref.pose)
    # u = u_min_norm + N y2 with the null-space vector: the difference is orthogonal to B's rows
    for k in range(0, n, 37):
        _, b = robot.dynamics(res.pose[k], res.velocity[k])
        assert np.allclose(b @ (res.u[k] - res.u_min_norm[k]), 0.0, atol=1e-9)
    assert (res.step_time > 0).all()


def test_diverging_run_is_partial_and_saved_as_such(robot, ref, tmp_path):
    bad_model = robot.replace(platform_mass=0.05)  # a grossly wrong model with high gains
    with pytest.warns(RuntimeWarning, match="partial"):
        res = simulate(RigidPlant(robot), IDC(bad_model, kp=4e6, kd=4e3), ref, divergence_limit=1e-3)
    assert res.partial and "step" in res.message
    assert 0 < len(res) < len(ref.t)
    res.save(tmp_path)
    assert json.loads((tmp_path / "result.json").read_text())["partial"] is True
    assert (tmp_path / "result.csv").read_text().startswith("# PARTIAL RESULT")
    data = np.load(tmp_path / "result.npz")
    assert data["u"].shape[0] == len(res) and bool(data["partial"])


def test_noise_is_seeded(robot, ref):
    noise = {"pose": 2e-6, "velocity": 1e-4}
    a = simulate(RigidPlant(robot), IDC(robot), ref, noise=noise, seed=3)
    b = simulate(RigidPlant(robot), IDC(robot), ref, noise=noise, seed=3)
    c = simulate(RigidPlant(robot), IDC(robot), ref, noise=noise, seed=4)
    clean = simulate(RigidPlant(robot), IDC(robot), ref)
    assert np.array_equal(a.u, b.u)
    assert not np.array_equal(a.u, c.u)
    assert a.metrics()["max_error_xy_mm"] > clean.metrics()["max_error_xy_mm"]


def test_model_mismatch_degrades_but_antibacklash_still_holds(robot, ref):
    plant_robot = robot.replace(platform_mass=1.2, m2=1.1)
    exact = simulate(RigidPlant(robot), SMC(robot, antibacklash="optimal"), ref).metrics()
    wrong = simulate(RigidPlant(plant_robot), SMC(robot, antibacklash="optimal"), ref).metrics()
    assert wrong["max_error_xy_mm"] > exact["max_error_xy_mm"]
    assert wrong["min_margin_nm"] >= 0


@pytest.mark.slow
def test_rigid_and_mixed_plants_agree_in_closed_loop(robot):
    ref = default_reference().head(0.12)
    a = simulate(RigidPlant(robot), IDC(robot, antibacklash="optimal"), ref)
    b = simulate(MixedPlant(robot), IDC(robot, antibacklash="optimal"), ref)
    assert np.abs(a.pose - b.pose).max() < 1e-9


def test_save_writes_csv_npz_json(robot, ref, tmp_path):
    res = simulate(RigidPlant(robot), IDC(robot), ref)
    res.save(tmp_path)
    header = (tmp_path / "result.csv").read_text().splitlines()[0]
    assert header.startswith("t_s,x_m,y_m,psi_rad") and "u3_Nm" in header
    meta = json.loads((tmp_path / "result.json").read_text())
    assert meta["partial"] is False and meta["metrics"]["controller"] == "idc"


def test_unknown_noise_key(robot, ref):
    with pytest.raises(ArgumentError, match="noise"):
        with warnings.catch_warnings():
            simulate(RigidPlant(robot), IDC(robot), ref, noise={"angle": 1.0})


def test_settle_runs_at_rest_first_and_returns_the_reference_span(robot):
    ref = default_reference().head(0.1)
    res = simulate(RigidPlant(robot), IDC(robot), ref, settle=0.05)
    assert len(res) == len(ref.t) and res.t[0] == pytest.approx(ref.t[0])
    assert np.allclose(res.reference, ref.pose)
    with pytest.raises(ValueError, match="settle"):
        simulate(RigidPlant(robot), IDC(robot), default_reference()[500:600], settle=0.01)


def test_should_stop_ends_the_run_as_partial(robot, ref):
    calls = []

    def stop():
        calls.append(1)
        return len(calls) >= 2  # asked at samples 0 and 100: stop at 100

    with pytest.warns(RuntimeWarning, match="interrupted at step 100"):
        res = simulate(RigidPlant(robot), IDC(robot), ref, should_stop=stop)
    assert res.partial and len(res) == 101 and np.isfinite(res.u).all()
