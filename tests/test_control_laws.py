"""Each control law, one step at a time, against the paper's equations written out with NumPy.

The tests give the controller a state (off the reference, in motion) and compare its torque with
an independent computation of the same equation here: IDC eq. (3), SMC eq. (4)-(8) (with a known
previous step for the perturbation estimate Psi), GPC eq. (22)-(30). The closed-loop tests check
properties only the right law has: the sliding variable decays as exp(-P delta), the perturbation
estimate cancels a constant disturbance torque, GPC with a tiny torque penalty is dead-beat.
"""

import numpy as np
import pytest
import qpsolvers

from antibacklash.allocation import distribute
from antibacklash.control import GPC, IDC, SMC
from antibacklash.plants import RigidPlant
from antibacklash.trajectory import Reference, default_reference

RL = np.array([-1.0, 1.0, -1.0, 1.0])
#: A tracking error of a few tenths of a millimetre and milliradian, and a velocity error.
DY = np.array([3e-4, -2e-4, 1e-3])
DV = np.array([-4e-3, 5e-3, 2e-2])


@pytest.fixture(scope="module")
def ref():
    # 0.45 s of the default path ending at rest, sampled at 1 ms (in motion at its start)
    return default_reference()[1450:]


def hold(pose, samples: int, period: float = 1e-3) -> Reference:
    """A reference at rest at ``pose``."""
    z, z3 = np.zeros(samples), np.zeros((samples, 3))
    return Reference(t=np.arange(samples) * period, pose=np.tile(pose, (samples, 1)), velocity=z3,
                     acceleration=z3, s=z, s_dot=z, s_ddot=z, period=period)


def min_norm(a, b):
    """The minimum-norm solution of the full-row-rank system a u = b."""
    return a.T @ np.linalg.solve(a @ a.T, b)


def allclose(a, b):
    return np.allclose(a, b, rtol=1e-9, atol=1e-9 * np.abs(b).max())


# ------------------------------------------------------------------------ IDC, eq. (3)
@pytest.mark.parametrize("k", [40, 456, 470])  # inside, the last sample (456), beyond it
def test_idc_step_is_eq_3(robot, ref, k):
    """eq. (3): B u = q + f with q = y_d'' + K_D (y_d' - y') + K_P (y_d - y), minimum norm;
    beyond the last sample the reference is held there."""
    kp, kd = np.array([9e3, 1.1e4, 4e3]), np.array([150.0, 210.0, 90.0])
    c = IDC(robot, kp=kp, kd=kd)
    c.reset(ref)
    j = min(k, len(ref) - 1)
    pose, vel = ref.pose[j] + DY, ref.velocity[j] + DV
    f, b = robot.dynamics(pose, vel)
    q = ref.acceleration[j] + kd * (ref.velocity[j] - vel) + kp * (ref.pose[j] - pose)
    alloc = c.step(k, pose, vel)
    assert allclose(alloc.u, min_norm(b, q + f))
    assert allclose(alloc.u1, alloc.u)


@pytest.mark.parametrize("method", ["optimal", "paper"])
def test_idc_antibacklash_solves_eq_9(robot, ref, method):
    """eq. (9): B u = q + f still holds with the antibacklash term, which lies in the null space
    of B and makes every drive meet its requirement."""
    c = IDC(robot, antibacklash=method, rl=RL)
    c.reset(ref)
    pose, vel = ref.pose[100] + DY, ref.velocity[100] + DV
    f, b = robot.dynamics(pose, vel)
    q = ref.acceleration[100] + 200.0 * (ref.velocity[100] - vel) + 1e4 * (ref.pose[100] - pose)
    u = c.step(100, pose, vel).u
    assert allclose(b @ u, q + f)
    assert allclose(distribute(b, q + f, RL, "min-norm").u, min_norm(b, q + f))
    assert np.all(np.sign(RL) * u >= np.abs(RL) - 1e-9)


