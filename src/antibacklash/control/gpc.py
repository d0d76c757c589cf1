"""Generalized predictive control (paper eq. (21)-(30), docs/design.md section 6)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import schema as sch
from ..allocation import Allocation, distribute
from ..allocation import qp as daqp_qp
from ..errors import ConfigError, InfeasibleAllocationError
from .base import (
    Controller,
    ControllerSettings,
    SettingField,
    gains,
    kind_weights,
    per_coordinate,
    pose_difference,
)


def _horizon(value, key: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ConfigError(key, "an integer >= 1", value)
    return int(value)


def _weights(value, key: str) -> np.ndarray:
    try:
        q = gains(value, key)
    except ConfigError:
        q = np.full(3, np.nan)
    if not (np.isfinite(q).all() and (q >= 0).all() and q.any()):
        raise ConfigError(key, "weights >= 0, not all zero (one, or one per task coordinate)",
                          value)
    return q


def _penalty(value, key: str) -> float:
    v = sch.number(value, key)
    if not v > 0:
        raise ConfigError(key, "a penalty > 0 (it makes G^T G + lam regular)", value)
    return v


@dataclasses.dataclass(frozen=True, eq=False)
class GPCSettings(ControllerSettings):
    """Settings of :class:`GPC`."""

    METHODS = ("none", "qp", "preload")
    of = "GPC"
    horizon: int = sch.setting(10, _horizon, "prediction horizon N, steps")
    q: np.ndarray = sch.setting((1.0, 1.0, 0.01), _weights,
                                "output weights Q = diag(q) for (x, y, psi), relative")
    lam: float = sch.setting(3e-12, _penalty, "torque penalty lambda, m^2 / (N m)^2")
    distribution: str = sch.setting("optimal", sch.one_of("optimal", "rate-qp", "barrier"),
                                    "distribution method of 'preload'")

    def check(self) -> None:
        super().check()
        if self.antibacklash == "qp" and self.unload_rate is not None:
            raise ConfigError("unload_rate", "no unload_rate with 'qp'", self.unload_rate,
                              message="has no effect with 'qp' (the paper's static box "
                                      "constraints on every move of the horizon); use 'preload'")


def horizon_matrix(horizon: int) -> np.ndarray:
    """T (N x N): T[i, j] = i - j + 1/2 for i >= j, else 0.

    With the model frozen over the horizon, the torque u(k+j) moves the pose at k+i+1 by
    delta^2 T[i, j] B u(k+j): half a step of constant acceleration, then i - j steps of the velocity
    it left. Hence G = delta^2 (T kron B) in eq. (22)-(23).
    """
    i, j = np.indices((horizon, horizon))
    return np.where(i >= j, i - j + 0.5, 0.0)


def shifted_active_set(x, lo, hi, n: int) -> np.ndarray:
    """DAQP's warm start for the next step: the bounds active at the solution ``x`` of this one
    (sense flags: 1 = active at the upper bound, 3 = active at the lower bound, 0 = free), moved
    one move (n torques) earlier, the last move repeated."""
    active = np.where(np.abs(x - lo) < 1e-9, 3, np.where(np.abs(x - hi) < 1e-9, 1, 0))
    return np.concatenate((active[n:], active[-n:])).astype(np.int32)


class GPC(Controller):
    r"""Generalized predictive control on the model linearised at the current state.

    Over the horizon the model is frozen at the measured state: X(k+1) = A X(k) + B_d u(k) + d
    with A = [[I, delta I], [0, I]], B_d = [delta^2/2 B; delta B], d = [-delta^2/2 f; -delta f]
    (eq. (21) plus its affine term), y = C X = pose. The N-step prediction (eq. (22)-(23)) is

        y_hat = G U + F,   G = delta^2 (T kron B),
        F_i = y + (i+1) delta y' - (i+1)^2 delta^2 / 2 f,   i = 0..N-1,

    (for the roll-pitch-yaw angles of a spatial task the predicted error ``F_i - w_i`` is
    ``(F_i - y) + (y - w_i)`` with ``y - w_i`` the SO(3) error in the rate space of the angles,
    :func:`~antibacklash.control.base.pose_difference`, not a difference of angles),
    the criterion (eq. (24)) J = sum_i (y_hat_i - w_i)^T Q (y_hat_i - w_i) + lam U^T U with w the
    reference poses of the next N samples, and (divided by delta^4, which changes no minimiser)

        H = (T^T T) kron (B^T Q B) + lam / delta^4 I,   g = G^T Q (F - w) / delta^4.

    ``antibacklash``:

    * ``"none"``: U = -H^-1 g (eq. (25)); the first torque is applied (receding horizon).
    * ``"qp"``: the paper's box-constrained QP (eq. (26)-(30)): every u(k+i) of the horizon within
      r_i <= u_i <= ub for s_i = +1 and lb <= u_i <= -r_i for s_i = -1, solved by DAQP with the
      previous active set, shifted by one step, as warm start.
    * ``"preload"`` (beyond the paper): the unconstrained torque plus the null-space term of the
      distribution rule ``distribution`` (``"optimal"``, ``"rate-qp"`` or ``"barrier"``); since
      B N = 0 the predicted motion is unchanged.

    Parameters
    ----------
    model : Robot
    settings : GPCSettings, optional
        Or its fields as keyword arguments (below).

    Other Parameters
    ----------------
    horizon : int
        Prediction horizon N (steps, default 10).
    q : float or (m,) array
        Output weights Q = diag(q) per task coordinate, 1/m^2 and 1/rad^2 relative (default
        from the coordinate kinds: 1 per position, 0.01 per angle, so [1, 1, 0.01] for
        (x, y, psi): 1 mrad weighs like 0.1 mm).
    lam : float
        Torque penalty lambda, m^2 / (N m)^2. The default 3e-12 makes the unconstrained GPC track
        the default path about as closely as the default IDC (bandwidth of the same order); much
        smaller values give a dead-beat-like law whose torques chatter.
    distribution : str
        The distribution method of ``"preload"``: ``"optimal"`` (default), ``"rate-qp"`` or
        ``"barrier"``.
    """

    name = "gpc"
    Settings = GPCSettings
    settings: GPCSettings
    METHODS = GPCSettings.METHODS

    horizon = SettingField()
    q = SettingField()
    lam = SettingField()

    def __init__(self, model, settings: GPCSettings | None = None, /, *, bounds=None, rl=None,
                 lb=None, ub=None, **params):
        super().__init__(model, settings, bounds=bounds, rl=rl, lb=lb, ub=ub, **params)
        st = self.settings
        #: The output weights, one per task coordinate (the default from the coordinate kinds:
        #: 1 per position, 0.01 per angle).
        self.weights = per_coordinate(st.q, model.task, "q", default=kind_weights)
        if st.antibacklash == "preload":
            self.method = st.distribution
        self._t = horizon_matrix(st.horizon)
        self._ttt = self._t.T @ self._t
        self._d, self._v = np.linalg.eigh(self._ttt)
        self._steps = np.arange(1, st.horizon + 1, dtype=float)[:, None]
        if st.antibacklash == "qp":
            self.bounds.check_boxes(purpose=" for the qp method")
        # DAQP takes large finite numbers for absent bounds.
        lo, hi = self.bounds.boxes
        self._box = (np.tile(np.maximum(lo, -daqp_qp.ABSENT), st.horizon),
                     np.tile(np.minimum(hi, daqp_qp.ABSENT), st.horizon))
        self._sense = None

    def reset(self, reference) -> None:
        super().reset(reference)
        reference = self.reference  # in the model's task coordinates
        self._sense = None
        idx = np.arange(self.settings.horizon)
        future = self._ref[0]  # the poses, followed by those of a cut reference's look-ahead
        self._future = lambda k: future[np.minimum(k + 1 + idx, len(future) - 1)]

    def _problem(self, k, pose, velocity):
        """B, S = B^T Q B (n x n) and the gradient g = G^T Q (F - w) / delta^4 as an n x N matrix
        (column j: block j), with which H = (T^T T) kron S + lam / delta^4 I."""
        d = self.period
        assert d is not None, "reset() binds a reference before step()"
        f, b = self.model.dynamics(pose, velocity)
        free = pose + self._steps * d * velocity - 0.5 * (self._steps * d) ** 2 * f  # F, (N, m)
        if self.orientation is None:
            r = (free - self._future(k)) / (d * d)                                # (F - w) / delta^2
        else:  # F - w = (F - y) + (y - w), y - w on SO(3) for the angles
            r = ((free - pose) - pose_difference(self._future(k), pose, self.orientation)) / (d * d)
        bq = b.T * self.weights                                                   # B^T Q, (n, m)
        return b, bq @ b, bq @ r.T @ self._t

    def _unconstrained_first(self, s, gm) -> np.ndarray:
        """First torque of U = -H^-1 g (eq. (25)) through the Kronecker eigen-structure of H.

        With T^T T = V D V^T (fixed) and S = W Sigma W^T: H^-1 = (V kron W) (D kron Sigma +
        lam/delta^4)^-1 (V kron W)^T, i.e. U = -W [(W^T g V) / (sigma_a d_b + rho)] V^T.
        """
        sigma, w = np.linalg.eigh(s)
        assert self.period is not None, "reset() binds a reference before step()"
        rho = self.settings.lam / self.period**4
        core = (w.T @ gm @ self._v) / (np.outer(sigma, self._d) + rho)
        return -(w @ (core @ self._v[0]))

    def step(self, k, pose, velocity) -> Allocation:
        st = self.settings
        b, s, gm = self._problem(k, pose, velocity)
        n = self.model.n
        u_free = self._unconstrained_first(s, gm)
        if st.antibacklash == "preload":
            return self.allocate(b, b @ u_free)
        base = distribute(b, b @ u_free, method="min-norm", bounds=self.bounds)
        if st.antibacklash == "none":
            return base
        m = n * st.horizon
        assert self.period is not None, "reset() binds a reference before step()"
        h = (self._ttt[:, None, :, None] * s[None, :, None, :]).reshape(m, m)
        h.flat[:: m + 1] += st.lam / self.period**4
        u = self._solve_qp(h, gm.T.reshape(-1))[:n]
        return Allocation.of(u, base.u1, base.N, base.N.T @ (u - base.u1), self.bounds, "qp",
                             base.rank, float(np.linalg.norm(b @ (u - u_free))))

    def _solve_qp(self, h, g):
        lo, hi = self._box
        m = lo.size
        sense = np.zeros(m, dtype=np.int32) if self._sense is None else self._sense
        x, exitflag = daqp_qp.solve(h, g, np.zeros((0, m)), hi, lo, sense)
        if exitflag < 1:
            raise InfeasibleAllocationError(f"GPC qp: DAQP found no solution (exit flag {exitflag})")
        self._sense = shifted_active_set(x, lo, hi, self.model.n)
        return x
