""""Did you mean ...?": the known name closest to a misspelt one (a lexical template, a
macro, an action, a label, a DS type).

>>> did_you_mean("v_trans", ["v_tran", "v_intran", "noun"])
"did you mean 'v_tran'?"
>>> did_you_mean("xyzzy", ["v_tran", "noun"]) is None
True
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["closest", "did_you_mean"]


def closest(name: str, known: Iterable[str]) -> str | None:
    """The known name most like ``name`` (difflib's ratio at least 0.6; a name differing
    only in case first), or None; never ``name`` itself."""
    names = sorted({k for k in known if k != name})
    same_case = [k for k in names if k.lower() == name.lower()]
    if same_case:
        return same_case[0]
    found = difflib.get_close_matches(name, names, n=1, cutoff=0.6)
    return found[0] if found else None


def did_you_mean(name: str, known: Iterable[str]) -> str | None:
    """``"did you mean 'X'?"`` for the :func:`closest` known name, or None."""
    best = closest(name, known)
    return None if best is None else f"did you mean '{best}'?"
