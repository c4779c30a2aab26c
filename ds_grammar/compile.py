"""From the checked grammar AST (:mod:`ds_grammar.syntax`) to the engine's compiled form.

:func:`compile_grammar` turns a :class:`~ds_grammar.syntax.Grammar` read by
:func:`ds_grammar.loader.load_grammar` (structure, comments, placeholder substitution,
macros and ``*`` prefixes already settled, every problem reported with its place) into
the :class:`~ds_grammar.parser.EngineGrammar` the parser runs. Each label and atomic
action is handed to the engine's own readers (:func:`ds_grammar.labels.parse_label`,
:func:`ds_grammar.actions.parse_effect`) in DyLan notation, so the engine sees exactly the
values it builds itself; the IF/THEN/ELSE structure comes from the AST.

- a lexical action's top-level IFs run in sequence (``IF THEN ite1; ite2``);
- a macro call is replaced by its body, in place;
- computational actions are put in the engine's DyLan order
  (:func:`ds_grammar.computational.dylan_order`: Java ``HashMap`` iteration), split into
  optional and non-optional (``*``) ones;
- ``LexicalAction.left_adjustment`` becomes ``LexAction.left_adjust``.

>>> from ds_grammar.loader import parse_actions
>>> ite = compile_action(parse_actions("IF ?ty(e)\\nTHEN put(ty(e))\\nELSE abort"))
>>> str(ite)
'IF ?ty(e) THEN put(ty(e)) ELSE abort'
"""

from __future__ import annotations

from ds_grammar import actions as A
from ds_grammar import labels as L
from ds_grammar import syntax as S
from ds_grammar.computational import CompAction, dylan_order
from ds_grammar.errors import GrammarError
from ds_grammar.parser import EngineGrammar, LexAction

__all__ = ["compile_action", "compile_grammar"]


def compile_grammar(grammar: S.Grammar) -> EngineGrammar:
    """The engine form of a loaded grammar (lexicon by word, computational actions)."""
    lexicon: dict[str, list[LexAction]] = {}
    for la in grammar.lexical_actions:
        action = _located(la.location, lambda la=la: compile_action(la.body))
        lexicon.setdefault(la.word, []).append(
            LexAction(la.word, la.name, action, left_adjust=la.left_adjustment)
        )
    comp = {
        ca.name: CompAction(
            ca.name, _located(ca.location, lambda ca=ca: compile_action(ca.body)), ca.optional
        )
        for ca in grammar.computational_actions
    }
    ordered = dylan_order([ca.name for ca in grammar.computational_actions])
    return EngineGrammar(
        {w: tuple(v) for w, v in lexicon.items()},
        tuple(comp[n] for n in ordered if comp[n].optional),
        tuple(comp[n] for n in ordered if not comp[n].optional),
        name=grammar.name,
        skipped=tuple(str(w) for w in grammar.warnings),
    )


def compile_action(body: tuple[S.Action, ...]) -> A.IfThenElse:
    """One engine ``IfThenElse`` for an action body (several top-level IFs in sequence)."""
    effects = _effects(body)
    if len(effects) == 1 and isinstance(effects[0], A.IfThenElse):
        return effects[0]
    return A.IfThenElse((), tuple(effects), ())


def _effects(actions: tuple[S.Action, ...]) -> list[A.Effect]:
    out: list[A.Effect] = []
    for a in actions:
        match a:
            case S.IfThenElse(conditions, then, orelse):
                out.append(
                    A.IfThenElse(
                        tuple(L.parse_label(str(c)) for c in conditions),
                        tuple(_effects(then)),
                        tuple(_effects(orelse)),
                    )
                )
            case S.MacroCall(body=body):
                out.extend(_effects(body))
            case _:
                out.append(A.parse_effect(str(a)))
    return out


def _located(loc: S.Location | None, build):  # type: ignore[no-untyped-def]
    """Run ``build``; an engine reader's complaint becomes a GrammarError at ``loc``."""
    try:
        return build()
    except (ValueError, L.LabelSyntaxError) as exc:
        raise GrammarError(
            f"the engine cannot read this action: {exc}",
            file=loc.file if loc else "<grammar>",
            line=loc.line if loc else 0,
            column=loc.column if loc else 0,
            text=loc.text if loc else "",
        ) from exc
