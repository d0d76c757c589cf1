"""Figures of the runs: torques (paper Fig. 5), tracking errors (Fig. 6-8), energy, and the
backlash study's gear deflection and error against play.

Every function takes results of :func:`antibacklash.simulation.simulate` (or a study's summary
document), writes one PNG and returns its path. Matplotlib's Agg backend: no screen needed.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..control import GPC
from ..plants.backlash import ARCMIN
from ..studies.backlash import run_label as study_label


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _finish(fig, ax, path, xlabel: str, ylabel: str, title: str, *, xlog: bool = False,
            ylog: bool = False) -> Path:
    """Label, grid and legend of a one-panel figure, written to ``path`` (PNG) and closed."""
    if xlog:
        ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return Path(path)


def run_label(result) -> str:
    """'IDC, optimal' from a result's description ('+ unload rate' when that option is on)."""
    extra = " + unload rate" if result.info.get("unload_rate") else ""
    return f"{result.info.get('controller', '?').upper()}, {result.info.get('antibacklash', '?')}{extra}"


def torques_figure(unconstrained, constrained, path) -> Path:
    """The drive torques without and with antibacklash, the +-rl band shaded (paper Fig. 5)."""
    plt = _plt()
    n = unconstrained.u.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(10, 2.1 * n + 0.8), sharex=True, constrained_layout=True)
    rl = constrained.rl
    for i, ax in enumerate(np.atleast_1d(axes)):
        ax.axhspan(-abs(rl[i]), abs(rl[i]), color="0.85", label="|u| < |rl_i| (band)")
        ax.axhline(0.0, color="0.4", lw=0.6)
        ax.plot(unconstrained.t, unconstrained.u[:, i], color="tab:blue", lw=1.2,
                label=f"unconstrained ({run_label(unconstrained)})")
        ax.plot(constrained.t, constrained.u[:, i], color="tab:red", lw=1.2,
                label=f"antibacklash ({run_label(constrained)})")
        if rl[i]:
            ax.axhline(rl[i], color="tab:red", lw=0.8, ls="--", label=f"rl_{i + 1} = {rl[i]:+g} N m")
        ax.set_ylabel(f"u{i + 1} [N m]")
        ax.legend(loc="upper right", fontsize=7, ncol=4)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle("Drive torques along the path: unconstrained and with the antibacklash condition")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def tracking_figure(results, path, title: str) -> Path:
    """Tracking errors |e_xy| (mm) and e_psi (mrad) against time for several runs (Fig. 6-8)."""
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True, constrained_layout=True)
    styles = ["-", "--", ":", "-."]
    for j, res in enumerate(results):
        e = res.error
        ls = styles[j % len(styles)]
        ax1.plot(res.t, np.hypot(e[:, 0], e[:, 1]) * 1e3, ls, lw=1.2, label=run_label(res))
        ax2.plot(res.t, e[:, 2] * 1e3, ls, lw=1.2, label=run_label(res))
    ax1.set_ylabel("position error |e_xy| [mm]")
    ax2.set_ylabel("orientation error e_psi [mrad]")
    ax2.set_xlabel("t [s]")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def energy_figure(results, path) -> Path:
    """Bars of the drive-energy measures per run: integral of u.u dt and of |u . phi'| dt."""
    plt = _plt()
    labels = [run_label(r).replace(", ", "\n") for r in results]
    metrics = [r.metrics() for r in results]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    x = np.arange(len(results))
    colors = ["tab:blue" if m["antibacklash"] == "none" else "tab:red" for m in metrics]
    ax1.bar(x, [m["energy_u2"] for m in metrics], color=colors)
    ax1.set_ylabel("integral of u . u dt [N^2 m^2 s]")
    ax2.bar(x, [m["energy_mech"] for m in metrics], color=colors)
    ax2.set_ylabel("integral of |u . phi'| dt [J]")
    for ax in (ax1, ax2):
        ax.set_xticks(x, labels, fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    from matplotlib.patches import Patch

    ax1.legend(handles=[Patch(color="tab:blue", label="without antibacklash"),
                        Patch(color="tab:red", label="with antibacklash")], fontsize=8)
    fig.suptitle("Drive energy per run")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def deflection_figure(pairs, path) -> Path:
    """Gear deflection delta = theta_m - phi against time for each drive, the play band +-alpha
    shaded and the periods with a flank-to-flank crossing marked; one colour per run."""
    plt = _plt()
    n = pairs[0][1].u.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(10, 2.1 * n + 0.8), sharex=True, constrained_layout=True)
    colors = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    for j, (play, res) in enumerate(pairs):
        alpha = 0.5 * play * ARCMIN
        d = res.plant_log["deflection"]
        t = res.t[: len(d)]
        cross = res.plant_log.get("crossings")
        for i, ax in enumerate(np.atleast_1d(axes)):
            if j == 0:
                ax.axhspan(-alpha * 1e3, alpha * 1e3, color="0.88", label="play +-alpha")
            ax.plot(t, d[:, i] * 1e3, color=colors[j % 4], lw=0.9, label=run_label(res))
            if cross is not None:
                k = np.flatnonzero(cross[: len(t), i] > 0)
                ax.plot(t[k], d[k, i] * 1e3, "x", color=colors[j % 4], ms=4,
                        label=f"crossings ({int(cross[:, i].sum())})")
            ax.set_ylabel(f"delta{i + 1} [mrad]")
    for ax in np.atleast_1d(axes):
        ax.legend(loc="upper right", fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(f"Gear deflection (motor minus link angle) at play {pairs[0][0]:g} arcmin")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def error_vs_play_figure(doc: dict, path) -> Path:
    """Maximum tracking error against play, one line per run (dashed without antibacklash)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    for label in dict.fromkeys(study_label(m) for m in doc["runs"]):
        ms = sorted((m for m in doc["runs"] if study_label(m) == label), key=lambda m: m["play_arcmin"])
        ls = "--" if ms[0]["antibacklash"] == "none" else "-"
        ax.plot([m["play_arcmin"] for m in ms], [m["max_error_xy_mm"] for m in ms], ls, marker="o",
                label=label)
    return _finish(fig, ax, path, "total gear play 2 alpha [arcmin]",
                   "max tracking error |e_xy| [mm]",
                   "Tracking error against gear play (dashed: without antibacklash)", ylog=True)


def penalty_figure(doc: dict, path) -> Path:
    """Max tracking error of GPC none and GPC qp against the torque penalty lambda, with IDC and
    SMC optimal as horizontal lines: where the claim "QP tracks worse" holds."""
    plt = _plt()
    rows = doc.get("gpc_penalty") or []
    if rows:  # the rows over the penalty, at the output weights of the first
        rows = [r for r in rows if r.get("q") == rows[0].get("q")]
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    for ab, style in (("none", "o--"), ("qp", "s-")):
        pts = sorted((r["lam"], r["max_error_xy_mm"]) for r in rows if r["antibacklash"] == ab)
        if pts:
            ax.plot(*zip(*pts), style, label=f"GPC {ab}")
    for m in doc.get("runs", []):
        if m["antibacklash"] == "optimal" and m["controller"] in ("idc", "smc"):
            ax.axhline(m["max_error_xy_mm"], lw=1, ls=":", color="k" if m["controller"] == "idc"
                       else "tab:green", label=f"{m['controller'].upper()} optimal")
    default = GPC.Settings.describe_keys()["lam"][1]
    ax.axvline(default, color="0.6", lw=0.8, label=f"default lambda {default:.0e}")
    return _finish(fig, ax, path, "GPC torque penalty lambda [m^2 / (N m)^2]",
                   "max tracking error |e_xy| [mm]",
                   "GPC with and without the paper's box constraints against its torque penalty",
                   xlog=True, ylog=True)


def phase_plane_figure(path_, curves: dict, laws: dict, period: float, out) -> Path:
    """Path speed ``s'`` over the path length ``s``: the maximum velocity curves (``curves``:
    label -> (s, s'_max)) and the profile of each law (``laws``: name -> TimeLaw)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 5.5), constrained_layout=True)
    for label, (s, v) in curves.items():
        ax.plot(s, v, lw=2.2, alpha=0.45, label=f"max speed, {label}")
    for name, law in laws.items():
        ref = path_.sample(law, period)
        ax.plot(ref.s, ref.s_dot, lw=1.1, label=f"{name} ({ref.t[-1]:.3f} s)")
    return _finish(fig, ax, out, "path length s [m]", "path speed s' [m/s]",
                   "Phase plane: laws and the maximum velocity curves")


def planned_torques_figure(t, u, lo, hi, lb, ub, out, title: str) -> Path:
    """Feed-forward drive torques along a planned law with the limits and the sign margins."""
    plt = _plt()
    n = u.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(10, 2.1 * n + 0.8), sharex=True,
                             constrained_layout=True)
    for i, ax in enumerate(np.atleast_1d(axes)):
        ax.plot(t, u[:, i], lw=1.0, color="tab:blue", label=f"u{i + 1}")
        for v, style, lab in ((lb[i], "-", "limits"), (ub[i], "-", None),
                              (lo[i] if lo[i] > lb[i] else None, "--", "sign margin"),
                              (hi[i] if hi[i] < ub[i] else None, "--", "sign margin")):
            if v is not None:
                ax.axhline(v, color="tab:red", lw=0.8, ls=style, label=lab)
        ax.set_ylabel(f"u{i + 1} [N m]")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return Path(out)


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
    for j, ctrl in enumerate(controllers):
        for method in methods:
            sel = [r for r in rows if r["controller"] == ctrl and r["method"] == method]
            margins = sorted({r["margin_nm"] for r in sel})
            cross = [sum(r["gap_crossings"] for r in sel if r["margin_nm"] == m) for m in margins]
            err = [max(r["max_error_xy_mm"] for r in sel if r["margin_nm"] == m) for m in margins]
            part = [any(r["partial"] for r in sel if r["margin_nm"] == m) for m in margins]
            for i, values in enumerate((cross, err)):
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
        fig.savefig(path, dpi=110)
    return fig


def sensing_figure(rows, path=None, *, fig=None, ax=None, margin: float = 1.0):
    """The maximum platform error against the play, one line per sensing, one panel per
    controller and method (rows of :func:`antibacklash.studies.methods.compare_methods` at
    ``margin``; only those where a sensing other than the platform's ran through, if any);
    partial runs hollow. Draws into ``ax`` (an array of axes, one per panel) or a
    new Figure (or ``fig``); saves to ``path`` when given; returns the Figure."""
    from matplotlib.figure import Figure

    rows = [r for r in rows if r["margin_nm"] == margin]
    panels = list(dict.fromkeys((r["controller"], r["method"]) for r in rows))
    # the panels where another sensing than the platform's ran through (a run that diverged at
    # once has no error to draw); all of them if there is none
    compared = [p for p in panels if any(r["sensing"] != "platform" and not r["partial"]
                                         and (r["controller"], r["method"]) == p for r in rows)]
    panels = compared or panels
    cols = min(5, max(1, len(panels)))
    nrows = -(-len(panels) // cols) if panels else 1
    if ax is None:
        fig = fig if fig is not None else Figure(figsize=(3.6 * cols, 3.0 * nrows),
                                                 layout="constrained")
        axes = np.asarray(fig.subplots(nrows, cols, squeeze=False)).ravel()
    else:
        axes = np.asarray(ax).ravel()
        fig = axes[0].figure
    for a, (ctrl, method) in zip(axes, panels):
        for sensing in dict.fromkeys(r["sensing"] for r in rows):
            sel = sorted((r for r in rows if r["controller"] == ctrl and r["method"] == method
                          and r["sensing"] == sensing), key=lambda r: r["play_arcmin"])
            if not sel:
                continue
            x = [r["play_arcmin"] for r in sel]
            y = [r["max_error_xy_mm"] for r in sel]
            line, = a.plot(x, y, "-", label=sensing)
            for xi, yi, r in zip(x, y, sel):
                a.plot([xi], [yi], "o", color=line.get_color(),
                       mfc="none" if r["partial"] else line.get_color())
        a.set_title(f"{ctrl} {method}", fontsize=9)
        a.set_yscale("log")
        a.set_xlabel("play [arcmin]")
        a.set_ylabel("max |e_xy| [mm]")
        a.grid(True, which="both", alpha=0.3)
    for a in axes[len(panels):]:
        a.set_visible(False)
    if panels:
        axes[0].legend(fontsize=7)
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
