"""Reporting: what a person reads of the runs (docs/design.md, section 10).

Figures of runs and studies (:mod:`.figures`), the Fig. 3 analogue of a reference
(:mod:`.trajectory`), the workspace (:mod:`.workspace`), the sweep figure (:mod:`.sweep`), the
output folders of the studies with their summaries (:mod:`.outputs`), the self-contained HTML
report of a folder (:mod:`.report`) and the animation (:mod:`.animation`). Everything here reads
results; nothing here changes a number.
"""

from .outputs import (
                      run_backlash_study,
                      run_experiment,
                      study_markdown,
                      summary_markdown,
                      write_experiment,
                      write_study,
)
from .sweep import sweep_figure, write_sweep_figure
from .trajectory import plot_reference, save_fig3

__all__ = ["plot_reference", "run_backlash_study", "run_experiment", "save_fig3",
           "study_markdown", "summary_markdown", "sweep_figure", "write_experiment",
           "write_study", "write_sweep_figure"]
