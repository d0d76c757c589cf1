"""Time laws ``s(t)`` along the path length: rest-to-rest motions over a distance ``D`` (m).

Both laws are piecewise polynomial in time. A :class:`Profile` stores phases ``k`` with duration
``T_k``, acceleration ``a_k`` at the phase start and constant jerk ``j_k``; inside phase ``k``
(``tau = t - t_k``, ``s_k``, ``v_k`` the state at the phase start, integrated exactly):

    s = s_k + v_k tau + a_k tau^2 / 2 + j_k tau^3 / 6,
    s' = v_k + a_k tau + j_k tau^2 / 2,    s'' = a_k + j_k tau,    s''' = j_k.

:func:`trapezoidal` (``v_max``, ``a_max``): accelerate at ``a_max``, cruise at ``v_max``, brake at
``a_max``. With ``D >= v_max^2 / a_max`` its duration is ``D / v_max + v_max / a_max``; for shorter
distances the cruise vanishes and the peak speed is ``sqrt(a_max D)`` (triangular profile).
The acceleration jumps at the phase switches.

:func:`smooth` (``v_max``, ``a_max``, ``j_max``): the jerk-limited 7-phase ("S-curve") law, jerk
``+j, 0, -j, 0, -j, 0, +j``; acceleration is continuous and ``|s'''| <= j_max``. Accelerating from
rest to a speed ``v`` with peak acceleration ``a_p = min(a_max, sqrt(v j_max))`` takes
``T_a = v / a_p + a_p / j_max`` and covers ``v T_a / 2``. If ``2 d_a(v_max) > D`` the peak speed
``v_p < v_max`` solves ``2 d_a(v_p) = D``:

    v_p = (-a^2/j + sqrt(a^4/j^2 + 4 a D)) / 2     if then v_p >= a^2 / j   (a_max reached),
    v_p = (D sqrt(j) / 2)^(2/3)                     otherwise              (a triangle).

Every profile starts and ends at rest; before ``t = 0`` and after its duration it holds
(``s = 0`` resp. ``s = D``, ``s' = s'' = 0``). Evaluation is right-continuous at phase switches.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from .. import schema as sch
from ..errors import PathConfigError

__all__ = ["TimeLaw", "Trapezoidal", "Smooth", "Tabulated", "Profile", "trapezoidal", "smooth"]


class Profile:
    """A rest-to-rest motion over ``distance`` made of constant-jerk phases.

    Parameters
    ----------
    durations, accelerations, jerks : sequence of float
        Per phase: duration (s), acceleration at its start (m/s^2) and constant jerk (m/s^3).
        Zero-length phases are dropped.
    distance : float
        Total distance (m); the final state is exactly ``(distance, 0, 0)``.
    """

    def __init__(self, durations, accelerations, jerks, distance: float):
        keep = [k for k, d in enumerate(durations) if d > 0.0]
        self.durations = np.array([durations[k] for k in keep], dtype=float)
        self.accelerations = np.array([accelerations[k] for k in keep], dtype=float)
        self.jerks = np.array([jerks[k] for k in keep], dtype=float)
        self.distance = float(distance)
        self.knots = np.concatenate(([0.0], np.cumsum(self.durations)))
        m = len(self.durations)
        self._s0 = np.zeros(m)
        self._v0 = np.zeros(m)
        s = v = 0.0
        for k in range(m):
            self._s0[k], self._v0[k] = s, v
            tau, a, j = self.durations[k], self.accelerations[k], self.jerks[k]
            s += v * tau + a * tau**2 / 2.0 + j * tau**3 / 6.0
            v += a * tau + j * tau**2 / 2.0

    @property
    def duration(self) -> float:
        """Motion time (s)."""
        return float(self.knots[-1])

    @property
    def peak_velocity(self) -> float:
        """Largest ``s'`` (m/s); ``s''`` keeps its sign inside a phase, so it lies at a switch."""
        return float(np.max(self._v0, initial=0.0))

    def evaluate(self, t):
        """``s``, ``s'``, ``s''``, ``s'''`` at times ``t`` (s), each shaped like ``t``.

        Parameters
        ----------
        t : float or array_like
            Times, s.

        Returns
        -------
        tuple of numpy.ndarray
            ``(s, s', s'', s''')``, m, m/s, m/s^2, m/s^3.
        """
        t = np.asarray(t, dtype=float)
        m = len(self.durations)
        if m == 0:
            z = np.zeros(t.shape)
            return z + self.distance, z.copy(), z.copy(), z.copy()
        k = np.clip(np.searchsorted(self.knots, t, side="right") - 1, 0, m - 1)
        tau = t - self.knots[k]
        a0, j = self.accelerations[k], self.jerks[k]
        v0, s0 = self._v0[k], self._s0[k]
        s = s0 + v0 * tau + a0 * tau**2 / 2.0 + j * tau**3 / 6.0
        v = v0 + a0 * tau + j * tau**2 / 2.0
        a = a0 + j * tau
        jerk = np.array(j, dtype=float)
        before = t < 0.0
        after = t >= self.duration
        rest = before | after
        s = np.where(before, 0.0, np.where(after, self.distance, np.clip(s, 0.0, self.distance)))
        v = np.where(rest, 0.0, v)
        a = np.where(rest, 0.0, a)
        jerk = np.where(rest, 0.0, jerk)
        return s, v, a, jerk

    def __repr__(self) -> str:
        return (f"Profile(distance={self.distance:.6g} m, duration={self.duration:.6g} s, "
                f"phases={len(self.durations)})")


