"""The distribution methods side by side on the backlash plant, over play, margin and sensing.

``antibacklash backlash --compare-methods`` (:func:`antibacklash.reporting.run_method_comparison`)
runs :func:`compare_methods`: every controller of :data:`CONTROLLERS` with every method of
:data:`METHODS` at every play (arcmin), margin (N m, ``rl`` = margin times the home sign
pattern) and sensing of :data:`SENSINGS`, and :func:`feedforward` distributes the reference's
feed-forward ``B u = y_d'' + f`` along the path with each method (no plant, no feedback: the
distribution's own smoothness and cost). Each run gives one row (:func:`row`): gap crossings,
maximum and rms platform error (the true pose, not the measured one), drive energy
``sum u.u delta``, the largest ``|delta u|`` and ``|delta^2 u|`` per period (of ``u`` and of its
null-space part ``u - u1``, the part the method chooses) and the median controller step time.
:func:`smoothest_d2u` is the least ``max |delta^2 u|`` that any distribution of the feed-forward
can have (a linear program over the whole path): on a path whose accelerations step, the
feasible set itself steps, and that bound, not the method, sets the largest ``|delta^2 u|``.

Why a low-gain IDC (:data:`CONTROLLERS` ``"IDC soft"``): with motor-side sensing and only the
static offsets removed (``"flank"``, ``"flank-twist"``) the feedback acts
on the motor inertia (0.01 kg m^2 at the output, about 1 % of the link-side inertia a drive sees)
whenever the gear is apart or at the gear mode's frequency; at 1 kHz the default gains
(``kp = 1e4``, ``kd = 200``) make that loop unstable (the velocity gain per drive is about
``kd`` times the link-side inertia, and ``c delta / J_m`` far exceeds 2), and so do the study's SMC
settings. ``kp = 100``, ``kd = 10`` is stable with either sensing, so that the effect of the
sensing is seen at equal gains. The ``"gear-model"`` compensation (the deflections of a model of
the gears, play and twist, removed from angles and velocities,
:class:`~antibacklash.plants.BacklashPlant`) removes the motors' oscillation and the take-up of
the play from the feedback: with it the default IDC and the study's SMC track with motor-side
sensing as with platform sensing. The compensations assume the gears on the flank of their
torque once there, which only antibacklash gives: without it (``"none"``) an impact across the
play is outside the model.

Why the study's SMC (:data:`CONTROLLERS` ``"SMC"``, ``lam = p = 25``, ``psi_filter = 0.05``, from
:mod:`.backlash`): with platform sensing the sliding surface and reaching law are a velocity
feedback ``lam + p`` on the platform, which in the gear mode (link side and motor swinging against
each other) takes up to ``(lam + p) / 2`` off the mode's decay rate. The path's acceleration steps
set the mode ringing, and a drive held at its bound sees that ringing in its transmitted torque,
not in its command. At ``lam = p = 100`` the decay falls from 97/s to 40/s and the torque of a
drive held with a 1 N m margin swings through zero (2 crossings at 1' with every method with an
unload rate; ``"rate-qp"`` and ``"barrier"`` without one chatter across the play at 10' and 20');
at ``lam = p = 25`` (92/s) every method with an unload rate, and both new methods without one,
keep 0 crossings at every play and margin from 0.25 N m. The perturbation estimate keeps the
tracking (4.2 um). With motor-side sensing it needs the gear model, as the default IDC does.
"""

from __future__ import annotations

import itertools
import time
import warnings
from typing import Any

import numpy as np

from ..allocation import distribute, feed_forward
from ..allocation.rule import boxes
from ..control import IDC, default_rl
from ..errors import RunsInterrupted
from ..plants import BacklashPlant
from ..scenario import RunSpec
from ..simulation import jsonable
from .backlash import _SMC, DEFAULT_PLAYS, SETTLE, UNLOAD_RATE
from .stopping import stop_signals

