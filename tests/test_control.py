"""The controllers and the paper's claims, on a short piece of the default path."""

import numpy as np
import pytest
import qpsolvers

from antibacklash.control import GPC, IDC, SMC, default_rl
from antibacklash.control.gpc import horizon_matrix
from antibacklash.simulation import simulate
from antibacklash.trajectory import default_reference

RL = np.array([-1.0, 1.0, -1.0, 1.0])


@pytest.fixture(scope="module")
def short_reference():
    # The last 0.45 s: the end of the second half circle, the last line, the deceleration and
    # the stop, starting in motion; the minimum-norm torques change sign in this part (see
    # test_min_norm_torques_change_sign) and the largest tracking errors of the path occur here.
    return default_reference()[1450:]


@pytest.fixture(scope="module")
def runs(robot_module, short_reference):
    specs = [(IDC, "none"), (IDC, "optimal"), (IDC, "paper"), (SMC, "none"), (SMC, "optimal"),
             (SMC, "paper"), (GPC, "none"), (GPC, "qp"), (GPC, "preload")]
    out = {}
    for cls, ab in specs:
        res = simulate(robot_module, short_reference, cls(robot_module, antibacklash=ab, rl=RL))
        assert not res.partial, res.message
        out[(cls.name, ab)] = res.metrics()
    return out


@pytest.fixture(scope="module")
def robot_module():
    from antibacklash.robot import Robot

    return Robot.default()


def test_default_rl_is_the_papers(robot):
    assert default_rl(robot).tolist() == RL.tolist()


def test_min_norm_torques_change_sign(runs):
    assert all(c > 0 for c in runs[("idc", "none")]["sign_changes"])
    assert runs[("idc", "none")]["min_margin_nm"] < 0


@pytest.mark.parametrize("ctl", ["idc", "smc"])
@pytest.mark.parametrize("ab", ["optimal", "paper"])
def test_idc_smc_antibacklash_keeps_signs_and_tracking(runs, ctl, ab):
    m, base = runs[(ctl, ab)], runs[(ctl, "none")]
    assert m["min_margin_nm"] >= 0
    assert m["sign_changes"] == [0, 0, 0, 0]
    assert m["infeasible_steps"] == 0
    assert m["max_error_xy_mm"] == pytest.approx(base["max_error_xy_mm"], rel=0.05)
    assert 1.5 <= m["energy_u2"] / base["energy_u2"] <= 20
    # an internal (null-space) torque does no work: the mechanical energy is unchanged
    assert m["energy_mech"] == pytest.approx(base["energy_mech"], rel=1e-2)


def test_optimal_never_costs_more_than_paper(runs):
    for ctl in ("idc", "smc"):
        assert runs[(ctl, "optimal")]["energy_u2"] <= runs[(ctl, "paper")]["energy_u2"] * (1 + 1e-9)


def test_gpc_qp_keeps_signs_but_tracks_worse(runs):
    qp = runs[("gpc", "qp")]
    assert qp["min_margin_nm"] >= 0 and qp["infeasible_steps"] == 0
    assert qp["max_error_xy_mm"] > runs[("gpc", "none")]["max_error_xy_mm"]
    assert qp["max_error_xy_mm"] > runs[("idc", "optimal")]["max_error_xy_mm"]
    assert qp["max_error_xy_mm"] > runs[("smc", "optimal")]["max_error_xy_mm"]


def test_gpc_preload_keeps_signs_and_tracking(runs):
    pre, none = runs[("gpc", "preload")], runs[("gpc", "none")]
    assert pre["min_margin_nm"] >= 0 and pre["sign_changes"] == [0, 0, 0, 0]
    assert pre["max_error_xy_mm"] == pytest.approx(none["max_error_xy_mm"], rel=0.05)


def test_idc_with_exact_model_tracks_the_default_path(robot):
    res = simulate(robot, default_reference(), IDC(robot))
    assert res.metrics()["max_error_xy_mm"] <= 0.05


