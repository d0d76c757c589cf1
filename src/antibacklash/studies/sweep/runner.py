"""Running a sweep on Dask distributed: one task per run, rows recorded as runs finish.

:func:`run_sweep` submits every run not yet recorded to a Dask cluster (a
:class:`distributed.LocalCluster` of worker processes by default, or the cluster of a given
scheduler address, or a given :class:`distributed.Client`), writes each finished run to
``results.csv`` as it completes (:class:`~antibacklash.studies.sweep.results.ResultsFile`),
shows its progress (a :mod:`tqdm` bar on a terminal), and at the end sorts the rows and writes
``sweep.json`` (the sweep figure is :func:`antibacklash.reporting.write_sweep_figure`).
:func:`run_point` is the task a worker executes; it never raises: a run that cannot be built or
simulated becomes a row with ``status = "error"`` and its message.
"""

from __future__ import annotations

import json
import logging
import os
import secrets
import time
import warnings
from concurrent.futures import CancelledError
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ... import files as _files
from ...errors import AntibacklashError, OutputError, SweepError
from .results import (
    ID_COLUMNS,
    RESULTS_NAME,
    STATUS_COLUMNS,
    ResultsFile,
    flatten_metrics,
    write_text_atomic,
)
from .spec import Point, Sweep, point_scenario

SWEEP_JSON = "sweep.json"
SCENARIO_NAME = "scenario.toml"
logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Task:
    """What a worker needs for one run: the base scenario, its folder and the run's point."""

    base: dict
    base_dir: str
    point: Point
    per_run_seed: bool = False


@dataclass
class SweepOutcome:
    """What a sweep did: counts over every row of ``results.csv`` and the files written."""

    out: Path
    results: Path
    points: int
    rows: int
    skipped: int
    ran: int
    ok: int
    partial: int
    failed: int
    figure: Path | None  # set by antibacklash.reporting.write_sweep_figure
    elapsed_s: float

    @property
    def complete(self) -> bool:
        """True when every run finished with status ok."""
        return self.partial == 0 and self.failed == 0

    def summary_line(self) -> str:
        """One line for the terminal.

        Returns
        -------
        str
        """
        before = f", {self.skipped} recorded before" if self.skipped else ""
        rows = f" ({self.rows} results, one per controller)" if self.rows != self.points else ""
        return (f"{self.points} runs{rows}{before}: {self.ok} ok, {self.partial} partial, "
                f"{self.failed} failed; {self.ran} runs done now in {self.elapsed_s:.1f} s")


# ---------------------------------------------------------------------------- one run
def _one_line(exc: BaseException) -> str:
    text = str(exc) if isinstance(exc, AntibacklashError) else f"{type(exc).__name__}: {exc}"
    return " ".join(text.split())


def _row(point: Point, k, status: str, error: str, wall: float, metrics=None,
         cpu: float | None = None) -> dict:
    row = {"run_id": point.run_id, "index": point.index, "scenario_run": k, **point.params,
           "status": status, "error": error, "wall_s": round(wall, 4),
           "cpu_s": None if cpu is None else round(cpu, 4)}
    taken = set(row) | set(ID_COLUMNS) | set(STATUS_COLUMNS)
    for name, value in flatten_metrics(metrics or {}).items():
        row[f"metric_{name}" if name in taken else name] = value
    return row


def run_point(task: Task) -> list[dict]:
    """Run one sweep point: build its scenario, check the path, simulate every controller.

    Returns one row per controller of the scenario (one row with ``scenario_run`` None if the
    scenario cannot be built or its path is unreachable). Never raises for a bad run.

    Parameters
    ----------
    task : Task
        The base scenario, its folder, the point and the seed rule.

    Returns
    -------
    list of dict
        One row per controller.
    """
    from ...robot.interface import effort_unit
    from ...robot.units import effort_document
    from ...scenario import scenario_from_dict
    from ...simulation import jsonable

    point = task.point
    t0 = time.perf_counter()
    try:
        d = point_scenario(task.base, point.params, point.run_id, task.per_run_seed)
        scen = scenario_from_dict(d, base_dir=task.base_dir)
        scen.reference.check_reachable(scen.robot)
    except Exception as exc:  # a bad value or an unreachable path: recorded, not raised
        return [_row(point, None, "error", _one_line(exc), time.perf_counter() - t0)]
    rows = []
    for k, spec in enumerate(scen.runs):
        t1, c1 = time.perf_counter(), time.thread_time()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                res = scen.simulate(spec)
            # the row names the drives' unit: peak_force_n_1 for prismatic drives
            metrics = effort_document(jsonable(res.metrics()), effort_unit(scen.robot))
        except Exception as exc:
            rows.append(_row(point, k, "error", _one_line(exc), time.perf_counter() - t1))
            continue
        status = "partial" if res.partial else "ok"
        rows.append(_row(point, k, status, " ".join(res.message.split()),
                         time.perf_counter() - t1, metrics, time.thread_time() - c1))
    return rows


