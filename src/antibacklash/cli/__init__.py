"""The ``antibacklash`` command line (:func:`main`); one module per command where it has its own
logic (:mod:`.path`)."""

from .main import EXIT_CODES, build_parser, exit_code, main

__all__ = ["EXIT_CODES", "build_parser", "exit_code", "main"]