class TimeLaw(ABC):
    """A rule that turns a distance ``D`` (m) into a rest-to-rest :class:`Profile`."""

    @abstractmethod
    def profile(self, distance: float) -> Profile:
        """The motion over ``distance`` (m, >= 0), starting and ending at rest.

        Parameters
        ----------
        distance : float
            Path length to travel, m (>= 0).

        Returns
        -------
        Profile
        """

    def profiles(self, distances) -> list[Profile]:
        """The motions over the sections of a path, in order: one per distance (m).

        A law of limits runs every section alike (:meth:`profile` of each distance); a
        :class:`Tabulated` law gives each section its own table, matched in order.

        Parameters
        ----------
        distances : sequence of float
            Lengths of the path's sections between stops, m (>= 0), in path order.

        Returns
        -------
        list of Profile
        """
        return [self.profile(d) for d in distances]

    def duration(self, distance: float) -> float:
        """Motion time over ``distance`` (s).

        Parameters
        ----------
        distance : float
            Path length to travel, m (>= 0).

        Returns
        -------
        float
            s.
        """
        return self.profile(distance).duration

    @abstractmethod
    def to_dict(self) -> dict:
        """The scenario-file form (``[law]`` table).

        Returns
        -------
        dict
            ``type`` and the law's limits.
        """

    @staticmethod
    def _distance(distance) -> float:
        return sch.number(distance, "distance", nonnegative=True, error=PathConfigError)


class Trapezoidal(TimeLaw):
    """Trapezoidal speed: ``|s'| <= v_max``, ``|s''| <= a_max`` (acceleration jumps).

    Phases (``t_a = v_p / a_max``, ``v_p = min(v_max, sqrt(a_max D))``,
    ``t_c = (D - v_p^2 / a_max) / v_p``): ``s'' = +a_max`` for ``t_a``, ``0`` for ``t_c``,
    ``-a_max`` for ``t_a``. Duration ``2 t_a + t_c``.
    """

    def __init__(self, v_max: float, a_max: float):
        self.v_max = sch.number(v_max, "v_max", positive=True, error=PathConfigError)
        self.a_max = sch.number(a_max, "a_max", positive=True, error=PathConfigError)

    def profile(self, distance: float) -> Profile:
        d = self._distance(distance)
        v, a = self.v_max, self.a_max
        vp = min(v, math.sqrt(a * d))
        if vp == 0.0:
            return Profile([], [], [], 0.0)
        ta = vp / a
        tc = max(d - vp * vp / a, 0.0) / vp
        return Profile([ta, tc, ta], [a, 0.0, -a], [0.0, 0.0, 0.0], d)

    def scaled(self, k: float) -> Trapezoidal:
        """This law run ``k`` times faster (``s_k(t) = s(k t)``): limits ``(k v, k^2 a)``.

        Parameters
        ----------
        k : float
            Speed-up factor (> 0).

        Returns
        -------
        Trapezoidal
        """
        return Trapezoidal(self.v_max * k, self.a_max * k**2)

    def to_dict(self) -> dict:
        return {"type": "trapezoidal", "v_max": self.v_max, "a_max": self.a_max}

    def __repr__(self) -> str:
        return f"trapezoidal(v_max={self.v_max!r}, a_max={self.a_max!r})"


