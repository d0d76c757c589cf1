"""The closed loop: controller and plant at the reference's sampling period (DESIGN.md section 7).

At sample k (time t_k) the controller sees the measured state X(k) (the plant's state plus optional
seeded sensor noise), computes u(k), and the plant integrates over [t_k, t_k+1] with u(k) held.
:func:`simulate` returns a :class:`Result` with one row per sample.
"""

from __future__ import annotations

import json
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import AntibacklashError, UnreachablePoseError
from .plant import Plant, RigidPlant

#: A run whose tracking error exceeds this (m, or rad for psi) is stopped as diverged.
DIVERGENCE_LIMIT = 0.05


@dataclass
class Result:
    """One closed-loop run, arrays with time as the first axis (SI units).

    ``t`` (N,), ``pose``/``velocity`` (N, 3) of the plant, ``reference`` (N, 3) the desired pose,
    ``error`` = pose - reference, ``u`` (N, n) the applied torques, ``u_min_norm`` (N, n) the
    unconstrained torque of the same step (minimum norm for IDC/SMC, eq. (25) for GPC), ``y2``
    (N, r), ``feasible`` (N,), ``violation`` (N,) N m, ``drive_velocity`` (N, n) rad/s, ``step_time``
    (N,) s, the controller's compute time; ``plant_log`` per-step arrays recorded by the plant;
    ``partial`` is True when the run stopped early (``message`` says why); ``rl`` and ``info``
    describe the run.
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
    plant_metrics: object = field(default=None, repr=False)

    @property
    def error(self) -> np.ndarray:
        """Tracking error pose - reference, (N, 3), m and rad."""
        return self.pose - self.reference

    def __len__(self) -> int:
        return len(self.t)

    def metrics(self) -> dict:
        """The summary figures of a run (plain types; see the experiment's summary.json)."""
        from .analysis.metrics import run_metrics

        out = run_metrics(self)
        if self.plant_metrics is not None:
            out.update(self.plant_metrics(self.plant_log, self.t))
        return out

    def save(self, directory) -> Path:
        """Write ``result.npz`` (all arrays), ``result.csv`` (one row per sample) and
        ``result.json`` (metrics, description, ``partial`` flag) into ``directory``."""
        from .analysis.metrics import jsonable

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


def _noise_scale(noise, key) -> np.ndarray:
    value = (noise or {}).get(key, 0.0)
    a = np.broadcast_to(np.asarray(value, dtype=float), (3,)).copy()
    if not (np.isfinite(a).all() and (a >= 0).all()):
        raise ValueError(f"noise.{key}: expected a standard deviation >= 0 (or three), got {value!r}")
    return a


def _with_rest(reference, m: int):
    """The reference preceded by m samples of rest at its first pose (it must start at rest)."""
    from dataclasses import replace

    if np.abs(reference.velocity[0]).max() > 1e-12:
        raise ValueError("settle: the reference must start at rest to be preceded by a rest")

    def hold(a, value):
        return np.concatenate((np.repeat(np.asarray(value, dtype=float)[None], m, axis=0), a))

    p = reference.period
    return replace(reference, t=np.concatenate((reference.t[0] - p * np.arange(m, 0, -1), reference.t)),
                   pose=hold(reference.pose, reference.pose[0]),
                   velocity=hold(reference.velocity, np.zeros(3)),
                   acceleration=hold(reference.acceleration, np.zeros(3)),
                   s=hold(reference.s, reference.s[0]), s_dot=hold(reference.s_dot, 0.0),
                   s_ddot=hold(reference.s_ddot, 0.0))


def simulate(robot, reference, controller, plant: Plant | None = None, *, noise: dict | None = None,
             seed: int = 0, initial_velocity=None, progress=None,
             divergence_limit: float = DIVERGENCE_LIMIT, settle: float = 0.0,
             should_stop=None) -> Result:
    """Run the closed loop over the whole reference.

    Parameters
    ----------
    robot : Robot
        The physical robot (the plant's); the controller carries its own model, so a controller
        built on ``robot.replace(...)`` simulates model mismatch.
    reference : Reference
        Desired pose, velocity and acceleration at the constant period ``reference.period``.
    controller : Controller
        IDC, SMC or GPC (:mod:`antibacklash.control`).
    plant : Plant, optional
        Default :class:`~antibacklash.plant.RigidPlant` of ``robot``.
    noise : dict, optional
        Sensor noise standard deviations ``{"pose": m/rad, "velocity": m/s, rad/s}`` (scalars or
        three values), drawn from ``numpy.random.default_rng(seed)``.
    initial_velocity : (3,), optional
        Start velocity (default: the reference's, normally at rest). The start pose is the
        reference's first pose.
    progress : callable, optional
        Called as ``progress(k, total)`` every 100 samples.
    divergence_limit : float
        A tracking error beyond this (m or rad) stops the run; the result is then ``partial``.
    should_stop : callable, optional
        Asked every 100 samples; when it returns True the run stops there as ``partial`` (how a
        Ctrl-C ends a run without losing it).
    settle : float
        Seconds of closed-loop rest at the start pose before the reference starts (default 0),
        as a real machine holds its pose before it moves: a compliant plant takes up its gear
        play under the controller's (pre)load. The settling samples are simulated but not part
        of the result.

    Returns
    -------
    Result
        A run that stopped early has ``partial=True`` and a ``message`` naming the time step; a
        :class:`RuntimeWarning` says so too.
    """
    plant = RigidPlant(robot) if plant is None else plant
    if not (np.isfinite(settle) and settle >= 0):
        raise ValueError(f"settle: expected a time >= 0 s, got {settle!r}")
    m = int(round(settle / reference.period))
    if m:
        reference = _with_rest(reference, m)
    sigma_p, sigma_v = _noise_scale(noise, "pose"), _noise_scale(noise, "velocity")
    unknown = set(noise or {}) - {"pose", "velocity"}
    if unknown:
        raise TypeError(f"noise: unexpected keys {sorted(unknown)} (allowed: pose, velocity)")
    rng = np.random.default_rng(seed)
    total = len(reference.t)
    n = robot.n
    r = n - 3
    out = {k: np.full((total, 3), np.nan) for k in ("pose", "velocity")}
    u_log = np.zeros((total, n))
    u1_log = np.zeros((total, n))
    y2_log = np.zeros((total, r))
    feasible = np.zeros(total, dtype=bool)
    viol = np.zeros(total)
    dvel = np.zeros((total, n))
    step_time = np.zeros(total)
    plant_log: dict[str, list] = {}
    recorder = getattr(plant, "record", None)

    controller.reset(reference)
    v0 = reference.velocity[0] if initial_velocity is None else np.asarray(initial_velocity, float)
    plant.reset(reference.pose[0], v0)
    pose, vel = plant.pose.copy(), plant.velocity.copy()
    done, message = total, ""
    for k in range(total):
        out["pose"][k], out["velocity"][k] = pose, vel
        dvel[k] = plant.drive_velocity()
        err = np.abs(pose - reference.pose[k]).max()
        if not err <= divergence_limit:
            done, message = k, (f"diverged at step {k} (t = {reference.t[k]:.4f} s): tracking error "
                                f"{err:.3g} exceeds {divergence_limit:g}")
            break
        meas_p = pose + sigma_p * rng.standard_normal(3) if sigma_p.any() else pose
        meas_v = vel + sigma_v * rng.standard_normal(3) if sigma_v.any() else vel
        t0 = time.perf_counter()
        try:
            alloc = controller.step(k, meas_p, meas_v)
        except AntibacklashError as exc:  # e.g. unreachable model pose, an infeasible QP
            done, message = k, f"controller failed at step {k} (t = {reference.t[k]:.4f} s): {exc}"
            break
        step_time[k] = time.perf_counter() - t0
        u_log[k], u1_log[k] = alloc.u, alloc.u1
        if r:
            y2_log[k] = alloc.y2[:r] if np.size(alloc.y2) >= r else 0.0
        feasible[k], viol[k] = alloc.feasible, alloc.violation
        try:
            pose, vel = plant.step(alloc.u, reference.period)
        except UnreachablePoseError as exc:
            done, message = k + 1, (f"diverged at step {k} (t = {reference.t[k]:.4f} s): {exc}")
            break
        if recorder is not None:
            for key, value in recorder().items():
                plant_log.setdefault(key, []).append(value)
        if k % 100 == 0:
            if progress is not None:
                progress(k, total)
            if should_stop is not None and should_stop():
                done, message = k + 1, f"interrupted at step {k} (t = {reference.t[k]:.4f} s)"
                break
    if progress is not None:
        progress(done, total)
    partial = done < total
    if partial:
        warnings.warn(f"simulation stopped early: {message}; the result is partial",
                      RuntimeWarning, stacklevel=2)
    sl = slice(min(m, done), done)
    logs = {k: np.asarray(v[sl]) for k, v in plant_log.items()}
    info = controller.describe()
    info["plant"] = getattr(plant, "name", type(plant).__name__)
    t = reference.t[sl] - reference.t[m] if m else reference.t[sl].copy()
    return Result(t=t, pose=out["pose"][sl], velocity=out["velocity"][sl],
                  reference=reference.pose[sl].copy(), u=u_log[sl], u_min_norm=u1_log[sl],
                  y2=y2_log[sl], feasible=feasible[sl], violation=viol[sl], drive_velocity=dvel[sl],
                  step_time=step_time[sl], rl=controller.rl.copy(), period=float(reference.period),
                  plant_log=logs, partial=partial, message=message, info=info,
                  plant_metrics=getattr(plant, "metrics", None))
