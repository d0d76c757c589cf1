"""Deprecated: the backlash plant moved to :mod:`antibacklash.plants.backlash` (re-exported here)."""

import warnings

from .plants.gear import *  # noqa: F403
from .plants.gear import __all__  # noqa: F401

warnings.warn("antibacklash.backlash is deprecated; import from antibacklash.plants",
              DeprecationWarning, stacklevel=2)
