"""Nothing lost, no one let in: exhausted resources, changed inputs, concurrency, the network.

A full disk is simulated two ways: an ``OSError`` injected at every file a folder writer opens
(each errno of :data:`antibacklash.files.RESOURCE_ERRNOS` in turn), and a real full tmpfs in a
user and mount namespace where the system allows one (skipped with the reason otherwise).
"""

import builtins
import errno
import io
import json
import logging
import os
import shutil
import signal
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from antibacklash import files
from antibacklash.cli import main
from antibacklash.errors import FolderBusyError, OutputError, SweepError

ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EACCES, errno.EROFS)
TINY = {"duration": 0.05, "runs": [{"type": "idc", "antibacklash": "none"}]}
TINY_TOML = 'duration = 0.05\n[[runs]]\ntype = "idc"\nantibacklash = "none"\n'


def _tree(folder: Path) -> dict:
    """Every file under ``folder`` (hidden ones too) -> its digest."""
    return {str(p.relative_to(folder)): files.sha256(p) for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name != files.LOCK_NAME}


@contextmanager
def failing_open(under: Path, at: int, err: int, named: bool = True):
    """Open for writing fails with ``err`` at the ``at``-th such open of a file under ``under``
    (``named``: the error carries the file name, as ``open`` gives it; else none, as a failed
    ``write`` gives it). Yields the count of such opens."""
    real = io.open
    seen = [0]
    full: set[str] = set()  # the file that failed fails again (zipfile retries another mode)

    def fake(file, mode="r", *args, **kwargs):
        if isinstance(file, (str, os.PathLike)) and any(c in mode for c in "wax+") \
                and str(under) in os.path.abspath(os.fspath(file)):
            seen[0] += 1
            if seen[0] - 1 == at or os.fspath(file) in full:
                full.add(os.fspath(file))
                raise OSError(err, os.strerror(err), *((os.fspath(file),) if named else ()))
        return real(file, mode, *args, **kwargs)

    old = builtins.open
    builtins.open = io.open = fake
    try:
        yield seen
    finally:
        builtins.open, io.open = old, real


@pytest.fixture(scope="module")
def study():
    from antibacklash.scenario import scenario_from_dict
    from antibacklash.studies.paper import experiment

    return experiment(scenario_from_dict(TINY))


@pytest.fixture
def quick_figures(monkeypatch):
    """The writer's figures as empty Figures: the write sites stay, the drawing is skipped."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from antibacklash.reporting import experiment_writer

    def blank(*args, **kwargs):
        fig = Figure(figsize=(1, 1))
        FigureCanvasAgg(fig)
        return fig

    for name in ("torques_figure", "tracking_figure", "energy_figure", "penalty_figure"):
        monkeypatch.setattr(experiment_writer.figures, name, blank)
    monkeypatch.setattr(experiment_writer, "plot_reference", blank)


# ------------------------------------------------------------------- exhausted resources
@pytest.mark.parametrize("err", ERRNOS)
def test_a_file_is_replaced_whole_or_not_at_all(tmp_path, err):
    file = tmp_path / "a.json"
    files.write_text(file, "earlier")
    with failing_open(tmp_path, 0, err), pytest.raises(OutputError) as info:
        files.write_text(file, "later")
    assert file.read_text() == "earlier" and os.listdir(tmp_path) == ["a.json"]
    assert str(info.value) == f"{file}: cannot be written ({os.strerror(err)}, " \
                              f"{errno.errorcode[err]})"


def test_every_write_site_of_a_folder_fails_with_one_line_and_keeps_the_earlier_run(
        study, quick_figures, tmp_path):
    from antibacklash.reporting import write_experiment_folder

    out = tmp_path / "o"
    write_experiment_folder(study, out)
    earlier = _tree(out)
    with failing_open(tmp_path / "count", 10**9, errno.ENOSPC) as seen:  # the write sites
        write_experiment_folder(study, tmp_path / "count")
    sites = seen[0]
    assert sites >= 11  # summaries, scenario, a run's three files, figures, the manifest twice
    for k in range(sites):
        err = ERRNOS[k % len(ERRNOS)]
        with failing_open(out, k, err, named=k % 2 == 0), pytest.raises(OutputError) as info:
            write_experiment_folder(study, out)
        message = str(info.value)
        assert "\n" not in message and os.strerror(err) in message, message
        assert message.startswith(str(out)), message
        assert ".antibacklash-staging" not in message and ".tmp" not in message, message
        after = _tree(out)
        if k < sites - 1:  # before the files move into place: the earlier run, untouched
            assert after == earlier and "keeps the files it held before" in message, k
        else:  # the last manifest: the folder says it is incomplete
            assert json.loads((out / "manifest.json").read_text())["complete"] is False
            assert "marks the folder incomplete" in message
            assert not any(".tmp" in name for name in after)
        assert not (out / ".antibacklash-staging").exists()
    manifest = json.loads((out / "manifest.json").read_text())
    assert set(manifest["sha256"]) == set(manifest["files"]) - {"manifest.json"}


def test_a_full_disk_is_one_line_and_exit_1_from_the_command_line(tmp_path, quick_figures,
                                                                  capsys):
    scen = tmp_path / "s.toml"
    scen.write_text(TINY_TOML)
    out = tmp_path / "o"
    with failing_open(out, 6, errno.ENOSPC, named=False):  # a figure, after the run's files
        assert main(["run", str(scen), "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    last = err.splitlines()[-1]  # after the progress lines of the run
    assert last.startswith(f"antibacklash: error: {out}/fig3_trajectory.png: cannot be "
                           "written (No space left on device, ENOSPC)"), err
    assert not (out / "manifest.json").exists() and not (out / "summary.json").exists()


_TMPFS_SCRIPT = r"""
import json, os, sys
from pathlib import Path
from antibacklash import files
from antibacklash.errors import OutputError
from antibacklash.reporting import write_experiment_folder
from antibacklash.scenario import scenario_from_dict
from antibacklash.studies.paper import experiment

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from antibacklash.reporting import experiment_writer

