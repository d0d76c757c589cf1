"""Timing: which motions along a path are backlash-free within the motors' limits, and the
fastest (docs/design.md, section 12).

* :func:`feasible_forces`: the exact H-representation of the platform forces a sign-keeping
  distribution within the torque limits can produce at a pose (a zonotope);
* :func:`check_law`: a time law checked along its path (first infeasible point, margin, how much
  faster it could run);
* :func:`fastest_law`: the time-optimal backlash-free law (TOPP-RA through ``toppra``);
  :func:`fastest_smooth_law`: the fastest feasible jerk-limited law;
* :func:`smooth_optimal_law`: the fastest law with bounds on the drive torques' rates, their
  unloading rate and the path jerk (sequential convex programming, cvxpy with Clarabel);
  :func:`engaged_unload_rate`: the unloading rate that keeps a compliant gear engaged.
"""

from .check import LawCheck, check_law, max_speed
from .engagement import engaged_unload_rate
from .fastest import DEFAULT_GRID, fastest_law, fastest_smooth_law
from .forces import drive_boxes, feasible_forces, zonotope
from .smooth import SmoothReport, smooth_optimal_law, torque_rates

__all__ = ["DEFAULT_GRID", "LawCheck", "check_law", "drive_boxes", "fastest_law", "max_speed",
           "fastest_smooth_law", "feasible_forces", "zonotope", "SmoothReport",
           "engaged_unload_rate", "smooth_optimal_law", "torque_rates"]
