"""The documentation site builds without a warning and without a raw Sphinx role, its notebooks
and the guide's Python blocks run: in a temporary folder, leaving every other file as it was and
Matplotlib's backend as the kernel set it."""

import ast
import importlib
import importlib.util
import inspect
import os
import re
import shutil
import subprocess
import sys
import textwrap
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


@pytest.mark.docs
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


@pytest.mark.docs
def test_site_builds_in_strict_mode(jupyter_home, tmp_path):
    pytest.importorskip("mkdocs")
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    before = _snapshot()
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f",
                           str(ROOT / "mkdocs.yml"), "-d", str(site)], cwd=tmp_path,
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert _snapshot() == before  # the build and its notebook runs wrote into tmp only
    assert "WARNING" not in proc.stderr.replace("[IPKernelApp] WARNING", "")
    for page in ("index.html", "api/simulation/index.html", "guide/results/index.html",
                 "notebooks/torque_distribution/index.html",
                 "notebooks/sweep_study/index.html"):
        assert (site / page).stat().st_size > 0, page
    rendered = (site / "notebooks/torque_distribution/index.html").read_text()
    assert "u1_Nm" in rendered and "backend unchanged" in rendered  # executed when built
    assert "antibacklash.simulation.Result.to_dataframe" in (
        site / "api/simulation/index.html").read_text()
    # The docstrings' Sphinx markup is converted (docs/griffe_roles.py): no raw role on any page,
    # roles are links, literal blocks and doctests are code.
    pages = {p: p.read_text() for p in site.rglob("*.html")}
    raw = {str(p.relative_to(site)): RAW_ROLE.findall(t) for p, t in pages.items()
           if RAW_ROLE.search(t)}
    assert raw == {}
    assert not any("<autoref" in t or "&lt;autoref" in t for t in pages.values())
    trajectory = (site / "api/trajectory/index.html").read_text()
    assert 'href="#antibacklash.trajectory.Reference"><code>Reference</code></a>' in trajectory
    control = (site / "api/control/index.html").read_text()
    assert control.count('<span class="gp">&gt;&gt;&gt; </span>') == 3  # the example, as code


# --------------------------------------------------------------------------- docstrings
#: The modules of the API reference (docs/api): their public functions and classes are checked.
API_MODULES = ["antibacklash", "antibacklash.provenance", "antibacklash.kernel_cache",
               "antibacklash.errors"] + [
    f"antibacklash.{m}" for m in (
        "robot", "trajectory", "allocation", "control", "plants", "timing", "simulation",
        "scenario", "studies", "reporting", "cli", "reporting.figures", "simulation.plot",
        "reporting.workspace", "reporting.animation", "reporting.report", "reporting.scene3d",
        "reporting.experiment_writer", "reporting.backlash_writer", "reporting.methods_writer",
        "reporting.plan_writer", "reporting.sweep_writer", "reporting.writing",
        "reporting.folder", "trajectory.rotation", "studies.paper", "studies.backlash_study",
        "studies.methods",
        "studies.coincidence", "studies.plan", "studies.sweep", "studies.sweep.values", "studies.workspace",
        "studies.design", "reporting.design_writer",
        "studies.single_run", "studies.stopping", "studies.progress", "robot.parameters",
        "robot.mixed", "robot.pinocchio", "robot.loading", "robot.units", "plants.gear", "plants.sensing",
        "workspace", "workspace.inclusion", "workspace.maps", "studies.backlash_free",
        "reporting.workspace_writer", "cli.workspace",
        "schema", "files", "deprecations")]


def _sections(doc: str | None) -> set[str]:
    """The numpydoc section titles of a docstring (a title underlined with dashes)."""
    return set(re.findall(r"^(\w[\w ]*)\n-{3,}\s*$", doc or "", re.M))


def _returns_value(func) -> bool:
    """Whether the function's own body returns a value or yields (nested functions aside)."""
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(func))).body[0]
    except (OSError, TypeError):
        return False
    stack = list(ast.iter_child_nodes(tree))
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)):
            continue
        if isinstance(node, ast.Return) and node.value is not None and not (
                isinstance(node.value, ast.Constant) and node.value.value is None):
            return True
        if isinstance(node, (ast.Yield, ast.YieldFrom)):
            return True
        stack.extend(ast.iter_child_nodes(node))
    return False


