"""MkDocs hook: the user guide's pages take their sections from README.md, so the two never
drift apart. A line ``<!-- readme: TITLE -->`` in a page becomes the README section ``## TITLE``
(its body, up to the next ``## `` heading), with the README's links to ``docs/...`` made
relative to the page."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"
MARK = re.compile(r"^<!-- readme: (.+?) -->$", re.M)


def readme_section(text: str, title: str) -> str:
    """The body of the README section ``## title`` (a KeyError names a missing one)."""
    m = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    if m is None:
        raise KeyError(f"README.md has no section '## {title}'")
    return m.group(1).strip()


def on_page_markdown(markdown: str, page, config, files) -> str:
    """Replace each readme marker of a page by its README section."""
    if not MARK.search(markdown):
        return markdown
    text = README.read_text()
    up = "../" * page.file.src_uri.count("/")

    def section(m: re.Match) -> str:
        body = readme_section(text, m.group(1))
        return body.replace("](docs/", f"]({up}")
    return MARK.sub(section, markdown)
