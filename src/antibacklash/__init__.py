"""antibacklash: redundantly actuated planar parallel robots and the antibacklash task.

The packages follow the data (docs/design.md, section 1): :mod:`.robot` (parameters,
kinematics, dynamics) -> :mod:`.trajectory` (paths, time laws, references) -> :mod:`.allocation`
(decomposition, the antibacklash rule) -> :mod:`.control` (IDC, SMC, GPC) and :mod:`.plants`
(rigid, mixed, backlash) -> :mod:`.simulation` (the closed loop, Result, metrics) ->
:mod:`.scenario` (files -> objects) -> :mod:`.studies` (the paper's experiment, the backlash
study, sweeps) -> :mod:`.reporting` (figures, summaries, HTML report, animation) -> :mod:`.cli`.
A package never imports one to its right. SI units throughout.

Old names of earlier versions (``antibacklash.plant``, ``antibacklash.sweep``, ...) still work
and warn: :mod:`.deprecations` holds their table, with the version that removes each.
"""

from . import deprecations
from .errors import (
    AnimationError,
    AntibacklashDeprecationWarning,
    AntibacklashError,
    ArgumentError,
    BoundsError,
    ConfigError,
    FolderBusyError,
    InfeasibleAllocationError,
    OutputError,
    PathConfigError,
    PlantError,
    ReportError,
    ResultFileError,
    RobotConfigError,
    RunsInterrupted,
    ScenarioError,
    SimulationDivergedError,
    SweepError,
    UnreachablePoseError,
)
from .provenance import __version__
from .robot import Robot

__all__ = [
    "AnimationError",
    "AntibacklashDeprecationWarning",
    "AntibacklashError",
    "ArgumentError",
    "BoundsError",
    "ConfigError",
    "FolderBusyError",
    "InfeasibleAllocationError",
    "OutputError",
    "PathConfigError",
    "PlantError",
    "ReportError",
    "ResultFileError",
    "Robot",
    "RobotConfigError",
    "RunsInterrupted",
    "ScenarioError",
    "SimulationDivergedError",
    "SweepError",
    "UnreachablePoseError",
    "__version__",
]

# The old module paths and names of DEPRECATED (antibacklash/deprecations.py), with a warning.
deprecations.install()
__getattr__ = deprecations.module_getattr(__name__)