def _arguments(func) -> list[str]:
    try:
        return [p for p in inspect.signature(func).parameters if p not in ("self", "cls")]
    except (TypeError, ValueError):
        return []


def _method_doc(cls, name: str) -> str | None:
    """A method's docstring, or the one it inherits (as :func:`inspect.getdoc` finds it)."""
    for base in cls.__mro__:
        member = vars(base).get(name)
        func = getattr(member, "__func__", member)
        if getattr(func, "__doc__", None):
            return inspect.cleandoc(func.__doc__)
    return None


def docstring_problems() -> list[tuple[str, str]]:
    """(name, what is missing) for every public function, method and class of the API."""
    out, seen = [], set()

    def check_function(func, name, doc):
        if not doc:
            out.append((name, "no docstring"))
            return
        sections = _sections(doc)
        if _arguments(func) and not sections & {"Parameters", "Other Parameters"}:
            out.append((name, "no Parameters section"))
        if _returns_value(func) and not sections & {"Returns", "Yields"}:
            out.append((name, "no Returns section"))

    for modname in API_MODULES:
        module = importlib.import_module(modname)
        names = getattr(module, "__all__", None) or [n for n in vars(module) if n[0] != "_"]
        for attr in names:
            obj = getattr(module, attr, None)
            if not str(getattr(obj, "__module__", "")).startswith("antibacklash") or id(obj) in seen:
                continue
            seen.add(id(obj))
            name = f"{obj.__module__}.{obj.__qualname__}"
            if inspect.isfunction(obj):
                check_function(obj, name, inspect.getdoc(obj))
            elif inspect.isclass(obj):
                if not inspect.getdoc(obj):
                    out.append((name, "no docstring"))
                for mname, member in vars(obj).items():
                    func = getattr(member, "__func__", member)
                    if mname[0] != "_" and inspect.isfunction(func) and id(func) not in seen:
                        seen.add(id(func))
                        check_function(func, f"{name}.{mname}", _method_doc(obj, mname))
    return sorted(set(out))


def test_public_api_has_numpydoc_parameters_and_returns():
    assert docstring_problems() == []


def test_api_pages_render_the_checked_modules():
    pages = "".join(p.read_text() for p in (ROOT / "docs" / "api").glob("*.md"))
    assert set(API_MODULES) <= set(re.findall(r"^::: (antibacklash[\w.]*)", pages, re.M))


