"""Whether Numba's on-disk cache of the package's kernels is cold, and the notice that says so.

The robot's kernels (``robot/kernels.py``, ``@njit(cache=True)``) are compiled once per
installation, about 20 s, the first time the package is imported; afterwards Numba loads them
from its cache (the index files ``<module>.<function>-<line>.py<XY>.nbi`` in ``__pycache__``
beside the source, or under ``NUMBA_CACHE_DIR``, or Numba's per-user cache folder where the
package's folder is not writable), each holding Numba's version and a stamp of the source (its
SHA-256 since Numba 0.61) that must match for the cache to load. ``notice_if_cold``, called by the package's
``__init__`` before it imports the robot, prints one line to stderr when the cache is cold and
the process is the ``antibacklash`` command line without ``-q``/``--quiet`` (a library user's
process only logs it, at INFO). Like ``antibacklash.provenance``, this module stands outside
the layers and imports nothing of the package.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import logging
import os
import pickle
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


def _fresh(index: Path, source: Path) -> bool:
    """Whether a Numba index file is of the installed Numba and of the source as it is: Numba
    writes its version, then the pickled ``(stamp, overloads)``, the stamp a SHA-256 of the
    source (Numba >= 0.61) or its ``(mtime, size)`` (earlier)."""
    try:
        with index.open("rb") as fh:
            version = pickle.load(fh)
            stamp, _ = pickle.loads(fh.read())
    except FileNotFoundError:
        return False
    except Exception:  # a format this reading does not know: trust the file's presence
        return True
    try:
        if version != importlib.metadata.version("numba"):
            return False
    except importlib.metadata.PackageNotFoundError:
        return True
    if isinstance(stamp, bytes):
        return stamp == hashlib.sha256(source.read_bytes()).digest()
    st = source.stat()
    return tuple(stamp) == (st.st_mtime, st.st_size)


def cache_is_cold(source: Path = KERNEL_FILE, name: str = KERNEL_NAME) -> bool:
    """Whether Numba has no cache of kernel ``name`` of ``source`` that it would load.

    Parameters
    ----------
    source : pathlib.Path
        The kernel module's file (default the robot's kernels).
    name : str
        The kernel function's name.

    Returns
    -------
    bool
        True when no index file ``<stem>.<name>-*.py<XY>.nbi`` of this Python version, written
        by the installed Numba for the source as it is now, lies in one of Numba's cache
        folders (the compilation is ahead); False under ``NUMBA_DISABLE_JIT``.
    """
    if os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0"):
        return False  # nothing is compiled
    tag = f"py{sys.version_info.major}{sys.version_info.minor}"
    pattern = f"{source.stem}.{name}-*.{tag}.nbi"
    if not source.is_file():
        return False
    for folder in _cache_folders(source):
        if not folder.is_dir():
            continue
        hits = folder.glob(pattern) if folder.parent == source.parent else folder.rglob(pattern)
        try:
            if any(_fresh(p, source) for p in hits):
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
