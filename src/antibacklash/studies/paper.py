"""The paper's experiment (and any scenario): every run simulated, its summary and the claims.

:func:`run_all` simulates each run of a scenario (a Ctrl-C keeps what finished),
:func:`gpc_penalty_study` runs GPC over its torque penalty, :func:`summary` is the
``summary.json`` document and :func:`claims` the claims measured on the runs, the paper's and
ours apart. :func:`experiment` does all of it and returns an :class:`Experiment`, which
:func:`antibacklash.reporting.write_experiment` writes (figures and summaries);
:func:`antibacklash.reporting.run_experiment` is the two in one call.
"""

from __future__ import annotations

import logging
import time
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..control import GPC
from ..errors import RunsInterrupted
from ..provenance import provenance
from ..robot.interface import effort_unit, robot_document
from ..robot.units import canonical_key
from ..simulation import jsonable
from .progress import bar, tracking_text
from .stopping import StudyResult, stop_signals

logger = logging.getLogger(__name__)

#: Methods expected to miss their requirement (the paper's Steps 1-5 as written): reported, and
#: not a failed run.
EXPECTED_TO_MISS = ("paper-literal",)


def missed(m: dict, limits) -> bool:
    """Whether a run missed what it had to meet, at some step: its requirement and the torque
    limits (any antibacklash method), or only the limits (a run without antibacklash: its sign
    changes are reported, not judged). A run without antibacklash and without limits has
    nothing to miss.

    Parameters
    ----------
    m : dict
        A run's metrics.
    limits : tuple of (lb, ub) or bool
        The scenario's torque limits ``(lb, ub)`` (N m or N; None where it has none), or only
        whether it has any (then a run without antibacklash counts its requirement too).

    Returns
    -------
    bool
    """
    if m.get("antibacklash") == "none":
        if isinstance(limits, tuple):
            return beyond_limits(m, *limits)
        if not limits:
            return False
    return (m.get("infeasible_steps") or 0) > 0


def beyond_limits(m: dict, lb, ub) -> bool:
    """Whether a run's peak drive effort ``max_t |u_i|`` exceeds drive i's limit
    ``max(-lb_i, ub_i)`` for some drive (exact for symmetric limits; for asymmetric ones a run
    is counted only when it leaves the wider side too).

    Parameters
    ----------
    m : dict
        A run's metrics (``peak_torque_nm`` per drive).
    lb, ub : float, array_like or None
        Torque limits (N m, or N for prismatic drives); None for none.

    Returns
    -------
    bool
    """
    key = next((k for k in m if canonical_key(k)[0] == "peak_torque_nm"), "peak_torque_nm")
    peak = np.asarray(m.get(key, []), dtype=float)  # the key as written for its drives' unit
    if peak.size == 0 or (lb is None and ub is None):
        return False
    lo = np.broadcast_to(-np.inf if lb is None else np.asarray(lb, dtype=float), peak.shape)
    hi = np.broadcast_to(np.inf if ub is None else np.asarray(ub, dtype=float), peak.shape)
    bound = np.maximum(-lo, hi)
    return bool((peak > bound * (1 + 1e-9)).any())


def failed(m: dict, limits) -> bool:
    """A run that makes a command's exit code 1: partial, or missed what it had to meet (unless
    its method is expected to: :data:`EXPECTED_TO_MISS`).

    Parameters
    ----------
    m : dict
        A run's metrics.
    limits : tuple of (lb, ub) or bool
        The scenario's torque limits, as for :func:`missed`.

    Returns
    -------
    bool
    """
    return bool(m.get("partial")) or (missed(m, limits)
                                      and m.get("antibacklash") not in EXPECTED_TO_MISS)


def run_state(res, limits) -> str:
    """The state of a run for its progress line: ok, PARTIAL, infeasible at K of M steps, or
    (a run without antibacklash) beyond the limits.

    Parameters
    ----------
    res : Result
    limits : tuple of (lb, ub) or bool
        The scenario's torque limits, as for :func:`missed`.

    Returns
    -------
    str
    """
    m = res.metrics()
    if res.partial:
        return f"PARTIAL: {res.message}"
    if missed(m, limits):
        if m.get("antibacklash") == "none" and isinstance(limits, tuple):
            return "beyond the torque limits"
        return f"infeasible at {m['infeasible_steps']} of {m['steps']} steps"
    return "ok"