# --------------------------------------------------------------------------- rendering, guide code
def _load_docs_module(name: str):
    """A module of docs/ (the site's hook and Griffe extension) by its file."""
    spec = importlib.util.spec_from_file_location(f"_docs_{name}", ROOT / "docs" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


#: A Sphinx role as MkDocs leaves it in the HTML when nothing converts it.
RAW_ROLE = re.compile(r":(?:py:)?(?:func|meth|class|mod|data|attr|exc|obj|const|ref):")


def test_sphinx_roles_become_cross_references():
    pytest.importorskip("griffe")
    roles = _load_docs_module("griffe_roles")
    seen = []

    def resolve(target):
        seen.append(target)
        return {"Result": "antibacklash.simulation.Result",
                "antibacklash.simulation.Result.save": "antibacklash.simulation.Result.save"
                }.get(target)

    text = roles.convert_roles(
        "See :class:`Result`, :meth:`~antibacklash.simulation.Result.save`, "
        ":func:`the loop <antibacklash.simulation.simulate>`, :data:`!METRICS` and "
        ":mod:`numpy.linalg`.", resolve)
    assert not RAW_ROLE.search(text)
    assert ('<autoref identifier="antibacklash.simulation.Result" optional><code>Result</code>'
            '</autoref>') in text
    assert 'identifier="antibacklash.simulation.Result.save" optional><code>save</code>' in text
    assert "<code>the loop</code>" in text and "<code>METRICS</code>" in text
    assert "<code>numpy.linalg</code>" in text  # unresolved: code without a link
    assert "METRICS" not in seen  # `!` asks for no link


def test_literal_blocks_math_and_doctests_become_fenced_code():
    pytest.importorskip("griffe")
    roles = _load_docs_module("griffe_roles")
    text = roles.convert_blocks(textwrap.dedent("""\
        Schema (TOML)::

            [law]
            v_max = 0.5

        .. math:: u = u_1 + N y_2

        >>> from antibacklash import Robot
        >>> Robot.default().n
        4

        After."""))
    assert "Schema (TOML):\n\n```toml\n[law]\nv_max = 0.5\n```" in text
    assert "```tex\nu = u_1 + N y_2\n```" in text
    assert "```pycon\n>>> from antibacklash import Robot\n>>> Robot.default().n\n4\n```" in text
    assert text.endswith("After.") and "::" not in text


#: The user guide: every page whose Python code the tests run.
GUIDE = sorted((ROOT / "docs" / "guide").glob("*.md")) + [
    ROOT / "docs" / name for name in ("index.md", "allocation_example.md", "sweeps.md")]
FENCED = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```\s*$", re.S | re.M)


def _code_blocks(page: Path) -> list[tuple[str, str | None]]:
    """(python code, the ``text`` block right after it, if any) of a page, README sections
    included as the site includes them."""
    hooks = _load_docs_module("hooks")
    text = page.read_text()
    readme = (ROOT / "README.md").read_text()
    text = hooks.MARK.sub(lambda m: hooks.readme_section(readme, m.group(1)), text)
    blocks = [(m.group(1), m.group(2), m.start(), m.end()) for m in FENCED.finditer(text)]
    out = []
    for i, (lang, body, _, end) in enumerate(blocks):
        if lang != "python":
            continue
        after = None
        if i + 1 < len(blocks) and blocks[i + 1][0] == "text" and \
                not text[end:blocks[i + 1][2]].strip():
            after = blocks[i + 1][1]
        out.append((body, after))
    return out


@pytest.fixture(scope="module")
def saved_runs(tmp_path_factory):
    """``out/run/runs/01_idc_none`` and ``02_idc_optimal`` as ``antibacklash run`` saves them
    (the first two runs of the default scenario), for the pages that reload them."""
    from antibacklash.reporting.writing import run_folder_name
    from antibacklash.scenario import load_scenario
    root = tmp_path_factory.mktemp("runs")
    scenario = load_scenario()
    for k, spec in enumerate(scenario.runs[:2], start=1):
        result = scenario.simulate(spec)
        result.save(root / "out" / "run" / run_folder_name(k, result), robot=scenario.robot)
    assert sorted(p.name for p in (root / "out" / "run" / "runs").iterdir()) == [
        "01_idc_none", "02_idc_optimal"]
    return root


@pytest.mark.docs
@pytest.mark.parametrize("page", GUIDE, ids=lambda p: p.stem)
def test_guide_code_runs(page, saved_runs, tmp_path, monkeypatch, capsys):
    """Every Python block of the page runs, in order, in a fresh folder (the examples beside it);
    where a ``text`` block follows, it is the output the code prints."""
    import matplotlib
    import matplotlib.pyplot as plt
    blocks = _code_blocks(page)
    if not blocks:
        pytest.skip(f"{page.name} has no Python code")
    shutil.copytree(saved_runs / "out", tmp_path / "out")
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)
    backend = matplotlib.get_backend()
    namespace: dict = {"__name__": "__guide__"}
    try:
        for k, (code, expected) in enumerate(blocks, start=1):
            capsys.readouterr()
            exec(compile(code, f"{page.name}, block {k}", "exec"), namespace)
            if expected is not None:
                printed = capsys.readouterr().out
                assert [s.rstrip() for s in printed.strip().splitlines()] == \
                    [s.rstrip() for s in expected.strip().splitlines()], (page.name, k)
    finally:
        plt.close("all")
    assert matplotlib.get_backend() == backend
