"""The drives' effort unit in every output: key names, headers, labels and lines (docs/design.md,
section 10.1).

A drive's effort is a torque in N m (revolute drive) or a force in N (prismatic drive,
:class:`~antibacklash.robot.interface.Drive`). The toolkit computes every effort quantity in the
drive's own SI unit and names it in code by its *canonical* key, written for revolute drives:
``peak_torque_nm``, ``min_margin_nm``, ``margin_nm``, ``y2_1_Nm``. What it writes for people and
programs to read (summary.json, summary.md, results.csv, result.json/.csv, plan.json,
signs.json, figure labels, log lines) names the unit the robot's drives really have:

* revolute drives, unit ``"N m"``: keys and texts as they are;
* prismatic drives, unit ``"N"``: the key token ``nm`` (``Nm`` in a time series' column)
  becomes ``n`` (``N``) and, in such a key, the word ``torque`` becomes ``force``;
* both kinds (a mixed robot), unit ``"N m or N"``: ``nm_or_n`` (``Nm_or_N``) and ``effort``;

so a 4-PRR's summary holds ``peak_force_n`` and ``min_margin_n`` (values in N), a mixed robot's
``peak_effort_nm_or_n`` (each drive's entry in its own unit), and a revolute robot's keys and
texts are exactly those written for it before. :func:`effort_key` renames one key,
:func:`effort_document` a whole document (its keys, and its sentences through
:func:`in_effort_units`); :func:`canonical_key` and :func:`canonical_document` read any of the
three forms back (the report, the sweep figure and every reader of a summary accept them all)
and say which unit the document was written in.

What the user wrote is never rewritten: a robot named ``torque-bench``, a file
``robots/N m test.toml`` or a command line keeps its text in every output. A document's values
under :data:`VERBATIM_KEYS` (``name``, ``file``, ``command``, ...) stay as they are, and
:func:`verbatim_texts` collects them; :func:`in_effort_units` leaves every occurrence of the texts
it is given in ``keep`` as written, and the output folder passes those of the documents it wrote
(so the robot's name stays in summary.md and the figures alike).
"""

from __future__ import annotations

import re
from typing import Any

from .interface import effort_unit, effort_unit_of

__all__ = ["EFFORT_UNITS", "VERBATIM_KEYS", "canonical_document", "canonical_key",
           "effort_document", "effort_key", "effort_unit", "effort_unit_of", "in_effort_units",
           "verbatim_texts"]

#: The effort units of outputs: revolute drives, prismatic drives, both kinds.
EFFORT_UNITS = ("N m", "N", "N m or N")

#: Keys of a document whose string values (and those of lists and tables under them) are the
#: user's own text, never rewritten: names, files and folders, command lines, scenario sources.
VERBATIM_KEYS = frozenset({"name", "robot", "file", "files", "source", "scenario", "path",
                           "command", "out", "folder", "inputs", "results", "figures", "urdf",
                           "mjcf", "label"})

# unit -> (key token for "nm", key token for "Nm", word for "torque")
_KEY_TOKENS = {"N m": ("nm", "Nm", "torque"), "N": ("n", "N", "force"),
               "N m or N": ("nm_or_n", "Nm_or_N", "effort")}


def _check(unit: str) -> tuple[str, str, str]:
    try:
        return _KEY_TOKENS[unit]
    except KeyError:
        raise ValueError(f"effort unit must be one of {', '.join(EFFORT_UNITS)}, "
                         f"got {unit!r}") from None


def effort_key(key: str, unit: str) -> str:
    """The name a canonical key has in the outputs of drives whose effort unit is ``unit``.

    The key's unit token ``nm`` (or ``Nm``, a column of a time series) becomes ``n`` / ``N``
    (prismatic) or ``nm_or_n`` / ``Nm_or_N`` (mixed), and, in such a key, the word ``torque``
    becomes ``force`` / ``effort``: ``peak_torque_nm_2`` -> ``peak_force_n_2``. A key without a
    unit token, and every key for ``"N m"``, is returned as it is.

    Parameters
    ----------
    key : str
        A canonical key (``min_margin_nm``).
    unit : str
        One of :data:`EFFORT_UNITS`.

    Returns
    -------
    str
    """
    nm, big, word = _check(unit)
    tokens = key.split("_")
    if unit == "N m" or not {"nm", "Nm"} & set(tokens[1:]) or canonical_key(key)[1] != "N m":
        return key  # no effort unit in the key, or one converted already
    swap = {"nm": nm, "Nm": big, "torque": word, "torques": word + "s"}
    return "_".join(swap.get(t, t) for t in tokens)