def _warm(scenario: dict, base_dir: str) -> float:
    from ...scenario import scenario_from_dict

    t0 = time.perf_counter()
    d = dict(scenario)
    d["duration"] = 0.01
    try:
        scen = scenario_from_dict(d, base_dir=base_dir)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for spec in scen.runs:
                scen.simulate(spec)
    except Exception:  # warming is best effort: the real run reports the error
        pass
    return time.perf_counter() - t0


def warm_up(client, sweep: Sweep) -> dict:
    """Import the package and compile/load its kernels on every worker of ``client``.

    Runs the first 10 ms of the sweep's first scenario on each worker (Numba compiles, or loads
    from its cache, once per process). Returns ``{worker address: seconds}``.

    Parameters
    ----------
    client : distributed.Client
    sweep : Sweep

    Returns
    -------
    dict
        Worker address -> seconds.
    """
    d = sweep.scenario_dict(sweep.points[0])
    return client.run(_warm, d, sweep.base_dir)


# ------------------------------------------------------------------------------ progress
class _Progress:
    """The sweep's progress: a :mod:`tqdm.auto` bar on a terminal; elsewhere (a log file, a
    pipe) a line through ``log`` at most once a second and at the end."""

    def __init__(self, total: int, skipped: int, enabled: bool = True, log=None):
        from ..progress import new_bar, shown

        self.total, self.skipped = total, skipped
        self.done = skipped
        self.failed = 0
        self.enabled = enabled
        self.log = log or logger.info
        self.tty = enabled and shown(None)
        self.bar = new_bar(total, "sweep", self.tty, initial=skipped)
        self.t0 = time.perf_counter()
        self._last = 0.0

    def update(self, failed: bool) -> None:
        self.done += 1
        self.failed += bool(failed)
        self.bar.update(1)
        if self.failed:
            self.bar.set_postfix(failed=self.failed)
        now = time.perf_counter()
        if self.enabled and not self.tty and (now - self._last >= 1.0 or self.done == self.total):
            self._last = now
            self.log(self.line(now))

    def line(self, now: float) -> str:
        """``sweep 12/40 runs, 1 failed, 0:31 elapsed, ~1:12 left``."""
        elapsed = now - self.t0
        ran = self.done - self.skipped
        left = self.total - self.done
        eta = f", ~{_clock(elapsed / ran * left)} left" if ran and left else ""
        fail = f", {self.failed} failed" if self.failed else ""
        return f"sweep {self.done}/{self.total} runs{fail}, {_clock(elapsed)} elapsed{eta}"

    def close(self) -> None:
        self.bar.close()


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"
    return f"{s // 60}:{s % 60:02d}"


# ------------------------------------------------------------------------------- cluster
#: Where ``--dashboard`` alone serves the local cluster's dashboard: loopback only.
DASHBOARD = "127.0.0.1:8787"
_LOOPBACK = ("127.0.0.1", "localhost", "[::1]", "::1")


def security(tls_ca: str | None = None, tls_cert: str | None = None,
             tls_key: str | None = None):
    """The :class:`distributed.security.Security` of a ``tls://`` scheduler: the CA that signed
    the scheduler's certificate, this client's certificate and key; what is not given comes from
    Dask's configuration (``distributed.comm.tls.ca-file``, ``distributed.comm.tls.client.cert``,
    ``distributed.comm.tls.client.key``). Encryption is required.

    Parameters
    ----------
    tls_ca : str, optional
        The CA certificate file (PEM).
    tls_cert : str, optional
        The client certificate file (PEM; may hold the key too).
    tls_key : str, optional
        The client key file (PEM).

    Returns
    -------
    distributed.security.Security

    Raises
    ------
    SweepError
        A named file is missing, or no CA is given or configured.
    """
    import dask.config
    from distributed.security import Security

    for flag, file in (("tls_ca", tls_ca), ("tls_cert", tls_cert), ("tls_key", tls_key)):
        if file is not None and not Path(file).is_file():
            raise SweepError(f"{flag} {file}: no such file")
    ca = tls_ca or dask.config.get("distributed.comm.tls.ca-file", None)
    cert = tls_cert or dask.config.get("distributed.comm.tls.client.cert", None)
    key = tls_key or dask.config.get("distributed.comm.tls.client.key", None)
    if not ca:
        raise SweepError("a tls:// scheduler needs the CA certificate that signed its "
                         "certificate (tls_ca, or distributed.comm.tls.ca-file in Dask's "
                         "configuration)")
    return Security(tls_ca_file=ca, tls_client_cert=cert, tls_client_key=key,
                    require_encryption=True)


