"""Scenario files -> objects: robot, reference, controllers, plant and options in one validated
TOML document (docs/design.md, section 9). The schema is in :mod:`.scenario`."""

from .scenario import (
                       NON_REDUNDANT_RUNS,
                       PAPER_RUNS,
                       TOP_KEYS,
                       Scenario,
                       default_runs,
                       load_scenario,
                       robot_from_scenario,
                       scenario_from_dict,
)

__all__ = ["NON_REDUNDANT_RUNS", "PAPER_RUNS", "TOP_KEYS", "Scenario", "default_runs",
           "load_scenario", "robot_from_scenario", "scenario_from_dict"]
