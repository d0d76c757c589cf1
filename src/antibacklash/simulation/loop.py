"""The closed loop: controller and plant at the reference's sampling period (docs/design.md, 8).

At sample k (time t_k) the controller sees the measured state X(k) (the plant's state plus optional
seeded sensor noise), computes u(k), and the plant integrates over [t_k, t_k+1] with u(k) held.
:func:`simulate` returns a :class:`Result` with one row per sample.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from ..deprecations import warn_deprecated
from ..errors import (
    AntibacklashError,
    ArgumentError,
    PlantError,
    SimulationDivergedError,
    UnreachablePoseError,
)
from ..plants import Plant, RigidPlant
from ..robot import Robot
from ..trajectory.rotation import orientation_columns, rpy_error
from .result import Result

#: A run whose tracking error exceeds this (m, or rad for psi) is stopped as diverged.
DIVERGENCE_LIMIT = 0.05


def _noise_scale(noise, key, m: int = 3) -> np.ndarray:
    value = (noise or {}).get(key, 0.0)
    try:
        a = np.broadcast_to(np.asarray(value, dtype=float), (m,)).copy()
    except ValueError:
        a = np.full(m, np.nan)
    if not (np.isfinite(a).all() and (a >= 0).all()):
        raise ArgumentError(f"noise.{key}: expected a standard deviation >= 0 (or {m}, one per "
                            f"task coordinate), got {value!r}")
    return a


def _with_rest(reference, m: int):
    """The reference preceded by m samples of rest at its first pose (it must start at rest)."""
    from dataclasses import replace

    if np.abs(reference.velocity[0]).max() > 1e-12:
        raise ArgumentError("settle: the reference must start at rest to be preceded by a rest")

    def hold(a, value):
        return np.concatenate((np.repeat(np.asarray(value, dtype=float)[None], m, axis=0), a))

    p = reference.period
    return replace(reference, t=np.concatenate((reference.t[0] - p * np.arange(m, 0, -1), reference.t)),
                   pose=hold(reference.pose, reference.pose[0]),
                   velocity=hold(reference.velocity, np.zeros(reference.pose.shape[1])),
                   acceleration=hold(reference.acceleration, np.zeros(reference.pose.shape[1])),
                   s=hold(reference.s, reference.s[0]), s_dot=hold(reference.s_dot, 0.0),
                   s_ddot=hold(reference.s_ddot, 0.0))


ON_FAILURE = ("partial", "raise")


def simulate(plant, controller, reference, /, *args, noise: dict | None = None, seed: int = 0,
             initial_velocity=None, progress=None, divergence_limit: float = DIVERGENCE_LIMIT,
             settle: float = 0.0, should_stop=None, on_failure: str = "partial",
             **legacy) -> Result:
    """Run the closed loop over the whole reference.

    ``simulate(plant, controller, reference)``; the plant holds the physical robot, the controller
    its own model (so a controller built on ``robot.replace(...)`` simulates model mismatch).
    The earlier form ``simulate(robot, reference, controller, plant=None)`` still works (a rigid
    plant of ``robot`` by default) and warns that it is deprecated (removed in 0.3,
    :data:`antibacklash.deprecations.CALL_FORMS`).

    Parameters
    ----------
    plant : Plant
        :class:`~antibacklash.plants.RigidPlant`, ``MixedPlant`` or ``BacklashPlant``.
    controller : Controller
        IDC, SMC or GPC (:mod:`antibacklash.control`).
    reference : Reference
        Desired pose, velocity and acceleration at the constant period ``reference.period``.
    noise : dict, optional
        Sensor noise standard deviations ``{"pose": m/rad, "velocity": m/s, rad/s}`` (scalars or
        one per task coordinate), drawn from ``numpy.random.default_rng(seed)``.
    initial_velocity : (m,), optional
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
    on_failure : {"partial", "raise"}
        A run that diverges, leaves the workspace, or whose controller or plant fails: return what was
        computed, marked ``partial`` (default), or raise
        :class:`~antibacklash.errors.SimulationDivergedError` holding it as ``partial``.

    Returns
    -------
    Result
        A run that stopped early has ``partial=True`` and a ``message`` naming the time step; a
        :class:`RuntimeWarning` says so too.
    """
    if isinstance(plant, Robot):  # the earlier form simulate(robot, reference, controller, plant)
        warn_deprecated("simulate(robot, reference, controller, plant=None)")
        robot, reference, controller = plant, controller, reference
        if len(args) > 1 or set(legacy) - {"plant"} or (args and legacy):
            raise TypeError("simulate(robot, reference, controller, plant=None, ...): unexpected "
                            "arguments")
        plant = args[0] if args else legacy.get("plant")
        plant = RigidPlant(robot) if plant is None else plant
    elif args or legacy:
        raise TypeError(f"simulate(plant, controller, reference, ...): unexpected arguments "
                        f"{sorted(legacy) or list(args)}")
    if not isinstance(plant, Plant):
        raise ArgumentError(f"plant: expected a Plant (antibacklash.plants), got "
                            f"{type(plant).__name__}")
    if on_failure not in ON_FAILURE:
        raise ArgumentError(f"on_failure: expected one of {', '.join(map(repr, ON_FAILURE))}, "
                            f"got {on_failure!r}")
    model = plant.robot
    reference = reference.for_task(model.task)  # planar paths in the robot's task coordinates
    dim = model.m
    if not (np.isfinite(settle) and settle >= 0):
        raise ArgumentError(f"settle: expected a time >= 0 s, got {settle!r}")
    m = int(round(settle / reference.period))
    if m:
        reference = _with_rest(reference, m)
    sigma_p, sigma_v = _noise_scale(noise, "pose", dim), _noise_scale(noise, "velocity", dim)
    unknown = set(noise or {}) - {"pose", "velocity"}
    if unknown:
        raise ArgumentError(f"noise: unexpected keys {sorted(unknown)} (allowed: pose, velocity)")
    rng = np.random.default_rng(seed)
    total = len(reference.t)
    n = model.n
    r = n - dim
    out = {k: np.full((total, dim), np.nan) for k in ("pose", "velocity")}
    u_log = np.zeros((total, n))
    u1_log = np.zeros((total, n))
    y2_log = np.zeros((total, r))
    feasible = np.zeros(total, dtype=bool)
    viol = np.zeros(total)
    dvel = np.zeros((total, n))
    step_time = np.zeros(total)
    plant_log: dict[str, list] = {}

    controller.reset(reference)
    rot = orientation_columns(model.task)
    v0 = reference.velocity[0] if initial_velocity is None else np.asarray(initial_velocity, float)
    plant.reset(reference.pose[0], v0)
    pose, vel = plant.pose.copy(), plant.velocity.copy()
    done, message, stopped = total, "", False
    for k in range(total):
        out["pose"][k], out["velocity"][k] = pose, vel
        dvel[k] = plant.drive_velocity()
        err = np.abs(pose - reference.pose[k]).max()
        if not err <= divergence_limit and rot is not None and np.isfinite(pose).all():
            # the angles of a spatial task wrap at +-pi: their error is the SO(3) one
            e = np.abs(pose - reference.pose[k])
            e[rot] = np.abs(rpy_error(reference.pose[k][rot], pose[rot]))
            err = e.max()
        if not err <= divergence_limit:
            done, message = k, (f"diverged at step {k} (t = {reference.t[k]:.4f} s): tracking error "
                                f"{err:.3g} exceeds {divergence_limit:g}")
            break
        try:
            sensed_p, sensed_v = plant.measured()
        except AntibacklashError as exc:  # e.g. forward kinematics of the motor angles failed
            done, message = k, f"sensing failed at step {k} (t = {reference.t[k]:.4f} s): {exc}"
            break
        meas_p = sensed_p + sigma_p * rng.standard_normal(dim) if sigma_p.any() else sensed_p
        meas_v = sensed_v + sigma_v * rng.standard_normal(dim) if sigma_v.any() else sensed_v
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
        except PlantError as exc:  # the plant could not advance (its state is kept as it was)
            done, message = k + 1, f"plant failed at step {k} (t = {reference.t[k]:.4f} s): {exc}"
            break
        for key, value in plant.record().items():
            plant_log.setdefault(key, []).append(value)
        if k % 100 == 0:
            if progress is not None:
                progress(k, total)
            if should_stop is not None and should_stop():
                done, message = k + 1, f"interrupted at step {k} (t = {reference.t[k]:.4f} s)"
                stopped = True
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
    bounds = getattr(controller, "bounds", None)
    # finite torque limits: with them a run without antibacklash has something to meet
    info["limited"] = bool(bounds is not None and (np.isfinite(bounds.lb).any()
                                                   or np.isfinite(bounds.ub).any()))
    info["plant"] = plant.name
    info["plant_parameters"] = plant.parameters()
    t = reference.t[sl] - reference.t[m] if m else reference.t[sl].copy()
    result = Result(t=t, pose=out["pose"][sl], velocity=out["velocity"][sl],
                    reference=reference.pose[sl].copy(), u=u_log[sl], u_min_norm=u1_log[sl],
                    y2=y2_log[sl], feasible=feasible[sl], violation=viol[sl],
                    drive_velocity=dvel[sl], step_time=step_time[sl], rl=controller.rl.copy(),
                    period=float(reference.period),
                    plant_log=logs, partial=partial, message=message, info=info,
                    task=tuple(model.task), drives=tuple(model.drives),
                    plant_metrics=plant.metrics(logs, reference.t[sl] - reference.t[0]))
    if partial and on_failure == "raise" and not stopped:
        raise SimulationDivergedError(message, partial=result)
    return result
