"""``results.csv``: one row per run, written so that an interruption never loses a finished run.

Each batch of rows (the rows of one finished run) is written as whole lines: appended to the file
with a single ``os.write`` followed by ``fsync``, under a lock; when a row brings a column the
header lacks (the first metrics, a backlash plant's extra metrics), the whole file is rewritten
through a temporary file in the same folder and ``os.replace``, which is atomic. A file cut off
in the middle of a line (a power failure during the write) is repaired on resume by dropping the
incomplete last line.

Values are written as text: ``repr`` of floats (exact round trip), ``true``/``false``, empty for
None, JSON for lists and tables. :func:`read_results` converts them back.
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
import tempfile
import threading
from collections.abc import Mapping
from pathlib import Path

from ...errors import SweepError

RESULTS_NAME = "results.csv"
#: Columns every results file starts with (the swept keys follow).
ID_COLUMNS = ("run_id", "index", "scenario_run")
#: Columns after the swept keys, before the metrics.
STATUS_COLUMNS = ("status", "error", "wall_s", "cpu_s")
#: Columns whose values depend on the machine's speed, not on the run's parameters.
TIMING_COLUMNS = ("wall_s", "cpu_s", "step_time_us_median")

_INT = re.compile(r"[-+]?\d+$")


def format_value(value) -> str:
    """The CSV text of a value (see the module docstring)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (int, str)):
        return str(value)
    if hasattr(value, "item"):  # NumPy scalar
        return format_value(value.item())
    return json.dumps(value, sort_keys=True)


def parse_value(text: str):
    """Inverse of :func:`format_value` (strings that look like nothing else stay strings)."""
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    if _INT.match(text):
        return int(text)
    if text[0] in "[{":
        try:
            return json.loads(text)
        except ValueError:
            return text
    try:
        return float(text)
    except ValueError:
        return text


def flatten_metrics(metrics: Mapping) -> dict:
    """Metrics with every list value split into ``name_1`` .. ``name_n`` (drive i -> ``name_i``)."""
    out = {}
    for key, value in metrics.items():
        if isinstance(value, (list, tuple)):
            for i, v in enumerate(value, 1):
                out[f"{key}_{i}"] = v
        else:
            out[key] = value
    return out


class _TextRow(dict):
    """A row read back from the file: its values are already CSV text."""


def _read_text(path: Path) -> tuple[list[str], list[_TextRow], bool]:
    """Header, rows (as text) and whether the last line was incomplete."""
    data = path.read_text(encoding="utf-8")
    incomplete = bool(data) and not data.endswith("\n")
    if incomplete:
        data = data[: data.rfind("\n") + 1]
    reader = csv.reader(io.StringIO(data))
    try:
        header = next(reader)
    except StopIteration:
        return [], [], incomplete
    rows = []
    for values in reader:
        if len(values) != len(header):
            continue
        rows.append(_TextRow(zip(header, values)))
    return header, rows, incomplete


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _atomic_write(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp's 0600 would otherwise replace the file's mode
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    _fsync_dir(path.parent)


def _fsync_dir(folder: Path) -> None:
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


def write_text_atomic(path, text: str) -> Path:
    """Write a whole text file through a temporary file and ``os.replace``."""
    path = Path(path)
    _atomic_write(path, text)
    return path


class ResultsFile:
    """The results table of a sweep, appended run by run.

    Parameters
    ----------
    path : path-like
        The CSV file.
    keys : list of str
        The swept keys (parameter columns).
    resume : bool
        Continue an existing file (its ``run_id`` values are then in :attr:`done`); without it an
        existing file with rows is an error, so that no results are overwritten by accident
        (a file with only its header is started afresh).

    Raises
    ------
    FileExistsError
        The file exists and ``resume`` is False.
    ValueError
        ``resume`` of a file whose parameter columns are not ``keys``.
    """

    def __init__(self, path, keys: list[str], *, resume: bool = False):
        self.path = Path(path)
        self.keys = list(keys)
        self._lock = threading.Lock()
        start = [*ID_COLUMNS, *self.keys, *STATUS_COLUMNS]
        self.done: set[str] = set()
        header, rows, incomplete = (_read_text(self.path) if self.path.exists()
                                    else ([], [], False))
        if rows or incomplete:  # a file holding no row has nothing to lose: started afresh
            if not resume:
                raise FileExistsError(self.path)
            if header[: len(start)] != start:
                end = header.index("status") if "status" in header else len(header)
                found = header[len(ID_COLUMNS):end]
                raise SweepError(f"{self.path} holds another sweep's results (parameters "
                                 f"{', '.join(found) or 'none'}; this sweep: {', '.join(keys)})")
            self.columns = header
            self.done = {r["run_id"] for r in rows}
            self.rows_recorded = len(rows)
            if incomplete:
                _atomic_write(self.path, self._render(rows))
        else:
            self.columns = start
            self.rows_recorded = 0
            self.path.parent.mkdir(parents=True, exist_ok=True)
            _atomic_write(self.path, self._render([]))

    def _render(self, rows) -> str:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(self.columns)
        return buf.getvalue() + self._body(rows)

    def _body(self, rows) -> str:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        for row in rows:
            if isinstance(row, _TextRow):
                w.writerow([row.get(c, "") for c in self.columns])
            else:
                w.writerow([format_value(row.get(c)) for c in self.columns])
        return buf.getvalue()

    def append(self, rows: list[Mapping]) -> None:
        """Record the rows of one finished run (all of them, or none if interrupted)."""
        if not rows:
            return
        with self._lock:
            new = []
            for row in rows:
                for c in row:
                    if c not in self.columns and c not in new:
                        new.append(c)
            if new:
                header, old, _ = _read_text(self.path)
                self.columns = self.columns + new
                _atomic_write(self.path, self._render([*old, *rows]))
            else:
                data = self._body(rows).encode("utf-8")
                fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
                try:
                    view = memoryview(data)
                    while view:
                        written = os.write(fd, view)
                        view = view[written:]
                    os.fsync(fd)
                finally:
                    os.close(fd)
            self.rows_recorded += len(rows)
            self.done.update(str(r["run_id"]) for r in rows)

    def sort(self) -> None:
        """Rewrite the file with its rows ordered by sweep index and scenario run."""
        with self._lock:
            _, rows, _ = _read_text(self.path)

            def order(r):
                return (int(r.get("index") or 0), int(r.get("scenario_run") or 0))
            rows.sort(key=order)
            _atomic_write(self.path, self._render(rows))


def read_results(path) -> tuple[list[str], list[dict]]:
    """Read a ``results.csv``: its columns and its rows with typed values.

    A directory means its ``results.csv``. An incomplete last line is ignored.
    """
    path = Path(path)
    if path.is_dir():
        path = path / RESULTS_NAME
    header, rows, _ = _read_text(path)
    return header, [{k: parse_value(v) for k, v in r.items()} for r in rows]
