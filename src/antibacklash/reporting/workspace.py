"""Workspace of a robot: reachability, transmission and null-space sign pattern (psi fixed).

Used by ``antibacklash robot show``: :func:`describe_robot` and :func:`workspace_figure` show
what :mod:`antibacklash.studies.workspace` computes
(:func:`~antibacklash.studies.workspace.workspace_map`,
:func:`~antibacklash.studies.workspace.robot_properties`). The antibacklash ability of a
once-redundant robot rests on the null-space vector n of J_a^T (B n = 0): an internal torque
u = y2 n moves nothing, and it can make every drive keep its required sign only where the sign
pattern of n stays the same.
"""

from __future__ import annotations

import numpy as np

from ..robot import HOME, Robot
from ..robot.interface import effort_unit
from ..simulation.plot import save
from ..studies.workspace import WorkspaceMap, robot_properties, workspace_map

__all__ = ["WorkspaceMap", "describe_robot", "workspace_figure", "workspace_map"]


def _mass_units(robot) -> str:
    return ", ".join("kg m^2" if c.kind == "angle" else "kg" for c in robot.task)


def _per_drive(values, units: list[str], spec: str) -> str:
    """``[a, b, c] unit`` when every drive has the same unit, else ``[a unit, b unit, ...]``."""
    if len(set(units)) == 1:
        return "[" + ", ".join(f"{v:{spec}}" for v in values) + f"] {units[0]}"
    return "[" + ", ".join(f"{v:{spec}} {u}" for v, u in zip(values, units)) + "]"


def _describe_other(robot) -> list[str]:
    """The head of :func:`describe_robot` for a robot other than the n-RRR: its ``describe()``
    (type, source, platform, closures), task, drives with their units, the home pose with the
    drive positions there, gravity and the drive-side inertia."""
    d = robot.describe()
    task = ", ".join(f"{c.name} [{c.unit}]" for c in robot.task)
    kinds = ", ".join(f"{dr.name} ({dr.kind}, {dr.effort_unit})" for dr in robot.drives)
    inertia_units = ["kg m^2" if dr.kind == "revolute" else "kg" for dr in robot.drives]
    lines = [f"robot {robot.name!r}: {d.get('type', type(robot).__name__)}, {robot.n} drives, "
             f"task {task} (m = {robot.m}), degree of redundancy r = {robot.redundancy}",
             f"drives: {kinds}",
             "home pose (" + ", ".join(f"{v:g}" for v in robot.home) + "), gravity ["
             + ", ".join(f"{v:g}" for v in robot.gravity) + "] m/s^2, drive-side inertia "
             + _per_drive(robot.drive_inertia, inertia_units, ".4g"),
             "drive positions at home: " + _per_drive(robot.drive_positions(robot.home),
                                                      [dr.unit for dr in robot.drives], ".6g")]
    if d.get("source"):
        lines.append(f"source: {d['source']}")
    lines += [f"{key}: {d[key]}" for key in ("platform", "closures") if key in d]
    return lines


def describe_robot(robot: Robot) -> str:
    """A plain-text description: parameters and key properties at the home pose.

    What ``antibacklash robot show`` prints for every robot. The n-RRR lists its legs; any
    other robot of the interface its ``describe()`` (type, source, platform, closures), task,
    drives with their units and its drive positions at home, and the kinematic isotropy of its
    actuator Jacobian for the transmission
    (:func:`~antibacklash.studies.workspace.transmission_measure`). Then, for both, what
    :func:`~antibacklash.studies.workspace.robot_properties` finds at home.

    Parameters
    ----------
    robot : Robot or ParallelRobot

    Returns
    -------
    str
    """
    if not hasattr(robot, "joint_positions"):
        return _describe(robot, _describe_other(robot), native=False)
    return _describe(robot, _describe_native(robot), native=True)


def _describe_native(robot) -> list[str]:
    lines = [f"robot {robot.name!r}: {robot.n} legs (n-RRR), 3 degrees of freedom, "
             f"degree of redundancy r = {robot.redundancy}",
             f"platform: mass {robot.platform_mass:g} kg, inertia {robot.platform_inertia:g} kg m^2, "
             f"gravity [{robot.gravity[0]:g}, {robot.gravity[1]:g}] m/s^2",
             "leg  base [m]            anchor [m]          l1/l2 [m]    m1/m2 [kg]  rotor [kg m^2]  elbow"]
    for i in range(robot.n):
        lines.append(f"{i + 1:>3}  [{robot.base[i, 0]:+.4f}, {robot.base[i, 1]:+.4f}]  "
                     f"[{robot.anchor[i, 0]:+.4f}, {robot.anchor[i, 1]:+.4f}]  "
                     f"{robot.l1[i]:.3f}/{robot.l2[i]:.3f}  {robot.m1[i]:.2f}/{robot.m2[i]:.2f}   "
                     f"{robot.rotor_inertia[i]:.4g}          {int(robot.elbow[i]):+d}")
    return lines


