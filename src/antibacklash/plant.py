"""Deprecated: the plants moved to :mod:`antibacklash.plants` (this name re-exports them)."""

import warnings

from .plants import PLANTS, MixedPlant, Plant, RigidPlant

warnings.warn("antibacklash.plant is deprecated; import from antibacklash.plants",
              DeprecationWarning, stacklevel=2)

__all__ = ["PLANTS", "MixedPlant", "Plant", "RigidPlant"]
