"""The desired trajectory with its kinematic characteristics (the analogue of the paper's Fig. 3).

Left: the path in the plane with the robot drawn at the start pose (driven base joints, link 1,
link 2, elbows, the platform polygon and the point E). Right, versus time: position, velocity and
acceleration of x and y, of psi, and along the path (s, path speed s', tangential acceleration s'').

Figures are :class:`matplotlib.figure.Figure` objects rendered by the Agg canvas; pyplot's global
state and backend are not touched.
"""

from __future__ import annotations

from pathlib import Path as FilePath

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..simulation.plot import save
from .scene3d import draw_robot_3d, equal_box, is_spatial, scene_points

__all__ = ["plot_reference", "draw_robot", "save_fig3", "FIG3_NAME"]

FIG3_NAME = "fig3_trajectory.png"
"""File name the command line gives the figure."""

_LINK1 = "#1f4e79"
_LINK2 = "#5b9bd5"
_PATH = "#d62728"


def draw_robot(ax, robot, pose, *, label: bool = True) -> None:
    """Draw the robot at ``pose`` into ``ax``: bases, links, elbows, platform, E (base frame, m).

    A robot other than the n-RRR (no ``joint_positions``) is drawn by the polylines of its
    ``segments(pose)`` (their x, y), its pose ``pose[:2]`` marked as E.
    """
    if not hasattr(robot, "joint_positions"):
        pose = np.asarray(pose, dtype=float)
        for j, seg in enumerate(robot.segments(pose[:robot.m])):  # planar paths: x, y first
            seg = np.asarray(seg, dtype=float)
            ax.plot(seg[:, 0], seg[:, 1], "-o", color=_LINK1, lw=2.0, ms=4, zorder=3,
                    label=f"{robot.name}" if label and j == 0 else None)
        ax.plot(*pose[:2], "+", color="k", ms=10, mew=1.5, zorder=9,
                label="E at start" if label else None)
        return
    base, elbow, anchor = robot.joint_positions(np.asarray(pose, dtype=float))
    for i in range(robot.n):
        ax.plot(*np.stack((base[i], elbow[i])).T, color=_LINK1, lw=3.0, solid_capstyle="round",
                label="link 1 (driven)" if label and i == 0 else None, zorder=3)
        ax.plot(*np.stack((elbow[i], anchor[i])).T, color=_LINK2, lw=2.0,
                solid_capstyle="round", label="link 2" if label and i == 0 else None, zorder=3)
        out = base[i] - np.mean(base, axis=0)
        out = out / (np.hypot(*out) or 1.0)
        ax.annotate(f"$A_{i + 1}$", base[i], textcoords="offset points", xytext=14 * out,
                    ha="center", va="center", fontsize=9, color="0.25")
    ax.plot(base[:, 0], base[:, 1], "s", color="k", ms=8,
            label="driven joint $A_i$" if label else None, zorder=4)
    ax.plot(elbow[:, 0], elbow[:, 1], "o", color="w", mec=_LINK1, ms=6, mew=1.5,
            label="elbow (passive)" if label else None, zorder=4)
    centre = np.asarray(pose[:2], dtype=float)
    order = np.argsort(np.arctan2(anchor[:, 1] - centre[1], anchor[:, 0] - centre[0]))
    poly = anchor[order]
    ax.fill(poly[:, 0], poly[:, 1], color="0.75", alpha=0.6, ec="0.3", lw=1.0,
            label="platform" if label else None, zorder=2)
    ax.plot(*centre, "+", color="k", ms=10, mew=1.5, zorder=9,
            label="E at start" if label else None)


def _plane(ax, reference, robot, path) -> None:
    pose = reference.pose
    draw_robot(ax, robot, pose[0])
    if path is not None:
        s = np.linspace(0.0, path.length, 1200)
        pts = path.pose(s)
        ax.plot(pts[:, 0], pts[:, 1], color=_PATH, lw=2.0, label="path of E", zorder=6)
        for stop in path.stops:
            p = path.pose(path.boundaries[stop])
            ax.plot(p[0], p[1], "X", color="k", ms=7, zorder=7,
                    label="stop" if stop == path.stops[0] else None)
    else:
        ax.plot(pose[:, 0], pose[:, 1], color=_PATH, lw=2.0, label="path of E", zorder=6)
    # direction arrows at a few places along the motion
    n = len(pose)
    for k in np.linspace(0, n - 1, 7)[1:-1].astype(int):
        v = reference.velocity[k, :2]
        if np.hypot(*v) > 0:
            d = 0.03 * v / np.hypot(*v)
            ax.annotate("", pose[k, :2] + d, pose[k, :2],
                        arrowprops=dict(arrowstyle="-|>", color=_PATH, lw=1.5), zorder=7)
    ax.plot(*pose[0, :2], "o", color=_PATH, ms=6, zorder=8, label="start / end")
    ax.margins(0.08)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$y$ [m]")
    ax.grid(True, alpha=0.3)
    ax.set_title("desired path and robot at the start pose")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=3, fontsize=8, frameon=False)


