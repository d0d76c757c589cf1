"""The documentation site builds without a warning, and its notebooks run: in a temporary
folder, leaving every other file as it was and Matplotlib's backend as the kernel set it."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "docs" / "notebooks").glob("*.ipynb"))
#: Not the notebooks' files: version control, environments, caches of Python and of the tools.
SKIP = {".git", ".venv", ".ci-venv", "__pycache__", ".pytest_cache", ".hypothesis",
        ".mypy_cache", ".ruff_cache", ".import_linter_cache", ".cache"}


def _snapshot() -> dict:
    """Every file of the project with its size and modification time."""
    files = {}
    for folder, dirs, names in os.walk(ROOT):
        dirs[:] = [d for d in dirs if d not in SKIP and not d.endswith(".egg-info")]
        for name in names:
            p = Path(folder) / name
            st = p.stat()
            files[str(p.relative_to(ROOT))] = (st.st_size, st.st_mtime_ns)
    return files


@pytest.fixture
def jupyter_home(tmp_path, monkeypatch):
    """The kernel's own files (connection files, IPython profile, Matplotlib cache) in tmp."""
    for var, sub in (("JUPYTER_RUNTIME_DIR", "runtime"), ("IPYTHONDIR", "ipython"),
                     ("MPLCONFIGDIR", "mpl"), ("JUPYTER_DATA_DIR", "data")):
        (tmp_path / sub).mkdir()
        monkeypatch.setenv(var, str(tmp_path / sub))
    return tmp_path


def test_there_are_two_notebooks():
    assert [p.stem for p in NOTEBOOKS] == ["sweep_study", "torque_distribution"]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs_in_a_temporary_folder_and_writes_nothing_else(notebook, jupyter_home,
                                                                    tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    work = tmp_path / "cwd"
    work.mkdir()
    before = _snapshot()
    nb = nbformat.read(notebook, as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(work)}}).execute()
    assert _snapshot() == before  # no file of the project written or changed
    assert list(work.iterdir()) == []  # and none left in its working folder
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error" or o.get("name") == "stderr"]
    assert not errors, errors
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                   for o in c.get("outputs", []))
    if notebook.stem == "torque_distribution":  # the walk-through reached its last cell
        assert "backend unchanged" in text and "u1_Nm" in str(nb.cells[-2].outputs)


def test_site_builds_in_strict_mode(jupyter_home, tmp_path):
    pytest.importorskip("mkdocs")
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f",
                           str(ROOT / "mkdocs.yml"), "-d", str(site)], cwd=tmp_path,
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "WARNING" not in proc.stderr.replace("[IPKernelApp] WARNING", "")
    for page in ("index.html", "api/simulation/index.html", "guide/results/index.html",
                 "notebooks/torque_distribution/index.html",
                 "notebooks/sweep_study/index.html"):
        assert (site / page).stat().st_size > 0, page
    rendered = (site / "notebooks/torque_distribution/index.html").read_text()
    assert "u1_Nm" in rendered and "backend unchanged" in rendered  # executed when built
    assert "antibacklash.simulation.Result.to_dataframe" in (
        site / "api/simulation/index.html").read_text()