class Smooth(TimeLaw):
    """Jerk-limited 7-phase law: ``|s'| <= v_max``, ``|s''| <= a_max``, ``|s'''| <= j_max``.

    Phases (``t_j = a_p / j_max``, ``t_ca = v_p / a_p - t_j``, cruise ``t_c``): jerk
    ``+j`` (``t_j``), ``0`` (``t_ca``), ``-j`` (``t_j``), ``0`` (``t_c``), ``-j`` (``t_j``),
    ``0`` (``t_ca``), ``+j`` (``t_j``). See the module notes for ``v_p`` and ``a_p``.
    """

    def __init__(self, v_max: float, a_max: float, j_max: float):
        self.v_max = sch.number(v_max, "v_max", positive=True, error=PathConfigError)
        self.a_max = sch.number(a_max, "a_max", positive=True, error=PathConfigError)
        self.j_max = sch.number(j_max, "j_max", positive=True, error=PathConfigError)

    def _accel_distance(self, v: float) -> float:
        """Distance to accelerate from rest to speed ``v`` (m)."""
        ap = min(self.a_max, math.sqrt(v * self.j_max))
        return 0.5 * v * (v / ap + ap / self.j_max) if v > 0 else 0.0

    def profile(self, distance: float) -> Profile:
        d = self._distance(distance)
        a, j = self.a_max, self.j_max
        if d == 0.0:
            return Profile([], [], [], 0.0)
        vp = self.v_max
        if 2.0 * self._accel_distance(vp) > d:
            b = a * a / j
            vp = 0.5 * (-b + math.sqrt(b * b + 4.0 * a * d))
            if vp < b:
                vp = (0.5 * d * math.sqrt(j)) ** (2.0 / 3.0)
        ap = min(a, math.sqrt(vp * j))
        tj = ap / j
        tca = max(vp / ap - tj, 0.0)
        tc = max(d - 2.0 * self._accel_distance(vp), 0.0) / vp
        return Profile(
            [tj, tca, tj, tc, tj, tca, tj],
            [0.0, ap, ap, 0.0, 0.0, -ap, -ap],
            [j, 0.0, -j, 0.0, -j, 0.0, j],
            d,
        )

    def scaled(self, k: float) -> Smooth:
        """This law run ``k`` times faster (``s_k(t) = s(k t)``): limits ``(k v, k^2 a, k^3 j)``
        (the S-curve's phases scale with ``1/k``).

        Parameters
        ----------
        k : float
            Speed-up factor (> 0).

        Returns
        -------
        Smooth
        """
        return Smooth(self.v_max * k, self.a_max * k**2, self.j_max * k**3)

    def to_dict(self) -> dict:
        return {"type": "smooth", "v_max": self.v_max, "a_max": self.a_max, "j_max": self.j_max}

    def __repr__(self) -> str:
        return f"smooth(v_max={self.v_max!r}, a_max={self.a_max!r}, j_max={self.j_max!r})"


def trapezoidal(v_max: float, a_max: float) -> Trapezoidal:
    """Trapezoidal-speed law: speed limit ``v_max`` (m/s), acceleration limit ``a_max`` (m/s^2).

    Parameters
    ----------
    v_max : float
        Speed limit, m/s (> 0).
    a_max : float
        Acceleration limit, m/s^2 (> 0).

    Returns
    -------
    Trapezoidal
    """
    return Trapezoidal(v_max, a_max)


