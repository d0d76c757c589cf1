"""The controllers and the paper's claims, on a short piece of the default path."""

import numpy as np
import pytest
import qpsolvers

from antibacklash.allocation import distribute
from antibacklash.control import GPC, IDC, SMC, default_rl
from antibacklash.control.gpc import horizon_matrix
from antibacklash.plants import RigidPlant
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
        res = simulate(RigidPlant(robot_module), cls(robot_module, antibacklash=ab, rl=RL),
                       short_reference)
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
    res = simulate(RigidPlant(robot), IDC(robot), default_reference())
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
    res = simulate(RigidPlant(robot), IDC(robot, antibacklash="optimal", rl=RL, unload_rate=rate), ref)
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


# ------------------------------------------------------------------------ settings, messages
#: (controller, keyword arguments, key, expected, got (... : not compared, a nan), the one-line
#: message when it is not "key: expected ..., got ...")
BAD = [
    (IDC, dict(unload_rate=-1.0), "unload_rate", "a rate > 0 N m/s (or None)", -1.0, None),
    (IDC, dict(unload_rate=0.0), "unload_rate", "a rate > 0 N m/s (or None)", 0.0, None),
    (IDC, dict(unload_rate=True), "unload_rate", "a rate > 0 N m/s (or None)", True, None),
    (IDC, dict(unload_rate="x"), "unload_rate", "a rate > 0 N m/s (or None)", "x", None),
    (IDC, dict(unload_rate=np.inf), "unload_rate", "a rate > 0 N m/s (or None)", np.inf, None),
    (IDC, dict(rl=[1, 2]), "rl", "4 finite values (rl_i = s_i r_i, N m)", [1, 2], None),
    (SMC, dict(rl=["a", 1, 1, 1]), "rl", "4 finite values (rl_i = s_i r_i, N m)", ["a", 1, 1, 1], None),
    (IDC, dict(rl=[1, np.nan, 1, 1]), "rl", "4 finite values (rl_i = s_i r_i, N m)", ..., None),
    (IDC, dict(kp=[1, 2]), "kp", "one value or 3 of them, one per task coordinate (x, y, psi)",
     [1, 2], None),
    (IDC, dict(kp="x"), "kp", "a gain >= 0 or one per task coordinate (x, y, psi)", "x", None),
    (SMC, dict(lam=[1, np.inf, 1]), "lam", "a gain >= 0 or one per task coordinate (x, y, psi)", ..., None),
    (IDC, dict(kd=-1), "kd", "a gain >= 0 or one per task coordinate (x, y, psi)", -1, None),
    (IDC, dict(lb="x"), "lb", "a number or 4 numbers", "x", None),
    (SMC, dict(ub=[1, 2]), "ub", "a number or 4 numbers", [1, 2], None),
    (GPC, dict(lb=[1, 2, 3, np.nan]), "lb", "a number or 4 numbers", ..., None),
    (GPC, dict(horizon=True), "horizon", "an integer >= 1", True, None),
    (GPC, dict(horizon=2.0), "horizon", "an integer >= 1", 2.0, None),
    (GPC, dict(horizon=0), "horizon", "an integer >= 1", 0, None),
    (GPC, dict(q=[0, 0, 0]), "q", "weights >= 0, not all zero (one, or one per task coordinate)", [0, 0, 0], None),
    (GPC, dict(q="x"), "q", "weights >= 0, not all zero (one, or one per task coordinate)", "x", None),
    (GPC, dict(q=[1, -1, 1]), "q", "weights >= 0, not all zero (one, or one per task coordinate)", [1, -1, 1], None),
    (GPC, dict(q=[np.inf, 1, 1]), "q", "weights >= 0, not all zero (one, or one per task coordinate)", ..., None),
    (GPC, dict(lam=0.0), "lam", "a penalty > 0 (it makes G^T G + lam regular)", 0.0, None),
    (GPC, dict(lam="x"), "lam", None, "x", "lam: expected a number, got 'x'"),
    (SMC, dict(antibacklash="qp"), "antibacklash",
     "one of 'none', 'paper', 'paper-literal', 'optimal', 'rate-qp', 'barrier'", "qp",
     "antibacklash: SMC takes one of 'none', 'paper', 'paper-literal', 'optimal', 'rate-qp', "
     "'barrier', got 'qp'"),
    (GPC, dict(antibacklash="optimal"), "antibacklash", "one of 'none', 'qp', 'preload'", "optimal",
     "antibacklash: GPC takes one of 'none', 'qp', 'preload', got 'optimal'"),
    (GPC, dict(antibacklash="qp", unload_rate=5.0), "unload_rate", "no unload_rate with 'qp'", 5.0,
     "unload_rate: has no effect with 'qp' (the paper's static box constraints on every move of "
     "the horizon); use 'preload'"),
    (GPC, dict(antibacklash="qp", rl=RL, ub=0.5), "rl, lb, ub", "a non-empty torque box per drive",
     None, "rl, lb, ub: drive 2 must lie in [1, 0.5] N m, an empty box for the qp method"),
]


