"""Plants: what "reality" is in a simulation (docs/design.md, section 7).

* :class:`RigidPlant`: the reduced model y'' = -f + B u with compiled RK4 sub-steps (the default);
* :class:`MixedPlant`: the Lagrange equations of mixed type as an index-1 DAE with Baumgarte
  stabilisation and coordinate projection (an independent formulation for cross-checks);
* :class:`BacklashPlant`: a motor inertia and a gear with play per drive (Nordin, Galic & Gutman
  1997, or the dead-zone model), with event-located contact changes.

Every plant has the interface of :class:`Plant` (``reset``, ``step``, ``record``, ``metrics``)
and a settings dataclass ``Plant.Settings``; :data:`PLANTS` is the one registry by scenario name.
"""

from .base import Plant, PlantSettings
from .gear import BacklashPlant, BacklashSettings, backlash_metrics, contact_rate, play_key, play_unit
from .mixed import MixedPlant, MixedSettings
from .rigid import RigidPlant, RigidSettings

#: Every plant by its scenario name (``[plant] type``).
PLANTS: dict[str, type[Plant]] = {cls.name: cls for cls in (RigidPlant, MixedPlant, BacklashPlant)}

__all__ = ["BacklashPlant", "BacklashSettings", "MixedPlant", "MixedSettings", "PLANTS", "Plant",
           "PlantSettings", "RigidPlant", "RigidSettings", "backlash_metrics", "contact_rate",
           "play_key", "play_unit"]
