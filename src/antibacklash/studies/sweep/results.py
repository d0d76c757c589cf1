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
import itertools
import json
import os
import re
import threading
from collections.abc import Mapping
from pathlib import Path

from ... import files as _files
from ...errors import OutputError, SweepError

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


def _records(path: Path):
    """The CSV records of the file as a stream: ``(line number, byte offset, text, complete)``,
    the header first. A record spans several lines when a quoted field holds a newline; the last
    one is incomplete when the file does not end with one (a cut-off write). A folder, a binary
    file or an unreadable one is a SweepError naming it."""
    if path.is_dir():
        raise SweepError(f"{path}: is a folder, not a results file")
    try:
        fh = open(path, "rb")
    except OSError as exc:
        raise SweepError(f"{path}: cannot be read ({exc.strerror})") from None
    with fh:
        offset = start = 0
        line = first = 0
        buf = b""
        quotes = 0
        try:
            for raw in fh:
                line += 1
                if not buf:
                    start, first = offset, line
                buf += raw
                offset += len(raw)
                quotes += raw.count(b'"')
                if quotes % 2 == 0 and buf.endswith(b"\n"):
                    yield first, start, buf.decode("utf-8"), True
                    buf, quotes = b"", 0
            if buf:
                yield first, start, buf.decode("utf-8"), False
        except UnicodeDecodeError:
            raise SweepError(f"{path}: not a text file (a results.csv is UTF-8 CSV); the file "
                             "is kept: move it away or choose another output folder") from None
        except OSError as exc:
            raise SweepError(f"{path}: cannot be read ({exc.strerror})") from None


def _csv_records(path: Path):
    """The records as ``(line number, 0, -1 when cut off else 0, values)``, parsed by the
    :mod:`csv` module's C loop (no byte offsets: the fast pass of a resume)."""
    if path.is_dir():
        raise SweepError(f"{path}: is a folder, not a results file")
    try:
        with open(path, "rb") as raw:
            raw.seek(0, os.SEEK_END)
            end = raw.tell()
            raw.seek(max(end - 1, 0))
            cut = end > 0 and raw.read(1) != b"\n"
        text = open(path, encoding="utf-8", newline="")
    except OSError as exc:
        raise SweepError(f"{path}: cannot be read ({exc.strerror})") from None
    with text:
        reader = csv.reader(text)
        prev = None
        line = 0
        try:
            for values in reader:
                if prev is not None:
                    yield prev
                prev = (line + 1, 0, 0, values)
                line = reader.line_num
        except UnicodeDecodeError:
            raise SweepError(f"{path}: not a text file (a results.csv is UTF-8 CSV); the file "
                             "is kept: move it away or choose another output folder") from None
        except (OSError, csv.Error) as exc:
            raise SweepError(f"{path}: cannot be read ({exc})") from None
        if prev is not None:
            yield (prev[0], 0, -1, prev[3]) if cut else prev


def _byte_records(path: Path):
    """The records as ``(line number, byte offset, size or -1 when cut off, values)``."""
    for number, offset, text, complete in _records(path):
        if not complete:
            yield number, offset, -1, []
            return
        values = (text.rstrip("\r\n").split(",") if '"' not in text
                  else next(csv.reader([text]), []))
        yield number, offset, len(text.encode("utf-8")), values


def _line(values: list[str]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="").writerow(values)
    return buf.getvalue()