DEFAULT_MARGINS = (0.25, 0.5, 1.0, 2.0)
#: The methods compared: label -> controller settings. With ``"rate-qp"`` and ``"barrier"`` the
#: unload rate is a constraint of the one problem (dropped where infeasible), not a tightened
#: requirement stacked on the distribution as with ``"optimal"``.
METHODS: dict[str, dict[str, Any]] = {
    "none": {"antibacklash": "none"},
    "optimal": {"antibacklash": "optimal"},
    "optimal + unload rate": {"antibacklash": "optimal", "unload_rate": UNLOAD_RATE},
    "rate-qp": {"antibacklash": "rate-qp"},
    "rate-qp + unload rate": {"antibacklash": "rate-qp", "unload_rate": UNLOAD_RATE},
    "barrier": {"antibacklash": "barrier"},
    "barrier + unload rate": {"antibacklash": "barrier", "unload_rate": UNLOAD_RATE},
}
#: The controllers compared: label -> controller specification (see the module text).
CONTROLLERS: dict[str, dict[str, Any]] = {
    "IDC": {"type": "idc"},
    "SMC": {"type": "smc", **_SMC},
    "IDC soft": {"type": "idc", "kp": 100.0, "kd": 10.0},
}
#: The sensings compared: label -> ``[plant.backlash]`` keys.
SENSINGS: dict[str, dict[str, Any]] = {
    "platform": {"sensing": "platform"},
    "motor": {"sensing": "motor"},
    "motor + flank": {"sensing": "motor", "compensation": "flank"},
    "motor + flank-twist": {"sensing": "motor", "compensation": "flank-twist"},
    "motor + gear model": {"sensing": "motor", "compensation": "gear-model"},
}


def increments(u: np.ndarray) -> tuple[float, float, float]:
    """``(max |delta u|, max |delta^2 u|, rms delta^2 u)`` over the samples and drives, N m per
    period (the rms tells a chattering torque from one with a few steps of the time law)."""
    if len(u) < 3:
        return 0.0, 0.0, 0.0
    d2 = np.diff(u, 2, axis=0)
    return (float(np.abs(np.diff(u, axis=0)).max()), float(np.abs(d2).max()),
            float(np.sqrt(np.mean(d2 * d2))))


def row(res, controller: str, method: str, sensing: str, play: float, margin: float) -> dict:
    """The figures of one run (plain types)."""
    m = res.metrics()
    du, d2u, rms2 = increments(res.u)
    _, nd2u, _ = increments(res.u - res.u_min_norm)
    return {"controller": controller, "method": method, "sensing": sensing, "play_arcmin": play,
            "margin_nm": margin, "partial": m["partial"], "message": res.message,
            "gap_crossings": int(sum(m.get("gap_crossings", []))),
            "max_error_xy_mm": m["max_error_xy_mm"], "rms_error_xy_mm": m["rms_error_xy_mm"],
            "energy_u2": m["energy_u2"], "max_du_nm": du, "max_d2u_nm": d2u,
            "rms_d2u_nm": rms2, "max_d2u_null_nm": nd2u, "min_margin_nm": m["min_margin_nm"],
            "infeasible_steps": m["infeasible_steps"],
            "step_time_us_median": m["step_time_us_median"]}


