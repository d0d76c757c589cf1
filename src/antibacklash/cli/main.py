"""The ``antibacklash`` command line.

Each subcommand is a thin layer over the library: parse arguments, call the library, print a short
report. Library errors end with a one-line message on stderr and the exit code of their type
(:data:`EXIT_CODES`), never a traceback.
"""

from __future__ import annotations

import argparse
import logging
import os
import signal
import sys
from pathlib import Path

from ..errors import (
    AntibacklashError,
    ArgumentError,
    ConfigError,
    OutputError,
    PlantError,
    SimulationDivergedError,
    SweepError,
    UnreachablePoseError,
)
from ..files import RESOURCE_ERRNOS, held, lock_folder, reason, release_all, write_text
from ..provenance import provenance
from ..robot.interface import effort_unit
from ..robot.units import effort_document, in_effort_units
from . import conventions
from .workspace import add_workspace_command

DASHBOARD = "127.0.0.1:8787"  # --dashboard alone: loopback (studies.sweep.runner.DASHBOARD)

logger = logging.getLogger("antibacklash")

EXIT_OK = 0
#: A run finished partial, a sweep has failed runs, a computation failed, or an output file could
#: not be written (disk full, read-only: :class:`~antibacklash.errors.OutputError`).
EXIT_PARTIAL = 1
#: Bad input: a file, a key, an argument, a path out of reach.
EXIT_USAGE = 2
#: Interrupted by Ctrl-C (SIGINT) or SIGTERM (128 + the signal): what finished is written.
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143

#: Exit code by error type (the first matching entry; every other library error is bad input).
EXIT_CODES: tuple[tuple[type[BaseException], int], ...] = (
    (ConfigError, EXIT_USAGE),
    (UnreachablePoseError, EXIT_USAGE),
    (SimulationDivergedError, EXIT_PARTIAL),
    (PlantError, EXIT_PARTIAL),
    (OutputError, EXIT_PARTIAL),
    (SweepError, EXIT_USAGE),
    (AntibacklashError, EXIT_USAGE),
)

#: The keywords of run_sweep that its messages name, as the options of ``antibacklash sweep``.
_SWEEP_FLAGS = (("(set_aside)", "(--set-aside)"), ("tls_ca", "--tls-ca"),
                ("tls_cert", "--tls-cert"), ("tls_key", "--tls-key"))


def exit_code(exc: BaseException) -> int:
    """The exit code of a library error.

    Parameters
    ----------
    exc : BaseException

    Returns
    -------
    int
        The code of the first matching type in :data:`EXIT_CODES` (2, bad input, otherwise).
    """
    for cls, code in EXIT_CODES:
        if isinstance(exc, cls):
            return code
    return EXIT_USAGE


def _fail(message: str, code: int = EXIT_USAGE) -> int:
    print(f"antibacklash: error: {message}", file=sys.stderr)
    return code


