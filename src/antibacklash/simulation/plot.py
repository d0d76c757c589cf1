"""Drawings of one run on one Matplotlib axes: torques, position error, orientation error.

Each function draws into ``ax`` when given (a notebook's own axes, a panel of a paper figure) and
otherwise into a new :class:`matplotlib.figure.Figure` that no pyplot state holds (so nothing
here changes the backend or leaves figures open); it returns the Figure and saves it only when
given ``path``. Labels are Matplotlib math text with units; legends sit outside the axes, off
the data (:func:`legend_outside`). :meth:`Result.plot <antibacklash.simulation.Result.plot>` is
:func:`plot`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import files as _files
from ..errors import ArgumentError
from ..trajectory.rotation import log_error, orientation_columns

__all__ = ["KINDS", "TIME_LABEL", "axes_of", "legend_outside", "plot", "plot_orientation",
           "plot_torques", "plot_tracking", "run_label", "save"]

#: The x label of every plot over time.
TIME_LABEL = "time $t$ [s]"


def axes_of(ax, figsize=(8.0, 3.6)):
    """``ax`` and its figure, or a new one-axes figure (constrained layout, no pyplot).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
    figsize : (float, float)
        Size of a new figure, inches.

    Returns
    -------
    (matplotlib.axes.Axes, matplotlib.figure.Figure)
    """
    if ax is not None:
        return ax, ax.figure
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig.add_subplot(), fig


def legend_outside(ax, **options):
    """The legend of ``ax`` to the right of it, off the data.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    **options
        Passed to :meth:`~matplotlib.axes.Axes.legend` (override the placement).

    Returns
    -------
    matplotlib.legend.Legend or None
        None when nothing in ``ax`` is labelled.
    """
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    kw = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0,
          "fontsize": 8, "frameon": False}
    kw.update(options)
    return ax.legend(handles, labels, **kw)


def save(fig, path, *, dpi: int = 150) -> Path:
    """Save ``fig`` to ``path`` (the suffix picks the format: png, pdf, svg, ...), through a
    temporary file (:func:`antibacklash.files.replacing`): an earlier file stays whole when the
    disk is full.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path-like
    dpi : int
        Resolution of raster formats.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    with _files.replacing(path, fsync=False) as tmp:  # whole or not at all (a full disk)
        fig.savefig(tmp, dpi=dpi)
    return path


def run_label(result) -> str:
    """``IDC, optimal`` from a result's description (``+ unload rate`` when that option is on).

    Parameters
    ----------
    result : Result

    Returns
    -------
    str
    """
    extra = " + unload rate" if result.info.get("unload_rate") else ""
    return (f"{str(result.info.get('controller', '?')).upper()}, "
            f"{result.info.get('antibacklash', '?')}{extra}")


