"""An output folder that never mixes two runs and never loses a complete one.

A command opens the folder with :class:`OutputFolder`. It takes the folder's lock
(:func:`antibacklash.files.lock_folder`: a second command refuses at once), names each file
through :meth:`OutputFolder.path` as it is written (a run's time series through
:meth:`OutputFolder.save_result`, in a sub-folder of ``runs/``), and :meth:`OutputFolder.close`
writes the manifest. The files are written into a staging folder inside the output folder
(``.antibacklash-staging/``) and moved into place when the folder is closed; until then the
folder holds the earlier run's files untouched, listed by its manifest. Closing removes the files
of the earlier manifest that this run did not write (so no stale figure of another run is left),
moves the new files in with :func:`os.replace` and writes ``manifest.json``: the command, whether
the run completed, a note (why not), the files, their SHA-256 digests, the package version and the
inputs (the scenario's file and digest). A write that fails (disk full, read-only: an
:class:`OSError`) is :meth:`OutputFolder.abort`: the staged files are removed and the earlier run's
folder stays as it was. :func:`listed` gives the files of a folder's manifest, which the HTML
report embeds, and :func:`changed_files` the files whose digest no longer matches.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
from pathlib import Path

from .. import files as _files
from ..errors import OutputError
from ..robot.units import effort_document, in_effort_units, verbatim_texts

MANIFEST = "manifest.json"
#: Where a folder's files are written before they are moved into place.
STAGING = ".antibacklash-staging"
logger = logging.getLogger(__name__)
_open: list[OutputFolder] = []  # the folders being written (aborted when their writer fails)


class OutputFolder:
    """The files one command writes into ``out``, recorded in its manifest.

    Parameters
    ----------
    out : path-like
        The folder (made if missing).
    command : str
        Recorded in the manifest.
    inputs : dict, optional
        What made the folder (the scenario's file and digest), recorded in the manifest.
    unit : str
        The effort unit of the robot's drives (``"N m"``, ``"N"``, ``"N m or N"``,
        :mod:`antibacklash.robot.units`): :meth:`write_document`, :meth:`write_text` and the
        figures (:func:`~antibacklash.reporting.writing.write_figure`) name it, leaving the
        user's texts of the documents written (:attr:`keep`) as they are.

    Attributes
    ----------
    keep : set of str
        The user's texts (the robot's name, files, the command line:
        :func:`~antibacklash.robot.units.verbatim_texts`) of the documents written so far,
        which no text of the folder rewrites.
    """

    def __init__(self, out, command: str, inputs: dict | None = None, unit: str = "N m"):
        self.out = Path(out)
        try:
            self.out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise _files.output_error(self.out, exc) from None
        self.command = command
        self.inputs = dict(inputs or {})
        self.unit = unit
        self.keep: set[str] = set()
        self.files: list[str] = []
        self.current = ""  # the file being written (named by an error without a file name)
        self._lock = _files.lock_folder(self.out, command)
        self.stage = self.out / STAGING
        self.closed = False
        self._digests: dict[str, str] = {}
        try:
            if self.stage.exists():  # a crashed run's: ours now that the folder is locked
                shutil.rmtree(self.stage)
            self.stage.mkdir()
        except OSError as exc:
            self._lock.release()
            raise _files.output_error(self.stage, exc) from None
        _open.append(self)

    def path(self, name: str) -> Path:
        """The path to write an output file of this run to (recorded in the manifest). It lies
        in the staging folder until :meth:`close` moves it to ``out / name``.

        Parameters
        ----------
        name : str
            Relative to the folder; may lie in a sub-folder (``runs/01_idc_none/result.npz``),
            which is made.

        Returns
        -------
        pathlib.Path
        """
        if name not in self.files:
            self.files.append(name)
        self.current = name
        file = self.stage / name
        if file.parent != self.stage:
            file.parent.mkdir(parents=True, exist_ok=True)
        return file

    def write_document(self, name: str, doc) -> Path:
        """Write a JSON document (a summary, a plan) in the folder's effort unit: its keys and
        sentences through :func:`~antibacklash.robot.units.effort_document` (``peak_force_n``
        for prismatic drives; a revolute robot's as they are).

        Parameters
        ----------
        name : str
            Relative to the folder (``summary.json``).
        doc : dict
            Plain types, canonical keys (``peak_torque_nm``).

        Returns
        -------
        pathlib.Path
            The staged file.
        """
        file = self.path(name)
        self.keep |= verbatim_texts(doc)
        file.write_text(json.dumps(effort_document(doc, self.unit, self.keep), indent=2))
        return file

    def write_text(self, name: str, text: str) -> Path:
        """Write a text (a Markdown summary) in the folder's effort unit
        (:func:`~antibacklash.robot.units.in_effort_units`), the user's texts of its documents
        (:attr:`keep`) as written.

        Parameters
        ----------
        name : str
            Relative to the folder (``summary.md``).
        text : str
            Written for revolute drives (N m, torque).

        Returns
        -------
        pathlib.Path
            The staged file.
        """
        file = self.path(name)
        file.write_text(in_effort_units(text, self.unit, self.keep))
        return file

    def save_result(self, name: str, result, robot=None) -> Path:
        """Write a run's time series into the sub-folder ``name``, recorded.

        Parameters
        ----------
        name : str
            The sub-folder, e.g. ``runs/02_idc_optimal``.
        result : Result
            Written by :meth:`Result.save <antibacklash.simulation.Result.save>`
            (``result.npz``, ``result.csv``, ``result.json``).
        robot : Robot, optional
            Recorded in ``result.json``.

        Returns
        -------
        pathlib.Path
            The sub-folder, where it will lie once the folder is closed.
        """
        for file in ("result.npz", "result.csv", "result.json"):
            self.path(f"{name}/{file}")
        self.current = f"{name}/"
        result.save(self.stage / name, robot=robot)
        logger.debug("wrote %s/result.npz, result.csv, result.json", self.out / name)
        return self.out / name

    def real(self, path) -> Path:
        """Where a staged path will lie (the name an error shows).

        Parameters
        ----------
        path : path-like

        Returns
        -------
        pathlib.Path
        """
        p = Path(path)
        try:
            return self.out / p.relative_to(self.stage)
        except ValueError:
            return p

    def close(self, *, complete: bool, note: str = "") -> None:
        """Move the files into place and write the manifest (atomically).

        Parameters
        ----------
        complete : bool
            Whether the run finished.
        note : str
            Why not (or anything a reader should know).

        Raises
        ------
        OutputError
            The manifest cannot be written (it then says the folder is incomplete).
        """
        if self.closed:
            self._write_manifest(complete, note, self._digests)
            return
        moving = False
        try:
            self._digests = {name: _files.sha256(self.stage / name) for name in self.files
                             if (self.stage / name).is_file()}
            previous = listed(self.out) or []
            # from here the folder mixes two runs until the last rename: the manifest says so
            self._write_manifest(False, "being moved into place", self._digests)
            moving = True
            self._remove_stale(previous)
            for name in self.files:
                staged = self.stage / name
                if staged.is_file():
                    target = self.out / name
                    target.parent.mkdir(parents=True, exist_ok=True)
                    os.replace(staged, target)
            self._write_manifest(complete, note, self._digests)
        except (OSError, OutputError) as exc:
            self.abort()
            where = exc.path if isinstance(exc, OutputError) else (exc.filename or self.out)
            kept = ("manifest.json marks the folder incomplete" if moving
                    else "the folder keeps the files it held before")
            if isinstance(exc, OutputError):
                raise OutputError(str(self.real(where)), exc.reason, exc.errno, kept) from None
            raise _files.output_error(self.real(where), exc, kept) from None
        except BaseException:
            self.abort()
            raise
        self.closed = True
        self._finish()

    def abort(self) -> None:
        """Remove the staged files (a failed write): the folder keeps what it held before."""
        if not self.closed:
            shutil.rmtree(self.stage, ignore_errors=True)
            self.closed = True
        self._finish()

    def _finish(self) -> None:
        if self in _open:
            _open.remove(self)
        if self.stage.exists():
            shutil.rmtree(self.stage, ignore_errors=True)
        self._lock.release()

    def _remove_stale(self, previous: list[str]) -> None:
        """The previous run's files this run does not write again."""
        root = self.out.resolve()
        mine = set(self.files)
        for name in previous:
            if name in mine:
                continue
            stale = (self.out / name).resolve()
            if stale.is_file() and stale.is_relative_to(root) and stale != root / MANIFEST:
                stale.unlink()
                for parent in stale.parents:  # the sub-folders it leaves empty (runs/...)
                    if parent == root or any(parent.iterdir()):
                        break
                    parent.rmdir()

    def _write_manifest(self, complete: bool, note: str, digests: dict) -> None:
        from ..provenance import __version__

        doc = {"command": self.command, "complete": complete, "note": note, "files": self.files,
               "sha256": digests, "version": __version__, "inputs": self.inputs}
        _files.write_text(self.out / MANIFEST, json.dumps(doc, indent=2))


def aborting_on_error(opened_before: int) -> None:
    """Abort the folders opened since ``len(_open)`` was ``opened_before`` (a writer failed).

    Parameters
    ----------
    opened_before : int
    """
    for folder in list(_open[opened_before:]):
        folder.abort()


def open_count() -> int:
    """How many folders are being written now (see :func:`aborting_on_error`).

    Returns
    -------
    int
    """
    return len(_open)


def error_of(exc: OSError | OutputError, opened_before: int) -> OutputError:
    """The one-line error of a failed write while a folder was written: it names the file (where
    it will lie, not its staged path) and the cause.

    Parameters
    ----------
    exc : OSError or OutputError
    opened_before : int
        :func:`open_count` before the writer started.

    Returns
    -------
    OutputError
    """
    folders = _open[opened_before:]
    filename = exc.path if isinstance(exc, OutputError) else exc.filename
    if filename:
        name = Path(filename)
        for folder in folders:
            name = folder.real(name)
    elif folders:
        folder = folders[-1]
        name = folder.out / folder.current if folder.current else folder.out
    else:
        name = Path("?")
    note = "the folder keeps the files it held before" if folders else ""
    if isinstance(exc, OutputError):
        return OutputError(str(name), exc.reason, exc.errno, exc.note or note)
    return _files.output_error(name, exc, note)


def read_manifest(folder) -> dict | None:
    """A folder's manifest document (None without a readable one).

    Parameters
    ----------
    folder : path-like

    Returns
    -------
    dict or None
    """
    try:
        doc = json.loads((Path(folder) / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) else None


def listed(folder) -> list[str] | None:
    """The files of a folder's manifest.

    Parameters
    ----------
    folder : path-like

    Returns
    -------
    list of str or None
        Relative paths; None without a readable manifest.
    """
    doc = read_manifest(folder)
    files = doc.get("files") if doc else None
    return [str(f) for f in files] if isinstance(files, list) else None


def changed_files(folder) -> list[str]:
    """The files of a folder's manifest that are missing or whose SHA-256 digest differs from the
    one recorded (a manifest without digests: none).

    Parameters
    ----------
    folder : path-like

    Returns
    -------
    list of str
        ``"name (changed)"`` or ``"name (missing)"``, in the manifest's order.
    """
    doc = read_manifest(folder) or {}
    digests = doc.get("sha256")
    if not isinstance(digests, dict):
        return []
    out = []
    for name, digest in digests.items():
        file = Path(folder) / str(name)
        if not file.is_file():
            out.append(f"{name} (missing)")
        elif _files.sha256(file) != digest:
            out.append(f"{name} (changed)")
    return out


def record(folder, name: str) -> bool:
    """Add a file written later into a folder (the HTML report) to the folder's manifest, with
    its digest, so that the next run there removes it with the rest of this run's files and
    ``report`` can tell whether it changed.

    Parameters
    ----------
    folder : path-like
        An output folder with a manifest.
    name : str
        The file, relative to the folder.

    Returns
    -------
    bool
        False when the folder has no readable manifest (nothing recorded).
    """
    folder = Path(folder)
    doc = read_manifest(folder)
    if doc is None or not isinstance(doc.get("files"), list):
        return False
    if name not in doc["files"]:
        doc["files"].append(name)
    if (folder / name).is_file():
        digests = doc.get("sha256")
        if not isinstance(digests, dict):
            digests = doc["sha256"] = {}
        digests[name] = _files.sha256(folder / name)
    _files.write_text(folder / MANIFEST, json.dumps(doc, indent=2))
    return True
