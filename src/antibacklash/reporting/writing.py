"""What every writer of a study's folder shares (docs/design.md, section 10).

A writer takes a study's result (:class:`~antibacklash.studies.stopping.StudyResult`) and writes
its folder in one order: the summaries first (:func:`open_study_folder`, marked when the study
was interrupted), then the time series and the figures (:func:`writing_figures`, which keeps the
summaries and says so in the manifest when a Ctrl-C comes while they are written).
:func:`write_then_reraise` is the one place where an interrupted study is written (what finished,
marked) and its interruption re-raised. :func:`failing_cleanly` wraps each folder writer: a file
that cannot be written (disk full, read-only) ends the writer with one
:class:`~antibacklash.errors.OutputError` naming it, and the folder keeps the files of its earlier
run (:class:`~.folder.OutputFolder` writes into a staging folder first).
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, TypeVar

from .. import files as _files
from ..errors import OutputError, RunsInterrupted
from ..robot.interface import effort_unit
from . import figures
from . import folder as _folder
from .folder import OutputFolder

_F = TypeVar("_F", bound=Callable[..., Any])

logger = logging.getLogger(__name__)

#: The file types of the figures (``--format``).
FORMATS = ("png", "pdf", "svg")
SCENARIO_NAME = "scenario.toml"


def error_columns(robot: dict) -> list[tuple[str, str | None]]:
    """The tracking-error columns of a summary table for a robot's description (``task``).

    The planar robots' x-y error ``|(e_x, e_y)|`` and orientation error ``|e_psi|``; for a task
    in space the position error ``|(e_x, e_y, e_z)|`` and the orientation error (the angle of
    ``R_d^T R``; none for a translation task).

    Parameters
    ----------
    robot : dict
        The robot's ``describe()`` as a summary document holds it.

    Returns
    -------
    list of (str, str or None)
        (header, metric key) for the maximum and rms position error (mm) and the maximum
        orientation error (mrad); the key None where the task has no orientation.
    """
    task = robot.get("task")
    if task in ("translation", "spatial"):
        return [("max e_pos [mm]", "max_error_position_mm"),
                ("rms e_pos [mm]", "rms_error_position_mm"),
                ("max e_ang [mrad]", "max_error_angle_mrad" if task == "spatial" else None)]
    return [("max e_xy [mm]", "max_error_xy_mm"), ("rms e_xy [mm]", "rms_error_xy_mm"),
            ("max e_psi [mrad]", "max_error_psi_mrad")]


def write_scenario(folder: OutputFolder, scenario, name: str = SCENARIO_NAME) -> bool:
    """Write ``scenario`` as ``name`` into the folder (``antibacklash run`` on it reproduces the
    runs), where its robot can be written as a robot table (``to_dict``); a robot built in
    code (no robot file) has none: then nothing is written, the log says so and it returns
    False.

    Parameters
    ----------
    folder : OutputFolder
    scenario : Scenario
    name : str
        The file name.

    Returns
    -------
    bool
        Whether the file was written.
    """
    from ..errors import ArgumentError

    try:
        if not callable(getattr(scenario.robot, "to_dict", None)):
            raise ArgumentError("no to_dict")
        scenario.to_dict()
    except ArgumentError:
        logger.info("no %s: robot %r has no robot table to write (built in code)", name,
                    getattr(scenario.robot, "name", "?"))
        return False
    scenario.to_toml(folder.path(name))
    return True


def write_figure(folder: OutputFolder, fig, stem: str, formats: Sequence[str] | None) -> None:
    """Save ``fig`` as ``stem.<format>`` for each format, recorded in the folder's manifest, its
    texts in the folder's effort unit (:func:`~.figures.in_effort_units`).

    Parameters
    ----------
    folder : OutputFolder
    fig : matplotlib.figure.Figure
    stem : str
        The file name without its suffix.
    formats : sequence of str
        ``png``, ``pdf``, ``svg`` (default ``png``).
    """
    figures.in_effort_units(fig, folder.unit, folder.keep)
    for kind in formats or ("png",):
        logger.debug("wrote %s", figures.save(fig, folder.path(f"{stem}.{kind}")))


def run_folder_name(k: int, result, prefix: str = "") -> str:
    """The sub-folder of a run's time series, e.g. ``runs/03_idc_paper``.

    Parameters
    ----------
    k : int
        The run's number, from 1.
    result : Result
        Its controller and method name the folder.
    prefix : str
        Before the number (the backlash study's ``play5_``).

    Returns
    -------
    str
    """
    tag = str(result.info.get("antibacklash", "none")).replace("-", "_")
    extra = "_unload" if result.info.get("unload_rate") else ""
    return f"runs/{prefix}{k:02d}_{result.info.get('controller', 'run')}_{tag}{extra}"


def failing_cleanly(write: _F) -> _F:
    """Wrap a folder writer: an :class:`OSError` while it writes (ENOSPC, EDQUOT, EROFS, EACCES,
    ...) aborts the folders it opened (their staged files are removed, the earlier run's files
    stay) and becomes one :class:`~antibacklash.errors.OutputError` naming the file and the
    cause; any other error aborts them too and passes.

    Parameters
    ----------
    write : callable
        The writer.

    Returns
    -------
    callable
        The wrapped writer.
    """
    @functools.wraps(write)
    def wrapper(*args, **kwargs):
        before = _folder.open_count()
        try:
            return write(*args, **kwargs)
        except (OSError, OutputError) as exc:
            error = _folder.error_of(exc, before)
            _folder.aborting_on_error(before)
            raise error from None
        except BaseException:
            _folder.aborting_on_error(before)
            raise
    return wrapper  # type: ignore[return-value]


def scenario_inputs(scenario) -> dict:
    """What made a folder, for its manifest: the scenario's file and the SHA-256 digests of that
    file and of the complete scenario document (``scenario.toml``).

    Parameters
    ----------
    scenario : Scenario or None

    Returns
    -------
    dict
    """
    if scenario is None:
        return {}
    doc: dict = {"scenario": getattr(scenario, "source", None)}
    source = doc["scenario"]
    if source:
        try:
            doc["scenario_sha256"] = _files.sha256(source)
        except OSError:
            pass
    try:
        doc["document_sha256"] = _files.sha256_text(scenario.to_toml())
    except Exception:  # a scenario that cannot be written is recorded without the digest
        pass
    return doc


def open_folder(out, command: str, doc: dict, text: str,
                inputs: dict | None = None, unit: str = "N m") -> OutputFolder:
    """Open the output folder of ``command`` and write its summaries first: ``summary.json``
    (``doc``) and ``summary.md`` (``text``), both in the drives' effort unit ``unit``
    (:func:`~antibacklash.robot.units.effort_document`: ``peak_force_n`` and "N" for prismatic
    drives; a revolute robot's as they are).

    Parameters
    ----------
    out : path-like
    command : str
        Recorded in the manifest.
    doc : dict
        The summary document (plain types).
    text : str
        The Markdown summary.
    inputs : dict, optional
        What made the folder (:func:`scenario_inputs`), recorded in its manifest.
    unit : str
        The drives' effort unit (:data:`~antibacklash.robot.units.EFFORT_UNITS`); ``doc`` and
        ``text`` are written for revolute drives (canonical keys, N m).

    Returns
    -------
    OutputFolder
    """
    folder = OutputFolder(out, command, inputs, unit)
    folder.write_document("summary.json", doc)
    folder.write_text("summary.md", text)
    return folder


def open_study_folder(out, command: str, study, markdown: Callable[[dict], str], done: str,
                      **extra) -> tuple[OutputFolder, dict]:
    """Open the folder of a study's result and write its summaries (:func:`open_folder`): the
    study's summary document with the keys ``extra`` added (the run folders, the figure files),
    and ``markdown`` of it, in the effort unit of the study's robot (:func:`study_unit`); a study
    that was interrupted is marked ``interrupted`` in the
    document and "PARTIAL: interrupted after ``done``" at the head of the Markdown.

    Parameters
    ----------
    out : path-like
    command : str
        Recorded in the manifest.
    study : StudyResult
        Its ``summary`` and ``interrupted``.
    markdown : callable
        ``markdown(doc)``: the summary.md text of the document.
    done : str
        What finished, for the PARTIAL line (``"3 of 12 runs"``).
    **extra
        More keys of the document, in this order, before the Markdown is made.

    Returns
    -------
    (OutputFolder, dict)
        The folder and the summary document.
    """
    doc = dict(study.summary)
    doc.update(extra)
    text = markdown(doc)
    if study.interrupted:
        doc["interrupted"] = True
        text = f"**PARTIAL: interrupted after {done}.**\n\n" + text
    inputs = scenario_inputs(getattr(study, "scenario", None))
    return open_folder(out, command, doc, text, inputs, study_unit(study)), doc


def study_unit(study) -> str:
    """The effort unit of a study's robot (:func:`~antibacklash.robot.interface.effort_unit`):
    ``"N m"``, ``"N"`` or ``"N m or N"``; ``"N m"`` for a study without a scenario.

    Parameters
    ----------
    study : StudyResult or Scenario
        Its ``scenario`` (or itself) and the scenario's ``robot``.

    Returns
    -------
    str
    """
    scenario = getattr(study, "scenario", study)
    return effort_unit(getattr(scenario, "robot", None))


@contextmanager
def writing_figures(folder: OutputFolder, interrupted: bool, runs: list) -> Iterator[None]:
    """The block that writes the time series and figures of a folder whose summaries are
    written; the manifest is closed after it: complete unless the study was ``interrupted``. A
    Ctrl-C inside the block closes it incomplete ("interrupted while the figures were written")
    and raises :class:`~antibacklash.errors.RunsInterrupted` with ``runs``.

    Parameters
    ----------
    folder : OutputFolder
    interrupted : bool
        Whether the study stopped before every run finished.
    runs : list
        The runs the interruption holds.

    Yields
    ------
    None
    """
    try:
        yield
    except KeyboardInterrupt:
        folder.close(complete=False, note="interrupted while the figures were written")
        raise RunsInterrupted(runs) from None
    folder.close(complete=not interrupted,
                 note="interrupted: the runs finished so far" if interrupted else "")


def write_then_reraise(study, write: Callable[..., Any], *args, **kwargs):
    """Write a study's result with ``write(study, *args, **kwargs)`` and return what it returns;
    a study that was interrupted is written when any run finished (marked interrupted by the
    writer), and its interruption (:meth:`~antibacklash.studies.stopping.StudyResult.interruption`)
    is raised after.

    Parameters
    ----------
    study : StudyResult
    write : callable
        The writer of that study.

    Returns
    -------
    object
        What ``write`` returns (the summary document).

    Raises
    ------
    RunsInterrupted
        When the study was interrupted, once what finished is written.
    """
    if study.interrupted and not study.finished:
        raise study.interruption()
    doc = write(study, *args, **kwargs)
    if study.interrupted:
        raise study.interruption()
    return doc
