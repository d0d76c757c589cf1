"""Figures of the runs: drive torques (the paper's Fig. 5), tracking errors (Fig. 6-8), drive
energy, the backlash study's gear deflection and error against play, the GPC penalty study, and
the plan's phase plane and feed-forward torques.

Every function draws into ``fig`` (a multi-panel figure) or ``ax`` (a one-panel figure) when
given one, and otherwise into a new :class:`matplotlib.figure.Figure` held by no pyplot state
(the backend is never changed); it returns the Figure and saves it only when given ``path``
(the suffix picks the format). Labels are math text with units; legends sit outside the axes.
The paper's figure numbers belong to the command line's file names and captions
(:data:`antibacklash.reporting.experiment_writer.FIGURE_OF`), not to the figures. Every number
drawn comes from the runs or from the studies (:mod:`antibacklash.studies`); nothing here
computes one.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..robot import units as _units
from ..simulation.plot import (
    TIME_LABEL,
    axes_of,
    legend_outside,
    plot_orientation,
    plot_tracking,
    run_label,
    save,
)
from ..studies.backlash_study import half_play, play_of
from ..studies.backlash_study import run_label as study_label
from ..studies.coincidence import coincidences
from ..studies.methods import margin_curves
from ..studies.paper import default_penalty

__all__ = ["deflection_figure", "energy_figure", "error_vs_play_figure", "figure_legend",
           "in_effort_units", "penalty_figure", "phase_plane_figure", "planned_torques_figure", "run_label",
           "torques_figure", "tracking_figure"]


def in_effort_units(fig, unit: str, keep=()):
    """Every text of a figure (titles, axis labels, legends, notes), drawn for revolute drives,
    in the drives' effort unit ``unit`` (:func:`antibacklash.robot.units.in_effort_units`:
    ``[N m]`` -> ``[N]``, torque -> force for prismatic drives); nothing changes for ``"N m"``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    unit : str
        One of :data:`~antibacklash.robot.units.EFFORT_UNITS`.
    keep : iterable of str, optional
        The user's texts (a robot's name, a file), left as written.

    Returns
    -------
    matplotlib.figure.Figure
        ``fig``.
    """
    if unit == "N m":
        return fig
    from matplotlib.text import Text

    for text in fig.findobj(Text):
        old = text.get_text()
        new = _units.in_effort_units(old, unit, keep)
        if new != old:
            text.set_text(new)
    return fig


def _figure(fig, figsize):
    """``fig``, or a new figure with constrained layout (no pyplot)."""
    if fig is not None:
        return fig
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def _done(fig, path):
    if path is not None:
        save(fig, path)
    return fig


def figure_legend(fig, axes, ncol: int = 4):
    """One legend for the whole figure below its panels (off the data), from the labelled
    artists of ``axes`` (each label once).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure with constrained layout (the legend takes its place outside the panels).
    axes : sequence of matplotlib.axes.Axes
    ncol : int
        Columns of the legend.
    """
    seen: dict = {}
    for ax in np.atleast_1d(axes):
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    if seen:
        fig.legend(list(seen.values()), list(seen), loc="outside lower center", ncol=ncol,
                   fontsize=8, frameon=False)


def _panels(fig, n: int, figsize, **kw):
    fig = _figure(fig, figsize)
    axes = np.atleast_1d(fig.subplots(n, 1, sharex=True, **kw))
    return fig, axes


def torques_figure(unconstrained, constrained, path=None, *, fig=None):
    """The drive torques without and with antibacklash, one panel per drive, the band
    ``|u_i| < |r_i|`` shaded and ``u_i = r_i`` dashed (the paper's Fig. 5).

    Parameters
    ----------
    unconstrained, constrained : Result
        The runs without and with antibacklash.
    path : path-like, optional
        Save the figure there.
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = unconstrained.u.shape[1]
    fig, axes = _panels(fig, n, (10, 2.0 * n + 1.2))
    rl = constrained.rl
    for i, ax in enumerate(axes):
        ax.axhspan(-abs(rl[i]), abs(rl[i]), color="0.85", label=r"band $|u_i| < |r_i|$")
        ax.axhline(0.0, color="0.4", lw=0.6)
        ax.plot(unconstrained.t, unconstrained.u[:, i], color="tab:blue", lw=1.2,
                label=f"without antibacklash ({run_label(unconstrained)})")
        ax.plot(constrained.t, constrained.u[:, i], color="tab:red", lw=1.2,
                label=f"with antibacklash ({run_label(constrained)})")
        if rl[i]:
            ax.axhline(rl[i], color="tab:red", lw=0.8, ls="--", label=r"requirement $u_i = r_i$")
        drives = getattr(constrained, "drives", None)
        unit = "N" if drives is not None and drives[i].kind == "prismatic" else "N m"
        ax.set_ylabel(f"$u_{{{i + 1}}}$ [{unit}]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(TIME_LABEL)
    figure_legend(fig, axes)
    fig.suptitle("Drive torques along the path, without and with the antibacklash condition")
    return _done(fig, path)


def tracking_figure(results, path=None, title: str | None = None, *, fig=None):
    """Position error ``|e_xy|`` (mm) and orientation error ``e_psi`` (mrad) against time for
    several runs (the paper's Fig. 6-8); of a spatial task ``|e_xyz|`` and the angle
    ``|log(R_d^T R)|``, of a platform that only translates in space the position error alone.

    Parameters
    ----------
    results : sequence of Result
    path : path-like, optional
        Save the figure there.
    title : str, optional
        The figure's title.
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    # a platform that only translates in space (x, y, z) has no orientation error to draw
    tasks = [[c for c in getattr(r, "task", ())] for r in results]
    translation = bool(tasks) and all("z" in [c.name for c in task] and
                                      all(c.kind != "angle" for c in task) for task in tasks)
    fig, axes = _panels(fig, 1 if translation else 2, (10, 3.6) if translation else (10, 6))
    ax1, ax2 = axes[0], (axes[1] if len(axes) > 1 else None)
    styles = ["-", "--", ":", "-."]
    lying = {c.run: c for c in coincidences(results)}
    notes = []
    for j, res in enumerate(results):
        style: dict[str, Any] = {"ls": styles[j % len(styles)], "color": f"C{j}"}
        if j in lying:
            # a run drawn exactly over an earlier one: a wide, pale band beneath it, and a note
            style = {"ls": "-", "color": f"C{j}", "lw": 5.0, "alpha": 0.35, "zorder": 1}
            notes.append(_coincidence_note(res, results[lying[j].on], lying[j].difference))
        plot_tracking(res, ax1, legend=False, **style)
        if ax2 is not None:
            plot_orientation(res, ax2, legend=False, **style)
    if ax2 is not None:
        ax1.set_xlabel("")
    if notes:
        ax1.set_title("\n".join(notes), fontsize=8, loc="left")
    figure_legend(fig, (ax1,))
    if title:
        fig.suptitle(title)
    return _done(fig, path)


def _coincidence_note(res, base, diff: float) -> str:
    """The note for a run whose errors lie on those of ``base`` (``diff`` of its peak, from
    :func:`~antibacklash.studies.coincidence.coincidences`), and why where the methods say it."""
    pair = {base.info.get("antibacklash"), res.info.get("antibacklash")}
    if "preload" in pair:
        why = ": the preload is a null-space torque N y2, which moves no platform (B N = 0)"
    elif pair == {"optimal", "paper"}:
        why = ": the repaired Steps 1-5 choose the optimal torques"
    else:
        why = ""
    within = "exactly" if diff == 0 else f"within {100 * diff:.2g} % of the peak"
    return f"{run_label(res)} (wide pale line) lies on {run_label(base)}, {within}{why}"


def energy_figure(results, path=None, *, fig=None):
    """Bars of the drive-energy measures per run: ``integral u.u dt`` and ``integral |u . phi'|
    dt`` (blue without, red with antibacklash).

    Parameters
    ----------
    results : sequence of Result
    path : path-like, optional
        Save the figure there.
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Patch

    fig = _figure(fig, (12, 4.8))
    ax1, ax2 = fig.subplots(1, 2)
    labels = [run_label(r) for r in results]
    metrics = [r.metrics() for r in results]
    x = np.arange(len(results))
    colors = ["tab:blue" if m["antibacklash"] == "none" else "tab:red" for m in metrics]
    ax1.bar(x, [m["energy_u2"] for m in metrics], color=colors)
    kinds = {d.kind for r in results for d in (getattr(r, "drives", None) or ())}
    unit = ("N$^2$m$^2$s" if kinds <= {"revolute"} else "N$^2$s" if kinds == {"prismatic"}
            else "(N m or N)$^2$s")
    ax1.set_ylabel(rf"drive energy $\int u^\mathsf{{T}} u\,\mathrm{{d}}t$ [{unit}]")
    ax2.bar(x, [m["energy_mech"] for m in metrics], color=colors)
    ax2.set_ylabel(r"mechanical work $\int |u^\mathsf{T} \dot\varphi|\,\mathrm{d}t$ [J]")
    for ax in (ax1, ax2):
        ax.set_xticks(x, labels, fontsize=8, rotation=35, ha="right", rotation_mode="anchor")
        ax.set_xlabel("run (controller, antibacklash method)")
        ax.grid(axis="y", alpha=0.3)
    fig.legend(handles=[Patch(color="tab:blue", label="without antibacklash"),
                        Patch(color="tab:red", label="with antibacklash")],
               loc="outside lower center", ncol=2, fontsize=8, frameon=False)
    fig.suptitle("Drive energy and mechanical work per run")
    return _done(fig, path)


def deflection_figure(pairs, path=None, *, fig=None):
    """Gear deflection ``delta_i = theta_m,i - phi_i`` against time for each drive, the play
    band ``+-alpha`` shaded and the periods with a flank-to-flank crossing marked; one colour
    per run.

    Parameters
    ----------
    pairs : sequence of (float, Result)
        Play (arcmin; um for a robot with prismatic drives, whose deflections are drawn in um)
        and a run on the backlash plant (its ``plant_log`` holds ``deflection``).
    path : path-like, optional
        Save the figure there.
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = pairs[0][1].u.shape[1]
    fig, axes = _panels(fig, n, (10, 2.0 * n + 1.2))
    colors = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    drives = pairs[0][1].drives
    linear = [False] * n if drives is None else [d.kind == "prismatic" for d in drives]
    play_unit = "um" if all(linear) else "arcmin"
    for j, (play, res) in enumerate(pairs):
        alpha = half_play(play, play_unit)
        d = res.plant_log["deflection"]
        t = res.t[: len(d)]
        cross = res.plant_log.get("crossings")
        for i, ax in enumerate(axes):
            scale = 1e6 if linear[i] else 1e3  # um or mrad
            if j == 0:
                ax.axhspan(-alpha * scale, alpha * scale, color="0.88",
                           label=r"play $\pm\alpha$")
            ax.plot(t, d[:, i] * scale, color=colors[j % 4], lw=0.9, label=run_label(res))
            if cross is not None:
                k = np.flatnonzero(cross[: len(t), i] > 0)
                ax.plot(t[k], d[k, i] * scale, "x", color=colors[j % 4], ms=4,
                        label=f"crossings, {run_label(res)}")
            ax.set_ylabel(f"$\\delta_{{{i + 1}}}$ [{'um' if linear[i] else 'mrad'}]")
            ax.grid(alpha=0.3)
    axes[-1].set_xlabel(TIME_LABEL)
    figure_legend(fig, axes, ncol=3)
    what = "motor minus drive position" if play_unit == "um" else "motor minus link angle"
    fig.suptitle(f"Gear deflection ({what}) at play {pairs[0][0]:g} {play_unit}")
    return _done(fig, path)


def error_vs_play_figure(doc: dict, path=None, *, ax=None):
    """Maximum tracking error against play, one line per run (dashed without antibacklash).

    Parameters
    ----------
    doc : dict
        The backlash study's ``summary.json`` document.
    path : path-like, optional
        Save the figure there.
    ax : matplotlib.axes.Axes, optional
        Draw into this axes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax, fig = axes_of(ax, (9, 5))
    labels = list(dict.fromkeys(study_label(m) for m in doc["runs"]))
    unit = play_of(doc["runs"][0])[1] if doc["runs"] else "arcmin"
    plays = sorted({play_of(m)[0] for m in doc["runs"]})
    ylabel = r"max tracking error $|e_{xy}|$ over the run [mm]"
    if len(plays) == 1:
        # one play: a line per run would be a column of dots; one point per run instead
        first = {lab: next(m for m in doc["runs"] if study_label(m) == lab) for lab in labels}
        for i, lab in enumerate(labels):
            m = first[lab]
            ax.plot([i], [m["max_error_xy_mm"]], "o", ms=7, color=f"C{i}",
                    mfc="none" if m["antibacklash"] == "none" else f"C{i}")
        ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right",
                      rotation_mode="anchor", fontsize=8)
        ax.set_xlim(-0.6, len(labels) - 0.4)
        _error_scale(ax, [first[lab]["max_error_xy_mm"] for lab in labels])
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, which="both")
        ax.set_title(f"Tracking error per run at gear play $2\\alpha$ = {plays[0]:g} {unit} "
                     "(hollow: without antibacklash)")
        return _done(fig, path)
    for label in labels:
        ms = sorted((m for m in doc["runs"] if study_label(m) == label),
                    key=lambda m: play_of(m)[0])
        ls = "--" if ms[0]["antibacklash"] == "none" else "-"
        ax.plot([play_of(m)[0] for m in ms], [m["max_error_xy_mm"] for m in ms], ls,
                marker="o", label=label)
    _error_scale(ax, [m["max_error_xy_mm"] for m in doc["runs"]])
    ax.set_xticks(plays)
    ax.set_xlabel(rf"total gear play $2\alpha$ [{unit}]")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")
    legend_outside(ax)
    ax.set_title("Tracking error against gear play (dashed: without antibacklash)")
    return _done(fig, path)


