"""Every deprecated name of the package in one table, and the one mechanism that serves it.

:data:`DEPRECATED` maps an old dotted name to its new location and the version that removes it.
Three kinds of entry, all served from this table:

* **an old module path** (``antibacklash.plant`` -> ``antibacklash.plants``): ``import
  antibacklash.plant`` and ``from antibacklash.plant import RigidPlant`` give an *alias module*
  that holds the new module's public names (its ``__all__``) and hands out any other name of it
  on demand; its submodules map alike (``old.sub`` -> ``new.sub``). No file lies at the old path:
  the :class:`AliasFinder` at the front of :data:`sys.meta_path` (installed when the package is
  imported) answers for the table's names, so an entry wins over a leftover file or folder.
  ``python -m old`` runs the new module's code.
* **a name moved out of an old module** (``antibacklash.experiment.write_outputs`` ->
  ``antibacklash.reporting.write_experiment``): the alias module of the old module holds it too.
* **a name moved out of a module that still exists** (``antibacklash.X``): the module serves it
  from its ``__getattr__ = module_getattr(__name__)`` (the package root has one).

Objects reached through an old name are the new objects themselves (``__module__`` names the new
module), so pickles, Dask workers and ``isinstance`` see one class. Each use of an old name warns
once per place with :class:`~antibacklash.errors.AntibacklashDeprecationWarning` (a
:class:`DeprecationWarning`): the old name, the new one and the version that removes it. Call
forms that are deprecated (:data:`CALL_FORMS`) warn through :func:`warn_deprecated` at the call.

Adding an entry is one line in :data:`DEPRECATED`, ``"old.name": ("new.name", "0.3"),`` (and
deleting the file at the old path, if a re-export file was left there); a name moved out of a
module that stays also needs ``__getattr__ = module_getattr(__name__)`` at the end of that
module, once. docs/testing.md ("Deprecations") says how the tests pin an entry.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import warnings
from collections.abc import Callable

from .errors import AntibacklashDeprecationWarning

__all__ = ["CALL_FORMS", "DEPRECATED", "AliasFinder", "install", "module_getattr", "resolve",
           "warn_deprecated"]

#: The release that removes what is deprecated today (the package is 0.1.0).
NEXT = "0.3"

#: Old dotted name -> (new dotted name, the version that removes the old one).
DEPRECATED: dict[str, tuple[str, str]] = {
    # old name -> (new name, removed in)
    "antibacklash.plant": ("antibacklash.plants", NEXT),
    "antibacklash.backlash": ("antibacklash.plants.gear", NEXT),
    "antibacklash.backlash_study": ("antibacklash.studies.backlash_study", NEXT),
    "antibacklash.backlash_study.write_study": ("antibacklash.reporting.write_study", NEXT),
    "antibacklash.backlash_study.study_markdown": ("antibacklash.reporting.study_markdown", NEXT),
    "antibacklash.experiment": ("antibacklash.studies.paper", NEXT),
    "antibacklash.experiment.run_experiment": ("antibacklash.reporting.run_experiment", NEXT),
    "antibacklash.experiment.summary_markdown": ("antibacklash.reporting.summary_markdown", NEXT),
    "antibacklash.experiment.write_outputs": ("antibacklash.reporting.write_experiment", NEXT),
    "antibacklash.experiment.FIGURE_OF": ("antibacklash.reporting.experiment_writer.FIGURE_OF", NEXT),
    "antibacklash.experiment.RunsInterrupted": ("antibacklash.errors.RunsInterrupted", NEXT),
    "antibacklash.sweep": ("antibacklash.studies.sweep", NEXT),
    "antibacklash.sweep.sweep_figure": ("antibacklash.reporting.sweep_figure", NEXT),
    # modules renamed for their role in their layer (the gear, the study of it, its writer)
    "antibacklash._schema": ("antibacklash.schema", NEXT),
    "antibacklash.plants.backlash": ("antibacklash.plants.gear", NEXT),
    "antibacklash.plants.backlash.COMPENSATIONS": ("antibacklash.plants.sensing.COMPENSATIONS", NEXT),
    "antibacklash.plants.backlash.SENSING": ("antibacklash.plants.sensing.SENSING", NEXT),
    "antibacklash.plants.backlash.ARCMIN": ("antibacklash.plants.sensing.ARCMIN", NEXT),
    "antibacklash.studies.backlash": ("antibacklash.studies.backlash_study", NEXT),
    "antibacklash.studies.methods.METHODS": ("antibacklash.studies.methods.COMPARED_METHODS", NEXT),
    "antibacklash.studies.methods.CONTROLLERS": ("antibacklash.studies.methods.STUDY_CONTROLLERS", NEXT),
    "antibacklash.reporting.outputs": ("antibacklash.reporting", NEXT),
    "antibacklash.reporting.outputs.FIGURE_OF": ("antibacklash.reporting.experiment_writer.FIGURE_OF", NEXT),
    "antibacklash.reporting.outputs.FORMATS": ("antibacklash.reporting.writing.FORMATS", NEXT),
    "antibacklash.reporting.outputs.SCENARIO_NAME": ("antibacklash.reporting.writing.SCENARIO_NAME", NEXT),
    "antibacklash.reporting.outputs.run_folder_name":
        ("antibacklash.reporting.writing.run_folder_name", NEXT),
    "antibacklash.reporting.methods": ("antibacklash.reporting.methods_writer", NEXT),
    "antibacklash.reporting.methods.checks": ("antibacklash.studies.methods.checks", NEXT),
    "antibacklash.reporting.methods.NEW_METHODS": ("antibacklash.studies.methods.NEW_METHODS", NEXT),
    "antibacklash.reporting.methods.REFERENCE": ("antibacklash.studies.methods.REFERENCE", NEXT),
    "antibacklash.reporting.sweep": ("antibacklash.reporting.sweep_writer", NEXT),
}

#: Deprecated call forms -> (the current form, the version that removes the old one).
CALL_FORMS: dict[str, tuple[str, str]] = {
    "simulate(robot, reference, controller, plant=None)":
        ("simulate(plant, controller, reference)", NEXT),
}


def message(old: str, new: str, removed: str) -> str:
    """The text of a deprecation warning.

    Parameters
    ----------
    old, new : str
        The old and the new name (or call form).
    removed : str
        The version that removes the old one.

    Returns
    -------
    str
    """
    return f"{old} is deprecated and will be removed in antibacklash {removed}; use {new}"


def warn_deprecated(old: str, stacklevel: int = 2) -> None:
    """Warn that the call form ``old`` of :data:`CALL_FORMS` is deprecated.

    Parameters
    ----------
    old : str
        A key of :data:`CALL_FORMS`.
    stacklevel : int
        As :func:`warnings.warn`'s, counted from the caller of this function (2: the caller of
        the function that uses the old form).
    """
    new, removed = CALL_FORMS[old]
    warnings.warn(message(old, new, removed), AntibacklashDeprecationWarning,
                  stacklevel=stacklevel + 1)


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):  # a parent is not a package: ``name`` is an attribute
        return False


def resolve(name: str):
    """The object a dotted name denotes: a module, or an attribute of one.

    Parameters
    ----------
    name : str
        E.g. ``"antibacklash.reporting.write_experiment"``.

    Returns
    -------
    object
    """
    if _is_module(name):
        return importlib.import_module(name)
    module, _, attr = name.rpartition(".")
    return getattr(resolve(module), attr)


def _module_entry(fullname: str) -> tuple[str, str] | None:
    """(new module, removed in) for an old module path: an entry, or a submodule of one."""
    if fullname in DEPRECATED:
        return DEPRECATED[fullname]
    parent = fullname.rpartition(".")[0]
    while parent:
        if parent in DEPRECATED:
            new, removed = DEPRECATED[parent]
            return f"{new}.{fullname[len(parent) + 1:]}", removed
        parent = parent.rpartition(".")[0]
    return None


def _moved_out_of(old: str) -> dict[str, tuple[str, str]]:
    """The entries of names moved out of the old module ``old``, by name."""
    return {key[len(old) + 1:]: value for key, value in DEPRECATED.items()
            if key.rpartition(".")[0] == old}


def _module_message(old: str) -> str:
    """The warning of an old module path: its new module and where its other names went."""
    entry = _module_entry(old)
    assert entry is not None, old
    new, removed = entry
    elsewhere = "".join(f"; {name} -> {where}" for name, (where, _)
                        in sorted(_moved_out_of(old).items()))
    return message(old, new + elsewhere, removed)


class AliasFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds and builds the alias module of an old module path of :data:`DEPRECATED`."""

    def find_spec(self, fullname, path=None, target=None):
        """The spec of an old module path (None for every other name).

        Parameters
        ----------
        fullname : str
            The module being imported.
        path, target
            As :meth:`importlib.abc.MetaPathFinder.find_spec`'s (unused).

        Returns
        -------
        importlib.machinery.ModuleSpec or None
        """
        if not fullname.startswith("antibacklash."):
            return None
        entry = _module_entry(fullname)
        if entry is None or not _is_module(entry[0]):
            return None
        new_spec = importlib.util.find_spec(entry[0])
        package = new_spec is not None and new_spec.submodule_search_locations is not None
        return importlib.machinery.ModuleSpec(fullname, self, is_package=package)

    def create_module(self, spec):
        """None: the default module object.

        Parameters
        ----------
        spec : importlib.machinery.ModuleSpec

        Returns
        -------
        None
        """
        return None

    def exec_module(self, module):
        """Fill the alias module with the new module's names and warn (once per import).

        Parameters
        ----------
        module : types.ModuleType
        """
        old = module.__name__
        new, removed = _module_entry(old)
        target = importlib.import_module(new)
        names = [n for n in getattr(target, "__all__", vars(target)) if not n.startswith("_")]
        for name in names:
            setattr(module, name, getattr(target, name))
        moved = _moved_out_of(old)
        for name, (where, _) in moved.items():
            setattr(module, name, resolve(where))
        module.__all__ = sorted({*names, *moved})
        module.__getattr__ = lambda name: getattr(target, name)  # any other name of it
        module.__doc__ = f"Deprecated: {new} (removed in antibacklash {removed})."
        if module.__spec__ is not None and module.__spec__.submodule_search_locations is not None:
            module.__path__ = []  # its submodules are aliases too, found by this finder
        if old not in _QUIET:  # (module_getattr warns at the user's line itself)
            warnings.warn(_module_message(old), AntibacklashDeprecationWarning,
                          stacklevel=2)  # the importing line (import machinery frames are skipped)

    def get_code(self, fullname):
        """The code ``python -m <old path>`` runs: the new module, run as ``__main__``.

        Parameters
        ----------
        fullname : str
            The old module path.

        Returns
        -------
        types.CodeType
        """
        new = _module_entry(fullname)[0]
        warnings.warn(_module_message(fullname), AntibacklashDeprecationWarning, stacklevel=2)
        return compile(f"import runpy\nrunpy.run_module({new!r}, run_name=__name__, alter_sys=True)\n",
                       f"<{fullname}: {new}>", "exec")