def run_all(scenario, *, log=None, progress=None) -> list:
    """Simulate every run of the scenario; ``log(text)`` reports progress (one line per run),
    ``progress`` shows a bar over the runs (default: only on a terminal, :func:`.progress.bar`).

    A Ctrl-C or SIGTERM (when called from the main thread) stops the current run at its next
    check (kept, marked partial) and raises :class:`RunsInterrupted` holding every result so far
    (:mod:`.stopping`).

    Parameters
    ----------
    scenario : Scenario
    log : callable, optional
        ``log(text)``.
    progress : bool, optional
        The progress bar.

    Returns
    -------
    list of Result
        In the order of ``scenario.runs``.

    Raises
    ------
    RunsInterrupted
        On Ctrl-C or SIGTERM, holding the results so far.
    """
    results = []
    total = len(scenario.runs)
    with stop_signals() as stop, bar(total, "runs", progress) as runs_bar:
        for i, spec in enumerate(scenario.runs, 1):
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                res = scenario.simulate(spec, should_stop=stop)
            runs_bar.update(1)
            results.append(res)
            if log is not None:
                m = res.metrics()
                state = run_state(res, (scenario.lb, scenario.ub))
                label = f"{spec['type'].upper()} {res.info['antibacklash']}" + (
                    " + unload rate" if res.info.get("unload_rate") else "")
                log(f"[{i}/{total}] {label:28s} "
                    f"{time.perf_counter() - t0:5.1f} s  {tracking_text(m)}  "
                    f"min margin {fmt(m['min_margin_nm'])} {effort_unit(scenario.robot)}  "
                    f"{state}")
            if stop():
                if log is not None:
                    log(f"interrupted: keeping the {len(results)} runs of {total} done so far")
                raise RunsInterrupted(results, stop.signum)
    return results


def fmt(v, spec=".3g") -> str:
    """A number for a table, "-" for None.

    Parameters
    ----------
    v : float or None
    spec : str
        Format specification.

    Returns
    -------
    str
    """
    return "-" if v is None else format(v, spec)


#: Torque penalties lambda (m^2 / (N m)^2) of the GPC penalty study, around the default 3e-12.
GPC_PENALTIES = (3e-13, 1e-12, 2e-12, 3e-12, 1e-11, 3e-11, 1e-10)
#: Output weights q = (x, y, psi) of the study, at the scenario's penalty (the default first).
GPC_WEIGHTS = ((1.0, 1.0, 0.01), (1.0, 1.0, 0.1), (1.0, 1.0, 1.0))
#: Tolerances of the claims: tracking "unchanged" in x, y (relative) and in psi (relative; the
#: orientation error is a few microradians, the null-space torque moves it by rounding-level
#: dynamics differences), torques of the approaches "not appreciably" different (relative rms).
XY_TOLERANCE = 0.05
PSI_TOLERANCE = 0.25
TORQUE_TOLERANCE = 0.10


def _key(result) -> tuple[str, str]:
    return result.info.get("controller"), result.info.get("antibacklash")


def torque_agreement(results) -> list[dict]:
    """How much the torques of the three control laws differ (the paper's reason to show Fig. 5
    once): for each pair of IDC, SMC, GPC, without antibacklash and with it (IDC/SMC
    ``"optimal"``, GPC ``"preload"`` and ``"qp"``), the rms of ``u_a - u_b`` relative to the rms
    of ``u_a`` and the peak difference (N m).

    Parameters
    ----------
    results : sequence of Result

    Returns
    -------
    list of dict
        One row per pair of laws compared.
    """
    by = {_key(r): r for r in results}
    out = []
    groups = (("none", [("idc", "none"), ("smc", "none"), ("gpc", "none")]),
              ("antibacklash", [("idc", "optimal"), ("smc", "optimal"), ("gpc", "preload"),
                                ("gpc", "qp")]))
    for group, keys in groups:
        present = [k for k in keys if k in by]
        for i, a in enumerate(present):
            for b in present[i + 1:]:
                ua, ub = by[a].u, by[b].u
                rows = min(len(ua), len(ub))
                if rows == 0:
                    continue
                d = ua[:rows] - ub[:rows]
                out.append({"group": group, "a": " ".join(a), "b": " ".join(b),
                            "rms_relative": float(np.sqrt(np.mean(d * d))
                                                  / np.sqrt(np.mean(ua[:rows] ** 2))),
                            "peak_difference_nm": float(np.abs(d).max())})
    return out


