"""``antibacklash workspace [ROBOT or SCENARIO] --accel A [...] --out DIR``: the backlash-free
workspace (docs/guide/workspace.md).

The study (:func:`~antibacklash.studies.backlash_free.backlash_free_workspace`) maps the margin
of the required acceleration box over x, y; the writer
(:func:`~antibacklash.reporting.workspace_writer.write_workspace_folder`) writes
``workspace.npz``, ``backlash_free.png``, ``summary.json`` and ``summary.md``. The options are
checked here, each bad value one line naming the option (exit code 2).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from ..errors import ArgumentError
from . import conventions

__all__ = ["add_workspace_command", "run_workspace_command"]


def add_workspace_command(sub) -> None:
    """The ``workspace`` subcommand and its options on the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
    """
    ws = sub.add_parser("workspace", help="the backlash-free workspace at a required "
                        "acceleration (margin map, area; workspace.npz, backlash_free.png)")
    ws.add_argument("robot", nargs="?", help="robot TOML file, or a scenario file (its robot, "
                    "lb, ub and rl); default: the built-in 4-RRR robot")
    ws.add_argument("--accel", required=True, metavar="A[,A...]",
                    help="required acceleration |x''|, |y''| (, |z''|) <= A, m/s^2; several "
                         "give one contour each (the first is coloured)")
    ws.add_argument("--alpha", metavar="ALPHA", default="0",
                    help="required angular acceleration |psi''| <= ALPHA, rad/s^2 (default 0)")
    ws.add_argument("--limit", metavar="U", help="symmetric torque limits |u_i| <= U, N m")
    ws.add_argument("--lb", metavar="NM[,...]", help="lower torque limits, N m: one for every "
                    "drive or one per drive (default: the scenario's)")
    ws.add_argument("--ub", metavar="NM[,...]", help="upper torque limits, N m")
    ws.add_argument("--rl", metavar="RL,...|best",
                    help="the requirement rl_i = s_i r_i, N m, one per drive, or 'best' (the "
                         "best sign pattern at each pose; default: the scenario's rl, else the "
                         "robot's best pattern at rest at home)")
    ws.add_argument("--requirement", metavar="R", default="1",
                    help="with --rl best: the margin r of every pattern, N m (default 1)")
    ws.add_argument("--psi", metavar="PSI", default="0",
                    help="platform orientation of the map, rad (default 0)")
    ws.add_argument("--psi-range", metavar="LO,HI",
                    help="the worst orientation of this range, rad (reachable at all of it)")
    ws.add_argument("--psi-samples", metavar="K", default="9",
                    help="samples of --psi-range (default 9)")
    ws.add_argument("--z", metavar="Z[,Z...]",
                    help="heights of x, y slices for a robot with a z coordinate, m, in "
                         "increasing order; evenly spaced slices give a volume (default: the "
                         "home z)")
    ws.add_argument("--velocity", metavar="V[,...]",
                    help="velocity bound |y'_j| <= V, m/s and rad/s, one or one per coordinate "
                         "(the worst corner; default: zero velocity)")
    ws.add_argument("--resolution", metavar="N", default="201",
                    help="grid points per axis (default 201)")
    ws.add_argument("--extent", metavar="M", help="half width of the grid, m (default: the "
                    "reachable region's)")
    ws.add_argument("--workers", metavar="N",
                    help="Dask worker processes for fine grids (default: this process)")
    ws.add_argument("--out", default="out/workspace", help="output folder (default: "
                    "%(default)s)")
    conventions.add_format_option(ws)
    ws.set_defaults(handler=run_workspace_command)


def _numbers(text: str | None, flag: str, what: str, *, low: float | None = None,
             strict: bool = False) -> list[float] | None:
    """The comma-separated finite numbers of an option (each > ``low`` or >= it), else an
    :class:`ArgumentError` naming the option."""
    if text is None:
        return None
    try:
        values = [float(v) for v in str(text).split(",") if v.strip()]
    except ValueError:
        values = []
    ok = values and all(math.isfinite(v) and (low is None or (v > low if strict else v >= low))
                        for v in values)
    if not ok:
        raise ArgumentError(f"{flag}: expected {what}, got {text!r}")
    return values


def _one(text, flag: str, what: str, **kw) -> float:
    values = _numbers(text, flag, what, **kw)
    assert values is not None
    if len(values) != 1:
        raise ArgumentError(f"{flag}: expected {what}, got {text!r}")
    return values[0]


def _count(text, flag: str, low: int) -> int:
    try:
        value = int(str(text))
    except ValueError:
        value = low - 1
    if value < low:
        raise ArgumentError(f"{flag}: expected a whole number >= {low}, got {text!r}")
    return value


def _source(path: str | None):
    """The robot and, for a scenario file, the scenario (its lb, ub, rl)."""
    from .. import schema as sch
    from ..errors import RobotConfigError
    from ..robot import Robot, load_robot
    from ..scenario import TOP_KEYS, load_scenario

    if path is None:
        return Robot.default(), None
    if not Path(path).is_file():
        raise ArgumentError(f"{path}: no such robot or scenario file")
    d = sch.read_toml(path, RobotConfigError)
    robot_keys = {"legs", "platform", "gravity", "type", "file"}
    if set(d) & set(TOP_KEYS) and not set(d) & robot_keys:
        scenario = load_scenario(path)
        print(f"{path} is a scenario file: its robot, limits and requirement", file=sys.stderr)
        return scenario.robot, scenario
    return load_robot(path), None


def _limits(args, robot, scenario):
    """``(lb, ub)`` from ``--limit``, ``--lb``/``--ub`` or the scenario; an error if none."""
    if args.limit is not None:
        if args.lb is not None or args.ub is not None:
            raise ArgumentError("--limit: give --limit or --lb and --ub, not both")
        u = _one(args.limit, "--limit", "a torque limit > 0 (N m)", low=0.0, strict=True)
        return -u, u
    lb = _numbers(args.lb, "--lb", "torques in N m, one or one per drive")
    ub = _numbers(args.ub, "--ub", "torques in N m, one or one per drive")
    lb_ = (lb[0] if len(lb) == 1 else lb) if lb is not None else (
        None if scenario is None else scenario.lb)
    ub_ = (ub[0] if len(ub) == 1 else ub) if ub is not None else (
        None if scenario is None else scenario.ub)
    if lb_ is None or ub_ is None:
        raise ArgumentError("the backlash-free workspace needs finite torque limits: give "
                            "--limit U, or --lb and --ub (N m), or a scenario with lb and ub")
    return lb_, ub_


def _requirement(args, robot, scenario):
    """The ``rl`` of ``--rl``, the scenario or the robot's default; None for 'best'."""
    from ..control import default_rl
    from ..errors import ConfigError

    if args.rl is not None:
        if args.rl.strip().lower() == "best":
            return None
        values = _numbers(args.rl, "--rl", f"{robot.n} requirements in N m (rl_i = s_i r_i) "
                          "or 'best'")
        assert values is not None
        if len(values) != robot.n:
            raise ArgumentError(f"--rl: expected {robot.n} requirements (one per drive of "
                                f"{robot.name!r}), got {len(values)}")
        return values
    if scenario is not None:
        return [float(v) for v in scenario.rl]
    try:
        return [float(v) for v in default_rl(robot)]
    except ConfigError:
        return None


