"""The distribution methods side by side on the backlash plant, over play, margin and sensing.

:func:`method_comparison` (``antibacklash backlash --compare-methods``, written by
:func:`antibacklash.reporting.write_comparison`) runs :func:`compare_methods`: every
controller of :data:`STUDY_CONTROLLERS` with every method of :data:`COMPARED_METHODS` at every
play (arcmin), margin (N m, ``rl`` = margin times the home sign
pattern) and sensing of :data:`SENSINGS`, and :func:`feedforward` distributes the reference's
feed-forward ``B u = y_d'' + f`` along the path with each method (no plant, no feedback: the
distribution's own smoothness and cost). Each run gives one row (:func:`row`): gap crossings,
maximum and rms platform error (the true pose, not the measured one), drive energy
``sum u.u delta``, the largest ``|delta u|`` and ``|delta^2 u|`` per period (of ``u`` and of its
null-space part ``u - u1``, the part the method chooses) and the median controller step time.
:func:`smoothest_d2u` is the least ``max |delta^2 u|`` that any distribution of the feed-forward
can have (a linear program over the whole path): on a path whose accelerations step, the
feasible set itself steps, and that bound, not the method, sets the largest ``|delta^2 u|``.

Why a low-gain IDC (:data:`STUDY_CONTROLLERS` ``"IDC soft"``): with motor-side sensing and only the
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

Why the study's SMC (:data:`STUDY_CONTROLLERS` ``"SMC"``, ``lam = p = 25``, ``psi_filter = 0.05``,
from :mod:`.backlash_study`): with platform sensing the sliding surface and reaching law are a
velocity feedback ``lam + p`` on the platform, which in the gear mode (link side and motor
swinging against each other) takes up to ``(lam + p) / 2`` off the mode's decay rate. The path's
acceleration steps set the mode ringing, and a drive held at its bound sees that ringing in its
transmitted torque, not in its command. At ``lam = p = 100`` the decay falls from 97/s to 40/s and
the torque of a drive held with a 1 N m margin swings through zero (2 crossings at 1' with every
method with an unload rate; ``"rate-qp"`` and ``"barrier"`` without one chatter across the play at
10' and 20'); at ``lam = p = 25`` (92/s) every method with an unload rate, and both new methods
without one, keep 0 crossings at every play and margin from 0.25 N m. The perturbation estimate
keeps the tracking (4.2 um). With motor-side sensing it needs the gear model, as the default IDC
does.

The checks (:func:`checks`), measured on the rows:

* continuity: for each new method and controller with platform sensing, whether every play with
  a margin <= 1 N m has 0 gap crossings; its drive energy over that of ``"optimal"`` + unload
  rate (the largest ratio over those runs); and on the feed-forward along the path, the ratio of
  ``"optimal"``'s ``max |delta^2 u|`` to the method's (and the same for the null-space part),
  beside the least ``max |delta^2 u|`` that any distribution can have
  (:func:`smoothest_d2u`);
* sensing: per play, the maximum error with motor sensing and no antibacklash (and per arcmin of
  play), and with each antibacklash method and compensation, its ratio to the same method with
  platform sensing.

:func:`method_comparison` runs all of it and returns a :class:`MethodComparison` (the rows, the
feed-forward rows, the bounds, the checks and the ``summary.json`` document).
"""

from __future__ import annotations

import itertools
import logging
import time
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..allocation import distribute, feed_forward
from ..control import IDC, default_rl
from ..deprecations import module_getattr
from ..errors import RunsInterrupted
from ..plants import BacklashPlant, play_key
from ..robot.interface import effort_unit, robot_document
from ..scenario import RunSpec
from ..simulation import jsonable
from .backlash_study import _SMC, DEFAULT_PLAYS, SETTLE, UNLOAD_RATE
from .progress import tracking_text
from .stopping import StudyResult, stop_signals

logger = logging.getLogger(__name__)