def steps_readings(results) -> list[dict]:
    """The paper's Steps 1-5 as repaired (``"paper"``) and as written (``"paper-literal"``)
    against ``"optimal"`` per controller: the largest torque difference to ``"optimal"`` (N m).

    Parameters
    ----------
    results : sequence of Result

    Returns
    -------
    list of dict
        One row per reading.
    """
    by = {_key(r): r for r in results}
    out = []
    for ctl in ("idc", "smc", "gpc"):
        opt = by.get((ctl, "optimal"))
        for ab in ("paper", "paper-literal"):
            r = by.get((ctl, ab))
            if r is None or opt is None:
                continue
            rows = min(len(r.u), len(opt.u))
            diff = float(np.abs(r.u[:rows] - opt.u[:rows]).max()) if rows else 0.0
            out.append({"controller": ctl, "antibacklash": ab,
                        "max_difference_to_optimal_nm": diff})
    return out


def gpc_penalty_study(scenario, penalties=GPC_PENALTIES, weights=GPC_WEIGHTS, *,
                      log=None) -> list[dict]:
    """GPC ``"none"`` and ``"qp"`` of the scenario at each torque penalty ``lam`` (output weights
    of the scenario) and at each output weight ``q`` (penalty of the scenario): how the claim
    "GPC qp tracks worse than IDC/SMC optimal" depends on the tuning. Rows of ``lam``, ``q``,
    ``antibacklash`` and the run's metrics; empty without GPC runs in the scenario.

    Parameters
    ----------
    scenario : Scenario
    penalties : sequence of float
        Torque penalties lambda, m^2/(N m)^2.
    weights : sequence of (float, float, float)
        Output weights q.
    log : callable, optional
        ``log(text)``: one line per tuning.

    Returns
    -------
    list of dict
        One row per tuning and method: ``lam``, ``q``, ``antibacklash`` and the metrics.
    """
    specs = {s.settings.antibacklash: s for s in scenario.runs if s.controller is GPC}
    if "none" not in specs or "qp" not in specs:
        return []
    base = specs["none"].settings
    settings = [{"lam": lam, "q": [float(v) for v in base.q]} for lam in penalties]
    settings += [{"lam": base.lam, "q": [float(v) for v in q]} for q in weights
                 if not np.allclose(q, base.q)]
    rows = []
    for tuning in settings:
        for ab in ("none", "qp"):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                m = scenario.simulate(specs[ab].replace(**tuning)).metrics()
            rows.append({**tuning, "antibacklash": ab, **m})
        if log is not None:
            none, qp = rows[-2], rows[-1]
            log(f"GPC lam {tuning['lam']:.0e}, q {tuning['q']}: max |e_xy| none "
                f"{none['max_error_xy_mm']:.4f} mm, qp {qp['max_error_xy_mm']:.4f} mm")
    return rows


def summary(scenario, results, penalty: list[dict] | None = None) -> dict:
    """The summary.json document: the robot, the scenario, every run's metrics, the torque
    agreement of the control laws, the two readings of the paper's steps, the GPC penalty
    study (when run) and the claims, in two groups (the paper's and ours).

    Parameters
    ----------
    scenario : Scenario
    results : sequence of Result
    penalty : list of dict, optional
        The rows of :func:`gpc_penalty_study`.

    Returns
    -------
    dict
        Plain types, ready for JSON.
    """
    doc = {"robot": robot_document(scenario.robot), "scenario": scenario.describe(),
           "runs": [r.metrics() for r in results], "torque_agreement": torque_agreement(results),
           "paper_steps": steps_readings(results), "gpc_penalty": penalty or [],
           "provenance": provenance()}
    doc["claims"] = {group: [{"holds": ok, "claim": text} for ok, text in checks]
                     for group, checks in claims(doc).items()}
    return jsonable(doc)