class _Scan:
    """One pass over a results file, holding no row: its header, the run ids recorded, the
    rejected lines, the status counts, whether the rows are in order, and (``offsets``) the
    order key and place of every valid row. Memory: a run id and a key per recorded run (about
    150 bytes), whatever the width of the rows."""

    def __init__(self, path: Path, offsets: bool = False):
        self.header: list[str] = []
        self.ids: set[str] = set()
        self.rejected: list[tuple[int, str, str]] = []
        self.statuses: dict[str, int] = {}
        self.lines = 0
        self.valid = 0
        self.incomplete = False
        self.ordered = True
        self.places: list[tuple[int, int, int, int]] = []  # (index, scenario_run, offset, size)
        seen0: set[str] = set()  # the ids of the runs' first rows
        seen: set = set()  # (id, scenario_run) of the others
        repeats: list[tuple[int, str, object]] = []
        last = (-1, -1)
        cols: tuple[int, int, int, int] | None = None
        for number, offset, size, values in (_byte_records(path) if offsets
                                              else _csv_records(path)):
            if size < 0:
                self.incomplete = True
                break
            if number == 1 and not self.header:
                self.header = values
                h = {name: i for i, name in enumerate(values)}
                cols = (h.get("run_id", -1), h.get("index", -1), h.get("scenario_run", -1),
                        h.get("status", -1))
                continue
            assert cols is not None
            self.lines += 1
            if len(values) != len(self.header):
                self.rejected.append((number, _line(values),
                                      f"{len(values)} fields, the header has {len(self.header)}"))
                continue
            rid, index, run, status = (values[c] if c >= 0 else None for c in cols)
            reason = _invalid_values(rid or "", index, run, status)
            if reason is None:
                # the first (or only) controller of a run: its id alone, kept once
                first_run = run in ("", "0", None)
                key = rid or "" if first_run else (rid or "", run or "")
                if key in (seen0 if first_run else seen):
                    repeats.append((len(self.rejected), _line(values), key))
                    self.rejected.append((number, "", ""))
                    continue
                if first_run:
                    seen0.add(rid or "")
                else:
                    seen.add(key)
            if reason is not None:
                self.rejected.append((number, _line(values), reason))
                continue
            self.valid += 1
            self.statuses[status or ""] = self.statuses.get(status or "", 0) + 1
            order = (int(index or 0), int(run or 0))
            if order < last:
                self.ordered = False
            last = order
            if offsets:
                self.places.append((*order, offset, size))
        self.ids = seen0 | {key[0] for key in seen} if seen else seen0
        if repeats:  # rare: find the line each repeat repeats
            first = {key: None for _, _, key in repeats}
            for number, _, text, complete in _records(path):
                if number == 1 or not complete:
                    continue
                values = next(csv.reader([text]), [])
                if len(values) == len(self.header) and cols is not None:
                    rid, run = values[cols[0]], values[cols[2]] if cols[2] >= 0 else ""
                    key = rid if run in ("", "0") else (rid, run)
                    if key in first and first[key] is None:
                        first[key] = number
            for at, line, key in repeats:
                name = key if isinstance(key, str) else key[0]  # type: ignore[index]
                self.rejected[at] = (self.rejected[at][0], line,
                                     f"a repeat of line {first[key]} (run_id {name})")


def _invalid_values(rid: str, index, run, status) -> str | None:
    """Why the identifying fields of a row are not a recorded run (None: they are one)."""
    if not _RUN_ID.match(rid):
        return f"run_id {rid!r} is not a run identifier"
    if index is not None and not _INT.match(index):
        return f"index {index!r} is not an integer"
    if run and not _INT.match(run):  # empty: a failed build
        return f"scenario_run {run!r} is not an integer"
    if status is not None and status not in _STATUSES:
        return f"status {status!r} is not one of {', '.join(_STATUSES)}"
    return None


def _valid_rows(path: Path):
    """The valid rows of the file (as text), a stream."""
    scan_header: list[str] = []
    seen: set[tuple[str, str]] = set()
    for number, _, text, complete in _records(path):
        if not complete:
            return
        values = next(csv.reader([text]), [])
        if number == 1 and not scan_header:
            scan_header = values
            continue
        if len(values) != len(scan_header):
            continue
        row = _TextRow(zip(scan_header, values))
        if _invalid(row) is not None:
            continue
        key = (row.get("run_id", ""), row.get("scenario_run", ""))
        if key in seen:
            continue
        seen.add(key)
        yield row


def _read_text(path: Path) -> tuple[list[str], list[_TextRow], bool]:
    """Header, the valid rows (as text) and whether the last line was incomplete."""
    scan = _Scan(path)
    return scan.header, list(_valid_rows(path)), scan.incomplete


def count_statuses(path) -> dict[str, int]:
    """How many valid rows of a results file have each status, read as a stream.

    Parameters
    ----------
    path : path-like

    Returns
    -------
    dict
        ``status -> rows``.
    """
    return _Scan(Path(path)).statuses


def _invalid(row: Mapping) -> str | None:
    """Why a row of the right length is not a recorded run (None: it is one)."""
    return _invalid_values(row.get("run_id", "") or "", row.get("index"),
                           row.get("scenario_run"), row.get("status"))


def _atomic_write(path: Path, text: str) -> None:
    _files.write_text(path, text)


