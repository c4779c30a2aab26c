"""Reading atomic actions and expanding lexical macro calls (``event_restrictor(pres)``,
``v_tran_content(PRED)``) into their bodies, and reading ``lexical-macros.txt``."""

from __future__ import annotations

import re

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.build import MacroRef
from ds_grammar.grammar.files import (
    LEXICAL_MACROS_FILE,
    Line,
    blocks,
    call_args,
    instantiate,
    keyword,
)
from ds_grammar.grammar.lines import ACTION_HINT, ACTION_WORDS
from ds_grammar.grammar.reader import Reader
from ds_grammar.grammar.suggest import did_you_mean
from ds_grammar.grammar.syntax import Action, LexicalMacro, MacroCall

__all__ = ["action", "expand", "read_macros"]


def action(r: Reader, ln: Line, file: str, note: str | None) -> Action | None:
    value = r.parse("action", ln, file, note)
    if isinstance(value, MacroRef):
        return expand(r, value, ln, file, note)
    return value  # type: ignore[no-any-return]


def expand(r: Reader, ref: MacroRef, ln: Line, file: str, note: str | None) -> Action | None:
    text = ln.text.strip()
    if r.lenient and (
        text in r.macros
        or ref.name in r.macros
        or any(k.startswith(ref.name + "(") for k in r.macros)
    ):
        # an unused template or macro: placeholders are not filled, so only the name is checked
        return MacroCall(ref.name, (), (), location=ln.at(file))
    macro = r.macros.get(text)
    args: tuple[str, ...] = ()
    if macro is None or macro.parameters:
        macro = r.macros.get(ref.name)
        if macro is None or not macro.parameters:
            if not r.exists(LEXICAL_MACROS_FILE):
                r.problem(GrammarError(
                    f"missing file {LEXICAL_MACROS_FILE}: the macros the actions call are "
                    "defined there", file=r.file(LEXICAL_MACROS_FILE)))
            r.error(f"unknown action or macro '{text}'", ln, file,
                    hint=_unknown_hint(r, ref, text), note=note)
            return None
        args = tuple((ref.args or "").split(","))
        if ref.args is None or len(args) < len(macro.parameters):
            r.error(
                f"macro '{macro.name}' takes {len(macro.parameters)} argument(s) "
                f"({','.join(macro.parameters)}), given {0 if ref.args is None else len(args)}",
                ln, file, note=note,
            )
            return None
        if len(args) > len(macro.parameters):
            r.error(
                f"macro '{macro.name}' takes {len(macro.parameters)} argument(s) "
                f"({','.join(macro.parameters)}), given {len(args)}",
                ln, file, note=note,
            )
            return None
    if macro.name in r._expanding:
        r.error(f"macro '{macro.name}' calls itself", ln, file, note=note)
        return None
    r._expanding.append(macro.name)
    r.called.add(macro.name)
    try:
        mfile = r.file(LEXICAL_MACROS_FILE)
        where = f"in macro '{macro.name}' called at {file}:{ln.number}"
        body: list[Action] = []
        ok = True
        for mln in instantiate(macro.lines, macro.parameters, args):
            if keyword(mln.text)[0] is not None:
                r.error(
                    "IF/THEN/ELSE cannot be used in a macro (each macro line is one action)",
                    mln, mfile, note=where,
                )
                ok = False
                continue
            a = action(r, mln, mfile, where)
            if a is None:
                ok = False
            else:
                body.append(a)
    finally:
        r._expanding.pop()
    if not ok:
        return None
    return MacroCall(
        macro.name if macro.parameters else macro.name.split("(")[0],
        args if macro.parameters else call_args(macro.name),
        tuple(body),
        location=ln.at(file),
    )


def _unknown_hint(r: Reader, ref: MacroRef, text: str) -> str:
    """What to say about a call of an unknown macro: the file is missing, or the closest
    macro or action name, or the list of actions."""
    if not r.exists(LEXICAL_MACROS_FILE):
        return f"there is no {LEXICAL_MACROS_FILE} in this folder, so no macro is defined"
    bases = {m.name.split("(")[0] for m in r.macros.values()}
    suggestion = did_you_mean(text, [k for k in r.macros if "(" in k]) if "(" in text else None
    return suggestion or did_you_mean(ref.name, bases | ACTION_WORDS) or ACTION_HINT


def read_macros(r: Reader) -> tuple[LexicalMacro, ...]:
    if not r.exists(LEXICAL_MACROS_FILE):
        return ()
    file = r.file(LEXICAL_MACROS_FILE)
    out: list[LexicalMacro] = []
    for block in blocks(r.lines(LEXICAL_MACROS_FILE)):
        head, body = block[0], block[1:]
        m = re.fullmatch(r"([^()]+?)(\((.*)\))?", head.text)
        if not m:
            r.error(f"bad macro head '{head.text}'", head, file,
                       hint="a macro starts with name or name(PARAM,...)")
            continue
        params: tuple[str, ...] = ()
        if m.group(3):
            parts = m.group(3).split(",")
            metas = [p for p in parts if re.fullmatch(r"[A-Z]+", p)]
            if metas and len(metas) != len(parts):
                r.error(
                    "cannot mix placeholders and values in a macro head", head, file,
                    hint="DyLan allows name(A,B) (placeholders) or name(value) (a fixed call)",
                )
                continue
            if metas:
                params = tuple(parts)
        name = m.group(1).strip() if params else head.text.strip()
        if not body:
            r.error(f"macro '{name}' has no body", head, file)
            continue
        if name in r.macros:
            r.error(f"macro '{name}' is defined twice", head, file,
                       note=f"first defined at {r.macros[name].location}")
            continue
        lines = tuple((ln.at(file), ln.text) for ln in body)
        macro = LexicalMacro(name, params, lines, location=head.at(file))
        r.macros[name] = macro
        out.append(macro)
    return tuple(out)
