"""Griffe extension: doctest examples in our plain docstrings render as code.

A docstring is Markdown to mkdocstrings, where ``>>>`` would open nested quotes; each run
of ``>>>``/``...`` lines and the output after them (up to a blank line) is fenced as
``pycon`` instead.
"""

from __future__ import annotations

from typing import Any

import griffe


def fence_doctests(text: str) -> str:
    """Fence each doctest example of ``text`` (a docstring) as a ``pycon`` code block."""
    out: list[str] = []
    inside = fenced = False
    for line in text.splitlines():
        stripped = line.lstrip()
        if stripped.startswith("```") and not inside:
            fenced = not fenced  # an example already in a code block stays as it is
        elif stripped.startswith(">>>") and not inside and not fenced:
            out.append("```pycon")
            inside = True
        elif inside and not stripped:
            out.append("```")
            inside = False
        out.append(line)
    if inside:
        out.append("```")
    return "\n".join(out)


class DoctestFences(griffe.Extension):
    """Fence the doctest examples of every docstring griffe reads."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        if obj.docstring is not None and ">>>" in obj.docstring.value:
            obj.docstring.value = fence_doctests(obj.docstring.value)