def _fsync_dir(folder: Path) -> None:
    _files.fsync_dir(folder)


def write_text_atomic(path, text: str) -> Path:
    """Write a whole text file through a temporary file and ``os.replace``
    (:func:`antibacklash.files.write_text`).

    Parameters
    ----------
    path : path-like
    text : str

    Returns
    -------
    pathlib.Path

    Raises
    ------
    OutputError
        When it cannot be written (the earlier file stays as it was).
    """
    return _files.write_text(path, text)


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
        scan = _Scan(self.path) if self.path.exists() or self.path.is_dir() else None
        if scan is not None and (scan.lines or scan.incomplete):
            # a file holding no data line has nothing to lose: afresh
            if not resume:
                raise FileExistsError(self.path)
            header = scan.header
            if header[: len(start)] != start:
                end = header.index("status") if "status" in header else len(header)
                found = header[len(ID_COLUMNS):end]
                raise SweepError(f"{self.path} holds another sweep's results (parameters "
                                 f"{', '.join(found) or 'none'}; this sweep: "
                                 f"{', '.join(keys)}); the file is kept: move it away or choose "
                                 "another output folder")
            self.columns = header
            self.done = scan.ids
            self.rows_recorded = scan.valid
            self.rejected = scan.rejected
            if scan.incomplete:
                self._rewrite(_valid_rows(self.path), scan)
        else:
            self.columns = start
            self.rows_recorded = 0
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise _files.output_error(self.path.parent, exc) from None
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

        Raises
        ------
        OutputError
            The rows cannot be written (disk full, read-only): the file is cut back to the rows
            it held before, so no part of a row is left.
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
                self.columns = self.columns + new
                try:
                    self._rewrite(itertools.chain(_valid_rows(self.path), rows))
                except OutputError:
                    self.columns = self.columns[: len(self.columns) - len(new)]
                    raise
            else:
                self._append(self._body(rows).encode("utf-8"))
            self.rows_recorded += len(rows)
            self.done.update(str(r["run_id"]) for r in rows)

    def _append(self, data: bytes) -> None:
        """Append whole lines with one write and fsync; on an error cut the file back."""
        try:
            fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        except OSError as exc:
            raise _files.output_error(self.path, exc) from None
        try:
            size = os.fstat(fd).st_size
            view = memoryview(data)
            while view:
                written = os.write(fd, view)
                view = view[written:]
            os.fsync(fd)
        except OSError as exc:
            try:
                os.ftruncate(fd, size)
            except OSError:  # a cut-off line is dropped on resume
                pass
            raise _files.output_error(self.path, exc) from None
        finally:
            os.close(fd)

    def sort(self) -> None:
        """Order the rows by sweep index and scenario run (rewriting the file only when they
        are out of order or lines were rejected). Memory: the order key and place of each row,
        not the rows."""
        with self._lock:
            scan = _Scan(self.path, offsets=True)
            if scan.ordered and not scan.rejected and not scan.incomplete:
                return
            places = sorted(scan.places)

            def ordered():
                with open(self.path, "rb") as fh:
                    for _, _, offset, size in places:
                        fh.seek(offset)
                        yield fh.read(size)
            self._rewrite_bytes(ordered(), scan)

    def _move_rejected(self, scan: _Scan) -> None:
        if not scan.rejected:
            return
        keep = self.path.with_name(self.path.stem + ".rejected.csv")
        old = keep.read_text(encoding="utf-8") if keep.exists() else ""
        text = "".join(f"{line}\n" for _, line, _ in scan.rejected if f"{line}\n" not in old)
        _atomic_write(keep, old + text)

    def _rewrite(self, rows, scan: _Scan | None = None) -> None:
        """Rewrite the file with ``rows`` (a stream); rejected lines go to
        ``results.rejected.csv``."""
        def encoded():
            for row in rows:
                yield self._body([row]).encode("utf-8")
        self._rewrite_bytes(encoded(), scan)

    def _rewrite_bytes(self, lines, scan: _Scan | None = None) -> None:
        self._move_rejected(scan if scan is not None else _Scan(self.path))
        head = self._render([]).encode("utf-8")
        with _files.replacing(self.path) as tmp:
            with open(tmp, "wb") as fh:
                fh.write(head)
                for data in lines:
                    fh.write(data)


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