def smooth(v_max: float, a_max: float, j_max: float) -> Smooth:
    """Jerk-limited S-curve law: ``v_max`` (m/s), ``a_max`` (m/s^2), ``j_max`` (m/s^3).

    Parameters
    ----------
    v_max : float
        Speed limit, m/s (> 0).
    a_max : float
        Acceleration limit, m/s^2 (> 0).
    j_max : float
        Jerk limit, m/s^3 (> 0).

    Returns
    -------
    Smooth
    """
    return Smooth(v_max, a_max, j_max)


class Tabulated(TimeLaw):
    """A law given as a table: per section of the path (in order, separated by stops), phases of
    constant acceleration ``(durations_k, accelerations_k)`` from rest to rest.

    What a time-optimal parameterisation produces (:func:`antibacklash.timing.fastest_law`): the
    profile of a section is exact (``s'`` at the phase ends follows from the durations and
    accelerations). A tabulated law belongs to its path: :meth:`profile` returns the section whose
    distance matches, and :meth:`profiles` (what a path's schedule asks for) gives the sections in
    order, so that two sections of the same length (a circle in two half turns with a stop
    between) each run their own table.

    Parameters
    ----------
    sections : sequence of (durations, accelerations, distance)
        Per section: phase durations (s), accelerations (m/s^2) and the section length (m).
    """

    def __init__(self, sections):
        self.sections = []
        for k, (durations, accelerations, distance) in enumerate(sections):
            d = np.asarray(durations, dtype=float)
            a = np.asarray(accelerations, dtype=float)
            if d.shape != a.shape or d.ndim != 1 or not (np.isfinite(d).all() and
                                                          np.isfinite(a).all() and (d >= 0).all()):
                raise PathConfigError(f"law.sections[{k}]", "durations >= 0 s and accelerations "
                                      "of one length")
            self.sections.append(Profile(d, a, np.zeros_like(d), float(distance)))
        if not self.sections:
            raise PathConfigError("law.sections", "at least one section")

    @staticmethod
    def _matches(prof: Profile, distance: float) -> bool:
        return abs(prof.distance - distance) <= 1e-9 * max(1.0, distance)

    def profile(self, distance: float) -> Profile:
        distance = self._distance(distance)
        for prof in self.sections:
            if self._matches(prof, distance):
                return prof
        raise self._foreign(distance)

    def profiles(self, distances) -> list[Profile]:
        """The table of each section, in order: the ``k``-th section of the path runs the
        ``k``-th table when the lengths match one to one; otherwise each distance takes the
        first table of its length not yet used (a table of one section of a longer path).

        Parameters
        ----------
        distances : sequence of float
            Lengths of the path's sections between stops, m, in path order.

        Returns
        -------
        list of Profile
        """
        distances = [self._distance(d) for d in distances]
        if len(distances) == len(self.sections) and all(
                self._matches(p, d) for p, d in zip(self.sections, distances)):
            return list(self.sections)
        free = list(self.sections)
        out = []
        for d in distances:
            k = next((i for i, p in enumerate(free) if self._matches(p, d)), None)
            if k is None:  # every table of this length is taken: share the first (as profile)
                out.append(self.profile(d))
            else:
                out.append(free.pop(k))
        return out

    def _foreign(self, distance: float) -> PathConfigError:
        return PathConfigError("law", "a table of this path",
                               message=f"the tabulated law has no section of length "
                                       f"{distance:.9g} m (it belongs to another path)")

    @property
    def duration_total(self) -> float:
        """Motion time over all its sections (s)."""
        return float(sum(p.duration for p in self.sections))

    def to_dict(self) -> dict:
        return {"type": "table", "sections": [
            {"distance": p.distance, "durations": p.durations.tolist(),
             "accelerations": p.accelerations.tolist()} for p in self.sections]}

    def __repr__(self) -> str:
        return (f"Tabulated(sections={len(self.sections)}, "
                f"duration={self.duration_total:.6g} s)")
