"""The output folder of the paper's experiment (``antibacklash run``, docs/design.md, section 10).

:func:`write_experiment` writes an :class:`~antibacklash.studies.paper.Experiment`
(:func:`~antibacklash.studies.paper.experiment`): ``fig3_trajectory.png``, ``fig5_torques.png``,
``fig6_idc.png``, ``fig7_smc.png``, ``fig8_gpc.png``, ``energy.png``, ``gpc_penalty.png``,
``summary.json`` and ``summary.md``; :func:`run_experiment` runs the study and writes it. A run
that stops early is kept, marked ``partial`` in both summaries.

The folder also holds ``scenario.toml`` (:meth:`Scenario.to_toml
<antibacklash.scenario.Scenario.to_toml>`: ``antibacklash run`` on it reproduces the runs) and
each run's time series in ``runs/<NN>_<controller>_<method>/`` (:meth:`Result.save
<antibacklash.simulation.Result.save>`, read back with :meth:`Result.load
<antibacklash.simulation.Result.load>`). ``formats`` (default ``("png",)``) lists the file
types each figure is written in (``png``, ``pdf``, ``svg``).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

from ..studies.paper import Experiment, experiment, fmt, penalty_pairs, recorded_claims, summary
from . import figures
from .trajectory import plot_reference
from .writing import (
    FORMATS,
    error_columns,
    failing_cleanly,
    open_study_folder,
    run_folder_name,
    write_figure,
    write_scenario,
    write_then_reraise,
    writing_figures,
)

__all__ = ["FIGURE_OF", "FORMATS", "run_experiment", "summary_markdown", "write_experiment",
           "write_experiment_folder"]

#: Tracking figures of the experiment: file stem (the paper's figure number) and title.
FIGURE_OF = {"idc": ("fig6_idc", "IDC without and with the antibacklash condition"),
             "smc": ("fig7_smc", "SMC without and with the antibacklash condition"),
             "gpc": ("fig8_gpc", "GPC without and with the antibacklash condition")}


def _drive_count(robot: dict) -> str:
    """"4 legs" for an n-RRR robot document, "4 drives" for another (its ``actuated`` list)."""
    if "legs" in robot:
        return f"{len(robot['legs'])} legs"
    return f"{len(robot.get('actuated', robot.get('drives', [])))} drives"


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
    columns = error_columns(doc["robot"])
    lines = ["# antibacklash: experiment summary", "",
             f"Robot `{doc['robot']['name']}` ({_drive_count(doc['robot'])}), "
             f"plant `{sc['plant']['type']}`, {sc['samples']} samples at {sc['period'] * 1e3:g} ms "
             f"({sc['duration_s']:.3f} s simulated, samples x period), rl = {sc['rl']} N m.", "",
             f"| controller | antibacklash | {' | '.join(h for h, _ in columns)} | "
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
            f"| {m['controller'].upper()}{flag} | {m['antibacklash']} | "
            f"{' | '.join(fmt(m.get(k), '.4f') if k else '-' for _, k in columns)} | "
            f"{m['energy_u2']:.1f} | "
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
    groups = recorded_claims(doc)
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


def _experiment_figures(study: Experiment, doc: dict) -> dict[str, Callable[[], Any]]:
    """The figures of an experiment's folder: file stem -> a function that draws it."""
    scenario = study.scenario
    plots: dict[str, Callable[[], Any]] = {
        "fig3_trajectory": lambda: plot_reference(scenario.reference, scenario.robot)}
    pair = study.torque_pair()
    if pair is not None:
        plots["fig5_torques"] = lambda: figures.torques_figure(*pair)
    for ctl, (stem, title) in FIGURE_OF.items():
        runs = study.of_controller(ctl)
        if runs:
            plots[stem] = functools.partial(figures.tracking_figure, runs, title=title)
    plots["energy"] = lambda: figures.energy_figure(study.runs)
    if study.penalty:
        plots["gpc_penalty"] = lambda: figures.penalty_figure(doc)
    return plots


@failing_cleanly
def write_experiment_folder(study: Experiment, out, *, formats=("png",)) -> dict:
    """Write an experiment's summary.json, summary.md, scenario.toml, runs and figures; returns
    the summary document (the study's, with the run folders, the figure files and, when the
    study was interrupted, ``interrupted``).

    The summaries are written first, then the figures; the folder's manifest lists what this run
    wrote (:class:`~.folder.OutputFolder`), and a Ctrl-C while the figures are written keeps the
    summaries and says so in the manifest.

    Parameters
    ----------
    study : Experiment
    out : path-like
        The output folder.
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).

    Returns
    -------
    dict
        The summary document.
    """
    scenario, results = study.scenario, study.runs
    names = [run_folder_name(k, r) for k, r in enumerate(results, 1)]
    plots = _experiment_figures(study, study.summary)  # the penalty figure reads its rows and runs
    folder, doc = open_study_folder(
        out, "run", study, summary_markdown, f"{len(results)} of {len(scenario.runs)} runs",
        results=names, figures=[f"{stem}.{kind}" for stem in plots for kind in formats or ("png",)])
    write_scenario(folder, scenario)
    with writing_figures(folder, study.interrupted, results):
        for name, res in zip(names, results):
            folder.save_result(name, res, scenario.plant_robot())
        for stem, draw in plots.items():
            write_figure(folder, draw(), stem, formats)
    return doc


def write_experiment(scenario, results, out, *, interrupted: bool = False,
                     penalty: list[dict] | None = None, formats=("png",)) -> dict:
    """Write the folder of an experiment's runs (:func:`write_experiment_folder` of the
    :class:`~antibacklash.studies.paper.Experiment` they make); returns the summary document.

    ``interrupted`` marks summaries of a run that was stopped before every run finished;
    ``penalty`` holds the rows of :func:`~antibacklash.studies.paper.gpc_penalty_study`.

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
    results = list(results)
    study = Experiment(scenario, results, penalty, summary(scenario, results, penalty),
                       interrupted=interrupted)
    return write_experiment_folder(study, out, formats=formats)


def run_experiment(scenario, out, *, log=None, formats=("png",), progress=None) -> dict:
    """Run the experiment (:func:`~antibacklash.studies.paper.experiment`) and write its folder
    (:func:`write_experiment_folder`).

    Parameters
    ----------
    scenario : Scenario
    out : path-like
        The output folder.
    log : callable, optional
        ``log(text)`` for the progress lines (default: the study's logger, level INFO).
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
    study = experiment(scenario, log=log, progress=progress)
    return write_then_reraise(study, write_experiment_folder, out, formats=formats)