def compare_methods(scenario, plays=DEFAULT_PLAYS, margins=DEFAULT_MARGINS, *,
                    controllers=None, methods=None, sensings=None, log=None) -> list[dict]:
    """Simulate every controller x method x sensing x play x margin on the backlash plant.

    ``controllers``, ``methods``, ``sensings``: labels of :data:`CONTROLLERS`, :data:`METHODS`,
    :data:`SENSINGS` (default all). The scenario's ``[plant.backlash]`` table gives the other gear
    parameters; ``settle`` is :data:`SETTLE` unless the scenario sets it. Runs of ``"none"`` do
    not depend on the margin (the minimum-norm torque ignores ``rl``): each is simulated once and
    its row repeated per margin. A Ctrl-C or SIGTERM raises
    :class:`~antibacklash.errors.RunsInterrupted` with the rows so far.
    """
    controllers = list(CONTROLLERS) if controllers is None else list(controllers)
    methods = list(METHODS) if methods is None else list(methods)
    sensings = list(SENSINGS) if sensings is None else list(sensings)
    if "settle" not in scenario.given:
        scenario = scenario.replace(settle=SETTLE)
    cases = list(itertools.product(controllers, sensings, plays, methods, margins))
    rows: list[dict] = []
    done: dict = {}
    with stop_signals() as stop:
        for i, (ctrl, sensing, play, method, margin) in enumerate(cases, 1):
            key = (ctrl, sensing, play, method, None if method == "none" else margin)
            if key in done:
                rows.append({**done[key], "margin_nm": margin})
                continue
            plant = scenario.plant.replace(plant=BacklashPlant, play_arcmin=play,
                                           **SENSINGS[sensing])
            at = scenario.replace(rl=default_rl(scenario.robot, margin), plant=plant)
            run = RunSpec.from_dict(CONTROLLERS[ctrl]).replace(**METHODS[method])
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                res = at.simulate(run, should_stop=stop)
            r = done[key] = row(res, ctrl, method, sensing, play, margin)
            rows.append(r)
            if log is not None:
                state = f"PARTIAL: {res.message}" if res.partial else "ok"
                log(f"[{i}/{len(cases)}] {ctrl:8s} {sensing:19s} play {play:g}' margin "
                    f"{margin:g} {method:22s} {time.perf_counter() - t0:4.1f} s  crossings "
                    f"{r['gap_crossings']}  max |e_xy| {r['max_error_xy_mm']:.4f} mm  {state}")
            if stop():
                raise RunsInterrupted(rows, stop.signum)
    return jsonable(rows)


def _feedforward_problems(scenario) -> list[tuple[np.ndarray, np.ndarray]]:
    """``(B, b)`` of ``B u = y_d'' + f`` at every sample of the scenario's reference."""
    Bs, bs = feed_forward(scenario.robot, scenario.reference)
    return [(np.ascontiguousarray(B), b) for B, b in zip(Bs, bs)]