def blank(*args, **kwargs):  # small figures: the write sites stay, the drawing is skipped
    fig = Figure(figsize=(1, 1))
    FigureCanvasAgg(fig)
    return fig

for name in ("torques_figure", "tracking_figure", "energy_figure", "penalty_figure"):
    setattr(experiment_writer.figures, name, blank)
experiment_writer.plot_reference = blank
disk = Path(sys.argv[1])
study = experiment(scenario_from_dict(json.loads(sys.argv[2])))
write_experiment_folder(study, disk / "o")
earlier = {p.name: files.sha256(p) for p in (disk / "o").rglob("*") if p.is_file()}
fd = os.open(disk / "filler", os.O_WRONLY | os.O_CREAT)  # fill the disk to its last block
try:
    while True:
        os.write(fd, b"x" * 4096)
except OSError:
    os.close(fd)
try:
    write_experiment_folder(study, disk / "o")
    message = None
except OutputError as exc:
    message = str(exc)
after = {p.name: files.sha256(p) for p in (disk / "o").rglob("*") if p.is_file()}
print(json.dumps({"message": message, "intact": after == earlier,
                  "manifest": json.loads((disk / "o" / "manifest.json").read_text())}))
"""


def _namespace_tmpfs() -> str | None:
    """Why a tmpfs cannot be mounted here (None: it can)."""
    if shutil.which("unshare") is None:
        return "no unshare command"
    probe = subprocess.run(["unshare", "--user", "--map-root-user", "--mount", "sh", "-c",
                            "mount -t tmpfs -o size=64k tmpfs /mnt"], capture_output=True,
                           text=True)
    return None if probe.returncode == 0 else ("user namespaces cannot mount a tmpfs here: "
                                               + probe.stderr.strip())


@pytest.mark.slow
def test_a_real_full_disk_keeps_the_earlier_run(tmp_path):
    why = _namespace_tmpfs()
    if why:
        pytest.skip(why)
    disk = tmp_path / "disk"
    disk.mkdir()
    script = tmp_path / "fill.py"
    script.write_text(_TMPFS_SCRIPT)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    run = subprocess.run(
        ["unshare", "--user", "--map-root-user", "--mount", "sh", "-c",
         f'mount -t tmpfs -o size=2m tmpfs "{disk}" && exec "{sys.executable}" "{script}" '
         f'"{disk}" \'{json.dumps(TINY)}\''], capture_output=True, text=True, env=env,
        timeout=300)
    assert run.returncode == 0, run.stderr
    doc = json.loads(run.stdout.strip().splitlines()[-1])
    assert doc["message"] and "No space left on device" in doc["message"], doc
    assert doc["intact"] and doc["manifest"]["complete"] is True, doc


def test_a_cut_off_append_leaves_no_part_of_a_row(tmp_path, monkeypatch):
    from antibacklash.studies.sweep import results

    table = results.ResultsFile(tmp_path / "results.csv", ["a"])
    row = {"run_id": "r1", "index": 0, "scenario_run": 0, "a": 1.0, "status": "ok",
           "error": "", "wall_s": 0.1, "cpu_s": 0.1}
    table.append([row])
    before = (tmp_path / "results.csv").read_bytes()
    real = os.write
    calls = [0]

    def half_then_full(fd, data):
        calls[0] += 1
        if calls[0] == 1:
            return real(fd, bytes(data[: len(data) // 2]))
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(results.os, "write", half_then_full)
    with pytest.raises(OutputError, match="No space left"):
        table.append([{**row, "run_id": "r2", "index": 1}])
    monkeypatch.setattr(results.os, "write", real)
    assert (tmp_path / "results.csv").read_bytes() == before


# ------------------------------------------------------------------------------ sweeps
distributed = pytest.importorskip("distributed")
TWO = {"scenario": {"duration": 0.05, "controller": {"type": "idc", "antibacklash": "optimal"}},
       "grid": {"rl_margin": [0.5, 1.0]}}


@pytest.fixture(scope="module")
def client1():
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None, silence_logs=logging.ERROR,
                                  scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}) as c, \
            distributed.Client(c) as client:
        yield client


@pytest.mark.slow
def test_a_full_disk_stops_the_sweep_and_keeps_every_finished_row(client1, tmp_path,
                                                                  monkeypatch):
    from antibacklash.studies.sweep import ResultsFile, read_results, run_sweep, sweep_from_dict

    four = {**TWO, "grid": {**TWO["grid"], "controller.antibacklash": ["none", "optimal"]}}
    sweep = sweep_from_dict(four)
    real = ResultsFile.append
    done = [0]

    def append(self, rows):
        if done[0] == 1:
            raise files.output_error(self.path, OSError(errno.ENOSPC, "No space left on device"))
        done[0] += 1
        real(self, rows)

    monkeypatch.setattr(ResultsFile, "append", append)
    with pytest.raises(OutputError) as info:
        run_sweep(sweep, tmp_path, client=client1, progress=False)
    assert info.value.resumable and "the sweep stopped" in str(info.value)
    assert len(read_results(tmp_path)[1]) == 1
    assert json.loads((tmp_path / "sweep.json").read_text())["state"] == "failed"
    monkeypatch.setattr(ResultsFile, "append", real)
    again = run_sweep(sweep, tmp_path, client=client1, progress=False, resume=True)
    ids = [r["run_id"] for r in read_results(tmp_path)[1]]
    assert again.skipped == 1 and again.ran == 3 and sorted(ids) == sorted(set(ids))
    assert len(ids) == 4


@pytest.mark.slow
def test_resume_with_another_grid_refuses_or_sets_the_rows_apart(client1, tmp_path, capsys):
    from antibacklash.studies.sweep import read_results, run_sweep, sweep_from_dict

    run_sweep(sweep_from_dict(TWO), tmp_path, client=client1, progress=False)
    other = sweep_from_dict({**TWO, "grid": {"rl_margin": [2.0, 3.0]}})
    with pytest.raises(SweepError) as info:
        run_sweep(other, tmp_path, client=client1, progress=False, resume=True)
    message = str(info.value)
    assert "\n" not in message and "[grid] rl_margin: [0.5, 1.0] recorded, [2.0, 3.0] now" \
        in message, message
    changed = sweep_from_dict({**TWO, "scenario": {**TWO["scenario"], "duration": 0.04}})
    with pytest.raises(SweepError, match="the base scenario"):
        run_sweep(changed, tmp_path, client=client1, progress=False, resume=True)
    assert len(read_results(tmp_path)[1]) == 2  # nothing mixed in
    # without sweep.json, the rows themselves show the other grid
    sweep_json = tmp_path / "sweep.json"
    kept = sweep_json.read_text()
    sweep_json.unlink()
    with pytest.raises(SweepError, match="2 runs this sweep does not have"):
        run_sweep(other, tmp_path, client=client1, progress=False, resume=True)
    sweep_json.write_text(kept)
    notes = []
    again = run_sweep(other, tmp_path, client=client1, progress=False, resume=True,
                      set_aside=True, log=notes.append)
    assert again.ran == 2 and again.skipped == 0
    (apart,) = tmp_path.glob("results.before-*.csv")
    assert {r["rl_margin"] for r in read_results(apart)[1]} == {0.5, 1.0}
    assert {r["rl_margin"] for r in read_results(tmp_path)[1]} == {2.0, 3.0}
    assert any("set apart" in n for n in notes)
    # a resume across package versions says so
    doc = json.loads(sweep_json.read_text())
    doc["provenance"]["antibacklash"] = "0.0.1"
    sweep_json.write_text(json.dumps(doc))
    notes.clear()
    run_sweep(other, tmp_path, client=client1, progress=False, resume=True, log=notes.append)
    assert any("made by antibacklash 0.0.1" in n for n in notes), notes


def test_resume_and_set_aside_from_the_command_line(tmp_path, capsys):
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text("[scenario]\nduration = 0.05\n[grid]\nrl_margin = [0.5]\n")
    assert main(["sweep", str(sweep_file), "--set-aside"]) == 2
    assert "--set-aside" in capsys.readouterr().err


def _wide_results(path: Path, rows: int) -> int:
    metrics = [f"m{i}" for i in range(32)]  # 40 columns, as the example sweeps' rows
    head = ["run_id", "index", "scenario_run", "a", "status", "error", "wall_s", "cpu_s", *metrics]
    with open(path, "w") as fh:
        fh.write(",".join(head) + "\n")
        tail = ",".join(repr(0.1234567891234 * i) for i in range(32))
        for i in range(rows):
            fh.write(f"{i:016x},{i},0,{i * 0.5!r},ok,,0.01,0.01,{tail}\n")
    return path.stat().st_size


def test_a_sweep_of_100000_rows_resumes_in_bounded_time_and_memory(tmp_path):
    import tracemalloc

    from antibacklash.studies.sweep import ResultsFile

    path = tmp_path / "results.csv"
    _wide_results(path, 100_000)
    t0 = time.perf_counter()
    table = ResultsFile(path, ["a"], resume=True)
    elapsed = time.perf_counter() - t0
    assert len(table.done) == 100_000 and table.rows_recorded == 100_000
    assert elapsed < 20, elapsed  # 1-4 s here (benchmarks/bench_sweep_resume.py)
    # memory: what is kept per run (its id and key), not its row; tracemalloc is slow, so on
    # 5000 rows (benchmarks/bench_sweep_resume.py measures the peak of 100 000 in a process)
    size = _wide_results(path, 5000)
    tracemalloc.start()
    ResultsFile(path, ["a"], resume=True)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 250 * 5000 + 2**20 and peak < size / 2, (peak, size)


# ------------------------------------------------------------------------- changed files
def test_report_names_the_files_that_no_longer_match_the_manifest(study, quick_figures,
                                                                  tmp_path, capsys):
    from antibacklash.reporting import write_experiment_folder
    from antibacklash.reporting.report import build_report

    out = tmp_path / "o"
    write_experiment_folder(study, out)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["version"] and manifest["inputs"]["document_sha256"]
    assert "changed" not in build_report(out)
    with open(out / "summary.md", "a") as fh:
        fh.write("edited\n")
    (out / "energy.png").unlink()
    assert main(["report", str(out)]) == 0
    err = capsys.readouterr().err
    assert "summary.md (changed)" in err and "energy.png (missing)" in err, err
    report = (out / "report.html").read_bytes()
    assert b"summary.md (changed)" in report
    with failing_open(out, 0, errno.EDQUOT):  # the quota is full: the earlier report stays
        assert main(["report", str(out)]) == 1
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last == (f"antibacklash: error: {out / 'report.html'}: cannot be written "
                    f"({os.strerror(errno.EDQUOT)}, EDQUOT)"), last
    assert (out / "report.html").read_bytes() == report


# --------------------------------------------------------------------------- concurrency
# Another process holding a folder's lock as lock_folder takes it (flock on the lock file, its
# pid and command written in it), without the package's import time.
_HOLDER = """
import fcntl, os, sys, time
fd = os.open(os.path.join(sys.argv[1], ".antibacklash.lock"), os.O_RDWR | os.O_CREAT)
fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
os.ftruncate(fd, 0)
os.pwrite(fd, f"pid {os.getpid()}: antibacklash run --out held".encode(), 0)
print("locked", flush=True)
time.sleep(120)
"""
_PROBE = """
import fcntl, os, sys
fd = os.open(os.path.join(sys.argv[1], ".antibacklash.lock"), os.O_RDWR | os.O_CREAT)
try:
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    print("free")
except BlockingIOError:
    print("held")