# ------------------------------------------------------------------------ SMC, eq. (4)-(8)
def smc_reference(robot, ref, k, pose, vel, lam, p, K, phi, psi=None):
    """u(k) of the discrete sliding mode law, written out from the paper.

    eq. (4): X(k+1) = A(X) + B_X u, A(X) = [y + delta y' - delta^2/2 f; y' - delta f],
    B_X = [delta^2/2 B; delta B]; eq. (7): s = C (X - X_d), C = [Lambda I];
    eq. (6): s(k+1) = exp(-P delta) s(k) - K sat(s(k) / phi);
    eq. (5): C B_X u = s(k+1) - C (A(X(k)) + Psi - X_d(k+1)), minimum norm.
    """
    d = ref.period
    psi = np.zeros(6) if psi is None else np.concatenate(psi)
    f, b = robot.dynamics(pose, vel)
    x = np.concatenate([pose, vel])
    a_x = np.concatenate([pose + d * vel - 0.5 * d * d * f, vel - d * f])
    b_x = np.vstack([0.5 * d * d * b, d * b])
    c = np.hstack([np.diag(lam), np.eye(3)])
    last = len(ref) - 1
    x_d = np.concatenate([ref.pose[min(k, last)], ref.velocity[min(k, last)]])
    x_d1 = np.concatenate([ref.pose[min(k + 1, last)], ref.velocity[min(k + 1, last)]])
    s = c @ (x - x_d)
    s_next = np.exp(-p * d) * s - K * np.clip(s / phi, -1.0, 1.0)
    rhs = s_next - c @ (a_x + psi - x_d1)
    return min_norm(c @ b_x, rhs), a_x, b_x


SMC_GAINS = dict(lam=np.array([80.0, 120.0, 60.0]), p=np.array([150.0, 250.0, 300.0]),
                 k=np.array([2e-4, 3e-4, 1e-3]), phi=1e-3)


def test_smc_first_step_is_eq_4_to_7(robot, ref):
    """eq. (4)-(7) with Psi = 0 (no previous step yet): the reaching law of eq. (6), the sliding
    surface of eq. (7) and the Taylor model of eq. (4)."""
    c = SMC(robot, **SMC_GAINS)
    c.reset(ref)
    k = 120
    pose, vel = ref.pose[k] + DY, ref.velocity[k] + DV
    want, _, _ = smc_reference(robot, ref, k, pose, vel, SMC_GAINS["lam"], SMC_GAINS["p"],
                               SMC_GAINS["k"], SMC_GAINS["phi"])
    assert allclose(c.step(k, pose, vel).u, want)


@pytest.mark.parametrize("ds", [1e-4, 5e-2])
def test_smc_switching_term_is_minus_k_sat_of_eq_6(robot, ref, ds):
    """eq. (6): s(k+1) = exp(-P delta) s(k) - K sat(s(k) / phi), inside (linear sat) and outside
    (sign) the boundary layer: the switching term acts against s."""
    gains = dict(SMC_GAINS, phi=1e-3)
    c = SMC(robot, **gains)
    c.reset(ref)
    k = 60
    pose, vel = ref.pose[k], ref.velocity[k] + ds * np.array([1.0, -0.5, 2.0])
    want, _, _ = smc_reference(robot, ref, k, pose, vel, gains["lam"], gains["p"], gains["k"],
                               gains["phi"])
    assert allclose(c.step(k, pose, vel).u, want)


def test_smc_sign_switching_with_zero_boundary_layer(robot, ref):
    """eq. (6) with phi = 0: the pure sign of the paper, sign(0) = 0 (psi on its reference)."""
    gains = dict(SMC_GAINS, phi=0.0)
    c = SMC(robot, **gains)
    c.reset(ref)
    k = 60
    on_psi = np.array([1.0, 1.0, 0.0])
    pose, vel = ref.pose[k] + on_psi * DY, ref.velocity[k] + on_psi * DV
    want, _, _ = smc_reference(robot, ref, k, pose, vel, gains["lam"], gains["p"], gains["k"], 1e-300)
    assert allclose(c.step(k, pose, vel).u, want)


def test_smc_second_step_adds_the_perturbation_estimate_of_eq_8(robot, ref):
    """eq. (8): Psi(k-1) = X(k) - A(k-1) - B_X(k-1) u(k-1), taken as Psi(k) in eq. (5), added
    (not subtracted) to A(X(k)); the previous step is known here, the new state is off the
    model's prediction."""
    g = SMC_GAINS
    c = SMC(robot, **g)
    c.reset(ref)
    k = 200
    pose0, vel0 = ref.pose[k - 1] + DY, ref.velocity[k - 1] + DV
    u0 = c.step(k - 1, pose0, vel0).u
    want0, a0, bx0 = smc_reference(robot, ref, k - 1, pose0, vel0, g["lam"], g["p"], g["k"], g["phi"])
    assert allclose(u0, want0)
    x1 = a0 + bx0 @ u0 + np.concatenate([[2e-6, -1e-6, 4e-6], [3e-3, 1e-3, -5e-3]])
    psi = x1 - a0 - bx0 @ u0
    pose1, vel1 = x1[:3], x1[3:]
    want1, _, _ = smc_reference(robot, ref, k, pose1, vel1, g["lam"], g["p"], g["k"], g["phi"],
                                psi=(psi[:3], psi[3:]))
    assert allclose(c.step(k, pose1, vel1).u, want1)


