"""The output folder of a plan (``antibacklash plan``, docs/design.md, sections 10 and 12).

:func:`write_plan_folder` writes a :class:`~antibacklash.studies.plan.PlanStudy`
(:func:`~antibacklash.studies.plan.plan_outputs`): ``plan.json``, ``planned.toml`` (the scenario
with the time-optimal law), ``planned-smooth.toml`` (with the jerk-limited law),
``scenario.toml``, ``phase_plane.png`` and ``planned_torques.png``; with the smooth
time-optimal law also ``planned-fast-smooth.toml`` and ``smooth_law.png`` (:func:`laws_figure`:
``s'(s)`` and the feed-forward torques of the time-optimal and the smooth time-optimal law).
:func:`write_plan` takes the :class:`~antibacklash.studies.plan.Plan` and makes the study first.
"""

from __future__ import annotations

from ..errors import ArgumentError
from ..studies.plan import SMOOTH, PlanStudy, plan_outputs
from . import figures
from .folder import OutputFolder
from .writing import (
    failing_cleanly,
    scenario_inputs,
    study_unit,
    write_figure,
    write_scenario,
)

__all__ = ["laws_figure", "write_plan", "write_plan_folder"]


def laws_figure(study: PlanStudy):
    """The smooth time-optimal law against the others: ``s'(s)`` of the time-optimal, the
    jerk-limited and the smooth time-optimal law with the maximum velocity curve (top), and per
    drive the feed-forward torques of the time-optimal and the smooth law against time with
    the limits and the sign margin.

    Parameters
    ----------
    study : PlanStudy
        With the smooth law (``smooth_torques``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    sm = study.smooth_torques
    if sm is None:
        raise ArgumentError("laws_figure: the plan has no smooth time-optimal law")
    n = sm.u.shape[1]
    fig = Figure(figsize=(11, 2.2 * (n + 1) + 1.0), layout="constrained")
    axes = fig.subplots(n + 1, 1)
    ax = axes[0]
    s, v = study.curves["signs and limits"]
    ax.plot(s, v, lw=2.2, alpha=0.4, color="grey", label="max speed, signs and limits")
    for name, color in (("time-optimal", "tab:orange"), ("jerk-limited", "tab:green"),
                        (SMOOTH, "tab:blue")):
        if name in study.profiles:
            ps, pv, duration = study.profiles[name]
            ax.plot(ps, pv, lw=1.2, color=color, label=f"{name} ({duration:.3f} s)")
    ax.set_xlabel("path length $s$ [m]")
    ax.set_ylabel(r"$\dot s$ [m/s]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_title("The laws in the phase plane and their feed-forward torques (\"optimal\")")
    bang = study.torques
    for i in range(n):
        ax = axes[i + 1]
        if bang is not None:
            ax.plot(bang.t, bang.u[:, i], lw=0.8, color="tab:orange", alpha=0.8,
                    label="time-optimal")
        ax.plot(sm.t, sm.u[:, i], lw=1.1, color="tab:blue", label=SMOOTH)
        for value, style in ((sm.lb[i], "-"), (sm.ub[i], "-")):
            ax.axhline(value, color="k", lw=0.8, ls=style)
        for value in (sm.lo[i], sm.hi[i]):
            if abs(value) < max(abs(sm.lb[i]), abs(sm.ub[i])):
                ax.axhline(value, color="tab:red", lw=0.8, ls="--")
        ax.set_ylabel(f"$u_{{{i + 1}}}$ [N m]")
        ax.grid(alpha=0.3)
        if i == 0:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    axes[-1].set_xlabel("time $t$ [s]")
    return fig


@failing_cleanly
def write_plan_folder(study: PlanStudy, out, *, formats=("png",)) -> dict:
    """Write the folder of a plan; returns the plan document (``plan.json``).

    Parameters
    ----------
    study : PlanStudy
    out : path-like
        The output folder.
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).

    Returns
    -------
    dict
        The plan document.
    """
    import tomli_w

    folder = OutputFolder(out, "plan", scenario_inputs(study.scenario), study_unit(study))
    doc = study.document
    folder.write_document("plan.json", doc)
    for file, raw in study.planned.items():
        folder.path(file).write_text(tomli_w.dumps(raw))
    write_scenario(folder, study.scenario)
    profiles = {k: v for k, v in study.profiles.items() if k != SMOOTH}  # as before the smooth law
    write_figure(folder, figures.phase_plane_figure(study.curves, profiles), "phase_plane",
                 formats)
    if study.smooth_torques is not None:
        write_figure(folder, laws_figure(study), "smooth_law", formats)
    if study.torques is not None:
        tq = study.torques
        title = (f"Feed-forward torques along the time-optimal law ({tq.t[-1]:.3f} s, "
                 f"reserve {study.plan.reserve:g})")
        write_figure(folder, figures.planned_torques_figure(tq.t, tq.u, tq.lo, tq.hi, tq.lb,
                                                            tq.ub, title=title),
                     "planned_torques", formats)
    folder.close(complete=True)
    return doc


def write_plan(scenario, result, out, *, phase_points: int = 300, formats=("png",)) -> dict:
    """Write ``plan.json``, ``planned.toml`` (the scenario with the time-optimal law),
    ``planned-smooth.toml`` (with the jerk-limited law), ``phase_plane.png`` and
    ``planned_torques.png``; returns the plan document. The study of the plan
    (:func:`~antibacklash.studies.plan.plan_outputs`), then :func:`write_plan_folder`.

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
    study = plan_outputs(scenario, result, phase_points=phase_points)
    return write_plan_folder(study, out, formats=formats)