def claims(doc: dict) -> dict[str, list[tuple[bool, str]]]:
    """The claims evaluated on what the summary document holds: ``{"paper": [...], "ours":
    [...]}``, each a list of (holds, statement). The paper's: the sign requirement is met, the
    drive energy rises severalfold, the torques of the three laws do not differ appreciably
    (its reason to show Fig. 5 once), the deficient-rank approach (IDC/SMC) tracks better than
    the QP approach (GPC qp), which does not use the redundancy. Ours: the null-space torque
    leaves the tracking unchanged (x, y and psi), GPC preload, the exact-model sanity check and
    how the paper's Steps 1-5 relate to ``"optimal"``. A document of an earlier version (only
    ``runs``) gets the checks its runs allow.

    The claims follow the robot's redundancy (from ``doc["robot"]``): without a redundant drive
    (the paper's section 3) no null-space torque exists, so the claims of ``"optimal"`` and
    ``"preload"`` do not apply and are not evaluated; what is checked is that GPC with the
    box-constrained QP keeps every sign and pays for it in tracking.

    Parameters
    ----------
    doc : dict
        The ``summary.json`` document.

    Returns
    -------
    dict
        ``{"paper": [(holds, text), ...], "ours": [...]}``.
    """
    runs = doc.get("runs", [])
    by = {(m["controller"], m["antibacklash"]): m for m in runs}
    paper: list[tuple[bool, str]] = []
    ours: list[tuple[bool, str]] = []
    legs = doc.get("robot", {}).get("legs")
    redundancy = len(legs) - 3 if legs else 1
    # a task with an orientation (the planar psi, the spatial rx, ry, rz), not translation only
    oriented = doc.get("robot", {}).get("task", "planar") != "translation"
    differs = _plant_differences(doc.get("scenario") or {})
    mismatch = (f"; on a plant that is not the model ({', '.join(differs)}), which IDC does not "
                "correct" if differs else "")
    if redundancy == 0:  # the paper's section 3: no internal torque, only GPC's QP can act
        by = {k: m for k, m in by.items() if k[1] not in ("optimal", "preload")}

    def keeps_sign(m) -> bool:
        return (m["min_margin_nm"] is not None and m["min_margin_nm"] >= 0
                and not any(m["sign_changes"]) and m["infeasible_steps"] == 0)

    for key in (("idc", "optimal"), ("smc", "optimal"), ("gpc", "qp")):
        m = by.get(key)
        if m is None:
            continue
        name = f"{key[0].upper()} {key[1]}"
        lead = "without redundancy (section 3), " if redundancy == 0 else ""
        paper.append((keeps_sign(m), f"{lead}{name}: every drive keeps its sign with the margin "
                                     f"(min margin {fmt(m['min_margin_nm'])} N m, sign changes "
                                     f"{m['sign_changes']}, infeasible steps "
                                     f"{m['infeasible_steps']})"))
        base = by.get((key[0], "none"))
        if base is not None and redundancy > 0:  # the preload's cost: no preload without r
            e = m["energy_u2"] / base["energy_u2"]
            paper.append((1.5 <= e <= 20, f"{name}: the drive energy u.u rises severalfold "
                                          f"(x{e:.2f} of {key[0].upper()} none, expected 1.5-20)"))
    for group, label in (("none", "without antibacklash"), ("antibacklash", "with antibacklash")):
        rows = [r for r in doc.get("torque_agreement", []) if r["group"] == group]
        if rows:
            worst = max(rows, key=lambda r: r["rms_relative"])
            paper.append((worst["rms_relative"] <= TORQUE_TOLERANCE,
                          f"the torques of the control laws {label} do not differ appreciably "
                          f"(largest rms difference {worst['rms_relative']:.1%} of the rms torque, "
                          f"{worst['a']} vs {worst['b']}, tolerance {TORQUE_TOLERANCE:.0%}; peak "
                          f"difference {max(r['peak_difference_nm'] for r in rows):.1f} N m at the "
                          f"acceleration steps{mismatch})"))
    g0, gq = by.get(("gpc", "none")), by.get(("gpc", "qp"))
    others = {k: by[k]["max_error_xy_mm"] for k in (("idc", "optimal"), ("smc", "optimal"))
              if k in by}
    penalty, weights = _penalty_rows(doc.get("gpc_penalty", []))
    if gq and others:
        worse = all(gq["max_error_xy_mm"] > o for o in others.values())
        text = (f"the deficient-rank approach tracks better than the QP one: GPC qp "
                f"{gq['max_error_xy_mm']:.4f} mm against IDC/SMC optimal "
                f"{', '.join(f'{o:.4f}' for o in others.values())} mm")
        if penalty:  # worse than every deficient-rank run: worse than the worst of them
            bar = max(others.values())
            holds = [r["lam"] for r in penalty if r["antibacklash"] == "qp"
                     and r["max_error_xy_mm"] > bar]
            fails = [r["lam"] for r in penalty if r["antibacklash"] == "qp"
                     and r["max_error_xy_mm"] <= bar]
            text += (f"; it depends on GPC's torque penalty: over lam = "
                     f"{', '.join(f'{r:.0e}' for r in sorted({r['lam'] for r in penalty}))} it holds "
                     f"for {_lams(holds)} and fails for {_lams(fails)}")
            for r in weights:
                if r["antibacklash"] == "qp":
                    text += (f"; with output weights q = {r['q']} GPC qp tracks "
                             f"{r['max_error_xy_mm']:.4f} mm ("
                             f"{'holds' if r['max_error_xy_mm'] > bar else 'fails'})")
        paper.append((worse, text))
    if g0 and gq:
        worse = gq["max_error_xy_mm"] > g0["max_error_xy_mm"]
        what = (" keeps the signs by changing the motion, so it pays in tracking against"
                if redundancy == 0 else ", which does not use the redundancy, tracks worse than")
        factor = gq["max_error_xy_mm"] / g0["max_error_xy_mm"]
        text = (f"the QP approach{what} the unconstrained GPC ({gq['max_error_xy_mm']:.4f} mm "
                f"against {g0['max_error_xy_mm']:.4f} mm, x{factor:.1f})")
        if penalty:
            ratios = [v["qp"] / v["none"] for v in penalty_pairs(penalty + weights).values()
                      if {"qp", "none"} <= set(v)]
            worse = worse and all(q > 1 for q in ratios)
            text += (f"; at every penalty and output weight of the study (qp / none = "
                     f"{min(ratios):.2f} to {max(ratios):.2f})")
        paper.append((worse, text))

    for ctl in ("idc", "smc"):
        base, m = by.get((ctl, "none")), by.get((ctl, "optimal"))
        if base is None or m is None:
            continue
        (e, pos), (e0, _) = _position_error(m), _position_error(base)
        rxy = e / e0
        text = (f"{ctl.upper()} optimal: the null-space torque leaves the tracking unchanged "
                f"(max {pos} x{rxy:.3f}, tolerance {XY_TOLERANCE:.0%}")
        if oriented:
            (a, ang), (a0, _) = _angle_error(m), _angle_error(base)
            rpsi = a / a0 if a0 > 0 else 1.0
            text += (f"; max {ang} x{rpsi:.3f}, tolerance {PSI_TOLERANCE:.0%}: {a0 * 1e3:.1f} "
                     f"and {a * 1e3:.1f} urad")
        else:
            rpsi = 1.0
        ours.append((abs(rxy - 1) <= XY_TOLERANCE and abs(rpsi - 1) <= PSI_TOLERANCE, text + ")"))
    gp = by.get(("gpc", "preload"))
    if g0 and gp:
        ratio = _position_error(gp)[0] / _position_error(g0)[0]
        ours.append((keeps_sign(gp) and abs(ratio - 1) <= XY_TOLERANCE,
                     f"GPC preload: the requirement holds (min margin "
                     f"{fmt(gp['min_margin_nm'])} N m) with the tracking of GPC none (ratio "
                     f"{ratio:.3f})"))
    ref = by.get(("idc", "none"))
    tracking = _tracking_claim(ref, doc.get("scenario") or {}) if ref else None
    if tracking is not None:
        ours.append(tracking)
    for r in doc.get("paper_steps", []):
        m = by.get((r["controller"], r["antibacklash"]))
        if m is None:
            continue
        name = f"{r['controller'].upper()} {r['antibacklash']}"
        if r["antibacklash"] == "paper":
            ours.append((r["max_difference_to_optimal_nm"] <= 1e-6,
                         f"{name} (Steps 1-5, repaired reading) gives the torques of "
                         f"\"optimal\" (largest difference {r['max_difference_to_optimal_nm']:.1e} "
                         "N m): on a feasible problem the only candidate that meets every bound "
                         "is the end of the feasible y2 interval nearest 0; not an independent "
                         "confirmation"))
        else:
            steps = m.get("steps", "?")
            ours.append(((m["infeasible_steps"] or 0) > 0,
                         f"{name} (Steps 1-5 as written) misses the requirement at "
                         f"{m['infeasible_steps']} of {steps} steps (min margin "
                         f"{fmt(m['min_margin_nm'])} N m): Step 4's candidate nearest rl puts "
                         "one drive on its bound and pushes another across zero"))
    return {"paper": paper, "ours": ours}