def test_smc_filtered_perturbation_estimate(robot, ref):
    """The first-order low-pass on eq. (8): Psi_f(k) = Psi_f(k-1) + a (Psi(k-1) - Psi_f(k-1)),
    a = delta / (tau + delta), from Psi_f = 0."""
    g, tau = SMC_GAINS, 4e-3
    c = SMC(robot, psi_filter=tau, **g)
    c.reset(ref)
    a = ref.period / (tau + ref.period)
    k = 300
    x = np.concatenate([ref.pose[k] + DY, ref.velocity[k] + DV])
    filtered = np.zeros(6)
    rng = np.random.default_rng(3)
    for j in range(k, k + 3):
        u = c.step(j, x[:3], x[3:]).u
        want, a_x, b_x = smc_reference(robot, ref, j, x[:3], x[3:], g["lam"], g["p"], g["k"],
                                       g["phi"], psi=(filtered[:3], filtered[3:]))
        assert allclose(u, want)
        nxt = a_x + b_x @ u + rng.normal(size=6) * np.r_[1e-6, 1e-6, 1e-6, 1e-3, 1e-3, 1e-3]
        filtered = filtered + a * ((nxt - a_x - b_x @ u) - filtered)
        x = nxt


@pytest.mark.parametrize("method", ["optimal", "paper"])
def test_smc_antibacklash_solves_eq_5(robot, ref, method):
    """eq. (5), (9): C B_X u = F with the antibacklash term; every drive meets its requirement."""
    g = SMC_GAINS
    c = SMC(robot, antibacklash=method, rl=RL, **g)
    c.reset(ref)
    k = 100
    pose, vel = ref.pose[k] + DY, ref.velocity[k] + DV
    want, _, b_x = smc_reference(robot, ref, k, pose, vel, g["lam"], g["p"], g["k"], g["phi"])
    u = c.step(k, pose, vel).u
    cbx = np.hstack([np.diag(g["lam"]), np.eye(3)]) @ b_x
    assert allclose(cbx @ u, cbx @ want)
    assert np.all(np.sign(RL) * u >= np.abs(RL) - 1e-9)


def closed_loop(robot, controller, reference, pose0, vel0=(0.0, 0.0, 0.0), disturbance=None):
    """Run the controller on a rigid plant of ``robot``; the plant gets u + disturbance."""
    plant = RigidPlant(robot)
    plant.reset(pose0, vel0)
    controller.reset(reference)
    extra = np.zeros(robot.n) if disturbance is None else disturbance
    poses, vels = [plant.pose.copy()], [plant.velocity.copy()]
    for k in range(len(reference) - 1):
        u = controller.step(k, plant.pose, plant.velocity).u
        pose, vel = plant.step(u + extra, reference.period)
        poses.append(pose)
        vels.append(vel)
    return np.array(poses), np.array(vels)


def test_smc_sliding_variable_decays_as_exp_minus_p_delta(robot):
    """eq. (6) with K = 0 (no switching): on the exact model s(k+1) = exp(-P delta) s(k) for each
    axis with its own P, once the perturbation estimate of eq. (8) is in."""
    lam, p = np.array([80.0, 120.0, 60.0]), np.array([100.0, 250.0, 400.0])
    ref = hold(np.zeros(3), 30)
    c = SMC(robot, lam=lam, p=p, k=0.0)
    poses, vels = closed_loop(robot, c, ref, np.array([2e-3, -1.5e-3, 4e-3]))
    s = lam * poses + vels
    ratio = s[3:20] / s[2:19]
    assert np.allclose(ratio, np.exp(-p * ref.period), rtol=0, atol=2e-3)


