"""What each word of a lexicon can contribute to a goal (:class:`Entry`, read once per
parser by :func:`word_vocabulary`), and the words' own dispreferences
(:data:`PREFERENCES`)."""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Sequence
from typing import Any

import attrs

from ds_grammar.engine.actions import Abort, IfThenElse, TTRPut
from ds_grammar.engine.parser import Parser
from ds_grammar.generation.shapes import (
    Shape,
    action_shapes,
    formula_shapes,
    is_content,
    wild,
)
from ttr.types import BasicType, Const, RecordType, Singleton

__all__ = ["BREAKS", "CLASS_MARK", "CONTENT_TEMPLATES", "IDENT", "PREFERENCES", "Entry",
           "usable", "word_cost", "word_vocabulary"]

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
#: what a realisation costs beyond its words (A* ranks solutions by words plus these), by
#: construction (and per word, ``word:W``): a question that does not end with a word marking it, a wh-word that is
#: not first, a noun with no determiner before it, "correct" as a bare "yes"
PREFERENCES: dict[str, float] = {"question_end": 2.0, "wh_in_situ": 2.0, "uninverted": 2.0,
                                 "bare_noun": 1.5, "adjectival_particle": 1.0}
#: templates after which a new phrase starts (a determiner seen before them does not count)
BREAKS = frozenset({"comma", "stop", "question", "release_turn", "particle_no",
                     "particle_yes"})
#: templates of content words, said at most once in a generated sentence (and ``v_*``)
CONTENT_TEMPLATES = frozenset({"noun", "noun_bare", "concept", "attr_adj", "adj", "name"})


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


def _is_event(t: Any) -> bool:
    return (isinstance(t, BasicType) and t.name == "es") or (
        isinstance(t, Singleton) and isinstance(t.base, BasicType) and t.base.name == "es")


@attrs.frozen
class Entry:
    """What one lexical entry of a word can contribute (see :meth:`Generator.candidates`)."""

    content: frozenset[str]
    question: bool = False  # marks a question: +Q / +wh, and is no copula or auxiliary
    personal: bool = False  # its individual is whoever speaks or is addressed
    idle: bool = False  # every branch is do_nothing or abort: the tree never changes
    shapes: frozenset[Shape] = frozenset()  # what its formulas can put (wildcards)
    particle: frozenset[str] = frozenset()  # its names that only name a particle's event
    #: per way through it that puts a formula: its content names and content shapes
    paths: tuple[tuple[frozenset[str], frozenset[Shape]], ...] = ()


def usable(e: Entry, have: frozenset[str], question: bool, speaker: bool,
            particles: bool = False, allowed: frozenset[Shape] | None = None) -> bool:
    if e.idle or not (question or not e.question) or not (speaker or not e.personal):
        return False
    extra = e.particle if particles else frozenset()
    return any(names - extra <= have and (allowed is None or shapes <= allowed)
               for names, shapes in e.paths)


def _paths(action: Any) -> list[list[Any]]:
    """Every way through an IF/THEN/ELSE that does not abort: its effects in order (an
    empty branch fails, as DyLan's)."""
    if not isinstance(action, IfThenElse):
        return [[action]]
    return _branch(action.then) + _branch(action.else_)


def _branch(effects: Sequence[Any]) -> list[list[Any]]:
    if not effects:
        return []
    paths: list[list[Any]] = [[]]
    for e in effects:
        if isinstance(e, IfThenElse):
            paths = [p + q for p in paths for q in _paths(e)]
        elif isinstance(e, Abort):
            return []
        else:
            paths = [p + [e] for p in paths]
    return paths


