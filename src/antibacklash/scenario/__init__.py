"""Scenario files -> objects: robot, reference, controllers, plant and options in one validated
TOML document (docs/design.md, section 9). The schema is in :mod:`.scenario`."""

from .scenario import (
                       PAPER_RUNS,
                       TOP_KEYS,
                       Scenario,
                       load_scenario,
                       robot_from_scenario,
                       scenario_from_dict,
)

__all__ = ["PAPER_RUNS", "TOP_KEYS", "Scenario", "load_scenario", "robot_from_scenario",
           "scenario_from_dict"]