def test_smc_switching_gain_speeds_up_reaching(robot):
    """eq. (6) inside the boundary layer: s(k+1) = (exp(-P delta) - K / phi) s(k)."""
    lam, p, K, phi = np.array([80.0, 120.0, 60.0]), np.array([100.0, 250.0, 400.0]), 1e-2, 1.0
    ref = hold(np.zeros(3), 20)
    c = SMC(robot, lam=lam, p=p, k=K, phi=phi)
    poses, vels = closed_loop(robot, c, ref, np.array([2e-3, -1.5e-3, 4e-3]))
    s = lam * poses + vels
    assert np.all(np.abs(s[2:19]) < phi)
    assert np.allclose(s[3:19] / s[2:18], np.exp(-p * ref.period) - K / phi, rtol=0, atol=2e-3)


def test_smc_perturbation_estimate_cancels_a_constant_disturbance_torque(robot):
    """eq. (8): a constant torque on the drives that the model does not know is estimated one
    step late and cancelled, so SMC holds its pose; without the estimate (IDC on the same
    plant) the same torque leaves a steady error."""
    ref = hold(np.zeros(3), 400)
    torque = np.array([0.8, -0.6, 0.5, 0.9])
    poses, _ = closed_loop(robot, SMC(robot), ref, np.zeros(3), disturbance=torque)
    smc_error = np.abs(poses[200:]).max(axis=0)
    poses_idc, _ = closed_loop(robot, IDC(robot), ref, np.zeros(3), disturbance=torque)
    idc_error = np.abs(poses_idc[200:]).max(axis=0)
    assert np.all(idc_error > 1e-6)
    assert np.all(smc_error < 1e-3 * idc_error)


# ------------------------------------------------------------------------ GPC, eq. (22)-(30)
def gpc_matrices(robot, ref, k, pose, vel, horizon, q, lam):
    """G, F (eq. (22)-(23)) built from powers of the frozen model, the reference window w (the
    next ``horizon`` poses, held at the last sample), and H, g of eq. (28)."""
    d, n = ref.period, robot.n
    f, b = robot.dynamics(pose, vel)
    a = np.block([[np.eye(3), d * np.eye(3)], [np.zeros((3, 3)), np.eye(3)]])
    b_d = np.vstack([0.5 * d * d * b, d * b])
    aff = np.concatenate([-0.5 * d * d * f, -d * f])
    c = np.hstack([np.eye(3), np.zeros((3, 3))])
    x = np.concatenate([pose, vel])
    big_g = np.zeros((3 * horizon, n * horizon))
    big_f = np.zeros(3 * horizon)
    for i in range(horizon):
        for j in range(i + 1):
            big_g[3 * i:3 * i + 3, n * j:n * j + n] = c @ np.linalg.matrix_power(a, i - j) @ b_d
        big_f[3 * i:3 * i + 3] = c @ np.linalg.matrix_power(a, i + 1) @ x + sum(
            c @ np.linalg.matrix_power(a, m) @ aff for m in range(i + 1))
    last = len(ref) - 1
    w = np.concatenate([ref.pose[min(k + 1 + i, last)] for i in range(horizon)])
    big_q = np.kron(np.eye(horizon), np.diag(q))
    h = big_g.T @ big_q @ big_g + lam * np.eye(n * horizon)
    g = big_g.T @ big_q @ (big_f - w)
    return big_g, big_f, w, h, g


@pytest.mark.parametrize("k", [30, 452])  # at 452 the window w runs past the last sample (456)
def test_gpc_step_is_eq_25(robot, ref, k):
    """eq. (22)-(25): u = (G^T Q G + lam)^-1 G^T Q (w - f), first move, with the free response f
    of the frozen model (dynamics term included) and w the poses of samples k+1 .. k+N."""
    horizon, q, lam = 8, np.array([1.0, 2.0, 0.05]), 1e-11
    c = GPC(robot, horizon=horizon, q=q, lam=lam)
    c.reset(ref)
    pose, vel = ref.pose[k] + DY, ref.velocity[k] + DV
    _, _, _, h, g = gpc_matrices(robot, ref, k, pose, vel, horizon, q, lam)
    want = np.linalg.solve(h, -g)[:robot.n]
    alloc = c.step(k, pose, vel)
    assert np.allclose(alloc.u, want, rtol=1e-7, atol=1e-7 * np.abs(want).max())