#: Old module paths being imported by :func:`module_getattr`, which warns itself.
_QUIET: set[str] = set()


def install() -> None:
    """Put one :class:`AliasFinder` at the front of :data:`sys.meta_path` (idempotent)."""
    if not any(isinstance(f, AliasFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, AliasFinder())


def module_getattr(module: str) -> Callable[[str], object]:
    """A module ``__getattr__`` that serves the names :data:`DEPRECATED` lists under ``module``.

    Parameters
    ----------
    module : str
        The module's ``__name__``.

    Returns
    -------
    callable
        ``__getattr__(name)``: the new object (with a warning) or :class:`AttributeError`.
    """
    def __getattr__(name: str):
        old = f"{module}.{name}"
        if old not in DEPRECATED:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        new, removed = DEPRECATED[old]
        if old in sys.modules:  # an alias module imported before: it warned then
            return sys.modules[old]
        if _is_module(new):  # an old module path: its alias module, this warning once
            warnings.warn(_module_message(old), AntibacklashDeprecationWarning, stacklevel=2)
            _QUIET.add(old)
            try:
                return importlib.import_module(old)
            finally:
                _QUIET.discard(old)
        warnings.warn(message(old, new, removed), AntibacklashDeprecationWarning, stacklevel=2)
        return resolve(new)

    return __getattr__

