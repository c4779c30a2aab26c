r"""The checks lint adds to the loader's, over a grammar as read (and its files' text):
each function takes what it looks at and returns its problems.

- :func:`missing_arguments`: a lexicon line with fewer arguments than its template has
  placeholders, where a placeholder left out would stay in the action as text (DyLan
  substitutes only the arguments given: ``admired v_tran admire`` leaves ``TENSE(e1)``);
- :func:`unknown_templates`: a lexicon line whose template does not exist (DyLan skips
  it; the loader warns) is an error, with the closest template name;
- :func:`empty_files`: a lexicon with no entries, computational actions with none;
- :func:`whitespace_lines`: a line of only spaces or tabs between two lines: it ends the
  entry above as an empty line does, so the entry is cut in two;
- :func:`macro_heads`: a macro whose name is an atomic action (the rest of a macro cut
  by an empty line), a fixed macro ``m(a)`` that hides the calls ``m(a)`` of a macro
  ``m(P)`` with placeholders, and macros nothing calls (warning);
- :func:`make_steps`: ``make(M)`` must be one downward step;
- :func:`spaced_placeholders`: ``v(TENSE, PERSON)`` substitutes ``' PERSON'`` (warning).
"""

from __future__ import annotations

from pathlib import Path

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.build import MacroRef
from ds_grammar.grammar.declarations import UnknownTemplate
from ds_grammar.grammar.files import (
    COMPUTATIONAL_ACTIONS_FILE,
    GRAMMAR_FILES,
    LEXICON_FILE,
    keyword,
    read_lines,
    text_lines,
)
from ds_grammar.grammar.lines import parse_text
from ds_grammar.grammar.syntax import (
    Grammar,
    LexicalTemplate,
    Location,
    MacroCall,
    Make,
    walk_actions,
)

__all__ = [
    "empty_files",
    "macro_heads",
    "make_steps",
    "missing_arguments",
    "spaced_placeholders",
    "unknown_templates",
    "whitespace_lines",
]


def _at(loc: Location | None, message: str, severity: str = "error", *, column: int | None = None,
        hint: str | None = None, note: str | None = None) -> GrammarError:
    if loc is None:
        return GrammarError(message, severity=severity, hint=hint, note=note)
    return GrammarError(
        message, file=loc.file, line=loc.line, column=loc.column if column is None else column,
        text=loc.text, severity=severity, hint=hint, note=note,
    )


def missing_arguments(grammar: Grammar) -> list[GrammarError]:
    """Lexicon lines whose missing arguments would leave placeholders in the action."""
    templates = {t.name: t for t in grammar.templates}
    out = []
    for entry in grammar.entries:
        t = templates.get(entry.template)
        if t is None or len(entry.arguments) >= len(t.parameters):
            continue
        missing = t.parameters[len(entry.arguments):]
        leaked = [p for p in missing if p.strip() and any(p in text for _, text in t.lines)]
        if not leaked:
            continue
        loc = entry.location
        out.append(_at(
            loc,
            f"'{t.name}' takes {len(t.parameters)} argument(s) ({','.join(t.parameters)}), "
            f"given {len(entry.arguments)}: {', '.join(leaked)} would stay in the action "
            "as written",
            column=len(loc.text.rstrip()) + 1 if loc else None,
            hint=f"add {' and '.join(leaked)} to the lexicon line",
        ))
    return out


def unknown_templates(warnings: tuple[GrammarError, ...]) -> list[GrammarError]:
    """The loader's warnings about lexicon lines naming no template, as errors."""
    return [
        GrammarError(w.message, file=w.file, line=w.line, column=w.column, text=w.text,
                     hint=w.hint, note=w.note)
        for w in warnings if isinstance(w, UnknownTemplate)
    ]


def empty_files(folder: Path, grammar: Grammar) -> list[GrammarError]:
    """A lexicon without entries, computational actions without any (files present)."""
    out = []
    if (folder / LEXICON_FILE).is_file() and not grammar.entries:
        out.append(GrammarError(f"{LEXICON_FILE} has no entries: no word can be parsed",
                                file=str(folder / LEXICON_FILE),
                                hint="a lexicon line is 'word template argument...'"))
    if (folder / COMPUTATIONAL_ACTIONS_FILE).is_file() and not grammar.computational_actions:
        out.append(GrammarError(
            f"{COMPUTATIONAL_ACTIONS_FILE} has no computational actions: nothing runs "
            "between words (no prediction, completion, thinning or elimination)",
            file=str(folder / COMPUTATIONAL_ACTIONS_FILE)))
    return out


