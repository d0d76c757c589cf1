"""The one wrapper of the DAQP solver (Arnström, Bemporad, Axehill, IEEE TAC 67(8), 2022).

DAQP solves ``min 1/2 x^T H x + f^T x`` s.t. ``bl <= A x <= bu`` (and simple bounds on ``x``
where ``A`` has fewer rows than the bounds). It takes no infinite bound: a side at
:data:`ABSENT` (or beyond) is absent. The allocation's QPs in ``y2`` (:mod:`.rule`,
:mod:`.continuity`) and GPC's box-constrained QP (:mod:`antibacklash.control.gpc`) call it
through :func:`solve` and :func:`minimiser`, with the arguments each passed before.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ABSENT", "minimiser", "solve"]

#: DAQP's absent bound: a side at -/+ 1e30 or beyond is no constraint (DAQP_INF).
ABSENT = 1e30


def solve(H, f, A, bu, bl, sense, *, primal_tol: float | None = None) -> tuple[np.ndarray, int]:
    """``(x, exitflag)`` of ``daqp.solve(H, f, A, bu, bl, sense)``.

    Parameters
    ----------
    H : numpy.ndarray, shape (r, r)
        Hessian (positive definite).
    f : numpy.ndarray, shape (r,)
        Linear term.
    A : numpy.ndarray, shape (m, r) or (0, r)
        Constraint rows (none: the bounds apply to ``x`` itself).
    bu, bl : numpy.ndarray, shape (m,)
        Upper and lower bounds, :data:`ABSENT` where there is none.
    sense : numpy.ndarray of int, shape (m,)
        DAQP's constraint flags (0: free; a warm start marks the active set).
    primal_tol : float, optional
        DAQP's primal feasibility tolerance (its default when not given).

    Returns
    -------
    (numpy.ndarray, int)
        The solution and DAQP's exit flag (> 0: solved).
    """
    import daqp

    if primal_tol is None:
        x, _fval, exitflag, _info = daqp.solve(H, f, A, bu, bl, sense)
    else:
        x, _fval, exitflag, _info = daqp.solve(H, f, A, bu, bl, sense, primal_tol=primal_tol)
    return np.asarray(x, dtype=float), int(exitflag)


def minimiser(H, f, A, bu, bl, sense, *, primal_tol: float | None = None) -> np.ndarray | None:
    """The solution of :func:`solve` where DAQP solved the problem and it is finite, else None.

    Parameters
    ----------
    H, f, A, bu, bl, sense, primal_tol
        As in :func:`solve`.

    Returns
    -------
    numpy.ndarray or None
    """
    x, exitflag = solve(H, f, A, bu, bl, sense, primal_tol=primal_tol)
    if exitflag > 0 and np.isfinite(x).all():
        return x
    return None