def _scheduler_security(scheduler: str, tls: dict | None):
    """The security of a scheduler address: TLS for ``tls://``; a note for a plain ``tcp://``
    address beyond this machine (it executes whatever any client that reaches it sends)."""
    tls = {k: v for k, v in (tls or {}).items() if v is not None}
    if scheduler.startswith("tls://"):
        return security(**tls)
    if tls:
        raise SweepError(f"the TLS files (tls_ca, tls_cert, tls_key) need a tls:// scheduler "
                         f"address, got {scheduler!r}")
    host = scheduler.split("://", 1)[-1].rsplit(":", 1)[0]
    if host not in _LOOPBACK:
        logger.warning("note: %s is a plain tcp:// scheduler: it runs whatever any client that "
                       "reaches it sends, unencrypted; use tls:// beyond a trusted network "
                       "(docs/sweeps.md)", scheduler)
    return None


@contextmanager
def _connect(client, scheduler: str | None, workers: int | None, dashboard: str | None = None,
             tls: dict | None = None):
    if client is not None:
        yield client
        return
    import logging

    from distributed import Client, LocalCluster

    if scheduler:
        sec = _scheduler_security(scheduler, tls)
        try:
            c = Client(scheduler, timeout="10s", security=sec)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            raise SweepError(f"cannot connect to the Dask scheduler at {scheduler!r}: "
                             f"{_one_line(exc)}") from None
        try:
            yield c
        finally:
            c.close()
        return
    n = (os.cpu_count() or 1) if workers is None else workers
    try:
        # CRITICAL: a worker that outlives the scheduler at an interruption logs its failed
        # heartbeat with a traceback (an ERROR); the runs' own errors come back as rows
        # everything on loopback: the scheduler, the workers and their nannies, and the
        # dashboard only when asked for (--dashboard)
        # (without it the scheduler's HTTP server answers only its health check)
        import dask.config

        routes = {} if dashboard is not None else {
            "distributed.scheduler.http.routes": ["distributed.http.health"]}
        with dask.config.set(routes):
            cluster = LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                dashboard_address=dashboard, worker_dashboard_address=None,
                silence_logs=logging.CRITICAL,
                # no dashboard: the HTTP server on a free loopback port (not Dask's 8787)
                scheduler_kwargs=None if dashboard is not None else {
                    "dashboard_address": "127.0.0.1:0"})
    except KeyboardInterrupt:
        raise SweepError("interrupted while the local Dask cluster started; no run was made",
                         resumable=True, interrupted=True) from None
    except Exception as exc:
        raise SweepError(f"could not start a local Dask cluster of {n} workers "
                         f"({_one_line(exc)})") from None
    if dashboard is not None:
        logger.info("dashboard: %s", cluster.dashboard_link)
    try:
        c = Client(cluster)
        try:
            yield c
        finally:
            c.close()
    finally:
        with _quiet_dask():  # the shutdown of an interrupted cluster is no news for the user
            cluster.close()


@contextmanager
def _quiet_dask():
    """Dask's own loggers at CRITICAL while the block runs."""
    import logging

    names = ("distributed", "distributed.nanny", "distributed.worker", "distributed.scheduler",
             "distributed.core", "tornado")
    levels = {name: logging.getLogger(name).level for name in names}
    for name in names:
        logging.getLogger(name).setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for name, level in levels.items():
            logging.getLogger(name).setLevel(level)


# ---------------------------------------------------------------------------------- sweep
#: The parts of ``sweep.json``'s sweep that decide which runs a folder holds (a resume refuses
#: when one differs): its name there and its words in the message.
_DECIDING = (("base_hash", "the base scenario"), ("per_run_seed", "per_run_seed"),
             ("set", "[set]"), ("grid", "[grid]"), ("random", "[random]"), ("keys",
             "the swept keys"))


