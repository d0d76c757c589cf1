"""A release that installs: the sdist carries what the tests read, the wheel the package.

The build itself (``python -m build``: an isolated environment, setuptools fetched from the
package index, about 40 s) runs only with ``ANTIBACKLASH_RELEASE_TEST=1``; docs/testing.md ("A
release") records the full check by hand: the wheel installed in a fresh environment and the
suite run from the unpacked sdist.
"""

import os
import re
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _grafted() -> set[str]:
    text = (ROOT / "MANIFEST.in").read_text()
    return set(re.findall(r"^(?:graft|include)\s+(\S+)", text, re.M))


def test_the_sdist_manifest_carries_what_the_tests_read():
    grafted = _grafted()
    read = set()  # the top-level folders and files the tests name
    for test in (ROOT / "tests").glob("*.py"):
        read |= set(re.findall(r'ROOT\s*/\s*"([\w.-]+)"', test.read_text()))
    read |= {"tests", "examples", "docs", "mkdocs.yml"}
    missing = {name for name in read if (ROOT / name).exists()} - grafted - {
        "src", "pyproject.toml", "README.md", "MANIFEST.in", "LICENSE"}  # setuptools adds these
    assert not missing, f"MANIFEST.in lacks {sorted(missing)}"


@pytest.mark.slow
@pytest.mark.skipif(os.environ.get("ANTIBACKLASH_RELEASE_TEST") != "1",
                    reason="builds the sdist and wheel in an isolated environment (needs the "
                           "package index, ~40 s): set ANTIBACKLASH_RELEASE_TEST=1")
def test_build_makes_an_sdist_and_a_wheel_that_twine_accepts(tmp_path):
    pytest.importorskip("build")
    pytest.importorskip("twine")
    subprocess.run([sys.executable, "-m", "build", "--outdir", str(tmp_path), str(ROOT)],
                   check=True, capture_output=True, text=True)
    (sdist,) = tmp_path.glob("*.tar.gz")
    (wheel,) = tmp_path.glob("*.whl")
    check = subprocess.run([sys.executable, "-m", "twine", "check", str(sdist), str(wheel)],
                           capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr
    with tarfile.open(sdist) as tar:
        names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
    for needed in ("tests/test_data_safety.py", "tests/conftest.py", "examples/scenario.toml",
                   "docs/design.md", "docs/sweeps.md", "mkdocs.yml", "benchmarks/bench_sweep.py",
                   "src/antibacklash/files.py", "src/antibacklash/py.typed"):
        assert needed in names, needed
    with zipfile.ZipFile(wheel) as whl:
        inside = set(whl.namelist())
    assert "antibacklash/files.py" in inside and "antibacklash/py.typed" in inside
    assert not any(n.startswith("tests/") for n in inside)
