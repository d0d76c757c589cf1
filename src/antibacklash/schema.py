"""Parameter files and settings: reading, checking, and settings dataclasses validated once.

Every check names the dotted key path (``legs[2].l1``), what was expected and what was found, and
raises the :class:`~antibacklash.errors.ConfigError` subclass it is given. :class:`Settings` is
the base of the controllers' and plants' settings dataclasses: each field is declared once with
:func:`setting` (default, check, meaning), checked when the dataclass is made, and read from a
scenario table by :meth:`Settings.from_dict` with the table's key path in every message.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from .errors import ArgumentError, ConfigError, ScenarioError

__all__ = ["Check", "Settings", "check_keys", "choice", "join", "nonnegative", "number", "one_of",
           "optional", "per_drive", "positive", "read_toml", "setting", "vector"]

S = TypeVar("S", bound="Settings")


def check_keys(d, required, optional=(), *, path: str = "", error=ConfigError) -> None:
    """Check that mapping ``d`` has every key of ``required`` and nothing outside ``required | optional``.

    Parameters
    ----------
    d : Mapping
        The table to check.
    required : iterable of str
        Keys that must be present.
    optional : iterable of str, optional
        Further keys that may be present.
    path : str, optional
        Dotted key path of ``d``, prefixed to the key in every message (default: the root).
    error : type, optional
        The :class:`~antibacklash.errors.ConfigError` subclass to raise (default ConfigError).

    Raises
    ------
    ConfigError
        As ``error``: ``d`` not a mapping (at ``path``, ``<root>`` when empty), an unknown key
        (naming the allowed ones) or a missing key, at the key's path.
    """
    if not isinstance(d, Mapping):
        raise error(path or "<root>", "a table", type(d).__name__)
    allowed = set(required) | set(optional)
    for key in d:
        if key not in allowed:
            raise error(join(path, key), f"no such key (allowed: {', '.join(sorted(allowed))})",
                        message=f"unknown key (allowed: {', '.join(sorted(allowed))})")
    for key in required:
        if key not in d:
            raise error(join(path, key), "a value", message="missing key")


def join(path: str, key) -> str:
    """Extend a dotted key path by a key (str) or an index (int).

    Parameters
    ----------
    path : str
        The key path so far; empty for the root.
    key : str or int
        A key (``path.key``, or ``key`` alone at the root) or an index (``path[key]``).

    Returns
    -------
    str
    """
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else str(key)


def number(value, path: str, *, positive: bool = False, nonnegative: bool = False,
           error=ConfigError) -> float:
    """A finite float, optionally > 0 or >= 0.

    Parameters
    ----------
    value : object
        The value to check: an int or a float (a bool is not a number here).
    path : str
        Its dotted key path, for the message.
    positive, nonnegative : bool, optional
        Require ``value > 0`` or ``value >= 0`` (default False).
    error : type, optional
        The :class:`~antibacklash.errors.ConfigError` subclass to raise (default ConfigError).

    Returns
    -------
    float

    Raises
    ------
    ConfigError
        As ``error``, at ``path``: not a number, not finite, or outside the required range.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise error(path, "a number", value)
    v = float(value)
    if not math.isfinite(v):
        raise error(path, "a finite number", value)
    if positive and not v > 0:
        raise error(path, "a number > 0", value)
    if nonnegative and not v >= 0:
        raise error(path, "a number >= 0", value)
    return v


def vector(value, path: str, length: int | None = None, *, error=ConfigError) -> list[float]:
    """A list of finite floats, optionally of a given length.

    Parameters
    ----------
    value : object
        The value to check: a sequence of numbers (not a string).
    path : str
        Its dotted key path; an entry is reported as ``path[i]``.
    length : int, optional
        The number of entries required (default: any).
    error : type, optional
        The :class:`~antibacklash.errors.ConfigError` subclass to raise (default ConfigError).

    Returns
    -------
    list of float

    Raises
    ------
    ConfigError
        As ``error``: not a sequence or of the wrong length (at ``path``), or an entry that is
        not a finite number (at ``path[i]``).
    """
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise error(path, f"a list of {length or ''} numbers".replace("  ", " "), value)
    if length is not None and len(value) != length:
        raise error(path, f"a list of {length} numbers", value)
    return [number(v, join(path, i), error=error) for i, v in enumerate(value)]


