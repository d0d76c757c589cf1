"""``antibacklash design-workspace [OPTIONS.toml] [--out DIR] [--seed N] [--maxiter N] ...``.

Searches the symmetric n-RRR designs of the options' ``[space]`` for the largest backlash-free
area at the ``[objective]``'s acceleration (:func:`~antibacklash.studies.design.design_study`,
differential evolution), and writes ``design.json``, ``best_robot.toml``, ``summary.md``,
``pareto.png`` and ``design_maps.png`` (:func:`~antibacklash.reporting.design_writer.
write_design_folder`). The options file is ``examples/design_workspace.toml``'s schema; the
flags replace its values.
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import sys

__all__ = ["add_design_command", "run_design_command"]

logger = logging.getLogger("antibacklash")


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}")
    return value


def _accel(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected an acceleration > 0 (m/s^2), got {text!r}")
    return value


def add_design_command(sub, handler) -> argparse.ArgumentParser:
    """Add the ``design-workspace`` subcommand to ``sub`` (the parser's subcommands).

    Parameters
    ----------
    sub : argparse._SubParsersAction
    handler : callable
        The command's handler (``args -> exit code``).

    Returns
    -------
    argparse.ArgumentParser
    """
    from . import conventions

    cmd = sub.add_parser("design-workspace",
                         help="search robot geometries for a larger backlash-free workspace "
                              "(design.json, best_robot.toml, Pareto figure)")
    cmd.add_argument("options", nargs="?",
                     help="options TOML file ([objective], [space], [search]; e.g. "
                          "examples/design_workspace.toml; default: the built-in options)")
    cmd.add_argument("--out", default="out/design-workspace",
                     help="output folder (default: %(default)s)")
    cmd.add_argument("--accel", type=_accel, metavar="MS2",
                     help="required acceleration of the box |x''|, |y''| <= A, m/s^2 "
                          "(replaces objective.accel)")
    cmd.add_argument("--seed", type=_seed, help="seed of the search (replaces search.seed)")
    cmd.add_argument("--maxiter", type=_count, metavar="N",
                     help="generations of differential evolution (replaces search.maxiter)")
    cmd.add_argument("--popsize", type=_count, metavar="N",
                     help="population per searched variable (replaces search.popsize)")
    cmd.add_argument("--workers", type=_count, metavar="N",
                     help="processes evaluating a generation (replaces search.workers)")
    conventions.add_format_option(cmd)
    cmd.set_defaults(handler=handler)
    return cmd


def run_design_command(args) -> int:
    """Run the ``design-workspace`` subcommand.

    Parameters
    ----------
    args : argparse.Namespace
        ``options`` (TOML file or None), ``out``, ``accel``, ``seed``, ``maxiter``,
        ``popsize``, ``workers``, ``format``.

    Returns
    -------
    int
        0 on success; a bad options file raises a
        :class:`~antibacklash.errors.ConfigError` (one line, exit code 2).
    """
    from .. import files
    from .. import schema as sch
    from ..errors import ConfigError
    from ..reporting.design_writer import write_design_folder
    from ..studies.design import design_study, read_design_options
    from .main import output_folder

    doc = sch.read_toml(args.options, ConfigError) if args.options else {}
    space, objective, search = read_design_options(doc, source=args.options)
    if args.accel is not None:
        objective = dataclasses.replace(objective, accel=args.accel)
    flags = {k: getattr(args, k) for k in ("seed", "maxiter", "popsize", "workers")
             if getattr(args, k) is not None}
    search = dataclasses.replace(search, **flags)
    output_folder(args.out)
    variables = ", ".join(space.names()) or "nothing"
    logger.info(f"design-workspace: differential evolution over {variables}, "
                f"{search.maxiter} generations, population {search.popsize} per variable")

    def progress(evaluations: int, best: float) -> None:
        logger.info(f"  {evaluations} evaluations, best backlash-free area {best:.4f} m^2")

    study = design_study(space, objective, search, progress=progress)
    inputs = {"options": args.options}
    if args.options:
        inputs["options_sha256"] = files.sha256(args.options)
    write_design_folder(study, args.out, formats=args.format, inputs=inputs)
    print(open(f"{args.out}/summary.md").read(), end="")
    print(f"wrote {args.out}/design.json, best_robot.toml, summary.md, pareto.png, "
          "design_maps.png", file=sys.stderr)
    return 0