def canonical_key(key: str) -> tuple[str, str]:
    """The canonical key of a key written by :func:`effort_key`, and the unit it was written in.

    Parameters
    ----------
    key : str
        ``peak_force_n_1``, ``min_margin_nm_or_n``, ``min_margin_nm``, ``energy_u2``, ...

    Returns
    -------
    (str, str)
        The canonical key (``peak_torque_nm_1``) and its unit (``"N"``); a key without a unit
        token comes back as it is, with ``"N m"``.
    """
    tokens = key.split("_")
    out, unit, i = tokens[:1], "N m", 1
    while i < len(tokens):
        t = tokens[i]
        if tokens[i:i + 3] in (["nm", "or", "n"], ["Nm", "or", "N"]):
            out.append(t)
            unit, i = "N m or N", i + 3
            continue
        if t in ("n", "N"):
            out.append(t + "m")
            unit = "N" if unit == "N m" else unit
        else:
            out.append(t)
        i += 1
    if unit == "N m":
        return key, unit
    word = _KEY_TOKENS[unit][2]
    back = {word: "torque", word + "s": "torques"}
    return "_".join(back.get(t, t) for t in out), unit


# One pass over a text: the longest forms first, each with its already-converted forms, so a text
# converted once is left as it is (in_effort_units is idempotent).
_TEXT = re.compile(
    r"(?P<id>\b[A-Za-z][A-Za-z0-9]*(?:_[A-Za-z0-9]+)*_(?:nm|Nm)(?:_[A-Za-z0-9]+)*\b)"
    r"|(?P<stiff>N m/rad(?: or N/m)?)"
    r"|(?P<rate>N m/s(?: or N/s)?)"
    r"|(?P<sq>\(N m\)(?P<p>²|\^2|\$\^2\$)(?: or N(?:²|\^2|\$\^2\$))?)"
    r"|(?P<energy>N²m²s(?: or N²s)?|N\^2 m\^2 s(?: or N\^2 s)?|N\$\^2\$ ?m\$\^2\$ ?s)"
    r"|(?P<nm>\bN m\b(?: or N\b)?)"
    r"|(?P<word>\b[Tt]orques?\b)")


def in_effort_units(text: str, unit: str, keep=()) -> str:
    """A text written for revolute drives, in the effort unit ``unit``.

    For ``"N"``: ``N m`` -> ``N`` (``N m/s`` -> ``N/s``), ``N m/rad`` (a stiffness) -> ``N/m``,
    ``(N m)²`` -> ``N²``, ``N²m²s`` -> ``N²s``, the word torque -> force, and a key such as
    ``min_margin_nm`` -> ``min_margin_n`` (:func:`effort_key`); for ``"N m or N"`` each becomes
    both (``N m or N``, the word effort). ``"N m"`` leaves the text as it is, and so does a second
    application. Every occurrence of a text of ``keep`` (a robot's name, a file, a label) stays as
    written.

    Parameters
    ----------
    text : str
        A header, a label, a line, a Markdown summary.
    unit : str
        One of :data:`EFFORT_UNITS`.
    keep : iterable of str, optional
        The user's texts within ``text`` (:func:`verbatim_texts`), left as they are.

    Returns
    -------
    str
    """
    _check(unit)
    if unit == "N m":
        return text
    kept = _kept(keep, text)
    if kept is None:
        return _TEXT.sub(lambda m: _swap(m, unit), text)
    parts = kept.split(text)  # the user's texts at the odd places
    return "".join(p if i % 2 else _TEXT.sub(lambda m: _swap(m, unit), p)
                   for i, p in enumerate(parts))


def _kept(keep, text: str):
    """A pattern matching the texts of ``keep`` that occur in ``text`` and that the rewrite
    would change (the longest first, one group), or None where none does. A text that is no
    more than a unit, the word or a key (``"N m"`` of a drive's description, ``"torques"``) is
    the toolkit's own and not kept."""
    found = sorted({k for k in keep if isinstance(k, str) and k and k in text
                    and _TEXT.search(k) and not _TEXT.fullmatch(k)}, key=len, reverse=True)
    if not found:
        return None
    return re.compile("(" + "|".join(re.escape(k) for k in found) + ")")


