r"""Speech acts inferred by the grammar folder's speech-act inference rules.

The rules are data (``speech-act-inference-grammar.txt`` in the grammar folder, read by
:func:`ds_grammar.grammar.loader.load_grammar` into ``Grammar.speech_act_rules``); this module only
*runs* them, as DyLan's ``infer-sa`` does: every rule is tried at the pointed node of a
closed clause (the node ``infer-sa`` ran at: it carries ``+eoc``), and each rule that
succeeds contributes the ``sa:NAME(slot:VALUE, ...)`` labels its THEN/ELSE branch puts.
Nothing about particular acts is written here.

Law (a Hypothesis test of the same name), for our English grammar: ``info_names_the_values``:
"this is a C S." is ``info(colour=C, shape=S)`` and "is this a C S?" is
``polar(colour=C, shape=S)`` for every colour C and shape S.

Conditions are read as the engine reads them, except the two kinds the engine does not
evaluate (yet): ``Fo(W)`` binds ``W`` to the clause's maximal semantics, and
``W << [record type]`` holds when that semantics is a subtype of the pattern, where a lone
capital letter in the pattern (``[x==X:e|p==color(x):t]``, ``[x:e|p==X(x):t|...]``) is a
metavariable bound to the matching value or predicate name. Every other condition
(features, modalities, ``tn(..)``, ``Speaker(X)`` ...) goes to
:func:`ds_grammar.engine.conditions.check` on the tree.

>>> sa = SpeechActs.for_folder(DEFAULT_GRAMMAR)
>>> from ds_grammar import Parser
>>> p = Parser(DEFAULT_GRAMMAR)
>>> [str(a) for a in sa.of_state(p.parse(["this", "is", "a", "red", "square", "."]).state)]
['info(colour=red, shape=square)']
>>> str(SpeechAct("ask", ((None, "shape"),)))
'ask(shape)'
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Iterator, Sequence
from typing import Any

import attrs

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.engine import labels as EL
from ds_grammar.engine.actions import Env
from ds_grammar.engine.conditions import check
from ds_grammar.engine.semantics import maximal_semantics
from ds_grammar.engine.tree import Tree
from ds_grammar.grammar import syntax as S
from ds_grammar.grammar.compile import engine_label
from ds_grammar.grammar.folder import engine_grammar
from ttr.memo import IdentityMemo
from ttr.parse import parse as parse_rt
from ttr.types import (
    Apply,
    BasicType,
    Const,
    Field,
    JoinType,
    Path,
    PType,
    RecordType,
    Singleton,
    Type,
)

__all__ = ["DEFAULT_GRAMMAR", "SpeechAct", "SpeechActs", "acts_of_state", "format_act",
           "match_pattern", "site_semantics"]


_META = re.compile(r"^[A-Z]$")
_EOC = EL.Feature("+eoc")
RELEASE = "<rt>"


@attrs.frozen
class SpeechAct:
    """One inferred act: ``info(colour=red, shape=square)``, ``ask(shape)``, ``ack``.

    Printed (``str``) at the edges, JSON and the command line; read back from there with
    :meth:`from_text`. Law ``act_text_round_trips``: ``SpeechAct.from_text(str(a)) == a``.

    >>> SpeechAct.from_text("info(colour=red, shape=square)")
    SpeechAct(name='info', slots=(('colour', 'red'), ('shape', 'square')))
    >>> SpeechAct.from_text("dontknow(colour)"), SpeechAct.from_text("ack")
    (SpeechAct(name='dontknow', slots=((None, 'colour'),)), SpeechAct(name='ack', slots=()))
    """

    name: str
    slots: tuple[tuple[str | None, str], ...] = ()

    def __str__(self) -> str:
        return format_act(self.name, self.slots)

    def value(self, slot: str) -> str | None:
        """The value of ``slot`` (``info(colour=red)``: ``red``), or None."""
        return next((v for k, v in self.slots if k == slot), None)

    @classmethod
    def from_text(cls, text: str) -> SpeechAct:
        """The act printed as ``text`` (``name`` or ``name(slot=value, value, ...)``)."""
        m = _ACT_TEXT.fullmatch(text.strip())
        if m is None:
            raise ValueError(f"not a speech act: {text!r}")
        slots: list[tuple[str | None, str]] = []
        for part in (m.group(2) or "").split(","):
            if part.strip():
                k, eq, v = part.partition("=")
                slots.append((k.strip(), v.strip()) if eq else (None, k.strip()))
        return cls(m.group(1), tuple(slots))


_ACT_TEXT = re.compile(r"([^\s(),=]+)(?:\((.*)\))?")


def format_act(name: str, slots: Sequence[tuple[str | None, str]]) -> str:
    """The printed form of an act.

    >>> format_act("info", [("colour", "red"), ("shape", "square")])
    'info(colour=red, shape=square)'
    >>> format_act("dontknow", [(None, "colour")])
    'dontknow(colour)'
    >>> format_act("ack", [])
    'ack'
    """
    if not slots:
        return name
    return name + "(" + ", ".join(v if k is None else f"{k}={v}" for k, v in slots) + ")"


# ------------------------------------------------------------------ pattern matching

Binds = dict[str, Any]


def _is_meta(name: str) -> bool:
    return bool(_META.match(name))


def _term(p: Any, w: Any, lab: dict[str, str], meta: Binds) -> bool:
    """Match a pattern term against a term of W, extending ``lab``/``meta`` in place."""
    match p:
        case Path(labels=(l,)):
            if not isinstance(w, Path) or len(w.labels) != 1:
                return False
            have = lab.get(l)
            if have is None:
                lab[l] = w.labels[0]
                return True
            return have == w.labels[0]
        case Const(name=n) if _is_meta(n):
            val = w.name if isinstance(w, Const) else str(w)
            have = meta.get(n)
            if have is None:
                meta[n] = val
                return True
            return bool(have == val)
        case Const(name=n):
            return isinstance(w, Const) and w.name == n
        case Apply(functor=f, args=args):
            if not isinstance(w, Apply) or len(w.args) != len(args):
                return False
            if not _name(f, w.functor, meta):
                return False
            return all(_term(a, b, lab, meta) for a, b in zip(args, w.args))
        case _:
            return bool(p == w)


def _name(p: str, w: str, meta: Binds) -> bool:
    if _is_meta(p):
        have = meta.get(p)
        if have is None:
            meta[p] = w
            return True
        return bool(have == w)
    return p == w


def _type(p: Type, w: Type, lab: dict[str, str], meta: Binds) -> bool:
    match p:
        case BasicType(name=n):
            match w:
                case BasicType(name=m):
                    return n == m
                case Singleton(base=BasicType(name=m)):
                    return n == m
                case PType():
                    return n == "t"
                case _:
                    return False
        case Singleton(base=b, value=v):
            return isinstance(w, Singleton) and w.base == b and _term(v, w.value, lab, meta)
        case PType(pred=pr, args=args):
            if not isinstance(w, PType) or len(w.args) != len(args):
                return False
            if not _name(pr, w.pred, meta):
                return False
            return all(_term(a, b, lab, meta) for a, b in zip(args, w.args))
        case _:
            return bool(p == w)


def _may_match(p: Type, w: Type) -> bool:
    """False only when :func:`_type` of ``p`` and ``w`` is False under any bindings (the
    classes, bases, predicates and arities it compares first)."""
    cp, cw = type(p), type(w)
    if cp is BasicType:
        if cw is BasicType:
            return p.name == w.name  # type: ignore[attr-defined, no-any-return]
        if cw is Singleton:
            base = w.base  # type: ignore[attr-defined]
            return isinstance(base, BasicType) and base.name == p.name  # type: ignore[attr-defined]
        return cw is PType and p.name == "t"  # type: ignore[attr-defined]
    if cp is Singleton:
        return isinstance(w, Singleton) and w.base == p.base  # type: ignore[attr-defined]
    if cp is PType:
        return isinstance(w, PType) and len(w.args) == len(p.args) \
            and (_is_meta(p.pred) or p.pred == w.pred)  # type: ignore[attr-defined]
    return True


def _fields(t: Type) -> tuple[Field, ...]:
    match t:
        case RecordType(fields=fs):
            return fs
        case JoinType(left=left):
            return _fields(left)  # DyLan reports the first disjunct first
        case _:
            return ()


def match_pattern(pattern: RecordType, w: Type, meta: Binds) -> Iterator[Binds]:
    """Every extension of ``meta`` under which ``w`` is a subtype of ``pattern`` (fields
    matched by structure, labels renamed consistently, capitals as metavariables).

    >>> w = parse_rt("[x1==red : e|p1==color(x1) : t]")
    >>> [b for b in match_pattern(parse_rt("[x==X:e|p==color(x):t]"), w, {})]
    [{'X': 'red'}]
    >>> list(match_pattern(parse_rt("[x:e|p==shape(x):t]"), w, {}))
    []
    """
    wf = _fields(w)
    pf = pattern.fields
    # the fields each pattern field can match at all, in order (tried with bindings below)
    cands = [[g for g in wf if _may_match(f.type, g.type)] for f in pf]

    def go(i: int, lab: dict[str, str], m: Binds) -> Iterator[Binds]:
        if i == len(pf):
            yield m
            return
        f = pf[i]
        for g in cands[i]:
            if f.label in lab and lab[f.label] != g.label:
                continue
            lab2, m2 = dict(lab), dict(m)
            lab2[f.label] = g.label
            if _type(f.type, g.type, lab2, m2):
                yield from go(i + 1, lab2, m2)

    seen: list[Binds] = []
    for b in go(0, {}, dict(meta)):
        if b not in seen:
            seen.append(b)
            yield b


# ------------------------------------------------------------------ running the rules


@attrs.frozen
class _Site:
    tree: Tree
    env: Env
    semantics: Type


class SpeechActs:
    """The speech-act rules of one grammar folder, ready to run on trees."""

    def __init__(self, rules: Sequence[S.ComputationalAction]) -> None:
        self.rules = tuple(rules)
        self._patterns: dict[str, RecordType] = {}
        self._engine_labels: dict[S.Label, Any] = {}

    @classmethod
    def for_folder(cls, folder: str | os.PathLike[str]) -> SpeechActs:
        """The rules of ``folder`` (read with the folder's grammar, once while its files
        stay the same: :func:`~ds_grammar.grammar.folder.engine_grammar`)."""
        return cls.of_rules(engine_grammar(folder).speech_act_rules)

    @classmethod
    def of_rules(cls, rules: tuple[S.ComputationalAction, ...]) -> SpeechActs:
        """The runner of ``rules`` (one per rules tuple, memoised by its identity)."""
        hit = _BY_RULES.get((rules,))
        return hit if hit is not None else _BY_RULES.put((rules,), cls(rules))

    # ------------------------------------------------------------ public
    def of_tree(self, tree: Tree, env: Env | None = None) -> list[SpeechAct]:
        """The acts every rule puts when run at ``tree``'s pointed node. Memoised by these
        rules and the tree, its counters (they decide the labels of its semantics) and
        ``env``: a study's dialogues read the same clauses again and again."""
        env = env or Env()
        key = (tree, tree.counters, env)
        hit = _OF_TREE.get((self,), key)
        if hit is None:
            hit = _OF_TREE.put((self,), tuple(self._of_tree(tree, env)), key)
        return list(hit)

    def _of_tree(self, tree: Tree, env: Env) -> list[SpeechAct]:
        site = _Site(tree, env, site_semantics(tree))
        out: list[SpeechAct] = []
        for rule in self.rules:
            acts = self._run(rule.body, site, {})
            if acts:
                out.extend(a for a in acts if a not in out)
        return out

    def of_trees(self, trees: Iterable[Tree], env: Env | None = None,
                 closed_only: bool = True) -> list[SpeechAct]:
        """The acts of every closed clause among ``trees`` (pointed node ``+eoc``), in order;
        with ``closed_only=False`` an open last clause is read too (a turn's end)."""
        out: list[SpeechAct] = []
        ts = list(trees)
        for i, t in enumerate(ts):
            closed = _EOC in t.pointed.labels
            if closed or (not closed_only and i == len(ts) - 1):
                for a in self.of_tree(t, env):
                    if a not in out:
                        out.append(a)
        return out

    def of_state(self, state: Any, release: bool = True) -> list[SpeechAct]:
        """The acts of a parse state: its first hypothesis's clauses (context + current).
        With ``release`` the end of the words is a turn end: the grammar's release-turn
        word ``<rt>`` is parsed first (on a copy; it closes a finished clause or fragment
        and fails, changing nothing, on an unfinished one)."""
        if release and RELEASE in state.parser.grammar.lexicon:
            released = state.advance(RELEASE, state.prev_speaker or "usr", unknown="fail")
            if released.last_ok:
                state = released
        h = state.first
        return self.of_trees(h.context + (h.tree,))

    # ------------------------------------------------------------ interpreter
    def _run(self, actions: Sequence[S.Action], site: _Site, b: Binds) -> list[SpeechAct] | None:
        out: list[SpeechAct] = []
        for a in actions:
            match a:
                case S.IfThenElse(conditions=conds, then=then, orelse=orelse):
                    r = self._ite(conds, then, orelse, site, b)
                    if r is None:
                        return None
                    out.extend(r)
                case S.Put(label=S.SpeechActLabel(act=name, arguments=args)):
                    out.append(SpeechAct(name, tuple((_slot(k, b), _value(v, b)) for k, v in args)))
                case S.Abort():
                    return None
                case _:
                    pass  # do_nothing and tree edits: no act
        return out

    def _ite(self, conds: Sequence[S.Label], then: Sequence[S.Action], orelse: Sequence[S.Action],
             site: _Site, b: Binds) -> list[SpeechAct] | None:
        any_ok = False
        for nb in self._all(conds, site, b):
            any_ok = True
            r = self._run(then, site, nb)
            if r is not None:
                return r
        if any_ok:
            return None
        return self._run(orelse, site, b)

    def _all(self, conds: Sequence[S.Label], site: _Site, b: Binds) -> Iterator[Binds]:
        if not conds:
            yield b
            return
        for nb in self._cond(conds[0], site, b):
            yield from self._all(conds[1:], site, nb)

    def _cond(self, c: S.Label, site: _Site, b: Binds) -> Iterator[Binds]:
        match c:
            case S.FormulaLabel(formula=S.MetaVariable(name=n)):
                have = b.get(n)
                if have is None:
                    yield {**b, n: site.semantics}
                elif have == site.semantics:
                    yield b
            case S.SubtypeLabel(left=S.MetaVariable(name=n), right=right):
                w = b.get(n)
                if w is None:
                    return
                pat = self._pattern(str(right))
                yield from match_pattern(pat, w, b)
            case S.NegatedLabel(label=inner):
                for _ in self._cond(inner, site, b):
                    return
                yield b
            case S.LabelDisjunction(labels=opts):
                for o in opts:
                    yielded = False
                    for nb in self._cond(o, site, b):
                        yielded = True
                        yield nb
                    if yielded:
                        return  # first success binds (DyLan)
            case S.FeatureLabel(name=name):
                if EL.Feature("+" + name) in site.tree.pointed.labels:
                    yield b
            case _:
                lab = self._engine_label(c)
                for _ in check(lab, site.tree, site.env):
                    yield b
                    return

    def _pattern(self, text: str) -> RecordType:
        p = self._patterns.get(text)
        if p is None:
            t = parse_rt(text)
            assert isinstance(t, RecordType), text
            p = self._patterns[text] = t
        return p

    def _engine_label(self, label: S.Label) -> Any:
        lab = self._engine_labels.get(label)
        if lab is None:
            lab = self._engine_labels[label] = engine_label(label)
        return lab


