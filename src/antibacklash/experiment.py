"""Deprecated: the paper's experiment moved to :mod:`antibacklash.studies.paper` (its output
folder to :func:`antibacklash.reporting.run_experiment`); re-exported here."""

import warnings

from .errors import RunsInterrupted
from .reporting.experiment_writer import FIGURE_OF, run_experiment, summary_markdown
from .reporting.experiment_writer import write_experiment as write_outputs
from .studies.paper import claims, pick, run_all, summary

warnings.warn("antibacklash.experiment is deprecated; import from antibacklash.studies.paper and "
              "antibacklash.reporting", DeprecationWarning, stacklevel=2)

__all__ = ["FIGURE_OF", "RunsInterrupted", "claims", "pick", "run_all", "run_experiment",
           "summary", "summary_markdown", "write_outputs"]