def word_vocabulary(parser: Parser) -> tuple[dict[str, tuple[Entry, ...]], list[str],
                                              list[str]]:
    """Per word, per lexical entry: what it can contribute; the words in lexicon order,
    one per group of identical actions; and the same with particles grouped up to their
    own names."""
    g = parser.grammar
    names: dict[tuple[str, int], frozenset[str]] = {}
    by_template: dict[str, list[frozenset[str]]] = {}
    for w, las in g.lexicon.items():
        for i, la in enumerate(las):
            ns = _formula_names(str(la.action))
            names[(w, i)] = ns
            by_template.setdefault(la.name, []).append(ns)
    # structural names: put by many templates (``x``, ``e1``, ``subj``, ``obj``, tense)
    uses = Counter(n for ns in by_template.values() for n in frozenset.union(*ns))
    structural = frozenset(n for n, k in uses.items() if k >= _STRUCTURAL_USES)
    shared = {t: frozenset.intersection(*ns) for t, ns in by_template.items()}
    single = {t for t, ns in by_template.items() if len(set(ns)) == 1}
    vocab: dict[str, tuple[Entry, ...]] = {}
    order: list[str] = []
    particle_order: list[str] = []
    seen_actions: set[tuple[str, ...]] = set()
    seen_particles: dict[tuple[str, ...], int] = {}
    for w, las in g.lexicon.items():
        entries: list[Entry] = []
        for i, la in enumerate(las):
            text = str(la.action)
            drop = structural if la.name in single else shared[la.name]
            personal = bool(_SPEAKER_VALUE.search(text))
            if personal:
                # the individual is whoever speaks / is addressed ("i", "you", imperatives):
                # its literal fallback (``x==i``) is not a name the goal will hold
                drop = drop | frozenset(_INDIVIDUAL.findall(text))
            # what each way through the entry's IF/THEN/ELSE that puts a formula says ("?"
            # builds a copula for "the shape?" on one branch only; the branches that put no
            # formula only mark the tree)
            content = names[(w, i)] - drop
            paths = tuple(dict.fromkeys(
                (frozenset().union(*(_formula_names(str(e)) for e in p
                                     if isinstance(e, TTRPut))) - drop,
                 frozenset(s for e in p if isinstance(e, TTRPut)
                           for s in map(wild, formula_shapes(e.formula))
                           if is_content(s) and "*" not in s))
                for p in _paths(la.action) if any(isinstance(e, TTRPut) for e in p))) \
                or ((content, frozenset()),)
            question = bool(_PUTS_QUESTION.search(text)) and not _PUTS_VERBAL.search(text)
            entries.append(Entry(content, question, personal, _is_idle(text),
                                  action_shapes(la.action), particle_names(la.action),
                                  paths))
        vocab[w] = tuple(entries)
        sig = tuple(CLASS_MARK.sub("class(_)", str(la.action)) + str(la.left_adjust) for la in las)
        if sig not in seen_actions:
            seen_actions.add(sig)
            order.append(w)
        own = frozenset().union(*(e.particle for e in entries))
        psig = tuple(_mask(s, own) for s in sig) if own else sig
        if psig not in seen_particles:
            seen_particles[psig] = len(particle_order)
            particle_order.append(w)
        else:  # the preferred one stands for its group: cheapest, then unambiguous
            i = seen_particles[psig]
            rep = particle_order[i]
            if (word_cost(w, g.lexicon), len(las)) < (word_cost(rep, g.lexicon),
                                                       len(g.lexicon[rep])):
                particle_order[i] = w
    return vocab, order, particle_order


def word_cost(w: str, lex: Any) -> float:
    """The word's own dispreference: ``word:W`` in :data:`PREFERENCES`, and
    ``adjectival_particle`` for a particle with an adjective's entry too."""
    names = {la.name for la in lex.get(w, ())}
    own = PREFERENCES.get(f"word:{w}", 0.0)
    if "adj" in names and any(n.startswith("particle") for n in names):
        own += PREFERENCES["adjectival_particle"]
    return own


def _mask(text: str, names: frozenset[str]) -> str:
    for n in names:
        text = re.sub(rf"\b{re.escape(n)}\b", "_", text)
    return text


_STRUCTURAL_USES = 5
IDENT = re.compile(r"\b[a-z][A-Za-z0-9_]*\b")
#: a word-class mark: a label, never a formula, so "of"/"for"/"with" are one group
CLASS_MARK = re.compile(r"class\([a-z][A-Za-z0-9_]*\)")
_PUTS_QUESTION = re.compile(r"put\(\+(?:Q|wh|wq)\)")
_PUTS_VERBAL = re.compile(r"put\(\+(?:BE|aux)\)")
_KEYWORD = re.compile(r"\b(IF|THEN|ELSE)\b")


def _is_idle(text: str) -> bool:
    """Every action of every branch is ``do_nothing`` or ``abort``."""
    parts = _KEYWORD.split(text)
    for kw, body in zip(parts[1::2], parts[2::2]):
        if kw == "IF":
            continue
        for act in body.split(";"):
            if act.strip() not in ("do_nothing", "abort", ""):
                return False
    return True


def _formula_names(text: str) -> frozenset[str]:
    """Constants put as manifest values in the record types of an action's text
    (``[e1==know : es|...]`` gives ``know``, ``[x==this : e]`` gives ``this``)."""
    out: set[str] = set()
    for m in re.finditer(r"\[[^\[\]]*\]", text):
        for part in m.group(0)[1:-1].split("|"):
            if ":" not in part:
                continue
            lhs = part.rsplit(":", 1)[0]
            if "==" in lhs:
                mm = _NAME.match(lhs.split("==", 1)[1].strip())
                if mm and not _is_var(mm.group(0)):
                    out.add(mm.group(0))
    return frozenset(out)


_SPEAKER_VALUE = re.compile(r"\[[^\[\]]*==[A-Z]\s*:\s*e\b")
_INDIVIDUAL = re.compile(r"\[x==([a-z][A-Za-z0-9_]*)\s*:\s*e\b")


def _is_var(name: str) -> bool:
    return bool(re.fullmatch(r"[A-Z][0-9]*", name)) or name == "head"
