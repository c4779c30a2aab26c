r"""The order in which Java DyLan tries the lexical entries of a word.

DyLan's ``Lexicon`` keeps a word's entries in a ``java.util.HashSet<LexicalAction>``, so
it tries them in that set's iteration order, which follows the entries' hash codes:

- ``LexicalAction.hashCode`` is ``31 * (31 + word.hashCode()) + Arrays.hashCode(effects)``,
  and an entry has one effect, its ``IF ... THEN ... ELSE`` whose ``Effect.hashCode`` is
  ``31 + toString().hashCode()``: the hash of the action as DyLan prints it
  (:func:`if_text`, ``IfThenElse.toString`` with its six-column layout, :func:`label_text`
  and :func:`effect_text`, DyLan's label and formula printing;
  :mod:`ds_grammar.grammar.java_text` prints a grammar file's entry), by Java's
  ``String.hashCode`` (:func:`java_string_hash`, over UTF-16 code units, 32-bit
  wrap-around);
- a ``HashSet`` is a ``HashMap`` with 16 buckets doubling past a 0.75 load; an entry goes
  to bucket ``(h ^ (h >>> 16)) & (buckets - 1)`` and a bucket keeps its entries in the
  order they were added (the lexicon file's order); iteration goes bucket by bucket
  (:func:`java_hash_order`); equal entries (same word, same printed action) are one.

:func:`java_lexical_order` puts each word's entries of a compiled grammar in that order
(from the hash each entry carries); ``Parser(order="dylan")`` parses with it.

>>> java_string_hash("'m")
1318
>>> java_hash_order([("a", 17), ("b", 1), ("c", 16)])  # buckets 1, 1, 0
['c', 'a', 'b']
"""

from __future__ import annotations

import re
from collections.abc import Hashable, Mapping, Sequence
from typing import Any, TypeVar, assert_never

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import (
    Abort,
    Effect,
    AddAxiom,
    BetaReduce,
    Conjoin,
    Delete,
    DoNothing,
    Go,
    IfThenElse,
    Make,
    Merge,
    NoOp,
    Put,
    TTRPut,
    Unreduce,
)
from ds_grammar.engine.compiled import EngineGrammar, LexAction
from ttr.types import (
    Application,
    Apply,
    Field,
    JoinType,
    Lambda,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
)

__all__ = ["effect_text", "if_text", "java_effects_hash", "java_hash_order",
           "java_lexical_order", "java_string_hash", "label_text"]

K = TypeVar("K", bound=Hashable)

_TYPES = (RecordType, Lambda, MergeType, MeetType, JoinType, Application)
_TAB = " " * 6  # IfThenElse.tabSizeForPrinting
_MASK = 0xFFFFFFFF


def _int32(x: int) -> int:
    x &= _MASK
    return x - (1 << 32) if x & 0x80000000 else x


def java_string_hash(s: str) -> int:
    """Java's ``String.hashCode``: ``s[0]*31^(n-1) + ... + s[n-1]`` over UTF-16 code units,
    as a signed 32-bit int.

    >>> java_string_hash(""), java_string_hash("a"), java_string_hash("¬")
    (0, 97, 172)
    """
    h = 0
    units = s.encode("utf-16-be")
    for i in range(0, len(units), 2):
        h = (31 * h + ((units[i] << 8) | units[i + 1])) & _MASK
    return _int32(h)


def java_effects_hash(word: str, effects: Sequence[str]) -> int:
    """DyLan's ``LexicalAction.hashCode`` of an entry of ``word`` whose top-level effects
    print as ``effects`` (:func:`if_text`, :func:`effect_text`): ``31 * (31 +
    word.hashCode()) + Arrays.hashCode(effects)``, each effect's hash ``31 +
    toString().hashCode()``."""
    h = 1
    for text in effects:
        h = _int32(31 * h + _int32(31 + java_string_hash(text)))
    return _int32(31 * (31 + java_string_hash(word)) + h)


def java_hash_order(items: Sequence[tuple[K, int]]) -> list[K]:
    """The iteration order of a ``java.util.HashSet`` after adding ``items`` (value, its
    ``hashCode``) in order; an item equal to one already in is not added again.

    >>> java_hash_order([(n, n) for n in range(14)])[:3]  # 14 entries: 32 buckets
    [0, 1, 2]
    """
    seen: set[K] = set()
    kept = []
    for k, h in items:
        if k not in seen:
            seen.add(k)
            kept.append((k, h))
    cap = 16
    while len(kept) > cap * 0.75:
        cap *= 2
    buckets: dict[int, list[K]] = {}
    for k, h in kept:
        u = h & _MASK
        buckets.setdefault((u ^ (u >> 16)) & (cap - 1), []).append(k)
    return [k for b in sorted(buckets) for k in buckets[b]]


def java_lexical_order(g: EngineGrammar) -> EngineGrammar:
    """The grammar with each word's lexical entries in DyLan's ``HashSet`` order, by their
    :attr:`~ds_grammar.engine.compiled.LexAction.java_hash` (a grammar whose entries carry
    none is returned as it is). Entries of one word with the same action (and so the same
    hash) are one entry to DyLan's set: the first is kept."""
    lexicon: dict[str, tuple[LexAction, ...]] = {}
    for word, entries in g.lexicon.items():
        if len(entries) < 2 or any(la.java_hash is None for la in entries):
            lexicon[word] = entries
            continue
        first: dict[tuple[int, IfThenElse], LexAction] = {}
        for la in entries:
            assert la.java_hash is not None
            first.setdefault((la.java_hash, la.action), la)
        order = java_hash_order([(k, k[0]) for k in first])
        lexicon[word] = tuple(first[k] for k in order)
    return attrs.evolve(g, lexicon=lexicon)


