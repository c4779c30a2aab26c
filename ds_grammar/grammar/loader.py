r"""Reading a DyLan grammar folder into a :class:`~ds_grammar.grammar.syntax.Grammar`.

A folder holds ``lexicon.txt`` (``word template arg...``), ``lexical-actions.txt``
(templates ``name(PLACEHOLDER,...)`` followed by IF/THEN/ELSE lines), ``lexical-macros.txt``,
``computational-actions.txt`` and optionally ``speech-act-inference-grammar.txt``.

The files are read the way DyLan reads them, quirks included:

- comments: ``//`` to the end of the line, ``//* ... *//`` across lines (a line that is
  only comment is skipped and does not end a block; an empty line ends a block);
- a template is instantiated per lexicon line by plain text substitution of its
  placeholders, in order, and only as many as the line has arguments (fewer arguments than
  placeholders is allowed: the rest stay as literal text);
- a template whose name starts with ``*`` is an action without left adjustment (no
  computational actions before it); the lexicon names it without the ``*``;
- a lexical action is split into several IF/THEN/ELSE actions at every line that starts
  with ``IF``; a nested IF is written after ``THEN``/``ELSE`` and runs to its own ELSE
  branch's end (DyLan's ``findEndIndexOfEmbeddedITE``), so nothing follows a nested IF in
  the same branch;
- a macro without placeholders is called by its whole head (``event_restrictor(past)``),
  one with placeholders (``v_tran_content(PRED)``) by name with arguments substituted;
- computational action names may carry the ``*`` (non-optional) and ``+`` (exhaustive)
  prefixes.

- repeated ``ELSE`` (or ``THEN``) lines of one IF add to its ELSE (THEN) branch.

Where DyLan crashes or silently drops an entry it cannot build (more arguments than
placeholders, a macro call it cannot expand, an unknown label or action, a syntax error),
we report a :class:`~ds_grammar.errors.GrammarError` with ``file:line:col``, the line and
a caret. What DyLan leaves out on purpose is kept as a *warning* on ``Grammar.warnings``
(a lexicon line whose template is commented out or missing, a duplicate lexicon line,
problems in templates no lexicon line uses, an indented ``IF`` that DyLan splits off).
:func:`load_grammar` collects every error and raises them together
(:class:`~ds_grammar.errors.GrammarErrors`); :func:`read_grammar` returns them instead.
Every TTR formula is parsed once with ``ttr.parse`` (``check_formulas=False`` skips it).

>>> a = parse_actions("IF ?ty(e)\nTHEN put(ty(e))\n     delete(?ty(e))\nELSE abort")
>>> print(a[0])
IF      ?ty(e)
THEN    put(ty(e))
        delete(?ty(e))
ELSE    abort

One line is parsed by :mod:`ds_grammar.grammar.lines` (``parse_label``, ``parse_action``,
re-exported here).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import attrs

from ds_grammar.errors import GrammarError, GrammarErrors
from ds_grammar.grammar.build import BASIC_DS_TYPES
from ds_grammar.grammar.declarations import (
    check_unused,
    read_computational,
    read_lexicon,
    read_templates,
)
from ds_grammar.grammar.files import (
    COMPUTATIONAL_ACTIONS_FILE,
    GRAMMAR_FILES,
    LEXICAL_ACTIONS_FILE,
    LEXICAL_MACROS_FILE,
    LEXICON_FILE,
    SPEECH_ACT_FILE,
    Line,
    text_lines,
)
from ds_grammar.grammar.lines import parse_action, parse_label
from ds_grammar.grammar.macros import read_macros
from ds_grammar.grammar.reader import Reader
from ds_grammar.grammar.structure import lexical_body
from ds_grammar.grammar.syntax import (
    Action,
    AddresseeLabel,
    AssertionLabel,
    Conjoin,
    Delete,
    FormulaEqualityLabel,
    FormulaLabel,
    FreshPut,
    GoFirst,
    Grammar,
    IfThenElse,
    Label,
    PrevSpeakerLabel,
    Put,
    SpeakerLabel,
    SubtypeLabel,
    TTRFormula,
    TTRPut,
    walk_actions,
    walk_labels,
)

__all__ = [
    "BASIC_DS_TYPES",
    "COMPUTATIONAL_ACTIONS_FILE",
    "GRAMMAR_FILES",
    "LEXICAL_ACTIONS_FILE",
    "LEXICAL_MACROS_FILE",
    "LEXICON_FILE",
    "SPEECH_ACT_FILE",
    "load_grammar",
    "load_grammar_texts",
    "parse_action",
    "parse_actions",
    "parse_label",
    "read_grammar",
    "read_grammar_texts",
]


def parse_actions(text: str, file: str = "<string>") -> tuple[Action, ...]:
    """An action text (one or more IF/THEN/ELSE blocks, as in a lexical action body).

    No macros are known here; a macro call is an error.
    """
    reader = Reader(Path("."), file_prefix="")
    lines = [
        Line(i, len(raw) - len(raw.lstrip()) + 1, raw.strip(), raw)
        for i, raw in enumerate(text_lines(text), start=1)
        if raw.strip()
    ]
    actions = lexical_body(reader, lines, file, None)
    if reader.errors:
        if len(reader.errors) == 1:
            raise reader.errors[0]
        raise GrammarErrors(reader.errors)
    return actions


def _check_formulas(grammar: Grammar, reader: Reader) -> None:
    """Parse every TTR formula once with ``ttr.parse``."""
    done: set[str] = set()

    def visit(actions: tuple[Action, ...]) -> None:
        for a in walk_actions(actions):
            for f in _formulas_of(a):
                if f.text in done:
                    continue
                done.add(f.text)
                try:
                    f.value()
                except GrammarError as err:
                    reader.problem(err)

    for la in grammar.lexical_actions:
        visit(la.body)
    for ca in grammar.computational_actions + grammar.speech_act_rules:
        visit(ca.body)


def _formulas_of(a: Action) -> Iterator[TTRFormula]:
    labels: list[Label] = []
    match a:
        case IfThenElse(conditions=conds):
            labels.extend(conds)
        case Put(label) | Delete(label) | FreshPut(label) | GoFirst(label):
            labels.append(label)
        case TTRPut(f) | Conjoin(f):
            if isinstance(f, TTRFormula):
                yield f
        case _:
            pass
    for label in labels:
        for sub in walk_labels(label):
            for f in _label_formulas(sub):
                if isinstance(f, TTRFormula):
                    yield f


def _label_formulas(label: Label) -> Iterator[Any]:
    match label:
        case FormulaLabel(f):
            yield f
        case SpeakerLabel(f) | PrevSpeakerLabel(f) | AddresseeLabel(f) | AssertionLabel(f):
            yield f
        case SubtypeLabel(left, right) | FormulaEqualityLabel(left, right):
            yield left
            yield right
        case _:
            pass


# --------------------------------------------------------------------------- entry points


def read_grammar(
    folder: str | Path, *, check_formulas: bool = True
) -> tuple[Grammar, list[GrammarError]]:
    """Read a grammar folder; return the grammar and every problem found (maybe none).

    Entries with problems are left out of the returned grammar; the list says which.
    """
    root = Path(folder)
    reader = Reader(root)
    if not root.is_dir():
        err = GrammarError(f"not a grammar folder: {root}", file=str(root))
        return Grammar(root.name, (), ()), [err]
    return _read(reader, root.name, check_formulas)


def read_grammar_texts(
    texts: Mapping[str, str], name: str = "<texts>", *, check_formulas: bool = True
) -> tuple[Grammar, list[GrammarError]]:
    """Like :func:`read_grammar`, from the texts of the files (``{"lexicon.txt": ...}``).

    Problems are reported under the file names as given (``lexicon.txt:3:1``); a key that
    is not a grammar file name is an error.
    """
    reader = Reader(Path("."), file_prefix="", texts=texts)
    for key in texts:
        if key not in GRAMMAR_FILES:
            reader.problem(GrammarError(
                f"not a grammar file name: {key!r} (expected one of {', '.join(GRAMMAR_FILES)})",
                file=key,
            ))
    return _read(reader, name, check_formulas)


def _read(reader: Reader, name: str, check_formulas: bool) -> tuple[Grammar, list[GrammarError]]:
    macros = read_macros(reader)
    templates = read_templates(reader)
    entries, lexical = read_lexicon(reader, templates)
    check_unused(reader, templates, entries)
    computational = read_computational(reader, COMPUTATIONAL_ACTIONS_FILE, required=True)
    speech_acts = read_computational(reader, SPEECH_ACT_FILE, required=False)
    grammar = Grammar(
        name,
        lexical,
        computational,
        templates=tuple(templates.values()),
        macros=macros,
        entries=entries,
        speech_act_rules=speech_acts,
    )
    if check_formulas:
        _check_formulas(grammar, reader)
    grammar = attrs.evolve(grammar, warnings=tuple(reader.warnings))
    return grammar, reader.errors


def load_grammar(folder: str | Path, *, check_formulas: bool = True) -> Grammar:
    """Read a DyLan grammar folder; raise :class:`GrammarErrors` listing every problem.

    >>> import os
    >>> g = load_grammar(os.devnull)
    Traceback (most recent call last):
    ...
    ds_grammar.errors.GrammarErrors: /dev/null: not a grammar folder: /dev/null
    """
    grammar, errors = read_grammar(folder, check_formulas=check_formulas)
    if errors:
        raise GrammarErrors(errors)
    return grammar


def load_grammar_texts(
    texts: Mapping[str, str], name: str = "<texts>", *, check_formulas: bool = True
) -> Grammar:
    r"""A grammar from the texts of its files (keys ``lexicon.txt`` and so on), in memory.

    Same reading and errors as :func:`load_grammar`; locations use the keys as file names.

    >>> g = load_grammar_texts({
    ...     "lexicon.txt": "john proper john",
    ...     "lexical-actions.txt": "proper(NAME)\nIF ?ty(e)\nTHEN put(ty(e))\nELSE abort",
    ...     "computational-actions.txt": ""}, name="tiny")
    >>> g.name, [la.word for la in g.lexical_actions]
    ('tiny', ['john'])
    >>> load_grammar_texts({"lexicon.txt": "john proper john",
    ...     "lexical-actions.txt": "proper(NAME)\nIF ?ty(e)\nTHEN put(tyy(e))\nELSE abort",
    ...     "computational-actions.txt": ""})
    Traceback (most recent call last):
    ...
    ds_grammar.errors.GrammarErrors: lexical-actions.txt:3:10: unknown label 'tyy'...
    """
    grammar, errors = read_grammar_texts(texts, name, check_formulas=check_formulas)
    if errors:
        raise GrammarErrors(errors)
    return grammar
