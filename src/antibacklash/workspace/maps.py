r"""The margin of :mod:`antibacklash.workspace.inclusion` on a grid of poses.

:func:`margin_map` takes any array of poses (a planar x, y grid, a z-slice of a translation
robot, ...), gathers ``f`` at each pose and velocity corner and ``B`` (y'' = B u - f, paper eq.
(1)): for the n-RRR in one compiled loop over the poses (:func:`~antibacklash.robot.kernels.
dynamics_packed`), for any other robot through its ``check_reach`` and ``dynamics``, and then
evaluates every facet, vertex and pattern at once in NumPy (:func:`~antibacklash.workspace.
margin.evaluate`). With ``workers`` the poses are split into chunks computed on Dask's
process scheduler (a fine grid of a robot without a compiled form).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..errors import ArgumentError, UnreachablePoseError
from ..robot import kernels as kn
from .inclusion import BOUND_NAMES, _box, _patterns, evaluate, velocity_corners

__all__ = ["MarginMap", "margin_map", "margin_maps", "native_terms", "reach_mask"]


@dataclass(frozen=True)
class MarginMap:
    """The margin at every pose of a grid (:func:`margin_map`); arrays of the grid's shape.

    Attributes
    ----------
    poses : numpy.ndarray, shape (..., m)
        The poses, m and rad.
    margin : numpy.ndarray, shape (...)
        ``s^*`` (-), NaN where the robot does not reach.
    drive : numpy.ndarray of int, shape (...)
        The limiting drive, from 0; -1 where unreachable or none limits.
    bound : numpy.ndarray of int8, shape (...)
        Its bound's code (:data:`~antibacklash.workspace.inclusion.BOUND_NAMES`: 1 ``ub``, -1
        ``lb``, 0 ``rl``).
    pattern : numpy.ndarray of int, shape (...)
        Index into :attr:`patterns` of the pattern used; -1 where unreachable.
    patterns : numpy.ndarray, shape (k, n)
        The sign patterns tried (+-1; one row: the given ``rl``).
    rl : numpy.ndarray, shape (k, n)
        Their requirements, N m.
    reachable : numpy.ndarray of bool, shape (...)
    box : numpy.ndarray, shape (m,)
        Half widths of the required box, m/s^2 and rad/s^2.
    velocity : numpy.ndarray, shape (C, m)
        The velocity corners, m/s and rad/s.
    """

    poses: np.ndarray
    margin: np.ndarray
    drive: np.ndarray
    bound: np.ndarray
    pattern: np.ndarray
    patterns: np.ndarray
    rl: np.ndarray
    reachable: np.ndarray
    box: np.ndarray
    velocity: np.ndarray

    @property
    def inside(self) -> np.ndarray:
        """Where the asked box fits (``margin >= 1``), bool."""
        with np.errstate(invalid="ignore"):
            return np.asarray(self.margin >= 1.0)

    def bound_names(self) -> np.ndarray:
        """The limiting bound's name at each pose (``"ub"``, ``"lb"``, ``"rl"``; ``""`` where
        unreachable).

        Returns
        -------
        numpy.ndarray of str, shape (...)
        """
        names = np.vectorize(BOUND_NAMES.__getitem__, otypes=[object])(self.bound)
        return np.where(self.reachable & (self.drive >= 0), names, "").astype(str)


@njit(cache=True, error_model="numpy")
def native_terms(poses, corners, model, B, F, ok):  # pragma: no cover - compiled
    """``B`` (P, 3, n) and ``f`` (P, C, 3) of the n-RRR (:func:`~antibacklash.robot.kernels.
    dynamics_packed`, ``model`` from :func:`~antibacklash.robot.kernels.pack_model`) at P
    poses and C velocity corners; ``ok`` False where a leg does not reach or a value is not
    finite."""
    P = poses.shape[0]
    n = model.shape[0] - 1
    C = corners.shape[0]
    out = np.empty(3 * n + 3)
    for p in range(P):
        good = True
        for c in range(C):
            status = kn.dynamics_packed(poses[p], corners[c], model, out)
            if status != -1:
                good = False
                break
            for a in range(3):
                F[p, c, a] = out[3 * n + a]
            if c == 0:
                for a in range(3):
                    for i in range(n):
                        B[p, a, i] = out[a * n + i]
        if good:
            for a in range(3):
                for i in range(n):
                    if not np.isfinite(B[p, a, i]):
                        good = False
                for c in range(C):
                    if not np.isfinite(F[p, c, a]):
                        good = False
        ok[p] = good


def _terms(robot, poses: np.ndarray, corners: np.ndarray):
    """``B`` (P, m, n), ``F`` (P, C, m) and the reachable mask at P poses."""
    P, m, n, C = len(poses), robot.m, robot.n, len(corners)
    B = np.full((P, m, n), np.nan)
    F = np.full((P, C, m), np.nan)
    ok = np.zeros(P, dtype=bool)
    packed = robot.packed() if hasattr(robot, "packed") else None
    if packed is not None and m == 3:
        model = kn.pack_model(*packed)
        native_terms(np.ascontiguousarray(poses), np.ascontiguousarray(corners), model, B, F, ok)
    else:
        for p in range(P):
            try:
                robot.check_reach(poses[p])
                for c in range(C):
                    f, b = robot.dynamics(poses[p], corners[c])
                    F[p, c] = f
                B[p] = b
            except UnreachablePoseError:
                continue
            ok[p] = bool(np.all(np.isfinite(B[p])) and np.all(np.isfinite(F[p])))
    B[~ok] = 0.0
    F[~ok] = 0.0
    return B, F, ok


def reach_mask(robot, grid) -> np.ndarray:
    """Where the robot reaches the poses of ``grid`` (``(..., m)``): the n-RRR's legs in one
    compiled loop, any other robot by its ``check_reach``.

    Parameters
    ----------
    robot : ParallelRobot
    grid : array_like, shape (..., m)
        Poses, m and rad.

    Returns
    -------
    numpy.ndarray of bool, shape (...)
    """
    poses = np.asarray(grid, dtype=float)
    flat = poses.reshape(-1, robot.m)
    packed = robot.packed() if hasattr(robot, "packed") else None
    if packed is not None and robot.m == 3:
        ok = _terms(robot, flat, np.zeros((1, 3)))[2]
    else:
        ok = np.zeros(len(flat), dtype=bool)
        for p in range(len(flat)):
            try:
                robot.check_reach(flat[p])
            except UnreachablePoseError:
                continue
            ok[p] = True
    return ok.reshape(poses.shape[:-1])


def _chunk(robot, poses, corners, boxes, patterns):
    """The margin arrays of one chunk of poses (flat), one tuple per box: ``(f, B)`` once."""
    B, F, ok = _terms(robot, poses, corners)
    _, box_lo, box_hi, lo_code, hi_code = patterns
    out = []
    for d in boxes:
        ev = evaluate(B, F, d, box_lo, box_hi, lo_code, hi_code)
        out.append((np.where(ok, ev.margin, np.nan), np.where(ok, ev.drive, -1),
                    np.where(ok, ev.bound, 0).astype(np.int8), np.where(ok, ev.pattern, -1), ok))
    return out


def margin_map(robot, grid, box, *, lo, hi, rl=None, velocity=None, requirement: float = 1.0,
               workers: int | None = None, chunk: int | None = None) -> MarginMap:
    r"""The margin ``s^*`` (:func:`~antibacklash.workspace.inclusion.margin`) at every pose of
    ``grid``: ``min_{S, +-} (h^+-_S -+ n_S^T f) / (|n_S|^T d)``, the best pattern's where ``rl``
    is None.

    Parameters
    ----------
    robot : ParallelRobot
        Any robot of the interface; the n-RRR's ``(f, B)`` come from one compiled loop.
    grid : array_like, shape (..., m)
        Poses (m, rad).
    box : array_like, shape (m,)
        Half widths of the required box (m/s^2, rad/s^2; :func:`~antibacklash.workspace.
        required_box`).
    lo, hi : float or array_like, shape (n,)
        Finite torque limits (N m).
    rl : array_like, shape (n,), optional
        Requirement ``rl_i = s_i r_i`` (N m); default: the best of every pattern.
    velocity : float or array_like, shape (m,), optional
        Velocity bound (m/s, rad/s), the worst of its corners; zero by default.
    requirement : float
        ``r`` of every pattern when ``rl`` is None (N m).
    workers : int, optional
        Dask worker processes (chunks of ``chunk`` poses on the process scheduler); default:
        in this process.
    chunk : int, optional
        Poses per Dask task (default: four tasks per worker).

    Returns
    -------
    MarginMap

    Raises
    ------
    ArgumentError
        A grid whose last axis is not m, a bad box, velocity or worker count.
    BoundsError
        Limits that are not finite, or an ``rl`` beyond them.
    """
    return margin_maps(robot, grid, [box], lo=lo, hi=hi, rl=rl, velocity=velocity,
                       requirement=requirement, workers=workers, chunk=chunk)[0]


def margin_maps(robot, grid, boxes, *, lo, hi, rl=None, velocity=None, requirement: float = 1.0,
                workers: int | None = None, chunk: int | None = None) -> list[MarginMap]:
    r""":func:`margin_map` for several boxes at once: ``(f, B)`` at each pose are computed once
    (what costs most for a robot without a compiled model) and every box evaluated on them.

    Parameters
    ----------
    robot : ParallelRobot
    grid : array_like, shape (..., m)
        Poses (m, rad).
    boxes : sequence of array_like, each shape (m,)
        Half widths of the required boxes (m/s^2, rad/s^2).
    lo, hi : float or array_like, shape (n,)
        Finite torque limits (N m).
    rl : array_like, shape (n,), optional
        Requirement (N m); default: the best of every pattern.
    velocity : float or array_like, shape (m,), optional
        Velocity bound (m/s, rad/s).
    requirement : float
        ``r`` of every pattern when ``rl`` is None (N m).
    workers : int, optional
        Dask worker processes.
    chunk : int, optional
        Poses per Dask task (default: four tasks per worker).

    Returns
    -------
    list of MarginMap
        One per box.

    Raises
    ------
    ArgumentError
        A grid whose last axis is not m, a bad box, velocity or worker count.
    BoundsError
        Limits that are not finite, or an ``rl`` beyond them.
    """
    poses = np.asarray(grid, dtype=float)
    if poses.ndim < 1 or poses.shape[-1] != robot.m:
        raise ArgumentError(f"grid: expected poses with {robot.m} coordinates on the last axis "
                            f"(the robot's task), got shape {poses.shape}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise ArgumentError(f"workers: expected a number of processes >= 1, got {workers!r}")
    ds = [_box(robot, box) for box in boxes]
    corners = velocity_corners(robot, velocity)
    patterns = _patterns(robot, lo, hi, rl, requirement)
    shape = poses.shape[:-1]
    flat = poses.reshape(-1, robot.m)
    if workers is not None and workers > 1:
        step = chunk if chunk is not None and chunk >= 1 else -(-len(flat) // (4 * workers))
    else:
        step = len(flat)
    if step >= len(flat):
        parts = [_chunk(robot, flat, corners, ds, patterns)]
    else:
        import dask

        tasks = [dask.delayed(_chunk)(robot, flat[a:a + step], corners, ds, patterns)
                 for a in range(0, len(flat), step)]
        parts = list(dask.compute(*tasks, scheduler="processes", num_workers=workers))
    rl_ = patterns[0]
    maps = []
    for k, d in enumerate(ds):
        margin, drive, bound, pattern, ok = (
            np.concatenate([p[k][i] for p in parts]).reshape(shape) for i in range(5))
        maps.append(MarginMap(poses=poses, margin=margin, drive=drive, bound=bound,
                              pattern=pattern, patterns=np.sign(rl_), rl=rl_, reachable=ok,
                              box=d, velocity=corners))
    return maps
