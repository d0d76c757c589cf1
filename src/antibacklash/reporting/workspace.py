"""Workspace of a robot: reachability, transmission and null-space sign pattern (psi fixed).

Used by ``antibacklash robot show``. The antibacklash ability of a once-redundant robot rests on
the null-space vector n of J_a^T (B n = 0): an internal torque u = y2 n moves nothing, and it can
make every drive keep its required sign only where the sign pattern of n stays the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import UnreachablePoseError
from ..robot import HOME, Robot


@dataclass(frozen=True)
class WorkspaceMap:
    """Grid samples of the workspace at orientation ``psi``.

    ``x``, ``y`` (m) grid axes; ``transmission`` (ny, nx): worst leg |sin(theta - phi)|, NaN where
    unreachable; ``same_pattern`` (ny, nx): 1 where the null-space sign pattern equals that of the
    home pose (up to the overall sign), 0 where it differs, NaN where unreachable or undefined.
    """

    x: np.ndarray
    y: np.ndarray
    psi: float
    transmission: np.ndarray
    same_pattern: np.ndarray
    home_pattern: np.ndarray | None


def workspace_map(robot: Robot, psi: float = 0.0, extent: float | None = None,
                  resolution: int = 161) -> WorkspaceMap:
    """Sample reachability, worst transmission and null-space sign pattern on a square grid.

    ``extent`` (m) is the half width of the grid around the origin; by default the reach of the
    longest leg plus the base spread.

    Parameters
    ----------
    robot : Robot
    psi : float
        Platform orientation, rad.
    extent : float, optional
        Half width of the grid, m.
    resolution : int
        Grid points per axis.

    Returns
    -------
    WorkspaceMap
    """
    if extent is None:
        extent = _reach_extent(robot, psi)
    xs = np.linspace(-extent, extent, resolution)
    ys = np.linspace(-extent, extent, resolution)
    trans = np.full((resolution, resolution), np.nan)
    same = np.full((resolution, resolution), np.nan)
    home = robot.null_sign_pattern(HOME)
    for j, yv in enumerate(ys):
        for i, xv in enumerate(xs):
            pose = (xv, yv, psi)
            try:
                t = robot.transmission(pose)
            except UnreachablePoseError:
                continue
            trans[j, i] = t.min()
            if home is not None and t.min() > 1e-6:
                pat = robot.null_sign_pattern(pose)
                assert pat is not None  # home is not None: redundancy 1
                same[j, i] = float(np.array_equal(pat, home) or np.array_equal(pat, -home))
    return WorkspaceMap(xs, ys, psi, trans, same, home)


def _reach_extent(robot: Robot, psi: float) -> float:
    """Half width of a square around the origin that holds the reachable region (coarse scan)."""
    far = float(np.max(np.hypot(*robot.base.T)) + np.max(robot.l1 + robot.l2))
    grid = np.linspace(-far, far, 81)
    reach = 0.0
    for xv in grid:
        for yv in grid:
            try:
                robot.leg_state((xv, yv, psi))
            except UnreachablePoseError:
                continue
            reach = max(reach, abs(xv), abs(yv))
    return 1.15 * reach + 2 * (grid[1] - grid[0])


def describe_robot(robot: Robot) -> str:
    """A plain-text description: parameters and key properties at the home pose.

    Parameters
    ----------
    robot : Robot

    Returns
    -------
    str
    """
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
    t = robot.transmission(HOME)
    lines.append("home pose (0, 0, 0): transmission |sin(theta - phi)| per leg = "
                 + ", ".join(f"{v:.3f}" for v in t))
    if robot.redundancy >= 1:
        ns = robot.null_space(HOME)
        lines.append("null space of J_a^T at home (columns): "
                     + "; ".join("[" + ", ".join(f"{v:+.3f}" for v in col) + "]" for col in ns.T))
    pattern = robot.null_sign_pattern(HOME)
    if pattern is not None:
        lines.append("null-space sign pattern at home: +-[" + ", ".join(f"{int(v):+d}" for v in pattern)
                     + "] (a matching rl keeps every drive's sign by internal preload)")
    if robot.redundancy >= 1:
        from ..control import default_rl
        from ..errors import ConfigError

        try:
            rl = default_rl(robot)
            lines.append("default rl (best sign pattern at rest at home, 1 N m): ["
                         + ", ".join(f"{v:+g}" for v in rl) + "] N m; for a path: "
                         "`antibacklash signs SCENARIO.toml`")
        except ConfigError as exc:
            lines.append(f"default rl: none ({exc})")
    m_r = robot.mass_matrix(HOME)
    lines.append("reduced mass matrix M_r at home: diag = ["
                 + ", ".join(f"{v:.4g}" for v in np.diag(m_r)) + "] (kg, kg, kg m^2)")
    return "\n".join(lines)


def workspace_figure(robot: Robot, path=None, psi: float = 0.0, resolution: int = 161, *,
                     fig=None):
    """The workspace figure of a robot.

    Left: the reachable region coloured by the worst leg transmission. Right: where the
    null-space sign pattern equals the home pattern (r = 1). The robot is drawn at the home pose
    in both.

    Parameters
    ----------
    robot : Robot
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
    im = axes[0].imshow(wm.transmission, origin="lower", extent=ext, cmap="viridis", vmin=0, vmax=1)
    fig.colorbar(im, ax=axes[0],
                 label=r"worst leg transmission $|\sin(\theta_i - \varphi_i)|$, least over the legs [-]")
    axes[0].set_title(f"Reachable region, $\\psi$ = {psi:g} rad")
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
    base, elbow, anchor = robot.joint_positions(HOME)
    for ax in axes:
        for i in range(robot.n):
            ax.plot([base[i, 0], elbow[i, 0], anchor[i, 0]], [base[i, 1], elbow[i, 1], anchor[i, 1]],
                    "-o", color="k", lw=1.5, ms=3)
            ax.annotate(f"$A_{{{i + 1}}}$", base[i], textcoords="offset points", xytext=(4, 4),
                        fontsize=8)
        ax.fill(*np.vstack((anchor, anchor[:1])).T, color="0.6", alpha=0.6, ec="k")
        ax.set_xlabel("$x$ [m]")
        ax.set_ylabel("$y$ [m]")
        ax.set_aspect("equal")
    fig.suptitle(f"{robot.name}: workspace at $\\psi$ = {psi:g} rad (robot drawn at the home pose)")
    if path is not None:
        fig.savefig(path, dpi=150)
    return fig