@pytest.mark.parametrize("cls, kwargs, key, expected, got, message", BAD,
                         ids=[f"{c.name}-{next(iter(kw))}-{i}" for i, (c, kw, *_) in enumerate(BAD)])
def test_each_bad_setting_names_its_key_and_what_was_expected(robot, cls, kwargs, key, expected, got,
                                                              message):
    """The error of a bad setting: its key, what was expected, what was given, one line."""
    with pytest.raises(ValueError) as info:
        cls(robot, **kwargs)
    e = info.value
    assert e.key == key
    if expected is not None:
        assert e.expected == expected
    if got is not ...:
        assert e.got == got
    want = message or f"{key}: expected {expected}, got {next(iter(kwargs.values()))!r}"
    assert str(e) == want
    assert "\n" not in str(e)


def test_paper_method_message_names_the_redundancy(robot5):
    with pytest.raises(ValueError) as info:
        SMC(robot5, antibacklash="paper", rl=[-1, 1, -1, 1, 0])
    assert (info.value.key, info.value.expected) == ("antibacklash", "a method for this robot")
    assert str(info.value) == ("antibacklash: 'paper' (the paper's five steps) needs one redundant "
                               "drive, this robot has 2; use 'optimal'")


def test_no_default_rl_without_a_redundant_drive():
    """A robot without redundancy has no internal torque to choose the signs with: a method that
    needs rl asks for it (and says how to find one); "none" requires nothing."""
    from antibacklash.robot import Robot

    robot3 = Robot.symmetric(3)
    with pytest.raises(ValueError) as info:
        default_rl(robot3)
    assert (info.value.key, info.value.expected) == ("rl", "explicit values")
    assert str(info.value) == (
        "rl: 3-RRR has no redundant drive, so no internal torque can choose the drive signs; give "
        "rl explicitly (for a path, sign_patterns(robot, reference, margin)[0].rl is the pattern "
        "its torques keep longest)")
    with pytest.raises(ValueError, match="^rl: 3-RRR has no redundant drive"):
        IDC(robot3, antibacklash="optimal")
    assert not IDC(robot3).rl.any()


def test_default_rl_follows_the_null_space_signs_with_the_last_drive_positive(robot):
    """Reordering the legs reorders the requirement; the overall sign makes the last one > 0."""
    from antibacklash.robot import Robot, default_parameters

    params = default_parameters()
    params["legs"] = [params["legs"][i] for i in (0, 1, 3, 2)]
    swapped = Robot.from_dict(params)
    assert default_rl(swapped).tolist() == [1.0, -1.0, -1.0, 1.0]
    assert default_rl(robot, margin=2.5).tolist() == (2.5 * RL).tolist()


