"""The output folder of each study: summaries, figures, and the functions that run a study and
write its folder (docs/design.md, section 10).

* :func:`run_experiment` / :func:`write_experiment`: the paper's experiment (``antibacklash
  run``): ``fig3_trajectory.png``, ``fig5_torques.png``, ``fig6_idc.png``, ``fig7_smc.png``,
  ``fig8_gpc.png``, ``energy.png``, ``summary.json`` and ``summary.md``. A run that stops early is
  kept, marked ``partial`` in both summaries.
* :func:`run_backlash_study` / :func:`write_study`: the backlash study (``antibacklash
  backlash``): ``summary.json``, ``summary.md``, ``tracking_*.png``, ``deflection.png``,
  ``error_vs_play.png``.

Every folder also holds ``scenario.toml`` (:meth:`Scenario.to_toml
<antibacklash.scenario.Scenario.to_toml>`: ``antibacklash run`` on it reproduces the runs) and
each run's time series in ``runs/<NN>_<controller>_<method>/`` (:meth:`Result.save
<antibacklash.simulation.Result.save>`, read back with :meth:`Result.load
<antibacklash.simulation.Result.load>`). ``formats`` (default ``("png",)``) lists the file
types each figure is written in (``png``, ``pdf``, ``svg``).
"""

from __future__ import annotations

import functools
import json
import logging
from collections.abc import Callable
from typing import Any

from ..errors import RunsInterrupted
from ..provenance import provenance
from ..studies.backlash import at_play, run_label, run_study, study_scenario, study_summary
from ..studies.paper import claims, fmt, gpc_penalty_study, penalty_pairs, pick, run_all, summary
from . import figures
from .folder import OutputFolder
from .trajectory import plot_reference

logger = logging.getLogger(__name__)

#: Tracking figures of the experiment: file stem (the paper's figure number) and title.
FIGURE_OF = {"idc": ("fig6_idc", "IDC without and with the antibacklash condition"),
             "smc": ("fig7_smc", "SMC without and with the antibacklash condition"),
             "gpc": ("fig8_gpc", "GPC without and with the antibacklash condition")}
#: The file types of the figures (``--format``).
FORMATS = ("png", "pdf", "svg")
SCENARIO_NAME = "scenario.toml"


def _write_figure(folder, fig, stem: str, formats) -> None:
    """Save ``fig`` as ``stem.<format>`` for each format, recorded in the folder's manifest."""
    for kind in formats or ("png",):
        logger.debug("wrote %s", figures.save(fig, folder.path(f"{stem}.{kind}")))


def run_folder_name(k: int, result, prefix: str = "") -> str:
    """The sub-folder of a run's time series, e.g. ``runs/03_idc_paper``.

    Parameters
    ----------
    k : int
        The run's number, from 1.
    result : Result
        Its controller and method name the folder.
    prefix : str
        Before the number (the backlash study's ``play5_``).

    Returns
    -------
    str
    """
    tag = str(result.info.get("antibacklash", "none")).replace("-", "_")
    extra = "_unload" if result.info.get("unload_rate") else ""
    return f"runs/{prefix}{k:02d}_{result.info.get('controller', 'run')}_{tag}{extra}"


