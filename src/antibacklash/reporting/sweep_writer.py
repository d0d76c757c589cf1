"""The sweep figure: metrics over the swept parameters.

The swept keys that take more than one value are split into numeric keys (ints and floats) and
categorical ones (strings, booleans, lists, tables). When the scenario holds several controllers,
the controller (``"IDC optimal"``) is one more categorical key.

* Two numeric keys forming a complete grid: one heatmap per metric (rows) and per combination of
  the categorical values (columns), with a colour scale shared along each row so panels compare
  directly; failed runs are hatched cells.
* Two numeric keys that are not a grid (random samples): the same panels as scatter plots of the
  two keys, coloured by the metric.
* One numeric key: the metric against it, one line per category.
* No numeric key: bars per category.
* More than two numeric keys (without ``[figure] x/y``): the metric against each numeric key
  (at most four), points coloured by category.

A per-drive metric (``sign_changes``, ``gap_crossings``, ``contact_loss_fraction``, ...) is shown
as its sum over the drives when its values are counts (integers), as the largest drive's value
otherwise. Those numbers, and the means of the rows that share a cell or a bar, come from
:mod:`antibacklash.studies.sweep.values`; this module draws and writes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LogNorm, Normalize
from matplotlib.figure import Figure

from ..errors import OutputError
from ..robot.units import canonical_document
from ..simulation.plot import save
from ..studies.sweep.values import cell_mean, written_name
from ..studies.sweep.values import metric_values as study_values
from .figures import in_effort_units
from .report import header

#: Heatmap columns beyond this many categories fall back to scatter plots.
MAX_PANELS = 8
_DONE = ("ok", "partial")


def _text(v) -> str:
    return json.dumps(v, sort_keys=True)


def _label(v) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, dict):
        return ", ".join(f"{k}={_label(x)}" for k, x in v.items())
    if isinstance(v, list):
        return "[" + ", ".join(_label(x) for x in v) + "]"
    return str(v)


def _numeric(values) -> bool:
    vals = [v for v in values if v is not None]
    return bool(vals) and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                              for v in vals)


def _distinct(values) -> list:
    out, seen = [], set()
    for v in values:
        t = _text(v)
        if t not in seen:
            seen.add(t)
            out.append(v)
    return out


def key_label(key: str) -> str:
    """An axis label for a swept key: its last part readable with its unit
    (``plant.backlash.play_arcmin`` -> ``plant.backlash: play [arcmin]``).

    Parameters
    ----------
    key : str
        A dotted scenario key.

    Returns
    -------
    str
    """
    head, _, last = key.rpartition(".")
    text = header(last)
    return f"{head}: {text}" if head else text


def metric_values(columns: list[str], rows: list[dict], name: str):
    """The values of metric ``name`` per row (float or None) and its axis label.

    Parameters
    ----------
    columns, rows, name
        As :func:`antibacklash.studies.sweep.values.metric_values`, which gives the values.

    Returns
    -------
    (list, str) or None
        None when the metric is not in the results.
    """
    got = study_values(columns, rows, name)
    if got is None:
        return None
    vals, how = got
    name = written_name(columns, name)  # its unit: peak_force_n for prismatic drives
    if how is None:
        return vals, header(name)
    label = header(name).replace(" per drive", "")
    return vals, f"{label}, {how} over the drives"


def _controller_label(r) -> str:
    ctl, ab = r.get("controller"), r.get("antibacklash")
    if ctl is None:
        return f"run {r.get('scenario_run')}"
    return f"{str(ctl).upper()} {ab}"


def sweep_figure(columns: list[str], rows: list[dict], keys: list[str], path=None, *,
                 metrics=None, x: str | None = None, y: str | None = None, log=None,
                 fig=None) -> Figure | None:
    """Draw the sweep figure (see the module docstring); save it to ``path`` when given.

    Parameters
    ----------
    columns, rows
        From :func:`~antibacklash.studies.sweep.read_results`.
    keys : list of str
        The swept keys.
    metrics : list of str, optional
        Metric names (default ``max_error_xy_mm``, ``energy_u2``); absent ones are left out
        with a note through ``log``.
    x, y : str, optional
        The two keys of the heatmap axes (default: the two numeric swept keys).
    log : callable, optional
        ``log(text)`` for notes.
    fig : matplotlib.figure.Figure, optional
        An empty figure (or subfigure) to draw into; default a new one (no pyplot state).

    Returns
    -------
    matplotlib.figure.Figure or None
        None when no run finished or no metric is present.
    """
    note = log or (lambda text: None)
    metrics = list(metrics or ("max_error_xy_mm", "energy_u2"))
    done_any = [r for r in rows if r.get("status") in _DONE]
    if not done_any:
        return None
    rows = [dict(r) for r in rows]
    cat_keys = []
    multi = len({r.get("scenario_run") for r in done_any}) > 1
    if multi:
        for r in rows:
            done = r.get("scenario_run") is not None
            r["controller run"] = _controller_label(r) if done else None
        cat_keys.append("controller run")
    varied = [k for k in keys if len(_distinct(r.get(k) for r in rows)) > 1]
    numeric = [k for k in varied if _numeric(r.get(k) for r in rows)]
    if x is not None and y is not None:
        axes = [x, y]
    else:
        axes = numeric if len(numeric) <= 2 else []
    if axes:
        cat_keys = [k for k in varied if k not in axes] + cat_keys
    else:
        cat_keys = [k for k in varied if k not in numeric] + cat_keys
    series = []
    for name in metrics:
        got = metric_values(columns, rows, name)
        if got is None:
            note(f"note: metric {name!r} is not in the results; left out of the figure")
            continue
        series.append(got)
    if not series:
        return None

    def cat_of(r):
        return tuple(_text(r.get(k)) for k in cat_keys)
    cats = _distinct(cat_of(r) for r in rows if not (multi and r.get("controller run") is None))
    cat_names = [", ".join(f"{k} = {_label(json.loads(t))}" if k != "controller run"
                           else _label(json.loads(t)) for k, t in zip(cat_keys, c)) or "all runs"
                 for c in cats]

    if fig is None:
        fig = Figure(layout="constrained")
        FigureCanvasAgg(fig)
    mode = _mode(rows, axes, numeric, cats, cat_of)
    if mode == "heatmap":
        _heatmaps(fig, rows, axes, series, cats, cat_names, cat_of)
    elif mode == "scatter2":
        _scatter2(fig, rows, axes, series, cats, cat_names, cat_of)
    elif mode == "lines":
        _lines(fig, rows, axes[0], series, cats, cat_names, cat_of)
    elif mode == "bars":
        _bars(fig, rows, series, cats, cat_names, cat_of)
    else:
        _scatter_each(fig, rows, numeric[:4], series, cats, cat_names, cat_of)
    n = sum(1 for r in done_any)
    fig.suptitle(f"Sweep over {', '.join(varied) or 'one point'}: {n} of {len(rows)} results "
                 "finished")
    # the drives' effort unit, as the columns name it (peak_force_n: N); the parameters' names
    # as the sweep file gives them
    in_effort_units(fig, canonical_document(dict.fromkeys(columns))[1], keys)
    if path is not None:
        save(fig, Path(path), dpi=150)
    return fig


def _mode(rows, axes, numeric, cats, cat_of) -> str:
    if len(axes) == 2:
        xs = _distinct(r.get(axes[0]) for r in rows)
        ys = _distinct(r.get(axes[1]) for r in rows)
        full = len(cats) <= MAX_PANELS
        for c in cats:
            pairs = {(_text(r.get(axes[0])), _text(r.get(axes[1]))) for r in rows if cat_of(r) == c}
            full = full and len(pairs) == len(xs) * len(ys)
        if full and len(xs) * len(ys) <= 400:
            return "heatmap"
        return "scatter2" if len(cats) <= MAX_PANELS else "each"
    if len(axes) == 1:
        return "lines"
    return "bars" if not numeric else "each"


def _sorted_values(values):
    vals = _distinct(values)
    try:
        return sorted(vals)
    except TypeError:
        return vals


def _norm(values):
    v = np.array([a for a in values if a is not None and math.isfinite(a)], dtype=float)
    if v.size == 0:
        return Normalize(0.0, 1.0)
    lo, hi = float(v.min()), float(v.max())
    if lo > 0 and hi / lo > 50:
        return LogNorm(lo, hi)
    if hi == lo:
        hi = lo + (abs(lo) or 1.0) * 1e-9
    return Normalize(lo, hi)


def _heatmaps(fig, rows, axes, series, cats, cat_names, cat_of):
    kx, ky = axes
    xs = _sorted_values(r.get(kx) for r in rows)
    ys = _sorted_values(r.get(ky) for r in rows)
    ncol = len(cats)
    fig.set_size_inches(max(4.6 * ncol, 6.0), 3.9 * len(series) + 0.6)
    grid = fig.add_gridspec(len(series), ncol)
    xi = {_text(v): i for i, v in enumerate(xs)}
    yi = {_text(v): i for i, v in enumerate(ys)}
    for m, (vals, label) in enumerate(series):
        norm = _norm(vals)
        mesh = None
        for c, cat in enumerate(cats):
            ax = fig.add_subplot(grid[m, c])
            z = np.full((len(ys), len(xs)), np.nan)
            failed = np.zeros_like(z, dtype=bool)
            acc: dict = {}
            for r, v in zip(rows, vals):
                if cat_of(r) != cat:
                    continue
                j, i = yi[_text(r.get(ky))], xi[_text(r.get(kx))]
                if r.get("status") in _DONE and v is not None:
                    acc.setdefault((j, i), []).append(v)
                else:
                    failed[j, i] = True
            for (j, i), got in acc.items():
                z[j, i] = cell_mean(got)
                failed[j, i] = False
            mesh = ax.pcolormesh(np.arange(len(xs) + 1) - 0.5, np.arange(len(ys) + 1) - 0.5,
                                 np.ma.masked_invalid(z), norm=norm, cmap="viridis",
                                 shading="flat")
            for j in range(len(ys)):
                for i in range(len(xs)):
                    if failed[j, i] and np.isnan(z[j, i]):
                        ax.add_patch(_hatch(i, j))
                        ax.text(i, j, "failed", ha="center", va="center", fontsize=7, color="0.2")
                    elif not np.isnan(z[j, i]) and len(xs) * len(ys) <= 144:
                        shade = norm(z[j, i])
                        ax.text(i, j, _cell(z[j, i]), ha="center", va="center", fontsize=7,
                                color="k" if np.ma.filled(shade, 0.0) > 0.6 else "w")
            ax.set_xticks(range(len(xs)), [_label(v) for v in xs], fontsize=8)
            ax.set_yticks(range(len(ys)), [_label(v) for v in ys], fontsize=8)
            ax.set_xlim(-0.5, len(xs) - 0.5)
            ax.set_ylim(-0.5, len(ys) - 0.5)
            ax.set_xlabel(key_label(kx))
            ax.set_ylabel(key_label(ky))
            ax.set_title(f"{label}\n{cat_names[c]}", fontsize=9)
        if mesh is not None:
            fig.colorbar(mesh, ax=fig.axes[-ncol:], label=label, shrink=0.9)


def _cell(v: float) -> str:
    if float(v).is_integer() and abs(v) < 1e6:
        return f"{v:.0f}"
    return f"{v:.3g}"


def _hatch(i, j):
    from matplotlib.patches import Rectangle

    return Rectangle((i - 0.5, j - 0.5), 1, 1, facecolor="0.85", hatch="//", edgecolor="0.5",
                     lw=0.0)


def _scatter2(fig, rows, axes, series, cats, cat_names, cat_of):
    kx, ky = axes
    ncol = len(cats)
    fig.set_size_inches(max(4.6 * ncol, 6.0), 3.9 * len(series) + 0.6)
    grid = fig.add_gridspec(len(series), ncol)
    for m, (vals, label) in enumerate(series):
        norm = _norm(vals)
        sc = None
        for c, cat in enumerate(cats):
            ax = fig.add_subplot(grid[m, c])
            pts = [(r.get(kx), r.get(ky), v, r.get("status") in _DONE)
                   for r, v in zip(rows, vals) if cat_of(r) == cat]
            good = [(a, b, v) for a, b, v, ok in pts if ok and v is not None]
            bad = [(a, b) for a, b, v, ok in pts if not ok or v is None]
            if good:
                a, b, v = map(np.array, zip(*good))
                sc = ax.scatter(a, b, c=v, norm=norm, cmap="viridis", s=36, edgecolors="k",
                                linewidths=0.3)
            if bad:
                a, b = zip(*bad)
                ax.scatter(a, b, marker="x", color="tab:red", s=30, label="failed")
                ax.legend(fontsize=7, loc="best")
            ax.set_xlabel(key_label(kx))
            ax.set_ylabel(key_label(ky))
            ax.grid(alpha=0.3)
            ax.set_title(f"{label}\n{cat_names[c]}", fontsize=9)
        if sc is not None:
            fig.colorbar(sc, ax=fig.axes[-ncol:], label=label, shrink=0.9)


def _lines(fig, rows, kx, series, cats, cat_names, cat_of):
    fig.set_size_inches(6.2 * len(series), 4.4)
    for m, (vals, label) in enumerate(series):
        ax = fig.add_subplot(1, len(series), m + 1)
        for c, cat in enumerate(cats):
            pts = sorted((r.get(kx), v) for r, v in zip(rows, vals)
                         if cat_of(r) == cat and r.get("status") in _DONE and v is not None)
            if pts:
                a, b = zip(*pts)
                ax.plot(a, b, "o-", ms=4, lw=1.2, label=cat_names[c])
            bad = [r.get(kx) for r, v in zip(rows, vals)
                   if cat_of(r) == cat and (r.get("status") not in _DONE or v is None)]
            if bad:
                for b in bad:
                    ax.axvline(b, color="tab:red", lw=0.8, ls=":")
        ax.set_xlabel(key_label(kx))
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if len(cats) > 1 or cat_names[0] != "all runs":
            ax.legend(fontsize=7, loc="best")


def _bars(fig, rows, series, cats, cat_names, cat_of):
    fig.set_size_inches(max(5.0, 1.2 * len(cats) + 2.0) * len(series), 4.6)
    for m, (vals, label) in enumerate(series):
        ax = fig.add_subplot(1, len(series), m + 1)
        heights = []
        for cat in cats:
            got = [v for r, v in zip(rows, vals)
                   if cat_of(r) == cat and r.get("status") in _DONE and v is not None]
            heights.append(cell_mean(got))
        ax.bar(range(len(cats)), heights, color="tab:blue")
        ax.set_xticks(range(len(cats)), cat_names, rotation=30, ha="right", fontsize=7)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")


def _scatter_each(fig, rows, keys, series, cats, cat_names, cat_of):
    keys = keys or ["index"]
    fig.set_size_inches(4.4 * len(keys), 3.6 * len(series) + 0.6)
    grid = fig.add_gridspec(len(series), len(keys))
    for m, (vals, label) in enumerate(series):
        for j, k in enumerate(keys):
            ax = fig.add_subplot(grid[m, j])
            for c, cat in enumerate(cats[:10]):
                pts = [(r.get(k), v) for r, v in zip(rows, vals)
                       if cat_of(r) == cat and r.get("status") in _DONE and v is not None]
                if pts:
                    a, b = zip(*pts)
                    ax.scatter(a, b, s=14, label=cat_names[c])
            ax.set_xlabel(key_label(k))
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if m == 0 and j == 0 and (len(cats) > 1):
                ax.legend(fontsize=6, loc="best")


FIGURE_NAME = "sweep.png"


def write_sweep_figure(outcome, sweep, *, log=None):
    """Draw ``sweep.png`` of a finished sweep from its ``results.csv`` into ``outcome.out``.

    Subject to the sweep's ``[figure]`` table (``enabled``, ``metrics``, ``x``, ``y``). A figure
    problem is a note through ``log``, never an error: the results are the product. Never leaves
    the figure of earlier results. Sets and returns ``outcome.figure`` (None if none was drawn).
    A file that cannot be written (disk full) is the one error: an
    :class:`~antibacklash.errors.OutputError` (the earlier ``sweep.png`` stays whole).

    Parameters
    ----------
    outcome : SweepOutcome
        From :func:`~antibacklash.studies.sweep.run_sweep`.
    sweep : Sweep
    log : callable, optional
        ``log(text)`` for notes.

    Returns
    -------
    pathlib.Path or None

    Raises
    ------
    OutputError
        ``sweep.png`` cannot be written.
    """
    from ..studies.sweep import read_results

    note = log or (lambda text: None)
    out = Path(outcome.out)
    fig_path = None
    if sweep.figure.get("enabled", True) and outcome.ok + outcome.partial:
        columns, rows = read_results(outcome.results)
        try:
            drawn = sweep_figure(columns, rows, sweep.keys, out / FIGURE_NAME,
                                 metrics=sweep.figure.get("metrics"), x=sweep.figure.get("x"),
                                 y=sweep.figure.get("y"), log=note)
            fig_path = out / FIGURE_NAME if drawn is not None else None
        except OutputError:  # a full disk is no figure problem: the earlier sweep.png stays
            raise
        except Exception as exc:  # noqa: BLE001  (a figure problem is a note)
            note(f"note: sweep figure not written ({type(exc).__name__}: {exc})")
    if fig_path is None and (out / FIGURE_NAME).exists():
        (out / FIGURE_NAME).unlink()
    outcome.figure = fig_path
    return fig_path
