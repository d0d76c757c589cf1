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


_STATUSES = ("ok", "partial", "error")
_RUN_ID = re.compile(r"[0-9A-Za-z_-]+$")


def _text(path: Path) -> str:
    """The file's text; a folder, a binary file or an unreadable one is a SweepError naming it."""
    if path.is_dir():
        raise SweepError(f"{path}: is a folder, not a results file")
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise SweepError(f"{path}: not a text file (a results.csv is UTF-8 CSV); the file is "
                         "kept: move it away or choose another output folder") from None
    except OSError as exc:
        raise SweepError(f"{path}: cannot be read ({exc.strerror})") from None


def _read_text(path: Path) -> tuple[list[str], list[_TextRow], bool]:
    """Header, the valid rows (as text) and whether the last line was incomplete."""
    header, rows, incomplete, _, _ = _read_lines(path)
    return header, rows, incomplete


def _read_lines(path: Path):
    """Header, valid rows, incomplete last line, rejected ``(line number, text, reason)`` and
    the number of data lines. A row is rejected when its field count differs from the
    header's, its ``run_id``, ``index``, ``scenario_run`` or ``status`` is not one, or it repeats
    an earlier row's ``(run_id, scenario_run)``: it never counts as a finished run."""
    data = _text(path)
    incomplete = bool(data) and not data.endswith("\n")
    if incomplete:
        data = data[: data.rfind("\n") + 1]
    lines = data.splitlines()
    reader = csv.reader(io.StringIO(data))
    try:
        header = next(reader)
    except StopIteration:
        return [], [], incomplete, [], 0
    rows: list[_TextRow] = []
    rejected: list[tuple[int, str, str]] = []
    seen: dict[tuple[str, str], int] = {}
    count = 0
    for values in reader:
        count += 1
        number = reader.line_num
        text = lines[number - 1] if number - 1 < len(lines) else ""
        if len(values) != len(header):
            rejected.append((number, text, f"{len(values)} fields, the header has {len(header)}"))
            continue
        row = _TextRow(zip(header, values))
        reason = _invalid(row)
        if reason is None:
            key = (row.get("run_id", ""), row.get("scenario_run", ""))
            if key in seen:
                reason = f"a repeat of line {seen[key]} (run_id {key[0]})"
            else:
                seen[key] = number
        if reason is not None:
            rejected.append((number, text, reason))
            continue
        rows.append(row)
    return header, rows, incomplete, rejected, count


def _invalid(row: Mapping) -> str | None:
    """Why a row of the right length is not a recorded run (None: it is one)."""
    rid = row.get("run_id", "")
    if not _RUN_ID.match(rid or ""):
        return f"run_id {rid!r} is not a run identifier"
    if "index" in row and not _INT.match(row["index"] or ""):
        return f"index {row['index']!r} is not an integer"
    if row.get("scenario_run") and not _INT.match(row["scenario_run"]):  # empty: a failed build
        return f"scenario_run {row['scenario_run']!r} is not an integer"
    if "status" in row and row["status"] not in _STATUSES:
        return f"status {row['status']!r} is not one of {', '.join(_STATUSES)}"
    return None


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

    Rows that cannot be a recorded run (wrong field count, garbage values, a repeat) are in
    :attr:`rejected` as ``(line, text, reason)``: they do not count as finished, so a resumed
    sweep runs them again, and the next rewrite of the file moves them to
    ``results.rejected.csv`` (nothing is dropped silently).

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
        The file holds data lines and ``resume`` is False.
    SweepError
        ``resume`` of a file whose header is not this sweep's (a column lost, renamed or of
        other parameters: the file is never overwritten), a folder, a binary file.
    """

    def __init__(self, path, keys: list[str], *, resume: bool = False):
        self.path = Path(path)
        self.keys = list(keys)
        self._lock = threading.Lock()
        start = [*ID_COLUMNS, *self.keys, *STATUS_COLUMNS]
        self.done: set[str] = set()
        self.rejected: list[tuple[int, str, str]] = []
        header, rows, incomplete, rejected, lines = (
            _read_lines(self.path) if self.path.exists() or self.path.is_dir()
            else ([], [], False, [], 0))
        if lines or incomplete:  # a file holding no data line has nothing to lose: afresh
            if not resume:
                raise FileExistsError(self.path)
            if header[: len(start)] != start:
                end = header.index("status") if "status" in header else len(header)
                found = header[len(ID_COLUMNS):end]
                raise SweepError(f"{self.path} holds another sweep's results (parameters "
                                 f"{', '.join(found) or 'none'}; this sweep: "
                                 f"{', '.join(keys)}); the file is kept: move it away or choose "
                                 "another output folder")
            self.columns = header
            self.done = {r["run_id"] for r in rows}
            self.rows_recorded = len(rows)
            self.rejected = rejected
            if incomplete:
                self._rewrite(rows)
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
        """Record the rows of one finished run (all of them, or none if interrupted).

        Parameters
        ----------
        rows : list of mapping
            One row per controller of the run.
        """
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
                self._rewrite([*old, *rows])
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
            self._rewrite(rows)

    def _rewrite(self, rows) -> None:
        """Rewrite the file with ``rows``; rejected lines go to ``results.rejected.csv``."""
        _, _, _, rejected, _ = _read_lines(self.path)
        if rejected:
            keep = self.path.with_name(self.path.stem + ".rejected.csv")
            old = keep.read_text(encoding="utf-8") if keep.exists() else ""
            text = "".join(f"{line}\n" for _, line, _ in rejected if f"{line}\n" not in old)
            _atomic_write(keep, old + text)
        _atomic_write(self.path, self._render(rows))


def read_results(path) -> tuple[list[str], list[dict]]:
    """Read a ``results.csv``: its columns and its rows with typed values.

    A directory means its ``results.csv``. An incomplete last line is ignored.

    Parameters
    ----------
    path : path-like
        The file, or its folder.

    Returns
    -------
    (list of str, list of dict)
    """
    path = Path(path)
    if path.is_dir():
        path = path / RESULTS_NAME
    header, rows, _ = _read_text(path)
    return header, [{k: parse_value(v) for k, v in r.items()} for r in rows]