def test_gpc_qp_is_eq_26_to_30(robot, ref):
    """eq. (26)-(30): min 1/2 u^T H u + (f - w)^T G u over the boxes u_i in <rl_i, ub> (s_i = +1),
    <lb, rl_i> (s_i = -1) on every move of the horizon; first move, against quadprog."""
    horizon, q, lam, ub = 6, np.array([1.0, 1.0, 0.01]), 3e-12, 100.0
    c = GPC(robot, antibacklash="qp", rl=RL, lb=-ub, ub=ub, horizon=horizon, q=q, lam=lam)
    c.reset(ref)
    k = 400  # the first move: drive 1 on its requirement, the others inside their boxes
    pose, vel = ref.pose[k] + 0.1 * DY, ref.velocity[k] + 0.1 * DV
    _, _, _, h, g = gpc_matrices(robot, ref, k, pose, vel, horizon, q, lam)
    lo = np.tile(np.where(RL > 0, RL, -ub), horizon)
    hi = np.tile(np.where(RL < 0, RL, ub), horizon)
    scale = 1.0 / np.abs(h).max()
    want = qpsolvers.solve_qp(h * scale, g * scale, lb=lo, ub=hi, solver="quadprog")[:robot.n]
    alloc = c.step(k, pose, vel)
    assert np.allclose(alloc.u, want, rtol=1e-5, atol=1e-5 * np.abs(want).max())
    assert alloc.feasible and alloc.violation == 0.0
    assert np.all(np.sign(RL) * alloc.u >= np.abs(RL) - 1e-9)
    unconstrained = GPC(robot, horizon=horizon, q=q, lam=lam)
    unconstrained.reset(ref)
    assert np.allclose(alloc.u1, unconstrained.step(k, pose, vel).u, rtol=1e-9)


def test_gpc_preload_moves_only_in_the_null_space(robot, ref):
    """'preload': the eq. (25) torque plus the null-space term of the 'optimal' rule (B N = 0)."""
    c = GPC(robot, antibacklash="preload", rl=RL)
    free = GPC(robot)
    c.reset(ref)
    free.reset(ref)
    pose, vel = ref.pose[100] + DY, ref.velocity[100] + DV
    _, b = robot.dynamics(pose, vel)
    u, u_free = c.step(100, pose, vel).u, free.step(100, pose, vel).u
    assert allclose(b @ u, b @ u_free)
    assert allclose(u, distribute(b, b @ u_free, RL, "optimal").u)
    assert np.all(np.sign(RL) * u >= np.abs(RL) - 1e-9)


def test_gpc_with_a_tiny_penalty_is_dead_beat(robot, ref):
    """eq. (25) with lam -> 0 and a long horizon: the first move puts the predicted pose on the
    next reference sample, delta^2/2 (B u - f) + y + delta y' = y_d(k+1), like a dead-beat IDC;
    on the exact model the closed loop removes an initial error in one sample."""
    c = GPC(robot, horizon=30, lam=1e-24)
    c.reset(ref)
    d, k = ref.period, 150
    pose, vel = ref.pose[k] + DY, ref.velocity[k] + DV
    f, b = robot.dynamics(pose, vel)
    u = c.step(k, pose, vel).u
    predicted = pose + d * vel + 0.5 * d * d * (b @ u - f)
    assert np.allclose(predicted, ref.pose[k + 1], rtol=0, atol=1e-9)
    poses, _ = closed_loop(robot, GPC(robot, horizon=30, lam=1e-24), ref[:20], ref.pose[0] + DY,
                           ref.velocity[0])
    assert np.all(np.abs(poses[1:] - ref.pose[1:20]) < 1e-2 * np.abs(DY))


# ------------------------------------------------------------------------ limits, the record
def law_system(robot, ref, c, k, pose, vel):
    """(A, b) of the system each law hands to the distribution: B u = q + f (eq. (3)),
    C B_X u = F (eq. (5)), B u = B u_GPC (eq. (25), 'preload')."""
    f, b = robot.dynamics(pose, vel)
    if isinstance(c, IDC):
        return b, ref.acceleration[k] + c.kd * (ref.velocity[k] - vel) + c.kp * (ref.pose[k] - pose) + f
    if isinstance(c, SMC):
        u, _, b_x = smc_reference(robot, ref, k, pose, vel, c.lam, c.p, c.k, c.phi)
        a = np.hstack([np.diag(c.lam), np.eye(3)]) @ b_x
        return a, a @ u
    free = GPC(robot, horizon=c.horizon, q=c.q, lam=c.lam)
    free.reset(ref)
    return b, b @ free.step(k, pose, vel).u


@pytest.mark.parametrize("cls, method", [(IDC, "optimal"), (SMC, "optimal"), (GPC, "preload"),
                                         (IDC, "none"), (GPC, "none")])
