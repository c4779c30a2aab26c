"""What each word of a lexicon can contribute to a goal (:class:`Entry`, read once per
parser by :func:`word_vocabulary` off the syntax trees of its lexical actions:
:mod:`ds_grammar.generation.reading`), and which word stands for a group of words that do
the same.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Mapping
from typing import Any

import attrs

from ds_grammar.engine.actions import Put, TTRPut
from ds_grammar.engine.compiled import EngineGrammar, LexAction
from ds_grammar.generation.reading import (
    Test,
    formula_names,
    is_idle,
    label_tests,
    mask,
    names,
    personal_values,
    puts_speaker,
    ways,
)
from ds_grammar.generation.shapes import (
    QUESTION_MARK,
    QUESTION_SHAPE,
    Shape,
    action_shapes,
    formula_shapes,
    is_content,
    wild,
)
from ttr.memo import IdentityMemo
from ttr.types import BasicType, Const, RecordType, Singleton

__all__ = ["STRUCTURAL_USES", "Entry", "Vocabulary", "grammar_tests", "particle_names",
           "template_names", "usable", "word_vocabulary"]

#: a name put by at least this many templates is structure (``x``, ``subj``, tense), not
#: what a word says
STRUCTURAL_USES = 5


def particle_names(action: Any) -> frozenset[str]:
    """Names an action puts only as the value of an event of an events-only record type
    (``[e1==yes : es|head==e1 : es]``): a clause with nothing else establishes nothing."""
    inside: set[str] = set()
    elsewhere: set[str] = set()

    def walk(x: Any) -> None:
        if isinstance(x, RecordType):
            events = all(_is_event(f.type) for f in x.fields if f.label != "head")
            for f in x.fields:
                if isinstance(f.type, Singleton) and isinstance(f.type.value, Const):
                    (inside if events and _is_event(f.type) else elsewhere).add(f.type.value.name)
                walk(f.type)
        elif isinstance(x, (tuple, list)):
            for y in x:
                walk(y)
        elif attrs.has(type(x)):
            for a in attrs.fields(type(x)):
                walk(getattr(x, a.name))

    walk(action)
    return frozenset(inside - elsewhere)


# Each reading below is a pure function of one action (and hashable extras), kept by the
# action's identity: a grammar extended by a few lexicon lines shares the other actions
# with the grammar it extends, so building its vocabulary reads only the new entries.
_PER_ACTION: IdentityMemo[Any] = IdentityMemo(50_000)


def _per_action(what: str, action: Any, extra: Any, compute: Callable[[], Any]) -> Any:
    hit = _PER_ACTION.get((action,), (what, extra))
    if hit is None:
        hit = _PER_ACTION.put((action,), compute(), (what, extra))
    return hit


def _is_event(t: Any) -> bool:
    return (isinstance(t, BasicType) and t.name == "es") or (
        isinstance(t, Singleton) and isinstance(t.base, BasicType) and t.base.name == "es")


@attrs.frozen
class Entry:
    """What one lexical entry of a word can contribute (see :meth:`Generator.candidates`)."""

    content: frozenset[str]
    personal: bool = False  # its individual is whoever speaks or is addressed
    idle: bool = False  # every branch is do_nothing or abort: the tree never changes
    shapes: frozenset[Shape] = frozenset()  # what its formulas can put (wildcards)
    particle: frozenset[str] = frozenset()  # its names that only name a particle's event
    #: per way through it that puts a formula: its content names and content shapes
    #: (``question`` for a way that marks a question, ``+Q``)
    paths: tuple[tuple[frozenset[str], frozenset[Shape]], ...] = ()


def usable(e: Entry, have: frozenset[str], speaker: bool, particles: bool = False,
           allowed: frozenset[Shape] | None = None) -> bool:
    """Can the entry say nothing beyond ``have`` (names) and ``allowed`` (shapes) on some
    way through it? (``speaker``: the goal names a participant.)"""
    if e.idle or not (speaker or not e.personal):
        return False
    extra = e.particle if particles else frozenset()
    return any(ns - extra <= have and (allowed is None or shapes <= allowed)
               for ns, shapes in e.paths)


def _way_reading(way: list[Any], drop: frozenset[str]) -> tuple[frozenset[str], frozenset[Shape]]:
    ns = frozenset().union(*(formula_names(e) for e in way if isinstance(e, TTRPut))) - drop
    shapes = {s for e in way if isinstance(e, TTRPut) for s in map(wild, formula_shapes(e.formula))
              if is_content(s) and "*" not in s}
    if any(isinstance(e, Put) and e.label == QUESTION_MARK for e in way):
        shapes.add(QUESTION_SHAPE)
    return ns, frozenset(shapes)


def _entry(la: LexAction, drop: frozenset[str]) -> Entry:
    return _per_action("entry", la.action, drop, lambda: _read_entry(la, drop))  # type: ignore[no-any-return]


def _read_entry(la: LexAction, drop: frozenset[str]) -> Entry:
    personal = puts_speaker(la.action)
    if personal:
        # the individual is whoever speaks / is addressed ("i", "you", imperatives): its
        # literal fallback (``x==i``) is not a name the goal will hold
        drop = drop | personal_values(la.action)
    content = formula_names(la.action) - drop
    # what each way through the entry's IF/THEN/ELSE that puts a formula says ("?" builds
    # a copula for "the shape?" on one way only; the ways that put no formula only mark
    # the tree)
    paths = tuple(dict.fromkeys(_way_reading(w, drop) for w in ways(la.action)
                                if any(isinstance(e, TTRPut) for e in w))) \
        or ((content, frozenset()),)
    return Entry(content, personal, is_idle(la.action), action_shapes(la.action),
                 particle_names(la.action), paths)


def grammar_tests(g: EngineGrammar) -> frozenset[Test]:
    """The predicate labels some condition of the grammar reads (lexical, computational
    and speech-act rules)."""
    actions = (*(la.action for las in g.lexicon.values() for la in las),
               *(c.action for c in (*g.optional, *g.nonoptional)),
               *(b for r in g.speech_act_rules for b in getattr(r, "body", ())))
    # label_tests reads each action on its own, so the union of the per-action readings
    # is the same set
    return frozenset().union(*(_per_action("tests", a, (), lambda a=a: label_tests((a,)))
                               for a in actions))


@attrs.frozen(eq=False)
class Vocabulary:
    """Per word its entries; the words in lexicon order, one per group of words with the
    same actions up to labels no condition reads ("is" for "'s"), the one the wording
    prefers standing for its group; the same with particles grouped up to their
    own names ("yes" for "yep", "ok"); and the labels the grammar's conditions read."""

    entries: Mapping[str, tuple[Entry, ...]]
    order: tuple[str, ...]
    particle_order: tuple[str, ...]
    tests: frozenset[Test]


