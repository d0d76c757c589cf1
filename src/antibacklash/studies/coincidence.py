"""Runs whose tracking errors coincide: a line drawn on another would hide it (the tracking
figures draw such a run as a wide pale band and say by how much the two differ).

The error curves are the position error's norm ``|e_p|`` (mm; ``|e_xy|`` for the n-RRR) and
each angle error (mrad; ``e_psi``). Two runs coincide when every curve differs by at most
``tol`` of its peak: ``max |a - b| <= tol max(max |a|, max |b|)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Coincidence", "coincidences", "error_curves"]


def error_curves(result) -> tuple[np.ndarray, np.ndarray]:
    """The position error's norm (mm) and the angle errors (mrad, flattened) of a run.

    Parameters
    ----------
    result : Result
        A run (its ``error`` and ``task``).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``|e_p|`` per sample, mm, and the angle errors, mrad (empty for a task without angles).
    """
    e = result.error
    task = getattr(result, "task", ())
    if not task:
        return np.hypot(e[:, 0], e[:, 1]) * 1e3, e[:, 2] * 1e3
    pos = np.array([c.kind == "position" for c in task])
    return np.linalg.norm(e[:, pos], axis=1) * 1e3, (e[:, ~pos] * 1e3).ravel()


def _coincide(a, b, tol: float) -> bool:
    """Every curve of ``a`` within ``tol`` of its peak of ``b``'s (empty curves coincide)."""
    return all(len(x) == len(y) and (len(x) == 0 or np.max(np.abs(x - y)) <= tol * max(
        np.max(np.abs(x)), np.max(np.abs(y)), 1e-300)) for x, y in zip(a, b))


@dataclass(frozen=True)
class Coincidence:
    """Run ``run`` lies on the earlier run ``on``: their curves differ by at most
    ``difference`` of ``on``'s peak (0: exactly)."""

    run: int
    on: int
    difference: float


def coincidences(results, tol: float = 0.01) -> list[Coincidence]:
    """Each run that lies on an earlier one (the first such), and by how much they differ.

    Parameters
    ----------
    results : sequence of Result
        The runs, in drawing order.
    tol : float
        The largest difference that counts as coinciding, a fraction of the peak.

    Returns
    -------
    list of Coincidence
        One per run that coincides with an earlier one, in order.
    """
    curves = [error_curves(res) for res in results]
    out = []
    for j in range(len(results)):
        on = next((k for k in range(j) if _coincide(curves[k], curves[j], tol)), None)
        if on is None:
            continue
        diff = max((float(np.max(np.abs(x - y)) / max(np.max(np.abs(x)), 1e-300))
                    for x, y in zip(curves[on], curves[j]) if len(x)), default=0.0)
        out.append(Coincidence(j, on, diff))
    return out