def _describe(robot, lines: list[str], *, native: bool) -> str:
    props = robot_properties(robot)
    if native:
        lines.append("home pose (0, 0, 0): transmission |sin(theta - phi)| per leg = "
                     + ", ".join(f"{v:.3f}" for v in props.transmission))
    else:
        lines.append("home pose: kinematic isotropy sigma_min/sigma_max of J_a = "
                     f"{props.transmission[0]:.3f}")
    if props.null_space is not None:
        lines.append("null space of J_a^T at home (columns): "
                     + "; ".join("[" + ", ".join(f"{v:+.3f}" for v in col) + "]"
                                 for col in props.null_space.T))
    pattern = props.pattern
    if pattern is not None:
        lines.append("null-space sign pattern at home: +-[" + ", ".join(f"{int(v):+d}" for v in pattern)
                     + "] (a matching rl keeps every drive's sign by internal preload)")
    if props.default_rl is not None:
        unit = effort_unit(robot)
        lines.append(f"default rl (best sign pattern at rest at home, 1 {unit}): ["
                     + ", ".join(f"{v:+g}" for v in props.default_rl) + f"] {unit}; for a path: "
                     "`antibacklash signs SCENARIO.toml`")
    elif props.default_rl_error is not None:
        lines.append(f"default rl: none ({props.default_rl_error})")
    lines.append("reduced mass matrix M_r at home: diag = ["
                 + ", ".join(f"{v:.4g}" for v in props.mass_diag) + f"] ({_mass_units(robot)})")
    return "\n".join(lines)


def workspace_figure(robot: Robot, path=None, psi: float = 0.0, resolution: int = 161, *,
                     fig=None):
    """The workspace figure of a robot.

    Left: the reachable region coloured by the worst leg transmission (another robot: the
    kinematic isotropy of its actuator Jacobian). Right: where the null-space sign pattern
    equals the home pattern (r = 1). The robot is drawn at the home pose in both (another robot
    by its ``segments``). A task without x and y has no such map (``ArgumentError``).

    Parameters
    ----------
    robot : Robot or ParallelRobot
    path : path-like, optional
        Save the figure there (the suffix picks the format).
    psi : float
        Platform orientation of the map, rad.
    resolution : int
        Grid points per axis.
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into; default a new one (no pyplot state).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    wm = workspace_map(robot, psi=psi, resolution=resolution)
    if fig is None:
        fig = Figure(figsize=(12, 5.6), layout="constrained")
    axes = fig.subplots(1, 2)
    ext = [wm.x[0], wm.x[-1], wm.y[0], wm.y[-1]]
    native = hasattr(robot, "joint_positions")
    has_psi = native or "psi" in [c.name for c in robot.task]
    at = f" at $\\psi$ = {psi:g} rad" if has_psi else " in x, y"
    im = axes[0].imshow(wm.transmission, origin="lower", extent=ext, cmap="viridis", vmin=0, vmax=1)
    # below its panel: beside it, the bar would crowd the other panel's y-label
    fig.colorbar(im, ax=axes[0], location="bottom", shrink=0.8, aspect=30,
                 label=(r"transmission $|\sin(\theta_i - \varphi_i)|$ of the worst leg [-]"
                        if native else
                        r"kinematic isotropy $\sigma_{min}/\sigma_{max}$ of $J_a$ [-]"))
    axes[0].set_title(f"Reachable region{at}".replace(" at ", ", ", 1))
    if wm.home_pattern is not None:
        cmap = ListedColormap(["#d62728", "#2ca02c"])
        axes[1].imshow(wm.same_pattern, origin="lower", extent=ext, cmap=cmap, vmin=0, vmax=1)
        pat = ", ".join(f"{int(v):+d}" for v in wm.home_pattern)
        axes[1].set_title(f"Null-space sign pattern $\\pm$[{pat}] of the home pose")
        axes[1].legend(handles=[Patch(color="#2ca02c", label="same pattern as home"),
                                Patch(color="#d62728", label="pattern differs")],
                       loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                       fontsize=8, frameon=False)
    else:
        axes[1].imshow(np.isfinite(wm.transmission), origin="lower", extent=ext, cmap="Greys",
                       vmin=0, vmax=2)
        axes[1].set_title(f"Null-space sign pattern: defined for r = 1 only (r = {robot.redundancy})")
    for ax in axes:
        ax.set_xlabel("$x$ [m]")
        ax.set_ylabel("$y$ [m]")
        ax.set_aspect("equal")
    if not native:
        for ax in axes:
            for seg in robot.segments(robot.home):
                seg = np.asarray(seg, dtype=float)
                ax.plot(seg[:, 0], seg[:, 1], "-o", color="k", lw=1.5, ms=3)
        fig.suptitle(f"{robot.name}: workspace{at} (robot drawn at the home pose)")
        if path is not None:
            fig.savefig(path, dpi=150)
        return fig
    base, elbow, anchor = robot.joint_positions(HOME)
    for ax in axes:
        for i in range(robot.n):
            ax.plot([base[i, 0], elbow[i, 0], anchor[i, 0]], [base[i, 1], elbow[i, 1], anchor[i, 1]],
                    "-o", color="k", lw=1.5, ms=3)
            ax.annotate(f"$A_{{{i + 1}}}$", base[i], textcoords="offset points", xytext=(4, 4),
                        fontsize=8)
        ax.fill(*np.vstack((anchor, anchor[:1])).T, color="0.6", alpha=0.6, ec="k")
    # every joint and the map inside the axes, with room for the base labels
    pts = np.vstack((base, elbow, anchor, [[ext[0], ext[2]], [ext[1], ext[3]]]))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.06 * float(np.max(hi - lo))
    for ax in axes:
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    fig.suptitle(f"{robot.name}: workspace at $\\psi$ = {psi:g} rad (robot drawn at the home pose)")
    if path is not None:
        save(fig, path, dpi=150)
    return fig