def whitespace_lines(folder: Path) -> list[GrammarError]:
    """Lines of only spaces or tabs inside an entry (not in a comment): they end it, and
    the rest (an indented line, or one starting with IF/THEN/ELSE, not an entry's head) is
    read as a new entry."""
    out = []
    for name in GRAMMAR_FILES:
        path = folder / name
        try:
            text = path.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError):
            continue
        found: list[tuple[int, int]] = []
        lines = read_lines(text, str(path), [], whitespace=found)
        raw = text_lines(text)
        for number, at in found:
            before = lines[at - 1] if at > 0 else None
            after = lines[at + 1] if at + 1 < len(lines) else None
            if before is None or after is None or name == LEXICON_FILE:
                continue
            if after.raw[:1].isspace() or keyword(after.text)[0] is not None:
                out.append(GrammarError(
                    "this line holds only whitespace: it ends the entry above as an empty "
                    "line does, so what follows is read as a new entry",
                    file=str(path), line=number, column=1, text=raw[number - 1],
                    severity="warning", hint="delete the spaces and tabs, or the line",
                ))
    return out


def _is_atomic_action(text: str) -> bool:
    try:
        value = parse_text(text, "action", Location("<string>", 1, 1, text))
    except GrammarError:
        return False
    return not isinstance(value, MacroRef)


def macro_heads(grammar: Grammar) -> list[GrammarError]:
    """Macros named like an atomic action or hiding another macro's calls, and macros
    that nothing calls."""
    out = []
    with_parameters = {m.name for m in grammar.macros if m.parameters}
    for m in grammar.macros:
        if _is_atomic_action(m.name):
            out.append(_at(
                m.location, f"macro '{m.name}' is named like an atomic action, so nothing "
                "can call it: an empty or whitespace-only line probably cut the macro above "
                "in two", hint="remove the line that splits the macro"))
        elif not m.parameters and m.name.split("(")[0] in with_parameters and "(" in m.name:
            out.append(_at(
                m.location, f"macro '{m.name}' hides the calls {m.name} of macro "
                f"'{m.name.split('(')[0]}' with placeholders: each is read as this one"))
    called = _called_macros(grammar)
    for m in grammar.macros:
        if m.name not in called and not _is_atomic_action(m.name):
            out.append(_at(m.location, f"macro '{m.name}' is never called", "warning"))
    return out


def _called_macros(grammar: Grammar) -> set[str]:
    bodies = [a.body for a in grammar.lexical_actions]
    bodies += [a.body for a in grammar.computational_actions + grammar.speech_act_rules]
    called: set[str] = set()
    for body in bodies:
        for a in walk_actions(body):
            if isinstance(a, MacroCall):
                called.add(a.name)
                called.add(f"{a.name}({','.join(a.arguments)})")
    unused_templates = {t.name for t in grammar.templates} - {e.template for e in grammar.entries}
    for t in grammar.templates:
        if t.name in unused_templates:
            for _, text in t.lines:
                for m in grammar.macros:
                    if m.name.split("(")[0] in text:
                        called.add(m.name)
    return called


def make_steps(grammar: Grammar) -> list[GrammarError]:
    """``make(M)`` with anything but one downward step."""
    out: list[GrammarError] = []
    seen: set[tuple[str, int]] = set()
    bodies = [(a.location, a.body) for a in grammar.lexical_actions]
    bodies += [(a.location, a.body) for a in grammar.computational_actions]
    for loc, body in bodies:
        for action in walk_actions(body):
            if not isinstance(action, Make):
                continue
            ops = action.modality.ops
            if len(ops) == 1 and not ops[0].up and ops[0].path in ("0", "1", "*", "L", "U"):
                continue
            key = (loc.file if loc else "", loc.line if loc else 0)
            if key in seen:
                continue
            seen.add(key)
            out.append(_at(loc, f"make({str(action.modality)[1:-1]}) must be one downward step "
                           "(\\/0, \\/1, \\/*, \\/L or \\/U)"))
    return out


def spaced_placeholders(template: LexicalTemplate) -> list[GrammarError]:
    """Placeholders written with spaces (``v(TENSE, PERSON)``): never substituted alone."""
    return [
        _at(template.location,
            f"placeholder {p!r} of '{template.name}' has spaces: DyLan substitutes it "
            f"with them, so {p.strip()!r} alone is never replaced", "warning")
        for p in template.parameters if p != p.strip()
    ]
