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

from ...errors import AntibacklashError, SweepError
from .results import (
    ID_COLUMNS,
    RESULTS_NAME,
    STATUS_COLUMNS,
    ResultsFile,
    flatten_metrics,
    read_results,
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
            metrics = jsonable(res.metrics())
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
@contextmanager
def _connect(client, scheduler: str | None, workers: int | None):
    if client is not None:
        yield client
        return
    import logging

    from distributed import Client, LocalCluster

    if scheduler:
        try:
            c = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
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
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
    except KeyboardInterrupt:
        raise SweepError("interrupted while the local Dask cluster started; no run was made",
                         resumable=True, interrupted=True) from None
    except Exception as exc:
        raise SweepError(f"could not start a local Dask cluster of {n} workers "
                         f"({_one_line(exc)})") from None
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
def _write_json(out: Path, sweep: Sweep, state: dict) -> None:
    from ...provenance import provenance
    from ...scenario import robot_from_scenario
    from ...simulation import jsonable

    doc = {"sweep": sweep.describe(), **state, "provenance": provenance()}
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


def _check_resume(out: Path, sweep: Sweep) -> None:
    file = out / SWEEP_JSON
    if not file.exists():
        return
    try:
        old = json.loads(file.read_text()).get("sweep", {})
    except (OSError, ValueError):
        return
    if old.get("base_hash") not in (None, sweep.base_hash):
        raise SweepError(f"{out}: the base scenario (or per_run_seed) differs from the one the "
                         "recorded runs used; choose another output folder")


def _execute(sweep, table, path, todo, skipped, client, scheduler, workers, progress,
             log=None) -> int:
    """Submit the runs not yet recorded and append each finished one; returns how many ran."""
    if not todo:
        return 0
    ran = 0
    bar = _Progress(len(sweep.points), skipped, enabled=progress, log=log)
    with _connect(client, scheduler, workers) as cl:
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
                table.append(rows)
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
    """The rows of a results file and how many are ok, partial and failed (for sweep.json)."""
    _, rows = read_results(path)
    status = [r.get("status") for r in rows]
    return {"rows": len(rows), "ok": status.count("ok"), "partial": status.count("partial"),
            "failed": status.count("error")}


def run_sweep(sweep: Sweep, out, *, scheduler: str | None = None, workers: int | None = None,
              resume: bool = False, client=None, progress: bool = True,
              log=None) -> SweepOutcome:
    """Run every point of a sweep on Dask and record the results in ``out``.

    Parameters
    ----------
    sweep : Sweep
        From :func:`~antibacklash.studies.sweep.load_sweep`.
    out : path-like
        Output folder (``results.csv``, ``sweep.json``; the figure ``sweep.png`` is
        :func:`antibacklash.reporting.write_sweep_figure`).
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:8786``); default: a LocalCluster.
    workers : int, optional
        Worker processes of the LocalCluster (one thread each); default one per CPU core.
    resume : bool
        Continue ``out/results.csv``: runs already recorded (ok or not) are skipped. Without it an
        existing ``results.csv`` holding rows is an error.
    client : distributed.Client, optional
        Use this client (and its cluster) instead of starting one.
    progress : bool
        Show the progress: a bar on a terminal, else a line through ``log`` once a second.
    log : callable, optional
        ``log(text)`` for notes and progress lines (default: this module's logger, INFO).

    Returns
    -------
    SweepOutcome

    Raises
    ------
    SweepError
        Existing results without ``resume``, results of another sweep, no connection to the
        scheduler, the cluster lost, or an interruption (the runs finished so far are kept).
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
    out.mkdir(parents=True, exist_ok=True)
    path = out / RESULTS_NAME
    try:
        table = ResultsFile(path, sweep.keys, resume=resume)
    except FileExistsError:
        raise SweepError(f"{path} exists: resume that sweep, or choose another output folder",
                         resumable=True) from None
    for line, _, reason in table.rejected:
        log(f"note: {path}: line {line}: {reason}; not counted as a finished run (it runs "
            "again)")
    if table.done:
        _check_resume(out, sweep)
    t0 = time.perf_counter()
    todo = [p for p in sweep.points if p.run_id not in table.done]
    skipped = len(sweep.points) - len(todo)
    _write_json(out, sweep, {"state": "running"})
    _write_scenario(out, sweep, log)
    ran = 0
    try:
        ran = _execute(sweep, table, path, todo, skipped, client, scheduler, workers, progress,
                       log)
    except SweepError as exc:
        try:
            counts = _counts(path)
        except SweepError:  # the results file itself is what failed
            counts = {}
        _write_json(out, sweep, {"state": "interrupted" if exc.interrupted else "failed",
                                 "message": str(exc), **counts})
        raise
    table.sort()
    counts = _counts(path)
    elapsed = time.perf_counter() - t0
    outcome = SweepOutcome(out=out, results=path, points=len(sweep.points), rows=counts["rows"],
                           skipped=skipped, ran=ran, ok=counts["ok"], partial=counts["partial"],
                           failed=counts["failed"], figure=None, elapsed_s=elapsed)
    _write_json(out, sweep, {"state": "complete", **counts})
    return outcome
