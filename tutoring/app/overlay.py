"""An agent's own grammar folder: the base grammar folder with the agent's lexicon lines
appended to its ``lexicon.txt``.

The folder is named by a hash of everything in it (the base folder's files and the added
lines), so a folder once written never changes: whatever caches a parser or realiser per
folder path stays right. Written to a temporary folder and renamed into place, so a
crash never leaves a half-written grammar.

>>> import tempfile
>>> from ds_grammar import DEFAULT_GRAMMAR
>>> root = tempfile.mkdtemp()
>>> a = overlay_folder(DEFAULT_GRAMMAR, ["pink concept pink color"], root)
>>> a == overlay_folder(DEFAULT_GRAMMAR, ["pink concept pink color"], root)
True
>>> (a / "lexicon.txt").read_text().rstrip().endswith("pink concept pink color")
True
>>> overlay_folder(DEFAULT_GRAMMAR, [], root) == Path(DEFAULT_GRAMMAR)
True
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import tempfile
from collections.abc import Sequence
from pathlib import Path

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.folder import extended_grammar

__all__ = ["overlay_folder"]

_BASES: dict[tuple[object, ...], str] = {}
_HEADER = "\n// Lines the agent added in dialogue (its own lexicon extension).\n"


def _base_digest(base: Path) -> str:
    """The digest of every file under ``base`` (memoised while their sizes and times stay)."""
    files = sorted(p for p in base.rglob("*") if p.is_file())
    stamp = (str(base.resolve()),
             *((p.as_posix(), st.st_size, st.st_mtime_ns) for p in files for st in [p.stat()]))
    hit = _BASES.get(stamp)
    if hit is None:
        h = hashlib.sha256()
        for p in files:
            h.update(p.relative_to(base).as_posix().encode())
            h.update(p.read_bytes())
        if len(_BASES) >= 16:
            _BASES.clear()
        hit = _BASES[stamp] = h.hexdigest()
    return hit


def _digest(base: Path, lines: Sequence[str]) -> str:
    h = hashlib.sha256(_base_digest(base).encode())
    h.update("\n".join(lines).encode())
    return h.hexdigest()[:20]


def overlay_folder(base: str | os.PathLike[str], lines: Sequence[str],
                   root: str | os.PathLike[str]) -> Path:
    """The grammar folder ``base`` with ``lines`` appended to its lexicon, under
    ``root`` (``base`` itself when there is nothing to add). Its grammar is read by
    reading only the added lines (:func:`ds_grammar.grammar.folder.extended_grammar`)."""
    base_path = Path(base)
    if not lines:
        return base_path
    folder = Path(root) / f"grammar-{_digest(base_path, lines)}"
    if not (folder / "lexicon.txt").is_file():
        _write(base_path, lines, folder)
    with contextlib.suppress(GrammarError):  # reported where the grammar is used
        extended_grammar(folder, base_path)
    return folder


def _write(base_path: Path, lines: Sequence[str], folder: Path) -> None:
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=folder.parent, prefix=".grammar-"))
    try:
        for p in base_path.rglob("*"):
            if p.is_file():
                target = tmp / p.relative_to(base_path)
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(p, target)
        lex = tmp / "lexicon.txt"
        text = lex.read_text(encoding="utf-8") if lex.is_file() else ""
        lex.write_text(text.rstrip("\n") + "\n" + _HEADER + "\n".join(lines) + "\n",
                       encoding="utf-8")
        try:
            os.rename(tmp, folder)
        except OSError:  # written meanwhile by another process: the same content
            if not (folder / "lexicon.txt").is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