def test_valid_edge_settings_are_accepted(robot):
    """Zero gains, a rate below 1, a horizon of 1, a zero weight, a box of one point."""
    c = IDC(robot, kp=0.0, kd=[0, 1, 2], unload_rate=0.5)
    assert c.kp.tolist() == [0.0, 0.0, 0.0] and c.kd.dtype == float and c.unload_rate == 0.5
    assert IDC(robot, rl=[-1, 1, -1, 1]).rl.dtype == float
    g = GPC(robot, horizon=1, q=[1, 1, 0])
    assert g.horizon == 1 and g.q.tolist() == [1.0, 1.0, 0.0] and g.q.dtype == float
    assert GPC(robot, antibacklash="preload", unload_rate=5.0).unload_rate == 5.0
    GPC(robot, antibacklash="qp", rl=RL, ub=1.0)  # drive 2 in [1, 1]: a box of one point


def test_limits_and_boxes(robot):
    from antibacklash.control.base import limits

    assert limits(None, 4, "lb", -np.inf).tolist() == [-np.inf] * 4
    a = limits(3, 4, "ub", np.inf)
    assert a.tolist() == [3.0] * 4 and a.dtype == float
    c = SMC(robot, rl=RL, lb=-50, ub=[40, 30, 20, 10])
    assert c.lb.tolist() == [-50.0] * 4 and c.ub.tolist() == [40.0, 30.0, 20.0, 10.0]
    assert c.lo.tolist() == [-50.0, 1.0, -50.0, 1.0] and c.hi.tolist() == [-1.0, 30.0, -1.0, 10.0]
    d = IDC(robot)
    assert d.lb is None and d.ub is None


def test_settings_object_or_keywords_not_both(robot):
    from antibacklash.control.gpc import GPCSettings
    from antibacklash.control.idc import IDCSettings
    from antibacklash.control.smc import SMCSettings

    assert IDC(robot, IDCSettings(kp=5.0)).kp.tolist() == [5.0] * 3
    assert SMC(robot, SMCSettings(p=7.0)).p.tolist() == [7.0] * 3
    assert GPC(robot, GPCSettings(horizon=3)).horizon == 3
    with pytest.raises(ValueError) as info:
        GPC(robot, GPCSettings(horizon=3), horizon=4)
    assert str(info.value) == "GPC: give settings or keyword parameters, not both (got ['horizon'])"


def test_describe_gives_the_settings_in_plain_types(robot):
    assert IDC(robot, antibacklash="optimal", unload_rate=2.0).describe() == {
        "controller": "idc", "antibacklash": "optimal", "rl": [-1.0, 1.0, -1.0, 1.0],
        "unload_rate": 2.0, "kp": [1e4] * 3, "kd": [200.0] * 3}
    assert GPC(robot).describe() == {"controller": "gpc", "antibacklash": "none",
                                     "rl": [-1.0, 1.0, -1.0, 1.0], "horizon": 10,
                                     "q": [1.0, 1.0, 0.01], "lam": 3e-12,
                                     "distribution": "optimal"}


def test_requirement_after_a_step_is_the_unload_floor(robot, short_reference):
    """s_i u_i(k) >= max(r_i, s_i u_i(k-1) - unload_rate delta); the paper's rl without a rate,
    with 'none', and before the first step."""
    rate = 2000.0
    c = IDC(robot, antibacklash="optimal", rl=RL, unload_rate=rate)
    c.reset(short_reference)
    assert c.requirement() is c.rl
    u0 = c.step(10, short_reference.pose[10], short_reference.velocity[10]).u
    s = np.sign(RL)
    want = s * np.maximum(np.abs(RL), s * u0 - rate * short_reference.period)
    assert np.allclose(c.requirement(), want, rtol=1e-12) and not np.allclose(want, RL)
    c.reset(short_reference)
    assert c.requirement() is c.rl
    n = IDC(robot, antibacklash="none", rl=RL, unload_rate=rate)
    n.reset(short_reference)
    n.step(10, short_reference.pose[10], short_reference.velocity[10])
    assert n.requirement() is n.rl