def choice(value, path: str, options, *, error=ConfigError):
    """One of a fixed set of values.

    Parameters
    ----------
    value : object
        The value to check.
    path : str
        Its dotted key path, for the message.
    options : iterable
        The allowed values; a bool matches only a bool (``True`` is not ``1``).
    error : type, optional
        The :class:`~antibacklash.errors.ConfigError` subclass to raise (default ConfigError).

    Returns
    -------
    object
        ``value`` itself.

    Raises
    ------
    ConfigError
        As ``error``, at ``path``, listing the options, when ``value`` is none of them.
    """
    is_bool = isinstance(value, bool)
    if not any(value == o and is_bool == isinstance(o, bool) for o in options):
        raise error(path, "one of " + ", ".join(repr(o) for o in options), value)
    return value


def read_toml(file, error: type[ConfigError] = ScenarioError) -> dict:
    """Read a TOML file; a syntax error becomes a one-line ``error`` naming the file.

    Parameters
    ----------
    file : str or os.PathLike
        The TOML file.
    error : type, optional
        The :class:`~antibacklash.errors.ConfigError` subclass to raise (default ScenarioError).

    Returns
    -------
    dict
        The parsed document.

    Raises
    ------
    ConfigError
        As ``error``, at key ``<file>`` with the file as source: not valid TOML, not UTF-8 text, a
        folder, or not readable. A missing file raises :class:`FileNotFoundError`.
    """
    file = Path(file)
    try:
        with file.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise error("<file>", "valid TOML", source=str(file),
                    message=f"not valid TOML ({exc})") from None
    except UnicodeDecodeError:
        raise error("<file>", "a TOML text file", source=str(file),
                    message="not a text file (TOML is UTF-8 text)") from None
    except IsADirectoryError:
        raise error("<file>", "a TOML file", source=str(file),
                    message="is a folder, not a TOML file") from None
    except PermissionError:
        raise error("<file>", "a readable file", source=str(file),
                    message="cannot be read (permission denied)") from None


def write_toml(d: Mapping, path=None, *, head: str = "") -> str:
    """``d`` (plain types) as TOML text after the comment lines ``head``; also written to
    ``path`` when given.

    Parameters
    ----------
    d : mapping
        Plain types (str, numbers, lists, tables).
    path : path-like, optional
        The file to write.
    head : str
        Text before the document (``#`` comment lines, each ending in a newline).

    Returns
    -------
    str
        The TOML document.
    """
    import tomli_w

    text = head + tomli_w.dumps(d)
    if path is not None:
        Path(path).write_text(text)
    return text


# ---------------------------------------------------------------------------------- settings
#: A field check: ``check(value, key)`` returns the normalised value or raises ConfigError.
Check = Callable[[Any, str], Any]


def setting(default: Any, check: Check | None = None, doc: str = "") -> Any:
    """A settings field: its default, its check and its meaning (with units), declared once.

    Parameters
    ----------
    default : object
        The field's default (put through ``check`` too, at construction).
    check : Check, optional
        ``check(value, key)``, returning the normalised value or raising ConfigError (default: none).
    doc : str, optional
        The field's meaning, with its SI unit, as :meth:`Settings.describe_keys` reports it.

    Returns
    -------
    dataclasses.Field
        With ``check`` and ``doc`` in its metadata.
    """
    return dataclasses.field(default=default, metadata={"check": check, "doc": doc})


