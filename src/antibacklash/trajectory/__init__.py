"""Path planning (docs/design.md, section 5): segments, orientation, time laws and sampled references.

A :class:`Path` of :class:`Line` and :class:`Arc` segments with an orientation law psi(s) (in space
:class:`Line`, :class:`Arc3` and :class:`Helix` with a :class:`SpatialOrientation`; the SO(3)
functions in :mod:`antibacklash.trajectory.rotation`), run by a
time law (:func:`trapezoidal` or the jerk-limited :func:`smooth`) and sampled at a constant period
into a :class:`Reference` with exact velocities and accelerations::

    from antibacklash.trajectory import Path, trapezoidal
    ref = Path.stadium().sample(trapezoidal(0.5, 5.0), period=1e-3)
    ref.check_reachable(robot, margin=0.05)

Scenario tables are read by :func:`path_from_dict`, :func:`law_from_dict` and
:func:`reference_from_scenario`; :func:`antibacklash.reporting.plot_reference` draws the Fig. 3
analogue.
"""

from .config import law_from_dict, path_from_dict, reference_from_scenario, segment_from_dict
from .laws import Profile, Smooth, Tabulated, TimeLaw, Trapezoidal, smooth, trapezoidal
from .orientation import Orientation, SpatialOrientation
from .path import (
    POSITION_TOLERANCE,
    PSI_SLOPE_TOLERANCE,
    TANGENT_TOLERANCE,
    Path,
    Schedule,
    default_reference,
)
from .reference import Reference, rows_for_task, transmission_table
from .rotation import log_error, rotation_matrix, rpy_from_matrix, slerp
from .segments import Arc, Arc3, Helix, Line, Segment

__all__ = [
    "Arc",
    "Arc3",
    "Helix",
    "Line",
    "Orientation",
    "POSITION_TOLERANCE",
    "PSI_SLOPE_TOLERANCE",
    "Path",
    "Profile",
    "Reference",
    "Schedule",
    "Segment",
    "SpatialOrientation",
    "Smooth",
    "Tabulated",
    "TANGENT_TOLERANCE",
    "TimeLaw",
    "Trapezoidal",
    "default_reference",
    "law_from_dict",
    "log_error",
    "path_from_dict",
    "reference_from_scenario",
    "rotation_matrix",
    "rows_for_task",
    "rpy_from_matrix",
    "segment_from_dict",
    "slerp",
    "smooth",
    "trapezoidal",
    "transmission_table",
]