def plot_reference(reference, robot, path=None, *, fig=None) -> Figure:
    """The Fig. 3 analogue: path with the robot, and the kinematic characteristics versus time
    (the orientation's column only where the platform turns; otherwise the title gives its
    constant angle).

    Parameters
    ----------
    reference : Reference
    robot : Robot
        Drawn at the first sample's pose (``robot.joint_positions``).
    path : Path, optional
        Drawn as a smooth curve with its stops; default ``reference.path`` (else the samples).
        (The geometric path, not a file: :func:`save_fig3` writes the figure.)
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into; default a new one (no pyplot state).

    Returns
    -------
    matplotlib.figure.Figure
    """
    path = path if path is not None else reference.path
    if is_spatial(getattr(robot, "task", ())):
        return _plot_spatial_reference(reference, robot, path, fig)
    t = reference.t
    p, v, a = reference.pose, reference.velocity, reference.acceleration
    # a platform that does not turn: its three flat orientation panels are left out (the title
    # gives the constant angle)
    turning = bool(np.ptp(p[:, 2]) > 0 or np.any(v[:, 2]) or np.any(a[:, 2]))
    if fig is None:
        fig = Figure(figsize=(17.0 if turning else 13.5, 9.0), layout="constrained")
        FigureCanvasAgg(fig)  # render with Agg, independent of the pyplot backend
    gs = fig.add_gridspec(3, 4 if turning else 3, width_ratios=(1.45,) + (1.0,) * (
        3 if turning else 2))
    _plane(fig.add_subplot(gs[:, 0]), reference, robot, path)

    cols = [
        ("platform point E", [
            ("position [m]", [(p[:, 0], "$x$"), (p[:, 1], "$y$")]),
            ("velocity [m/s]", [(v[:, 0], "$\\dot x$"), (v[:, 1], "$\\dot y$")]),
            ("acceleration [m/s$^2$]", [(a[:, 0], "$\\ddot x$"), (a[:, 1], "$\\ddot y$")]),
        ]),
        ("orientation $\\psi$", [
            ("angle $\\psi$ [rad]", [(p[:, 2], "$\\psi$")]),
            ("angular velocity $\\dot\\psi$ [rad/s]", [(v[:, 2], "$\\dot\\psi$")]),
            ("angular acceleration $\\ddot\\psi$ [rad/s$^2$]", [(a[:, 2], "$\\ddot\\psi$")]),
        ]),
        ("along the path", [
            ("path length $s$ [m]", [(reference.s, "s")]),
            ("path speed $\\dot s$ [m/s]", [(reference.s_dot, "$\\dot s$")]),
            ("tangential acceleration $\\ddot s$ [m/s$^2$]", [(reference.s_ddot, "$\\ddot s$")]),
        ]),
    ]
    if not turning:
        del cols[1]
    _columns(fig, gs, t, cols)
    fig.suptitle("Desired trajectory with the kinematic characteristics\n"
                 + _info(reference, path, None if turning else p[0, 2]), fontsize=11)
    return fig