def smoothest_d2u(scenario, margin: float, *, null_space: bool = False
                  ) -> tuple[float, np.ndarray]:
    r"""The least ``max |delta^2 u|`` (N m per period) that *any* distribution of the reference's
    feed-forward can have with the sign requirement at ``margin`` (N m) and the scenario's limits:
    a bound no method, causal or with the whole path in advance, can beat.

    The linear program (HiGHS) over the torques of every sample and the bound ``t``:

    .. math:: \min t \quad\text{s.t.}\quad B_k u_k = y_{d,k}'' + f_k,\
        lo \le u_k \le hi,\ -t \le u_{k+1} - 2 u_k + u_{k-1} \le t,

    ``lo``, ``hi`` the boxes of the requirement ``rl = margin * s`` (the home sign pattern) and
    the limits (:func:`antibacklash.allocation.rule.boxes`). With ``null_space`` the bound is
    on the second difference of ``u - u1`` (``u1`` the minimum-norm torque), the part that a
    distribution chooses.

    Parameters
    ----------
    scenario : Scenario
    margin : float
        N m.
    null_space : bool
        Bound ``|delta^2 (u - u1)|`` instead of ``|delta^2 u|``.

    Returns
    -------
    bound : float
        The least ``max |delta^2 u|``, N m per period.
    u : numpy.ndarray, shape (K, n)
        Torques that attain it, N m (one of many: the program fixes only the largest step).

    Raises
    ------
    RuntimeError
        The program has no solution (no distribution keeps the signs along the path).
    """
    from scipy import sparse
    from scipy.optimize import linprog

    problems = _feedforward_problems(scenario)
    robot = scenario.robot
    n, kk = robot.n, len(problems)
    lo, hi = boxes(default_rl(robot, margin), scenario.lb, scenario.ub, n)
    nv = n * kk + 1  # u_0 .. u_{K-1}, then t
    a_eq = sparse.block_diag([B for B, _ in problems] + [sparse.csr_matrix((0, 1))], "csr")
    b_eq = np.concatenate([b for _, b in problems])
    m = (kk - 2) * n
    rows = np.repeat(np.arange(m), 3)
    base = np.arange(m)
    cols = np.stack([base, base + n, base + 2 * n], axis=1).ravel()
    d2 = sparse.csr_matrix((np.tile([1.0, -2.0, 1.0], m), (rows, cols)), shape=(m, nv - 1))
    tcol = sparse.csr_matrix(np.ones((m, 1)))
    a_ub = sparse.vstack([sparse.hstack([d2, -tcol]), sparse.hstack([-d2, -tcol])], "csr")
    bounds = np.vstack([np.column_stack([np.tile(lo, kk), np.tile(hi, kk)]), [0.0, np.inf]])
    c = np.zeros(nv)
    c[-1] = 1.0
    shift = np.zeros(m)
    if null_space:  # -t <= d2 u - d2 u1 <= t
        u1 = np.concatenate([np.linalg.lstsq(B, b, rcond=None)[0] for B, b in problems])
        shift = d2 @ u1
    res = linprog(c, A_ub=a_ub, b_ub=np.concatenate([shift, -shift]), A_eq=a_eq, b_eq=b_eq,
                  bounds=bounds, method="highs")
    if res.status != 0:
        raise RuntimeError(f"smoothest_d2u: {res.message}")
    return float(res.x[-1]), res.x[:-1].reshape(kk, n)


def feedforward(scenario, margins=DEFAULT_MARGINS, methods=None) -> list[dict]:
    """Each method on the reference's feed-forward ``B u = y_d'' + f`` along the path (no plant,
    no feedback), at each margin: drive energy, ``max |delta u|``, ``max |delta^2 u|``, the same
    of the null-space part ``u - u1`` (what the method chooses), the least slack of the sign
    requirement (N m) and the median time of one ``distribute`` call (us)."""
    robot, ref = scenario.robot, scenario.reference
    methods = list(METHODS) if methods is None else list(methods)
    problems = _feedforward_problems(scenario)
    dt = float(ref.period)
    out = []
    u1 = np.array([distribute(B, b, None, "min-norm").u for B, b in problems])
    for margin, label in itertools.product(margins, methods):
        rl = default_rl(robot, margin)
        # IDC without feedback at the reference is the feed-forward; its allocate() applies the
        # method as the controllers do (the requirement, u_prev, the unload step)
        ctrl = IDC(robot, rl=rl, kp=0.0, kd=0.0, **METHODS[label])
        ctrl.reset(ref)
        u = np.empty((len(problems), robot.n))
        times = np.empty(len(problems))
        for k, (B, b) in enumerate(problems):
            t0 = time.perf_counter()
            a = ctrl.allocate(B, b)
            times[k] = time.perf_counter() - t0
            u[k] = a.u
        du, d2u, rms2 = increments(u)
        _, nd2u, nrms2 = increments(u - u1)
        slack = (np.sign(rl) * u - np.abs(rl)).min() if label != "none" else None
        out.append({"method": label, "margin_nm": margin, "energy_u2": float((u * u).sum() * dt),
                    "max_du_nm": du, "max_d2u_nm": d2u, "rms_d2u_nm": rms2,
                    "max_d2u_null_nm": nd2u, "rms_d2u_null_nm": nrms2,
                    "min_slack_nm": None if slack is None else float(slack),
                    "solve_us_median": float(np.median(times) * 1e6)})
    return out
