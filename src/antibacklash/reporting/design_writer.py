"""The output folder of the design study (``antibacklash design-workspace``).

:func:`write_design_folder` writes what :func:`~antibacklash.studies.design.design_study`
computed: ``design.json`` (parameters, areas, evaluations, time), ``best_robot.toml`` (the best
design as a robot file), ``summary.md``, ``pareto.png`` (:func:`pareto_figure`: backlash-free
area against the drive energy along the paper's path of every design the search evaluated, and
the front) and ``design_maps.png`` (:func:`design_maps_figure`: the margin maps of the default
and the best design with the contour of margin = 1).
"""

from __future__ import annotations

import json
import math

import numpy as np

from ..robot import HOME
from ..studies.design import DesignStudy, WorkspaceArea
from .folder import OutputFolder
from .writing import failing_cleanly, write_figure

__all__ = ["design_maps_figure", "design_markdown", "pareto_figure", "write_design_folder"]

#: The robot file of the best design.
ROBOT_FILE = "best_robot.toml"


def pareto_figure(study: DesignStudy):
    """Backlash-free area (m^2) against the drive energy of the antibacklash distribution along
    the paper's path (N^2 m^2 s) of every evaluated design that keeps its sign pattern there;
    the Pareto front (larger area, less energy), the default and the best design marked.

    Parameters
    ----------
    study : DesignStudy

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    ev = study.evaluations
    area = np.array([e.area for e in ev])
    energy = np.array([e.energy for e in ev])
    priced = np.isfinite(energy)
    fig = Figure(figsize=(8, 5.5), layout="constrained")
    ax = fig.subplots()
    ax.scatter(energy[priced], area[priced], s=12, color="0.6", alpha=0.7,
               label=f"evaluated designs ({int(priced.sum())} of {len(ev)} keep the pattern "
                     "along the path)")
    front = study.pareto
    if len(front):
        ax.step(energy[front], area[front], where="post", color="tab:blue", lw=1.4)
        ax.plot(energy[front], area[front], "o", color="tab:blue", ms=5, label="Pareto front")
    for label, design, e, color in (("default", study.default, study.default_energy, "k"),
                                    ("best", study.best, study.best_energy, "tab:red")):
        found = study.search_area(design)
        if math.isfinite(e[0]) and found is not None:
            ax.plot(e[0], found, "*", ms=14, color=color,
                    label=f"{label}: {found:.3f} m$^2$, {e[0]:.0f} N$^2$m$^2$s")
    ob = study.objective
    ax.set_xlabel(r"drive energy $\sum_k \|u_k\|^2 \delta$ along the paper's path "
                  r"[N$^2$ m$^2$ s]")
    ax.set_ylabel(f"backlash-free area at {ob.accel:g} m/s$^2$ [m$^2$]")
    ax.set_title(f"Designs of the search ({study.nfev} evaluations, {study.seconds:.0f} s): "
                 f"area (cell {ob.cell:g} m) against energy")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return fig


def design_maps_figure(study: DesignStudy):
    """The margin maps of the default and the best design (clipped to [0, 2]), the contour of
    margin = 1 (the backlash-free workspace at the asked acceleration) and each robot at home.

    Parameters
    ----------
    study : DesignStudy

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12, 5.8), layout="constrained")
    axes = fig.subplots(1, 2)
    im = None
    ob = study.objective
    for ax, (label, design, w) in zip(axes, (("default", study.default, study.default_area),
                                             ("best", study.best, study.best_area))):
        im = _margin_panel(ax, w)
        robot = design.robot()
        base, elbow, anchor = robot.joint_positions(HOME)
        for i in range(robot.n):
            ax.plot([base[i, 0], elbow[i, 0], anchor[i, 0]],
                    [base[i, 1], elbow[i, 1], anchor[i, 1]], "-o", color="k", lw=1.2, ms=3)
        ax.fill(*np.vstack((anchor, anchor[:1])).T, color="0.6", alpha=0.25, ec="k")
        rl = "" if w.rl is None else ", rl = [" + ", ".join(f"{v:+g}" for v in w.rl) + "]"
        ax.set_title(f"{label}: {w.area:.4f} m$^2$ backlash-free of {w.reachable:.4f} m$^2$"
                     f"{rl}", fontsize=9)
        ax.set_xlabel("$x$ [m]")
        ax.set_ylabel("$y$ [m]")
        ax.set_aspect("equal")
    if im is not None:
        fig.colorbar(im, ax=list(axes), location="bottom", shrink=0.6, aspect=40,
                     label="margin $s^*$ of the acceleration box (clipped to 2) [-]")
    fig.suptitle(f"Backlash-free workspace at |x''|, |y''| <= {ob.accel:g} m/s$^2$, "
                 f"|psi''| <= {ob.angular:g} rad/s$^2$, u in [{ob.lb:g}, {ob.ub:g}] N m, "
                 f"psi = {ob.psi:g} rad (contour: margin = 1)")
    return fig


