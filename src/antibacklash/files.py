"""Output files that are whole or absent, and output folders one command writes at a time.

Every file the package writes goes through :func:`replacing` (or :func:`write_text`, built on
it): the content is written under a temporary name in the same folder and moved to its name with
:func:`os.replace`, which is atomic, so a full disk, an exceeded quota, a read-only or a foreign
folder (``ENOSPC``, ``EDQUOT``, ``EROFS``, ``EACCES``, ``EPERM``, ...) leaves the earlier file as
it was and no half-written one under its name. :func:`output_error` turns the system's
:class:`OSError` into an :class:`~antibacklash.errors.OutputError` that names the file and the
cause in one line.

:func:`lock_folder` gives a command the folder to itself: an exclusive, non-blocking
``flock`` on ``<folder>/.antibacklash.lock`` (the holder's pid and command are written into the
file for the message). A second command refuses at once
(:class:`~antibacklash.errors.FolderBusyError`); the kernel drops the lock when its process
ends, however it ends, so a crashed command never leaves a folder locked. Within one process
the lock is re-entrant (a command's folder, then the writer of its result). Without
:mod:`fcntl` (Windows) folders are not locked. On a network file system the lock is as good
as its ``flock`` (NFS v4 honours it).
"""

from __future__ import annotations

import errno as _errno
import hashlib
import os
import secrets
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import FolderBusyError, OutputError

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows: folders are not locked
    fcntl = None  # type: ignore[assignment]

LOCK_NAME = ".antibacklash.lock"
#: The errors of an exhausted or closed resource (what the tests inject at every write site).
RESOURCE_ERRNOS = tuple(getattr(_errno, name) for name in
                        ("ENOSPC", "EDQUOT", "EROFS", "EACCES", "EPERM", "EFBIG", "EMFILE")
                        if hasattr(_errno, name))


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def reason(exc: OSError) -> str:
    """The system's words for an OS error, with its symbolic name (``No space left on device,
    ENOSPC``).

    Parameters
    ----------
    exc : OSError

    Returns
    -------
    str
    """
    text = exc.strerror or str(exc) or type(exc).__name__
    name = _errno.errorcode.get(exc.errno or -1)
    return f"{text}, {name}" if name else text


def output_error(path, exc: OSError, note: str = "", *, resumable: bool = False) -> OutputError:
    """The one-line :class:`~antibacklash.errors.OutputError` of an OS error writing ``path``.

    Parameters
    ----------
    path : path-like
        The file being written (the error's own file name is used when it names another one).
    exc : OSError
    note : str
        What was kept.
    resumable : bool
        Whether a sweep can continue.

    Returns
    -------
    OutputError
    """
    return OutputError(str(path), reason(exc), exc.errno, note, resumable=resumable)


def fsync_dir(folder) -> None:
    """Flush a folder's entries (a rename into it) to the disk; best effort.

    Parameters
    ----------
    folder : path-like
    """
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextmanager
def replacing(path, *, fsync: bool = True) -> Iterator[Path]:
    """Write a file whole or not at all: yields a temporary path in the file's folder (same
    suffix, so writers that choose the format by suffix work), which replaces ``path`` when the
    block ends without an error; on any error the temporary file is removed and ``path`` is left
    as it was. An :class:`OSError` becomes an :class:`~antibacklash.errors.OutputError` naming
    ``path``.

    Parameters
    ----------
    path : path-like
        The file.
    fsync : bool
        Flush the file and its folder to the disk before and after the rename.

    Yields
    ------
    pathlib.Path
        Where to write.

    Raises
    ------
    OutputError
        The file or its temporary could not be written (disk full, read-only, ...).
    """
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.{secrets.token_hex(4)}.tmp{path.suffix}")
    try:
        try:
            yield tmp
            if fsync and tmp.exists():
                fd = os.open(tmp, os.O_RDONLY)
                try:
                    os.fsync(fd)
                finally:
                    os.close(fd)
            if tmp.exists():
                os.chmod(tmp, 0o666 & ~_umask())  # mkstemp-like writers would leave 0600
                os.replace(tmp, path)
        except OSError as exc:
            raise output_error(path, exc) from None
    finally:
        try:
            tmp.unlink()
        except FileNotFoundError:
            pass
        except OSError:  # a read-only folder: nothing was made there
            pass
    if fsync:
        fsync_dir(path.parent)


