"""The ``antibacklash`` command line.

Each subcommand is a thin layer over the library: parse arguments, call the library, print a short
report. User mistakes (bad files, unreachable paths, ...) end with a one-line message on stderr and
exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import AntibacklashError

EXIT_USAGE = 2


def _fail(message: str) -> int:
    print(f"antibacklash: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def _load_robot(path: str | None):
    from .robot import Robot

    if path is None:
        return Robot.default()
    return Robot.from_toml(path)


# --------------------------------------------------------------------------------------- robot
def _cmd_robot_show(args) -> int:
    from .analysis.workspace import describe_robot, workspace_figure

    robot = _load_robot(args.robot)
    print(describe_robot(robot))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    png = workspace_figure(robot, out / "workspace.png")
    print(f"wrote {png}")
    return 0


# ---------------------------------------------------------------------------------------- path
def _cmd_path(args) -> int:  # filled by the trajectory module's command
    from .trajectory.command import run_path_command

    return run_path_command(args)


# ----------------------------------------------------------------------------------------- run
def _cmd_run(args) -> int:
    from .experiment import run_experiment
    from .scenario import load_scenario

    scenario = load_scenario(args.scenario, robot_file=args.robot)
    scenario.reference.check_reachable(scenario.robot)
    what = "the paper's experiment" if args.scenario is None else args.scenario
    print(f"running {what}: {len(scenario.runs)} runs, {len(scenario.reference.t)} samples each",
          file=sys.stderr)
    doc = run_experiment(scenario, args.out)
    out = Path(args.out)
    print((out / "summary.md").read_text())
    print(f"wrote {out}/summary.json, summary.md and figures")
    return 1 if any(m["partial"] for m in doc["runs"]) else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="antibacklash",
        description="Redundant planar parallel robots: models, path control and the antibacklash task.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    robot = sub.add_parser("robot", help="robot models")
    robot_sub = robot.add_subparsers(dest="robot_command", required=True)
    show = robot_sub.add_parser("show", help="print a robot's parameters and draw its workspace")
    show.add_argument("robot", nargs="?", help="robot TOML file (default: the built-in 4-RRR robot)")
    show.add_argument("--out", default="out/robot", help="output folder (default: %(default)s)")
    show.set_defaults(handler=_cmd_robot_show)

    path = sub.add_parser("path", help="plan a path and draw its kinematic characteristics (Fig. 3)")
    path.add_argument("scenario", nargs="?", help="scenario TOML file with [path] and [law] tables")
    path.add_argument("--robot", help="robot TOML file (default: the scenario's, or the built-in)")
    path.add_argument("--out", default="out/path", help="output folder (default: %(default)s)")
    path.set_defaults(handler=_cmd_path)

    run = sub.add_parser("run", help="run a scenario (default: the paper's experiment)")
    run.add_argument("scenario", nargs="?", help="scenario TOML file (default: the paper's experiment)")
    run.add_argument("--robot", help="robot TOML file (overrides the scenario's robot)")
    run.add_argument("--out", default="out/run", help="output folder (default: %(default)s)")
    run.set_defaults(handler=_cmd_run)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except AntibacklashError as exc:
        return _fail(str(exc))
    except FileNotFoundError as exc:
        return _fail(f"{exc.filename}: no such file")
    except KeyboardInterrupt:
        return _fail("interrupted")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