DEFAULT_MARGINS = (0.25, 0.5, 1.0, 2.0)
#: The methods compared: label -> controller settings. With ``"rate-qp"`` and ``"barrier"`` the
#: unload rate is a constraint of the one problem (dropped where infeasible), not a tightened
#: requirement stacked on the distribution as with ``"optimal"``.
COMPARED_METHODS: dict[str, dict[str, Any]] = {
    "none": {"antibacklash": "none"},
    "optimal": {"antibacklash": "optimal"},
    "optimal + unload rate": {"antibacklash": "optimal", "unload_rate": UNLOAD_RATE},
    "rate-qp": {"antibacklash": "rate-qp"},
    "rate-qp + unload rate": {"antibacklash": "rate-qp", "unload_rate": UNLOAD_RATE},
    "barrier": {"antibacklash": "barrier"},
    "barrier + unload rate": {"antibacklash": "barrier", "unload_rate": UNLOAD_RATE},
}
#: The controllers compared: label -> controller specification (see the module text).
STUDY_CONTROLLERS: dict[str, dict[str, Any]] = {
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
    period (the rms tells a chattering torque from one with a few steps of the time law):
    ``delta u_k = u_{k+1} - u_k``, ``delta^2 u_k = u_{k+1} - 2 u_k + u_{k-1}``.

    Parameters
    ----------
    u : numpy.ndarray, shape (K, n)
        Torques per sample, N m.

    Returns
    -------
    (float, float, float)
        All 0 for fewer than 3 samples.
    """
    if len(u) < 3:
        return 0.0, 0.0, 0.0
    d2 = np.diff(u, 2, axis=0)
    return (float(np.abs(np.diff(u, axis=0)).max()), float(np.abs(d2).max()),
            float(np.sqrt(np.mean(d2 * d2))))


def row(res, controller: str, method: str, sensing: str, play: float, margin: float, *,
        key: str = "play_arcmin") -> dict:
    """The row of one run (plain types): its labels, gap crossings (summed over the drives),
    errors, energy, the increments of ``u`` and of ``u - u1`` (:func:`increments`), the least
    margin, the infeasible steps and the median step time.

    Parameters
    ----------
    res : Result
    controller, method, sensing : str
        Labels of :data:`STUDY_CONTROLLERS`, :data:`COMPARED_METHODS`, :data:`SENSINGS`.
    play : float
        arcmin (um for prismatic drives).
    margin : float
        N m.
    key : str
        The play's field: ``"play_arcmin"`` or ``"play_um"``
        (:func:`~antibacklash.plants.play_key` of the robot).

    Returns
    -------
    dict
    """
    m = res.metrics()
    du, d2u, rms2 = increments(res.u)
    _, nd2u, _ = increments(res.u - res.u_min_norm)
    return {"controller": controller, "method": method, "sensing": sensing, key: play,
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

    ``controllers``, ``methods``, ``sensings``: labels of :data:`STUDY_CONTROLLERS`, :data:`COMPARED_METHODS`,
    :data:`SENSINGS` (default all). The scenario's ``[plant.backlash]`` table gives the other gear
    parameters; ``settle`` is :data:`SETTLE` unless the scenario sets it. Runs of ``"none"`` do
    not depend on the margin (the minimum-norm torque ignores ``rl``): each is simulated once and
    its row repeated per margin. A Ctrl-C or SIGTERM raises
    :class:`~antibacklash.errors.RunsInterrupted` with the rows so far.

    Parameters
    ----------
    scenario : Scenario
    plays : sequence of float
        Total gear plays, arcmin.
    margins : sequence of float
        N m.
    controllers, methods, sensings : sequence of str, optional
        Labels (default all).
    log : callable, optional
        ``log(text)``: one line per run.

    Returns
    -------
    list of dict
        One :func:`row` per case, in the order controller, sensing, play, method, margin.

    Raises
    ------
    RunsInterrupted
        On Ctrl-C or SIGTERM, holding the rows so far.
    """
    controllers = list(STUDY_CONTROLLERS) if controllers is None else list(controllers)
    methods = list(COMPARED_METHODS) if methods is None else list(methods)
    sensings = list(SENSINGS) if sensings is None else list(sensings)
    if "settle" not in scenario.given:
        scenario = scenario.replace(settle=SETTLE)
    cases = list(itertools.product(controllers, sensings, plays, methods, margins))
    pk = play_key(scenario.robot)
    symbol = "'" if pk == "play_arcmin" else " um"
    rows: list[dict] = []
    done: dict = {}
    with stop_signals() as stop:
        for i, (ctrl, sensing, play, method, margin) in enumerate(cases, 1):
            key = (ctrl, sensing, play, method, None if method == "none" else margin)
            if key in done:
                rows.append({**done[key], "margin_nm": margin})
                continue
            plant = scenario.plant.replace(plant=BacklashPlant, **{pk: play},
                                           **SENSINGS[sensing])
            at = scenario.replace(rl=default_rl(scenario.robot, margin), plant=plant)
            run = RunSpec.from_dict(STUDY_CONTROLLERS[ctrl]).replace(**COMPARED_METHODS[method])
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                res = at.simulate(run, should_stop=stop)
            r = done[key] = row(res, ctrl, method, sensing, play, margin, key=pk)
            rows.append(r)
            if log is not None:
                state = f"PARTIAL: {res.message}" if res.partial else "ok"
                log(f"[{i}/{len(cases)}] {ctrl:8s} {sensing:19s} play {play:g}{symbol} margin "
                    f"{margin:g} {method:22s} {time.perf_counter() - t0:4.1f} s  crossings "
                    f"{r['gap_crossings']}  {tracking_text(r)}  {state}")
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
    lo, hi = scenario.bounds.replace(rl=default_rl(robot, margin)).boxes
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
    requirement (N m) and the median time of one ``distribute`` call (us).

    Parameters
    ----------
    scenario : Scenario
    margins : sequence of float
        N m.
    methods : sequence of str, optional
        Labels of :data:`COMPARED_METHODS` (default all).

    Returns
    -------
    list of dict
        One row per margin and method.
    """
    robot, ref = scenario.robot, scenario.reference
    methods = list(COMPARED_METHODS) if methods is None else list(methods)
    problems = _feedforward_problems(scenario)
    dt = float(ref.period)
    out = []
    u1 = np.array([distribute(B, b, None, "min-norm").u for B, b in problems])
    for margin, label in itertools.product(margins, methods):
        rl = default_rl(robot, margin)
        # IDC without feedback at the reference is the feed-forward; its allocate() applies the
        # method as the controllers do (the requirement, u_prev, the unload step)
        ctrl = IDC(robot, rl=rl, kp=0.0, kd=0.0, **COMPARED_METHODS[label])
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


#: The methods new beside the paper's: checked against :data:`REFERENCE`.
NEW_METHODS = ("rate-qp", "rate-qp + unload rate", "barrier", "barrier + unload rate")
REFERENCE = "optimal + unload rate"


def _at(rows, **keys):
    return [r for r in rows if all(r[k] == v for k, v in keys.items())]


def _least_margin(rows, ctrl: str, method: str):
    """The least margin (N m) from which on every larger margin has 0 crossings at every play
    (platform sensing, complete runs); None if none has."""
    margins = sorted({r["margin_nm"] for r in rows})
    ok = [all(r["gap_crossings"] == 0 and not r["partial"]
              for r in _at(rows, controller=ctrl, method=method, sensing="platform",
                           margin_nm=m)) and bool(_at(rows, controller=ctrl, method=method,
                                                      sensing="platform", margin_nm=m))
          for m in margins]
    least = None
    for m, good in zip(reversed(margins), reversed(ok)):
        if not good:
            break
        least = m
    return least


def _slope(points) -> float | None:
    """Least-squares slope of (play, error) points, mm per arcmin (per um)."""
    if len(points) < 2:
        return None
    x = [p for p, _ in points]
    y = [e for _, e in points]
    mx, my = sum(x) / len(x), sum(y) / len(y)
    sxx = sum((a - mx) ** 2 for a in x)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx if sxx > 0 else None


def checks(rows: list[dict], ff: list[dict], bounds: dict | None = None) -> dict:
    """The measured answers to the study's questions (see the module text); plain types.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`compare_methods`.
    ff : list of dict
        The rows of :func:`feedforward`.
    bounds : dict, optional
        Margin (N m) -> the least ``max |delta^2 u|`` of any distribution (N m).

    Returns
    -------
    dict
        ``continuity``, ``feedforward``, ``sensing`` and ``slopes`` rows (the play as the rows
        name it, ``play_arcmin`` or ``play_um``; the slopes per arcmin or per um).
    """
    bounds = bounds or {}
    pk = "play_um" if rows and "play_um" in rows[0] else "play_arcmin"
    unit = pk[len("play_"):]
    out: dict = {"continuity": [], "sensing": []}
    for ctrl in dict.fromkeys(r["controller"] for r in rows):
        for method in NEW_METHODS:
            mine = [r for r in _at(rows, controller=ctrl, method=method, sensing="platform")
                    if r["margin_nm"] <= 1.0]
            if not mine:
                continue
            ratios = []
            for r in mine:
                ref = _at(rows, controller=ctrl, method=REFERENCE, sensing="platform",
                          **{pk: r[pk]}, margin_nm=r["margin_nm"])
                if ref and ref[0]["energy_u2"] > 0:
                    ratios.append(r["energy_u2"] / ref[0]["energy_u2"])
            out["continuity"].append({
                "controller": ctrl, "method": method,
                "least_margin_zero_crossings": _least_margin(rows, ctrl, method),
                "reference_least_margin_zero_crossings": _least_margin(rows, ctrl, REFERENCE),
                "zero_crossings_margin_le_1": all(r["gap_crossings"] == 0 and not r["partial"]
                                                  for r in mine),
                "crossings_margin_le_1": sum(r["gap_crossings"] for r in mine),
                "energy_ratio_to_reference_max": max(ratios) if ratios else None,
                "partial_runs": sum(r["partial"] for r in mine)})
    for method in NEW_METHODS:
        for margin in dict.fromkeys(f["margin_nm"] for f in ff):
            mine = [f for f in ff if f["method"] == method and f["margin_nm"] == margin]
            opt = [f for f in ff if f["method"] == "optimal" and f["margin_nm"] == margin]
            if mine and opt:
                m, o = mine[0], opt[0]
                out.setdefault("feedforward", []).append({
                    "method": method, "margin_nm": margin,
                    "d2u_ratio_optimal_over_method": o["max_d2u_nm"] / max(m["max_d2u_nm"], 1e-300),
                    "d2u_null_ratio_optimal_over_method":
                        o["max_d2u_null_nm"] / max(m["max_d2u_null_nm"], 1e-300),
                    "optimal_d2u_nm": o["max_d2u_nm"], "method_d2u_nm": m["max_d2u_nm"],
                    "d2u_lower_bound_nm": bounds.get(margin),
                    "solve_us_median": m["solve_us_median"]})
    for ctrl in dict.fromkeys(r["controller"] for r in rows):
        for sensing in dict.fromkeys(r["sensing"] for r in rows):
            if sensing == "platform":
                continue
            for method in dict.fromkeys(r["method"] for r in rows):
                for play in dict.fromkeys(r[pk] for r in rows):
                    margin = 1.0 if any(r["margin_nm"] == 1.0 for r in rows) else rows[0][
                        "margin_nm"]
                    m = _at(rows, controller=ctrl, sensing=sensing, method=method,
                            **{pk: play}, margin_nm=margin)
                    p = _at(rows, controller=ctrl, sensing="platform", method=method,
                            **{pk: play}, margin_nm=margin)
                    if not (m and p):
                        continue
                    m, p = m[0], p[0]
                    out["sensing"].append({
                        "controller": ctrl, "sensing": sensing, "method": method,
                        pk: play, "margin_nm": margin,
                        "max_error_xy_mm": m["max_error_xy_mm"],
                        "platform_max_error_xy_mm": p["max_error_xy_mm"],
                        "ratio_to_platform": (m["max_error_xy_mm"] / p["max_error_xy_mm"]
                                              if p["max_error_xy_mm"] > 0 and not (
                                                  m["partial"] or p["partial"]) else None),
                        "partial": m["partial"] or p["partial"]})
    slopes: dict[tuple, list] = {}
    for s in out["sensing"]:
        slopes.setdefault((s["controller"], s["sensing"], s["method"]), []).append(s)
    out["slopes"] = [{"controller": c, "sensing": se, "method": me,
                      f"slope_mm_per_{unit}": _slope([(s[pk], s["max_error_xy_mm"])
                                                      for s in ss]),
                      f"platform_slope_mm_per_{unit}": _slope(
                          [(s[pk], s["platform_max_error_xy_mm"]) for s in ss]),
                      "ratio_to_platform_max": max((s["ratio_to_platform"] for s in ss
                                                    if s["ratio_to_platform"] is not None),
                                                   default=None)}
                     for (c, se, me), ss in slopes.items()
                     if not any(s["partial"] for s in ss)]
    return out


def margin_curves(rows: list[dict], sensing: str = "platform") -> dict[tuple[str, str], dict]:
    """The comparison figure's curves of one sensing: per (controller, method), the margins
    (N m, ascending), the gap crossings summed over the plays, the largest maximum platform
    error over the plays (mm) and whether any run at that margin is partial.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`compare_methods`.
    sensing : str
        A label of :data:`SENSINGS`.

    Returns
    -------
    dict
        ``(controller, method) -> {"margins", "crossings", "max_error_xy_mm", "partial"}``.
    """
    rows = [r for r in rows if r["sensing"] == sensing]
    out = {}
    for ctrl in dict.fromkeys(r["controller"] for r in rows):
        for method in dict.fromkeys(r["method"] for r in rows):
            sel = [r for r in rows if r["controller"] == ctrl and r["method"] == method]
            margins = sorted({r["margin_nm"] for r in sel})
            out[(ctrl, method)] = {
                "margins": margins,
                "crossings": [sum(r["gap_crossings"] for r in sel if r["margin_nm"] == m)
                              for m in margins],
                "max_error_xy_mm": [max(r["max_error_xy_mm"] for r in sel if r["margin_nm"] == m)
                                    for m in margins],
                "partial": [any(r["partial"] for r in sel if r["margin_nm"] == m)
                            for m in margins]}
    return out


@dataclass(eq=False, repr=False)  # StudyResult's: by data, short
class MethodComparison(StudyResult):
    """The comparison of the distribution methods: the rows of :func:`compare_methods`, those of
    :func:`feedforward`, the least ``max |delta^2 u|`` of any distribution per margin
    (:func:`smoothest_d2u`), and the ``summary.json`` document with the :func:`checks`."""

    scenario: Any
    rows: list[dict]
    feedforward: list[dict]
    plays: list[float]
    margins: list[float]
    bounds: dict = field(default_factory=dict)
    summary: dict = field(default_factory=dict)

    @property
    def finished(self) -> list[dict]:
        """The rows done."""
        return self.rows

    def sensings(self) -> list[str]:
        """The sensings of the rows, in order.

        Returns
        -------
        list of str
        """
        return list(dict.fromkeys(r["sensing"] for r in self.rows))


def comparison_summary(scenario, rows, ff, plays, margins, bounds=None) -> dict:
    """summary.json of the comparison: the plays and margins, every row, the feed-forward rows,
    the bounds of :func:`smoothest_d2u` by margin, the :func:`checks` and the robot.

    Parameters
    ----------
    scenario : Scenario
    rows, ff : list of dict
        The rows of :func:`compare_methods` and :func:`feedforward`.
    plays, margins : sequence of float
        arcmin, N m.
    bounds : dict, optional
        Margin -> the bound of :func:`smoothest_d2u`.

    Returns
    -------
    dict
    """
    return {"plays": list(plays), "margins": list(margins), "runs": rows, "feedforward": ff,
            "d2u_lower_bound_nm": {str(m): b for m, b in (bounds or {}).items()},
            "checks": checks(rows, ff, bounds), "robot": robot_document(scenario.robot)}


def method_comparison(scenario, plays=DEFAULT_PLAYS, margins=DEFAULT_MARGINS, *, log=None,
                      **select) -> MethodComparison:
    """The comparison of the distribution methods on the backlash plant: :func:`feedforward`,
    :func:`smoothest_d2u` per margin, :func:`compare_methods` (``select``: its ``controllers``,
    ``methods``, ``sensings``) and the :func:`checks`. A Ctrl-C or SIGTERM ends it: the result
    holds the rows so far, ``interrupted`` set.

    Parameters
    ----------
    scenario : Scenario
    plays : sequence of float
        Total gear plays, arcmin.
    margins : sequence of float
        N m.
    log : callable, optional
        ``log(text)`` (default: this module's logger, level INFO).

    Returns
    -------
    MethodComparison
    """
    log = logger.info if log is None else log
    scenario.check_reachable()
    ff = feedforward(scenario, margins, select.get("methods"))
    bounds = {}
    for margin in margins:
        try:
            bounds[margin] = smoothest_d2u(scenario, margin)[0]
        except RuntimeError as exc:  # no distribution keeps the signs: the runs will say so
            log(f"margin {margin:g} {effort_unit(scenario.robot)}: {exc}")
    interrupted, signum = False, None
    try:
        rows = compare_methods(scenario, plays, margins, log=log, **select)
    except RunsInterrupted as stop:
        rows, interrupted, signum = list(stop.results), True, stop.signum
    doc = comparison_summary(scenario, rows, ff, plays, margins, bounds) if rows else {}
    return MethodComparison(scenario, rows, ff, list(plays), list(margins), bounds, doc,
                            interrupted=interrupted, signum=signum)


# The earlier names METHODS and CONTROLLERS (they read as allocation.METHODS and
# control.CONTROLLERS, which mean other things) are served by the deprecation table.
__getattr__ = module_getattr(__name__)
