"""The output folder of a plan (``antibacklash plan``, docs/design.md, sections 10 and 12).

:func:`write_plan_folder` writes a :class:`~antibacklash.studies.plan.PlanStudy`
(:func:`~antibacklash.studies.plan.plan_outputs`): ``plan.json``, ``planned.toml`` (the scenario
with the time-optimal law), ``planned-smooth.toml`` (with the jerk-limited law),
``scenario.toml``, ``phase_plane.png`` and ``planned_torques.png``. :func:`write_plan` takes the
:class:`~antibacklash.studies.plan.Plan` and makes the study first.
"""

from __future__ import annotations

import json

from ..studies.plan import PlanStudy, plan_outputs
from . import figures
from .folder import OutputFolder
from .writing import SCENARIO_NAME, failing_cleanly, scenario_inputs, write_figure

__all__ = ["write_plan", "write_plan_folder"]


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

    folder = OutputFolder(out, "plan", scenario_inputs(study.scenario))
    doc = study.document
    folder.path("plan.json").write_text(json.dumps(doc, indent=2))
    for file, raw in study.planned.items():
        folder.path(file).write_text(tomli_w.dumps(raw))
    study.scenario.to_toml(folder.path(SCENARIO_NAME))
    write_figure(folder, figures.phase_plane_figure(study.curves, study.profiles), "phase_plane",
                 formats)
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
