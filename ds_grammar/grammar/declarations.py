"""The entries of a grammar folder's files: lexical action templates
(``lexical-actions.txt``), lexicon lines instantiating them (``lexicon.txt``), templates and
macros nothing uses (checked anyway, as warnings) and computational actions
(``computational-actions.txt``, the speech-act inference file)."""

from __future__ import annotations

import re

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.files import (
    LEXICAL_ACTIONS_FILE,
    LEXICAL_MACROS_FILE,
    LEXICON_FILE,
    TEMPLATE_HEAD,
    blocks,
    instantiate,
    keyword,
)
from ds_grammar.grammar.macros import action
from ds_grammar.grammar.reader import Reader
from ds_grammar.grammar.structure import computational_body, lexical_body
from ds_grammar.grammar.suggest import did_you_mean
from ds_grammar.grammar.syntax import (
    ComputationalAction,
    LexicalAction,
    LexicalTemplate,
    LexiconEntry,
)

__all__ = ["UnknownTemplate", "check_unused", "read_computational", "read_lexicon",
           "read_templates"]


class UnknownTemplate(GrammarError):
    """A lexicon line naming a lexical action that ``lexical-actions.txt`` does not
    define: DyLan skips the line, so loading reports a warning (lint, an error)."""


def read_templates(r: Reader) -> dict[str, LexicalTemplate]:
    file = r.file(LEXICAL_ACTIONS_FILE)
    out: dict[str, LexicalTemplate] = {}
    if not r.exists(LEXICAL_ACTIONS_FILE):
        r.problem(GrammarError(f"missing file {LEXICAL_ACTIONS_FILE}", file=file))
        return out
    comments: list[str] = []
    lines = r.lines(LEXICAL_ACTIONS_FILE, comments)
    for c in comments:
        m = re.match(r"[\s/*]*([A-Za-z_][\w\-]*)\(", c)
        if m:
            r.disabled.add(m.group(1))
    for block in blocks(lines):
        head, body = block[0], block[1:]
        m = TEMPLATE_HEAD.fullmatch(head.text.rstrip())
        if not m:
            r.error(f"bad lexical action head '{head.text}'", head, file,
                       hint="a lexical action starts with name(PLACEHOLDER,...)")
            continue
        name = m.group(1)
        star = name.startswith("*")
        if star:
            name = name[1:]
        params = tuple(m.group(2).split(","))
        if not body:
            r.error(f"lexical action '{name}' has no body", head, file)
            continue
        if name in out:
            r.error(f"lexical action '{name}' is defined twice", head, file,
                       note=f"first defined at {out[name].location}")
            continue
        out[name] = LexicalTemplate(
            name,
            params,
            tuple((ln.at(file), ln.text) for ln in body),
            left_adjustment=not star,
            location=head.at(file),
        )
    return out


def read_lexicon(r: Reader, templates: dict[str, LexicalTemplate]
) -> tuple[tuple[LexiconEntry, ...], tuple[LexicalAction, ...]]:
    file = r.file(LEXICON_FILE)
    entries: list[LexiconEntry] = []
    actions: list[LexicalAction] = []
    if not r.exists(LEXICON_FILE):
        r.problem(GrammarError(f"missing file {LEXICON_FILE}", file=file))
        return (), ()
    afile = r.file(LEXICAL_ACTIONS_FILE)
    seen: dict[tuple[str, str, tuple[str, ...]], LexiconEntry] = {}
    for ln in r.lines(LEXICON_FILE):
        if ln is None:
            continue
        fields = ln.text.split()
        if len(fields) < 2:
            r.error("a lexicon line is 'word action-name argument...'", ln, file,
                       offset=len(ln.text))
            continue
        word, template_name, args = fields[0], fields[1], tuple(fields[2:])
        tcol = ln.text.index(template_name, len(word))
        entry = LexiconEntry(word, template_name, args, location=ln.at(file))
        template = templates.get(template_name)
        if template is None and template_name in r.disabled:
            r.warn(
                f"'{word}' left out: lexical action '{template_name}' is commented out "
                f"in {LEXICAL_ACTIONS_FILE}", ln, file, offset=tcol,
            )
            continue
        if template is None:
            r.warnings.append(UnknownTemplate(
                f"'{word}' left out: no lexical action '{template_name}' in "
                f"{LEXICAL_ACTIONS_FILE} (DyLan skips such lines)",
                file=file, line=ln.number, column=ln.column + tcol, text=ln.raw,
                hint=did_you_mean(template_name, templates), severity="warning",
            ))
            continue
        if len(args) > len(template.parameters):
            r.error(
                f"'{template_name}' takes {len(template.parameters)} argument(s) "
                f"({','.join(template.parameters)}), given {len(args)}",
                ln, file, offset=tcol,
            )
            continue
        key = (word, template_name, args)
        if key in seen:
            r.warn(f"duplicate lexicon line for '{word}' (read once)", ln, file,
                      note=f"first at {seen[key].location}")
            continue
        seen[key] = entry
        entries.append(entry)
        note = f"instantiated for '{word}' ({file}:{ln.number})"
        body_lines = instantiate(template.lines, template.parameters, args)
        n_errors = len(r.errors)
        body = lexical_body(r, body_lines, afile, note)
        if len(r.errors) > n_errors or not body:
            continue
        actions.append(
            LexicalAction(
                word, template_name, args, body,
                left_adjustment=template.left_adjustment,
                location=template.location, entry_location=ln.at(file),
                lines=tuple(bl.at(afile) for bl in body_lines),
            )
        )
    return tuple(entries), tuple(actions)