def _inputs(sweep: Sweep) -> dict:
    """What made the folder: the sweep file's and base scenario file's digests."""
    doc: dict = {"sweep_file": sweep.source}
    for name, file in (("sweep_sha256", sweep.source),
                       ("scenario_sha256", None if sweep.scenario_source in (None, "inline")
                        else sweep.scenario_source)):
        if file:
            try:
                doc[name] = _files.sha256(file)
            except OSError:
                pass
    return doc


def _write_json(out: Path, sweep: Sweep, state: dict) -> None:
    from ...provenance import provenance
    from ...scenario import robot_from_scenario
    from ...simulation import jsonable

    doc = {"sweep": sweep.describe(), **state, "inputs": _inputs(sweep),
           "provenance": provenance()}
    try:
        doc["robot"] = robot_from_scenario(sweep.base, Path(sweep.base_dir)).to_dict()
    except Exception:
        doc["robot"] = None
    write_text_atomic(out / SWEEP_JSON, json.dumps(jsonable(doc), indent=2))


def _write_scenario(out: Path, sweep: Sweep, log) -> None:
    """``scenario.toml``: the sweep's base scenario, complete (robot inline, every run), the
    file each point varies; ``antibacklash run`` accepts it. A base that is no scenario by
    itself (the points complete it) is a note."""
    from ...scenario import scenario_from_dict

    try:
        base = scenario_from_dict(sweep.base, source=sweep.source, base_dir=sweep.base_dir)
    except AntibacklashError as exc:
        log(f"note: {SCENARIO_NAME} not written: the base scenario alone is not runnable ({exc})")
        return
    write_text_atomic(out / SCENARIO_NAME, base.to_toml())


def _plain(value):
    """JSON's view of a value (tuples as lists), so that a document read back compares equal."""
    from ...simulation import jsonable

    return json.loads(json.dumps(jsonable(value), sort_keys=True))


def _short(value) -> str:
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= 80 else text[:77] + "..."


def resume_differences(out, sweep: Sweep) -> tuple[list[str], str | None]:
    """What differs between the sweep recorded in ``out/sweep.json`` and ``sweep``.

    Parameters
    ----------
    out : path-like
        The sweep's folder.
    sweep : Sweep

    Returns
    -------
    (list of str, str or None)
        The differences that change which runs the folder holds (``[grid] rl_margin: [0.5, 1.0]
        recorded, [2.0, 3.0] now``), empty when none or without a readable ``sweep.json``; and
        the package version that made the recorded runs when it is not this one (else None).
    """
    from ...provenance import __version__

    file = Path(out) / SWEEP_JSON
    try:
        doc = json.loads(file.read_text())
        old = doc.get("sweep", {})
    except (OSError, ValueError, AttributeError):
        return [], None
    if not isinstance(old, dict):
        return [], None
    new = _plain(sweep.describe())
    found = []
    for key, words in _DECIDING:
        if key not in old or _plain(old[key]) == new.get(key):
            continue
        if key == "base_hash":
            found.append(f"{words} (sweep.json base_hash {old[key]}, now {new[key]})")
        elif isinstance(old[key], dict) and isinstance(new.get(key), dict):
            a, b = _plain(old[key]), new[key]
            parts = [f"{k}: {_short(a.get(k))} recorded, {_short(b.get(k))} now"
                     for k in dict.fromkeys([*a, *b]) if a.get(k) != b.get(k)]
            found.append(f"{words} " + "; ".join(parts))
        else:
            found.append(f"{words}: {_short(old[key])} recorded, {_short(new.get(key))} now")
    version = (doc.get("provenance") or {}).get("antibacklash") if isinstance(doc, dict) else None
    return found, (version if version and version != __version__ else None)


def _set_aside(out: Path, path: Path, log) -> Path:
    """Move the folder's results (and sweep.json) to files of their own, ``results.before-<UTC
    time>.csv``: a sweep that starts afresh never mixes its rows with them."""
    from datetime import UTC, datetime

    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    kept = path.with_name(f"{path.stem}.before-{stamp}.csv")
    try:
        os.replace(path, kept)
        if (out / SWEEP_JSON).exists():
            os.replace(out / SWEEP_JSON, out / f"sweep.before-{stamp}.json")
    except OSError as exc:
        raise _files.output_error(kept, exc) from None
    log(f"note: the recorded rows are set apart in {kept}; the sweep starts afresh")
    return kept


