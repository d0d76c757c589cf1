"""What every path controller shares: the model, the antibacklash settings, the reference.

A controller is built once, :meth:`Controller.reset` binds it to a reference, and
:meth:`Controller.step` maps the measured state at sample k to the drive torques, returned as an
:class:`~antibacklash.allocation.Allocation` (``u``, the unconstrained torque ``u1`` the same step
would have had, ``y2``, ``feasible``, ``violation``).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from ..allocation import Allocation
from ..robot import HOME, Robot


def default_rl(robot: Robot, margin: float = 1.0) -> np.ndarray:
    """The requirement rl = margin * (sign pattern of the home null-space vector), N m.

    For a once-redundant robot an internal torque along the null-space vector n can push every
    drive to the side of zero given by the signs of n, so that is the natural requirement; the
    overall sign is chosen so that the last drive is positive. For the default robot this is the
    paper's rl = [-1, 1, -1, 1]. Other redundancies need an explicit ``rl``.
    """
    pattern = robot.null_sign_pattern(HOME)
    if pattern is None or not np.all(pattern):
        raise ValueError("rl: no default for this robot (needs redundancy 1 and a null-space vector "
                         "without zero entries at home); give rl explicitly")
    return margin * pattern * np.sign(pattern[-1])


def check_rl(rl, n: int) -> np.ndarray:
    """rl as a float array of n finite entries."""
    a = np.asarray(rl, dtype=float)
    if a.shape != (n,) or not np.isfinite(a).all():
        raise ValueError(f"rl: expected {n} finite values (rl_i = s_i r_i, N m), got {rl!r}")
    return a


def limits(value, n: int, name: str, default: float) -> np.ndarray:
    """A torque limit (scalar or n values) as an array of n entries, N m."""
    if value is None:
        return np.full(n, default)
    a = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
    if np.isnan(a).any():
        raise ValueError(f"{name}: expected a number or {n} numbers, got {value!r}")
    return a


class Controller(ABC):
    """Base of IDC, SMC and GPC.

    Parameters
    ----------
    model : Robot
        The controller's own model (may differ from the plant's robot: model mismatch).
    antibacklash : str
        Antibacklash method; the allowed names depend on the controller (``METHODS``).
    rl : array_like, optional
        Requirement per drive, rl_i = s_i r_i (N m). Default :func:`default_rl` (1 N m margin with
        the home null-space sign pattern). Used to measure feasibility even with ``"none"``.
    lb, ub : float or array_like, optional
        Hard torque limits (N m).
    unload_rate : float, optional
        Beyond the paper: the fastest rate (N m/s) at which a drive with a requirement may move
        its torque toward its bound. Each step then requires s_i u_i >= max(r_i,
        s_i u_i(k-1) - unload_rate * delta), still one interval per drive for y2. A commanded
        torque that drops by a step toward zero makes a compliant gear overshoot onto the other
        flank; limiting the drop (and raising the other drives through the null space instead)
        keeps the transmitted torque on its side. Default None: the paper's static requirement.
    """

    name = "controller"
    METHODS: tuple[str, ...] = ()

    def __init__(self, model: Robot, *, antibacklash: str = "none", rl=None, lb=None, ub=None,
                 unload_rate: float | None = None):
        if antibacklash not in self.METHODS:
            raise ValueError(f"antibacklash: {self.name.upper()} takes one of "
                             f"{', '.join(map(repr, self.METHODS))}, got {antibacklash!r}")
        if antibacklash == "paper" and model.redundancy != 1:
            raise ValueError(f"antibacklash: 'paper' (the paper's five steps) needs one redundant "
                             f"drive, this robot has {model.redundancy}; use 'optimal'")
        self.model = model
        self.antibacklash = antibacklash
        self.rl = default_rl(model) if rl is None else check_rl(rl, model.n)
        self.lb = None if lb is None else limits(lb, model.n, "lb", -np.inf)
        self.ub = None if ub is None else limits(ub, model.n, "ub", np.inf)
        if unload_rate is not None and not (np.isfinite(unload_rate) and unload_rate > 0):
            raise ValueError(f"unload_rate: expected a rate > 0 N m/s (or None), got {unload_rate!r}")
        self.unload_rate = None if unload_rate is None else float(unload_rate)
        self.reference = None
        self.period = None
        self._last_u = None

    def requirement(self) -> np.ndarray:
        """The requirement of this step: ``rl``, tightened by ``unload_rate`` when set."""
        if self.unload_rate is None or self._last_u is None or self.antibacklash == "none":
            return self.rl
        s = np.sign(self.rl)
        floor = np.maximum(np.abs(self.rl), s * self._last_u - self.unload_rate * self.period)
        return s * floor

    def applied(self, alloc: Allocation) -> Allocation:
        """Remember the torque of this step (for ``unload_rate``) and pass the allocation on."""
        self._last_u = alloc.u
        return alloc

    def reset(self, reference) -> None:
        """Bind to a reference (arrays ``pose``, ``velocity``, ``acceleration``, ``period``)."""
        self.reference = reference
        self.period = float(reference.period)
        self._ref = (reference.pose, reference.velocity, reference.acceleration, len(reference.t) - 1)
        self._last_u = None

    def desired(self, k: int):
        """(y_d, y_d', y_d'') at sample k, held at the last sample beyond the end."""
        pose, vel, acc, last = self._ref
        if k > last:
            k = last
        return pose[k], vel[k], acc[k]

    @abstractmethod
    def step(self, k: int, pose, velocity) -> Allocation:
        """Drive torques for sample k from the measured pose and velocity."""

    def describe(self) -> dict:
        """Parameters for reports (plain types)."""
        out = {"controller": self.name, "antibacklash": self.antibacklash,
               "rl": [float(v) for v in self.rl]}
        if self.unload_rate is not None:
            out["unload_rate"] = self.unload_rate
        return out
