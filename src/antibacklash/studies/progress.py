"""Progress bars of the studies: :mod:`tqdm.auto` (a widget in a notebook, text on a terminal),
off when the output is not a terminal unless asked for.

The lines a study reports (one per run) go through :mod:`logging`; the bar only counts. tqdm is
imported only for a bar that shows.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager


class _NoBar:
    """The bar that is not shown: counts nothing, prints nothing."""

    def update(self, n: int = 1) -> None:
        pass

    def set_postfix(self, **values) -> None:
        pass

    def close(self) -> None:
        pass


def shown(enabled: bool | None) -> bool:
    """Whether a bar shows.

    Parameters
    ----------
    enabled : bool or None
        True / False; None: whether stderr is a terminal.

    Returns
    -------
    bool
    """
    if enabled is not None:
        return bool(enabled)
    return hasattr(sys.stderr, "isatty") and sys.stderr.isatty()


def new_bar(total: int, desc: str, enabled: bool | None = None, unit: str = "run",
            initial: int = 0):
    """A progress bar over ``total`` items (close it when done).

    Parameters
    ----------
    total : int
        Items to count.
    desc : str
        The bar's label.
    enabled : bool, optional
        True: always shown; False: never; None (default): shown only when stderr is a terminal.
    unit : str
        What one item is.
    initial : int
        Items already done.

    Returns
    -------
    tqdm.tqdm or a bar that shows nothing
        With ``update(k)``, ``set_postfix(**values)`` and ``close()``.
    """
    if not shown(enabled):
        return _NoBar()
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, desc=desc, unit=unit, leave=False,
                file=sys.stderr, dynamic_ncols=True)


@contextmanager
def bar(total: int, desc: str, enabled: bool | None = None, unit: str = "run"):
    """:func:`new_bar` for the duration of a ``with`` block.

    Parameters
    ----------
    total, desc, enabled, unit
        As :func:`new_bar`.

    Yields
    ------
    tqdm.tqdm or a bar that shows nothing
    """
    progress = new_bar(total, desc, enabled, unit)
    try:
        yield progress
    finally:
        progress.close()


def tracking_text(m: dict) -> str:
    """The tracking error of a run for its progress line: ``max |e_xy| ... mm`` on the planar
    (x, y, psi) task, ``max |e_pos| ... mm`` over the position coordinates of another task
    (:data:`~antibacklash.simulation.metrics.TASK_METRICS`).

    Parameters
    ----------
    m : dict
        A run's metrics.

    Returns
    -------
    str
    """
    if "max_error_position_mm" in m:
        return f"max |e_pos| {m['max_error_position_mm']:.4f} mm"
    return f"max |e_xy| {m['max_error_xy_mm']:.4f} mm"