"""


def test_a_second_command_on_a_folder_in_use_refuses_at_once(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    scen = tmp_path / "s.toml"
    scen.write_text(TINY_TOML)
    holder = subprocess.Popen([sys.executable, "-c", _HOLDER, str(out)],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        assert main(["run", str(scen), "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()  # before any run: no progress line
        assert len(err.splitlines()) == 1 and "another antibacklash command is writing" in err
        assert f"pid {holder.pid}: antibacklash run --out held" in err
        from antibacklash.studies.sweep import run_sweep, sweep_from_dict

        with pytest.raises(FolderBusyError):
            run_sweep(sweep_from_dict(TWO), out, progress=False)
        assert not (out / "results.csv").exists()
    finally:
        holder.send_signal(signal.SIGKILL)  # a crash: the kernel drops its lock
        holder.wait()
    with files.lock_folder(out):  # at once, nothing to clean up
        pass


def test_the_lock_is_reentrant_within_a_process(tmp_path):
    def probe():
        return subprocess.run([sys.executable, "-c", _PROBE, str(tmp_path)], text=True,
                              capture_output=True).stdout.strip()

    first = files.lock_folder(tmp_path)
    with files.lock_folder(tmp_path):
        pass
    assert probe() == "held"  # still held after the inner release
    first.release()
    assert probe() == "free"


# ------------------------------------------------------------------------------ network
def _listening() -> set[tuple[str, int]]:
    """The (address, port) of every socket this process and its children listen on."""
    psutil = pytest.importorskip("psutil")
    procs = [psutil.Process(), *psutil.Process().children(recursive=True)]
    found = set()
    for p in procs:
        try:
            found |= {(c.laddr.ip, c.laddr.port) for c in p.net_connections(kind="inet")
                      if c.status == psutil.CONN_LISTEN}
        except psutil.Error:
            pass
    return found


@pytest.mark.slow
def test_the_local_cluster_listens_on_loopback_only_dashboard_included():
    from antibacklash.studies.sweep.runner import _connect

    before = _listening()
    with _connect(None, None, 1, "127.0.0.1:0") as client:
        assert client.dashboard_link.startswith("http://127.0.0.1:")
        assert client.scheduler.address.startswith("tcp://127.0.0.1:")
        opened = _listening() - before
    # the scheduler, its HTTP server with the dashboard, the worker and its nanny
    assert len(opened) >= 4 and {ip for ip, _ in opened} == {"127.0.0.1"}, opened


def test_the_dashboard_is_off_unless_asked_for():
    from antibacklash.cli.main import build_parser

    parser = build_parser()
    assert parser.parse_args(["sweep", "s.toml"]).dashboard is None
    assert parser.parse_args(["sweep", "s.toml", "--dashboard"]).dashboard == "127.0.0.1:8787"
    assert parser.parse_args(["sweep", "s.toml", "--dashboard", ":9000"]).dashboard == ":9000"


@pytest.mark.slow
def test_a_sweep_on_a_tls_scheduler_with_certificates_made_here(tmp_path):
    trustme = pytest.importorskip("trustme")
    from distributed.security import Security

    from antibacklash.studies.sweep import read_results, run_sweep, sweep_from_dict

    ca = trustme.CA()
    server = ca.issue_cert("127.0.0.1", "localhost")
    client = ca.issue_cert("antibacklash-client")
    ca_file, server_file, client_file = (tmp_path / n for n in ("ca.pem", "server.pem",
                                                                "client.pem"))
    ca.cert_pem.write_to_path(str(ca_file))
    server.private_key_and_cert_chain_pem.write_to_path(str(server_file))
    client.private_key_and_cert_chain_pem.write_to_path(str(client_file))
    sec = Security(tls_ca_file=str(ca_file), tls_scheduler_cert=str(server_file),
                   tls_worker_cert=str(server_file), tls_client_cert=str(server_file),
                   require_encryption=True)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  protocol="tls://", host="127.0.0.1", security=sec,
                                  dashboard_address=None, silence_logs=logging.ERROR,
                                  scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}
                                  ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tls://127.0.0.1:")
        with pytest.raises(SweepError, match="needs the CA certificate"):
            run_sweep(sweep_from_dict(TWO), tmp_path / "none", scheduler=address,
                      progress=False)
        with pytest.raises(SweepError, match="need a tls:// scheduler"):
            run_sweep(sweep_from_dict(TWO), tmp_path / "plain", progress=False,
                      scheduler=address.replace("tls://", "tcp://"),
                      tls={"tls_ca": str(ca_file)})
        outcome = run_sweep(sweep_from_dict(TWO), tmp_path / "tls", scheduler=address,
                            tls={"tls_ca": str(ca_file), "tls_cert": str(client_file)},
                            progress=False)
    assert outcome.complete and len(read_results(tmp_path / "tls")[1]) == 2
