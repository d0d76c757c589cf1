"""Every exception type of the package, and its deprecation warning.

Every error a user can cause by bad input subclasses :class:`ValueError` (as python-control does),
so ``except ValueError`` still works; failures of a computation subclass :class:`RuntimeError`.
The command line maps each type to an exit code (``antibacklash.cli.EXIT_CODES``) and prints its
message as one line.
"""

from __future__ import annotations


class AntibacklashError(Exception):
    """Base class of all errors raised by antibacklash."""


class ConfigError(AntibacklashError, ValueError):
    """A parameter set (robot, path, scenario) is malformed.

    Parameters
    ----------
    key : str
        Dotted key path of the offending entry, e.g. ``"legs[2].l1"``.
    expected : str
        What was expected there.
    got : object
        What was found (``repr`` is shown).
    source : str, optional
        File the parameters came from.
    """

    def __init__(self, key: str, expected: str, got: object = None, source: str | None = None,
                 *, message: str | None = None):
        self.key = key
        self.expected = expected
        self.got = got
        self.source = source
        self._message = message
        super().__init__(str(self))

    def with_source(self, source: str) -> ConfigError:
        """A copy of this error that names the file it came from.

        Parameters
        ----------
        source : str
            The file.

        Returns
        -------
        ConfigError
        """
        return type(self)(self.key, self.expected, self.got, source, message=self._message)

    def within(self, path: str, error: type[ConfigError] | None = None) -> ConfigError:
        """This error with its key placed under ``path`` (``kp`` -> ``runs[1].kp``), as ``error``.

        How a table's own checks (settings dataclasses, robot files) report the key path of the
        document that holds the table.

        Parameters
        ----------
        path : str
            The key path to prefix (``runs[1]``).
        error : type, optional
            The error type of the copy (default this one's).

        Returns
        -------
        ConfigError
        """
        key = self.key if not path else (f"{path}{self.key}" if self.key.startswith("[")
                                         else f"{path}.{self.key}")
        return (error or type(self))(key, self.expected, self.got, self.source,
                                     message=self._message)

    def __str__(self) -> str:
        where = f"{self.source}: " if self.source else ""
        if self._message is not None:
            return f"{where}{self.key}: {self._message}"
        got = "" if self.got is None else f", got {self.got!r}"
        return f"{where}{self.key}: expected {self.expected}{got}"


class RobotConfigError(ConfigError):
    """A robot parameter set is malformed (robot file schema, docs/design.md section 3)."""


class PathConfigError(ConfigError):
    """A path or time law is malformed (discontinuous, corner without stop, bad segment key)."""


class ScenarioError(ConfigError):
    """A scenario or sweep file is malformed."""


class UnreachablePoseError(AntibacklashError, ValueError):
    """A platform pose cannot be reached by some leg (or only with too little transmission).

    Attributes ``pose`` (x, y, psi), ``leg`` (0-based index, or None) and ``time`` (s, or None);
    the message numbers legs from 1, as every output the user reads does. ``coordinates``
    names the pose's values where they are not (x, y, psi) (a pose in space: x, y, z and
    rx, ry, rz).
    """

    def __init__(self, pose, leg: int | None = None, reason: str = "out of reach",
                 time: float | None = None, source: str | None = None,
                 coordinates: tuple[str, ...] | None = None):
        self.pose = tuple(float(v) for v in pose)
        self.leg = leg
        self.reason = reason
        self.time = time
        self.source = source
        self.coordinates = None if coordinates is None else tuple(coordinates)
        super().__init__(str(self))

    def with_source(self, source: str | None) -> UnreachablePoseError:
        """A copy that names the scenario file (and its ``path`` key) the pose came from.

        Parameters
        ----------
        source : str or None
            The scenario file.

        Returns
        -------
        UnreachablePoseError
        """
        return type(self)(self.pose, self.leg, self.reason, self.time, source, self.coordinates)

    def __str__(self) -> str:
        at = f"{self.source}: path: " if self.source else ""
        at += f"t = {self.time:.4f} s: " if self.time is not None else ""
        leg = f"leg {self.leg + 1}" if self.leg is not None else "the robot"
        if self.coordinates is None and len(self.pose) == 3:
            x, y, psi = self.pose
            where = f"x={x:.6g} m, y={y:.6g} m, psi={psi:.6g} rad"
        else:
            names = self.coordinates or ("x", "y", "z", "rx", "ry", "rz")[:len(self.pose)]
            where = ", ".join(f"{n}={v:.6g} {'rad' if n in ('psi', 'rx', 'ry', 'rz') else 'm'}"
                              for n, v in zip(names, self.pose))
        return f"{at}pose ({where}) is unreachable for {leg}: {self.reason}"