@dataclasses.dataclass(frozen=True, eq=False)
class Settings:
    """Base of the settings dataclasses: every field checked once, at construction.

    ``Settings.from_dict(table, path=..., error=...)`` reads a scenario table (unknown keys are
    errors) and reports a bad value under the table's key path, e.g. ``runs[1].kp: expected a
    gain >= 0 ...``; direct construction reports the bare field name.
    """

    #: What the settings are of, for messages ("IDC", "backlash plant").
    of: ClassVar[str] = "settings"

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            check = f.metadata.get("check")
            if check is not None:
                object.__setattr__(self, f.name, check(getattr(self, f.name), f.name))
        self.check()

    def check(self) -> None:
        """Checks that involve several fields (none by default); raise ConfigError."""

    @classmethod
    def given(cls: type[S], settings: Settings | None, params: Mapping, owner: str) -> S:
        """``settings`` (an instance of this class), or one made from the keyword ``params`` of
        ``owner``'s constructor; not both.

        Parameters
        ----------
        settings : Settings or None
            An instance of this class, or None to make one from ``params``.
        params : Mapping
            Field name -> value, the keyword parameters given to ``owner``.
        owner : str
            The constructor's name, for the message.

        Returns
        -------
        Settings
            Of this class: ``settings`` itself, or ``cls(**params)``.

        Raises
        ------
        ArgumentError
            Both ``settings`` and ``params`` given, or ``settings`` not of this class.
        ConfigError
            A bad value in ``params``.
        """
        if settings is None:
            return cls(**params)
        if params:
            raise ArgumentError(f"{owner}: give settings or keyword parameters, not both (got "
                                f"{sorted(params)})")
        if not isinstance(settings, cls):
            raise ArgumentError(f"settings: expected {cls.__name__}, got {type(settings).__name__}")
        return settings

    @classmethod
    def keys(cls) -> tuple[str, ...]:
        """The field names: the keys a scenario table may hold.

        Returns
        -------
        tuple of str
            In declaration order.
        """
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def describe_keys(cls) -> dict[str, tuple[str, Any]]:
        """key -> (meaning, default) of every field, for documentation and messages.

        Returns
        -------
        dict
            Field name -> (the ``doc`` of :func:`setting`, the default as declared, unchecked).
        """
        return {f.name: (f.metadata.get("doc", ""), f.default) for f in dataclasses.fields(cls)}

    @classmethod
    def from_dict(cls: type[S], table: Mapping | None, *, path: str = "",
                  error: type[ConfigError] = ConfigError, ignore: Sequence[str] = ()) -> S:
        """Settings from a table; unknown keys and bad values raise ``error`` under ``path``.

        Parameters
        ----------
        table : Mapping or None
            Field name -> value; a missing field takes its default (None: all defaults).
        path : str, optional
            Dotted key path of the table, prefixed to the key in every message (``runs[1]``).
        error : type, optional
            The :class:`~antibacklash.errors.ConfigError` subclass to raise (default ConfigError).
        ignore : sequence of str, optional
            Further keys the table may hold, which are not passed to the settings.

        Returns
        -------
        Settings
            Of this class.

        Raises
        ------
        ConfigError
            As ``error``: ``table`` not a mapping, an unknown key, or a bad value, at its key path.
        """
        table = {} if table is None else table
        check_keys(table, (), cls.keys() + tuple(ignore), path=path, error=error)
        try:
            return cls(**{k: v for k, v in table.items() if k not in ignore})
        except ConfigError as exc:
            raise exc.within(path, error) from None

    def replace(self: S, **changes) -> S:
        """A copy with some fields changed: each new value goes through its field's check and the
        class's :meth:`check` again, so a bad value raises the same
        :class:`~antibacklash.errors.ConfigError` (key, expected, got) as at construction; an
        unknown field is a ConfigError naming the allowed keys.

        Parameters
        ----------
        **changes
            Field name -> new value.

        Returns
        -------
        Settings
            Of the same class; ``self`` is unchanged (frozen).
        """
        check_keys(changes, (), self.keys())
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """The fields as plain Python values (lists for arrays).

        Returns
        -------
        dict
            Field name -> value, the checked values (``tolist()`` of any that has it).
        """
        out = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            out[f.name] = v.tolist() if hasattr(v, "tolist") else v
        return out

    def changed(self) -> dict[str, Any]:
        """The fields whose checked value differs from the checked default, as in
        :meth:`to_dict`: the smallest table that :meth:`from_dict` turns back into equal
        settings (``cls.from_dict(s.changed()) == s``).

        Returns
        -------
        dict
        """
        defaults = _defaults(type(self))
        return {k: v for k, v in self.to_dict().items() if v != defaults[k]}

    def __eq__(self, other) -> bool:
        """Equal when of the same class with equal field values (arrays compared by value)."""
        if not isinstance(other, Settings):
            return NotImplemented
        return type(self) is type(other) and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash((type(self), _frozen(self.to_dict())))


