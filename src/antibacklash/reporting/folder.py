"""An output folder that never mixes two runs: ``manifest.json`` lists what this run wrote.

A command opens the folder with :class:`OutputFolder`: the files an earlier run listed in its
manifest are removed first (so no stale figure or summary of that run is left beside the new
ones), each file is named through :meth:`OutputFolder.path` as it is written, and
:meth:`OutputFolder.close` writes the manifest: the files, whether the run completed, and a note
(why not). :func:`listed` gives the files of a folder's manifest, which the HTML report embeds.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

MANIFEST = "manifest.json"


class OutputFolder:
    """The files one command writes into ``out``, recorded in its manifest."""

    def __init__(self, out, command: str):
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.command = command
        self.files: list[str] = []
        for name in listed(self.out) or []:  # the previous run's files: not ours any more
            stale = self.out / name
            if stale.is_file() and stale.parent == self.out:
                stale.unlink()
        self.close(complete=False, note="being written")

    def path(self, name: str) -> Path:
        """The path of an output file of this run (recorded)."""
        if name not in self.files:
            self.files.append(name)
        return self.out / name

    def close(self, *, complete: bool, note: str = "") -> None:
        """Write the manifest (atomically): the files, ``complete`` and ``note``."""
        doc = {"command": self.command, "complete": complete, "note": note, "files": self.files}
        fd, tmp = tempfile.mkstemp(dir=self.out, prefix=".manifest-", suffix=".json")
        with os.fdopen(fd, "w") as fh:
            json.dump(doc, fh, indent=2)
        os.replace(tmp, self.out / MANIFEST)


def listed(folder) -> list[str] | None:
    """The files of a folder's manifest (None without a readable manifest)."""
    try:
        doc = json.loads((Path(folder) / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    files = doc.get("files") if isinstance(doc, dict) else None
    return [str(f) for f in files] if isinstance(files, list) else None
