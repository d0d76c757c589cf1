"""The output folder of ``antibacklash workspace``: the backlash-free workspace (docs/design.md,
section 13; docs/guide/workspace.md).

:func:`write_workspace_folder` writes a :class:`~antibacklash.studies.backlash_free.WorkspaceStudy`:
``workspace.npz`` (the grid axes, the margin, the limiting drive and bound, the sign pattern, the
reachable mask), ``summary.json`` and ``summary.md`` (the backlash-free area or volume against
the reachable one) and ``backlash_free.png`` (:func:`backlash_free_figure`), through the
folder's manifest (:class:`~antibacklash.reporting.folder.OutputFolder`: staged, then moved into
place). The names keep clear of ``robot show``'s ``workspace.png``.
"""

from __future__ import annotations

import numpy as np

from ..studies.backlash_free import WorkspaceStudy
from .folder import OutputFolder
from .writing import failing_cleanly, open_folder, write_figure

__all__ = ["FIGURE", "NPZ", "backlash_free_figure", "workspace_markdown",
           "write_workspace_folder"]

#: The files of the folder.
NPZ, FIGURE = "workspace.npz", "backlash_free"

_BOUND_LABEL = {1: "ub", -1: "lb", 0: "rl"}


def _fmt_area(v: float) -> str:
    return f"{v:.4f}"


def workspace_markdown(doc: dict) -> str:
    """summary.md of a :class:`~antibacklash.studies.backlash_free.WorkspaceStudy`'s summary.

    Parameters
    ----------
    doc : dict
        :attr:`WorkspaceStudy.summary <antibacklash.studies.backlash_free.WorkspaceStudy.summary>`.

    Returns
    -------
    str
    """
    psi = doc["psi_rad"]
    parts = []
    if "psi" in doc["task"]:
        parts.append(f"psi = {psi[0]:g} rad" if len(psi) == 1 else
                     f"the worst psi of [{psi[0]:g}, {psi[-1]:g}] rad ({len(psi)} samples)")
    if doc.get("z_m"):
        parts.append("z = " + ", ".join(f"{v:g}" for v in doc["z_m"]) + " m")
    where = ", ".join(parts) or "the x, y plane"
    vel = ("zero velocity" if doc["velocity"] is None else
           "velocity bound [" + ", ".join(f"{v:g}" for v in doc["velocity"]) + "] (worst corner)")
    rl = ("the best sign pattern at each pose" if doc["rl"] is None else
          "rl = [" + ", ".join(f"{v:g}" for v in doc["rl"]) + f"] {doc.get('effort_unit', 'N m')}")
    angular = (f"; angular acceleration bound {doc['alpha_rad_s2']:g} rad/s^2"
               if any(c in doc["task"] for c in ("psi", "rx", "ry", "rz")) else "")
    lines = [f"# Backlash-free workspace of {doc['robot']}", "",
             f"At {where}, {vel}, {rl}, drive limits [{min(doc['lb']):g}, {max(doc['ub']):g}] "
             f"{doc.get('effort_unit', 'N m')}{angular}. Grid "
             f"{doc['grid']['nx']} x {doc['grid']['ny']} (cell {doc['grid']['cell_m2']:.3g} m^2), "
             f"{doc['seconds']:.2f} s.", ""]
    reach = sum(doc["reachable_area_m2"])
    volume = "reachable_volume_m3" in doc
    if volume:
        lines.append(f"Reachable volume: {doc['reachable_volume_m3']:.5f} m^3 (slice areas "
                     + ", ".join(_fmt_area(v) for v in doc["reachable_area_m2"]) + " m^2).")
    else:
        lines.append(f"Reachable area: {_fmt_area(reach)} m^2.")
    lines += ["", "| a [m/s^2] | backlash-free " + ("volume [m^3]" if volume else "area [m^2]")
              + " | share of reachable | largest margin | a s* [m/s^2] | limited by |",
              "|---|---|---|---|---|---|"]
    for e in doc["accelerations"]:
        value = e["backlash_free_volume_m3"] if volume else sum(e["backlash_free_area_m2"])
        limits = sorted(e["limited_by_m2"].items(), key=lambda kv: -kv[1])[:3]
        top = ", ".join(f"{k} ({v / reach:.0%})" for k, v in limits) if reach else "-"
        mm = "-" if e["max_margin"] is None else f"{e['max_margin']:.3f}"
        la = "-" if e["largest_accel_m_s2"] is None else f"{e['largest_accel_m_s2']:.2f}"
        lines.append(f"| {e['accel_m_s2']:g} | {value:.5f} | {e['share_of_reachable']:.1%} | "
                     f"{mm} | {la} | {top} |")
    lines += ["", "The margin s* is the largest scale of the required acceleration box whose "
              "vertices all have a sign-keeping distribution within the limits (exact: a box is "
              "inside the zonotope of feasible forces iff its vertices are); s* >= 1 is the "
              "backlash-free workspace; a s* is the largest backlash-free acceleration (the whole "
              "box, angular bound too, scaled by s*). \"limited by\": the share of the reachable "
              "region where that drive's bound (ub/lb: torque limit, rl: sign requirement) limits s*.", ""]
    return "\n".join(lines)


