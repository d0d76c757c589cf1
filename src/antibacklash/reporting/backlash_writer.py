"""The output folder of the backlash study (``antibacklash backlash``, docs/design.md, section 10).

:func:`write_study_folder` writes a :class:`~antibacklash.studies.backlash_study.BacklashStudy`
(:func:`~antibacklash.studies.backlash_study.backlash_study`): ``summary.json``, ``summary.md``,
``tracking_*.png``, ``deflection.png``, ``error_vs_play.png``, one ``scenario.toml`` per play
and the runs' time series; :func:`run_backlash_study` runs the study and writes it.
"""

from __future__ import annotations

from ..studies.backlash_study import (
    BacklashStudy,
    backlash_study,
    play_of,
    play_text,
    run_label,
    study_summary,
)
from ..studies.paper import fmt
from . import figures
from .writing import (
    SCENARIO_NAME,
    error_columns,
    failing_cleanly,
    open_study_folder,
    run_folder_name,
    write_figure,
    write_scenario,
    write_then_reraise,
    writing_figures,
)

__all__ = ["run_backlash_study", "study_markdown", "write_study", "write_study_folder"]


def _effort_unit(doc: dict) -> str:
    """The drives' effort unit of a study document: N m, N (prismatic drives, as the plant's
    parameters name them) or both."""
    runs = doc.get("runs") or [{}]
    kinds = set((runs[0].get("plant_parameters") or {}).get("drive_kinds") or ["revolute"])
    return {frozenset({"revolute"}): "N m", frozenset({"prismatic"}): "N"}.get(
        frozenset(kinds), "N m or N")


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
    unit = play_of(doc["runs"][0])[1] if doc["runs"] else "arcmin"
    symbol = "'" if unit == "arcmin" else unit
    effort = _effort_unit(doc)
    err, _, ang = error_columns(doc["robot"])
    lines = ["# antibacklash: backlash study", "",
             f"Robot `{doc['robot']['name']}`, backlash plant, {sc['samples']} samples at "
             f"{sc['period'] * 1e3:g} ms, rl = {sc['rl']} {effort}. Gap crossings and contact loss "
             "count from the start of the path (the first 50 ms after the plant's reset, while "
             "the gears take up their play, lie in the settling rest).", "",
             f"| play [{symbol}] | run | {err[0]} | {ang[0]} | energy u.u | gap crossings | "
             f"contact loss | sign changes (command) | min margin [{effort}] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for m in doc["runs"]:
        flag = " (partial)" if m.get("partial") else ""
        lines.append(f"| {play_of(m)[0]:g} | {run_label(m)}{flag} | {fmt(m.get(err[1]), '.4f')} | "
                     f"{fmt(m.get(ang[1]) if ang[1] else None, '.4f')} | {m['energy_u2']:.0f} | "
                     f"{m['gap_crossings']} | "
                     f"{[round(v, 3) for v in m['contact_loss_fraction']]} | {m['sign_changes']} | "
                     f"{fmt(m['min_margin_nm'], '.3f')} |")
    lines += ["", "## Maximum tracking error against play", ""]
    plays = sorted({play_of(m)[0] for m in doc["runs"]})
    if len(plays) > 1:
        lo, hi = plays[0], plays[-1]
        lines.append(f"| run | e({play_text(lo, unit)}) [mm] | e({play_text(hi, unit)}) [mm] | "
                     "ratio |")
        lines.append("|---|---|---|---|")
        for label in dict.fromkeys(run_label(m) for m in doc["runs"]):
            by = {play_of(m)[0]: m for m in doc["runs"] if run_label(m) == label}
            if lo in by and hi in by:
                a, b = by[lo][err[1]], by[hi][err[1]]
                lines.append(f"| {label} | {a:.4f} | {b:.4f} | {b / a:.2f} |")
    else:
        lines.append("(one play only: study several plays for the dependence on the play)")
    lines.append("")
    return "\n".join(lines)


@failing_cleanly
def write_study_folder(study: BacklashStudy, out, *, formats=("png",)) -> dict:
    """Write a backlash study's summary.json, summary.md, scenarios, runs and figures
    (summaries first, listed in the folder's manifest); returns the summary document (the
    study's, with the run folders and, when the study was interrupted, ``interrupted``).

    Parameters
    ----------
    study : BacklashStudy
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
    names = [run_folder_name(k, r, f"play{p:g}_") for k, (p, r) in enumerate(results, 1)]
    folder, doc = open_study_folder(out, "backlash", study, study_markdown, f"{len(results)} runs",
                                    results=names)
    for j, play in enumerate(study.played()):  # one scenario per play: `antibacklash run` reproduces it
        name = SCENARIO_NAME if j == 0 else f"scenario_play{play:g}.toml"
        write_scenario(folder, study.scenario_at(play), name)
    with writing_figures(folder, study.interrupted, [r for _, r in results]):
        for name, (_, res) in zip(names, results):
            folder.save_result(name, res, scenario.plant_robot())
        top = study.top_play()
        unit = play_of(doc["runs"][0])[1] if doc.get("runs") else "arcmin"
        for ctl, runs in study.tracking().items():
            title = f"{ctl.upper()} on the backlash plant, play {top:g} {unit}"
            write_figure(folder, figures.tracking_figure(runs, title=title), f"tracking_{ctl}",
                         formats)
        pairs = study.deflection_pairs()
        if pairs:
            write_figure(folder, figures.deflection_figure(pairs), "deflection", formats)
        write_figure(folder, figures.error_vs_play_figure(doc), "error_vs_play", formats)
    return doc


def write_study(scenario, results, out, *, interrupted: bool = False, formats=("png",)) -> dict:
    """Write the folder of a backlash study's (play, run) pairs (:func:`write_study_folder` of
    the :class:`~antibacklash.studies.backlash_study.BacklashStudy` they make); returns the
    summary document. ``interrupted`` marks a study stopped before every run finished.

    Parameters
    ----------
    scenario : Scenario
        The study's scenario (:func:`~antibacklash.studies.backlash_study.study_scenario`).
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
    results = list(results)
    study = BacklashStudy(scenario, results, list(dict.fromkeys(p for p, _ in results)),
                          study_summary(scenario, results), interrupted=interrupted)
    return write_study_folder(study, out, formats=formats)


def run_backlash_study(scenario, out, plays=None, *, log=None, formats=("png",),
                       progress=None) -> dict:
    """The backlash study of a scenario (:func:`~antibacklash.studies.backlash_study.backlash_study`)
    at each play (arcmin; default the scenario's), written to ``out``
    (:func:`write_study_folder`); returns the summary. A Ctrl-C or SIGTERM writes the runs
    finished so far, marked interrupted, and re-raises
    :class:`~antibacklash.errors.RunsInterrupted`. ``log`` defaults to the study's logger,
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
    study = backlash_study(scenario, plays, log=log, progress=progress)
    return write_then_reraise(study, write_study_folder, out, formats=formats)
