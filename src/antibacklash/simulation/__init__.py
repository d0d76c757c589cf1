"""The closed loop and its result (docs/design.md, section 8).

:func:`simulate` runs a controller against a plant along a reference and returns a
:class:`Result` (arrays over time, :meth:`Result.metrics`, :meth:`Result.save`); the figures of
merit of a run are in :mod:`.metrics`.
"""

from .loop import DIVERGENCE_LIMIT, ON_FAILURE, simulate
from .metrics import min_margin, run_metrics, sign_changes
from .result import Result, jsonable

__all__ = ["DIVERGENCE_LIMIT", "ON_FAILURE", "Result", "jsonable", "min_margin", "run_metrics",
           "sign_changes", "simulate"]
