"""Figures of merit of a closed-loop run (the fields of the experiment's summary.json).

Tracking error in mm and mrad; energies as integrals over the run (rectangle rule at the control
period, torques being held constant over each period):

* ``energy_u2`` = integral of u . u dt (N^2 m^2 s), the paper's "drive energy" measure;
* ``energy_mech`` = integral of |u . phi'| dt (J), the mechanical work through the drives.
"""

from __future__ import annotations

import numpy as np

from ..allocation import boxes, rule
from ..robot import TASKS
from ..trajectory.rotation import log_error, orientation_columns

METRICS: dict[str, tuple[str, str]] = {
    "controller": ("", "control law: idc, smc or gpc"),
    "antibacklash": ("", "antibacklash method of the run (none: unconstrained)"),
    "plant": ("", "plant type: rigid, mixed or backlash"),
    "partial": ("", "True when the run stopped early"),
    "duration_s": ("s", "simulated time, steps x period"),
    "steps": ("", "control periods simulated"),
    "max_error_xy_mm": ("mm", "max over time of the position error |e_xy| = |(x, y) - (x_d, y_d)|"),
    "rms_error_xy_mm": ("mm", "root mean square of |e_xy| over time"),
    "max_error_psi_mrad": ("mrad", "max over time of |psi - psi_d| (of the angle coordinates "
                           "for another task, the SO(3) error |log(R_d^T R)| for a spatial "
                           "one; 0 without one)"),
    "energy_u2": ("N^2 m^2 s", "drive energy measure, integral of u . u dt"),
    "energy_mech": ("J", "mechanical work through the drives, integral of |u . phi'| dt"),
    "sign_changes": ("", "per drive: sign changes of the torque u_i (exact zeros skipped)"),
    "min_margin_nm": ("N m", "min over time and drives with a requirement of s_i u_i - r_i "
                      "(None without a requirement); >= 0: every sign kept with its margin"),
    "infeasible_steps": ("", "control periods whose allocation missed the requirement or limits"),
    "peak_torque_nm": ("N m", "per drive: max over time of |u_i|"),
    "step_time_us_median": ("us", "median compute time of one control step"),
}
"""The figures of merit of a run (:func:`run_metrics`): name -> (unit, meaning). A robot whose
task is not the planar (x, y, psi) adds those of :data:`TASK_METRICS`. Per-drive values
are lists in drive order (drive 1 first). A plant adds its own (``Plant.metrics``, e.g. the
backlash plant's ``gap_crossings``), listed in :data:`PLANT_METRICS`."""

TASK_METRICS: dict[str, tuple[str, str]] = {
    "max_error_position_mm": ("mm", "max over time of the norm of the error of the position "
                              "coordinates"),
    "rms_error_position_mm": ("mm", "root mean square over time of that norm"),
    "max_error_angle_mrad": ("mrad", "max over time and angle coordinates of |e| (0 without one); "
                             "for a spatial task (rx, ry, rz) the orientation error "
                             "|log(R_d^T R)|, the angle between the desired and the actual "
                             "orientation"),
    "rms_error_angle_mrad": ("mrad", "root mean square over time of that angle error"),
}
"""The generic tracking errors of a run on a robot whose task is not the planar (x, y, psi),
over the position and the angle coordinates of its task (``robot.task``). The orientation of a
spatial task is measured on SO(3), not by its angles' differences:
``|log(R_d^T R)|`` (:func:`antibacklash.trajectory.rotation.log_error`)."""

PLANT_METRICS: dict[str, tuple[str, str]] = {
    "gap_crossings": ("", "per drive: flank-to-flank crossings of the gear play"),
    "contact_loss_fraction": ("", "per drive: fraction of the time with the teeth apart"),
}
"""The backlash plant's figures of merit of a run
(:func:`antibacklash.plants.gear.backlash_metrics`): name -> (unit, meaning)."""


def sign_changes(u: np.ndarray) -> list[int]:
    """Per drive, how often the torque changes sign (exact zeros are skipped).

    Parameters
    ----------
    u : array_like, shape (N, n)
        Drive torques over time, N m.

    Returns
    -------
    list of int
        Sign changes of each drive, drive 1 first.
    """
    counts = []
    for col in np.asarray(u).T:
        s = np.sign(col)
        s = s[s != 0]
        counts.append(int(np.count_nonzero(s[1:] != s[:-1])))
    return counts


def min_margin(u: np.ndarray, rl: np.ndarray) -> float | None:
    """min over samples and drives with a requirement of s_i u_i - r_i (N m); None if none.

    ``s_i u_i - r_i`` is the slack of ``u_i`` in the box of its requirement (:mod:`allocation.rule`).

    Rounded to 1e-9 N m: a torque placed exactly on its bound reads 0, not -1e-16.

    Parameters
    ----------
    u : array_like, shape (N, n)
        Drive torques over time, N m.
    rl : array_like, shape (n,)
        The requirement rl_i = s_i r_i, N m (0: no requirement on that drive).

    Returns
    -------
    float or None
        The smallest slack, N m; None without a requirement or samples.
    """
    rl = np.asarray(rl, dtype=float)
    req = rl != 0
    if not req.any() or len(u) == 0:
        return None
    lo, hi = boxes(rl, None, None, rl.shape[0])  # the requirement's own box per drive
    u = np.ascontiguousarray(u, dtype=float)
    margin = min(float(rule.slack(row, lo, hi)[req].min()) for row in u)
    return round(margin, 9) + 0.0