def output_folder(path, flag: str = "--out") -> Path:
    """The output folder of a command, made and checked before any work: not a file, not under a
    file, writable (a usage error otherwise)."""
    out = Path(path)
    for parent in (out, *out.parents):
        if parent.exists() and not parent.is_dir():
            where = "is a file" if parent == out else f"lies under the file {parent}"
            raise ArgumentError(f"{flag} {out}: {where}, not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ArgumentError(f"{flag} {out}: cannot be made ({exc.strerror})") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise ArgumentError(f"{flag} {out}: not writable")
    lock_folder(out, provenance()["command"])  # held until the command ends; a second refuses
    return out


def output_file(path, suffixes: tuple[str, ...], flag: str = "--out") -> Path:
    """An output file of a command: not a folder, with one of ``suffixes``, in a writable folder."""
    out = Path(path)
    if out.is_dir():
        raise ArgumentError(f"{flag} {out}: is a folder; give a file name")
    if suffixes and out.suffix.lower() not in suffixes:
        raise ArgumentError(f"{flag} {out}: expected a {' or '.join(suffixes)} file")
    output_folder(out.parent if str(out.parent) else ".", flag)
    return out


def _load_robot(path: str | None):
    """The robot of a robot file, or of a scenario file (its ``robot`` key or table, else the
    built-in robot), said so on stderr."""
    from .. import schema as sch
    from ..errors import RobotConfigError
    from ..robot import Robot, load_robot
    from ..scenario import TOP_KEYS, robot_from_scenario

    if path is None:
        return Robot.default()
    d = sch.read_toml(path, RobotConfigError)
    robot_keys = {"name", "legs", "platform", "gravity", "type", "file"}
    if set(d) & set(TOP_KEYS) and not set(d) & (robot_keys - {"name"}):
        robot = robot_from_scenario(d, Path(path).parent)
        where = (f"its robot file {d['robot']}" if isinstance(d.get("robot"), str) else
                 "its [robot] table" if "robot" in d else "the built-in robot (it names none)")
        print(f"{path} is a scenario file: showing {where}", file=sys.stderr)
        return robot
    return load_robot(path)


# --------------------------------------------------------------------------------------- robot
def _cmd_robot_show(args) -> int:
    from ..reporting.workspace import describe_robot, workspace_figure
    from ..simulation.plot import save

    robot = _load_robot(args.robot)
    out = output_folder(args.out)
    print(describe_robot(robot))  # one description for every robot
    # a robot of another kind (a URDF) is drawn at home: its workspace map takes half a minute
    fig = _drawing(robot) if robot.packed() is None else workspace_figure(robot)
    for fmt in args.format:
        save(fig, out / f"workspace.{fmt}", dpi=150)
        print(f"wrote {out / f'workspace.{fmt}'}")
    return 0


def _drawing(robot):
    """The robot drawn at its home pose (its ``segments``): on 3-D axes for a spatial task."""
    from matplotlib.figure import Figure

    from ..reporting.scene3d import is_spatial, robot_figure
    from ..reporting.trajectory import draw_robot

    if is_spatial(robot.task):
        return robot_figure(robot)

    fig = Figure(figsize=(5, 5))
    ax = fig.add_subplot()
    draw_robot(ax, robot, robot.home)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{robot.name} at home")
    ax.legend(loc="best", fontsize=8)
    return fig


# --------------------------------------------------------------------------------------- signs
def _cmd_signs(args) -> int:
    """``antibacklash signs``: every admissible sign pattern along the scenario's path, ranked."""
    import json

    from .. import schema as sch
    from ..allocation import sign_patterns
    from ..errors import ScenarioError
    from ..scenario import robot_from_scenario, scenario_from_dict

    if args.scenario is None:
        d, source, base = {}, None, Path.cwd()
    else:
        d, source, base = sch.read_toml(args.scenario, ScenarioError), args.scenario, \
            Path(args.scenario).parent
    robot = robot_from_scenario(d, base, args.robot)
    # the patterns are the question here: the scenario without a requirement of its own
    plain = {k: v for k, v in d.items() if k not in ("rl", "rl_margin")}
    scenario = scenario_from_dict({**plain, "rl": [0.0] * robot.n}, source=source, base_dir=base,
                                  robot_file=args.robot)
    if args.margin is not None:
        margin = args.margin
    elif "rl" in d:
        margin = float(max(abs(float(v)) for v in d["rl"]))
    else:
        margin = float(d.get("rl_margin", 1.0)) or 1.0
    out = output_folder(args.out)
    ranked = sign_patterns(robot, scenario.reference, margin, scenario.lb, scenario.ub)
    print(signs_table(robot, ranked, margin, limit=args.top))
    doc = {"robot": robot.name, "margin_nm": margin, "samples": len(scenario.reference.t),
           "patterns": [p.describe() for p in ranked]}
    write_text(out / "signs.json", json.dumps(effort_document(doc, effort_unit(robot)), indent=1))
    print(f"wrote {out / 'signs.json'}")
    return EXIT_OK


def signs_table(robot, ranked, margin: float, limit: int | None = None) -> str:
    """The table of :func:`~antibacklash.allocation.sign_patterns` as Markdown text."""
    skipped = 2 ** robot.n - len(ranked)
    unit = effort_unit(robot)  # revolute: N m, prismatic: N
    energy = in_effort_units("N²m²s", unit)
    lines = [f"sign patterns of {robot.name} (redundancy {robot.redundancy}) with a margin of "
             f"{margin:g} {unit}, {len(ranked)} evaluated of {2 ** robot.n}"
             + (f" (the {skipped} others no null-space direction reaches)" if skipped else "")
             + ":", "",
             f"| # | pattern | feasible samples | min slack [{unit}] | energy u.u [{energy}] | "
             "x unconstrained | first infeasible |", "|---|---|---|---|---|---|---|"]
    shown = ranked if limit is None else ranked[:limit]
    for i, p in enumerate(shown, 1):
        first = "-" if p.first_infeasible is None else (
            f"t = {p.first_infeasible[0]:.3f} s, drive {p.first_infeasible[1]}")
        signs = "[" + ", ".join(f"{int(v):+d}" for v in p.pattern) + "]"
        lines.append(f"| {i} | {signs} | {p.feasible_samples} of {p.samples} | "
                     f"{p.min_slack:.3f} | {p.energy:.1f} | {p.ratio:.2f} | {first} |")
    if len(shown) < len(ranked):
        lines.append(f"({len(ranked) - len(shown)} more in signs.json)")
    feasible = [p for p in ranked if p.feasible]
    lines.append("")
    if feasible:
        lines.append(f"best: rl = {[round(float(v), 6) for v in feasible[0].rl]} {unit}")
    elif robot.redundancy == 0 and ranked:
        lines.append("no pattern can be kept along the whole path by a distribution (no "
                     "redundancy); GPC 'qp' keeps the first, "
                     f"rl = {[round(float(v), 6) for v in ranked[0].rl]} {unit}, by changing the "
                     "motion")
    else:
        lines.append("no pattern can be kept along the whole path")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------- path
def _cmd_design(args) -> int:
    from .design import run_design_command

    return run_design_command(args)


def _cmd_path(args) -> int:
    from .path import run_path_command

    return run_path_command(args)


# ----------------------------------------------------------------------------------------- run
def _cmd_run(args) -> int:
    from ..reporting import write_experiment_folder, write_then_reraise
    from ..scenario import load_scenario
    from ..studies.paper import experiment

    scenario = load_scenario(args.scenario, robot_file=args.robot)
    if args.out is None:
        args.out = run_folder(args.scenario)
    output_folder(args.out)
    scenario.check_reachable()
    what = "the paper's experiment" if args.scenario is None else args.scenario
    logger.info(
        f"running {what}: {len(scenario.runs)} runs, {len(scenario.reference.t)} samples each")
    study = experiment(scenario)
    doc = write_then_reraise(study, write_experiment_folder, args.out, formats=args.format)
    out = Path(args.out)
    print((out / "summary.md").read_text())
    print(f"wrote {out}/summary.json, summary.md, scenario.toml, runs/ and figures")
    return _runs_code(doc, scenario)


def run_folder(scenario: str | None) -> str:
    """``run``'s default output folder: ``out/run`` for the paper's experiment, ``out/<stem>``
    for a scenario file (``out/scenario_5rrr`` for ``examples/scenario_5rrr.toml``), so that two
    scenarios do not share a folder.

    Parameters
    ----------
    scenario : str or None
        The scenario file given on the command line.

    Returns
    -------
    str
    """
    return "out/run" if scenario is None else f"out/{Path(scenario).stem or 'run'}"


# --------------------------------------------------------------------------------------- sweep
def _cmd_sweep(args) -> int:
    from ..reporting import write_sweep_figure
    from ..studies.sweep import load_sweep, run_sweep

    sweep = load_sweep(args.sweep)
    note = f", {sweep.duplicates} duplicate samples dropped" if sweep.duplicates else ""
    print(f"sweep {args.sweep}: {len(sweep)} runs over {', '.join(sweep.keys)}{note}",
          file=sys.stderr)
    if args.workers is not None and args.scheduler:
        return _fail("--workers sizes the local cluster; with --scheduler the workers of that "
                     "cluster run the sweep")
    if args.set_aside and not args.resume:
        return _fail("--set-aside sets the recorded rows of another sweep apart on --resume; "
                     "give it with --resume")
    tls = {"tls_ca": args.tls_ca, "tls_cert": args.tls_cert, "tls_key": args.tls_key}
    if args.dashboard is not None and args.scheduler:
        return _fail("--dashboard serves the local cluster's dashboard; a scheduler serves its "
                     "own")
    outcome = run_sweep(sweep, args.out, scheduler=args.scheduler, workers=args.workers,
                        resume=args.resume, dashboard=args.dashboard, tls=tls,
                        set_aside=args.set_aside)
    write_sweep_figure(outcome, sweep, log=logger.info)
    print(outcome.summary_line())
    figure = f", {outcome.figure.name}" if outcome.figure else ""
    print(f"wrote {outcome.out}/results.csv, sweep.json{figure}")
    return 0 if outcome.complete else 1


# -------------------------------------------------------------------------------------- report
def _cmd_report(args) -> int:
    from ..reporting.report import write_report

    if args.out is not None:
        output_file(args.out, (".html", ".htm"))
    path = write_report(args.folder, args.out)
    print(f"wrote {path}")
    return 0


# ------------------------------------------------------------------------------------- animate
def _cmd_animate(args) -> int:
    from ..reporting.animation import animate, animate_saved
    from ..scenario import load_scenario

    if args.result is not None:  # a saved run: drawn, not simulated again
        if args.scenario is not None or args.run is not None:
            return _fail("--result draws a saved run; give no SCENARIO or --run with it")
        output_file(args.out, ())
        path, result = animate_saved(args.result, args.out, robot_file=args.robot, fps=args.fps,
                                     zero_band=args.zero_band)
        print(f"wrote {path} (saved run {args.result}, t = {result.t[0]:.3f} .. "
              f"{result.t[-1]:.3f} s)")
        return 1 if result.partial else 0
    scenario = load_scenario(args.scenario, robot_file=args.robot)
    count = len(scenario.runs)
    if args.run is not None and not 1 <= args.run <= count:
        return _fail(f"--run {args.run}: expected a run number 1..{count} of the scenario "
                     "(numbered from 1 as in the progress lines and the runs/ folders)")
    output_file(args.out, ())  # the file type is the animation's to check
    path, result, k = animate(scenario, args.out, run=None if args.run is None else args.run - 1,
                              fps=args.fps, zero_band=args.zero_band)
    print(f"wrote {path} (run {k + 1}, t = {result.t[0]:.3f} .. {result.t[-1]:.3f} s)")
    return 1 if result.partial else 0


# ------------------------------------------------------------------------------------ backlash
def _runs_code(doc: dict, scenario) -> int:
    """1 when a run is partial or missed its requirement or limits (``studies.paper.failed``)."""
    from ..studies.paper import failed

    limits = (scenario.lb, scenario.ub)
    return EXIT_PARTIAL if any(failed(m, limits) for m in doc["runs"]) else EXIT_OK


def _cmd_plan(args) -> int:
    from ..reporting import write_plan_folder
    from ..scenario import load_scenario
    from ..studies.plan import FAST_SMOOTH_FILE, SMOOTH, plan, plan_outputs

    if args.lb is None and args.ub is None:
        scenario = load_scenario(args.scenario, robot_file=args.robot)
    else:  # the drive limits of the command line replace the scenario's
        scenario = _with_limits(args)
    if scenario.lb is None or scenario.ub is None:
        return _fail(f"{args.scenario or 'the default scenario'}: " + in_effort_units(
            "planning needs finite torque limits: give lb and ub (N m) in the scenario, or --lb "
            "and --ub", effort_unit(scenario.robot)))
    output_folder(args.out)
    scenario.check_reachable()
    backlash = args.plant == "backlash" or scenario.plant.name == "backlash"
    result = plan(scenario, reserve=args.reserve, log=logger.info, smooth_law=args.smooth,
                  rate=args.rate, unload_rate=args.unload_rate, jerk=args.jerk,
                  backlash=backlash, plays=args.play)
    doc = write_plan_folder(plan_outputs(scenario, result), args.out, formats=args.format)
    if "antibacklash_time_ratio" in doc:
        print(f"time-optimal with the sign requirement / limits only: "
              f"{doc['antibacklash_time_ratio']:.3f}")
    smooth = next((e for e in doc["laws"] if e["name"] == SMOOTH), None)
    if smooth is not None:
        closed = "holds" if smooth["closed_loop"]["ok"] else "FAILS"
        print(f"{SMOOTH}: {smooth['duration_s']:.3f} s at reserve {smooth['reserve']:g}, "
              f"closed loop (IDC, SMC with antibacklash) {closed}; planned in "
              f"{smooth['planning_s']:.1f} s ({smooth['solver_share']:.0%} in the solver)")
        if "backlash" in smooth:
            bl = smooth["backlash"]
            print(f"  backlash plant at {', '.join(f'{p:g}' for p in bl['plays'])} arcmin: gears "
                  f"{'stay engaged' if bl['engaged'] else 'CROSS their play'} with the "
                  f"continuity method")
        print(f"wrote {args.out}/plan.json, planned.toml, planned-smooth.toml, "
              f"{FAST_SMOOTH_FILE} and figures")
    else:
        print(f"wrote {args.out}/plan.json, planned.toml, planned-smooth.toml and figures")
    return EXIT_OK


def _with_limits(args):
    """The scenario of ``plan`` with ``--lb``/``--ub`` in place of its own ``lb``/``ub`` (checked
    as the scenario's keys are, named ``--lb``/``--ub`` in an error)."""
    from .. import schema as sch
    from ..errors import ScenarioError
    from ..scenario import scenario_from_dict

    if args.scenario is None:
        d, source, base = {}, None, Path.cwd()
    else:
        d, source, base = dict(sch.read_toml(args.scenario)), args.scenario, \
            Path(args.scenario).parent
    for key in ("lb", "ub"):
        value = getattr(args, key)
        if value is not None:
            d[key] = value[0] if len(value) == 1 else value
    try:
        return scenario_from_dict(d, source=source, base_dir=base, robot_file=args.robot)
    except ScenarioError as exc:
        text = str(exc)
        for key in ("lb", "ub"):
            if getattr(args, key) is not None and f": {key}:" in f": {text}":
                raise ArgumentError(f"--{key}: {text.split(f'{key}:', 1)[1].strip()}") from None
        raise


def torques(text: str) -> list[float]:
    """``--lb -40`` or ``--ub 40,40,30,30``: drive torque limits, N m, one for every drive or
    one per drive (argparse type; not a number is a usage error).

    Parameters
    ----------
    text : str

    Returns
    -------
    list of float
    """
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        values = []
    if not values:
        raise argparse.ArgumentTypeError(f"expected a torque in N m, or one per drive "
                                         f"separated by commas, got {text!r}")
    return values


def reserve(text: str):
    """``--reserve 0.05`` or ``--reserve auto`` (argparse type; a bad value is a usage error)."""
    if text.strip().lower() == "auto":
        return "auto"
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a fraction in [0, 1) or 'auto', got "
                                         f"{text!r}") from None
    if not 0.0 <= value < 1.0:
        raise argparse.ArgumentTypeError(f"expected a fraction in [0, 1) or 'auto', got {text!r}")
    return value


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}") from None
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return value