def _margin_panel(ax, w: WorkspaceArea):
    ext = [w.x[0] - 0.5 * (w.x[1] - w.x[0]), w.x[-1] + 0.5 * (w.x[1] - w.x[0]),
           w.y[0] - 0.5 * (w.y[1] - w.y[0]), w.y[-1] + 0.5 * (w.y[1] - w.y[0])]
    shown = np.clip(w.margin, 0.0, 2.0)
    im = ax.imshow(shown, origin="lower", extent=ext, cmap="viridis", vmin=0.0, vmax=2.0)
    if np.any(w.margin >= 1.0) and np.any(w.margin < 1.0):
        ax.contour(w.x, w.y, np.nan_to_num(w.margin, nan=-1.0), levels=[1.0], colors="w",
                   linewidths=1.2)
    return im


def design_markdown(doc: dict) -> str:
    """``summary.md`` of the design document (``design.json``).

    Parameters
    ----------
    doc : dict
        :meth:`~antibacklash.studies.design.DesignStudy.document`.

    Returns
    -------
    str
    """
    ob = doc["objective"]
    lines = ["# Design for a larger backlash-free workspace", "",
             f"Objective: the area where every acceleration |x''|, |y''| <= {ob['accel']:g} "
             f"m/s^2, |psi''| <= {ob['angular']:g} rad/s^2 (at rest, psi = {ob['psi']:g} rad) "
             f"has a distribution keeping the signs of rl (pattern: {ob['pattern']}, "
             f"margin {ob['margin']:g} N m) within [{ob['lb']:g}, {ob['ub']:g}] N m; links as "
             "uniform rods of the default's linear densities.", "",
             f"Search: differential evolution, seed {doc['search']['seed']}, "
             f"{doc['evaluations']} evaluations in {doc['time_s']:.1f} s "
             f"({doc['cpu_s'] or 0:.1f} s of processor time; cell "
             f"{ob['cell']:g} m); areas below on cells of {doc['search']['final_cell']:g} m.", "",
             "| design | base radius [m] | l1 [m] | l2 [m] | platform radius [m] | legs | "
             "elbows | backlash-free [m^2] | reachable [m^2] | energy [N^2 m^2 s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for key in ("default", "best"):
        e = doc[key]
        p = e["parameters"]
        energy = "-" if e["energy_n2m2s"] is None else f"{e['energy_n2m2s']:.0f}"
        reach = "-" if e["reachable_m2"] is None else f"{e['reachable_m2']:.4f}"
        lines.append(f"| {key} | {p['base_radius']:.4f} | {p['l1']:.4f} | {p['l2']:.4f} | "
                     f"{p['platform_radius']:.4f} | {p['legs']} | {p['elbows']} | "
                     f"{e['area_m2']:.4f} | {reach} | {energy} |")
    ratio = ("the default has none" if doc["improvement"] is None else
             f"**{doc['improvement']:.2f} x** the default's")
    lines += ["", f"The best design's backlash-free area is {ratio}.", "",
              f"Pareto front (area against drive energy along the paper's path): "
              f"{len(doc['pareto'])} designs (design.json, pareto.png).", ""]
    return "\n".join(lines)


@failing_cleanly
def write_design_folder(study: DesignStudy, out, *, formats=("png",), inputs=None) -> dict:
    """Write the folder of a design study; returns its document (``design.json``).

    Parameters
    ----------
    study : DesignStudy
    out : path-like
        The output folder.
    formats : sequence of str
        File types of the figures (``png``, ``pdf``, ``svg``).
    inputs : dict, optional
        What made the folder (the options file), recorded in the manifest.

    Returns
    -------
    dict
        The design document.
    """
    folder = OutputFolder(out, "design-workspace", inputs)
    doc = study.document()
    doc["robot_file"] = ROBOT_FILE
    folder.path("design.json").write_text(json.dumps(doc, indent=2))
    folder.path("summary.md").write_text(design_markdown(doc))
    study.best_robot.to_toml(folder.path(ROBOT_FILE))
    write_figure(folder, pareto_figure(study), "pareto", formats)
    write_figure(folder, design_maps_figure(study), "design_maps", formats)
    folder.close(complete=True)
    return doc
