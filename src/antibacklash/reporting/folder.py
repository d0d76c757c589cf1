"""An output folder that never mixes two runs: ``manifest.json`` lists what this run wrote.

A command opens the folder with :class:`OutputFolder`: the files an earlier run listed in its
manifest are removed first (so no stale figure or summary of that run is left beside the new
ones), each file is named through :meth:`OutputFolder.path` as it is written (a run's time series
through :meth:`OutputFolder.save_result`, in a sub-folder of ``runs/``), and
:meth:`OutputFolder.close` writes the manifest: the files, whether the run completed, and a note
(why not). :func:`listed` gives the files of a folder's manifest, which the HTML report embeds.
"""

from __future__ import annotations

import json
import logging
import os
import tempfile
from pathlib import Path

MANIFEST = "manifest.json"
logger = logging.getLogger(__name__)


class OutputFolder:
    """The files one command writes into ``out``, recorded in its manifest."""

    def __init__(self, out, command: str):
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.command = command
        self.files: list[str] = []
        root = self.out.resolve()
        for name in listed(self.out) or []:  # the previous run's files: not ours any more
            stale = (self.out / name).resolve()
            if stale.is_file() and stale.is_relative_to(root) and stale != root / MANIFEST:
                stale.unlink()
                for parent in stale.parents:  # the sub-folders it leaves empty (runs/...)
                    if parent == root or any(parent.iterdir()):
                        break
                    parent.rmdir()
        self.close(complete=False, note="being written")

    def path(self, name: str) -> Path:
        """The path of an output file of this run (recorded in the manifest).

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
        file = self.out / name
        if file.parent != self.out:
            file.parent.mkdir(parents=True, exist_ok=True)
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
            The sub-folder.
        """
        for file in ("result.npz", "result.csv", "result.json"):
            self.path(f"{name}/{file}")
        saved = result.save(self.out / name, robot=robot)
        logger.debug("wrote %s/result.npz, result.csv, result.json", saved)
        return saved

    def close(self, *, complete: bool, note: str = "") -> None:
        """Write the manifest (atomically).

        Parameters
        ----------
        complete : bool
            Whether the run finished.
        note : str
            Why not (or anything a reader should know).
        """
        doc = {"command": self.command, "complete": complete, "note": note, "files": self.files}
        _write_manifest(self.out, doc)


def _write_manifest(out: Path, doc: dict) -> None:
    """Replace the manifest atomically, with the mode of every other output (0666 less the
    umask, 0644 as a rule; a temporary file is 0600)."""
    fd, tmp = tempfile.mkstemp(dir=out, prefix=".manifest-", suffix=".json")
    with os.fdopen(fd, "w") as fh:
        json.dump(doc, fh, indent=2)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, out / MANIFEST)


def record(folder, name: str) -> bool:
    """Add a file written later into a folder (the HTML report) to the folder's manifest, so
    that the next run there removes it with the rest of this run's files.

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
    try:
        doc = json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        return False
    if not isinstance(doc, dict) or not isinstance(doc.get("files"), list):
        return False
    if name not in doc["files"]:
        doc["files"].append(name)
        _write_manifest(folder, doc)
    return True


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
    try:
        doc = json.loads((Path(folder) / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    files = doc.get("files") if isinstance(doc, dict) else None
    return [str(f) for f in files] if isinstance(files, list) else None
