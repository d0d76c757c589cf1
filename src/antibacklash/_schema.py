"""Small helpers to check nested parameter dictionaries with precise messages.

Every check names the dotted key path (``legs[2].l1``), what was expected and what was found, and
raises the :class:`~antibacklash.errors.ConfigError` subclass it is given.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from .errors import ConfigError


def check_keys(d, required, optional=(), *, path: str = "", error=ConfigError) -> None:
    """Check that mapping ``d`` has every key of ``required`` and nothing outside ``required | optional``."""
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
    """Extend a dotted key path by a key (str) or an index (int)."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else str(key)


def number(value, path: str, *, positive: bool = False, nonnegative: bool = False,
           error=ConfigError) -> float:
    """A finite float, optionally > 0 or >= 0."""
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
    """A list of finite floats, optionally of a given length."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise error(path, f"a list of {length or ''} numbers".replace("  ", " "), value)
    if length is not None and len(value) != length:
        raise error(path, f"a list of {length} numbers", value)
    return [number(v, join(path, i), error=error) for i, v in enumerate(value)]


def choice(value, path: str, options, *, error=ConfigError):
    """One of a fixed set of values."""
    is_bool = isinstance(value, bool)
    if not any(value == o and is_bool == isinstance(o, bool) for o in options):
        raise error(path, "one of " + ", ".join(repr(o) for o in options), value)
    return value
