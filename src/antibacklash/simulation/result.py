"""The result of a closed-loop run: arrays over time, metrics, files (docs/design.md, section 8)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .metrics import run_metrics


@dataclass
class Result:
    """One closed-loop run, arrays with time as the first axis (SI units).

    ``t`` (N,), ``pose``/``velocity`` (N, 3) of the plant, ``reference`` (N, 3) the desired pose,
    ``error`` = pose - reference, ``u`` (N, n) the applied torques, ``u_min_norm`` (N, n) the
    unconstrained torque of the same step (minimum norm for IDC/SMC, eq. (25) for GPC), ``y2``
    (N, r), ``feasible`` (N,), ``violation`` (N,) N m, ``drive_velocity`` (N, n) rad/s, ``step_time``
    (N,) s, the controller's compute time; ``plant_log`` per-step arrays recorded by the plant;
    ``partial`` is True when the run stopped early (``message`` says why); ``rl`` and ``info``
    describe the run;
    ``plant_metrics`` the plant's own figures of the run (:meth:`Plant.metrics`).
    """

    t: np.ndarray
    pose: np.ndarray
    velocity: np.ndarray
    reference: np.ndarray
    u: np.ndarray
    u_min_norm: np.ndarray
    y2: np.ndarray
    feasible: np.ndarray
    violation: np.ndarray
    drive_velocity: np.ndarray
    step_time: np.ndarray
    rl: np.ndarray
    period: float
    plant_log: dict = field(default_factory=dict)
    partial: bool = False
    message: str = ""
    info: dict = field(default_factory=dict)
    plant_metrics: dict = field(default_factory=dict)

    @property
    def error(self) -> np.ndarray:
        """Tracking error pose - reference, (N, 3), m and rad."""
        return self.pose - self.reference

    def __len__(self) -> int:
        return len(self.t)

    def metrics(self) -> dict:
        """The summary figures of a run (plain types; see the experiment's summary.json)."""
        out = run_metrics(self)
        out.update(self.plant_metrics)
        return out

    def save(self, directory) -> Path:
        """Write ``result.npz`` (all arrays), ``result.csv`` (one row per sample) and
        ``result.json`` (metrics, description, ``partial`` flag) into ``directory``."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        arrays = {k: getattr(self, k) for k in ("t", "pose", "velocity", "reference", "u",
                                                 "u_min_norm", "y2", "feasible", "violation",
                                                 "drive_velocity", "step_time", "rl")}
        arrays.update({f"plant_{k}": v for k, v in self.plant_log.items()})
        np.savez_compressed(d / "result.npz", **arrays, partial=self.partial)
        n = self.u.shape[1]
        cols = (["t_s", "x_m", "y_m", "psi_rad", "x_ref_m", "y_ref_m", "psi_ref_rad",
                 "err_x_m", "err_y_m", "err_psi_rad"] + [f"u{i}_Nm" for i in range(n)]
                + [f"u_min_norm{i}_Nm" for i in range(n)] + [f"y2_{j}" for j in range(self.y2.shape[1])]
                + ["feasible", "violation_Nm", "step_time_us"])
        table = np.column_stack((self.t, self.pose, self.reference, self.error, self.u,
                                 self.u_min_norm, self.y2, self.feasible.astype(float),
                                 self.violation, self.step_time * 1e6))
        header = ",".join(cols)
        if self.partial:
            header = f"# PARTIAL RESULT: {self.message}\n" + header
        np.savetxt(d / "result.csv", table, delimiter=",", header=header, comments="", fmt="%.10g")
        meta = {"partial": self.partial, "message": self.message, "info": self.info,
                "metrics": self.metrics()}
        (d / "result.json").write_text(json.dumps(jsonable(meta), indent=2))
        return d


def jsonable(obj):
    """Convert NumPy scalars/arrays inside nested dicts/lists into plain Python types."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj
