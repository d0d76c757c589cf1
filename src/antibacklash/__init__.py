"""antibacklash: redundantly actuated planar parallel robots and the antibacklash task.

The data flow follows the modules: :mod:`robot` (parameters, kinematics, dynamics) ->
:mod:`trajectory` (paths, time laws, references) -> :mod:`control` (IDC, SMC, GPC) using
:mod:`allocation` (decomposition and antibacklash) -> :mod:`plant` -> :mod:`simulation` ->
:mod:`analysis`. SI units throughout.
"""

from .errors import (
    AntibacklashError,
    ConfigError,
    InfeasibleAllocationError,
    PathConfigError,
    RobotConfigError,
    ScenarioError,
    SimulationDivergedError,
    UnreachablePoseError,
)
from .robot import Robot

__version__ = "0.1.0"

__all__ = [
    "AntibacklashError",
    "ConfigError",
    "InfeasibleAllocationError",
    "PathConfigError",
    "Robot",
    "RobotConfigError",
    "ScenarioError",
    "SimulationDivergedError",
    "UnreachablePoseError",
]