def run_workspace_command(args) -> int:
    """Run the ``workspace`` subcommand.

    Parameters
    ----------
    args : argparse.Namespace
        The options of :func:`add_workspace_command`.

    Returns
    -------
    int
        0. Bad input raises an :class:`~antibacklash.errors.AntibacklashError` (one line, exit
        code 2 from :func:`~antibacklash.cli.main.main`).
    """
    from ..reporting.workspace_writer import FIGURE, NPZ, write_workspace_folder
    from ..studies.backlash_free import backlash_free_workspace
    from .main import output_folder

    accel = _numbers(args.accel, "--accel", "accelerations > 0 (m/s^2), comma-separated",
                     low=0.0, strict=True)
    alpha = _one(args.alpha, "--alpha", "an angular acceleration >= 0 (rad/s^2)", low=0.0)
    psi = _one(args.psi, "--psi", "an angle in rad")
    psi_range = _numbers(args.psi_range, "--psi-range", "LO,HI in rad")
    if psi_range is not None and (len(psi_range) != 2 or not psi_range[0] < psi_range[1]):
        raise ArgumentError(f"--psi-range: expected LO,HI with LO < HI (rad), got "
                            f"{args.psi_range!r}")
    samples = _count(args.psi_samples, "--psi-samples", 2)
    resolution = _count(args.resolution, "--resolution", 3)
    workers = None if args.workers is None else _count(args.workers, "--workers", 1)
    extent = None if args.extent is None else _one(args.extent, "--extent",
                                                   "a half width > 0 (m)", low=0.0, strict=True)
    z = _numbers(args.z, "--z", "heights in m, comma-separated")
    velocity = _numbers(args.velocity, "--velocity", "velocity bounds >= 0 (m/s, rad/s)",
                        low=0.0)
    r = _one(args.requirement, "--requirement", "a margin > 0 (N m)", low=0.0, strict=True)
    robot, scenario = _source(args.robot)
    if velocity is not None and len(velocity) not in (1, robot.m):
        raise ArgumentError(f"--velocity: expected 1 or {robot.m} bounds (the task "
                            f"{', '.join(c.name for c in robot.task)}), got {len(velocity)}")
    if (psi != 0.0 or psi_range is not None) and "psi" not in [c.name for c in robot.task]:
        raise ArgumentError(f"--psi: robot {robot.name!r} has no orientation psi (task "
                            f"{', '.join(c.name for c in robot.task)})")
    lb, ub = _limits(args, robot, scenario)
    rl = _requirement(args, robot, scenario)
    out = output_folder(args.out)
    study = backlash_free_workspace(
        robot, accel, lb=lb, ub=ub, alpha=alpha, rl=rl, psi=psi,
        psi_range=None if psi_range is None else (psi_range[0], psi_range[1]),
        psi_samples=samples, z=z, velocity=None if velocity is None else (
            velocity[0] if len(velocity) == 1 else velocity),
        requirement=r, resolution=resolution, extent=extent, workers=workers,
        source=args.robot)
    write_workspace_folder(study, out, formats=args.format)
    print((Path(out) / "summary.md").read_text())
    figures = ", ".join(f"{FIGURE}.{f}" for f in args.format)
    print(f"wrote {out}/{NPZ}, summary.json, summary.md, {figures}")
    return 0
