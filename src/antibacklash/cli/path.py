"""``antibacklash path [SCENARIO.toml] [--robot ROBOT.toml] [--out DIR]``.

Plans the scenario's path (default: the stadium with the trapezoidal law at 1 ms), checks that the
robot reaches every sample with transmission >= :data:`TRANSMISSION_MARGIN`, then writes
``fig3_trajectory.png`` (the Fig. 3 analogue), ``reference.csv`` (the samples) and
``scenario.toml`` (the scenario, complete) into the output folder. Nothing is written when the
path is invalid or leaves the workspace.
"""

from __future__ import annotations

import numpy as np

from ..reporting.trajectory import FIG3_NAME, save_fig3
from ..scenario import load_scenario

__all__ = ["run_path_command", "CSV_NAME", "TRANSMISSION_MARGIN"]

CSV_NAME = "reference.csv"
"""File name of the samples."""

TRANSMISSION_MARGIN = 0.05
"""Smallest admissible leg transmission |sin(theta - phi)| along the path."""


def run_path_command(args) -> int:
    """Run the ``path`` subcommand.

    Parameters
    ----------
    args : argparse.Namespace
        ``scenario`` (TOML file or None), ``robot`` (robot TOML file or None, default the
        built-in robot), ``out`` (output folder).

    Returns
    -------
    int
        0 on success. User errors raise :class:`~antibacklash.errors.AntibacklashError`
        subclasses (bad file: ``PathConfigError``/``ScenarioError``; unreachable sample:
        ``UnreachablePoseError``), which the command line prints as one line (exit code 2).
    """
    from .main import output_folder

    # The whole scenario is validated (unknown keys, controller tables), not only [path]/[law].
    sc = load_scenario(getattr(args, "scenario", None), robot_file=getattr(args, "robot", None))
    reference, robot = sc.reference, sc.robot
    trans = sc.check_reachable(margin=TRANSMISSION_MARGIN)
    out = output_folder(getattr(args, "out", None) or "out/path")
    png = save_fig3(reference, robot, out / FIG3_NAME)
    csv = reference.to_csv(out / CSV_NAME)
    scenario_file = out / "scenario.toml"  # the scenario planned, complete (robot inline)
    sc.to_toml(scenario_file)

    path = reference.path
    # reference_from_scenario samples a Path by a TimeLaw, so both are set.
    assert path is not None and reference.law is not None
    worst = np.unravel_index(np.argmin(trans), trans.shape)
    print(f"path: {len(path)} segments, length {path.length:.6g} m, stops {list(path.stops)}")
    print(f"law: {reference.law!r}; motion time {path.duration(reference.law):.6g} s, "
          f"{len(reference)} samples at {reference.period:g} s")
    print(f"peak path speed {np.max(reference.s_dot):.4g} m/s, peak |s''| "
          f"{np.max(np.abs(reference.s_ddot)):.4g} m/s^2")
    print(f"smallest transmission {trans[worst]:.3f} (leg {worst[1] + 1}, t = "
          f"{reference.t[worst[0]]:.4f} s), margin {TRANSMISSION_MARGIN:g}")
    print(f"wrote {png}")
    print(f"wrote {csv}")
    print(f"wrote {scenario_file}")
    return 0
