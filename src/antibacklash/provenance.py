"""Where a number came from: the versions, the date and the command of an output.

:data:`__version__` is the one place of the package's version string: the installed
distribution's metadata (``pyproject.toml``), read with :mod:`importlib.metadata`.
:func:`provenance` is the ``provenance`` table of every ``summary.json``, ``result.json``,
``sweep.json`` and report: the versions of the package and of the libraries that compute the
numbers (NumPy, SciPy, Numba, DAQP, Dask), Python, the date (UTC, ISO 8601) and the command.
"""

from __future__ import annotations

import shlex
import sys
from datetime import UTC, datetime
from importlib import metadata

__all__ = ["DISTRIBUTIONS", "__version__", "provenance", "set_command"]

try:
    __version__: str = metadata.version("antibacklash")
except metadata.PackageNotFoundError:  # run from a source tree that is not installed
    __version__ = "0+unknown"

#: The distributions whose versions an output records (name in the table -> distribution).
DISTRIBUTIONS = {"numpy": "numpy", "scipy": "scipy", "numba": "numba", "daqp": "daqp",
                 "dask": "dask", "distributed": "distributed", "matplotlib": "matplotlib"}

_command: str | None = None


def set_command(argv: list[str] | None) -> None:
    """Record the command line of this process (the CLI calls it).

    Parameters
    ----------
    argv : list of str or None
        The command and its arguments; None forgets a recorded one.
    """
    global _command
    _command = None if argv is None else shlex.join(argv)


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def provenance() -> dict:
    """The provenance table of an output.

    Returns
    -------
    dict
        ``antibacklash`` (this package's version), ``versions`` (distribution -> version, None
        when not installed), ``python``, ``date`` (UTC, ISO 8601, seconds) and ``command`` (the
        command line recorded with :func:`set_command`, else this process's ``sys.argv``).
    """
    command = _command if _command is not None else shlex.join(sys.argv)
    return {"antibacklash": __version__,
            "versions": {name: _version(dist) for name, dist in DISTRIBUTIONS.items()},
            "python": sys.version.split()[0],
            "date": datetime.now(UTC).isoformat(timespec="seconds"),
            "command": command}