def _number_list(text: str, listed: str, expected: str, strict: bool) -> list[float]:
    """The finite numbers of a comma-separated option, each > 0 (``strict``) or >= 0; else an
    ``argparse.ArgumentTypeError`` "expected a comma-separated list of ``listed``" or
    "expected ``expected``"."""
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a comma-separated list of {listed}, got {text!r}") from None
    if not values or any(not (v == v and (v > 0 if strict else v >= 0) and v != float("inf"))
                         for v in values):
        raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
    return values


def plays(text: str) -> list[float]:
    """``--play 1,5,10``: total gear plays, arcmin (argparse type; a bad list is a usage error)."""
    return _number_list(text, "arcmin values", "values >= 0 arcmin", strict=False)


def margins(text: str) -> list[float]:
    """``--margin 0.5,1``: torque margins, N m (argparse type; a bad list is a usage error)."""
    return _number_list(text, "margins in N m", "margins > 0 N m", strict=True)


def _cmd_backlash(args) -> int:
    from ..reporting import write_study_folder, write_then_reraise
    from ..scenario import load_scenario
    from ..studies.backlash_study import DEFAULT_PLAYS, backlash_study

    scenario = load_scenario(args.scenario, robot_file=args.robot)
    output_folder(args.out)
    chosen = list(DEFAULT_PLAYS) if args.play == "default" else args.play
    if args.compare_methods:
        return _compare_methods(scenario, args, chosen)
    study = backlash_study(scenario, chosen)
    doc = write_then_reraise(study, write_study_folder, args.out, formats=args.format)
    print((Path(args.out) / "summary.md").read_text())
    print(f"wrote {args.out}/summary.json, summary.md, scenario.toml, runs/ and figures")
    return _runs_code(doc, scenario)


