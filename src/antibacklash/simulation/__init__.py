"""The closed loop and its result (docs/design.md, section 8).

:func:`simulate` runs a controller against a plant along a reference and returns a
:class:`Result` (arrays over time, :meth:`Result.metrics`, :meth:`Result.save` /
:meth:`Result.load`, :meth:`Result.to_dataframe`, :meth:`Result.plot`); the figures of merit of a
run are documented in :data:`METRICS` (:mod:`.metrics`), the axes-level drawings in :mod:`.plot`.
"""

from .loop import DIVERGENCE_LIMIT, ON_FAILURE, simulate
from .metrics import METRICS, PLANT_METRICS, min_margin, run_metrics, sign_changes
from .result import NOT_COMPARED, Result, jsonable, same_data

__all__ = ["DIVERGENCE_LIMIT", "METRICS", "NOT_COMPARED", "ON_FAILURE", "PLANT_METRICS", "Result",
           "jsonable", "min_margin", "run_metrics", "same_data", "sign_changes", "simulate"]
