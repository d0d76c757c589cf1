# shim: moves into the deprecation table
"""The writers of the experiment, the backlash study and the plan moved to
:mod:`.experiment_writer`, :mod:`.backlash_writer` and :mod:`.plan_writer` (re-exported here)."""

from .backlash_writer import run_backlash_study, study_markdown, write_study
from .experiment_writer import FIGURE_OF, run_experiment, summary_markdown, write_experiment
from .plan_writer import write_plan
from .writing import FORMATS, SCENARIO_NAME, logger, run_folder_name

__all__ = ["FIGURE_OF", "FORMATS", "SCENARIO_NAME", "logger", "run_backlash_study",
           "run_experiment", "run_folder_name", "study_markdown", "summary_markdown",
           "write_experiment", "write_plan", "write_study"]