def _panel_margin(ax, study: WorkspaceStudy, margin: np.ndarray, others, reachable, title: str):
    ext = [study.x[0], study.x[-1], study.y[0], study.y[-1]]
    top = 2.0
    im = ax.imshow(np.clip(margin, 0.0, top), origin="lower", extent=ext, cmap="viridis",
                   vmin=0.0, vmax=top)
    colors = ("tab:red", "tab:orange", "white", "tab:pink", "tab:cyan")
    handles = []
    from matplotlib.lines import Line2D

    for j, (a, m) in enumerate(others):
        inside = np.isfinite(m) & (np.nan_to_num(m, nan=-1.0) >= 1.0)
        if inside.any():
            ax.contour(study.x, study.y, np.nan_to_num(m, nan=-1.0), levels=[1.0],
                       colors=[colors[j % len(colors)]], linewidths=1.6)
        area = f"{inside.sum() * study.cell:.4f} m$^2$" if inside.any() else "none"
        handles.append(Line2D([], [], color=colors[j % len(colors)], lw=1.6,
                              label=f"$s^*$ = 1 at a = {a:g} m/s$^2$ ({area})"))
    if reachable.any():
        ax.contour(study.x, study.y, reachable.astype(float), levels=[0.5], colors=["k"],
                   linewidths=1.0, linestyles="--")
    handles.append(Line2D([], [], color="k", lw=1.0, ls="--", label="reachable outline"))
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$y$ [m]")
    ax.set_aspect("equal")
    return im, handles


def _draw_robot(ax, robot) -> None:
    try:
        segments = robot.segments(robot.home)
    except Exception:  # a robot that cannot draw itself is mapped without its drawing
        return
    for seg in segments:
        seg = np.asarray(seg, dtype=float)
        ax.plot(seg[:, 0], seg[:, 1], "-", color="0.85", lw=0.8, alpha=0.8)