#: The tracking error (mm) within which IDC without antibacklash follows the path on a plant that
#: is its model (the sanity check of the claims).
EXACT_TRACKING_MM = 0.05


def _tracking_claim(ref: dict, scenario: dict) -> tuple[bool, str] | None:
    """The claim of IDC's tracking on the exact model, the sanity check of the claims: None (no
    claim) where the scenario's plant is not the model (another plant type, scaled masses,
    sensor noise), since the threshold is that of the exact model. The error is that of the
    position coordinates (:func:`_position_error`)."""
    if _plant_differences(scenario):
        return None
    error, label = _position_error(ref)
    what = "" if label == "e_xy" else f" max |{label}|"
    return (error <= EXACT_TRACKING_MM,
            f"IDC with the exact model tracks within {EXACT_TRACKING_MM:g} mm ({error:.4f} mm{what})")


def _plant_differences(scenario: dict) -> list[str]:
    """How the scenario's plant differs from the controllers' model: its type, the masses' scale,
    sensor noise (empty: the plant is the model)."""
    plant = scenario.get("plant") or {}
    differs = []
    if plant.get("type", "rigid") != "rigid":
        differs.append(f"the {plant['type']} plant")
    scale = (plant.get("mismatch") or {}).get("mass_scale")
    if scale is not None and scale != 1.0:
        differs.append(f"masses {scale:g} times the model's")
    if any(scenario.get("noise") or {}):
        differs.append("sensor noise")
    return differs


