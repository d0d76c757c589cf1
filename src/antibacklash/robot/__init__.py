"""The n-RRR planar parallel robot: parameters, kinematics and dynamics (docs/design.md, section 3).

* :mod:`.interface`: :class:`ParallelRobot`, the interface every robot meets, with
  :class:`Coordinate`, :class:`Drive` and :data:`TASKS`;
* :mod:`.loading`: :func:`load_robot`, the robot of any robot file (native n-RRR or URDF);
* :mod:`.pinocchio`: :class:`PinocchioRobot`, any parallel robot from a URDF/MJCF tree with loop
  closures (the optional ``pinocchio`` extra);
* :mod:`.parameters`: the parameter schema, :func:`default_parameters`, TOML reading/writing and
  validation;
* :mod:`.model`: :class:`Robot`, the kinematics and the reduced model ``y'' = -f + B u``;
* :mod:`.mixed`: the mixed (dependent-coordinate) DAE, the independent cross-check;
* :mod:`.kernels`: the compiled per-leg loops of the reduced model that every controller and plant
  evaluates (public: the plants build their own kernels on them).
"""

from .interface import TASKS, Coordinate, Drive, ParallelRobot, robot_document
from .loading import load_robot
from .model import HOME, LegState, Robot
from .parameters import default_parameters
from .pinocchio import PinocchioRobot

__all__ = ["HOME", "TASKS", "Coordinate", "Drive", "LegState", "ParallelRobot", "PinocchioRobot",
           "Robot", "default_parameters", "load_robot", "robot_document"]