# ------------------------------------------------------------------------ the paper's experiment
def summary_markdown(doc: dict) -> str:
    """summary.md: the run table a person reads first, and the paper's claims checked.

    Parameters
    ----------
    doc : dict
        The experiment's ``summary.json`` document.

    Returns
    -------
    str
    """
    sc = doc["scenario"]
    lines = ["# antibacklash: experiment summary", "",
             f"Robot `{doc['robot']['name']}` ({len(doc['robot']['legs'])} legs), "
             f"plant `{sc['plant']['type']}`, {sc['samples']} samples at {sc['period'] * 1e3:g} ms "
             f"({sc['duration_s']:.3f} s), rl = {sc['rl']} N m.", "",
             "| controller | antibacklash | max e_xy [mm] | rms e_xy [mm] | max e_psi [mrad] | "
             "energy u.u [N²m²s] | energy mech [J] | sign changes | min margin [N m] | "
             "infeasible | peak torque [N m] | step [us] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    limits = sc.get("lb") is not None or sc.get("ub") is not None
    for m in doc["runs"]:
        flag = " (partial)" if m.get("partial") else ""
        # a run without antibacklash or limits has no requirement to miss: its sign changes tell
        infeasible = (f"{m['infeasible_steps']}"
                      if m["antibacklash"] != "none" or limits else "-")
        lines.append(
            f"| {m['controller'].upper()}{flag} | {m['antibacklash']} | {m['max_error_xy_mm']:.4f} | "
            f"{m['rms_error_xy_mm']:.4f} | {m['max_error_psi_mrad']:.4f} | {m['energy_u2']:.1f} | "
            f"{m['energy_mech']:.2f} | {m['sign_changes']} | {fmt(m['min_margin_nm'], '.3f')} | "
            f"{infeasible} | {[round(v, 1) for v in m['peak_torque_nm']]} | "
            f"{m['step_time_us_median']:.0f} |")
    by = {(m["controller"], m["antibacklash"]): m for m in doc["runs"]}
    steps = doc.get("paper_steps") or []
    if steps:
        lines += ["", "## The paper's Steps 1-5, as written and as repaired", "",
                  "`paper-literal` takes the steps as written: Step 4 picks the candidate nearest "
                  "rl, Step 5 checks it and clips to the torque limits only. `paper` is the "
                  "repaired reading: Step 5 rejects a candidate that breaks another bound and "
                  "tries the next; on a feasible problem that leaves only the end of the feasible "
                  "y2 interval nearest 0, the `optimal` choice.", "",
                  "| run | infeasible steps | min margin [N m] | max e_xy [mm] | energy u.u | "
                  "largest difference to optimal [N m] |", "|---|---|---|---|---|---|"]
        for r in steps:
            m = by.get((r["controller"], r["antibacklash"]))
            if m is not None:
                lines.append(f"| {r['controller'].upper()} {r['antibacklash']} | "
                             f"{m['infeasible_steps']} of {m.get('steps', '?')} | "
                             f"{fmt(m['min_margin_nm'], '.3f')} | {m['max_error_xy_mm']:.4f} | "
                             f"{m['energy_u2']:.1f} | {r['max_difference_to_optimal_nm']:.3g} |")
    groups = claims(doc)
    for group, title in (("paper", "The paper's claims, measured"),
                         ("ours", "Our claims (beyond the paper), measured")):
        if groups.get(group):
            lines += ["", f"## {title}", ""]
            lines += [f"- {'holds' if ok else 'DOES NOT HOLD'}: {text}" for ok, text in groups[group]]
    penalty = doc.get("gpc_penalty") or []
    files = doc.get("figures") or [f"{s}.png" for s in ("fig3_trajectory", "fig5_torques",
                                                        "fig6_idc", "fig7_smc", "fig8_gpc",
                                                        "energy")]
    if penalty:
        lines += ["", "## GPC against its torque penalty", "",
                  "| lam [m²/(N m)²] | output weights q | GPC none max e_xy [mm] | "
                  "GPC qp max e_xy [mm] | qp / none |", "|---|---|---|---|---|"]
        for (lam, q), v in penalty_pairs(penalty).items():
            lines.append(f"| {lam:.0e} | {list(q)} | {v['none']:.4f} | {v['qp']:.4f} | "
                         f"{v['qp'] / v['none']:.2f} |")
        ref = [f"{k[0].upper()} optimal {by[k]['max_error_xy_mm']:.4f} mm"
               for k in (("idc", "optimal"), ("smc", "optimal")) if k in by]
        if ref:
            lines += ["", f"For comparison: {', '.join(ref)}."]
    lines += ["", "Figures: " + ", ".join(f"`{f}`" for f in files) + ".", ""]
    return "\n".join(lines)


def _experiment_figures(scenario, results, doc, penalty) -> dict[str, Callable[[], Any]]:
    """The figures of an experiment's folder: file stem -> a function that draws it."""
    plots: dict[str, Callable[[], Any]] = {
        "fig3_trajectory": lambda: plot_reference(scenario.reference, scenario.robot)}
    free = pick(results, "idc", False) or pick(results, None, False)
    held = pick(results, "idc", True) or pick(results, None, True)
    if free is not None and held is not None:
        plots["fig5_torques"] = lambda: figures.torques_figure(free, held)
    for ctl, (stem, title) in FIGURE_OF.items():
        runs = [r for r in results if r.info.get("controller") == ctl]
        if runs:
            plots[stem] = functools.partial(figures.tracking_figure, runs, title=title)
    plots["energy"] = lambda: figures.energy_figure(results)
    if penalty:
        plots["gpc_penalty"] = lambda: figures.penalty_figure(doc)
    return plots


def write_experiment(scenario, results, out, *, interrupted: bool = False,
                     penalty: list[dict] | None = None, formats=("png",)) -> dict:
    """Write summary.json, summary.md and the figures; returns the summary document.

    ``interrupted`` marks summaries of a run that was stopped before every run finished;
    ``penalty`` holds the rows of :func:`~antibacklash.studies.paper.gpc_penalty_study`. The
    summaries are written first, then the figures; the folder's manifest lists what this run
    wrote (:class:`~.folder.OutputFolder`), and a Ctrl-C while the figures are written keeps the
    summaries and says so in the manifest.

    Parameters
    ----------
    scenario : Scenario
    results : sequence of Result
    out : path-like
        The output folder.
    interrupted : bool
    penalty : list of dict, optional
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).

    Returns
    -------
    dict
        The summary document.
    """
    folder = OutputFolder(out, "run")
    doc = summary(scenario, results, penalty)
    names = [run_folder_name(k, r) for k, r in enumerate(results, 1)]
    doc["results"] = names
    plots = _experiment_figures(scenario, results, doc, penalty)
    doc["figures"] = [f"{stem}.{kind}" for stem in plots for kind in formats or ("png",)]
    text = summary_markdown(doc)
    if interrupted:
        doc["interrupted"] = True
        text = (f"**PARTIAL: interrupted after {len(results)} of {len(scenario.runs)} runs.**\n\n"
                + text)
    folder.path("summary.json").write_text(json.dumps(doc, indent=2))
    folder.path("summary.md").write_text(text)
    scenario.to_toml(folder.path(SCENARIO_NAME))
    try:
        for name, res in zip(names, results):
            folder.save_result(name, res, scenario.plant_robot())
        for stem, draw in plots.items():
            _write_figure(folder, draw(), stem, formats)
    except KeyboardInterrupt:
        folder.close(complete=False, note="interrupted while the figures were written")
        raise RunsInterrupted(results) from None
    folder.close(complete=not interrupted,
                 note="interrupted: the runs finished so far" if interrupted else "")
    return doc


def run_experiment(scenario, out, *, log=None, formats=("png",), progress=None) -> dict:
    """Simulate every run (:func:`~antibacklash.studies.paper.run_all`) and write the folder
    (:func:`write_experiment`).

    Parameters
    ----------
    scenario : Scenario
    out : path-like
        The output folder.
    log : callable, optional
        ``log(text)`` for the progress lines (default: this module's logger, level INFO).
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).
    progress : bool, optional
        A progress bar over the runs (default: only on a terminal).

    Returns
    -------
    dict
        The summary document (``summary.json``).

    Raises
    ------
    RunsInterrupted
        On Ctrl-C or SIGTERM, after what finished is written, marked interrupted.
    """
    log = logger.info if log is None else log
    try:
        results = run_all(scenario, log=log, progress=progress)
    except RunsInterrupted as stop:
        if stop.results:
            write_experiment(scenario, stop.results, out, interrupted=True, formats=formats)
        raise
    try:
        penalty = gpc_penalty_study(scenario, log=log)
    except KeyboardInterrupt:  # the runs are complete; only the penalty study is lost
        write_experiment(scenario, results, out, interrupted=True, formats=formats)
        raise RunsInterrupted(results) from None
    return write_experiment(scenario, results, out, penalty=penalty, formats=formats)


# ---------------------------------------------------------------------------- the backlash study
def study_markdown(doc: dict) -> str:
    """summary.md: the run table and what the study shows, measured.

    Parameters
    ----------
    doc : dict
        The study's ``summary.json`` document.

    Returns
    -------
    str
    """
    sc = doc["scenario"]
    lines = ["# antibacklash: backlash study", "",
             f"Robot `{doc['robot']['name']}`, backlash plant, {sc['samples']} samples at "
             f"{sc['period'] * 1e3:g} ms, rl = {sc['rl']} N m. Gap crossings and contact loss "
             "count from the start of the path (the first 50 ms after the plant's reset, while "
             "the gears take up their play, lie in the settling rest).", "",
             "| play ['] | run | max e_xy [mm] | max e_psi [mrad] | energy u.u | gap crossings | "
             "contact loss | sign changes (command) | min margin [N m] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for m in doc["runs"]:
        flag = " (partial)" if m.get("partial") else ""
        lines.append(f"| {m['play_arcmin']:g} | {run_label(m)}{flag} | {m['max_error_xy_mm']:.4f} | "
                     f"{m['max_error_psi_mrad']:.4f} | {m['energy_u2']:.0f} | {m['gap_crossings']} | "
                     f"{[round(v, 3) for v in m['contact_loss_fraction']]} | {m['sign_changes']} | "
                     f"{fmt(m['min_margin_nm'], '.3f')} |")
    lines += ["", "## Maximum tracking error against play", ""]
    plays = sorted({m["play_arcmin"] for m in doc["runs"]})
    if len(plays) > 1:
        lo, hi = plays[0], plays[-1]
        lines.append(f"| run | e({lo:g}') [mm] | e({hi:g}') [mm] | ratio |")
        lines.append("|---|---|---|---|")
        for label in dict.fromkeys(run_label(m) for m in doc["runs"]):
            by = {m["play_arcmin"]: m for m in doc["runs"] if run_label(m) == label}
            if lo in by and hi in by:
                a, b = by[lo]["max_error_xy_mm"], by[hi]["max_error_xy_mm"]
                lines.append(f"| {label} | {a:.4f} | {b:.4f} | {b / a:.2f} |")
    else:
        lines.append("(one play only: study several plays for the dependence on the play)")
    lines.append("")
    return "\n".join(lines)


def write_study(scenario, results, out, *, interrupted: bool = False, formats=("png",)) -> dict:
    """Write summary.json, summary.md and the figures (summaries first, listed in the folder's
    manifest); returns the summary document. ``interrupted`` marks a study stopped before every
    run finished.

    Parameters
    ----------
    scenario : Scenario
    results : sequence of (float, Result)
        (play, run) pairs.
    out : path-like
        The output folder.
    interrupted : bool
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).

    Returns
    -------
    dict
        The summary document.
    """
    folder = OutputFolder(out, "backlash")
    doc = study_summary(scenario, results)
    names = [run_folder_name(k, r, f"play{p:g}_") for k, (p, r) in enumerate(results, 1)]
    doc["results"] = names
    text = study_markdown(doc)
    if interrupted:
        doc["interrupted"] = True
        text = f"**PARTIAL: interrupted after {len(results)} runs.**\n\n" + text
    folder.path("summary.json").write_text(json.dumps(doc, indent=2))
    folder.path("summary.md").write_text(text)
    plays = list(dict.fromkeys(p for p, _ in results))
    for j, play in enumerate(plays):  # one scenario per play: `antibacklash run` reproduces it
        name = SCENARIO_NAME if j == 0 else f"scenario_play{play:g}.toml"
        at_play(scenario, play).to_toml(folder.path(name))
    try:
        for name, (_, res) in zip(names, results):
            folder.save_result(name, res, scenario.plant_robot())
        top = max(p for p, _ in results)
        at_top = [r for p, r in results if p == top]
        for ctl in ("idc", "smc", "gpc"):
            runs = [r for r in at_top if r.info.get("controller") == ctl]
            if runs:
                title = f"{ctl.upper()} on the backlash plant, play {top:g} arcmin"
                _write_figure(folder, figures.tracking_figure(runs, title=title),
                              f"tracking_{ctl}", formats)
        free = next((r for r in at_top if r.info.get("antibacklash") == "none"), None)
        held = next((r for r in at_top if r.info.get("antibacklash") != "none"), None)
        pairs = [(top, r) for r in (free, held) if r is not None and "deflection" in r.plant_log]
        if pairs:
            _write_figure(folder, figures.deflection_figure(pairs), "deflection", formats)
        _write_figure(folder, figures.error_vs_play_figure(doc), "error_vs_play", formats)
    except KeyboardInterrupt:
        folder.close(complete=False, note="interrupted while the figures were written")
        raise RunsInterrupted([r for _, r in results]) from None
    folder.close(complete=not interrupted,
                 note="interrupted: the runs finished so far" if interrupted else "")
    return doc


def run_backlash_study(scenario, out, plays=None, *, log=None, formats=("png",),
                       progress=None) -> dict:
    """The backlash study of a scenario (:func:`~antibacklash.studies.backlash.study_scenario`)
    at each play (arcmin; default the scenario's), written to ``out``; returns the summary. A
    Ctrl-C or SIGTERM writes the runs finished so far, marked interrupted, and re-raises
    :class:`~antibacklash.errors.RunsInterrupted`. ``log`` defaults to this module's logger,
    ``formats`` are the figures' file types, ``progress`` a progress bar over the runs (default:
    only on a terminal).

    Parameters
    ----------
    scenario : Scenario
    out : path-like
        The output folder.
    plays : sequence of float, optional
        Total gear plays, arcmin.
    log : callable, optional
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).
    progress : bool, optional

    Returns
    -------
    dict
        The summary document (``summary.json``).
    """
    log = logger.info if log is None else log
    given = (scenario.raw.get("plant") or {}).get("type")
    if given not in (None, "backlash"):
        log(f"note: the scenario's plant.type = {given!r} is replaced by the backlash plant "
            "(the plant this study is about)")
    scenario, plays = study_scenario(scenario, plays)
    scenario.check_reachable()
    log(f"backlash study: {len(scenario.runs)} runs x {len(plays)} plays "
        f"({', '.join(f'{p:g}' for p in plays)} arcmin)")
    try:
        results = run_study(scenario, plays, log=log, progress=progress)
    except RunsInterrupted as stop:
        if stop.results:
            write_study(scenario, stop.results, out, interrupted=True, formats=formats)
        raise
    return write_study(scenario, results, out, formats=formats)


# ------------------------------------------------------------------------------------ the plan
def write_plan(scenario, result, out, *, phase_points: int = 300, formats=("png",)) -> dict:
    """Write ``plan.json``, ``planned.toml`` (the scenario with the time-optimal law),
    ``planned-smooth.toml`` (with the jerk-limited law), ``phase_plane.png`` and
    ``planned_torques.png``; returns the plan document.

    Parameters
    ----------
    scenario : Scenario
    result : Plan
        From :func:`~antibacklash.studies.plan.plan`.
    out : path-like
        The output folder.
    phase_points : int
        Points of the maximum velocity curves.
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).

    Returns
    -------
    dict
        The plan document (``plan.json``).
    """
    import numpy as np
    import tomli_w

    from ..allocation import distribute
    from ..timing import drive_boxes, max_speed
    from ..timing.along import path_dynamics

    folder = OutputFolder(out, "plan")
    ref = scenario.reference
    path_, period = ref.path, float(ref.period)
    described = scenario.describe()
    doc = {"reserve": result.reserve, "lb": described["lb"], "ub": described["ub"],
           "rl": described["rl"], "laws": result.entries()}
    best, box = result.checks.get("time-optimal"), result.checks.get("time-optimal-box")
    if best is not None and box is not None and box.duration > 0:
        doc["antibacklash_time_ratio"] = best.duration / box.duration
    doc["provenance"] = provenance()
    folder.path("plan.json").write_text(json.dumps(doc, indent=2))
    for name, file in (("time-optimal", "planned.toml"), ("jerk-limited", "planned-smooth.toml")):
        if name in result.laws:
            raw = {k: v for k, v in scenario.raw.items() if k not in ("law", "robot", "duration")}
            raw["robot"] = scenario.robot.to_dict()
            raw["law"] = result.laws[name].to_dict()
            folder.path(file).write_text(tomli_w.dumps(raw))
    s = np.linspace(0.0, path_.length, phase_points)
    curves = {"signs and limits": (s, max_speed(path_, scenario.robot, scenario.rl, scenario.lb,
                                                scenario.ub, s)),
              "limits only": (s, max_speed(path_, scenario.robot, np.zeros(scenario.robot.n),
                                           scenario.lb, scenario.ub, s))}
    scenario.to_toml(folder.path(SCENARIO_NAME))
    _write_figure(folder, figures.phase_plane_figure(path_, curves, result.laws, period),
                  "phase_plane", formats)
    if "time-optimal" in result.laws:
        planned = path_.sample(result.laws["time-optimal"], period)
        dyn = path_dynamics(scenario.robot, path_, planned.s)
        b = dyn.force(planned.s_ddot, planned.s_dot)
        lo, hi = drive_boxes(scenario.robot.n, scenario.rl, scenario.lb, scenario.ub)
        u = np.array([distribute(dyn.B[k], b[k], scenario.rl, "optimal", scenario.lb,
                                 scenario.ub).u for k in range(len(planned.t))])
        lb = np.broadcast_to(np.asarray(scenario.lb, float), (scenario.robot.n,))
        ub = np.broadcast_to(np.asarray(scenario.ub, float), (scenario.robot.n,))
        title = (f"Feed-forward torques along the time-optimal law ({planned.t[-1]:.3f} s, "
                 f"reserve {result.reserve:g})")
        _write_figure(folder, figures.planned_torques_figure(planned.t, u, lo, hi, lb, ub,
                                                             title=title),
                      "planned_torques", formats)
    folder.close(complete=True)
    return doc