def write_text(path, text: str, *, fsync: bool = True) -> Path:
    """Write a whole UTF-8 text file through :func:`replacing`.

    Parameters
    ----------
    path : path-like
    text : str
    fsync : bool
        Flush to the disk (see :func:`replacing`).

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    OutputError
        When it cannot be written.
    """
    path = Path(path)
    with replacing(path, fsync=fsync) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
    return path


def sha256(path, chunk: int = 1 << 20) -> str:
    """The SHA-256 digest of a file, hex.

    Parameters
    ----------
    path : path-like
    chunk : int
        Bytes read at a time.

    Returns
    -------
    str
    """
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(chunk), b""):
            h.update(block)
    return h.hexdigest()


def sha256_text(text: str) -> str:
    """The SHA-256 digest of a text's UTF-8 bytes, hex.

    Parameters
    ----------
    text : str

    Returns
    -------
    str
    """
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


# ------------------------------------------------------------------------------ folder lock
_held: dict[str, list] = {}  # resolved folder -> [fd, count]
_held_lock = threading.Lock()


class FolderLock:
    """The lock of one output folder, held by this process (:func:`lock_folder`)."""

    def __init__(self, folder: Path, key: str):
        self.folder = folder
        self._key = key
        self._released = False

    def release(self) -> None:
        """Give the lock back (the last holder in this process unlocks the file)."""
        if self._released:
            return
        self._released = True
        with _held_lock:
            entry = _held.get(self._key)
            if entry is None:
                return
            entry[1] -= 1
            if entry[1] <= 0:
                del _held[self._key]
                try:
                    if fcntl is not None:
                        fcntl.flock(entry[0], fcntl.LOCK_UN)
                finally:
                    os.close(entry[0])

    def __enter__(self) -> FolderLock:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def lock_folder(folder, command: str = "") -> FolderLock:
    """Take the folder's lock for this process, at once or not at all.

    Parameters
    ----------
    folder : path-like
        An existing folder.
    command : str
        Written into the lock file, for the message another command prints.

    Returns
    -------
    FolderLock
        Release it (or use it as a context manager); the process's end releases it too.

    Raises
    ------
    FolderBusyError
        Another process holds it (the message names its pid and command).
    OutputError
        The lock file cannot be made (a read-only folder, ...).
    """
    folder = Path(folder)
    key = str(folder.resolve())
    with _held_lock:
        if key in _held:
            _held[key][1] += 1
            return FolderLock(folder, key)
        file = folder / LOCK_NAME
        try:
            fd = os.open(file, os.O_RDWR | os.O_CREAT, 0o666)
        except OSError as exc:
            raise output_error(file, exc) from None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                try:
                    holder = os.pread(fd, 4096, 0).decode("utf-8", "replace").strip()
                finally:
                    os.close(fd)
                if exc.errno not in (_errno.EWOULDBLOCK, _errno.EAGAIN, _errno.EACCES):
                    raise output_error(file, exc) from None
                who = f" ({holder})" if holder else ""
                raise FolderBusyError(
                    f"{folder}: another antibacklash command is writing this folder{who}; "
                    "wait for it to end or choose another output folder") from None
        try:  # who holds it, for the message of the next one (best effort: a full disk)
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"pid {os.getpid()}: {command or 'antibacklash'}".encode(), 0)
        except OSError:
            pass
        _held[key] = [fd, 1]
        return FolderLock(folder, key)


def held() -> frozenset[str]:
    """The folders whose locks this process holds (resolved paths).

    Returns
    -------
    frozenset of str
    """
    with _held_lock:
        return frozenset(_held)


def release_all(keep: frozenset[str] = frozenset()) -> None:
    """Release every folder lock this process holds but those of ``keep`` (the end of a
    command: the locks it took).

    Parameters
    ----------
    keep : frozenset of str
        :func:`held` before the command.
    """
    with _held_lock:
        entries = [entry for key, entry in _held.items() if key not in keep]
        for key in [key for key in _held if key not in keep]:
            del _held[key]
    for fd, _ in entries:
        try:
            if fcntl is not None:
                fcntl.flock(fd, fcntl.LOCK_UN)
        finally:
            os.close(fd)
