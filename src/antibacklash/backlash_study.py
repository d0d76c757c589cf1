"""Deprecated: the backlash study moved to :mod:`antibacklash.studies.backlash` (its output
folder to :func:`antibacklash.reporting.run_backlash_study`); re-exported here."""

import warnings

from .reporting.backlash_writer import study_markdown, write_study
from .studies.backlash_study import (
                               DEFAULT_PLAYS,
                               SETTLE,
                               STUDY_RUNS,
                               UNLOAD_RATE,
                               run_label,
                               run_study,
                               study_scenario,
                               study_summary,
)

warnings.warn("antibacklash.backlash_study is deprecated; import from antibacklash.studies.backlash",
              DeprecationWarning, stacklevel=2)

__all__ = ["DEFAULT_PLAYS", "SETTLE", "STUDY_RUNS", "UNLOAD_RATE", "run_label", "run_study",
           "study_markdown", "study_scenario", "study_summary", "write_study"]
