"""The numbers of the sweep figure, from the rows of ``results.csv``
(:func:`~antibacklash.studies.sweep.read_results`): a metric per row and the mean of the rows
that share a cell or a bar (:func:`antibacklash.reporting.sweep_figure` draws them).

A per-drive metric (``sign_changes``, ``gap_crossings``, ``contact_loss_fraction``, ...; columns
``name_1`` .. ``name_n``) is one number per row: the sum over the drives when its values are
counts (integers), the largest drive's value otherwise.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from ...robot.units import canonical_key


def written_name(columns: list[str], name: str) -> str:
    """The name a metric has in ``results.csv``: ``name`` itself, or the same metric named in
    another drives' effort unit (``min_margin_nm`` asked of a prismatic robot's results:
    ``min_margin_n``; :func:`~antibacklash.robot.units.canonical_key`), so a sweep file names
    its metrics in either form.

    Parameters
    ----------
    columns : list of str
        The columns of ``results.csv``.
    name : str
        A metric.

    Returns
    -------
    str
        The metric's name in ``columns`` (``name`` when no column is that metric).
    """
    bases = {c: c.rsplit("_", 1)[0] if c.rsplit("_", 1)[-1].isdigit() else c for c in columns}
    if name in columns or name in bases.values():
        return name
    want = canonical_key(name)[0]
    for c, base in bases.items():
        for cand in (c, base):
            if canonical_key(cand)[0] == want:
                return cand
    return name


def metric_values(columns: list[str], rows: list[dict], name: str
                  ) -> tuple[list[float | None], str | None] | None:
    """The values of metric ``name`` per row (float, None where absent or not a number) and how
    a per-drive metric was reduced (``"sum"``, ``"max"``; None for a metric of one column).

    Parameters
    ----------
    columns : list of str
        The columns of ``results.csv``.
    rows : list of dict
        Its rows.
    name : str
        A metric.

    Returns
    -------
    (list, str or None) or None
        None when the metric is not in the results.
    """
    name = written_name(columns, name)
    if name in columns:
        vals: list[float | None] = []
        for r in rows:
            v = r.get(name)
            vals.append(float(v) if isinstance(v, (int, float)) else None)
        return vals, None
    drive_cols = sorted((c for c in columns if c.startswith(name + "_")
                         and c[len(name) + 1:].isdigit()), key=lambda c: int(c[len(name) + 1:]))
    if not drive_cols:
        return None
    counts = all(isinstance(r.get(c), int) and not isinstance(r.get(c), bool)
                 for r in rows for c in drive_cols if r.get(c) is not None)
    vals = []
    for r in rows:
        got = [r.get(c) for c in drive_cols]
        if any(not isinstance(g, (int, float)) for g in got):
            vals.append(None)
        else:
            nums = cast(list[float], got)  # every entry a number (checked above)
            vals.append(float(sum(nums) if counts else max(nums)))
    return vals, "sum" if counts else "max"


def cell_mean(values) -> float:
    """The mean of the values of the rows that share a heatmap cell or a bar (NaN for none).

    Parameters
    ----------
    values : sequence of float

    Returns
    -------
    float
    """
    return float(np.mean(values)) if len(values) else float("nan")


def status_counts(rows: list[dict], statuses=("ok", "partial", "error")) -> dict[str, int]:
    """How many rows of ``results.csv`` have each status (the HTML report's overview).

    Parameters
    ----------
    rows : list of dict
        The rows of ``results.csv``.
    statuses : sequence of str
        The statuses counted.

    Returns
    -------
    dict
        Status -> number of rows.
    """
    return {s: sum(1 for r in rows if r.get("status") == s) for s in statuses}