def _check_resume(out: Path, sweep: Sweep, path: Path, set_aside: bool, log) -> None:
    """Refuse a resume whose sweep differs from the recorded one (or set the old rows apart)."""
    differences, version = resume_differences(out, sweep)
    if differences:
        if set_aside and path.exists():
            _set_aside(out, path, log)
            return
        raise SweepError(f"{out} holds the runs of another sweep: {' | '.join(differences)}; "
                         "nothing was run: choose another output folder, or set the recorded "
                         "rows apart (set_aside)")
    if version:
        log(f"note: the recorded runs were made by antibacklash {version}, this is "
            f"{__import__('antibacklash').__version__}: the runs done now are this version's "
            "(sweep.json records the version of the last one)")


def _execute(sweep, table, path, todo, skipped, client, scheduler, workers, progress,
             log=None, dashboard=None, tls=None) -> int:
    """Submit the runs not yet recorded and append each finished one; returns how many ran.
    A row that cannot be written (disk full) stops the sweep: nothing more is scheduled, the
    runs still queued are cancelled, and every row written so far is kept."""
    if not todo:
        return 0
    ran = 0
    bar = _Progress(len(sweep.points), skipped, enabled=progress, log=log)
    with _connect(client, scheduler, workers, dashboard, tls) as cl:
        from distributed import as_completed
        from distributed.client import FutureCancelledError
        from distributed.scheduler import KilledWorker

        token = secrets.token_hex(4)
        futures = {}
        for p in todo:
            task = Task(sweep.base, sweep.base_dir, p, sweep.per_run_seed)
            fut = cl.submit(run_point, task, key=f"antibacklash-run-{p.run_id}-{token}",
                            pure=False, retries=0)
            futures[fut.key] = (fut, p)
        try:
            for fut in as_completed([f for f, _ in futures.values()]):
                point = futures[fut.key][1]
                try:
                    rows = fut.result()
                except KilledWorker as exc:
                    rows = [_row(point, None, "error",
                                 f"the worker running it died ({_one_line(exc)})", 0.0)]
                except (Exception, CancelledError, FutureCancelledError) as exc:
                    raise SweepError(
                        f"lost the Dask cluster after {ran} runs ({_one_line(exc)}); "
                        f"the finished runs are in {path}", resumable=True) from None
                try:
                    table.append(rows)
                except OutputError as exc:
                    raise OutputError(exc.path, exc.reason, exc.errno,
                                      f"the sweep stopped; the {table.rows_recorded} rows "
                                      "written before are kept", resumable=True) from None
                ran += 1
                bar.update(any(r["status"] != "ok" for r in rows))
                fut.release()
        except KeyboardInterrupt:
            raise SweepError(f"interrupted after {ran} runs; the finished runs are in {path}: "
                             "resume to continue", resumable=True, interrupted=True) from None
        finally:
            bar.close()
            pending = [f for f, _ in futures.values() if not f.done()]
            if pending:
                try:
                    cl.cancel(pending)
                except Exception:
                    pass
    return ran


def _counts(path: Path) -> dict:
    """The rows of a results file and how many are ok, partial and failed (for sweep.json),
    read as a stream."""
    from .results import count_statuses

    status = count_statuses(path)
    return {"rows": sum(status.values()), "ok": status.get("ok", 0),
            "partial": status.get("partial", 0), "failed": status.get("error", 0)}


