"""A lexical entry as Java DyLan prints it, and the hash code DyLan derives from that.

DyLan keeps a word's entries in a ``HashSet`` keyed by ``LexicalAction.hashCode``, which
hashes the word and the printed text of each top-level effect of the entry
(:mod:`ds_grammar.engine.java_order`). DyLan prints a lexical macro call as the call
(``event_restrictor(pres)``), not its body, so the text is made from the entry as read
(:class:`~ds_grammar.grammar.syntax.LexicalAction`), before macros are expanded.

>>> from ds_grammar.grammar.loader import load_grammar_texts
>>> g = load_grammar_texts({"lexicon.txt": "john proper john",
...     "lexical-actions.txt": "proper(NAME)\\nIF ?ty(e)\\nTHEN put(ty(e))\\nELSE abort",
...     "computational-actions.txt": ""})
>>> from ds_grammar.grammar.compile import engine_effect, engine_label
>>> print(java_texts(g.lexical_actions[0], engine_label, engine_effect)[0])
IF    ?Ty(e)
THEN  put(Ty(e))
ELSE  abort
"""

from __future__ import annotations

from collections.abc import Callable

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import Effect
from ds_grammar.engine.java_order import effect_text, if_text, java_effects_hash, label_text
from ds_grammar.grammar import syntax as S

__all__ = ["java_hash", "java_texts", "templated_macros"]

LabelOf = Callable[[S.Label], L.Label]
EffectOf = Callable[[S.Action], Effect]


def java_texts(la: S.LexicalAction, label: LabelOf, effect: EffectOf,
               templated: frozenset[str] = frozenset()) -> list[str]:
    """The entry's top-level effects as DyLan's ``toString`` prints them; ``label`` and
    ``effect`` turn a label or an atomic action into the engine's value
    (:func:`~ds_grammar.grammar.compile.engine_label` and
    :func:`~ds_grammar.grammar.compile.engine_effect`, which the compiler passes).
    ``templated`` names the macros with metavariables: DyLan prints a call of one by its
    name alone (``v_tran_content``), a call of any other as written
    (``event_restrictor(pres)``)."""
    return [_text(a, 0, label, effect, templated) for a in la.body]


def java_hash(la: S.LexicalAction, label: LabelOf, effect: EffectOf,
              templated: frozenset[str] = frozenset()) -> int:
    """DyLan's ``LexicalAction.hashCode`` of the entry (see :func:`java_texts`)."""
    return java_effects_hash(la.word, java_texts(la, label, effect, templated))


def templated_macros(grammar: S.Grammar) -> frozenset[str]:
    """The names of the grammar's macros with metavariables."""
    return frozenset(m.name for m in grammar.macros if m.parameters)


def _text(a: S.Action, level: int, label: LabelOf, effect: EffectOf,
          templated: frozenset[str]) -> str:
    match a:
        case S.IfThenElse(conditions=cs, then=th, orelse=el):
            return if_text([label_text(label(c)) for c in cs],
                           [_text(x, level + 1, label, effect, templated) for x in th],
                           [_text(x, level + 1, label, effect, templated) for x in el], level)
        case S.MacroCall(name=name):
            return name if name in templated else str(a)
        case _:
            return effect_text(effect(a), level)
