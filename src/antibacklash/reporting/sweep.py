# shim: moves into the deprecation table
"""The sweep figure moved to :mod:`.sweep_writer` (re-exported here)."""

from .sweep_writer import FIGURE_NAME, MAX_PANELS, key_label, metric_values, sweep_figure, write_sweep_figure

__all__ = ["FIGURE_NAME", "MAX_PANELS", "key_label", "metric_values", "sweep_figure",
           "write_sweep_figure"]