@pytest.mark.parametrize("side", ["lb", "ub"])
def test_torque_limits_reach_the_distribution(robot, ref, cls, method, side):
    """lb, ub (and rl) go with the law's system to distribute: a limit that binds changes u
    exactly as distribute does for the same system ('none': it is what makes the step
    infeasible, no requirement given)."""
    k = 100
    pose, vel = ref.pose[k], ref.velocity[k]
    rl = np.zeros(4) if method == "none" else RL
    c = cls(robot, antibacklash=method, rl=rl)
    c.reset(ref)
    u = c.step(k, pose, vel).u
    cut = np.full(4, np.inf)
    i = int(np.argmax(u)) if side == "ub" else int(np.argmin(u))
    cut[i] = abs(u[i]) - 0.5
    limits = {side: cut if side == "ub" else -cut}
    c = cls(robot, antibacklash=method, rl=rl, **limits)
    c.reset(ref)
    got = c.step(k, pose, vel)
    a, rhs = law_system(robot, ref, c, k, pose, vel)
    want = distribute(a, rhs, rl, "min-norm" if method == "none" else "optimal", c.lb, c.ub)
    assert allclose(got.u, want.u)
    assert got.feasible == want.feasible and got.violation == pytest.approx(want.violation, rel=1e-9)
    assert not want.feasible
    if method == "none":
        assert want.violation == pytest.approx(0.5, rel=1e-9)
    else:
        assert not np.allclose(want.u, u)


def test_gpc_qp_step_records_the_unconstrained_torque_and_the_null_space_part(robot, ref):
    """The Allocation of a 'qp' step: u1 the eq. (25) torque distributed at minimum norm,
    N the null space of B, y2 = N^T (u - u1), method 'qp', full rank, the residual
    |B (u - u_free)| of the motion the constraints cost."""
    c = GPC(robot, antibacklash="qp", rl=RL, horizon=6)
    free = GPC(robot, horizon=6)
    c.reset(ref)
    free.reset(ref)
    k = 400
    pose, vel = ref.pose[k] + 0.1 * DY, ref.velocity[k] + 0.1 * DV
    _, b = robot.dynamics(pose, vel)
    a, u_free = c.step(k, pose, vel), free.step(k, pose, vel).u
    assert allclose(a.u1, min_norm(b, b @ u_free))
    assert np.allclose(b @ a.N, 0.0, atol=1e-12) and np.allclose(a.N.T @ a.N, np.eye(1))
    assert allclose(a.y2, a.N.T @ (a.u - a.u1))
    assert a.method == "qp" and a.rank == 3 and a.feasible is True and a.violation == 0.0
    assert a.residual == pytest.approx(np.linalg.norm(b @ (a.u - u_free)), rel=1e-9)
    assert a.residual > 1.0  # the boxes cost motion: the first move is not the free one


def test_gpc_qp_warm_start_is_the_shifted_active_set(robot, ref):
    """DAQP starts each step from the bounds active at the previous solution, moved one move
    earlier (the last move repeated); sense flags 3 at a lower bound, 1 at an upper one."""
    from antibacklash.control.gpc import shifted_active_set

    lo = np.array([-1.0, 1.0, -5.0, 0.0, -1.0, 1.0, -5.0, 0.0, -1.0, 1.0, -5.0, 0.0])
    hi = np.array([2.0, 3.0, -2.0, 9.0] * 3)
    x = np.array([-1.0, 2.0, -2.0, 4.0, 0.5, 3.0, -5.0 + 5e-10, 9.0, -1.0, 1.0, -3.0, 1.0])
    flags = shifted_active_set(x, lo, hi, 4)
    assert flags.dtype == np.int32
    assert flags.tolist() == [0, 1, 3, 1, 3, 3, 0, 0, 3, 3, 0, 0]
    # The warm start changes DAQP's path, not the solution: warm = cold along a run.
    warm = GPC(robot, antibacklash="qp", rl=RL, horizon=6)
    warm.reset(ref)
    for k in range(395, 405):
        pose, vel = ref.pose[k] + 0.1 * DY, ref.velocity[k] + 0.1 * DV
        cold = GPC(robot, antibacklash="qp", rl=RL, horizon=6)
        cold.reset(ref)
        assert np.allclose(warm.step(k, pose, vel).u, cold.step(k, pose, vel).u, rtol=1e-7, atol=1e-7)
