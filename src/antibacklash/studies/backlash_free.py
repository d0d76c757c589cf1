r"""The backlash-free workspace of a robot at a required acceleration (``antibacklash workspace``).

:func:`backlash_free_workspace` evaluates the margin ``s^*`` of the required acceleration box
(:mod:`antibacklash.workspace`: the largest scale of ``|y''_j| <= d_j`` whose vertices all have a
sign-keeping distribution within the drive limits) on a grid of the reachable region:

* planar robots: x, y at one orientation ``psi``, or the worst over the samples of a range of
  ``psi`` (reachable: at every sample);
* robots with a z coordinate (translation, spatial): x, y slices at one or several heights z
  (every other coordinate at the home pose); several evenly spaced slices give a volume.

The backlash-free region at acceleration ``a`` is where ``s^* >= 1``; its area is the number of
such grid cells times the cell's area (m^2), against the reachable area (a volume: the slices'
areas times their spacing, m^3). :class:`WorkspaceStudy` holds the maps and the summary;
:mod:`antibacklash.reporting.workspace_writer` writes them.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..allocation import DriveBounds
from ..errors import ArgumentError
from ..robot.interface import effort_unit
from ..workspace import BOUND_NAMES, margin_maps, required_box
from ..workspace.maps import reach_mask
from .stopping import ComparedByData

__all__ = ["WorkspaceStudy", "backlash_free_workspace", "reach_extent", "slice_poses"]


def slice_poses(robot, xs, ys, *, psi: float = 0.0, z: float | None = None) -> np.ndarray:
    """The poses of an x, y grid (``(len(ys), len(xs), m)``): x and y from the axes, ``psi``
    and ``z`` where the task has them, every other coordinate at the home pose.

    Parameters
    ----------
    robot : ParallelRobot
    xs, ys : array_like
        Grid axes, m.
    psi : float
        rad; must be 0 for a task without ``psi``.
    z : float, optional
        m; default the home pose's (a task without z takes none).

    Returns
    -------
    numpy.ndarray, shape (ny, nx, m)

    Raises
    ------
    ArgumentError
        A task without x and y, a ``psi`` or ``z`` the task cannot take.
    """
    names = [c.name for c in robot.task]
    if "x" not in names or "y" not in names:
        raise ArgumentError(f"robot {robot.name!r}: its task ({', '.join(names)}) has no x and y; "
                            "the workspace map is over the platform's x and y")
    X, Y = np.meshgrid(np.asarray(xs, dtype=float), np.asarray(ys, dtype=float))
    poses = np.broadcast_to(np.asarray(robot.home, dtype=float), (*X.shape, robot.m)).copy()
    poses[..., names.index("x")] = X
    poses[..., names.index("y")] = Y
    if "psi" in names:
        poses[..., names.index("psi")] = psi
    elif psi != 0.0:
        raise ArgumentError(f"psi: robot {robot.name!r} has no orientation psi (task "
                            f"{', '.join(names)})")
    if z is not None:
        if "z" not in names:
            raise ArgumentError(f"z: robot {robot.name!r} has no coordinate z (task "
                                f"{', '.join(names)}); its map is over x and y")
        poses[..., names.index("z")] = z
    return poses


def reach_extent(robot, psis, zs=None, points: int = 81) -> float:
    """Half width (m) of a square around the origin that holds the reachable region at every
    orientation of ``psis`` and height of ``zs``: a coarse scan (``points`` per axis) of a
    square around the robot's drawing at home (the n-RRR: its base spread plus its longest leg),
    widened by 15 % and two scan steps.

    Parameters
    ----------
    robot : ParallelRobot
    psis : sequence of float
        rad.
    zs : sequence of float, optional
        m.
    points : int

    Returns
    -------
    float
    """
    if hasattr(robot, "l1") and hasattr(robot, "base"):
        far = float(np.max(np.hypot(*robot.base.T)) + np.max(robot.l1 + robot.l2))
    else:
        pts = np.vstack([np.asarray(seg, float)[:, :2] for seg in robot.segments(robot.home)])
        far = 1.5 * float(np.max(np.abs(pts)))
    axis = np.linspace(-far, far, points)
    reach = 0.0
    for p in psis:
        for h in ([None] if zs is None else zs):
            mask = reach_mask(robot, slice_poses(robot, axis, axis, psi=float(p), z=h))
            if mask.any():
                X, Y = np.meshgrid(axis, axis)
                reach = max(reach, float(np.max(np.maximum(np.abs(X), np.abs(Y))[mask])))
    if reach == 0.0:
        raise ArgumentError(f"robot {robot.name!r} reaches no pose of the x, y scan within "
                            f"{far:.3g} m; give the grid's half width (extent)")
    return 1.15 * reach + 2 * float(axis[1] - axis[0])


@dataclass(eq=False, repr=False)  # ComparedByData's: by data, short
class WorkspaceStudy(ComparedByData):
    """The margin maps of :func:`backlash_free_workspace`.

    Attributes
    ----------
    robot : ParallelRobot
    x, y : numpy.ndarray
        Grid axes, m.
    z : numpy.ndarray or None
        The slices' heights (m), None for a planar map.
    psi : numpy.ndarray
        The orientations the map is the worst over (one: a fixed ``psi``), rad.
    accel : numpy.ndarray, shape (k,)
        The required accelerations a, m/s^2.
    alpha : float
        The required angular acceleration, rad/s^2.
    velocity : numpy.ndarray or None
        The velocity bound (m/s, rad/s), None for zero velocity.
    lb, ub : numpy.ndarray, shape (n,)
        Torque limits, N m.
    rl : numpy.ndarray or None
        The requirement (N m), None for the best pattern at each pose.
    requirement : float
        ``r`` of the patterns when ``rl`` is None, N m.
    margin : numpy.ndarray, shape (k, [nz,] ny, nx)
        ``s^*`` per acceleration (the worst over ``psi``), NaN where not reachable.
    drive, bound, pattern : numpy.ndarray, same shape
        The limiting drive (from 0, -1 none), its bound's code (``BOUND_NAMES``) and the
        pattern's index into ``patterns``, at the worst ``psi``.
    patterns : numpy.ndarray, shape (p, n)
        The patterns tried (+-1).
    reachable : numpy.ndarray of bool, shape ([nz,] ny, nx)
        Reachable at every ``psi``.
    seconds : float
        Computing time, s.
    interrupted : bool
        Always False (the maps are computed in one go).
    """

    robot: object
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray | None
    psi: np.ndarray
    accel: np.ndarray
    alpha: float
    velocity: np.ndarray | None
    lb: np.ndarray
    ub: np.ndarray
    rl: np.ndarray | None
    requirement: float
    margin: np.ndarray
    drive: np.ndarray
    bound: np.ndarray
    pattern: np.ndarray
    patterns: np.ndarray
    reachable: np.ndarray
    seconds: float
    interrupted: bool = False
    source: str | None = field(default=None)

    @property
    def cell(self) -> float:
        """Area of one grid cell, m^2."""
        return float((self.x[1] - self.x[0]) * (self.y[1] - self.y[0]))

    @property
    def spacing(self) -> float:
        """Spacing of the z slices (m; 0 for one slice or a planar map)."""
        if self.z is None or len(self.z) < 2:
            return 0.0
        return float(self.z[1] - self.z[0])

    def inside(self, k: int = 0) -> np.ndarray:
        """Where the box of ``accel[k]`` fits (``margin >= 1``), bool.

        Parameters
        ----------
        k : int

        Returns
        -------
        numpy.ndarray of bool
        """
        with np.errstate(invalid="ignore"):
            return np.asarray(self.margin[k] >= 1.0)

    def areas(self, mask: np.ndarray) -> np.ndarray:
        """The area of ``mask`` per slice (one value for a planar map), m^2.

        Parameters
        ----------
        mask : numpy.ndarray of bool, shape ([nz,] ny, nx)

        Returns
        -------
        numpy.ndarray, shape (nz,) or (1,)
        """
        counts = mask.reshape(-1, mask.shape[-2] * mask.shape[-1]).sum(axis=1)
        return counts * self.cell

    @property
    def summary(self) -> dict:
        """The summary document (summary.json): the settings, the reachable area and per
        acceleration the backlash-free area, its share, the largest margin and the limiting
        drives (areas or volumes with z slices).

        Returns
        -------
        dict
        """
        reach = self.areas(self.reachable)
        unit = "m^3" if self.spacing > 0 else "m^2"
        doc: dict = {
            "robot": getattr(self.robot, "name", "?"),
            "source": self.source,
            "task": [c.name for c in self.robot.task],  # type: ignore[attr-defined]
            "accel_m_s2": [float(a) for a in self.accel],
            "alpha_rad_s2": self.alpha,
            "velocity": None if self.velocity is None else [float(v) for v in self.velocity],
            "psi_rad": [float(p) for p in self.psi],
            "psi": "fixed" if len(self.psi) == 1 else "worst over the samples",
            "z_m": None if self.z is None else [float(v) for v in self.z],
            "lb": [float(v) for v in self.lb], "ub": [float(v) for v in self.ub],
            "effort_unit": effort_unit(self.robot),
            "rl": None if self.rl is None else [float(v) for v in self.rl],
            "sign_pattern": "given" if self.rl is not None else
                            f"best of {len(self.patterns)} at each pose (r = {self.requirement:g})",
            "grid": {"nx": len(self.x), "ny": len(self.y), "x_m": [float(self.x[0]),
                                                                  float(self.x[-1])],
                     "y_m": [float(self.y[0]), float(self.y[-1])], "cell_m2": self.cell},
            "reachable_area_m2": [float(v) for v in reach],
            "seconds": self.seconds,
            "accelerations": [],
        }
        if self.spacing > 0:
            doc["reachable_volume_m3"] = float(reach.sum() * self.spacing)
        for k, a in enumerate(self.accel):
            inside = self.inside(k)
            free = self.areas(inside)
            m = self.margin[k]
            finite = m[np.isfinite(m)]
            limits: dict[str, float] = {}
            reach_mask = self.reachable & (self.drive[k] >= 0)
            for i in range(self.robot.n):  # type: ignore[attr-defined]
                for code, name in BOUND_NAMES.items():
                    share = np.sum(reach_mask & (self.drive[k] == i) & (self.bound[k] == code))
                    if share:
                        limits[f"drive {i + 1} at {name}"] = float(share * self.cell)
            entry = {"accel_m_s2": float(a), "backlash_free_area_m2": [float(v) for v in free],
                     "share_of_reachable": float(free.sum() / reach.sum()) if reach.sum() else 0.0,
                     "max_margin": float(finite.max()) if finite.size else None,
                     "largest_accel_m_s2": float(finite.max() * a) if finite.size else None,
                     "limited_by_m2": limits}
            if self.spacing > 0:
                entry["backlash_free_volume_m3"] = float(free.sum() * self.spacing)
            doc["accelerations"].append(entry)
        doc["unit"] = unit
        return doc


def backlash_free_workspace(robot, accel, *, lb, ub, alpha: float | None = None, rl=None,
                            psi: float = 0.0, psi_range: tuple[float, float] | None = None,
                            psi_samples: int = 9, z=None, velocity=None,
                            requirement: float = 1.0, resolution: int = 201,
                            extent: float | None = None, workers: int | None = None,
                            source: str | None = None) -> WorkspaceStudy:
    r"""The margin ``s^*`` (:func:`~antibacklash.workspace.inclusion.margin`) of the box ``|x''|, |y''|
    (, |z''|) <= a`` and ``|angle''| <= alpha`` on an x, y grid, for each ``a`` of ``accel``.

    Parameters
    ----------
    robot : ParallelRobot
        A robot whose task has x and y.
    accel : float or sequence of float
        Required accelerations a > 0, m/s^2.
    lb, ub : float or array_like, shape (n,)
        Finite torque limits, N m.
    alpha : float, optional
        Required angular acceleration, rad/s^2 (default 0).
    rl : array_like, shape (n,), optional
        Requirement ``rl_i = s_i r_i`` (N m); default: the best pattern at each pose.
    psi : float
        Orientation of the map, rad (without ``psi_range``).
    psi_range : (float, float), optional
        The worst over ``psi_samples`` evenly spaced orientations of this range, rad.
    psi_samples : int
        Samples of ``psi_range`` (>= 2).
    z : float or sequence of float, optional
        Heights of the slices (m) for a task with z; default its home z.
    velocity : float or array_like, optional
        Velocity bound (m/s, rad/s); zero velocity by default.
    requirement : float
        ``r`` of the patterns when ``rl`` is None, N m.
    resolution : int
        Grid points per axis (>= 3).
    extent : float, optional
        Half width of the square grid around the origin, m (default: the reachable region's,
        from a coarse scan).
    workers : int, optional
        Dask worker processes (:func:`~antibacklash.workspace.margin_map`).
    source : str, optional
        The robot or scenario file, recorded.

    Returns
    -------
    WorkspaceStudy

    Raises
    ------
    ArgumentError
        A bad acceleration, orientation range, resolution, extent or slice.
    BoundsError
        Limits that are not finite, or an ``rl`` beyond them.
    """
    accels = np.atleast_1d(np.asarray(accel, dtype=float))
    boxes = [required_box(robot, a, alpha) for a in accels]
    if isinstance(resolution, bool) or not isinstance(resolution, int) or resolution < 3:
        raise ArgumentError(f"resolution: expected grid points per axis >= 3, got {resolution!r}")
    if psi_range is not None:
        lo, hi = (float(v) for v in psi_range)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi) or psi_samples < 2:
            raise ArgumentError(f"psi_range: expected LO < HI (rad) and at least 2 samples, got "
                                f"{psi_range!r} with {psi_samples!r}")
        psis = np.linspace(lo, hi, psi_samples)
    else:
        if not math.isfinite(psi):
            raise ArgumentError(f"psi: expected a finite angle (rad), got {psi!r}")
        psis = np.array([float(psi)])
    names = [c.name for c in robot.task]
    if z is None:
        zs = None
    else:
        zs = np.atleast_1d(np.asarray(z, dtype=float))
        if "z" not in names:
            raise ArgumentError(f"z: robot {robot.name!r} has no coordinate z (task "
                                f"{', '.join(names)}); its map is over x and y")
        if not np.all(np.isfinite(zs)) or (len(zs) > 1 and not np.all(np.diff(zs) > 0)):
            raise ArgumentError(f"z: expected finite heights in increasing order (m), got {z!r}")
    if extent is None:
        extent = reach_extent(robot, psis, zs)
    elif not (math.isfinite(extent) and extent > 0):
        raise ArgumentError(f"extent: expected a half width > 0 (m), got {extent!r}")
    xs = np.linspace(-extent, extent, resolution)
    ys = np.linspace(-extent, extent, resolution)
    heights: list[float | None] = [None] if zs is None else [float(v) for v in zs]
    grid = np.stack([np.stack([slice_poses(robot, xs, ys, psi=float(p), z=h) for h in heights])
                     for p in psis])                                   # (npsi, nz, ny, nx, m)
    start = time.perf_counter()
    shape = (len(accels), *grid.shape[1:-1])
    margin = np.empty(shape)
    drive = np.empty(shape, dtype=np.intp)
    bound = np.empty(shape, dtype=np.int8)
    pattern = np.empty(shape, dtype=np.intp)
    reachable: np.ndarray = np.ones(grid.shape[1:-1], dtype=bool)
    patterns = np.empty((0, robot.n))
    maps = margin_maps(robot, grid, boxes, lo=lb, hi=ub, rl=rl, velocity=velocity,
                       requirement=requirement, workers=workers)
    for k, mm in enumerate(maps):
        worst = np.argmin(np.where(mm.reachable, mm.margin, np.inf), axis=0)[None]
        margin[k] = np.take_along_axis(mm.margin, worst, axis=0)[0]
        drive[k] = np.take_along_axis(mm.drive, worst, axis=0)[0]
        bound[k] = np.take_along_axis(mm.bound, worst, axis=0)[0]
        pattern[k] = np.take_along_axis(mm.pattern, worst, axis=0)[0]
        reachable = np.asarray(mm.reachable.all(axis=0))
        patterns = mm.patterns
    for arr, empty in ((margin, np.nan), (drive, -1), (bound, 0), (pattern, -1)):
        arr[:, ~reachable] = empty
    seconds = time.perf_counter() - start
    squeeze = zs is None                                            # planar: no slice axis
    if squeeze:
        margin, drive, bound, pattern = (a[:, 0] for a in (margin, drive, bound, pattern))
        reachable = reachable[0]
    limits = DriveBounds(None, lb, ub, n=robot.n)
    return WorkspaceStudy(robot=robot, x=xs, y=ys, z=zs, psi=psis, accel=accels,
                          alpha=0.0 if alpha is None else float(alpha),
                          velocity=None if velocity is None else np.broadcast_to(
                              np.asarray(velocity, dtype=float), (robot.m,)).copy(),
                          lb=np.array(limits.lb), ub=np.array(limits.ub),
                          rl=None if rl is None else np.asarray(rl, dtype=float),
                          requirement=float(requirement), margin=margin, drive=drive,
                          bound=bound, pattern=pattern, patterns=patterns, reachable=reachable,
                          seconds=seconds, source=source)