def _slot(k: str | None, b: Binds) -> str | None:
    """A slot name; a lone capital is a metavariable too (``sa:info(Z:X)``: the slot
    is the category ``Z`` bound)."""
    if k is not None and _is_meta(k) and b.get(k) is not None:
        return str(b[k])
    return k


def _value(v: Any, b: Binds) -> str:
    match v:
        case S.MetaVariable(name=n):
            got = b.get(n)
            return str(got) if got is not None else n
        case S.Const(name=val):
            return val
        case _:
            return str(v)


def site_semantics(tree: Tree) -> Type:
    """The content ``Fo(W)`` reads: the maximal semantics of the clause at the root, or of
    the fragment's own node elsewhere (its formula when it has one)."""
    if tree.pointer == "0":
        return maximal_semantics(tree)
    for lab in tree.pointed.labels:
        if isinstance(lab, EL.Fo) and isinstance(lab.formula, RecordType):
            return lab.formula
    try:
        return maximal_semantics(tree, tree.pointer)
    except (KeyError, ValueError, TypeError, AttributeError):  # an odd fragment: whole tree
        return maximal_semantics(tree)


def acts_of_state(state: Any) -> list[SpeechAct]:
    """The speech acts of a parser state, by the speech-act rules its grammar was compiled
    with (none for a grammar folder without a speech-act inference file)."""
    return SpeechActs.of_rules(state.parser.grammar.speech_act_rules).of_state(state)


_BY_RULES: IdentityMemo[SpeechActs] = IdentityMemo(64)
_OF_TREE: IdentityMemo[tuple[SpeechAct, ...]] = IdentityMemo(512)
