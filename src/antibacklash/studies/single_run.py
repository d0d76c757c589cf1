"""One run of a scenario, simulated: the run ``antibacklash animate`` draws.

:func:`choose_run` picks the run (given, else the first with antibacklash), :func:`single_run`
checks the path and simulates it.
"""

from __future__ import annotations

import logging
import warnings

from ..errors import AnimationError

logger = logging.getLogger(__name__)

__all__ = ["choose_run", "single_run"]


def choose_run(scenario, run: int | None = None) -> int:
    """The index of the run to animate: ``run``, else the first run with antibacklash, else 0.

    Parameters
    ----------
    scenario : Scenario
    run : int, optional

    Returns
    -------
    int

    Raises
    ------
    AnimationError
        An index outside the scenario's runs.
    """
    n = len(scenario.runs)
    if run is not None:
        if isinstance(run, bool) or not isinstance(run, int) or not 0 <= run < n:
            raise AnimationError(f"run: expected a run index 0..{n - 1} of the scenario, "
                                 f"got {run!r}")
        return run
    for i, spec in enumerate(scenario.runs):
        if spec.get("antibacklash", "none") != "none":
            return i
    return 0


def single_run(scenario, run: int | None = None, *, log=None):
    """Simulate run ``run`` of a scenario (default :func:`choose_run`), its path checked for
    reachability first (an unreachable path raises
    :class:`~antibacklash.errors.UnreachablePoseError`); ``log(text)`` (default this module's
    logger) reports what is simulated.

    Parameters
    ----------
    scenario : Scenario
    run : int, optional
        Index of the run.
    log : callable, optional

    Returns
    -------
    (Result, int)
        The simulated run and its index (from 0; the log names the run by its number from 1,
        as the command line, the progress lines and the ``runs/`` folders do).
    """
    log = logger.info if log is None else log
    k = choose_run(scenario, run)
    spec = scenario.runs[k]
    scenario.check_reachable()
    log(f"simulating run {k + 1} ({spec['type'].upper()}, antibacklash "
        f"{spec.get('antibacklash', 'none')}): {len(scenario.reference.t)} samples")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        res = scenario.simulate(spec)
    if res.partial:
        log(f"note: the run stopped early ({res.message}); animating what was simulated")
    return res, k