class ArgumentError(AntibacklashError, ValueError):
    """A library function got an argument of the wrong shape or value (the message names it)."""


class BoundsError(ConfigError, ArgumentError):
    """The drive bounds (``rl``, ``lb``, ``ub``) are malformed, or miss what a use needs.

    Raised by :class:`~antibacklash.allocation.DriveBounds`, the one place that checks them: a
    shape, a NaN, ``lb > ub``, a box that a use needs finite or non-empty. Its message names the
    entry and the drive (from 1). A :class:`ConfigError` (key, expected, got; the command line's
    usage exit code) and an :class:`ArgumentError` (what the library functions that take the
    bounds raised before).
    """

    def as_setting(self) -> BoundsError:
        """This error as a setting reports it: ``key: expected ..., got <the value>``.

        The controllers' ``rl=``/``lb=``/``ub=`` keywords have always reported a malformed value
        so; an error that names no value (``lb > ub``, an infinite limit) keeps its message.

        Returns
        -------
        BoundsError
        """
        if self.got is None:
            return self
        return type(self)(self.key, self.expected, self.got, self.source)


class InfeasibleAllocationError(AntibacklashError, ValueError):
    """No torque vector satisfies ``B u = b`` together with every sign/margin and limit."""


class SimulationDivergedError(AntibacklashError, RuntimeError):
    """A closed-loop run diverged, left the workspace or its controller failed.

    Raised by ``simulate(..., on_failure="raise")``; ``partial`` holds the result computed up to
    the failing step (by default ``simulate`` returns that result marked ``partial`` instead).
    """

    def __init__(self, message: str, partial=None):
        self.partial = partial
        super().__init__(message)


class PlantError(AntibacklashError, RuntimeError):
    """A plant's integrator could not advance (e.g. a gear's contact logic made no progress)."""


class SweepError(AntibacklashError, RuntimeError):
    """A sweep cannot start or continue (its output folder, its cluster, an interruption).

    ``resumable`` is True when the recorded runs are kept and the sweep can be continued by
    running it again with ``resume=True``.
    """

    def __init__(self, message: str, *, resumable: bool = False, interrupted: bool = False):
        self.resumable = resumable
        #: True when a Ctrl-C (or SIGTERM) stopped the sweep (its finished runs are kept).
        self.interrupted = interrupted
        super().__init__(message)


class OutputError(AntibacklashError, RuntimeError):
    """An output file cannot be written: the disk or the quota is full, the folder is read-only
    or not ours (ENOSPC, EDQUOT, EROFS, EACCES, EPERM, ...).

    Nothing half-written is left under the file's name (files are written under a temporary
    name and renamed), and the files an earlier complete run left stay as they were.

    Parameters
    ----------
    path : str
        The file (or folder) that could not be written.
    reason : str
        The system's words for it (``No space left on device``).
    errno : int, optional
        The OS error number.
    note : str
        What was kept (``the 12 finished runs are kept``).
    resumable : bool
        A sweep whose finished rows are kept: run it again with ``resume=True``.
    """

    def __init__(self, path: str, reason: str, errno: int | None = None, note: str = "", *,
                 resumable: bool = False):
        self.path = path
        self.reason = reason
        self.errno = errno
        self.note = note
        self.resumable = resumable
        tail = f"; {note}" if note else ""
        super().__init__(f"{path}: cannot be written ({reason}){tail}")


class FolderBusyError(AntibacklashError, RuntimeError):
    """Another command is writing the output folder now (it holds the folder's lock)."""


class ReportError(AntibacklashError, ValueError):
    """A folder holds nothing a report can be made of."""


class ResultFileError(AntibacklashError, ValueError):
    """A saved result cannot be read (no ``result.npz``, a damaged or foreign file)."""


class AnimationError(AntibacklashError, ValueError):
    """An animation cannot be made (no such run, an unsupported file type)."""


class RunsInterrupted(KeyboardInterrupt):
    """Ctrl-C (or SIGTERM) during a study; ``results`` holds the runs done so far.

    A :class:`KeyboardInterrupt`, so that code which does not expect it still stops; the last
    result may be partial (stopped at a safe point).
    """

    def __init__(self, results, signum: int | None = None):
        super().__init__()
        self.results = results
        #: The signal that stopped the study (SIGINT or SIGTERM), None if unknown.
        self.signum = signum


class AntibacklashDeprecationWarning(DeprecationWarning):
    """An old name or call form of the package was used (:mod:`antibacklash.deprecations`).

    The message names the old name, the new one and the version that removes the old one. A
    subclass of :class:`DeprecationWarning`, so that the usual filters apply; the test suite turns
    it into an error (``filterwarnings`` in ``pyproject.toml``).
    """
