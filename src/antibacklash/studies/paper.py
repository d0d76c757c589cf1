"""The paper's experiment (and any scenario): every run simulated, its summary and the claims.

:func:`run_all` simulates each run of a scenario (a Ctrl-C keeps what finished), :func:`summary`
is the ``summary.json`` document and :func:`claims` the paper's claims measured on the runs.
:func:`antibacklash.reporting.run_experiment` runs this and writes the figures and summaries.
"""

from __future__ import annotations

import signal
import threading
import time
import warnings

from ..errors import RunsInterrupted
from ..simulation import jsonable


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
                    f"min margin {fmt(m['min_margin_nm'])} N m  {state}")
            if stop:
                if log is not None:
                    log(f"interrupted: keeping the {len(results)} runs of {total} done so far")
                raise RunsInterrupted(results)
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)
    return results


def fmt(v, spec=".3g") -> str:
    """A number for a table, "-" for None."""
    return "-" if v is None else format(v, spec)


def summary(scenario, results) -> dict:
    """The summary.json document."""
    return jsonable({"robot": scenario.robot.to_dict(), "scenario": scenario.describe(),
                     "runs": [r.metrics() for r in results]})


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
                            f"(min margin {fmt(m['min_margin_nm'])} N m, sign changes "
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
                        f"{fmt(gq['min_margin_nm'])} N m)"))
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
                    f"GPC preload: requirement holds (min margin {fmt(gp['min_margin_nm'])} N m) "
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