def _position_error(m: dict) -> tuple[float, str]:
    """``(max error, label)`` of a run's position coordinates, mm: ``max_error_position_mm``
    (``e_pos``, x, y and z) on a task other than the planar one, else ``max_error_xy_mm``
    (``e_xy``)."""
    if "max_error_position_mm" in m:
        return m["max_error_position_mm"], "e_pos"
    return m["max_error_xy_mm"], "e_xy"


def _angle_error(m: dict) -> tuple[float, str]:
    """``(max error, label)`` of a run's orientation, mrad: ``max_error_angle_mrad`` (``e_ang``,
    the SO(3) error) on a spatial task, else ``max_error_psi_mrad`` (``e_psi``)."""
    if "max_error_angle_mrad" in m:
        return m["max_error_angle_mrad"], "e_ang"
    return m["max_error_psi_mrad"], "e_psi"


def recorded_claims(doc: dict) -> dict[str, list[tuple[bool, str]]]:
    """The claims of a summary document as (holds, statement) pairs: those it records
    (``doc["claims"]``, as :func:`summary` wrote them), else measured on its runs
    (:func:`claims`, for a document of an earlier version).

    Parameters
    ----------
    doc : dict
        The ``summary.json`` document.

    Returns
    -------
    dict
        ``{"paper": [(holds, text), ...], "ours": [...]}``.
    """
    recorded = doc.get("claims")
    if isinstance(recorded, dict):
        return {group: [(bool(c["holds"]), str(c["claim"])) for c in checks]
                for group, checks in recorded.items()}
    return claims(doc)


def penalty_pairs(rows: list[dict]) -> dict[tuple, dict[str, float]]:
    """The GPC study's max tracking errors by tuning: ``(lam, q) -> {"none": mm, "qp": mm}``.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`gpc_penalty_study`.

    Returns
    -------
    dict
    """
    pairs: dict[tuple, dict[str, float]] = {}
    for r in rows:
        pairs.setdefault((r["lam"], tuple(r.get("q") or ())), {})[r["antibacklash"]] = \
            r["max_error_xy_mm"]
    return pairs


