"""Drawings of a spatial robot on Matplotlib 3-D axes: the robot, its path and the runs.

A robot whose task has a z coordinate (task ``"translation"``: x, y, z; ``"spatial"``: x, y, z,
rx, ry, rz) gives its polylines in space (``robot.segments(pose)``, each (k, 3), m). Drawn here:

- one line per polyline: a leg, link or chain from the base to the platform; a loop closure (two
  frame origins that coincide when the loop is closed) as a point;
- the base: the filled polygon of the polylines' first points (a point shared by every chain, the
  root of a tree, is left out of the drawing and the next point taken);
- the platform: the filled polygon of its anchors (the closure points and the chains' ends near
  the platform point, ordered round their centroid in their best-fit plane), and its frame
  ``R = Rz(rz) Ry(ry) Rx(rx)`` as three short axes (x red, y green, z blue);
- equal scales on the three axes (:func:`equal_box`: the box aspect is the data ranges'), a view
  from above the front right, the axes labelled in m.

:func:`robot_figure` is the drawing of ``antibacklash robot show``; :func:`path_figure` the path
of a spatial run in space (desired and travelled, the robot at a few poses along it);
:func:`draw_robot_3d` draws into any 3-D axes and returns the artists, which
:meth:`Scene.update` moves to another pose (the animation's frames). Figures are
:class:`matplotlib.figure.Figure` objects rendered by Agg; pyplot is not used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..simulation.plot import run_label, save
from ..trajectory.rotation import rotation_matrix

__all__ = ["LEG", "PLATFORM", "Scene", "draw_robot_3d", "equal_box", "is_spatial",
           "path_figure", "platform_rotation", "robot_figure", "scene_points"]

#: Colours of the legs and of the platform's fill.
LEG, PLATFORM = "#1f4e79", "#9ecae1"
_BASE = "0.55"
_PATH = "#d62728"
_AXES = ("#d62728", "#2ca02c", "#1f77b4")
#: The view of every 3-D drawing: elevation and azimuth, degrees.
VIEW = (24.0, -58.0)


def is_spatial(task) -> bool:
    """Whether a task (``robot.task``, a sequence of coordinates) lies in space: it has a z.

    Parameters
    ----------
    task : sequence of Coordinate

    Returns
    -------
    bool
    """
    return "z" in [c.name for c in task]


def platform_rotation(pose) -> np.ndarray:
    """The platform's rotation ``R = Rz(rz) Ry(ry) Rx(rx)`` of a pose (x, y, z, rx, ry, rz);
    the identity for a pose of three translations.

    Parameters
    ----------
    pose : array_like, shape (3,) or (6,)
        m and rad.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
    """
    y = np.asarray(pose, dtype=float)
    return np.eye(3) if y.size < 6 else rotation_matrix(y[3:6])


@dataclass
class _Parts:
    """What a pose's polylines draw: chains, closure points, base and platform polygons."""

    chains: list[np.ndarray]
    closures: list[np.ndarray]
    base: np.ndarray | None
    platform: np.ndarray | None
    centre: np.ndarray
    rotation: np.ndarray
    size: float


def _polygon(points, tol: float) -> np.ndarray | None:
    """The points (deduplicated within ``tol``) ordered round their centroid in their best-fit
    plane; None for fewer than three or points on a line."""
    pts: list[np.ndarray] = []
    for p in np.asarray(points, dtype=float).reshape(-1, 3):
        if all(np.linalg.norm(p - q) > tol for q in pts):
            pts.append(p)
    if len(pts) < 3:
        return None
    a = np.array(pts)
    c = a.mean(axis=0)
    _, sv, vt = np.linalg.svd(a - c)
    if sv[1] <= 1e-6 * max(sv[0], 1e-12):
        return None
    u, v = (a - c) @ vt[0], (a - c) @ vt[1]
    return a[np.argsort(np.arctan2(v, u))]


