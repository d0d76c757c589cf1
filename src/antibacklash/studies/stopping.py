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
from dataclasses import dataclass
from typing import Any

from ..errors import RunsInterrupted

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


@dataclass(kw_only=True)
class StudyResult:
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
