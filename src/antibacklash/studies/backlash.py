# shim: moves into the deprecation table
"""The backlash study moved to :mod:`antibacklash.studies.backlash_study` (re-exported here)."""

from .backlash_study import (  # noqa: F401
    _GPC,
    _SMC,
    DEFAULT_PLAYS,
    SETTLE,
    STUDY_RUNS,
    UNLOAD_RATE,
    at_play,
    run_label,
    run_study,
    study_scenario,
    study_summary,
)