def _compare_methods(scenario, args, chosen) -> int:
    """``backlash --compare-methods``: the distribution methods side by side."""
    from ..reporting import write_comparison, write_then_reraise
    from ..studies.backlash_study import DEFAULT_PLAYS
    from ..studies.methods import DEFAULT_MARGINS, method_comparison

    margins = list(DEFAULT_MARGINS) if args.margin is None else args.margin
    study = method_comparison(scenario, list(DEFAULT_PLAYS) if chosen is None else chosen,
                              margins)
    doc = write_then_reraise(study, write_comparison, args.out)
    print((Path(args.out) / "summary.md").read_text().split("\n## Every run")[0])
    print(f"wrote {args.out}/summary.json, summary.md and figures")
    return EXIT_PARTIAL if any(r["partial"] for r in doc["runs"]) else EXIT_OK


def _scenario_command(sub, name: str, help: str, scenario_help: str, out: str | None, handler, *,
                      robot_help: str = "robot TOML file (overrides the scenario's robot)",
                      out_help: str = "output folder (default: %(default)s)"):
    """A subcommand that reads a scenario: ``NAME [SCENARIO] [--robot FILE] [--out PATH]``."""
    cmd = sub.add_parser(name, help=help)
    cmd.add_argument("scenario", nargs="?", help=scenario_help)
    cmd.add_argument("--robot", help=robot_help)
    cmd.add_argument("--out", default=out, help=out_help)
    cmd.set_defaults(handler=handler)
    return cmd