def _grouped(words: list[str], key: Callable[[str], Any], cost: Callable[[str], float]
             ) -> tuple[str, ...]:
    """One word per group of equal ``key``, in the order of the groups' first words: the
    cheapest by ``cost`` (then the first)."""
    best: dict[Any, str] = {}
    for w in words:
        k = key(w)
        if k not in best or cost(w) < cost(best[k]):
            best[k] = w
    return tuple(best.values())


def word_vocabulary(g: EngineGrammar, cost: Callable[[str], float]) -> Vocabulary:
    """Read every lexical entry of ``g`` once (see :class:`Vocabulary`); ``cost(w)`` (the
    wording's cost of saying ``w`` on its own) picks a group's word."""
    formula = {(w, i): _per_action("formula", la.action, (),
                                   lambda la=la: formula_names(la.action))
               for w, las in g.lexicon.items() for i, la in enumerate(las)}
    by_template: dict[str, list[frozenset[str]]] = {}
    for w, las in g.lexicon.items():
        for i, la in enumerate(las):
            by_template.setdefault(la.name, []).append(formula[(w, i)])
    # structural names: put by many templates (``x``, ``e1``, ``subj``, ``obj``, tense)
    uses = Counter(n for ns in by_template.values() for n in frozenset.union(*ns))
    structural = frozenset(n for n, k in uses.items() if k >= STRUCTURAL_USES)
    shared = {t: frozenset.intersection(*ns) for t, ns in by_template.items()}
    single = {t for t, ns in by_template.items() if len(set(ns)) == 1}
    tests = grammar_tests(g)
    entries = {w: tuple(_entry(la, structural if la.name in single else shared[la.name])
                        for la in las)
               for w, las in g.lexicon.items()}
    words = list(g.lexicon)

    def masked(la: LexAction, own: frozenset[str]) -> Any:
        return _per_action("mask", la.action, (own, tests),
                           lambda: mask(la.action, own, tests))

    def actions(w: str) -> Any:
        return tuple((masked(la, frozenset()), la.left_adjust) for la in g.lexicon[w])

    def particle_actions(w: str) -> Any:
        own = frozenset().union(*(e.particle for e in entries[w]))
        return tuple((masked(la, own), la.left_adjust) for la in g.lexicon[w])

    return Vocabulary(entries, _grouped(words, actions, cost),
                      _grouped(words, particle_actions, cost), tests)


def template_names(lexicon: Mapping[str, tuple[LexAction, ...]]) -> dict[str, list[frozenset[str]]]:
    """Per template, the names each of its entries' actions holds (what its words differ
    in: their arguments)."""
    out: dict[str, list[frozenset[str]]] = {}
    for las in lexicon.values():
        for la in las:
            out.setdefault(la.name, []).append(
                _per_action("names", la.action, (), lambda la=la: names(la.action)))
    return out

