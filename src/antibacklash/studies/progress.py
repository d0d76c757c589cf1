"""Progress bars of the studies: :mod:`tqdm.auto` (a widget in a notebook, text on a terminal),
off when the output is not a terminal unless asked for.

The lines a study reports (one per run) go through :mod:`logging`; the bar only counts.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager


@contextmanager
def bar(total: int, desc: str, enabled: bool | None = None, unit: str = "run"):
    """A progress bar over ``total`` items, closed on leaving the block.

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

    Yields
    ------
    tqdm.tqdm
        Call ``update(k)`` as items finish.
    """
    from tqdm.auto import tqdm

    disable = None if enabled is None else not enabled
    with tqdm(total=total, desc=desc, unit=unit, disable=disable, leave=False,
              file=sys.stderr, dynamic_ncols=True) as progress:
        yield progress
