"""Griffe extension for the API reference: the docstrings are written with Sphinx's markup, which
MkDocs does not render; this turns it into what mkdocstrings renders, when the site is built (the
docstrings themselves stay as they are, so help() and IDEs show the same text).

* a cross-reference role (``:func:`name```, ``:meth:`~a.b.c```, ``:class:`title <target>```,
  ``:data:``, ``:attr:``, ``:mod:``, ``:exc:``, ``:obj:``, ``:const:``) becomes an autorefs
  cross-reference to the object, resolved in the scope of the documented object (a leading ``~``
  shows the last component only, a leading ``.`` searches the package for the name); a target that
  is not on the site renders as code, without a link;
* a literal block (a paragraph ending in ``::`` and the indented lines after it) and a
  ``.. math::`` directive become fenced code blocks;
* doctest lines (``>>>``) outside an ``Examples`` section become a fenced ``pycon`` block.

mkdocs.yml loads it for the Python handler (``extensions: [docs/griffe_roles.py]``).
"""

from __future__ import annotations

import html
import re
import textwrap
from typing import Any

import griffe

#: A Sphinx role: its name, then the backquoted content (which may wrap over lines).
ROLE = re.compile(r":(?:py:)?(func|meth|class|mod|data|attr|exc|obj|const):`([^`]+)`")
FENCE = re.compile(r"^\s*(```|~~~)")


def _title_target(content: str) -> tuple[str, str, bool]:
    """(shown title, target, whether to link) of a role's content."""
    content = " ".join(content.split())
    m = re.fullmatch(r"(.+?)\s*<([^<>]+)>", content)
    if m:
        return m.group(1), m.group(2), True
    if content.startswith("!"):
        return content[1:], content[1:], False
    if content.startswith("~"):
        target = content[1:]
        return target.rsplit(".", 1)[-1], target, True
    return content.lstrip("."), content, True


class _Index:
    """Every object of the package by its path, and by its last name (for ``.name`` targets)."""

    def __init__(self, pkg: griffe.Object) -> None:
        self.paths: dict[str, griffe.Object] = {}
        self.by_name: dict[str, list[str]] = {}
        stack = [pkg]
        while stack:
            obj = stack.pop()
            if obj.path in self.paths:
                continue
            self.paths[obj.path] = obj
            self.by_name.setdefault(obj.name, []).append(obj.path)
            for member in obj.members.values():
                if not member.is_alias:
                    stack.append(member)

    def resolve(self, scope: griffe.Object, target: str) -> str | None:
        """The full path of ``target`` as seen from ``scope``, or None."""
        if target.startswith("."):
            name = target.lstrip(".")
            last = name.rsplit(".", 1)[-1]
            hits = [p for p in self.by_name.get(last, []) if p.endswith("." + name)]
            if not hits:
                return None
            module = scope.module.path
            hits.sort(key=lambda p: (not p.startswith(module + "."), len(p)))
            return hits[0]
        if target.split(".")[0] == "antibacklash":
            return target
        head, _, rest = target.partition(".")
        obj: griffe.Object | None = scope
        while obj is not None:
            try:
                path = obj.resolve(head)
            except (griffe.NameResolutionError, AttributeError, KeyError):
                obj = obj.parent
                continue
            return f"{path}.{rest}" if rest else path
        return None


def _autoref(title: str, identifier: str | None) -> str:
    code = f"<code>{html.escape(title)}</code>"
    if identifier is None:
        return code
    # `optional`: a target without a page (a private helper, the standard library) stays code.
    return f'<autoref identifier="{html.escape(identifier)}" optional>{code}</autoref>'


def convert_roles(text: str, resolve=lambda target: None) -> str:
    """Replace each Sphinx role of ``text`` by a cross-reference (``resolve`` maps a target to a
    full path or None)."""
    def role(m: re.Match) -> str:
        title, target, link = _title_target(m.group(2))
        return _autoref(title, resolve(target) if link else None)
    return ROLE.sub(role, text)


def convert_blocks(text: str) -> str:
    """Literal blocks, ``.. math::`` directives and doctest lines as fenced code blocks."""
    lines = text.split("\n")
    has_examples = re.search(r"^\s*Examples?\n\s*-{3,}\s*$", text, re.M) is not None
    out: list[str] = []
    i, fenced = 0, False
    while i < len(lines):
        line = lines[i]
        if FENCE.match(line):
            fenced = not fenced
            out.append(line)
            i += 1
            continue
        if fenced:
            out.append(line)
            i += 1
            continue
        indent = len(line) - len(line.lstrip())
        math = re.match(r"^(\s*)\.\. math::\s*(.*)$", line)
        if math or (line.rstrip().endswith("::") and not line.strip().startswith("..")):
            j = i + 1
            while j < len(lines) and (not lines[j].strip() or
                                      len(lines[j]) - len(lines[j].lstrip()) > indent):
                j += 1
            while j > i + 1 and not lines[j - 1].strip():
                j -= 1
            body = textwrap.dedent("\n".join(lines[i + 1:j])).strip("\n")
            pad = " " * indent
            if math:
                body = "\n".join(s for s in (math.group(2), body) if s)
                lang = "tex"
            else:
                head = line.rstrip()[:-2].rstrip()
                if head:
                    out.append(head + ":")
                    out.append("")
                lang = "toml" if "toml" in head.lower() else "text"
            if body:
                out.append(f"{pad}```{lang}")
                out.extend(pad + s if s else "" for s in body.split("\n"))
                out.append(f"{pad}```")
            i = j
            continue
        if not has_examples and line.lstrip().startswith(">>> "):
            j = i
            while j < len(lines) and lines[j].strip():
                j += 1
            pad = " " * indent
            if out and out[-1].strip():
                out.append("")
            out.append(f"{pad}```pycon")
            out.extend(s[indent:] if s[:indent].isspace() else s.lstrip() for s in lines[i:j])
            out.append(f"{pad}```")
            i = j
            continue
        out.append(line)
        i += 1
    return "\n".join(out)


class SphinxMarkup(griffe.Extension):
    """Convert the Sphinx markup of every docstring of the package once it is loaded."""

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        index = _Index(pkg)
        for obj in list(index.paths.values()):
            doc = obj.docstring
            if doc is None:
                continue
            value = convert_blocks(doc.value)
            doc.value = convert_roles(value, lambda t, o=obj: index.resolve(o, t))