def _parts(robot, pose) -> _Parts:
    y = np.asarray(pose, dtype=float)
    segs = [np.asarray(s, dtype=float).reshape(-1, 3) for s in robot.segments(y)]
    scale = max((float(np.ptp(np.vstack(segs), axis=0).max()) if segs else 0.0), 1e-3)
    tol = 1e-6 * scale
    lengths = [float(np.linalg.norm(np.diff(s, axis=0), axis=1).sum()) for s in segs]
    closures = [s for s, ln in zip(segs, lengths) if len(s) == 2 and ln <= 1e-4 * scale]
    chains = [s for s, ln in zip(segs, lengths) if not (len(s) == 2 and ln <= 1e-4 * scale)]
    centre = y[:3].copy()
    firsts = np.array([c[0] for c in chains]) if chains else np.zeros((0, 3))
    if len(chains) > 1 and np.ptp(firsts, axis=0).max(initial=0.0) <= tol:
        # every chain starts at the root of the tree (the world origin): not a joint of the robot
        chains = [c[1:] if len(c) > 2 else c for c in chains]
    base = _polygon([c[0] for c in chains], 1e-3 * scale)
    ends = [c[-1] for c in chains]
    if closures:  # the loops close at the platform: its anchors are there, and chains end there
        anchors = [0.5 * (c[0] + c[1]) for c in closures]
        reach = 1.25 * max(float(np.linalg.norm(a - centre)) for a in anchors) + 1e-3 * scale
        anchors += [e for e in ends if np.linalg.norm(e - centre) <= reach]
    else:  # legs from the base to the platform: their ends are its anchors
        anchors = ends
    platform = _polygon(anchors, 1e-3 * scale)
    if platform is not None:
        size = float(np.ptp(platform, axis=0).max())
    else:
        size = 0.15 * scale
    return _Parts(chains, closures, base, platform, centre, platform_rotation(y), size)


def scene_points(robot, pose) -> np.ndarray:
    """Every point of the robot's polylines at ``pose`` (for the axis limits), (k, 3), m.

    Parameters
    ----------
    robot : ParallelRobot
        A robot whose ``segments(pose)`` are (k, 3) polylines.
    pose : array_like, shape (m,)
        m and rad.

    Returns
    -------
    numpy.ndarray
    """
    segs = [np.asarray(s, dtype=float).reshape(-1, 3) for s in robot.segments(pose)]
    return np.vstack(segs) if segs else np.asarray(pose, dtype=float)[None, :3]


def equal_box(ax, points, pad: float = 0.06, zoom: float = 1.0) -> None:
    """Limits round ``points`` and a box aspect equal to their ranges: one metre is as long on
    each of the three axes (the box is the data's shape, no axis squeezed).

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
    points : array_like, shape (k, 3)
        m.
    pad : float
        Margin on each side, as a fraction of the largest range.
    zoom : float
        Size of the box in its axes (below 1 leaves room for the labels).
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = float(max((hi - lo).max(), 1e-3))
    # no axis thinner than a fifth of the largest: a flat scene keeps a readable box
    half = np.maximum(0.5 * (hi - lo), 0.1 * span) + pad * span
    mid = 0.5 * (lo + hi)
    ax.set_xlim(mid[0] - half[0], mid[0] + half[0])
    ax.set_ylim(mid[1] - half[1], mid[1] + half[1])
    ax.set_zlim(mid[2] - half[2], mid[2] + half[2])
    ax.set_box_aspect(tuple(2.0 * half), zoom=zoom)


def _label_axes(ax) -> None:
    ax.set_xlabel("$x$ [m]", labelpad=6)
    ax.set_ylabel("$y$ [m]", labelpad=6)
    ax.set_zlabel("$z$ [m]", labelpad=6)
    ax.tick_params(labelsize=7)
    ax.view_init(elev=VIEW[0], azim=VIEW[1])


@dataclass
class Scene:
    """The artists of a robot drawn by :func:`draw_robot_3d`: a line per polyline (``lines``:
    chains first, in the order of ``segments``, then the closure points), the base and platform
    polygons and the platform's frame axes. :meth:`update` redraws them at another pose."""

    robot: Any
    ax: Any
    lines: list = field(default_factory=list)
    base: Any = None
    platform: Any = None
    frame: list = field(default_factory=list)
    chains: int = 0
    #: The chains of each leg: chains that start at one base point belong to one leg, the legs
    #: in the order of their first chain; with as many legs as drives leg i is drive i's.
    legs: list = field(default_factory=list)

    def update(self, pose, colors=None) -> None:
        """Move the drawing to ``pose``; ``colors`` (one per leg, the first ones) recolours
        the chains.

        Parameters
        ----------
        pose : array_like, shape (m,)
            m and rad.
        colors : sequence of str, optional
            A colour per drive (e.g. by the sign of its effort): the chains of leg i take
            ``colors[i]`` where there are as many legs as colours, else chain i does.
        """
        parts = _parts(self.robot, pose)
        for line, seg in zip(self.lines, [*parts.chains, *parts.closures]):
            line.set_data_3d(seg[:, 0], seg[:, 1], seg[:, 2])
        groups = self.legs if colors is not None and len(self.legs) == len(colors) else \
            [[j] for j in range(self.chains)]
        for chains, c in zip(groups, colors or ()):
            for j in chains:
                self.lines[j].set_color(c)
        if self.platform is not None and parts.platform is not None:
            self.platform.set_verts([parts.platform])
        for line, axis in zip(self.frame, _frame_ends(parts)):
            line.set_data_3d(*axis.T)


