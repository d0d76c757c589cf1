"""The shape of the code: layers, one registry, typed errors, settings validated once.

The layer contract (pyproject.toml, [tool.importlinter]) is checked by import-linter; ruff and
mypy keep ``src/`` clean. The rest asserts the interfaces the layout promises: every plant and
controller built from its settings dataclass, one plant registry the scenario reads, every
exception in ``antibacklash.errors`` raised where its docstring says, and exit codes by type.
"""

from __future__ import annotations

import ast
import inspect
import re
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import background_tools
import numpy as np
import pytest

import antibacklash
from antibacklash import errors
from antibacklash.cli import EXIT_CODES, exit_code
from antibacklash.control import CONTROLLERS, IDC
from antibacklash.plants import PLANTS, BacklashPlant, MixedPlant, Plant, RigidPlant
from antibacklash.scenario import scenario_from_dict
from antibacklash.simulation import simulate
from antibacklash.trajectory import default_reference

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "antibacklash"


def _tool(name: str) -> str:
    path = shutil.which(name, path=str(Path(sys.executable).parent)) or shutil.which(name)
    assert path, f"{name} is not installed (it is in the test extra of pyproject.toml)"
    return path


# ------------------------------------------------------------------------------- the tools
@pytest.mark.tooling
def test_the_layer_contract_holds():
    res = subprocess.run([_tool("lint-imports"), "--no-cache"], cwd=ROOT, capture_output=True,
                         text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    contracts = (ROOT / "pyproject.toml").read_text().count("[[tool.importlinter.contracts]]")
    assert f"{contracts} kept, 0 broken" in res.stdout


def test_every_private_module_is_guarded_by_a_contract():
    """A module named ``_x`` is its package's own: a forbidden contract keeps every other
    top-level package of antibacklash from importing it."""
    import tomllib

    contracts = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    forbidden = {m: set(c["source_modules"]) for c in contracts["contracts"]
                 if c["type"] == "forbidden" for m in c["forbidden_modules"]}
    tops = {p.stem if p.is_file() else p.name for p in SRC.iterdir()
            if (p.is_dir() and (p / "__init__.py").exists())
            or (p.suffix == ".py" and not p.name.startswith("_"))}
    private = sorted(p for p in SRC.rglob("_*.py") if not p.name.startswith("__"))
    assert private, "no private module found: the test looks in the wrong place"
    for path in private:
        rel = path.relative_to(SRC.parent).with_suffix("")
        module = ".".join(rel.parts)
        owner = rel.parts[1]
        assert module in forbidden, f"{module} has no forbidden contract in pyproject.toml"
        others = {f"antibacklash.{t}" for t in tops if t != owner}
        missing = others - forbidden[module]
        assert not missing, f"{module}: the contract does not cover {sorted(missing)}"


@pytest.mark.tooling
def test_ruff_is_clean_on_src():
    res = subprocess.run([_tool("ruff"), "check", "src"], cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


@pytest.mark.tooling
def test_mypy_is_clean_on_src(request):
    # started at the end of the collection, beside the first tests (tests/background_tools.py)
    returncode, output = background_tools.result(request.node.nodeid)
    assert returncode == 0, output


def test_the_package_is_typed():
    assert (SRC / "py.typed").exists()


# --------------------------------------------------------------------- plants and settings
def test_one_registry_of_every_plant(robot):
    assert set(PLANTS) == {"rigid", "mixed", "backlash"}
    for name, cls in PLANTS.items():
        assert cls.name == name and issubclass(cls, Plant)
        plant = cls.from_dict(robot, {}, path=f"plant.{name}")
        assert isinstance(plant.settings, cls.Settings)
        assert plant.parameters()["type"] == name


def test_plant_interface_defaults(robot):
    plant = RigidPlant(robot)
    plant.reset(np.zeros(3))
    assert plant.record() == {} and plant.metrics({}, np.zeros(0)) == {}
    pose, vel = plant.step(np.zeros(4), 1e-3)
    assert pose.shape == vel.shape == (3,)
    backlash = BacklashPlant(robot)
    assert set(backlash.record()) >= {"contact", "crossings", "deflection"}


def test_plants_take_settings_or_keywords_not_both(robot):
    assert RigidPlant(robot, RigidPlant.Settings(max_step=1e-4)).max_step == 1e-4
    assert MixedPlant(robot, baumgarte=(5.0, 5.0)).baumgarte == (5.0, 5.0)
    with pytest.raises(errors.ArgumentError, match="not both"):
        RigidPlant(robot, RigidPlant.Settings(), max_step=1e-4)
    with pytest.raises(errors.ConfigError, match="max_step: expected a number > 0"):
        RigidPlant(robot, max_step=-1.0)


def test_settings_fields_are_the_scenario_keys():
    """The scenario reads a controller's keys from its settings dataclass, nothing else."""
    for name, cls in CONTROLLERS.items():
        keys = set(cls.Settings.keys())
        assert {"antibacklash", "unload_rate"} <= keys
        with pytest.raises(errors.ScenarioError, match=r"runs\[0\]\.nope: unknown key"):
            scenario_from_dict({"runs": [{"type": name, "nope": 1}]})
    with pytest.raises(errors.ScenarioError, match=r"runs\[1\]\.kd: expected a gain >= 0"):
        scenario_from_dict({"runs": [{"type": "idc"}, {"type": "idc", "kd": [1, -2, 3]}]})
    with pytest.raises(errors.ScenarioError, match=r"plant\.backlash\.stiffness"):
        scenario_from_dict({"plant": {"type": "backlash", "backlash": {"stiffness": 0.0}}})
    with pytest.raises(errors.ScenarioError, match=r"plant\.mixed\.baumgarte"):
        scenario_from_dict({"plant": {"type": "mixed", "mixed": {"baumgarte": [1.0]}}})


def test_settings_are_frozen_and_checked_once():
    s = IDC.Settings(kp=5.0)
    np.testing.assert_array_equal(s.kp, [5.0, 5.0, 5.0])
    with pytest.raises(AttributeError):
        s.kp = 1.0  # type: ignore[misc]
    with pytest.raises(errors.ConfigError, match="kp"):
        s.replace(kp=-1.0)


def test_no_signature_introspection_and_no_private_robot_access():
    for path in SRC.rglob("*.py"):
        text = path.read_text()
        assert "inspect.signature" not in text, path
        if path.parent.name != "robot":
            for private in ("._legs", "._plat", "._unreachable("):
                hits = [line for line in text.splitlines()
                        if private in line and "self._legs" not in line
                        and "self._plat" not in line]
                assert not hits, (path, hits)


# ------------------------------------------------------------------------- the closed loop
def test_simulate_takes_plant_controller_reference(robot):
    ref = default_reference().head(0.02)
    new = simulate(RigidPlant(robot), IDC(robot, antibacklash="optimal"), ref)
    with pytest.warns(DeprecationWarning, match="simulate\\(plant, controller, reference\\)"):
        old = simulate(robot, ref, IDC(robot, antibacklash="optimal"))
    np.testing.assert_array_equal(new.u, old.u)
    with pytest.raises(errors.ArgumentError, match="plant: expected a Plant"):
        simulate(object(), IDC(robot), ref)


def test_simulate_can_raise_on_divergence(robot):
    ref = default_reference().head(0.05)
    controller = IDC(robot, kp=0.0, kd=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        with pytest.raises(errors.SimulationDivergedError, match="diverged at step") as info:
            simulate(RigidPlant(robot), controller, ref, divergence_limit=1e-9,
                     on_failure="raise")
    assert info.value.partial is not None and info.value.partial.partial


def test_plant_error_when_the_contact_logic_makes_no_progress(robot, monkeypatch):
    from antibacklash.plants import _kernels

    plant = BacklashPlant(robot)
    monkeypatch.setattr(_kernels, "bl_period", lambda *args: (-2, 0, 0))
    with pytest.raises(errors.PlantError, match="no progress"):
        plant.step(np.zeros(4), 1e-3)


# --------------------------------------------------------------------------------- errors
def _error_classes():
    return [obj for _, obj in inspect.getmembers(errors, inspect.isclass)
            if obj.__module__ == errors.__name__]


def test_every_error_is_in_errors_and_exported():
    classes = _error_classes()
    assert {c.__name__ for c in classes} <= set(antibacklash.__all__)
    for path in SRC.rglob("*.py"):
        if path.name == "errors.py":
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef):
                bases = {getattr(b, "id", getattr(b, "attr", "")) for b in node.bases}
                assert not bases & {"Exception", "ValueError", "RuntimeError", "TypeError",
                                    "KeyboardInterrupt", "AntibacklashError"}, (path, node.name)


def test_every_error_is_used_by_the_library():
    """Each error type is raised (or handed to a check as its error type) outside errors.py;
    the tests of each module trigger them."""
    lines = [line for p in SRC.rglob("*.py") if p.name != "errors.py"
             for line in p.read_text().splitlines() if "import" not in line]
    for cls in _error_classes():
        if cls is errors.AntibacklashError:
            continue  # the base class
        assert any(re.search(rf"\b{cls.__name__}\b", line) for line in lines), cls.__name__


def test_library_messages_name_no_command_line_flag():
    for path in SRC.rglob("*.py"):
        if "cli" in path.parts:
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Raise) and node.exc is not None:
                for const in ast.walk(node.exc):
                    if isinstance(const, ast.Constant) and isinstance(const.value, str):
                        assert not re.search(r"(^|[\s(`])--[a-z]", const.value), \
                            (path, const.value)


def test_exit_codes_by_error_type():
    assert exit_code(errors.ScenarioError("k", "x")) == 2
    assert exit_code(errors.UnreachablePoseError((0, 0, 0), 1)) == 2
    assert exit_code(errors.ArgumentError("x")) == 2
    assert exit_code(errors.SimulationDivergedError("x")) == 1
    assert exit_code(errors.PlantError("x")) == 1
    assert all(issubclass(cls, BaseException) and code in (1, 2) for cls, code in EXIT_CODES)
