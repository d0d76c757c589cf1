"""The n-RRR planar parallel robot: parameters, kinematics and dynamics (docs/design.md, section 3).

:class:`Robot` (module :mod:`.model`) holds the parameters and evaluates the kinematics and both
forms of the dynamics; :mod:`._kernels` holds the compiled per-leg loops of the reduced model that
every controller and plant evaluates.
"""

from .model import HOME, LegState, Robot, default_parameters

__all__ = ["HOME", "LegState", "Robot", "default_parameters"]