def _legs(chains) -> list[list[int]]:
    """The chains grouped by their first point (one group per base joint), in order."""
    groups: list[list[int]] = []
    starts: list[np.ndarray] = []
    scale = max((float(np.ptp(np.vstack(chains), axis=0).max()) if chains else 0.0), 1e-3)
    for j, c in enumerate(chains):
        for g, p in enumerate(starts):
            if np.linalg.norm(c[0] - p) <= 1e-6 * scale:
                groups[g].append(j)
                break
        else:
            starts.append(c[0])
            groups.append([j])
    return groups


def _frame_ends(parts: _Parts) -> list[np.ndarray]:
    length = 0.6 * parts.size
    return [np.stack((parts.centre, parts.centre + length * parts.rotation[:, k]))
            for k in range(3)]


def draw_robot_3d(ax, robot, pose, *, label: bool = True, alpha: float = 1.0,
                  frame: bool = True) -> Scene:
    """Draw the robot at ``pose`` into a 3-D axes: one line per polyline of
    ``robot.segments(pose)``, the base and the platform filled, the platform frame.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        An axes made with ``projection="3d"``.
    robot : ParallelRobot
        A robot whose task is spatial (its ``segments`` are (k, 3) polylines, m).
    pose : array_like, shape (m,)
        m and rad.
    label : bool
        Label the artists for a legend.
    alpha : float
        Opacity of the drawing (a pose drawn faintly behind the path).
    frame : bool
        Draw the platform frame's axes.

    Returns
    -------
    Scene
        The artists.
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    parts = _parts(robot, pose)
    scene = Scene(robot, ax, chains=len(parts.chains), legs=_legs(parts.chains))
    for j, seg in enumerate(parts.chains):
        scene.lines.append(ax.plot(*seg.T, "-o", color=LEG, lw=2.0, ms=3.0, alpha=alpha, zorder=3,
                                   label="legs, links" if label and j == 0 else None)[0])
    for j, seg in enumerate(parts.closures):
        scene.lines.append(ax.plot(*seg.T, "o", color="k", ms=3.5, mfc="w", alpha=alpha,
                                   label="loop closure" if label and j == 0 else None)[0])
    if parts.base is not None:
        scene.base = ax.add_collection3d(Poly3DCollection(
            [parts.base], facecolor=_BASE, edgecolor="0.3", alpha=0.35 * alpha, lw=0.8, zorder=1,
            label="base" if label else None))
    if parts.platform is not None:
        scene.platform = ax.add_collection3d(Poly3DCollection(
            [parts.platform], facecolor=PLATFORM, edgecolor="0.2", alpha=0.75 * alpha, lw=1.0, zorder=2,
            label="platform" if label else None))
    if frame:
        names = ("platform $x_P$", "platform $y_P$", "platform $z_P$")
        for axis, color, name in zip(_frame_ends(parts), _AXES, names):
            scene.frame.append(ax.plot(*axis.T, color=color, lw=2.0, alpha=alpha, zorder=7,
                                       label=name if label else None)[0])
    return scene


def robot_figure(robot, pose=None, path=None, *, fig=None):
    """The robot in 3-D at ``pose`` (default its home pose): ``antibacklash robot show`` of a
    spatial robot.

    Parameters
    ----------
    robot : ParallelRobot
        A robot whose task is spatial.
    pose : array_like, shape (m,), optional
        m and rad; default ``robot.home``.
    path : path-like, optional
        Save the figure there (the suffix picks the format).
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into; default a new one (no pyplot state).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    pose = np.asarray(robot.home if pose is None else pose, dtype=float)
    if fig is None:
        fig = Figure(figsize=(7.0, 6.4), layout="constrained")
        FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    draw_robot_3d(ax, robot, pose)
    equal_box(ax, scene_points(robot, pose))
    _label_axes(ax)
    at = "home pose" if np.array_equal(pose, np.asarray(robot.home, dtype=float)) else "pose"
    values = ", ".join(f"{c.name} = {v:.4g} {c.unit}" for c, v in zip(robot.task, pose))
    ax.set_title(f"{robot.name} at its {at}\n({values})", fontsize=10)
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=4, fontsize=8,
               frameon=False)
    if path is not None:
        save(fig, path)
    return fig