def check_unused(r: Reader, templates: dict[str, LexicalTemplate], entries: tuple[LexiconEntry, ...]
) -> None:
    """Parse templates no lexicon line uses, and macros nothing calls, as written.

    DyLan only reads them when used; we check them anyway so that no error hides in
    an unused entry (placeholders stay literal, as with a lexicon line giving no
    arguments).
    """
    used = {e.template for e in entries}
    afile = r.file(LEXICAL_ACTIONS_FILE)
    kept, r.errors = r.errors, []
    r.lenient = True
    try:
        for name, template in templates.items():
            if name not in used:
                note = f"in '{name}', which no lexicon line uses (DyLan never reads it)"
                lexical_body(r, instantiate(template.lines, (), ()), afile, note)
    finally:
        r.lenient = False
        for err in r.errors:
            err.severity = "warning"
            err.args = (err._render(),)
            r.warnings.append(err)
        r.errors = kept
    mfile = r.file(LEXICAL_MACROS_FILE)
    r.lenient = True  # placeholders stay unfilled: a call with one is checked by its name
    try:
        for macro in [m for m in r.macros.values() if m.name not in r.called]:
            note = f"in macro '{macro.name}', which nothing calls"
            for mln in instantiate(macro.lines, (), ()):
                if keyword(mln.text)[0] is not None:
                    r.error(
                        "IF/THEN/ELSE cannot be used in a macro (each macro line is one "
                        "action)", mln, mfile, note=note,
                    )
                    continue
                action(r, mln, mfile, note)
    finally:
        r.lenient = False


def read_computational(r: Reader, name: str, required: bool) -> tuple[ComputationalAction, ...]:
    file = r.file(name)
    if not r.exists(name):
        if required:
            r.problem(GrammarError(f"missing file {name}", file=file))
        return ()
    out: list[ComputationalAction] = []
    names: dict[str, ComputationalAction] = {}
    for block in blocks(r.lines(name)):
        head, body = block[0], block[1:]
        text = head.text
        optional = not text.startswith("*")
        text = text if optional else text[1:]
        exhaustive = text.startswith("+")
        text = text[1:] if exhaustive else text
        if not re.fullmatch(r"[A-Za-z0-9_\-*]+", text):
            r.error(f"bad computational action name '{head.text}'", head, file,
                       hint="a computational action starts with its name, optionally "
                       "prefixed by * (non-optional) and/or + (exhaustive)")
            continue
        if not body:
            r.error(f"computational action '{text}' has no body", head, file)
            continue
        if text in names:
            r.error(f"computational action '{text}' is defined twice", head, file,
                       note=f"first defined at {names[text].location}")
            continue
        n_errors = len(r.errors)
        actions = computational_body(r, body, file, None)
        if len(r.errors) > n_errors or not actions:
            continue
        ca = ComputationalAction(text, actions, optional, exhaustive, location=head.at(file),
                                 lines=tuple(ln.at(file) for ln in body))
        names[text] = ca
        out.append(ca)
    return tuple(out)
