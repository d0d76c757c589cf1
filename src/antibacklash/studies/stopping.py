"""Stopping a study at a safe point on Ctrl-C (SIGINT) or SIGTERM, keeping what finished.

:func:`stop_signals` installs, in the main thread, handlers that only note the signal; the
simulation asks ``stop()`` every 100 samples and ends its run there as partial, and the study
then raises :class:`~antibacklash.errors.RunsInterrupted` with every result so far (and the
signal, so that the command line exits with 130 or 143).

A study's result (:class:`StudyResult`) carries that interruption as data: ``interrupted`` and
``signum``, and :meth:`StudyResult.interruption` rebuilds the exception, so that a writer
(:func:`antibacklash.reporting.writing.write_then_reraise`) writes what finished and then
re-raises it.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, fields
from typing import Any

from ..errors import RunsInterrupted
from ..simulation.result import same_data

#: The signals that stop a study at its next safe point.
SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Stop:
    """The signals received so far; ``stop()`` tells a simulation to end at its next check."""

    def __init__(self) -> None:
        self.signals: list[int] = []

    def __call__(self) -> bool:
        return bool(self.signals)

    @property
    def signum(self) -> int | None:
        """The first signal received (None if none)."""
        return self.signals[0] if self.signals else None


@contextmanager
def stop_signals() -> Iterator[Stop]:
    """A :class:`Stop` fed by SIGINT and SIGTERM while the block runs (main thread only; in
    another thread it never stops), the previous handlers restored afterwards.

    Yields
    ------
    Stop
        Call it: True once a signal came.
    """
    stop = Stop()
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for sig in SIGNALS:
            previous[sig] = signal.signal(sig, lambda signum, frame: stop.signals.append(signum))
    try:
        yield stop
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class ComparedByData:
    """Equality by data and a short repr for a study's result dataclass (the
    :class:`StudyResult` classes and ``PlanStudy``)."""

    def __eq__(self, other) -> bool:
        """The same data, field by field (``antibacklash.simulation.result.same_data``:
        arrays by value, every run's ``Result``, the scenario by
        its file form, the compute times left out)."""
        if type(other) is not type(self):
            return NotImplemented
        return all(same_data(getattr(self, f.name), getattr(other, f.name))
                   for f in fields(self))  # type: ignore[arg-type]  # a dataclass

    __hash__ = None  # type: ignore[assignment]  # mutable, compared by value

    def __repr__(self) -> str:
        return study_repr(self)


@dataclass(kw_only=True, eq=False, repr=False)  # ComparedByData's: by data, short
class StudyResult(ComparedByData):
    """What every study returns beside its runs: whether it was interrupted (Ctrl-C, SIGTERM)
    before every run finished, and by which signal."""

    #: Stopped before every run finished (the runs so far are kept).
    interrupted: bool = False
    #: The signal that stopped it (SIGINT or SIGTERM), None if unknown.
    signum: int | None = None

    @property
    def finished(self) -> Any:
        """What :class:`~antibacklash.errors.RunsInterrupted` holds for this study (its runs)."""
        raise NotImplementedError

    def interruption(self) -> RunsInterrupted:
        """The exception that stopped the study, to re-raise once what finished is written.

        Returns
        -------
        RunsInterrupted
        """
        return RunsInterrupted(self.finished, self.signum)


def study_repr(study) -> str:
    """A short description of a study result: its class, the scenario's source and robot, the
    number of each list field (runs, rows, plays) and the interruption mark, never the arrays.

    Parameters
    ----------
    study : dataclass instance
        A ``StudyResult`` or ``PlanStudy``.

    Returns
    -------
    str
    """
    parts = []
    scenario = getattr(study, "scenario", None)
    if scenario is not None:
        robot = getattr(scenario, "robot", None)
        source = getattr(scenario, "source", None)
        parts.append(f"scenario {source or 'default'}")
        if robot is not None:
            parts.append(f"{getattr(robot, 'n', '?')}-drive robot")
    for f in fields(study):
        value = getattr(study, f.name)
        if f.name in ("scenario", "interrupted", "signum"):
            continue
        if isinstance(value, list):
            shown = (", ".join(f"{v:g}" for v in value) if value and len(value) <= 6
                     and all(isinstance(v, (int, float)) for v in value) else None)
            parts.append(f"{f.name} [{shown}]" if shown is not None else
                         f"{len(value)} {f.name}")
    if getattr(study, "interrupted", False):
        parts.append("INTERRUPTED")
    return f"{type(study).__name__}({', '.join(parts)})"
