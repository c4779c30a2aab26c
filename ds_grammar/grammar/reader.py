"""The state of reading one grammar folder: where its files are, the macros read so far,
a per-folder cache of parsed lines, and every problem (error or warning) found.

The reading steps are functions over a :class:`Reader`: :mod:`~ds_grammar.grammar.macros`
(atomic actions and macro calls), :mod:`~ds_grammar.grammar.structure` (IF/THEN/ELSE
bodies) and :mod:`~ds_grammar.grammar.declarations` (the files' entries).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ds_grammar.errors import GrammarError, GrammarSyntaxError
from ds_grammar.grammar.files import Line, read_lines
from ds_grammar.grammar.lines import parse_text
from ds_grammar.grammar.syntax import Label, LexicalMacro

__all__ = ["Reader"]


class Reader:
    """State while reading one folder: macros, a parse cache, and every problem found.

    With ``texts`` the files are read from that mapping (file name -> text) instead of
    ``folder``, and problems are reported under the file names as given.
    """

    def __init__(self, folder: Path, file_prefix: str | None = None,
                 texts: Mapping[str, str] | None = None) -> None:
        self.folder = folder
        self.texts = texts
        self.errors: list[GrammarError] = []
        self._seen: set[tuple[str, int, int, str]] = set()
        self.macros: dict[str, LexicalMacro] = {}
        self._cache: dict[tuple[str, str], Any] = {}
        self._expanding: list[str] = []
        self.prefix = file_prefix
        self.disabled: set[str] = set()
        self.called: set[str] = set()
        self._split_warned: set[tuple[str, int]] = set()
        self.lenient = False
        self.warnings: list[GrammarError] = []

    def file(self, name: str) -> str:
        return str(self.folder / name) if self.prefix is None else name

    def exists(self, name: str) -> bool:
        return name in self.texts if self.texts is not None else (self.folder / name).exists()

    def lines(self, name: str, comments: list[str] | None = None) -> list[Line | None]:
        """The lines of grammar file ``name`` (:func:`read_lines`)."""
        if self.texts is not None:
            content = self.texts[name]
        else:
            try:
                content = (self.folder / name).read_text(encoding="utf-8-sig")
            except UnicodeDecodeError as exc:
                self.errors.append(
                    GrammarError(f"not UTF-8 text: {exc.reason}", file=self.file(name))
                )
                return []
            except OSError as exc:  # a folder where the file should be, no permission...
                self.errors.append(GrammarError(
                    f"cannot read the file: {exc.strerror or exc.__class__.__name__}",
                    file=self.file(name)))
                return []
        return read_lines(content, self.file(name), self.errors, comments)

    def problem(self, err: GrammarError) -> None:
        key = (err.file, err.line, err.column, err.message)
        if key not in self._seen:
            self._seen.add(key)
            self.errors.append(err)

    def warn(self, message: str, ln: Line, file: str, offset: int = 0,
             note: str | None = None) -> None:
        self.warnings.append(
            GrammarError(
                message, file=file, line=ln.number, column=ln.column + offset, text=ln.raw,
                note=note, severity="warning",
            )
        )

    def error(
        self, message: str, ln: Line, file: str, offset: int = 0, hint: str | None = None,
        note: str | None = None,
    ) -> None:
        self.problem(
            GrammarError(
                message, file=file, line=ln.number, column=ln.column + offset, text=ln.raw,
                hint=hint, note=note,
            )
        )

    def parse(self, start: str, ln: Line, file: str, note: str | None) -> Any:
        key = (start, ln.text)
        if key in self._cache:
            return self._cache[key]
        try:
            value = parse_text(ln.text, start, ln.at(file))
        except GrammarError as err:
            if note:
                err = GrammarSyntaxError(
                    err.message, file=err.file, line=err.line, column=err.column,
                    text=err.text, hint=err.hint, note=note,
                )
            self.problem(err)
            value = None
        self._cache[key] = value
        return value

    def label(self, ln: Line, file: str, note: str | None) -> Label | None:
        return self.parse("label", ln, file, note)  # type: ignore[no-any-return]
