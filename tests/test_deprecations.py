"""The deprecated names: one table (antibacklash.deprecations), each old name still works, warns
with its new name and the version that removes it, and is an error anywhere else in the suite
(``filterwarnings`` in pyproject.toml)."""

from __future__ import annotations

import importlib
import pickle
import runpy
import sys
from pathlib import Path

import numpy as np
import pytest

import antibacklash
from antibacklash import deprecations
from antibacklash.deprecations import CALL_FORMS, DEPRECATED
from antibacklash.errors import AntibacklashDeprecationWarning



def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ImportError:  # a parent is not a package
        return False


#: The old module paths of the table (the entries whose new name is a module).
MODULES = sorted(old for old, (new, _) in DEPRECATED.items() if _is_module(new))
#: The names moved out of an old module (the other entries under an old module path).
MOVED = sorted(old for old in DEPRECATED if old.rpartition(".")[0] in MODULES)


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(p) for p in text.split("+")[0].split("."))


def _forget(old: str) -> None:
    """Undo an earlier import of an old module path, so that importing it warns again."""
    for name in [m for m in sys.modules if m == old or m.startswith(old + ".")]:
        del sys.modules[name]
    parent, _, child = old.rpartition(".")
    if parent in sys.modules and child in vars(sys.modules[parent]):
        delattr(sys.modules[parent], child)


def _warning(old: str, new: str, removed: str) -> str:
    return rf"{old} is deprecated and will be removed in antibacklash {removed}; use {new}"


def test_the_old_names_of_earlier_versions_are_in_the_table():
    assert {"antibacklash.plant", "antibacklash.backlash", "antibacklash.backlash_study",
            "antibacklash.experiment", "antibacklash.sweep"} <= set(MODULES)
    assert "simulate(robot, reference, controller, plant=None)" in CALL_FORMS


def test_every_entry_points_at_a_current_name_and_a_later_version():
    current = _version(antibacklash.__version__) if antibacklash.__version__[0] != "0+" else (0,)
    for old, (new, removed) in {**DEPRECATED, **CALL_FORMS}.items():
        assert new not in DEPRECATED, f"{old} -> {new}, itself deprecated: point at the new name"
        assert len(_version(removed)) == 2 and _version(removed) > current, (old, removed)
    for old, (new, _) in DEPRECATED.items():
        deprecations.resolve(new)  # importable, or an attribute of an importable module
    for old in MODULES:  # no file or package at an old path: the table alone serves it
        parent, _, child = old.rpartition(".")
        folder = Path(importlib.import_module(parent).__file__).parent
        assert not (folder / f"{child}.py").exists(), old
        assert not (folder / child / "__init__.py").exists(), old
        assert isinstance(importlib.util.find_spec(old).loader, deprecations.AliasFinder), old


@pytest.mark.parametrize("old", MODULES)
def test_an_old_module_path_warns_and_holds_the_new_names(old):
    new, removed = DEPRECATED[old]
    _forget(old)
    with pytest.warns(AntibacklashDeprecationWarning, match=_warning(old, new, removed)) as rec:
        alias = __import__(old, fromlist=["__name__"])  # (import_module: a frame of importlib)
    assert rec[0].filename == __file__  # the warning names the importing line
    target = importlib.import_module(new)
    for name in getattr(target, "__all__", []):
        assert getattr(alias, name) is getattr(target, name), name
    for name in alias.__all__:
        getattr(alias, name)
    _forget(old)


def test_an_old_module_path_warns_only_where_imported_and_is_an_error_elsewhere():
    _forget("antibacklash.plant")
    with pytest.raises(AntibacklashDeprecationWarning, match="antibacklash.plant"):
        import antibacklash.plant  # noqa: F401  (the test configuration: an error)
    assert "antibacklash.plant" not in sys.modules


@pytest.mark.parametrize("old", MOVED)
def test_a_name_moved_out_of_an_old_module_is_still_there(old):
    module, _, name = old.rpartition(".")
    new, removed = DEPRECATED[old]
    _forget(module)
    with pytest.warns(AntibacklashDeprecationWarning, match=rf"{module} is deprecated.*"
                      rf"{removed}.*; {name} -> {new}"):
        alias = importlib.import_module(module)
    assert getattr(alias, name) is deprecations.resolve(new)
    assert name in alias.__all__
    _forget(module)