def _nothing_to_meet(info: dict) -> bool:
    """A run without antibacklash and without finite torque limits has no requirement to miss:
    its ``infeasible_steps`` does not apply (None, printed ``-``). A result saved before
    ``limited`` was recorded keeps its count."""
    return info.get("antibacklash") == "none" and info.get("limited") is False


def run_metrics(result) -> dict:
    """All metrics of a run as plain Python types, the keys of :data:`METRICS`.

    Parameters
    ----------
    result : Result
        A closed-loop run (:func:`~antibacklash.simulation.simulate`).

    Returns
    -------
    dict
        Metric name -> value, in the units of :data:`METRICS`.
    """
    e = result.error
    dt = result.period
    task = getattr(result, "task", TASKS["planar"])
    names = [c.name for c in task]
    xy = [names.index("x"), names.index("y")] if "x" in names and "y" in names else \
        [j for j, c in enumerate(task) if c.kind == "position"][:2]
    angles = [j for j, c in enumerate(task) if c.kind == "angle"]
    exy = np.hypot(e[:, xy[0]], e[:, xy[1]]) if len(e) else np.zeros(1)
    rot = orientation_columns(task)
    turn = (np.linalg.norm(log_error(result.reference[:, rot], result.pose[:, rot]), axis=1)
            if rot is not None and len(e) else None)
    if turn is not None:
        angle = float(turn.max())
    else:
        angle = np.abs(e[:, angles]).max() if len(e) and angles else 0.0
    u = result.u
    out = {
        "controller": result.info.get("controller"),
        "antibacklash": result.info.get("antibacklash"),
        "plant": result.info.get("plant"),
        "partial": bool(result.partial),
        "duration_s": float(len(result.t) * dt),
        "steps": len(result.t),
        "max_error_xy_mm": float(exy.max() * 1e3),
        "rms_error_xy_mm": float(np.sqrt(np.mean(exy**2)) * 1e3),
        "max_error_psi_mrad": float(angle * 1e3),
        "energy_u2": float(np.sum(u * u) * dt),
        "energy_mech": float(np.sum(np.abs(np.einsum("ij,ij->i", u, result.drive_velocity))) * dt),
        "sign_changes": sign_changes(u),
        "min_margin_nm": min_margin(u, result.rl),
        "infeasible_steps": (None if _nothing_to_meet(result.info)
                             else int(np.count_nonzero(~result.feasible))),
        "peak_torque_nm": [float(v) for v in np.abs(u).max(axis=0)] if len(u) else [],
        "step_time_us_median": float(np.median(result.step_time) * 1e6) if len(u) else 0.0,
    }
    if tuple(task) != TASKS["planar"]:
        out.update(task_errors(e, task, turn))
    return out


def task_errors(error: np.ndarray, task, orientation=None) -> dict:
    """The generic tracking errors of :data:`TASK_METRICS` over the coordinates of ``task``.

    Parameters
    ----------
    error : numpy.ndarray, shape (N, m)
        Pose error over time, m and rad.
    task : sequence of Coordinate
        The task coordinates of its columns.
    orientation : numpy.ndarray, shape (N,), optional
        The orientation error ``|log(R_d^T R)|`` over time (rad), for a spatial task; it then
        stands for the angle columns.

    Returns
    -------
    dict
        ``max_error_position_mm``, ``rms_error_position_mm`` (norm over the position
        coordinates, mm), ``max_error_angle_mrad`` and ``rms_error_angle_mrad`` (max |e| over
        the angles, or the orientation error, mrad).
    """
    pos = [j for j, c in enumerate(task) if c.kind == "position"]
    ang = [j for j, c in enumerate(task) if c.kind == "angle"]
    e = np.asarray(error, dtype=float)
    ep = np.linalg.norm(e[:, pos], axis=1) if len(e) and pos else np.zeros(1)
    if orientation is not None:
        ea = np.asarray(orientation, dtype=float)
    else:
        ea = np.abs(e[:, ang]).max(axis=1) if len(e) and ang else np.zeros(1)
    ea = ea if ea.size else np.zeros(1)
    return {"max_error_position_mm": float(ep.max() * 1e3),
            "rms_error_position_mm": float(np.sqrt(np.mean(ep**2)) * 1e3),
            "max_error_angle_mrad": float(ea.max() * 1e3),
            "rms_error_angle_mrad": float(np.sqrt(np.mean(ea**2)) * 1e3)}
