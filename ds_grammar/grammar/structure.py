"""The IF/THEN/ELSE structure of an action body, by DyLan's line algorithm: a lexical
action splits at every line that starts with ``IF``; a nested IF written after
``THEN``/``ELSE`` runs to its own ELSE branch's end; a computational action is one atomic
action or one IF/THEN/ELSE over all its lines."""

from __future__ import annotations

import itertools

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.files import Line, end_of_nested, has_else, keyword, starts_if
from ds_grammar.grammar.lines import parse_text, parses
from ds_grammar.grammar.macros import action
from ds_grammar.grammar.reader import Reader
from ds_grammar.grammar.syntax import Action, IfThenElse, Label

__all__ = ["computational_body", "ite", "lexical_body"]


def ite(r: Reader, lines: list[Line], file: str, note: str | None) -> IfThenElse | None:
    conds: list[Label] = []
    then: list[Action] = []
    orelse: list[Action] = []
    mode = "IF"
    ok = True
    i = 0
    first = lines[0]
    while i < len(lines):
        ln = lines[i]
        kw, rest, off = keyword(ln.text)
        if kw == "THEN":
            if mode == "IF":
                mode = "THEN"
            elif mode == "ELSE":
                r.error("THEN after ELSE", ln, file, note=note,
                           hint="a nested IF goes after THEN or ELSE on the same line")
                ok = False
        elif kw == "ELSE":
            if mode == "THEN":
                mode = "ELSE"
            elif mode == "IF":
                r.error("ELSE before THEN", ln, file, note=note)
                ok = False
        elif kw == "IF" and mode == "IF" and i > 0:
            r.error("IF inside the conditions of an IF", ln, file, note=note)
            ok = False
        body_text, body_off = (ln.text, 0) if kw == "IF" else (rest, off)
        if kw is not None and not body_text.strip():
            r.error(f"nothing after {kw}", ln, file, offset=len(ln.text), note=note,
                       hint=f"write the first {'condition' if kw == 'IF' else 'action'} "
                       f"on the {kw} line")
            ok = False
            i += 1
            continue
        if mode == "IF":
            if kw == "IF":
                body_text, body_off = rest, off
            cond = ln.with_text(body_text, body_off)
            try:
                label = parse_text(cond.text, "label", cond.at(file))
            except GrammarError:
                label = None
                if parses("action", cond.text):
                    r.error(
                        f"action '{cond.text}' among the conditions of an IF", cond, file,
                        note=note, hint="THEN goes before the first action",
                    )
                else:
                    r.label(cond, file, note)  # records the error (with the note)
            if label is None:
                ok = False
            else:
                conds.append(label)
            i += 1
            continue
        target = then if mode == "THEN" else orelse
        if starts_if(body_text):
            j = end_of_nested(lines, i)
            sub = [ln.with_text(body_text, body_off)] + lines[i + 1 : j]
            nested = ite(r, sub, file, note)
            if nested is None:
                ok = False
            else:
                target.append(nested)
            i = j
            continue
        a = action(r, ln.with_text(body_text, body_off), file, note)
        if a is None:
            ok = False
        else:
            target.append(a)
        i += 1
    if mode == "IF":
        r.error("IF without THEN", first, file, note=note)
        return None
    if not ok:
        return None
    return IfThenElse(tuple(conds), tuple(then), tuple(orelse), location=first.at(file))


def lexical_body(r: Reader, lines: list[Line], file: str, note: str | None
) -> tuple[Action, ...]:
    """A lexical action: one IF/THEN/ELSE per line starting with IF (DyLan)."""
    if not lines:
        return ()
    starts = [i for i, ln in enumerate(lines) if starts_if(ln.text)]
    if not starts or starts[0] != 0:
        r.error("a lexical action must start with IF", lines[0], file, note=note)
        return ()
    for i in starts[1:]:
        ln = lines[i]
        if ln.column > lines[0].column and (file, ln.number) not in r._split_warned:
            r._split_warned.add((file, ln.number))
            elses = [x for x in lines[i + 1 :] if has_else(x.text)]
            r.warn(
                "this indented IF starts a new top-level IF/THEN/ELSE: DyLan splits a "
                "lexical action at every line that starts with IF"
                + (f", so the ELSE at line {elses[-1].number} belongs to it" if elses else ""),
                ln, file,
                note="to nest it, write it after THEN or ELSE on the same line",
            )
    out: list[Action] = []
    bounds = starts + [len(lines)]
    for a, b in itertools.pairwise(bounds):
        block = ite(r, lines[a:b], file, note)
        if block is not None:
            out.append(block)
    return tuple(out)


def computational_body(r: Reader, lines: list[Line], file: str, note: str | None
) -> tuple[Action, ...]:
    """A computational action: one atomic action, or one IF/THEN/ELSE over all lines."""
    if len(lines) == 1 and not starts_if(lines[0].text):
        a = action(r, lines[0], file, note)
        return () if a is None else (a,)
    if not starts_if(lines[0].text):
        r.error("a computational action must start with IF", lines[0], file, note=note)
        return ()
    block = ite(r, lines, file, note)
    return () if block is None else (block,)
