# shim: moves into the deprecation table
"""The writer of the method comparison moved to :mod:`.methods_writer`, its checks to
:mod:`antibacklash.studies.methods` (re-exported here)."""

from ..studies.methods import NEW_METHODS, REFERENCE, _least_margin, _slope, checks
from .methods_writer import methods_markdown, run_method_comparison, write_method_comparison

__all__ = ["NEW_METHODS", "REFERENCE", "_least_margin", "_slope", "checks", "methods_markdown",
           "run_method_comparison", "write_method_comparison"]