def test_no_default_rl_with_a_zero_in_the_null_space_vector():
    """Two identical legs: the null-space vector is e_3 - e_4, zero for the drives 1 and 2, so no
    internal torque preloads them and there is no default rl."""
    from antibacklash.robot import Robot, default_parameters

    params = default_parameters()
    params["legs"] = [params["legs"][i] for i in (0, 1, 2, 2)]
    with pytest.raises(ValueError, match="^rl: no sign pattern with a margin of 1 N m is feasible "
                                         "at rest at the home pose"):
        default_rl(Robot.from_dict(params))


def test_an_unbound_controller_has_no_reference(robot, short_reference):
    c = SMC(robot)
    assert c.reference is None and c.period is None
    c.reset(short_reference)
    assert c.reference is short_reference and c.period == short_reference.period


def test_gpc_none_measures_feasibility_against_rl(robot, short_reference):
    """'none' applies the eq. (25) torque and reports how far it misses rl."""
    g = GPC(robot, rl=RL)
    g.reset(short_reference)
    k = 100
    pose, vel = short_reference.pose[k], short_reference.velocity[k]
    a = g.step(k, pose, vel)
    want = distribute(robot.dynamics(pose, vel)[1], robot.dynamics(pose, vel)[1] @ a.u, RL, "min-norm")
    assert not a.feasible and a.violation == pytest.approx(want.violation, rel=1e-9) and a.violation > 0


# ------------------------------------------------------------------ drive bounds, settings
def test_bounds_or_rl_lb_ub_give_the_same_controller(robot, short_reference):
    """bounds= is the controllers' form of rl/lb/ub: the same torques, step by step, and the
    same description."""
    from antibacklash.allocation import DriveBounds
    from antibacklash.errors import ConfigError

    bounds = DriveBounds(RL, -60.0, 60.0)
    for cls, kw in ((IDC, {"antibacklash": "optimal", "unload_rate": 2000.0}),
                    (SMC, {"antibacklash": "paper"}), (GPC, {"antibacklash": "qp"}),
                    (GPC, {"antibacklash": "preload", "distribution": "rate-qp",
                           "unload_rate": 2000.0})):
        a, b = cls(robot, bounds=bounds, **kw), cls(robot, rl=RL, lb=-60.0, ub=60.0, **kw)
        assert a.bounds is bounds and b.bounds == bounds and a.describe() == b.describe()
        for c in (a, b):
            c.reset(short_reference)
        for k in range(0, 40, 3):
            pose, vel = short_reference.pose[k] + 1e-5, short_reference.velocity[k]
            ua, ub_ = a.step(k, pose, vel), b.step(k, pose, vel)
            assert np.array_equal(ua.u, ub_.u) and ua.feasible == ub_.feasible
    with pytest.raises(ConfigError, match="^bounds: give a DriveBounds or rl, lb, ub, not both"):
        IDC(robot, bounds=bounds, rl=RL)
    with pytest.raises(ConfigError, match="^bounds: expected the bounds of 4 drives, got 5"):
        IDC(robot, bounds=DriveBounds(np.ones(5)))


def test_settings_are_read_from_the_settings_not_copied(robot):
    c = SMC(robot, lam=50.0, phi=0.0)
    assert c.lam is c.settings.lam and c.phi == c.settings.phi == 0.0
    with pytest.raises(AttributeError, match="settings.replace"):
        c.lam = np.ones(3)
    for ctrl in (c, IDC(robot), GPC(robot, horizon=3)):
        own = set(vars(ctrl))
        assert not own & set(ctrl.settings.keys()), own & set(ctrl.settings.keys())


def test_gpc_qp_judges_its_torque_against_the_bounds(robot, short_reference):
    """GPC "qp" builds its allocation through Allocation.of: feasible within the bounds'
    tolerance, the violation that of the bounds."""
    g = GPC(robot, antibacklash="qp", rl=RL, lb=-60.0, ub=60.0)
    g.reset(short_reference)
    a = g.step(0, short_reference.pose[0], short_reference.velocity[0])
    feasible, viol, _ = g.bounds.judge(a.u)
    assert (a.feasible, a.violation) == (feasible, viol) and a.method == "qp"
    np.testing.assert_allclose(a.N.T @ (a.u - a.u1), a.y2, atol=1e-12)  # null-space coordinates