def plot_torques(result, ax=None, *, drives=None, bounds: bool = True, label: str | None = None,
                 path=None, legend: bool = True, **style):
    """The drive torques ``u_i(t)`` of a run, one line per drive, the requirement's bounds
    ``rl_i`` dashed in the drive's colour.

    Parameters
    ----------
    result : Result
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    drives : sequence of int, optional
        Drives to draw, numbered from 1 (default all).
    bounds : bool
        Draw ``u_i = rl_i`` for each drive with a requirement.
    label : str, optional
        Appended to each line's label (e.g. the run's name when several runs share the axes).
    path : path-like, optional
        Save the figure there.
    legend : bool
        Place the legend outside the axes.
    **style
        Line properties (``lw``, ``ls``, ...).

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax, fig = axes_of(ax)
    n = result.u.shape[1]
    chosen = list(range(1, n + 1)) if drives is None else [int(i) for i in drives]
    bad = [i for i in chosen if not 1 <= i <= n]
    if bad:
        raise ArgumentError(f"drives: expected numbers 1..{n}, got {bad}")
    suffix = f" ({label})" if label else ""
    style = {"lw": 1.2, **style}
    for i in chosen:
        (line,) = ax.plot(result.t, result.u[:, i - 1], label=f"$u_{{{i}}}${suffix}", **style)
        rl = float(result.rl[i - 1])
        if bounds and rl:
            ax.axhline(rl, color=line.get_color(), lw=0.8, ls="--")
    ax.axhline(0.0, color="0.4", lw=0.6)
    ax.set_xlabel(TIME_LABEL)
    kinds = {d.kind for d in getattr(result, "drives", None) or ()}
    ax.set_ylabel("drive torque $u_i$ [N m]" if kinds <= {"revolute"} else
                  "drive force $u_i$ [N]" if kinds == {"prismatic"} else
                  "drive effort $u_i$ [N m or N]")
    ax.grid(alpha=0.3)
    if legend:
        legend_outside(ax)
    return _done(fig, path)


def plot_tracking(result, ax=None, *, label: str | None = None, path=None, legend: bool = True,
                  **style):
    """The position error ``|e_xy|(t) = |(x, y) - (x_d, y_d)|`` of a run, mm.

    Parameters
    ----------
    result : Result
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    label : str, optional
        The line's label (default: the run's, :func:`run_label`).
    path : path-like, optional
        Save the figure there.
    legend : bool
        Place the legend outside the axes.
    **style
        Line properties.

    Returns
    -------
    matplotlib.figure.Figure
    """
    e = result.error
    names = [c.name for c in getattr(result, "task", ())] or ["x", "y", "psi"]
    if names[:2] == ["x", "y"] and all(c.kind != "position" for c in result.task[2:]):
        return _error_line(result, np.hypot(e[:, 0], e[:, 1]) * 1e3,
                           "position error $|e_{xy}|$ [mm]", ax, label, path, legend, style)
    pos = [j for j, c in enumerate(result.task) if c.kind == "position"]  # another task
    which = [names[j] for j in pos]
    ylabel = ("position error $|e_{xyz}|$ [mm]" if which == ["x", "y", "z"] else
              f"position error $|e|$ ({', '.join(which)}) [mm]")
    return _error_line(result, np.linalg.norm(e[:, pos], axis=1) * 1e3, ylabel, ax,
                       label, path, legend, style)


def plot_orientation(result, ax=None, *, label: str | None = None, path=None,
                     legend: bool = True, **style):
    """The orientation error ``e_psi(t) = psi - psi_d`` of a run, mrad (for a spatial task
    ``|log(R_d^T R)|``, the angle between the desired and the actual orientation).

    Parameters
    ----------
    result : Result
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    label : str, optional
        The line's label (default: the run's, :func:`run_label`).
    path : path-like, optional
        Save the figure there.
    legend : bool
        Place the legend outside the axes.
    **style
        Line properties.

    Returns
    -------
    matplotlib.figure.Figure
    """
    task = getattr(result, "task", None)
    names = [c.name for c in task] if task else ["x", "y", "psi"]
    if "psi" in names:
        j = names.index("psi")
        return _error_line(result, result.error[:, j] * 1e3, r"orientation error $e_\psi$ [mrad]",
                           ax, label, path, legend, style)
    rot = orientation_columns(task or ())
    if rot is not None:  # a spatial task: the angle between the orientations, on SO(3)
        turn = np.linalg.norm(log_error(result.reference[:, rot], result.pose[:, rot]), axis=1)
        return _error_line(result, turn * 1e3, r"orientation error $|\log(R_d^T R)|$ [mrad]",
                           ax, label, path, legend, style)
    angles = [j for j, c in enumerate(task or ()) if c.kind == "angle"]  # another task
    values = (np.abs(result.error[:, angles]).max(axis=1) if angles
              else np.zeros(len(result.t)))
    what = ", ".join(names[j] for j in angles) if angles else "no angle coordinate"
    return _error_line(result, values * 1e3, f"orientation error max $|e|$ ({what}) [mrad]", ax,
                       label, path, legend, style)


#: The roll-pitch-yaw coordinates of a spatial task.
_RPY = ("rx", "ry", "rz")


def _error_line(result, values, ylabel: str, ax, label, path, legend: bool, style):
    """One tracking-error line of a run against time (:func:`plot_tracking`,
    :func:`plot_orientation`)."""
    ax, fig = axes_of(ax)
    ax.plot(result.t, values, label=label or run_label(result), **{"lw": 1.2, **style})
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if legend:
        legend_outside(ax)
    return _done(fig, path)


#: What :func:`plot` draws, by ``kind``.
KINDS = {"torques": plot_torques, "tracking": plot_tracking, "orientation": plot_orientation}


def plot(result, kind: str = "torques", ax=None, *, path=None, **options):
    """Draw ``result`` as ``kind`` (a key of :data:`KINDS`) into ``ax``.

    Parameters
    ----------
    result : Result
    kind : str
        ``"torques"``, ``"tracking"`` or ``"orientation"``.
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    path : path-like, optional
        Save the figure there.
    **options
        Passed to the function of ``kind``.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ArgumentError
        For an unknown ``kind``.
    """
    if kind not in KINDS:
        raise ArgumentError(f"kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    return KINDS[kind](result, ax, path=path, **options)


def _done(fig, path):
    if path is not None:
        save(fig, path)
    return fig
