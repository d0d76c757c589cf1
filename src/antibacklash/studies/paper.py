"""The paper's experiment (and any scenario): run every controller, write figures and summaries.

``run_experiment(scenario, out)`` simulates each run of the scenario, then writes into ``out``:
``fig3_trajectory.png``, ``fig5_torques.png``, ``fig6_idc.png``, ``fig7_smc.png``,
``fig8_gpc.png``, ``energy.png``, ``summary.json`` and ``summary.md``. A run that stops early is
kept, marked ``partial`` in both summaries.
"""

from __future__ import annotations

import json
import signal
import sys
import threading
import time
import warnings
from pathlib import Path

from .analysis import figures
from .analysis.metrics import jsonable

FIGURE_OF = {"idc": ("fig6_idc.png", "Fig. 6: antibacklash condition within IDC"),
             "smc": ("fig7_smc.png", "Fig. 7: antibacklash condition within SMC"),
             "gpc": ("fig8_gpc.png", "Fig. 8: antibacklash condition within GPC")}


def run_all(scenario, *, log=None) -> list:
    """Simulate every run of the scenario; ``log(text)`` reports progress (one line per run).

    A Ctrl-C (SIGINT, when called from the main thread) stops the current run at its next check
    (kept, marked partial) and raises :class:`RunsInterrupted` holding every result so far.
    """
    results = []
    total = len(scenario.runs)
    stop = []
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGINT, lambda signum, frame: stop.append(signum))
    try:
        for i, spec in enumerate(scenario.runs, 1):
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                res = scenario.simulate(spec, should_stop=lambda: bool(stop))
            results.append(res)
            if log is not None:
                m = res.metrics()
                state = f"PARTIAL: {res.message}" if res.partial else "ok"
                log(f"[{i}/{total}] {spec['type'].upper():3s} {res.info['antibacklash']:8s} "
                    f"{time.perf_counter() - t0:5.1f} s  max |e_xy| {m['max_error_xy_mm']:.4f} mm  "
                    f"min margin {_fmt(m['min_margin_nm'])} N m  {state}")
            if stop:
                if log is not None:
                    log(f"interrupted: keeping the {len(results)} runs of {total} done so far")
                raise RunsInterrupted(results)
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)
    return results


class RunsInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`run_all`; ``results`` holds the runs done so far (the last one
    possibly partial)."""

    def __init__(self, results):
        super().__init__()
        self.results = results


def _fmt(v, spec=".3g"):
    return "-" if v is None else format(v, spec)


def summary(scenario, results) -> dict:
    """The summary.json document."""
    return jsonable({"robot": scenario.robot.to_dict(), "scenario": scenario.describe(),
                     "runs": [r.metrics() for r in results]})


def summary_markdown(doc: dict) -> str:
    """summary.md: the run table a person reads first, and the paper's claims checked."""
    sc = doc["scenario"]
    lines = ["# antibacklash: experiment summary", "",
             f"Robot `{doc['robot']['name']}` ({len(doc['robot']['legs'])} legs), "
             f"plant `{sc['plant']['type']}`, {sc['samples']} samples at {sc['period'] * 1e3:g} ms "
             f"({sc['duration_s']:.3f} s), rl = {sc['rl']} N m.", "",
             "| controller | antibacklash | max e_xy [mm] | rms e_xy [mm] | max e_psi [mrad] | "
             "energy u.u [N²m²s] | energy mech [J] | sign changes | min margin [N m] | "
             "infeasible | peak torque [N m] | step [us] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in doc["runs"]:
        flag = " (partial)" if m.get("partial") else ""
        lines.append(
            f"| {m['controller'].upper()}{flag} | {m['antibacklash']} | {m['max_error_xy_mm']:.4f} | "
            f"{m['rms_error_xy_mm']:.4f} | {m['max_error_psi_mrad']:.4f} | {m['energy_u2']:.1f} | "
            f"{m['energy_mech']:.2f} | {m['sign_changes']} | {_fmt(m['min_margin_nm'], '.3f')} | "
            f"{m['infeasible_steps']} | {[round(v, 1) for v in m['peak_torque_nm']]} | "
            f"{m['step_time_us_median']:.0f} |")
    checks = claims(doc["runs"])
    if checks:
        lines += ["", "## The paper's claims, measured", ""]
        lines += [f"- {'holds' if ok else 'DOES NOT HOLD'}: {text}" for ok, text in checks]
    lines += ["", "Figures: `fig3_trajectory.png`, `fig5_torques.png`, `fig6_idc.png`, "
              "`fig7_smc.png`, `fig8_gpc.png`, `energy.png`.", ""]
    return "\n".join(lines)


def claims(runs: list[dict]) -> list[tuple[bool, str]]:
    """The paper's claims evaluated on the runs that are present: (holds, statement)."""
    by = {(m["controller"], m["antibacklash"]): m for m in runs}
    out = []
    for ctl in ("idc", "smc"):
        base = by.get((ctl, "none"))
        for ab in ("optimal", "paper"):
            m = by.get((ctl, ab))
            if m is None or base is None:
                continue
            ok = (m["min_margin_nm"] is not None and m["min_margin_nm"] >= 0
                  and not any(m["sign_changes"]) and m["infeasible_steps"] == 0)
            out.append((ok, f"{ctl.upper()} {ab}: every drive keeps its sign with the margin "
                            f"(min margin {_fmt(m['min_margin_nm'])} N m, sign changes "
                            f"{m['sign_changes']}, infeasible steps {m['infeasible_steps']})"))
            ratio = m["max_error_xy_mm"] / base["max_error_xy_mm"]
            out.append((abs(ratio - 1) <= 0.05,
                        f"{ctl.upper()} {ab}: tracking error equals the unconstrained one within "
                        f"5% (ratio {ratio:.3f})"))
            e = m["energy_u2"] / base["energy_u2"]
            out.append((1.5 <= e <= 20, f"{ctl.upper()} {ab}: drive energy u.u is severalfold "
                                        f"(x{e:.2f}, expected 1.5-20)"))
    g0, gq, gp = by.get(("gpc", "none")), by.get(("gpc", "qp")), by.get(("gpc", "preload"))
    if g0 and gq:
        ok = gq["min_margin_nm"] is not None and gq["min_margin_nm"] >= 0
        out.append((ok, f"GPC qp: the sign requirement holds (min margin "
                        f"{_fmt(gq['min_margin_nm'])} N m)"))
        others = [by[k]["max_error_xy_mm"] for k in (("idc", "optimal"), ("smc", "optimal"))
                  if k in by]
        worse = gq["max_error_xy_mm"] > g0["max_error_xy_mm"] and all(
            gq["max_error_xy_mm"] > o for o in others)
        out.append((worse, f"GPC qp tracks worse ({gq['max_error_xy_mm']:.4f} mm) than GPC none "
                           f"({g0['max_error_xy_mm']:.4f} mm) and IDC/SMC optimal "
                           f"({', '.join(f'{o:.4f}' for o in others)} mm)"))
    if g0 and gp:
        ok = gp["min_margin_nm"] is not None and gp["min_margin_nm"] >= 0
        ratio = gp["max_error_xy_mm"] / g0["max_error_xy_mm"]
        out.append((ok and abs(ratio - 1) <= 0.05,
                    f"GPC preload: requirement holds (min margin {_fmt(gp['min_margin_nm'])} N m) "
                    f"with the tracking of GPC none (ratio {ratio:.3f})"))
    ref = by.get(("idc", "none"))
    if ref:
        out.append((ref["max_error_xy_mm"] <= 0.05,
                    f"IDC with the exact model tracks within 0.05 mm "
                    f"({ref['max_error_xy_mm']:.4f} mm)"))
    return out


def pick(results, controller: str | None = None, constrained: bool | None = None):
    """The first result matching a controller type and whether antibacklash is on."""
    for r in results:
        if controller is not None and r.info.get("controller") != controller:
            continue
        if constrained is not None and (r.info.get("antibacklash") != "none") != constrained:
            continue
        return r
    return None


def write_outputs(scenario, results, out, *, interrupted: bool = False) -> dict:
    """Write figures, summary.json and summary.md; returns the summary document.

    ``interrupted`` marks summaries of a run that was stopped before every run finished.
    """
    from .trajectory.figures import save_fig3

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    save_fig3(scenario.reference, scenario.robot, out / "fig3_trajectory.png",
              getattr(scenario.reference, "path", None))
    free = pick(results, "idc", False) or pick(results, None, False)
    held = pick(results, "idc", True) or pick(results, None, True)
    if free is not None and held is not None:
        figures.torques_figure(free, held, out / "fig5_torques.png")
    for ctl, (name, title) in FIGURE_OF.items():
        runs = [r for r in results if r.info.get("controller") == ctl]
        if runs:
            figures.tracking_figure(runs, out / name, title)
    figures.energy_figure(results, out / "energy.png")
    doc = summary(scenario, results)
    text = summary_markdown(doc)
    if interrupted:
        doc["interrupted"] = True
        text = (f"**PARTIAL: interrupted after {len(results)} of {len(scenario.runs)} runs.**\n\n"
                + text)
    (out / "summary.json").write_text(json.dumps(doc, indent=2))
    (out / "summary.md").write_text(text)
    return doc


def run_experiment(scenario, out, *, log=None) -> dict:
    """Simulate every run and write all outputs; ``log`` defaults to stderr lines."""
    if log is None:
        def log(text):
            print(text, file=sys.stderr, flush=True)
    try:
        results = run_all(scenario, log=log)
    except RunsInterrupted as stop:
        if stop.results:
            write_outputs(scenario, stop.results, out, interrupted=True)
        raise
    return write_outputs(scenario, results, out)