# ------------------------------------------------------------------ DyLan's printing


def if_text(conditions: Sequence[str], then: Sequence[str], orelse: Sequence[str],
            level: int = 0) -> str:
    """DyLan's ``IfThenElse.toString`` layout of printed conditions and effects (``level``:
    how deep the ``IF`` is nested in another)."""
    tabs = _TAB * level
    out = "IF" + _TAB[2:] + _lines(conditions, tabs)
    out += tabs + "THEN" + _TAB[4:] + _lines(then, tabs)
    out += tabs + "ELSE" + _TAB[4:] + _lines(orelse, tabs)
    return out[:-1]


def _lines(items: Sequence[str], tabs: str) -> str:
    return "".join(x + ("\n" if i == len(items) - 1 else "\n" + tabs + _TAB)
                   for i, x in enumerate(items))


def effect_text(e: Effect, level: int = 0) -> str:
    """An engine effect as DyLan prints it (``level``: the nesting of an ``IF``)."""
    return _effect(e, level)


def label_text(label: L.Label) -> str:
    """An engine label as DyLan prints it (``Ty(e)``, ``Ex.Fo(META)``, ``(A& B)``)."""
    return _label(label)


def _effect(e: Effect, level: int) -> str:
    match e:
        case IfThenElse(conditions=cs, then=th, else_=el):
            return if_text([_label(c) for c in cs], [_effect(x, level + 1) for x in th],
                           [_effect(x, level + 1) for x in el], level)
        case Put(label=lab):
            return f"put({_label(lab)})"
        case Delete(label=lab):
            return f"delete({_label(lab)})"
        case TTRPut(formula=f):
            return f"ttrput({_formula(f)})"
        case Conjoin(formula=f):
            return f"conjoin({_formula(f)})"
        case Make() | Go() | Merge() | Abort() | DoNothing() | BetaReduce() | AddAxiom() \
                | Unreduce() | NoOp():
            return str(e)
        case _:
            assert_never(e)


_FUNCTORS: Mapping[str, str] = {"ty": "Ty", "fo": "Fo", "tn": "Tn", "person": "Person",
                                "class": "Class"}


def _label(lab: L.Label) -> str:
    match lab:
        case L.Ty(type=t):
            return f"Ty({t})"
        case L.Fo(formula=f):
            return f"Fo({_formula(f)})"
        case L.Req(label=x):
            return "?" + _label(x)
        case L.Not(label=x):
            return "¬" + _label(x)
        case L.Modal(modality=m, label=x):
            return f"{m}{_label(x)}"
        case L.MetaModal(meta=m, label=x):
            return f"<{m}>{_label(x)}"
        case L.Exists(what=w):
            # DyLan prints an existential's bound formula variable as META
            return {"x": "Ex.x", "fo": "Ex.Fo(META)", "tn": "Ex.Tn(x)", "?": "Ex.?x"}[w]
        case L.And(parts=ps):
            return "(" + "& ".join(_label(p) for p in ps) + ")"
        case L.Or(options=ps):
            return "(" + " || ".join(_label(p) for p in ps) + ")"
        case L.Pred(functor=f, args=args):
            return f"{_FUNCTORS.get(f, f)}({', '.join(str(a) for a in args)})"
        case L.Feature() | L.Complete() | L.Subsumes() | L.Equals() | L.Meta():
            return str(lab)
        case _:
            assert_never(lab)


def _formula(f: Any) -> str:
    return str(_java_fields(f))


# Formula.VARIABLE_PATTERN: what DyLan counts as a variable of a field's type
_VARIABLE = re.compile(r"[a-hj-npr-zR][0-9]*|reftime|head|pred[0-9]*")


def _java_fields(t: Any) -> Any:
    """``t`` with the fields of each record type in it in the order DyLan's
    ``TTRRecordType.add`` keeps them when it reads the record type."""
    match t:
        case RecordType(fields=fields):
            kept: list[Field] = []
            for f in fields:
                f = Field(f.label, _java_fields(f.type))
                _java_add(kept, f, _variables(f.type))
            return RecordType(tuple(kept))
        case Lambda() | MergeType() | MeetType() | JoinType() | Application():
            return attrs.evolve(t, **{a.name: _java_fields(getattr(t, a.name))
                                      for a in attrs.fields(type(t))
                                      if isinstance(getattr(t, a.name), _TYPES)})
        case _:
            return t


def _java_add(fields: list[Field], f: Field, variables: frozenset[str]) -> None:
    """DyLan's ``TTRRecordType.add``: ``f`` goes before the first field after those it
    depends on that has at least as many variables as ``f``, else at the end."""
    pending = set(variables)
    i = 0
    satisfied = False
    while i < len(fields):
        if not pending:
            satisfied = True
        if satisfied and len(variables) <= len(_variables(fields[i].type)):
            break
        pending.discard(fields[i].label)
        i += 1
    fields.insert(i, f)


def _variables(t: Any) -> frozenset[str]:
    """The variables of a field's type as DyLan counts them: one-label paths whose label
    looks like a variable (a path ``R.head`` is not one)."""
    out: set[str] = set()
    stack = [t]
    while stack:
        x = stack.pop()
        match x:
            case Path(labels=(name,)) if _VARIABLE.fullmatch(name):
                out.add(name)
            case Singleton(value=v):
                stack.append(v)
            case PType(args=args) | Apply(args=args):
                stack.extend(args)
            case _:
                pass
    return frozenset(out)
