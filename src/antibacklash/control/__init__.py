"""Path controllers (docs/design.md, section 6): IDC, SMC and GPC, each with an antibacklash method.

>>> from antibacklash import Robot
>>> from antibacklash.control import IDC
>>> controller = IDC(Robot.default(), antibacklash="optimal", rl=[-1, 1, -1, 1])
"""

from .base import Controller, default_rl
from .gpc import GPC
from .idc import IDC
from .smc import SMC

#: Controllers by the names used in scenario files and summaries.
CONTROLLERS: dict[str, type[Controller]] = {"idc": IDC, "smc": SMC, "gpc": GPC}

__all__ = ["CONTROLLERS", "Controller", "GPC", "IDC", "SMC", "default_rl"]