def backlash_free_figure(study: WorkspaceStudy, slice_index: int = 0):
    """The backlash-free workspace: left the margin ``s*`` of the first acceleration as a colour
    map (clipped to [0, 2]) with the contour ``s* = 1`` of every acceleration (the backlash-free
    workspace at it) and the reachable outline; right which drive and bound limit ``s*``. The
    robot is drawn at the home pose (light grey). With z slices, the slice ``slice_index``.

    Parameters
    ----------
    study : WorkspaceStudy
    slice_index : int
        The z slice drawn (with z slices).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    sliced = study.z is not None
    pick = (lambda a: a[:, slice_index]) if sliced else (lambda a: a)
    margin, drive, bound = pick(study.margin), pick(study.drive), pick(study.bound)
    reachable = study.reachable[slice_index] if sliced else study.reachable
    fig = Figure(figsize=(13, 5.8), layout="constrained")
    axes = fig.subplots(1, 2)
    a0 = float(study.accel[0])
    im, handles = _panel_margin(axes[0], study, margin[0], list(zip(study.accel, margin)),
                                reachable, f"margin $s^*$ of the box $|x''|, |y''| \\leq$ {a0:g} "
                                           f"m/s$^2$")
    fig.colorbar(im, ax=axes[0], location="bottom", shrink=0.8, aspect=30,
                 label="margin $s^*$ [-] (>= 1: backlash-free; clipped at 2)")
    axes[0].legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.7)
    # right: the limiting drive and bound (categorical)
    n = study.robot.n  # type: ignore[attr-defined]
    base = [tuple(c) for c in __import__("matplotlib").colormaps["tab10"].colors]
    codes = np.full(drive[0].shape, np.nan)
    ok = reachable & (drive[0] >= 0)
    is_rl = bound[0] == 0
    codes[ok] = 2 * drive[0][ok] + is_rl[ok]
    palette = []
    for i in range(n):
        c = base[i % len(base)]
        palette += [c, tuple(0.55 * np.array(c) + 0.45)]
    ext = [study.x[0], study.x[-1], study.y[0], study.y[-1]]
    axes[1].imshow(codes, origin="lower", extent=ext, cmap=ListedColormap(palette), vmin=-0.5,
                   vmax=2 * n - 0.5, interpolation="nearest")
    present = sorted({int(v) for v in np.unique(codes[np.isfinite(codes)])})
    axes[1].legend(handles=[Patch(color=palette[v], label=f"drive {v // 2 + 1} at "
                                  + ("its sign requirement rl" if v % 2 else "a torque limit"))
                            for v in present], loc="upper left", bbox_to_anchor=(1.01, 1.0),
                   fontsize=8, frameon=False)
    if reachable.any():
        axes[1].contour(study.x, study.y, np.nan_to_num(margin[0], nan=-1.0), levels=[1.0],
                        colors=["k"], linewidths=1.2)
    axes[1].set_title(f"what limits $s^*$ at a = {a0:g} m/s$^2$ (black: $s^*$ = 1)", fontsize=10)
    axes[1].set_xlabel("$x$ [m]")
    axes[1].set_ylabel("$y$ [m]")
    axes[1].set_aspect("equal")
    for ax in axes:
        _draw_robot(ax, study.robot)
        ax.set_xlim(ext[0], ext[1])
        ax.set_ylim(ext[2], ext[3])
    doc = study.summary
    psi = study.psi
    has_psi = any(c.name == "psi" for c in study.robot.task)  # type: ignore[attr-defined]
    where = ", ".join(
        ([f"$\\psi$ = {psi[0]:g} rad" if len(psi) == 1 else
          f"worst $\\psi$ of [{psi[0]:g}, {psi[-1]:g}] rad"] if has_psi else [])
        + ([f"z = {study.z[slice_index]:g} m"] if study.z is not None else [])) or "x, y"
    free = sum(doc["accelerations"][0]["backlash_free_area_m2"][slice_index:slice_index + 1])
    reach = doc["reachable_area_m2"][slice_index]
    fig.suptitle(f"{doc['robot']}: backlash-free workspace at {where}, u within "
                 f"[{min(doc['lb']):g}, {max(doc['ub']):g}] {doc['effort_unit']}: {free:.4f} of "
                 f"{reach:.4f} m$^2$ "
                 f"reachable at a = {a0:g} m/s$^2$")
    return fig


@failing_cleanly
def write_workspace_folder(study: WorkspaceStudy, out, *, formats=("png",)) -> dict:
    """Write the folder of the backlash-free workspace; returns the summary document.

    ``workspace.npz`` holds ``x``, ``y`` (m), ``z`` (m, empty for a planar map), ``psi`` (rad),
    ``accel`` (m/s^2), ``margin`` (k, [nz,] ny, nx; NaN unreachable), ``limiting_drive`` (from
    0, -1 none), ``limiting_bound`` (1 ub, -1 lb, 0 rl), ``pattern`` (index into
    ``patterns``), ``patterns`` (+-1), ``reachable``, ``lb``, ``ub`` (N m).

    Parameters
    ----------
    study : WorkspaceStudy
    out : path-like
        The output folder.
    formats : sequence of str
        File types of the figure.

    Returns
    -------
    dict
        The summary (summary.json).
    """
    doc = study.summary
    folder: OutputFolder = open_folder(out, "workspace", doc, workspace_markdown(doc),
                                       {"robot": study.source}, doc["effort_unit"])
    with open(folder.path(NPZ), "wb") as fh:
        np.savez_compressed(fh, x=study.x, y=study.y,
                            z=np.array([]) if study.z is None else study.z, psi=study.psi,
                            accel=study.accel, margin=study.margin, limiting_drive=study.drive,
                            limiting_bound=study.bound, pattern=study.pattern,
                            patterns=study.patterns, reachable=study.reachable, lb=study.lb,
                            ub=study.ub)
    write_figure(folder, backlash_free_figure(study), FIGURE, formats)
    folder.close(complete=True)
    return doc