def _error_scale(ax, values) -> None:
    """A log axis for values over a decade or more; below that a linear one; plain tick labels
    on both (a log axis over a small range labels every tick like 1.491x10^-2)."""
    from matplotlib.ticker import LogFormatter, ScalarFormatter

    class Plain(LogFormatter):
        """The ticks a log axis labels, written 0.01, 0.2, 3 rather than 10^-2, 2x10^-1, ..."""

        def __call__(self, x, pos=None):
            return f"{x:g}" if super().__call__(x, pos) else ""

    v = np.asarray([x for x in values if x > 0], dtype=float)
    if v.size and v.max() >= 10.0 * v.min():
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(Plain())
        ax.yaxis.set_minor_formatter(Plain(labelOnlyBase=False))
        return
    ax.set_yscale("linear")
    fmt = ScalarFormatter(useOffset=False)
    fmt.set_powerlimits((-4, 5))
    ax.yaxis.set_major_formatter(fmt)


def penalty_figure(doc: dict, path=None, *, ax=None):
    """Max tracking error of GPC none and GPC qp against the torque penalty ``lambda``, with
    IDC and SMC optimal as horizontal lines: where the claim "QP tracks worse" holds.

    Parameters
    ----------
    doc : dict
        The experiment's ``summary.json`` document (``gpc_penalty`` rows).
    path : path-like, optional
        Save the figure there.
    ax : matplotlib.axes.Axes, optional
        Draw into this axes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax, fig = axes_of(ax, (9, 5))
    rows = doc.get("gpc_penalty") or []
    if rows:  # the rows over the penalty, at the output weights of the first
        rows = [r for r in rows if r.get("q") == rows[0].get("q")]
    for ab, style in (("none", "o--"), ("qp", "s-")):
        pts = sorted((r["lam"], r["max_error_xy_mm"]) for r in rows if r["antibacklash"] == ab)
        if pts:
            ax.plot(*zip(*pts), style, label=f"GPC {ab}")
    for m in doc.get("runs", []):
        if m["antibacklash"] == "optimal" and m["controller"] in ("idc", "smc"):
            ax.axhline(m["max_error_xy_mm"], lw=1, ls=":", color="k" if m["controller"] == "idc"
                       else "tab:green", label=f"{m['controller'].upper()} optimal")
    default = default_penalty()
    ax.axvline(default, color="0.6", lw=0.8, label=f"default $\\lambda$ = {default:.0e}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"GPC torque penalty $\lambda$ [m$^2$/(N m)$^2$]")
    ax.set_ylabel(r"max tracking error $|e_{xy}|$ over the run [mm]")
    ax.grid(alpha=0.3, which="both")
    legend_outside(ax)
    ax.set_title("GPC with and without the paper's box constraints against its torque penalty")
    return _done(fig, path)


def phase_plane_figure(curves: dict, profiles: dict, out=None, *, ax=None):
    """Path speed ``s'`` over the path length ``s``: the maximum velocity curves and the profile
    of each law.

    Parameters
    ----------
    curves : dict
        Label -> (s, s'_max) arrays, m and m/s.
    profiles : dict
        Law name -> (s, s', duration) of its samples, m, m/s and s
        (:attr:`antibacklash.studies.plan.PlanStudy.profiles`).
    out : path-like, optional
        Save the figure there.
    ax : matplotlib.axes.Axes, optional
        Draw into this axes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax, fig = axes_of(ax, (11, 5.5))
    for label, (s, v) in curves.items():
        ax.plot(s, v, lw=2.2, alpha=0.45, label=f"max speed, {label}")
    for name, (s, v, duration) in profiles.items():
        ax.plot(s, v, lw=1.1, label=f"{name} ({duration:.3f} s)")
    ax.set_xlabel("path length $s$ [m]")
    ax.set_ylabel(r"path speed $\dot s$ [m/s]")
    ax.grid(alpha=0.3)
    legend_outside(ax)
    ax.set_title("Phase plane: laws and the maximum velocity curves")
    return _done(fig, out)


def planned_torques_figure(t, u, lo, hi, lb, ub, out=None, title: str | None = None, *,
                           fig=None):
    """Feed-forward drive torques along a planned law with the limits and the sign margins.

    Parameters
    ----------
    t : array_like, shape (N,)
        Time, s.
    u : array_like, shape (N, n)
        Drive torques, N m.
    lo, hi : array_like, shape (n,)
        The drive boxes of the requirement and limits, N m.
    lb, ub : array_like, shape (n,)
        The torque limits, N m.
    out : path-like, optional
        Save the figure there.
    title : str, optional
        The figure's title.
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = u.shape[1]
    fig, axes = _panels(fig, n, (10, 2.0 * n + 1.2))
    for i, ax in enumerate(axes):
        ax.plot(t, u[:, i], lw=1.0, color="tab:blue", label="feed-forward torque")
        for v, style, lab in ((lb[i], "-", "limits"), (ub[i], "-", None),
                              (lo[i] if lo[i] > lb[i] else None, "--", "sign margin"),
                              (hi[i] if hi[i] < ub[i] else None, "--", "sign margin")):
            if v is not None:
                ax.axhline(v, color="tab:red", lw=0.8, ls=style, label=lab)
        ax.set_ylabel(f"$u_{{{i + 1}}}$ [N m]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(TIME_LABEL)
    figure_legend(fig, axes, ncol=3)
    if title:
        fig.suptitle(title)
    return _done(fig, out)


def method_comparison_figure(rows, path=None, *, fig=None, ax=None, sensing: str = "platform"):
    """Gap crossings (summed over the plays) and the maximum platform error (the largest over the
    plays) against the margin, one line per method, one column per controller, for one sensing.

    ``rows``: the rows of :func:`antibacklash.studies.methods.compare_methods`. Draws into
    ``ax`` (a 2 x C array of axes) or a new :class:`~matplotlib.figure.Figure` (``fig`` to draw
    into a given one); saves to ``path`` when given; returns the Figure. Partial runs are
    drawn with hollow markers.
    """
    from matplotlib.figure import Figure

    rows = [r for r in rows if r["sensing"] == sensing]
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    cols = max(1, len(controllers))
    if ax is None:
        fig = fig if fig is not None else Figure(figsize=(4.2 * cols, 6.4), layout="constrained")
        ax = np.asarray(fig.subplots(2, cols, squeeze=False))
    else:
        ax = np.asarray(ax).reshape(2, -1)
        fig = ax.flat[0].figure
    curves = margin_curves(rows, sensing)
    for j, ctrl in enumerate(controllers):
        for method in methods:
            c = curves[(ctrl, method)]
            margins, part = c["margins"], c["partial"]
            for i, values in enumerate((c["crossings"], c["max_error_xy_mm"])):
                line, = ax[i, j].plot(margins, values, "-", label=method)
                for m, v, p in zip(margins, values, part):
                    ax[i, j].plot([m], [v], "o", color=line.get_color(),
                                  mfc="none" if p else line.get_color())
        ax[0, j].set_title(f"{ctrl}, {sensing} sensing")
        ax[0, j].set_yscale("symlog", linthresh=1.0)
        ax[0, j].set_ylabel("gap crossings (sum over plays)")
        ax[1, j].set_yscale("log")
        ax[1, j].set_ylabel("max |e_xy| over plays [mm]")
        ticks = sorted({r["margin_nm"] for r in rows})
        for i in range(2):
            ax[i, j].set_xscale("log", base=2)
            ax[i, j].set_xticks(ticks, [f"{m:g}" for m in ticks])
            ax[i, j].set_xlabel("margin [N m]")
            ax[i, j].grid(True, which="both", alpha=0.3)
    if controllers:
        ax[0, 0].legend(fontsize=8)
        if any(r["partial"] for r in rows):
            fig.suptitle("hollow markers: a run stopped early (partial)", fontsize=9)
    if path is not None:
        save(fig, path, dpi=110)
    return fig


def sensing_figure(rows, path=None, *, fig=None, ax=None, margin: float = 1.0, methods=None):
    """The maximum platform error against the play, one line per sensing, one panel per
    controller and method (rows of :func:`antibacklash.studies.methods.compare_methods` at
    ``margin``, of ``methods`` when given; only those where a sensing other than the platform's
    ran through, if any); partial runs hollow, runs that stopped before the path left out.
    Draws into ``ax`` (an array of axes, one per panel) or a new Figure (or ``fig``); saves to
    ``path`` when given; returns the Figure."""
    from matplotlib.figure import Figure

    rows = [r for r in rows if r["margin_nm"] == margin and r["max_error_xy_mm"] > 0
            and (methods is None or r["method"] in methods)]
    panels = list(dict.fromkeys((r["controller"], r["method"]) for r in rows))
    # the panels where another sensing than the platform's ran through (a run that diverged at
    # once has no error to draw); all of them if there is none
    compared = [p for p in panels if any(r["sensing"] != "platform" and not r["partial"]
                                         and (r["controller"], r["method"]) == p for r in rows)]
    panels = compared or panels
    # a row per controller where the methods fit in one; one colour per sensing in every panel
    cols = min(5, max(1, len(dict.fromkeys(m for _, m in panels))))
    sensings = list(dict.fromkeys(r["sensing"] for r in rows))
    colours = {se: f"C{i}" for i, se in enumerate(sensings)}
    nrows = -(-len(panels) // cols) if panels else 1
    if ax is None:
        fig = fig if fig is not None else Figure(figsize=(3.6 * cols, 3.0 * nrows),
                                                 layout="constrained")
        axes = np.asarray(fig.subplots(nrows, cols, squeeze=False)).ravel()
    else:
        axes = np.asarray(ax).ravel()
        fig = axes[0].figure
    for a, (ctrl, method) in zip(axes, panels):
        for sensing in sensings:
            sel = sorted((r for r in rows if r["controller"] == ctrl and r["method"] == method
                          and r["sensing"] == sensing), key=lambda r: play_of(r)[0])
            if not sel:
                continue
            x = [play_of(r)[0] for r in sel]
            y = [r["max_error_xy_mm"] for r in sel]
            line, = a.plot(x, y, "-", label=sensing, color=colours[sensing])
            for xi, yi, r in zip(x, y, sel):
                a.plot([xi], [yi], "o", color=line.get_color(),
                       mfc="none" if r["partial"] else line.get_color())
        a.set_title(f"{ctrl} {method}", fontsize=9)
        shown = [r for r in rows if r["controller"] == ctrl and r["method"] == method]
        _error_scale(a, [r["max_error_xy_mm"] for r in shown])
        plays = sorted({play_of(r)[0] for r in shown})
        a.set_xticks(plays)
        if len(plays) == 1:  # one play: the point in the middle, not on an axis of +-0.05
            a.set_xlim(plays[0] - 1.0, plays[0] + 1.0)
        a.set_xlabel(f"play [{play_of(rows[0])[1] if rows else 'arcmin'}]")
        a.set_ylabel("max |e_xy| [mm]")
        a.grid(True, which="both", alpha=0.3)
    for a in axes[len(panels):]:
        a.set_visible(False)
    if panels:
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], color=colours[se], marker="o", label=se) for se in sensings]
        if ax is None:
            fig.legend(handles=handles, loc="outside lower center", ncols=len(sensings),
                       fontsize=8)
        else:
            axes[0].legend(handles=handles, fontsize=7)
    if path is not None:
        save(fig, path, dpi=110)
    return fig