def _magnification(error: float, size: float) -> float:
    """A power of ten that draws a tracking error of ``error`` m at a twentieth to a tenth of
    the path's ``size`` (1 when the error is that large already)."""
    if not error > 0 or not size > 0:
        return 1.0
    return float(10.0 ** max(0.0, math.floor(math.log10(0.1 * size / error))))


def path_figure(reference, robot, results=(), path=None, *, poses: int = 3, fig=None):
    """The path of a spatial run in space. Left: the robot at the start and faintly at ``poses``
    poses along the path, with the desired path of the platform point. Right: the path alone at
    its own scale, desired (dashed) and as the runs travelled it, their error magnified by a
    power of ten (said in the legend) so that micrometres show against a path of centimetres.

    Parameters
    ----------
    reference : Reference
        The desired motion (its first three columns x, y, z, m).
    robot : ParallelRobot
        A robot whose task is spatial.
    results : sequence of Result
        Runs to draw (their ``pose`` against their ``reference``, m).
    path : path-like, optional
        Save the figure there (the suffix picks the format).
    poses : int
        Poses of the robot drawn along the path (besides the start).
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into; default a new one (no pyplot state).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(13.0, 6.6), layout="constrained")
        FigureCanvasAgg(fig)
    left = fig.add_subplot(1, 2, 1, projection="3d")
    right = fig.add_subplot(1, 2, 2, projection="3d")
    desired = np.asarray(reference.pose, dtype=float)
    p = desired[:, :3]
    drawn = [p]
    left.computed_zorder = False  # the path over the platform it passes through
    for k in np.linspace(0, len(desired) - 1, poses + 2)[1:-1].astype(int):
        draw_robot_3d(left, robot, desired[k], label=False, alpha=0.22, frame=False)
        drawn.append(scene_points(robot, desired[k]))
    draw_robot_3d(left, robot, desired[0])
    drawn.append(scene_points(robot, desired[0]))
    right.computed_zorder = False  # the runs over the desired path
    for ax in (left, right):
        ax.plot(*p.T, "--" if ax is right else "-", color=_PATH, lw=1.8 if ax is left else 1.4,
                zorder=8 if ax is left else 2, label="desired path" if ax is right else None)
        ax.plot(*p[0], "o", color=_PATH, ms=6, zorder=9, label="start" if ax is right else None)
    size = float(np.ptp(p, axis=0).max())
    runs = [r for r in results if len(r.t)]
    worst = max((float(np.nanmax(np.linalg.norm(r.pose[:, :3] - r.reference[:, :3], axis=1)))
                 for r in runs), default=0.0)
    gain = _magnification(worst, size)
    travelled = [p]
    for j, r in enumerate(runs):
        q = r.reference[:, :3] + gain * (r.pose[:, :3] - r.reference[:, :3])
        travelled.append(q)
        what = f"travelled, {run_label(r)}" + (f" (error x{gain:g})" if gain > 1 else "")
        right.plot(*q.T, color=f"C{j}", lw=1.1, label=what, zorder=4 + j)
    equal_box(left, np.vstack(drawn), zoom=0.9)
    equal_box(right, np.vstack(travelled), pad=0.1, zoom=0.85)
    for ax in (left, right):
        _label_axes(ax)
    left.set_title(f"{robot.name}: the robot at the start"
                   + (f" and faintly at {poses} poses along the path" if poses else ""),
                   fontsize=10)
    right.set_title(f"the path of the platform point ({size * 1e3:.4g} mm across)", fontsize=10)
    handles, labels = left.get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    fig.legend(handles + more[0], labels + more[1], loc="outside lower center", ncol=4,
               fontsize=8, frameon=False)
    if path is not None:
        save(fig, path)
    return fig
