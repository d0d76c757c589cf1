"""Whether Numba's on-disk cache of the package's kernels is cold, and the notice that says so.

The robot's kernels (``robot/kernels.py``, ``@njit(cache=True)``) are compiled once per
installation, about 20 s, the first time the package is imported; afterwards Numba loads them
from its cache (the index files ``<module>.<function>-<line>.py<XY>.nbi`` in ``__pycache__``
beside the source, or under ``NUMBA_CACHE_DIR``, or Numba's per-user cache folder where the
package's folder is not writable). ``notice_if_cold``, called by the package's
``__init__`` before it imports the robot, prints one line to stderr when the cache is cold and
the process is the ``antibacklash`` command line without ``-q``/``--quiet`` (a library user's
process only logs it, at INFO). Like ``antibacklash.provenance``, this module stands outside
the layers and imports nothing of the package.
"""

from __future__ import annotations

import logging
import os
import sys
from pathlib import Path

#: The one line printed before the first compilation.
NOTICE = "antibacklash: compiling kernels, once per installation, about 20 s"

#: The kernel whose cache tells: the robot's dynamics, compiled eagerly at import (its
#: signatures are given), so it is in the cache after any first run.
KERNEL_FILE = Path(__file__).resolve().parent / "robot" / "kernels.py"
KERNEL_NAME = "dynamics_packed"

logger = logging.getLogger("antibacklash")


def _cache_folders(source: Path) -> list[Path]:
    folders = [source.parent / "__pycache__"]
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        folders.append(Path(env))
    cache_home = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    folders.append(Path(cache_home) / "numba")
    return folders


def cache_is_cold(source: Path = KERNEL_FILE, name: str = KERNEL_NAME) -> bool:
    """Whether Numba has no cache of kernel ``name`` of ``source`` newer than the source.

    Parameters
    ----------
    source : pathlib.Path
        The kernel module's file (default the robot's kernels).
    name : str
        The kernel function's name.

    Returns
    -------
    bool
        True when no index file ``<stem>.<name>-*.py<XY>.nbi`` of this Python version, at least
        as new as the source, lies in one of Numba's cache folders (the compilation is ahead).
    """
    tag = f"py{sys.version_info.major}{sys.version_info.minor}"
    pattern = f"{source.stem}.{name}-*.{tag}.nbi"
    try:
        stamp = source.stat().st_mtime
    except OSError:
        return False
    for folder in _cache_folders(source):
        if not folder.is_dir():
            continue
        hits = folder.glob(pattern) if folder.parent == source.parent else folder.rglob(pattern)
        try:
            if any(p.stat().st_mtime >= stamp for p in hits):
                return False
        except OSError:
            continue
    return True


def _is_command_line(argv: list[str]) -> bool:
    """The ``antibacklash`` script or ``python -m antibacklash`` (whose ``argv[0]`` is ``-m``
    while the package is imported to locate ``__main__``)."""
    if not argv:
        return False
    if argv[0] == "-m":
        return True
    first = Path(argv[0])
    return first.stem == "antibacklash" or (first.name == "__main__.py"
                                            and first.parent.name == "antibacklash")


def notice_if_cold(argv: list[str] | None = None, stream=None) -> bool:
    """Say, once, before the kernels compile that they compile (``NOTICE``).

    Parameters
    ----------
    argv : list of str, optional
        The process's arguments (default ``sys.argv``): the line is printed for the command
        line only, and not with ``-q`` or ``--quiet``.
    stream : file, optional
        Where to print (default ``sys.stderr``).

    Returns
    -------
    bool
        Whether the cache was cold (the notice printed or logged).
    """
    argv = sys.argv if argv is None else argv
    if not cache_is_cold():
        return False
    if _is_command_line(argv) and not {"-q", "--quiet"} & set(argv[1:]):
        print(NOTICE, file=sys.stderr if stream is None else stream, flush=True)
    else:
        logger.info(NOTICE)
    return True