# ------------------------------------------------------------------------ algebra of GPC
def test_gpc_prediction_matrix_matches_stepping_the_frozen_model(robot, short_reference):
    """G = delta^2 (T kron B): step X(k+1) = A X + B_d u + d and compare."""
    g = GPC(robot, horizon=6)
    g.reset(short_reference)
    d = g.period
    pose, vel = short_reference.pose[50], short_reference.velocity[50]
    f, b = robot.dynamics(pose, vel)
    rng = np.random.default_rng(1)
    u = rng.normal(size=(6, 4))
    y, v = pose.copy(), vel.copy()
    predicted = []
    for j in range(6):
        acc = -f + b @ u[j]
        y, v = y + d * v + 0.5 * d * d * acc, v + d * acc
        predicted.append(y)
    t = horizon_matrix(6)
    free = pose + np.arange(1, 7)[:, None] * d * vel - 0.5 * (np.arange(1, 7)[:, None] * d) ** 2 * f
    big_g = d * d * np.kron(t, b)
    assert np.allclose(big_g @ u.reshape(-1) + free.reshape(-1), np.array(predicted).reshape(-1),
                       rtol=1e-12, atol=1e-15)


def test_gpc_unconstrained_law_is_eq_25(robot, short_reference):
    g = GPC(robot)
    g.reset(short_reference)
    k = 80
    pose, vel = short_reference.pose[k] + 1e-5, short_reference.velocity[k]
    b, s, gm = g._problem(k, pose, vel)
    m = 4 * g.horizon
    h = np.kron(g._ttt, s) + g.lam / g.period**4 * np.eye(m)
    direct = np.linalg.solve(h, -gm.T.reshape(-1))[:4]
    assert np.allclose(g._unconstrained_first(s, gm), direct, rtol=1e-9, atol=1e-12)
    assert np.allclose(g.step(k, pose, vel).u, direct, rtol=1e-9, atol=1e-12)


def test_gpc_qp_matches_an_independent_solver(robot, short_reference):
    g = GPC(robot, antibacklash="qp", rl=RL)
    g.reset(short_reference)
    k = 300
    pose, vel = short_reference.pose[k], short_reference.velocity[k]
    b, s, gm = g._problem(k, pose, vel)
    m = 4 * g.horizon
    h = np.kron(g._ttt, s) + g.lam / g.period**4 * np.eye(m)
    lo, hi = np.tile(np.where(RL > 0, RL, -1e6), g.horizon), np.tile(np.where(RL < 0, RL, 1e6), g.horizon)
    ref = qpsolvers.solve_qp(h, gm.T.reshape(-1), lb=lo, ub=hi, solver="quadprog")
    u = g.step(k, pose, vel).u
    assert np.allclose(u, ref[:4], rtol=1e-5, atol=1e-6)
    assert np.all(np.sign(RL) * u >= np.abs(RL) - 1e-9)


# ------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("cls", [IDC, SMC, GPC])
def test_unknown_keyword_is_an_error(robot, cls):
    with pytest.raises(TypeError):
        cls(robot, gain=3.0)


def test_bad_parameters_have_clear_messages(robot):
    with pytest.raises(ValueError, match="antibacklash: IDC takes one of 'none', 'paper', 'paper-literal', 'optimal'"):
        IDC(robot, antibacklash="qp")
    with pytest.raises(ValueError, match="antibacklash: GPC takes one of"):
        GPC(robot, antibacklash="optimal")
    with pytest.raises(ValueError, match="kp: expected a gain >= 0"):
        IDC(robot, kp=-1.0)
    with pytest.raises(ValueError, match="horizon: expected an integer >= 1"):
        GPC(robot, horizon=0)
    with pytest.raises(ValueError, match="rl: expected 4 finite values"):
        SMC(robot, rl=[1, 2])


def test_unload_rate_limits_how_fast_a_drive_approaches_its_bound(robot):
    ref = default_reference().head(0.5)
    rate = 1000.0
    res = simulate(robot, ref, IDC(robot, antibacklash="optimal", rl=RL, unload_rate=rate))
    s = np.sign(RL)
    held = s * res.u                                   # >= r_i on every drive
    floor = np.maximum(np.abs(RL), held[:-1] - rate * ref.period)
    assert np.all(held[1:] >= floor - 1e-9 * np.abs(res.u).max())
    assert res.metrics()["min_margin_nm"] >= 0
    with pytest.raises(ValueError, match="unload_rate"):
        IDC(robot, unload_rate=-1.0)


def test_gpc_qp_rejects_an_empty_box(robot):
    with pytest.raises(ValueError, match="drive 2 must lie in \\[1, 0.5\\] N m"):
        GPC(robot, antibacklash="qp", rl=RL, ub=0.5)


def test_paper_method_needs_one_redundant_drive(robot5):
    with pytest.raises(ValueError, match="'paper' .* needs one redundant drive, this robot has 2"):
        IDC(robot5, antibacklash="paper", rl=[-1, 1, -1, 1, 0])
    IDC(robot5, antibacklash="optimal", rl=[-1, 1, -1, 1, 0])  # the general rule works for r = 2
