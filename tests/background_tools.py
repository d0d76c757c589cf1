"""A development tool that takes half a minute (mypy on ``src/``), started in a subprocess as
soon as the session knows that its test is selected, so that it runs beside the first tests on
the second core; its test then waits for it and asserts on its exit code and output, as if it
had run it there (docs/testing.md, "Running the tests")."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The tests whose tool starts early, by node id, and the tool's command line.
EARLY = {"tests/test_layout.py::test_mypy_is_clean_on_src": ["mypy"]}

_started: dict[str, tuple[subprocess.Popen, object]] = {}


def tool(name: str) -> str:
    """The tool's executable, beside this Python's or on the PATH."""
    path = shutil.which(name, path=str(Path(sys.executable).parent)) or shutil.which(name)
    assert path, f"{name} is not installed (it is in the test extra of pyproject.toml)"
    return path


def start(nodeids) -> None:
    """Start the tool of each selected test of EARLY (not in an xdist worker: there each test
    runs its tool itself, as a worker cannot tell which tests it will be given). A tool that is
    not installed is left to its test, which says so."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return
    for nodeid in nodeids:
        args = EARLY.get(nodeid)
        if args is None or nodeid in _started:
            continue
        exe = shutil.which(args[0], path=str(Path(sys.executable).parent)) or shutil.which(args[0])
        if exe is None:
            continue
        out = tempfile.TemporaryFile(mode="w+")
        proc = subprocess.Popen([exe, *args[1:]], cwd=ROOT, stdout=out, stderr=subprocess.STDOUT,
                                text=True)
        _started[nodeid] = (proc, out)


def result(nodeid: str) -> tuple[int, str]:
    """(exit code, stdout and stderr) of the test's tool: the early run's, or a run now."""
    got = _started.pop(nodeid, None)
    if got is None:
        args = EARLY[nodeid]
        res = subprocess.run([tool(args[0]), *args[1:]], cwd=ROOT, capture_output=True,
                             text=True)
        return res.returncode, res.stdout + res.stderr
    proc, out = got
    proc.wait()
    out.seek(0)
    text = out.read()
    out.close()
    return proc.returncode, text


def stop() -> None:
    """End the tools whose tests did not run (an interrupted or failed-fast session)."""
    for proc, out in _started.values():
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        out.close()
    _started.clear()