def _plot_spatial_reference(reference, robot, path, fig) -> Figure:
    """:func:`plot_reference` of a robot whose task lies in space: the path in 3-D with the
    robot at the start, and x, y, z (and rx, ry, rz where the platform turns) against time."""
    t = reference.t
    p, v, a = reference.pose, reference.velocity, reference.acceleration
    names = [c.name for c in robot.task][: p.shape[1]]
    pos = [j for j, c in enumerate(robot.task[: p.shape[1]]) if c.kind == "position"]
    ang = [j for j, c in enumerate(robot.task[: p.shape[1]]) if c.kind == "angle"]
    turning = bool(ang) and bool(np.ptp(p[:, ang]) > 0 or np.any(v[:, ang]) or np.any(a[:, ang]))
    if fig is None:
        fig = Figure(figsize=(17.0 if turning else 14.0, 9.0), layout="constrained")
        FigureCanvasAgg(fig)
    gs = fig.add_gridspec(3, 4 if turning else 3, width_ratios=(1.8,) + (1.0,) * (
        3 if turning else 2), wspace=0.08)
    ax = fig.add_subplot(gs[:, 0], projection="3d")
    ax.computed_zorder = False  # the path over the platform it passes through
    draw_robot_3d(ax, robot, p[0])
    ax.plot(*p[:, :3].T, color=_PATH, lw=2.0, label="path of the platform point", zorder=8)
    ax.plot(*p[0, :3], "o", color=_PATH, ms=6, label="start", zorder=9)
    if path is not None and getattr(path, "stops", None):
        for stop in path.stops:
            q = np.asarray(path.pose(path.boundaries[stop]), dtype=float).ravel()
            if q.size >= 3:
                ax.plot(*q[:3], "X", color="k", ms=7,
                        label="stop" if stop == path.stops[0] else None)
    equal_box(ax, np.vstack((scene_points(robot, p[0]), p[:, :3])), zoom=0.9)
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$y$ [m]")
    ax.set_zlabel("$z$ [m]")
    ax.tick_params(labelsize=7)
    ax.view_init(elev=24.0, azim=-58.0)
    ax.set_title("desired path and robot at the start pose")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.02), ncol=3, fontsize=8, frameon=False)

    def curves(arr, dots):
        return [(arr[:, j], f"${dots}{{{_tex(names[j])}}}$") for j in pos]

    start = [(p[:, j] - p[0, j], f"${_tex(names[j])} - {_tex(names[j])}_0$") for j in pos]
    cols = [
        ("platform point", [
            ("position from the start [m]", start),
            ("velocity [m/s]", curves(v, "\\dot")),
            ("acceleration [m/s$^2$]", curves(a, "\\ddot")),
        ]),
        ("orientation (roll-pitch-yaw)", [
            ("angle [rad]", [(p[:, j], f"${_tex(names[j])}$") for j in ang]),
            ("angle rate [rad/s]", [(v[:, j], f"$\\dot{{{_tex(names[j])}}}$") for j in ang]),
            ("angle acceleration [rad/s$^2$]",
             [(a[:, j], f"$\\ddot{{{_tex(names[j])}}}$") for j in ang]),
        ]),
        ("along the path", [
            ("path length $s$ [m]", [(reference.s, "s")]),
            ("path speed $\\dot s$ [m/s]", [(reference.s_dot, "$\\dot s$")]),
            ("tangential acceleration $\\ddot s$ [m/s$^2$]", [(reference.s_ddot, "$\\ddot s$")]),
        ]),
    ]
    if not turning:
        del cols[1]
    _columns(fig, gs, t, cols)
    info = _info(reference, path, None) + ", start (" + ", ".join(
        names[j] for j in pos) + ") = (" + ", ".join(f"{p[0, j]:.4g}" for j in pos) + ") m"
    if ang and not turning:
        info += ", orientation constant: " + ", ".join(f"{names[j]} = {p[0, j]:g}" for j in ang) \
            + " rad"
    fig.suptitle("Desired trajectory with the kinematic characteristics\n" + info, fontsize=11)
    return fig


def _tex(name: str) -> str:
    """A coordinate's name as math text: rx -> r_x."""
    return f"{name[0]}_{name[1:]}" if len(name) > 1 and name[0] == "r" else name


def _columns(fig, gs, t, cols) -> None:
    """The columns of kinematic characteristics right of the path panel (one per group)."""
    colors = ("tab:blue", "tab:orange", "tab:green")
    for c, (title, rows) in enumerate(cols, start=1):
        first = None
        for r, (ylabel, curves) in enumerate(rows):
            ax = fig.add_subplot(gs[r, c], sharex=first)
            first = first or ax
            for (y, name), color in zip(curves, colors):
                ax.plot(t, y, color=color if len(curves) > 1 else "tab:green", lw=1.4,
                        label=name)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
            if len(curves) > 1:  # one curve: its name is in the label
                ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8,
                          frameon=False, borderaxespad=0.2, handlelength=1.2)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useOffset=False)
            if r == 0:
                ax.set_title(title)
            if r == len(rows) - 1:
                ax.set_xlabel("time $t$ [s]")
            else:
                ax.tick_params(labelbottom=False)


def _info(reference, path, psi) -> str:
    """The title's second line: path length, samples, period, duration, the law (and the
    constant orientation ``psi``, rad, of a platform that does not turn)."""
    law = reference.law
    info = (f"{len(reference)} samples, period {reference.period * 1e3:g} ms, "
            f"duration {reference.duration:.4g} s")
    if path is not None:
        info = f"path length {path.length:.4g} m, " + info
    if law is not None:
        spec = law.to_dict()
        info += f", law: {spec.pop('type', 'law')} (" + ", ".join(
            f"{k} = {v:g}" if isinstance(v, (int, float)) else f"{k} = {v}"
            for k, v in spec.items()) + ")"
    if psi is not None:
        info += f", orientation constant: $\\psi$ = {psi:g} rad"
    return info


def save_fig3(reference, robot, file, path=None, *, dpi: int = 120) -> FilePath:
    """Draw :func:`plot_reference` and write it to ``file`` (the suffix picks the format).

    Parameters
    ----------
    reference : Reference
    robot : Robot
    file : path-like
        The file to write.
    path : Path, optional
        The geometric path drawn (default ``reference.path``).
    dpi : int
        Resolution of raster formats.

    Returns
    -------
    pathlib.Path
        ``file``.
    """
    file = FilePath(file)
    fig = plot_reference(reference, robot, path)
    save(fig, file, dpi=dpi)
    return file
