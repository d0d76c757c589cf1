"""Deprecated: sweeps moved to :mod:`antibacklash.studies.sweep` (re-exported here; the sweep
figure is :func:`antibacklash.reporting.sweep_figure`)."""

import warnings

from ..reporting.sweep_writer import sweep_figure
from ..studies.sweep import *  # noqa: F403
from ..studies.sweep import __all__ as _names

warnings.warn("antibacklash.sweep is deprecated; import from antibacklash.studies.sweep",
              DeprecationWarning, stacklevel=2)

__all__ = [*_names, "sweep_figure"]
