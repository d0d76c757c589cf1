r"""Designing an n-RRR for a larger backlash-free workspace (``antibacklash design-workspace``).

A design is a symmetric n-RRR (:class:`Design`): ``legs`` legs at equal angles, the base joints
on a circle of radius ``base_radius``, the platform anchors on a circle of radius
``platform_radius`` in the same directions, links ``l1`` (driven) and ``l2``, and an elbow
pattern. :func:`design_robot` builds its :class:`~antibacklash.robot.Robot` with the masses and
inertias scaled with the link lengths by one law, that of the default robot's links (uniform
rods):

.. math:: m_k = \rho_k l_k,\qquad c_k = l_k / 2,\qquad i_k = m_k l_k^2 / 12,\qquad
          \rho_1 = 2.0 / 0.45,\ \rho_2 = 1.5 / 0.45\ \mathrm{kg/m}

(the default's linear densities, read from :func:`~antibacklash.robot.default_parameters`), so
``Design()`` is exactly :meth:`Robot.default <antibacklash.robot.Robot.default>`. The platform
keeps the default's mass (the payload) and its inertia scales with the anchor radius squared,
``I_p = I_p0 (r_p / r_p0)^2`` (the default's 0.05 kg m^2 is ``m_p r_p0^2``: its mass at the
anchors); the drives (rotor inertia, the limits) are the same motors whatever the geometry.

The objective (:func:`backlash_free_area`) is the area of the platform positions (at ``psi``)
where the whole box of platform accelerations ``|x''|, |y''| <= a``, ``|psi''| <= alpha`` (at
rest) can be produced with every drive keeping the sign of ``rl`` within the limits: the grid
cells of :func:`antibacklash.workspace.margin_map` with margin >= 1, times the cell area, on a
grid of fixed cell size over the reachable region (:func:`reach_bound`). :func:`design_study`
maximises it over a :class:`DesignSpace` with SciPy's differential evolution (seeded, bounded,
integer ``legs`` and elbow pattern; the default design is a member of the first population, so
the best found is never worse than the default), and prices each design by the drive energy of
the antibacklash distribution along the paper's path (:func:`path_energy`, the existing
:func:`~antibacklash.allocation.sign_patterns`): the Pareto front of area against energy.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .. import schema as sch
from ..allocation import sign_patterns
from ..control import default_rl
from ..errors import ConfigError, RobotConfigError, UnreachablePoseError
from ..robot import Robot, default_parameters

__all__ = ["DESIGN_KEYS", "ELBOWS", "ENERGY_STEP", "AreaObjective", "Design", "DesignSearch",
           "DesignSpace", "DesignStudy", "Evaluation", "WorkspaceArea", "backlash_free_area",
           "design_robot", "design_study", "link_densities", "pareto_front", "path_energy",
           "read_design_options", "reach_bound"]

#: Elbow patterns: ``"same"`` every elbow +1 (the default's), ``"alternating"`` +1, -1, +1, ...
ELBOWS = ("same", "alternating")
#: The energy price samples the paper's path every ENERGY_STEP samples (10 ms of its 1 ms): the
#: sum is within 0.4 % of the 1 ms one on the default robot, eight times sooner.
ENERGY_STEP = 10
#: The continuous design parameters (m).
DESIGN_KEYS = ("base_radius", "l1", "l2", "platform_radius")


def link_densities() -> tuple[float, float]:
    """The linear densities of the default robot's links, ``rho_k = m_k / l_k`` (kg/m).

    Returns
    -------
    (float, float)
        ``rho_1``, ``rho_2``: 2.0 / 0.45 and 1.5 / 0.45 kg/m.
    """
    leg = default_parameters()["legs"][0]
    return leg["m1"] / leg["l1"], leg["m2"] / leg["l2"]


def _default_geometry() -> dict:
    d = default_parameters()
    leg = d["legs"][0]
    return {"base_radius": math.hypot(*leg["base"]), "l1": leg["l1"], "l2": leg["l2"],
            "platform_radius": math.hypot(*leg["anchor"]), "legs": len(d["legs"]),
            "start_angle": math.atan2(leg["base"][1], leg["base"][0])}


_DEFAULT = _default_geometry()


@dataclass(frozen=True)
class Design:
    """A symmetric n-RRR design (lengths in m); the defaults are the default 4-RRR's.

    Leg ``i`` (from 0) has its base at ``base_radius (cos a_i, sin a_i)`` and its anchor at
    ``platform_radius (cos a_i, sin a_i)`` with ``a_i = start_angle + 2 pi i / legs`` (the
    default's ``-3 pi / 4``); ``elbows`` is one of :data:`ELBOWS`.
    """

    base_radius: float = _DEFAULT["base_radius"]
    l1: float = _DEFAULT["l1"]
    l2: float = _DEFAULT["l2"]
    platform_radius: float = _DEFAULT["platform_radius"]
    legs: int = _DEFAULT["legs"]
    elbows: str = "same"

    def elbow_signs(self) -> list[int]:
        """The elbow of each leg (+1 or -1).

        Returns
        -------
        list of int
        """
        if self.elbows == "alternating":
            return [1 if i % 2 == 0 else -1 for i in range(self.legs)]
        return [1] * self.legs

    def robot(self) -> Robot:
        """The robot of this design (:func:`design_robot`).

        Returns
        -------
        Robot
        """
        return design_robot(self)

    def to_dict(self) -> dict:
        """Plain values (lengths in m).

        Returns
        -------
        dict
        """
        return asdict(self)


def design_robot(design: Design, *, name: str | None = None) -> Robot:
    r"""The n-RRR of ``design``, its masses and inertias scaled with the link lengths.

    Links are uniform rods of the default's linear densities (:func:`link_densities`):
    ``m_k = rho_k l_k`` (kg), ``c_k = l_k / 2`` (m), ``i_k = m_k l_k^2 / 12`` (kg m^2, about the
    centre of mass); the platform keeps the default's mass and scales its inertia with
    ``(r_p / r_p0)^2``; rotor inertia and gravity are the default's. At the default
    parameters this is :meth:`Robot.default <antibacklash.robot.Robot.default>`'s dictionary.

    Parameters
    ----------
    design : Design
    name : str, optional
        Default ``"<legs>-RRR design"``.

    Returns
    -------
    Robot

    Raises
    ------
    RobotConfigError
        A design whose legs cannot reach the home pose (0, 0, 0), or a length <= 0.
    """
    d = default_parameters()
    template = d["legs"][0]
    rho1, rho2 = link_densities()
    n = int(design.legs)
    if n < 3:
        raise RobotConfigError("legs", "at least 3 legs", n)
    legs = []
    for i, elbow in enumerate(design.elbow_signs()):
        a = _DEFAULT["start_angle"] + 2.0 * math.pi * i / n
        e = (math.cos(a), math.sin(a))
        m1, m2 = rho1 * design.l1, rho2 * design.l2
        legs.append({**template,
                     "base": [design.base_radius * e[0], design.base_radius * e[1]],
                     "anchor": [design.platform_radius * e[0], design.platform_radius * e[1]],
                     "l1": design.l1, "l2": design.l2, "m1": m1, "m2": m2,
                     "c1": design.l1 / 2.0, "c2": design.l2 / 2.0,
                     "i1": m1 * design.l1**2 / 12.0, "i2": m2 * design.l2**2 / 12.0,
                     "elbow": elbow})
    d["platform"]["inertia"] *= (design.platform_radius / _DEFAULT["platform_radius"]) ** 2
    d.update(name=name or f"{n}-RRR design", legs=legs)
    return Robot.from_dict(d)


def reach_bound(design: Design) -> float:
    r"""Half width (m) of a square about the origin that holds every reachable platform point
    at ``psi = 0``.

    At ``psi = 0`` leg ``i`` reaches the points within ``R = l1 + l2`` of ``c_i = A_i - p_i``,
    on a circle of radius ``d = |r_b - r_p|``. A point at distance ``rho`` lies within
    ``pi / n`` of the antipode of some ``c_i``, so ``rho^2 + d^2 + 2 rho d cos(pi / n) <= R^2``:

    .. math:: \rho \le -d \cos(\pi / n) + \sqrt{R^2 - d^2 \sin^2(\pi / n)} .

    Parameters
    ----------
    design : Design

    Returns
    -------
    float
        m; 0 when no point is reachable.
    """
    d = abs(design.base_radius - design.platform_radius)
    reach = design.l1 + design.l2
    w = math.pi / design.legs
    disc = reach**2 - (d * math.sin(w)) ** 2
    return max(0.0, -d * math.cos(w) + math.sqrt(disc)) if disc > 0 else 0.0


@dataclass(frozen=True)
class AreaObjective:
    """What the backlash-free area is measured for.

    ``accel`` (m/s^2) and ``angular`` (rad/s^2) the half widths of the required acceleration
    box (:func:`antibacklash.workspace.required_box`), at rest; drive limits ``lb``, ``ub``
    (N m); ``margin`` the sign margin ``|rl_i|`` (N m); ``pattern`` ``"home"`` (rl of
    :func:`~antibacklash.control.default_rl`, the best pattern at rest at home: the paper's
    [-1, 1, -1, 1] for the default) or ``"best"`` (the pattern of the largest area); ``psi``
    the platform orientation (rad); ``cell`` the grid's cell size (m).
    """

    accel: float = 5.0
    angular: float = 0.0
    lb: float = -40.0
    ub: float = 40.0
    margin: float = 1.0
    pattern: str = "home"
    psi: float = 0.0
    cell: float = 0.01

    def with_cell(self, cell: float) -> AreaObjective:
        """The same objective on another grid.

        Parameters
        ----------
        cell : float
            m.

        Returns
        -------
        AreaObjective
        """
        return AreaObjective(**{**asdict(self), "cell": cell})


@dataclass(frozen=True)
class WorkspaceArea:
    """The backlash-free area of one robot: ``area`` and ``reachable`` (m^2), the requirement
    ``rl`` (N m; None where the robot cannot keep signs), the grid ``x``, ``y`` (m) and its
    ``margin`` (NaN where unreachable), ``reason`` when the area is 0 for want of a robot or a
    pattern."""

    area: float
    reachable: float
    rl: np.ndarray | None
    x: np.ndarray
    y: np.ndarray
    margin: np.ndarray
    reason: str | None = None


def _grid(extent: float, cell: float) -> np.ndarray:
    k = max(1, int(math.ceil(extent / cell)))
    return cell * np.arange(-k, k + 1)


def _patterns(robot, objective: AreaObjective) -> list[np.ndarray]:
    if objective.pattern == "home":
        return [default_rl(robot, objective.margin, objective.lb, objective.ub)]
    signs = itertools.product((-1.0, 1.0), repeat=robot.n - 1)
    # at rest without gravity the zonotope of -rl is minus that of rl and the box is symmetric:
    # -rl keeps the same area, so the last drive's sign is fixed at +1
    flip = not np.any(robot.gravity)
    pats = ([np.array((*s, 1.0)) for s in signs] if flip else
            [np.array(s) for s in itertools.product((-1.0, 1.0), repeat=robot.n)])
    return [objective.margin * p for p in pats]


def backlash_free_area(robot, objective: AreaObjective | None = None, extent: float | None = None
                       ) -> WorkspaceArea:
    r"""The backlash-free area of ``robot`` at the required acceleration box.

    ``area = h^2 #{cells: margin >= 1}`` with the margin of
    :func:`antibacklash.workspace.margin_map` (the largest scale of the box ``|x''|, |y''| <= a``,
    ``|psi''| <= alpha`` that the zonotope of sign-keeping torques within ``lb``, ``ub`` holds,
    at rest, ``psi`` fixed), on the grid of cell size ``h`` over ``[-extent, extent]^2``;
    ``reachable = h^2 #{reachable cells}``. With ``pattern = "best"`` the largest area over
    the sign patterns.

    Parameters
    ----------
    robot : Robot
    objective : AreaObjective, optional
        Default :class:`AreaObjective` (5 m/s^2, +-40 N m, the home pattern).
    extent : float, optional
        Half width of the grid, m (default: the scan of the robot's reach,
        :func:`~antibacklash.studies.backlash_free.reach_extent`).

    Returns
    -------
    WorkspaceArea
    """
    from ..workspace import margin_map, required_box
    from .backlash_free import reach_extent, slice_poses

    ob = objective or AreaObjective()
    if extent is None:
        extent = reach_extent(robot, [ob.psi])
    xs = _grid(extent, ob.cell)
    box = required_box(robot, ob.accel, ob.angular)
    poses = slice_poses(robot, xs, xs, psi=ob.psi)
    try:
        patterns = _patterns(robot, ob)
    except ConfigError as exc:  # no redundancy, or no pattern at rest at home
        empty = np.full((len(xs), len(xs)), np.nan)
        return WorkspaceArea(0.0, math.nan, None, xs, xs, empty, reason=str(exc))
    best: WorkspaceArea | None = None
    for rl in patterns:
        mm = margin_map(robot, poses, box, lo=ob.lb, hi=ob.ub, rl=rl)
        margin = np.asarray(mm.margin, dtype=float)
        cell = ob.cell**2
        got = WorkspaceArea(float(np.sum(margin >= 1.0)) * cell,
                            float(np.sum(np.isfinite(margin))) * cell, rl, xs, xs, margin)
        if best is None or got.area > best.area:
            best = got
    assert best is not None
    return best


def path_energy(robot, rl, reference, lb=None, ub=None) -> tuple[float, float, bool]:
    """The drive energy of the antibacklash distribution along ``reference`` with the
    requirement ``rl``: ``E = sum_k ||u_k||^2 delta`` (N^2 m^2 s) of the ``"optimal"``
    distribution, and its ratio to the minimum-norm torques' (the energy price of
    antibacklash), from :func:`~antibacklash.allocation.sign_patterns` of that pattern alone.

    Parameters
    ----------
    robot : Robot
    rl : (n,) array_like or None
        N m; None: no requirement to price (NaN).
    reference : Reference
    lb, ub : float, optional
        N m.

    Returns
    -------
    (float, float, bool)
        ``E``, the ratio and whether the pattern is kept along the whole path (NaN, NaN,
        False where the robot does not reach the path).
    """
    if rl is None:  # a robot that keeps no pattern (no redundancy, no pattern at home)
        return math.nan, math.nan, False
    rl = np.asarray(rl, dtype=float)
    if not np.all(np.abs(np.sign(rl)) == 1.0):  # a drive without a sign to keep: no pattern
        return math.nan, math.nan, False
    try:
        ranked = sign_patterns(robot, reference, float(np.max(np.abs(rl))), lb, ub,
                               patterns=[np.sign(rl)])
    except UnreachablePoseError:
        return math.nan, math.nan, False
    for p in ranked:
        if np.array_equal(p.pattern, np.sign(rl)):
            return p.energy, p.ratio, p.feasible
    return math.nan, math.nan, False


# ------------------------------------------------------------------------- the design space
@dataclass(frozen=True)
class DesignSpace:
    """The parameters the search varies: ``ranges`` (name -> (low, high), m) of the
    continuous :data:`DESIGN_KEYS`, ``fixed`` (name -> value) for the others, ``legs``
    (low, high) (integers 3..6) and ``elbows`` (the patterns of :data:`ELBOWS` allowed)."""

    ranges: Mapping[str, tuple[float, float]] = field(default_factory=lambda: {
        "base_radius": (0.4, 1.0), "l1": (0.25, 0.8), "l2": (0.25, 0.8),
        "platform_radius": (0.05, 0.3)})
    fixed: Mapping[str, float] = field(default_factory=dict)
    legs: tuple[int, int] = (4, 4)
    elbows: tuple[str, ...] = ("same",)

    def names(self) -> list[str]:
        """The searched variables in order: the ranged lengths, then ``legs`` and ``elbows``
        where they vary.

        Returns
        -------
        list of str
        """
        out = [k for k in DESIGN_KEYS if k in self.ranges]
        if self.legs[0] != self.legs[1]:
            out.append("legs")
        if len(self.elbows) > 1:
            out.append("elbows")
        return out

    def bounds(self) -> tuple[list[tuple[float, float]], np.ndarray]:
        """The search box and which variables are integers.

        Returns
        -------
        (list of (float, float), numpy.ndarray of bool)
        """
        b: list[tuple[float, float]] = []
        integral = []
        for name in self.names():
            if name == "legs":
                b.append((float(self.legs[0]), float(self.legs[1])))
                integral.append(True)
            elif name == "elbows":
                b.append((0.0, float(len(self.elbows) - 1)))
                integral.append(True)
            else:
                b.append(tuple(self.ranges[name]))  # type: ignore[arg-type]
                integral.append(False)
        return b, np.array(integral)

    def design(self, x) -> Design:
        """The design of the search vector ``x``.

        Parameters
        ----------
        x : array_like
            One value per :meth:`names`.

        Returns
        -------
        Design
        """
        values: dict = {k: float(v) for k, v in self.fixed.items()}
        values.setdefault("legs", self.legs[0])
        values.setdefault("elbows", self.elbows[0])
        for name, v in zip(self.names(), x):
            if name == "legs":
                values["legs"] = int(round(float(v)))
            elif name == "elbows":
                values["elbows"] = self.elbows[int(round(float(v)))]
            else:
                values[name] = float(v)
        values["legs"] = int(values["legs"])
        return Design(**values)

    def encode(self, design: Design) -> np.ndarray:
        """The search vector of ``design``, clipped into the bounds.

        Parameters
        ----------
        design : Design

        Returns
        -------
        numpy.ndarray
        """
        b, _ = self.bounds()
        x = []
        for name, (lo, hi) in zip(self.names(), b):
            v = (design.legs if name == "legs" else
                 self.elbows.index(design.elbows) if name == "elbows" and design.elbows in
                 self.elbows else 0 if name == "elbows" else getattr(design, name))
            x.append(min(max(float(v), lo), hi))
        return np.array(x)


@dataclass(frozen=True)
class DesignSearch:
    """Settings of the differential evolution: ``seed``, ``maxiter`` (generations),
    ``popsize`` (population per variable, SciPy's), ``tol``, ``workers`` (processes; 1 here:
    on two cores a pool does not pay), ``final_cell`` (m: the grid on which the default and
    the best are measured for the report)."""

    seed: int = 1
    maxiter: int = 12
    popsize: int = 6
    tol: float = 0.0
    workers: int = 1
    final_cell: float = 0.005


@dataclass(frozen=True)
class Evaluation:
    """One design the search measured: its ``design``, ``area`` (m^2, on the search grid) and,
    for the Pareto figure, the drive ``energy`` (N^2 m^2 s) and ``ratio`` along the paper's path
    (NaN where it does not reach it or cannot keep its pattern there)."""

    design: Design
    area: float
    energy: float = math.nan
    ratio: float = math.nan


def _area_of(design: Design, objective: AreaObjective) -> WorkspaceArea | None:
    try:
        robot = design_robot(design)
    except RobotConfigError:
        return None
    return backlash_free_area(robot, objective, reach_bound(design) + objective.cell)


class _Negative:
    """``-area`` of a search vector (what differential evolution minimises); picklable."""

    def __init__(self, space: DesignSpace, objective: AreaObjective):
        self.space, self.objective = space, objective

    def __call__(self, x) -> float:
        got = _area_of(self.space.design(x), self.objective)
        return -(got.area if got is not None else 0.0)


class _Recorder:
    """A map-like ``workers`` for differential evolution that keeps every evaluation."""

    def __init__(self, workers: int, progress: Callable[[int, float], None] | None):
        self.workers, self.progress = workers, progress
        self.points: list[tuple[np.ndarray, float]] = []
        self._pool: Any = None

    def __call__(self, func, iterable: Iterable):
        xs = [np.array(x, dtype=float) for x in iterable]
        if self.workers > 1:
            if self._pool is None:
                from concurrent.futures import ProcessPoolExecutor
                self._pool = ProcessPoolExecutor(self.workers)
            values = list(self._pool.map(func, xs))
        else:
            values = [func(x) for x in xs]
        self.points += list(zip(xs, values))
        if self.progress is not None:
            self.progress(len(self.points), -min(v for _, v in self.points))
        return values

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()


def pareto_front(area, energy) -> np.ndarray:
    """Indices of the designs no other beats in both objectives (larger area, smaller energy),
    by increasing energy; designs with a NaN energy are left out.

    Parameters
    ----------
    area, energy : array_like, shape (k,)
        m^2 and N^2 m^2 s.

    Returns
    -------
    numpy.ndarray of int
    """
    a, e = np.asarray(area, float), np.asarray(energy, float)
    idx = [i for i in np.argsort(e, kind="stable") if np.isfinite(e[i])]
    front, best = [], -math.inf
    for i in idx:
        if a[i] > best:
            front.append(i)
            best = a[i]
    return np.array(front, dtype=int)


@dataclass
class DesignStudy:
    """The outcome of :func:`design_study`: the ``default`` and ``best`` designs, their areas on
    the final grid (:class:`WorkspaceArea`), every ``evaluations`` of the search, the
    ``pareto`` indices into it, the evaluation count ``nfev``, the search's wall-clock time
    ``seconds`` and the processor time of this process ``cpu_seconds`` (without workers'), the
    settings and the robot of the best design."""

    default: Design
    best: Design
    default_area: WorkspaceArea
    best_area: WorkspaceArea
    evaluations: list[Evaluation]
    pareto: np.ndarray
    nfev: int
    seconds: float
    objective: AreaObjective
    space: DesignSpace
    search: DesignSearch
    best_robot: Robot
    default_energy: tuple[float, float, bool]
    best_energy: tuple[float, float, bool]
    cpu_seconds: float = math.nan

    @property
    def improvement(self) -> float:
        """The best design's backlash-free area over the default's (final grid).

        Returns
        -------
        float
        """
        return (self.best_area.area / self.default_area.area if self.default_area.area > 0
                else math.inf)

    def search_area(self, design: Design) -> float | None:
        """The area (m^2, on the search grid) the search measured for ``design``.

        Parameters
        ----------
        design : Design

        Returns
        -------
        float or None
            None when the search did not evaluate it.
        """
        return next((e.area for e in self.evaluations if e.design == design), None)

    def document(self) -> dict:
        """``design.json``: parameters, areas (m^2), energies, evaluations and time.

        Returns
        -------
        dict
        """
        def area(w: WorkspaceArea) -> dict:
            return {"area_m2": w.area, "reachable_m2": _plain(w.reachable),
                    "rl": None if w.rl is None else [float(v) for v in w.rl]}

        def energy(e) -> dict:
            return {"energy_n2m2s": _plain(e[0]), "energy_ratio": _plain(e[1]),
                    "keeps_pattern": bool(e[2])}

        return {
            "objective": asdict(self.objective),
            "space": {"ranges": {k: list(v) for k, v in self.space.ranges.items()},
                      "fixed": dict(self.space.fixed), "legs": list(self.space.legs),
                      "elbows": list(self.space.elbows)},
            "search": asdict(self.search),
            "default": {"parameters": self.default.to_dict(), **area(self.default_area),
                        **energy(self.default_energy)},
            "best": {"parameters": self.best.to_dict(), **area(self.best_area),
                     **energy(self.best_energy)},
            "improvement": _plain(self.improvement),
            "evaluations": self.nfev,
            "time_s": self.seconds,
            "cpu_s": _plain(self.cpu_seconds),
            "pareto": [{"parameters": self.evaluations[i].design.to_dict(),
                        "area_m2": self.evaluations[i].area,
                        "energy_n2m2s": _plain(self.evaluations[i].energy)}
                       for i in self.pareto],
        }


def _plain(v: float):
    return None if not math.isfinite(v) else float(v)


def design_study(space: DesignSpace | None = None, objective: AreaObjective | None = None,
                 search: DesignSearch | None = None, *, reference=None,
                 progress: Callable[[int, float], None] | None = None) -> DesignStudy:
    r"""Maximise the backlash-free area over ``space`` by differential evolution.

    SciPy's :func:`~scipy.optimize.differential_evolution` minimises ``-area`` (m^2) of
    :func:`backlash_free_area` on the grid of ``objective.cell`` (``best1bin``, deferred
    updating, no polishing; ``legs`` and the elbow pattern integer variables), seeded by
    ``search.seed``, with the default design (clipped into the bounds) in the first
    population. Then the default and the best design are measured on the grid of
    ``search.final_cell``, and every evaluated design with an area > 0 is priced by
    :func:`path_energy` along ``reference`` (default: the paper's experiment's path), every
    :data:`ENERGY_STEP`-th sample, for the Pareto front of area against drive energy.

    Parameters
    ----------
    space : DesignSpace, optional
    objective : AreaObjective, optional
    search : DesignSearch, optional
    reference : Reference, optional
        The path of the energy price (default: ``load_scenario()``'s reference), sampled
        every :data:`ENERGY_STEP`-th sample.
    progress : callable, optional
        ``progress(evaluations, best_area)`` after every generation.

    Returns
    -------
    DesignStudy
    """
    from scipy.optimize import differential_evolution

    from ..scenario import load_scenario

    space = space or DesignSpace()
    ob = objective or AreaObjective()
    se = search or DesignSearch()
    default = Design()
    bounds, integral = space.bounds()
    start, cpu = time.perf_counter(), time.process_time()
    recorder = _Recorder(se.workers, progress)
    func = _Negative(space, ob)
    try:
        if bounds:
            result = differential_evolution(
                func, bounds, rng=se.seed, maxiter=se.maxiter, popsize=se.popsize, tol=se.tol,
                polish=False, init="latinhypercube", updating="deferred", workers=recorder,
                integrality=integral, x0=space.encode(default))
            best, nfev = space.design(result.x), int(result.nfev)
        else:  # nothing varies: the one design
            recorder(func, [np.zeros(0)])
            best, nfev = space.design([]), 1
    finally:
        recorder.close()
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    final = ob.with_cell(se.final_cell)
    default_area = _area_of(default, final)
    assert default_area is not None  # the default robot reaches home
    best_area = _area_of(best, final)
    if best_area is None:  # nothing scored: the first evaluated design that is a robot
        for x, _ in sorted(recorder.points, key=lambda p: p[1]):
            best = space.design(x)
            best_area = _area_of(best, final)
            if best_area is not None:
                break
        else:
            raise ConfigError("space", "a design space with robots that reach the home pose",
                              message="no evaluated design reaches the home pose (0, 0, 0); "
                                      "widen the link lengths' ranges")
    reference = reference if reference is not None else load_scenario().reference
    reference = reference[::ENERGY_STEP]
    evaluations, seen = [], set()
    for x, value in recorder.points:
        design = space.design(x)
        key = tuple(round(v, 9) if isinstance(v, float) else v for v in asdict(design).values())
        if key in seen:
            continue
        seen.add(key)
        ev = Evaluation(design, -value)
        if -value > 0:
            robot = design_robot(design)
            rl = (default_rl(robot, ob.margin, ob.lb, ob.ub) if ob.pattern == "home" else
                  backlash_free_area(robot, ob, reach_bound(design) + ob.cell).rl)
            e, r, kept = path_energy(robot, rl, reference, ob.lb, ob.ub)
            ev = Evaluation(design, -value, e if kept else math.nan, r if kept else math.nan)
        evaluations.append(ev)
    front = pareto_front([e.area for e in evaluations], [e.energy for e in evaluations])

    def energy(design: Design, rl) -> tuple[float, float, bool]:
        return path_energy(design_robot(design), rl, reference, ob.lb, ob.ub)

    return DesignStudy(default, best, default_area, best_area, evaluations, front, nfev,
                       seconds, ob, space, se, design_robot(best, name="design-workspace best"),
                       energy(default, default_area.rl), energy(best, best_area.rl), cpu)


# ------------------------------------------------------------------------------ options file
_OBJECTIVE_KEYS = tuple(AreaObjective.__dataclass_fields__)
_SEARCH_KEYS = tuple(DesignSearch.__dataclass_fields__)
_SPACE_KEYS = (*DESIGN_KEYS, "legs", "elbows")


def read_design_options(d: Mapping | None = None, *, source: str | None = None
                        ) -> tuple[DesignSpace, AreaObjective, DesignSearch]:
    """The design study's settings from an options document (``examples/design_workspace.toml``):
    ``[objective]`` (the fields of :class:`AreaObjective`), ``[space]`` (each of
    :data:`DESIGN_KEYS` a number, fixed, or ``[low, high]`` in m; ``legs`` an integer or
    ``[low, high]`` in 3..6; ``elbows`` a pattern or a list of :data:`ELBOWS`) and ``[search]``
    (the fields of :class:`DesignSearch`); every key optional.

    Parameters
    ----------
    d : mapping, optional
        The document (None: every default).
    source : str, optional
        Its file, named in errors.

    Returns
    -------
    (DesignSpace, AreaObjective, DesignSearch)

    Raises
    ------
    ConfigError
        An unknown key or a bad value, at its key path (``space.l1``).
    """
    try:
        return _read_options(d or {})
    except ConfigError as exc:
        raise (exc.with_source(source) if source else exc) from None


def _read_options(d: Mapping) -> tuple[DesignSpace, AreaObjective, DesignSearch]:
    sch.check_keys(d, (), ("objective", "space", "search"))
    ob_d, sp_d, se_d = (d.get(k, {}) for k in ("objective", "space", "search"))
    sch.check_keys(ob_d, (), _OBJECTIVE_KEYS, path="objective")
    sch.check_keys(sp_d, (), _SPACE_KEYS, path="space")
    sch.check_keys(se_d, (), _SEARCH_KEYS, path="search")
    ob: dict = {}
    for key in _OBJECTIVE_KEYS:
        if key not in ob_d:
            continue
        path = f"objective.{key}"
        if key == "pattern":
            ob[key] = sch.choice(ob_d[key], path, ("home", "best"))
        else:
            ob[key] = sch.number(ob_d[key], path, positive=key in ("cell", "margin"),
                                 nonnegative=key in ("accel", "angular"))
    objective = AreaObjective(**ob)
    for key, value in (("lb", -objective.lb), ("ub", objective.ub)):
        if not value > objective.margin:
            side = "< -margin" if key == "lb" else "> margin"
            raise ConfigError(f"objective.{key}", f"a limit {side} (a drive box on each side "
                              f"of 0 beyond the sign margin {objective.margin:g} N m)",
                              getattr(objective, key))
    default = DesignSpace()
    ranges, fixed = dict(default.ranges), {}
    for key in DESIGN_KEYS:
        if key not in sp_d:
            continue
        value, path = sp_d[key], f"space.{key}"
        if isinstance(value, (list, tuple)):
            lo, hi = sch.vector(value, path, 2)
            if not 0 < lo < hi:
                raise ConfigError(path, "[low, high] with 0 < low < high (m)", value)
            ranges[key] = (lo, hi)
        else:
            fixed[key] = sch.number(value, path, positive=True)
            ranges.pop(key)
    legs = sp_d.get("legs", list(default.legs))
    if isinstance(legs, (list, tuple)):
        if len(legs) != 2 or not all(isinstance(v, int) and not isinstance(v, bool)
                                     for v in legs) or not 3 <= legs[0] <= legs[1] <= 6:
            raise ConfigError("space.legs", "an integer or [low, high] in 3..6", legs)
        legs_range = (int(legs[0]), int(legs[1]))
    else:
        sch.choice(legs, "space.legs", (3, 4, 5, 6))
        legs_range = (int(legs), int(legs))
    elbows = sp_d.get("elbows", list(default.elbows))
    elbows = [elbows] if isinstance(elbows, str) else elbows
    if not isinstance(elbows, (list, tuple)) or not elbows:
        raise ConfigError("space.elbows", f"a pattern or a list of {', '.join(ELBOWS)}", elbows)
    for i, e in enumerate(elbows):
        sch.choice(e, f"space.elbows[{i}]", ELBOWS)
    space = DesignSpace(ranges, fixed, legs_range, tuple(dict.fromkeys(elbows)))
    se: dict = {}
    for key in _SEARCH_KEYS:
        if key not in se_d:
            continue
        path, value = f"search.{key}", se_d[key]
        if key in ("seed", "maxiter", "popsize", "workers"):
            if isinstance(value, bool) or not isinstance(value, int) or value < (
                    0 if key == "seed" else 1):
                raise ConfigError(path, "an integer >= " + ("0" if key == "seed" else "1"),
                                  value)
            se[key] = value
        else:
            se[key] = sch.number(value, path, positive=key == "final_cell", nonnegative=True)
    return space, objective, DesignSearch(**se)