def run_sweep(sweep: Sweep, out, *, scheduler: str | None = None, workers: int | None = None,
              resume: bool = False, client=None, progress: bool = True,
              log=None, dashboard: str | None = None, tls: dict | None = None,
              set_aside: bool = False) -> SweepOutcome:
    """Run every point of a sweep on Dask and record the results in ``out``.

    Parameters
    ----------
    sweep : Sweep
        From :func:`~antibacklash.studies.sweep.load_sweep`.
    out : path-like
        Output folder (``results.csv``, ``sweep.json``; the figure ``sweep.png`` is
        :func:`antibacklash.reporting.write_sweep_figure`).
    scheduler : str, optional
        Address of a running Dask scheduler (``tls://host:8786``, or ``tcp://`` on a trusted
        network); default: a LocalCluster on loopback.
    workers : int, optional
        Worker processes of the LocalCluster (one thread each); default one per CPU core.
    resume : bool
        Continue ``out/results.csv``: runs already recorded (ok or not) are skipped. Without it an
        existing ``results.csv`` holding rows is an error; a recorded sweep that differs from
        ``sweep`` (base scenario, ``[set]``, ``[grid]``, ``[random]``, seeding) is refused.
    client : distributed.Client, optional
        Use this client (and its cluster) instead of starting one.
    progress : bool
        Show the progress: a bar on a terminal, else a line through ``log`` once a second.
    log : callable, optional
        ``log(text)`` for notes and progress lines (default: this module's logger, INFO).
    dashboard : str, optional
        Serve the LocalCluster's dashboard at this address (``127.0.0.1:8787``); default none.
    tls : dict, optional
        ``tls_ca``, ``tls_cert``, ``tls_key`` files for a ``tls://`` scheduler (see
        :func:`security`; what is missing comes from Dask's configuration).
    set_aside : bool
        With ``resume``: when the recorded sweep differs, move its rows to
        ``results.before-<time>.csv`` and start afresh instead of refusing.

    Returns
    -------
    SweepOutcome

    Raises
    ------
    SweepError
        Existing results without ``resume``, results of another sweep, no connection to the
        scheduler, the cluster lost, or an interruption (the runs finished so far are kept).
    OutputError
        A file cannot be written (disk full, read-only); the rows written before are kept.
    FolderBusyError
        Another command is writing ``out``.
    """
    if log is None:
        log = logger.info
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise SweepError(f"workers: expected an integer >= 1, got {workers!r}")
    if workers is not None and scheduler:
        raise SweepError("workers sizes the local cluster; with a scheduler the workers of "
                         "that cluster run the sweep")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SweepError(f"{out}: not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _files.output_error(out, exc) from None
    from ...provenance import provenance

    with _files.lock_folder(out, provenance()["command"]):
        return _run_locked(sweep, out, scheduler, workers, resume, client, progress, log,
                           dashboard, tls, set_aside)


def _run_locked(sweep, out, scheduler, workers, resume, client, progress, log, dashboard, tls,
                set_aside) -> SweepOutcome:
    path = out / RESULTS_NAME
    if resume:
        _check_resume(out, sweep, path, set_aside, log)
    try:
        table = ResultsFile(path, sweep.keys, resume=resume)
    except FileExistsError:
        raise SweepError(f"{path} exists: resume that sweep, or choose another output folder",
                         resumable=True) from None
    for line, _, reason in table.rejected:
        log(f"note: {path}: line {line}: {reason}; not counted as a finished run (it runs "
            "again)")
    foreign = len(table.done - {p.run_id for p in sweep.points})
    if foreign and set_aside:
        _set_aside(out, path, log)
        table = ResultsFile(path, sweep.keys, resume=True)
    elif foreign:
        raise SweepError(f"{path} holds {foreign} runs this sweep does not have (another grid "
                         "or sample); nothing was run: choose another output folder, or set the "
                         "recorded rows apart (set_aside)")
    t0 = time.perf_counter()
    todo = [p for p in sweep.points if p.run_id not in table.done]
    skipped = len(sweep.points) - len(todo)
    _write_json(out, sweep, {"state": "running"})
    _write_scenario(out, sweep, log)
    ran = 0
    try:
        ran = _execute(sweep, table, path, todo, skipped, client, scheduler, workers, progress,
                       log, dashboard, tls)
    except (SweepError, OutputError) as exc:
        try:
            counts = _counts(path)
        except SweepError:  # the results file itself is what failed
            counts = {}
        interrupted = getattr(exc, "interrupted", False)
        try:
            _write_json(out, sweep, {"state": "interrupted" if interrupted else "failed",
                                     "message": str(exc), **counts})
        except OutputError:  # the disk is full: the error says what failed
            pass
        raise
    table.sort()
    counts = _counts(path)
    elapsed = time.perf_counter() - t0
    outcome = SweepOutcome(out=out, results=path, points=len(sweep.points), rows=counts["rows"],
                           skipped=skipped, ran=ran, ok=counts["ok"], partial=counts["partial"],
                           failed=counts["failed"], figure=None, elapsed_s=elapsed)
    _write_json(out, sweep, {"state": "complete", **counts,
                             "results_sha256": _files.sha256(path)})
    return outcome
