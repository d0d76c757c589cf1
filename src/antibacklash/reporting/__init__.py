"""Reporting: what a person reads of the studies (docs/design.md, section 10).

Each study of :mod:`antibacklash.studies` returns its result (runs, summary, checks); a writer
here writes its folder: the experiment (:mod:`.experiment_writer`), the backlash study
(:mod:`.backlash_writer`), the method comparison (:mod:`.methods_writer`), the plan
(:mod:`.plan_writer`), the backlash-free workspace (:mod:`.workspace_writer`), the design
study (:mod:`.design_writer`) and the sweep figure (:mod:`.sweep_writer`), with what they share
(:mod:`.writing`, :mod:`.folder`). Figures of runs and studies (:mod:`.figures`), the Fig. 3
analogue of a reference (:mod:`.trajectory`), the workspace (:mod:`.workspace`), the
self-contained HTML report of a folder (:mod:`.report`) and the animation (:mod:`.animation`).
Everything here reads results; nothing here computes or changes a number.
"""

from .backlash_writer import run_backlash_study, study_markdown, write_study, write_study_folder
from .experiment_writer import (
    run_experiment,
    summary_markdown,
    write_experiment,
    write_experiment_folder,
)
from .methods_writer import run_method_comparison, write_comparison, write_method_comparison
from .plan_writer import write_plan, write_plan_folder
from .sweep_writer import sweep_figure, write_sweep_figure
from .trajectory import plot_reference, save_fig3
from .writing import write_then_reraise

__all__ = ["plot_reference", "run_backlash_study", "run_experiment", "run_method_comparison",
           "save_fig3", "study_markdown", "summary_markdown", "sweep_figure", "write_comparison",
           "write_experiment", "write_experiment_folder", "write_method_comparison",
           "write_plan", "write_plan_folder", "write_study", "write_study_folder",
           "write_sweep_figure", "write_then_reraise"]