def build_parser() -> argparse.ArgumentParser:
    """The ``antibacklash`` argument parser, every subcommand with its options.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = argparse.ArgumentParser(
        prog="antibacklash",
        description="Redundantly actuated parallel robots: models, path control and the antibacklash "
                    "task.",
    )
    conventions.add_global_options(parser)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    parser.set_defaults(handler=_help_of(parser))

    robot = sub.add_parser("robot", help="robot models")
    robot_sub = robot.add_subparsers(dest="robot_command", metavar="SUBCOMMAND")
    robot.set_defaults(handler=_help_of(robot))
    show = robot_sub.add_parser("show", help="print a robot's parameters and draw its workspace")
    show.add_argument("robot", nargs="?", help="robot TOML file, or a scenario file (its robot); "
                      "default: the built-in 4-RRR robot")
    show.add_argument("--out", default="out/robot", help="output folder (default: %(default)s)")
    conventions.add_format_option(show)
    show.set_defaults(handler=_cmd_robot_show)

    _scenario_command(sub, "path", "plan a path and draw its kinematic characteristics "
                             "(Fig. 3)", "scenario TOML file with [path] and [law] tables",
                             "out/path", _cmd_path,
                             robot_help="robot TOML file (default: the scenario's, or the built-in)")
    run = _scenario_command(sub, "run", "run a scenario (default: the paper's experiment)",
                            "scenario TOML file (default: the paper's experiment)", None,
                            _cmd_run, out_help="output folder (default: out/run for the paper's "
                                               "experiment, out/<scenario stem> for a scenario "
                                               "file)")
    conventions.add_format_option(run)
    bl = _scenario_command(sub, "backlash", "the backlash study: controllers on the gear-backlash "
                           "plant", "scenario TOML file (default: the paper's path)",
                           "out/backlash", _cmd_backlash)
    bl.add_argument("--play", nargs="?", const="default", type=_play_or_default,
                    metavar="ARCMIN,...",
                    help="total gear plays to study, arcmin (um for a robot with prismatic "
                         "drives; alone: 1,5,10,20; default: the plant's play only, with "
                         "--compare-methods 1,5,10,20)")
    conventions.add_format_option(bl)
    bl.add_argument("--compare-methods", action="store_true",
                    help="the distribution methods side by side (none, optimal, optimal + unload "
                         "rate, rate-qp, barrier) over plays, margins and sensing")
    bl.add_argument("--margin", type=margins, metavar="NM,...",
                    help="with --compare-methods: torque margins, N m (default 0.25,0.5,1,2)")

    sg = _scenario_command(sub, "signs", "rank the drive sign patterns a path allows (feasibility, "
                           "energy)", "scenario TOML file (default: the paper's experiment)",
                           "out/signs", _cmd_signs)
    sg.add_argument("--margin", type=float, metavar="NM",
                    help="margin of every requirement, N m (default: the scenario's rl_margin, "
                         "or the largest |rl|, or 1)")
    sg.add_argument("--top", type=int, default=20, metavar="K",
                    help="patterns to print (default: %(default)s; all in signs.json)")

    pl = _scenario_command(sub, "plan", "the fastest backlash-free law within the torque limits "
                           "(plan.json, planned.toml)", "scenario TOML file with finite lb, ub",
                           "out/plan", _cmd_plan)
    pl.add_argument("--lb", type=torques, metavar="NM[,...]",
                    help="lower drive torque limits, N m: one for every drive or one per drive "
                         "(replaces the scenario's lb; e.g. --lb -40 --ub 40)")
    pl.add_argument("--ub", type=torques, metavar="NM[,...]",
                    help="upper drive torque limits, N m (replaces the scenario's ub)")
    pl.add_argument("--reserve", type=reserve, metavar="R",
                    help="fraction of every drive box kept free for feedback, or 'auto': the "
                         "smallest with which the closed-loop IDC and SMC runs with "
                         "antibacklash keep signs and limits (for the smooth time-optimal law; "
                         "default: the scenario's plan.reserve, else 0.05)")
    pl.add_argument("--rate", type=_positive, metavar="NMS",
                    help="torque-rate bound of the smooth time-optimal law, N m/s (default: "
                         "the scenario's plan.rate, else every drive's box in 5 control "
                         "periods)")
    pl.add_argument("--unload-rate", type=_positive, metavar="NMS",
                    help="bound on a drive's rate toward its sign bound, N m/s (default: the "
                         "scenario's plan.unload_rate, else the rate that keeps the gear "
                         "engaged, at most the continuity method's)")
    pl.add_argument("--jerk", type=_positive, metavar="MS3",
                    help="path-jerk bound of the smooth time-optimal law, m/s^3 (default: the "
                         "scenario's plan.jerk, else none)")
    pl.add_argument("--plant", choices=("backlash",),
                    help="also check the smooth law on the backlash plant (gap crossings per "
                         "drive); a scenario on a backlash plant is checked anyway")
    pl.add_argument("--play", type=plays, metavar="ARCMIN,...",
                    help="gear plays of the backlash check, arcmin (default: the plant's)")
    pl.add_argument("--no-smooth", dest="smooth", action="store_false",
                    help="skip the smooth time-optimal law and its checks")
    conventions.add_format_option(pl)

    add_workspace_command(sub)

    sweep = sub.add_parser("sweep", help="run a parameter sweep on Dask (results.csv, figure)")
    sweep.add_argument("sweep", help="sweep TOML file (base scenario + [grid] / [random])")
    sweep.add_argument("--out", default="out/sweep", help="output folder (default: %(default)s)")
    sweep.add_argument("--scheduler", metavar="ADDRESS",
                       help="address of a running Dask scheduler, tls://HOST:PORT (or tcp:// on "
                            "a trusted network: it runs what any client sends; default: a local "
                            "cluster on loopback)")
    sweep.add_argument("--workers", type=int, metavar="N",
                       help="worker processes of the local cluster (default: one per CPU core)")
    sweep.add_argument("--resume", action="store_true",
                       help="continue the sweep in --out, skipping the runs already recorded "
                            "(refused when the recorded sweep differs)")
    sweep.add_argument("--set-aside", action="store_true",
                       help="with --resume: when the recorded sweep differs, move its rows to "
                            "results.before-<time>.csv and start afresh")
    sweep.add_argument("--dashboard", nargs="?", const=DASHBOARD, metavar="ADDRESS",
                       help="serve the local cluster's Dask dashboard (alone: %(const)s, this "
                            "machine only; default: no dashboard)")
    sweep.add_argument("--tls-ca", metavar="FILE",
                       help="a tls:// scheduler: the CA certificate that signed its certificate "
                            "(default: distributed.comm.tls.ca-file of Dask's configuration)")
    sweep.add_argument("--tls-cert", metavar="FILE",
                       help="a tls:// scheduler: this client's certificate (default: "
                            "distributed.comm.tls.client.cert)")
    sweep.add_argument("--tls-key", metavar="FILE",
                       help="a tls:// scheduler: this client's key (default: "
                            "distributed.comm.tls.client.key)")
    sweep.set_defaults(handler=_cmd_sweep)

    report = sub.add_parser("report", help="write a self-contained HTML report of an output folder")
    report.add_argument("folder", help="output folder of run, backlash or sweep")
    report.add_argument("--out", help="HTML file (default: FOLDER/report.html)")
    report.set_defaults(handler=_cmd_report)

    anim = _scenario_command(sub, "animate", "animate the robot along the path (GIF or MP4)",
                             "scenario TOML file (default: the paper's experiment)",
                             "out/animation.gif", _cmd_animate,
                             out_help="animation file, .gif or .mp4 (default: %(default)s)")
    anim.add_argument("--run", type=int, metavar="K",
                      help="number of the scenario's run to animate, from 1 as in the "
                           "progress lines and runs/ folders (default: the first with "
                           "antibacklash)")
    anim.add_argument("--fps", type=float, default=25.0,
                      help="frames per second of real time (default: %(default)s)")
    anim.add_argument("--zero-band", type=float, default=0.1, metavar="NM",
                      help="torques within +-NM N m are drawn grey (default: %(default)s)")
    anim.add_argument("--result", metavar="DIR",
                      help="draw a saved run (a folder with result.npz, e.g. out/run/runs/"
                           "02_idc_optimal) instead of simulating a scenario")
    from .design import add_design_command

    add_design_command(sub, _cmd_design)
    conventions.add_level_options_to_commands(parser)
    return parser


def _help_of(parser: argparse.ArgumentParser):
    """The handler of a command given without its subcommand: its help on stderr, exit 2."""
    def handler(args) -> int:
        choices = next((a.choices for a in parser._actions
                        if isinstance(a, argparse._SubParsersAction)), {})
        print(parser.format_help(), file=sys.stderr)
        name = parser.prog.partition(" ")[2]
        what = f"{name}: give a subcommand" if name else "give a command"
        return _fail(f"{what} ({', '.join(choices)}); --help says more")
    return handler


def _play_or_default(text: str):
    return text if text == "default" else plays(text)


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``antibacklash`` (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code (:data:`EXIT_CODES`): 0 ok, 1 partial, 2 bad input, 130/143 interrupted.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed the usage error (or --help)
        return exc.code if isinstance(exc.code, int) else EXIT_USAGE
    before = held()
    try:
        with conventions.logging_to_stderr(args, argv):
            return int(args.handler(args) or 0)
    except OutputError as exc:  # disk full, read-only: the file and the cause
        hint = "; continue with --resume" if exc.resumable else ""
        return _fail(f"{exc}{hint}", exit_code(exc))
    except SweepError as exc:  # the library says "resume"; the command line's flag is --resume
        hint = "; continue with --resume" if exc.resumable else ""
        text = str(exc)
        for word, flag in _SWEEP_FLAGS:  # the library's keyword, the command line's option
            text = text.replace(word, flag)
        return _fail(f"{text}{hint}", EXIT_INTERRUPTED if exc.interrupted else exit_code(exc))
    except AntibacklashError as exc:
        return _fail(str(exc), exit_code(exc))
    except FileNotFoundError as exc:
        return _fail(f"{exc.filename}: no such file")
    except OSError as exc:  # a write outside the folder writers: one line, never a traceback
        if exc.errno not in RESOURCE_ERRNOS:
            raise
        return _fail(f"{exc.filename or 'an output file'}: cannot be written ({reason(exc)})",
                     EXIT_PARTIAL)
    except KeyboardInterrupt as exc:  # RunsInterrupted too: the finished runs are written
        terminated = getattr(exc, "signum", None) == signal.SIGTERM
        print(f"antibacklash: {'terminated' if terminated else 'interrupted'}; what finished is "
              "written and marked", file=sys.stderr)
        return EXIT_TERMINATED if terminated else EXIT_INTERRUPTED
    finally:
        release_all(keep=before)  # the locks this command took (its process's end would too)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