def _swap(m: re.Match, unit: str) -> str:
    """The replacement of one match of :data:`_TEXT` in ``unit`` (not ``"N m"``)."""
    both = unit != "N"
    s = m.group(0)
    if m.group("id"):
        return effort_key(s, unit)
    if m.group("stiff"):
        return "N m/rad or N/m" if both else "N/m"
    if m.group("rate"):
        return "N m/s or N/s" if both else "N/s"
    if m.group("sq"):
        p = m.group("p")
        return f"(N m){p} or N{p}" if both else f"N{p}"
    if m.group("energy"):
        plain = {"N²m²s": ("N²m²s", "N²s"), "N^2 m^2 s": ("N^2 m^2 s", "N^2 s")}
        key = "N²m²s" if s.startswith("N²") else "N^2 m^2 s" if s.startswith("N^2") else ""
        a, b = plain.get(key, ("N$^2$ m$^2$ s", "N$^2$ s"))
        return f"{a} or {b}" if both else b
    if m.group("nm"):
        return "N m or N" if both else "N"
    word = "effort" if both else "force"
    word = word.capitalize() if s[0] == "T" else word
    return word + ("s" if s.endswith("s") else "")


def verbatim_texts(doc) -> set[str]:
    """The user's texts of a document: every string under a key of :data:`VERBATIM_KEYS`, at any
    depth (the robot's name, the scenario's file, the command line), for ``keep`` of
    :func:`in_effort_units`.

    Parameters
    ----------
    doc : dict, list or scalar
        Plain types, nested.

    Returns
    -------
    set of str
    """
    found: set[str] = set()

    def strings(d):
        if isinstance(d, str):
            found.add(d)
        elif isinstance(d, dict):
            for v in d.values():
                strings(v)
        elif isinstance(d, (list, tuple)):
            for v in d:
                strings(v)

    def walk(d):
        if isinstance(d, dict):
            for k, v in d.items():
                if k in VERBATIM_KEYS:
                    strings(v)
                else:
                    walk(v)
        elif isinstance(d, (list, tuple)):
            for v in d:
                walk(v)

    walk(doc)
    return found


def effort_document(doc, unit: str, keep=()):
    """A document (summary, plan, row of results) as it is written for drives of ``unit``: every
    key through :func:`effort_key`, every sentence (a string holding a space) through
    :func:`in_effort_units`; numbers, identifiers and file names stay, and so do the user's texts:
    the strings under :data:`VERBATIM_KEYS` (their tables' keys are renamed as any) and, within
    sentences, every text of them or of ``keep``.

    Parameters
    ----------
    doc : dict, list or scalar
        Plain types (JSON-ready), nested.
    unit : str
        One of :data:`EFFORT_UNITS`.
    keep : iterable of str, optional
        More of the user's texts to leave as they are (a robot's name the document does not
        hold).

    Returns
    -------
    dict, list or scalar
        A new document (``doc`` itself for ``"N m"``).
    """
    _check(unit)
    if unit == "N m":
        return doc
    kept = verbatim_texts(doc) | {k for k in keep if isinstance(k, str)}

    def write(d, verbatim: bool):
        if isinstance(d, dict):
            return {effort_key(k, unit) if isinstance(k, str) else k:
                    write(v, verbatim or k in VERBATIM_KEYS) for k, v in d.items()}
        if isinstance(d, (list, tuple)):
            return type(d)(write(v, verbatim) for v in d)
        if isinstance(d, str) and " " in d and not verbatim:
            return in_effort_units(d, unit, kept)
        return d

    return write(doc, False)


def canonical_document(doc) -> tuple[Any, str]:
    """A document read from an output file with its keys canonical (:func:`canonical_key`), and
    the effort unit its keys were written in (``"N m"`` when no key says another).

    Parameters
    ----------
    doc : dict, list or scalar
        As read from summary.json, plan.json or a results.csv row.

    Returns
    -------
    (dict, list or scalar, str)
        The document with canonical keys (texts as written) and its unit.
    """
    found: set[str] = set()

    def walk(d):
        if isinstance(d, dict):
            out = {}
            for k, v in d.items():
                if isinstance(k, str):
                    k, u = canonical_key(k)
                    found.add(u)
                out[k] = walk(v)
            return out
        if isinstance(d, (list, tuple)):
            return type(d)(walk(v) for v in d)
        return d

    out = walk(doc)
    other = found - {"N m"}
    return out, (other.pop() if len(other) == 1 else "N m or N" if other else "N m")