def test_the_star_import_of_an_old_module_and_its_submodules():
    _forget("antibacklash.sweep")
    namespace: dict = {}
    with pytest.warns(AntibacklashDeprecationWarning, match="antibacklash.sweep"):
        exec("from antibacklash.sweep import *", namespace)
    from antibacklash.reporting import sweep_figure
    from antibacklash.studies.sweep import Sweep, runner
    assert namespace["Sweep"] is Sweep and namespace["sweep_figure"] is sweep_figure
    with pytest.warns(AntibacklashDeprecationWarning,
                      match=_warning("antibacklash.sweep.runner", "antibacklash.studies.sweep.runner",
                                     "0.3")):
        old = importlib.import_module("antibacklash.sweep.runner")
    assert old.run_point is runner.run_point and old._row is runner._row  # private names too
    _forget("antibacklash.sweep")


def test_the_package_root_serves_an_old_module_as_an_attribute():
    _forget("antibacklash.experiment")
    with pytest.warns(AntibacklashDeprecationWarning, match="antibacklash.experiment") as rec:
        write_outputs = antibacklash.experiment.write_outputs
    assert len(rec) == 1 and rec[0].filename == __file__
    from antibacklash.reporting import write_experiment
    assert write_outputs is write_experiment
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        antibacklash.nope  # noqa: B018
    _forget("antibacklash.experiment")


def test_a_name_moved_out_of_a_module_that_stays(monkeypatch):
    """``__getattr__ = module_getattr(__name__)`` serves an entry under a real module."""
    monkeypatch.setitem(DEPRECATED, "antibacklash.OldRobot", ("antibacklash.robot.Robot", "0.3"))
    with pytest.warns(AntibacklashDeprecationWarning,
                      match=_warning("antibacklash.OldRobot", "antibacklash.robot.Robot", "0.3")):
        assert antibacklash.OldRobot is antibacklash.Robot


def test_objects_through_an_old_path_pickle_as_the_new_ones():
    _forget("antibacklash.plant")
    with pytest.warns(AntibacklashDeprecationWarning):
        from antibacklash.plant import RigidPlant as Old
    from antibacklash.plants import RigidPlant
    assert Old is RigidPlant and Old.__module__.startswith("antibacklash.plants")
    assert pickle.loads(pickle.dumps(Old)) is RigidPlant
    _forget("antibacklash.plant")


def test_python_m_on_an_old_path_runs_the_new_module(monkeypatch, capsys):
    """``python -m <old>`` (runpy) runs the new module's code as ``__main__``."""
    monkeypatch.setitem(DEPRECATED, "antibacklash.oldcli", ("antibacklash.__main__", "0.3"))
    monkeypatch.setattr(sys, "argv", ["antibacklash", "--version"])
    with pytest.warns(AntibacklashDeprecationWarning, match="antibacklash.oldcli is deprecated"):
        with pytest.raises(SystemExit) as info:
            runpy.run_module("antibacklash.oldcli", run_name="__main__", alter_sys=True)
    assert info.value.code == 0
    assert antibacklash.__version__ in capsys.readouterr().out
    _forget("antibacklash.oldcli")


def test_the_legacy_simulate_form_warns_with_its_removal_version(robot):
    from antibacklash.control import IDC
    from antibacklash.plants import RigidPlant
    from antibacklash.simulation import simulate
    from antibacklash.trajectory import default_reference

    ref = default_reference().head(0.01)
    new = simulate(RigidPlant(robot), IDC(robot), ref)
    old, (form, removed) = next(iter(CALL_FORMS.items()))
    with pytest.warns(AntibacklashDeprecationWarning,
                      match=_warning(r"simulate\(robot, reference, controller, plant=None\)",
                                     r"simulate\(plant, controller, reference\)", removed)) as rec:
        legacy = simulate(robot, ref, IDC(robot), plant=RigidPlant(robot))
    assert rec[0].filename == __file__
    np.testing.assert_array_equal(new.u, legacy.u)
    with pytest.raises(AntibacklashDeprecationWarning):
        simulate(robot, ref, IDC(robot))
