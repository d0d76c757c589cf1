"""Scenario files -> objects: robot, reference, runs, plant and options in one validated TOML
document (docs/design.md, section 9). The schema is in :mod:`.scenario`; a run is a
:class:`RunSpec` (a controller class and its settings), the plant a :class:`PlantSpec` (a plant
class, its settings and the :class:`Mismatch`), both in :mod:`.specs`, as are the options of
``antibacklash plan`` (:class:`PlanOptions`, the ``[plan]`` table)."""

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
from .specs import Mismatch, PlanOptions, PlantSpec, RunSpec

__all__ = ["NON_REDUNDANT_RUNS", "PAPER_RUNS", "TOP_KEYS", "Mismatch", "PlanOptions", "PlantSpec",
           "RunSpec", "Scenario", "default_runs", "load_scenario", "robot_from_scenario",
           "scenario_from_dict"]
