# shim: moves into the deprecation table
"""The gear-backlash plant moved to :mod:`antibacklash.plants.gear` (its motor-side sensing to
:mod:`antibacklash.plants.sensing`); re-exported here under the old module name."""

from .gear import *  # noqa: F403
from .gear import MAX_EVENTS_PER_PERIOD, RIGID_MAX_STEP, __all__  # noqa: F401
from .sensing import COMPENSATIONS, SENSING  # noqa: F401
