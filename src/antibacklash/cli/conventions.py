"""What every ``antibacklash`` command shares: ``--version``, ``-v`` / ``-q`` (the level of the
library's :mod:`logging` output, written to stderr), ``--format`` (the figures' file types) and
the recorded command line (:func:`antibacklash.provenance.set_command`).

The library reports through the ``antibacklash`` logger and never configures logging itself; a
command attaches one stderr handler for its duration (:func:`logging_to_stderr`), with progress
bars and log lines kept apart (:func:`tqdm.contrib.logging.logging_redirect_tqdm`).
"""

from __future__ import annotations

import argparse
import logging
import sys
from contextlib import contextmanager

from ..provenance import __version__, set_command

#: The figures' file types ``--format`` accepts.
FORMATS = ("png", "pdf", "svg")


def add_global_options(parser: argparse.ArgumentParser) -> None:
    """``--version``, ``-v/--verbose`` and ``-q/--quiet`` on the top-level parser."""
    parser.add_argument("--version", action="version", version=f"antibacklash {__version__}")
    level = parser.add_mutually_exclusive_group()
    level.add_argument("-v", "--verbose", action="count", default=0,
                       help="more output: the library's debug messages")
    level.add_argument("-q", "--quiet", action="store_true",
                       help="only warnings and errors on stderr (no progress lines)")


def add_level_options_to_commands(parser: argparse.ArgumentParser) -> None:
    """``-v`` / ``-q`` after a command too (``antibacklash run -q``), on every subcommand.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The top-level parser, its subcommands added (nested ones are reached too).
    """
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for cmd in dict.fromkeys(action.choices.values()):
                group = cmd.add_mutually_exclusive_group()
                # SUPPRESS: a subcommand's default never overrides the flag given before it
                group.add_argument("-v", "--verbose", action="count", default=argparse.SUPPRESS,
                                   help="more output: the library's debug messages")
                group.add_argument("-q", "--quiet", action="store_true",
                                   default=argparse.SUPPRESS,
                                   help="only warnings and errors on stderr")
                add_level_options_to_commands(cmd)


def formats(text: str) -> tuple[str, ...]:
    """``--format png,pdf``: figure file types (argparse type; a bad list is a usage error)."""
    chosen = tuple(dict.fromkeys(f.strip().lower().lstrip(".") for f in text.split(",")
                                 if f.strip()))
    bad = [f for f in chosen if f not in FORMATS]
    if not chosen or bad:
        raise argparse.ArgumentTypeError(f"expected a comma-separated list of {', '.join(FORMATS)}"
                                         f", got {text!r}")
    return chosen


def add_format_option(cmd: argparse.ArgumentParser) -> None:
    """``--format LIST`` on a command that writes figures."""
    cmd.add_argument("--format", type=formats, default=("png",), metavar="png,pdf,svg",
                     help="file types of the figures, comma-separated (default: png)")


def level(args) -> int:
    """The logging level of ``-v`` / ``-q`` (INFO by default)."""
    if getattr(args, "quiet", False):
        return logging.WARNING
    return logging.DEBUG if getattr(args, "verbose", 0) else logging.INFO


@contextmanager
def logging_to_stderr(args, argv: list[str] | None):
    """For one command: the ``antibacklash`` logger at the level of ``-v`` / ``-q``, written
    to stderr as plain lines (through tqdm while a bar is shown); the command line recorded for
    the outputs' provenance. Both are undone on leaving."""
    from tqdm.contrib.logging import logging_redirect_tqdm

    log = logging.getLogger("antibacklash")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(message)s"))
    old_level, old_propagate = log.level, log.propagate
    log.addHandler(handler)
    log.setLevel(level(args))
    log.propagate = False
    set_command(["antibacklash", *(sys.argv[1:] if argv is None else argv)])
    try:
        with logging_redirect_tqdm(loggers=[log]):
            yield log
    finally:
        log.removeHandler(handler)
        log.setLevel(old_level)
        log.propagate = old_propagate
        set_command(None)