def _penalty_rows(rows: list[dict]) -> tuple[list[dict], list[dict]]:
    """The GPC study's rows over the penalty (at the scenario's output weights, those of its
    first row) and over the output weights (at the scenario's penalty)."""
    if not rows:
        return [], []
    q0 = rows[0].get("q")
    over_lam = [r for r in rows if r.get("q") == q0]
    return over_lam, [r for r in rows if r.get("q") != q0]


def _lams(values) -> str:
    return ", ".join(f"{v:.0e}" for v in sorted(values)) if values else "none"


def pick(results, controller: str | None = None, constrained: bool | None = None):
    """The first result matching a controller type and whether antibacklash is on.

    Parameters
    ----------
    results : sequence of Result
    controller : str, optional
        ``idc``, ``smc`` or ``gpc`` (default any).
    constrained : bool, optional
        With (True) or without (False) antibacklash (default either).

    Returns
    -------
    Result or None
    """
    for r in results:
        if controller is not None and r.info.get("controller") != controller:
            continue
        if constrained is not None and (r.info.get("antibacklash") != "none") != constrained:
            continue
        return r
    return None


def default_penalty() -> float:
    """GPC's default torque penalty ``lambda``, m^2/(N m)^2 (marked in the penalty figure).

    Returns
    -------
    float
    """
    return float(GPC.Settings.describe_keys()["lam"][1])


@dataclass(eq=False, repr=False)  # StudyResult's: by data, short
class Experiment(StudyResult):
    """The experiment of a scenario: every run, the GPC penalty study and the ``summary.json``
    document (:func:`summary`: metrics, torque agreement, the paper's steps, the claims).

    ``penalty`` is None when the penalty study did not run (an interrupted experiment).
    """

    scenario: Any
    runs: list
    penalty: list[dict] | None = None
    summary: dict = field(default_factory=dict)

    @property
    def finished(self) -> list:
        """The Results done."""
        return self.runs

    def claims(self) -> dict[str, list[tuple[bool, str]]]:
        """The claims measured on the summary (:func:`claims`).

        Returns
        -------
        dict
            ``{"paper": [(holds, text), ...], "ours": [...]}``.
        """
        return claims(self.summary)

    def torque_pair(self):
        """The runs of the torque figure (the paper's Fig. 5): IDC (else any controller) without
        and with antibacklash; None where either is missing.

        Returns
        -------
        (Result, Result) or None
        """
        free = pick(self.runs, "idc", False) or pick(self.runs, None, False)
        held = pick(self.runs, "idc", True) or pick(self.runs, None, True)
        return None if free is None or held is None else (free, held)

    def of_controller(self, controller: str) -> list:
        """The runs of one controller type, in order.

        Parameters
        ----------
        controller : str
            ``idc``, ``smc`` or ``gpc``.

        Returns
        -------
        list of Result
        """
        return [r for r in self.runs if r.info.get("controller") == controller]


def experiment(scenario, *, log=None, progress=None) -> Experiment:
    """Simulate every run (:func:`run_all`), then the GPC penalty study
    (:func:`gpc_penalty_study`), and summarise (:func:`summary`). A Ctrl-C or SIGTERM during the
    runs, or a Ctrl-C during the penalty study, ends it: the result holds the runs finished so
    far, ``interrupted`` set (and no penalty rows).

    Parameters
    ----------
    scenario : Scenario
    log : callable, optional
        ``log(text)`` for the progress lines (default: this module's logger, level INFO).
    progress : bool, optional
        A progress bar over the runs (default: only on a terminal).

    Returns
    -------
    Experiment
    """
    log = logger.info if log is None else log
    try:
        results = run_all(scenario, log=log, progress=progress)
    except RunsInterrupted as stop:
        done = list(stop.results)
        return Experiment(scenario, done, None, summary(scenario, done) if done else {},
                          interrupted=True, signum=stop.signum)
    try:
        penalty = gpc_penalty_study(scenario, log=log)
    except KeyboardInterrupt:  # the runs are complete; only the penalty study is lost
        return Experiment(scenario, results, None, summary(scenario, results), interrupted=True)
    return Experiment(scenario, results, penalty, summary(scenario, results, penalty))