_DEFAULTS: dict[type, dict[str, Any]] = {}


def _defaults(cls: type[Settings]) -> dict[str, Any]:
    """The checked defaults of a settings class, as in :meth:`Settings.to_dict` (made once)."""
    if cls not in _DEFAULTS:
        _DEFAULTS[cls] = cls().to_dict()
    return _DEFAULTS[cls]


def _frozen(v):
    """A hashable form of plain data (lists and dicts to tuples)."""
    if isinstance(v, Mapping):
        return tuple((k, _frozen(x)) for k, x in v.items())
    if isinstance(v, (list, tuple)):
        return tuple(_frozen(x) for x in v)
    return v


# ------------------------------------------------------------------------- field checks
def positive(value, key: str) -> float:
    """A finite number > 0.

    Parameters
    ----------
    value : object
        The value to check.
    key : str
        Its key, for the message.

    Returns
    -------
    float

    Raises
    ------
    ConfigError
        Not a finite number > 0.
    """
    return number(value, key, positive=True)


def nonnegative(value, key: str) -> float:
    """A finite number >= 0.

    Parameters
    ----------
    value : object
        The value to check.
    key : str
        Its key, for the message.

    Returns
    -------
    float

    Raises
    ------
    ConfigError
        Not a finite number >= 0.
    """
    return number(value, key, nonnegative=True)


def optional(check: Check) -> Check:
    """``check``, or None allowed.

    Parameters
    ----------
    check : Check
        The check of a value that is not None.

    Returns
    -------
    Check
        Returns None for None, else ``check(value, key)``.
    """
    def opt(value, key):
        return None if value is None else check(value, key)
    return opt


def one_of(*options) -> Check:
    """One of a fixed set of values.

    Parameters
    ----------
    *options
        The allowed values (a bool matches only a bool, as in :func:`choice`).

    Returns
    -------
    Check
        Returns the value itself; raises ConfigError, listing the options, for any other.
    """
    def pick(value, key):
        return choice(value, key, options)
    return pick


def per_drive(*, positive: bool = False, nonnegative: bool = False) -> Check:
    """A number (every drive) or a list of numbers (one per drive; the length is checked where
    the robot is known), each optionally > 0 or >= 0.

    Parameters
    ----------
    positive, nonnegative : bool, optional
        Require each number to be > 0 or >= 0 (default False).

    Returns
    -------
    Check
        Returns a float, or a tuple of floats for a list, tuple or array; raises ConfigError
        for anything else (an entry reported as ``key[i]``).
    """
    def check(value, key):
        if hasattr(value, "tolist"):
            value = value.tolist()
        if isinstance(value, (list, tuple)):
            return tuple(number(v, join(key, i), positive=positive, nonnegative=nonnegative)
                         for i, v in enumerate(value))
        if isinstance(value, (str, bytes, Mapping)):
            raise ConfigError(key, "a number or a list of numbers", value)
        return number(value, key, positive=positive, nonnegative=nonnegative)
    return check
