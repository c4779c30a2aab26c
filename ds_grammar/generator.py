r"""Generation from a goal record type, word by word, with the parser's own grammar.

DS generation is parsing with a goal: a word is a candidate when the parser can take it
from the current state, and a sequence is a solution when what the state after it
establishes (its maximal semantics, or in a dialogue context the record type the context
would then have agreed) is equivalent to the goal: subtype both ways, up to relabelling.
:func:`generate` looks for the shortest such sequence by an A* search over the lexicon,
on a quarter of its budget of parser steps (at least :data:`EXACT_MIN`); if that runs out,
a greedy best-first search goes on with the rest (fewest goal shapes missing, then the
closest semantics, :func:`_distance`), which is not shortest-first. The search:

- *cost so far*: the words said; *estimate*: a lower bound on the words still needed.
  A solution costs its words plus its *dispreference* (:meth:`Generator.dispreference`,
  :data:`PREFERENCES`: a question not ending in "?", a wh-word not first, an uninverted
  question, a noun without its determiner, "correct" for "yes"): after the first
  solution the A* goes on for at most :data:`TIE_STEPS` parser steps while the queue may
  hold a cheaper one, so "what is it ?" beats "this is ?" and "a red square" "red
  square"; of two word sequences reaching one parse the cheaper is kept.
  Every word's lexical actions are read once for the field shapes their formulas can put
  on a tree (a field's type with its labels forgotten: ``x==red : e`` is ``(m, e, red)``,
  ``pred==circle(x) : cn`` is ``(a, cn, circle, 1)``, ``+Q`` is ``question``; a
  metavariable value stands for any value). A goal shape the closest reading of a state
  still lacks must be put by a later word that can put it; shapes no single word can put
  together need a word each, so the number of missing shapes whose sets of possible
  providers are pairwise disjoint (greedily chosen, rarest first) is a lower bound
  (*admissible*: it never overestimates, so the first solution popped is a shortest one).
  A goal shape no candidate word can put means there is no sentence: :class:`NoSentence`
  at once;
- *lazy edges, goal-directed order*: a (state, word) edge is queued with the estimate the
  word's own shapes give, and parsed only when it comes first; among equal estimates the
  deeper edge, then the one whose state's semantics is closer to the goal, then the older
  (lexicon order) comes first. A state is judged only when its first reading has every
  goal shape and nothing foreign; the judge's semantics must have the goal's content
  shapes before the (costlier) equivalence test;
- *a context*: there the trees' shapes include the whole context and say little about
  what a new clause ("it is a circle" after "what shape is this?") still needs, so the
  greedy phase also counts what neither the agreed record nor the trees the utterance
  made or changed have, and progress by that measure is no stall;
- *memo by tree*: a parse already reached with as few words is not searched again ("also",
  "uh", "please" add nothing: the same tree), and a step parsed in this call is looked up;
- *vocabulary*: only words with an entry that has a way through its IF/THEN/ELSE whose
  formulas introduce no content name (and no content shape) absent from the goal are tried
  (a colour not in the goal is never said; "not" only for a ``neg`` goal),
  that changes the tree at all ("so", "called" never do), that marks a question ("what",
  "?") only for a goal with a ``question`` predicate, and whose individual is the
  speaker or addressee ("i", "you") only for a goal naming a participant; one word per
  group of words with identical lexical actions up to their word-class mark ("is" for
  "'s", "are"; "of" for "for", "with") and, for the goal, up to the names their template's
  entries differ in that the goal lacks ("did" for "can", "will"), a word whose entries
  begin with another's standing for both ("color" for "colors"). In a dialogue context a
  particle ("yes", "no",
  "ok": an entry whose own name is only the value of an event, which a particle-only
  clause establishes nothing with) is usable whatever the goal, one per group of
  particles with the same actions up to that name;
- *no foreign content*: a state whose readings all say something the goal (or the
  context) does not (a content shape) is pruned, since parsing on never takes content
  back;
- *no self-repair, no wasted clause*: a word is never said twice in a row, and a content
  word (a noun, a value, an adjective, a verb, a name: :data:`CONTENT_TEMPLATES`) at most
  once, counting word forms that say the same ("color", "colors") as one. The grammar
  reads a second value of the same class at the same place as a self-repair that replaces
  the first ("the shape shape is square square" means "the shape is square"), and the
  semantics judged is that of the last clause, so "square of square is shape . the shape
  of this is square" parses to the goal too; a speaker who means the goal says neither;
- *stalls*: a path on which ``MAX_STALL`` + 1 words in a row (in a context, one more:
  "it is a" before "circle" after "i don't know") bring no goal content closer is given
  up ("is colour this square square ...");
- *bounds*: at most ``max_words`` words and ``max_states`` parser steps (a step already
  parsed in this call is looked up, not counted again; by default :data:`MAX_STATES`,
  more for long goals: :meth:`_Search.run`); when they run out, or the queue
  is empty, :class:`NoSentence` (a :class:`~ds_grammar.errors.GrammarError`) says so: the
  search always terminates.

In a :class:`~ds_grammar.context.DialogueContext` the words are judged as
``context.turn(speaker, words)`` would take them: parsed on from the context's state
(-CD: from a fresh clause, and only a turn of full sentences is accepted), the turn
released with ``<rt>``, and the context's ``agreed()`` record type compared with the goal.
:func:`generate` caches its results by (grammar, search order, context state: the words
and speakers of its turns, goal, speaker, options), bounded (:data:`CACHE_SIZE`), so a
study that generates the same move again and again pays once.

Laws (Hypothesis tests of the same names): ``generate_round_trip``: the generated words
parse back to a record type equivalent to the goal, and are no more than the words of the
sentence the goal came from; ``estimate_is_admissible``: after every prefix of a sentence,
:meth:`Generator.estimate` of the sentence's own semantics is at most the number of its
words still to come.

>>> r = generate("[x1==this : e|x2==red : e|p4==color(x2) : t|e1==eq : es|head==e1 : es|"
...              "p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")
>>> r.text
'this is red'
>>> generate("[x1==blorp : e|head==x1 : e]", max_states=300)  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ds_grammar.generator.NoSentence: no sentence ...
"""

from __future__ import annotations

import heapq
import os
import re
from collections import Counter, OrderedDict
from collections.abc import Callable, Sequence
from typing import Any

import attrs

from ds_grammar import labels as EL
from ds_grammar.actions import Abort, IfThenElse, TTRPut
from ds_grammar.errors import GrammarError
from ds_grammar.parser import Parser, ParseState
from ds_grammar.speech_acts import DEFAULT_GRAMMAR
from ttr.parse import parse as parse_rt
from ttr.relabel import alpha_equivalent
from ttr.subtype import is_subtype
from ttr.types import (
    Apply,
    BasicType,
    Const,
    JoinType,
    Lambda,
    MeetType,
    MergeType,
    PType,
    RecordType,
    Singleton,
    Type,
)

__all__ = ["CACHE_SIZE", "Generation", "Generator", "NoSentence", "context_judge", "equivalent",
           "generate"]


class NoSentence(GrammarError):
    """No word sequence of the grammar reaches the goal within the bounds."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.reason = message

    def __str__(self) -> str:
        return self.reason


@attrs.frozen
class Generation:
    """A generated utterance: its words, and the semantics they reach in context."""

    goal: Type
    words: tuple[str, ...]
    semantics: Type
    state: ParseState = attrs.field(eq=False, repr=False)
    steps: int = 0

    @property
    def text(self) -> str:
        return " ".join(self.words)

    def to_json(self) -> dict[str, Any]:
        return {"goal": str(self.goal), "ok": True, "words": list(self.words),
                "text": self.text, "semantics": str(self.semantics)}


def equivalent(a: Type, b: Type) -> bool:
    """Subtype both ways up to relabelling (alpha-equivalence first: it is cheaper)."""
    if alpha_equivalent(a, b):
        return True
    return is_subtype(a, b, relabel=True) and is_subtype(b, a, relabel=True)


# ------------------------------------------------------------------ scoring

Shape = tuple[str, ...]


def _shape(t: Type) -> Shape:
    """A field's type with its labels forgotten: what the heuristic compares."""
    match t:
        case BasicType(name=n):
            return ("b", n)
        case Singleton(base=BasicType(name=b), value=Const(name=v)):
            return ("m", b, v)
        case Singleton(base=BasicType(name=b), value=Apply(functor=f, args=args)):
            return ("a", b, f, str(len(args)))
        case Singleton(base=BasicType(name=b)):
            return ("s", b)
        case PType(pred=p, args=args):
            return ("p", p, str(len(args)))
        case _:
            return ("o", type(t).__name__)


def fingerprint(t: Type) -> Counter[Shape]:
    """The multiset of field shapes of a record type (``head`` left out)."""
    if not isinstance(t, RecordType):
        return Counter({("o", type(t).__name__): 1})
    return Counter(_shape(f.type) for f in t.fields if f.label != "head")


_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def content_names(t: Type) -> frozenset[str]:
    """Constants, predicates and functors of a record type (what words must say)."""
    out: set[str] = set()
    if isinstance(t, RecordType):
        for f in t.fields:
            match f.type:
                case Singleton(value=Const(name=v)):
                    out.add(v)
                case Singleton(value=Apply(functor=fn)):
                    out.add(fn)
                case PType(pred=p):
                    out.add(p)
                case _:
                    pass
    return frozenset(out)


def _content(s: Shape) -> bool:
    """A content shape: a manifest value, an applied functor, a predicate."""
    return s[0] in "map"


def lower_bound(missing: frozenset[Shape], covers: dict[Shape, int]) -> int | None:
    """Words still needed to put ``missing`` (goal shapes) when ``covers[s]`` is the set
    (a bit mask) of candidate words that can put ``s``: the size of a set of missing shapes
    whose provider sets are pairwise disjoint, chosen greedily from the rarest; None when a
    shape has no provider at all.

    >>> lower_bound(frozenset({("m", "e", "red"), ("p", "color", "1"), ("m", "es", "eq")}),
    ...             {("m", "e", "red"): 0b01, ("p", "color", "1"): 0b01, ("m", "es", "eq"): 0b10})
    2
    >>> lower_bound(frozenset({("m", "e", "blorp")}), {}) is None
    True
    """
    masks = []
    for s in missing:
        m = covers.get(s, 0)
        if not m:
            return None
        masks.append(m)
    masks.sort(key=lambda m: (m.bit_count(), m))
    used = n = 0
    for m in masks:
        if not m & used:
            used |= m
            n += 1
    return n


# ------------------------------------------------------------------ the generator

#: one word's judge: the record type the words up to a state establish, None if rejected
Judge = Callable[[ParseState], Type | None]


class Generator:
    """Generation with one parser; per-word vocabularies and shapes are computed once."""

    def __init__(self, parser: Parser) -> None:
        self.parser = parser
        self._vocab, self._order, self._particle_order = _word_vocabulary(parser)
        self._sem: dict[Any, Type] = {}
        self._proxy: dict[Any, frozenset[Shape]] = {}
        self._trees: dict[Any, frozenset[Shape]] = {}
        # content word -> what it says (the names of its entries: "color" and "colors"
        # both say color, attr)
        self._content = {
            w: frozenset().union(*(e.content for e in self._vocab[w]))
            for w, las in parser.grammar.lexicon.items()
            if any(la.name in CONTENT_TEMPLATES or la.name.startswith("v_") for la in las)}
        # per template, the names its entries differ in (its arguments: "red", "color")
        idents: dict[str, list[frozenset[str]]] = {}
        for las in parser.grammar.lexicon.values():
            for la in las:
                idents.setdefault(la.name, []).append(
                    frozenset(_IDENT.findall(str(la.action))))
        self._varying = {t: frozenset.union(*ns) - frozenset.intersection(*ns)
                         for t, ns in idents.items()}
        self._provides = {w: frozenset().union(*(e.shapes for e in es))
                          for w, es in self._vocab.items()}
        #: the events particles put ("yes": (m, es, yes)): a particle-only clause, which
        #: establishes nothing
        self._particle_shapes = frozenset(
            ("m", "es", n) for es in self._vocab.values() for e in es for n in e.particle)

    def _repeats(self, said: tuple[str, ...], w: str) -> bool:
        """``w`` would say again what ``said`` said: the same word twice in a row, or a
        content word whose content a content word of ``said`` has already said."""
        if not said:
            return False
        if w == said[-1]:
            return True
        key = self._content.get(w)
        return bool(key) and any(self._content.get(x) == key for x in said)

    def dispreference(self, words: Sequence[str], question: bool) -> float:
        """How far ``words`` are from the conventional wording, by :data:`PREFERENCES`:
        the tie-break among realisations of one goal with as few words (0: nothing
        dispreferred). Read off the words' lexical entries (their templates and whether
        they mark a question), never their spelling, except the per-word costs.

        >>> g = generator_for(Parser(DEFAULT_GRAMMAR))
        >>> g.dispreference("what color is this ?".split(), True)
        0.0
        >>> g.dispreference("this is what color ?".split(), True), g.dispreference(["correct"], False)
        (4.0, 1.0)
        """
        lex = self.parser.grammar.lexicon
        cost = sum(_word_cost(w, lex) for w in words)
        if question and words:
            marks = [any(e.question for e in self._vocab.get(w, ())) for w in words]
            if not marks[-1]:
                cost += PREFERENCES["question_end"]  # "is it blue ." for "is it blue ?"
            wh = [i for i, m in enumerate(marks[:-1]) if m]
            if wh and wh[0] != 0:
                cost += PREFERENCES["wh_in_situ"]  # "this is what color ?"
            verb = _first(words, lex, {"copula", "aux"})
            subject = _first(words, lex, {"pronoun", "det_deictic", "speaker_pronoun",
                                          "addressee_pronoun"})
            if verb is not None and subject is not None and subject < verb:
                cost += PREFERENCES["uninverted"]  # "what color this is ?"
        det = False
        for w in words:
            names = {la.name for la in lex.get(w, ())}
            if names & _BREAKS:
                det = False
            if any(n.startswith("det") or n == "wh_det" for n in names):
                det = True
            elif "noun" in names and "noun_bare" not in names and not det:
                # "red square" for "a red square" (the grammar's bare nouns, "shape", not)
                cost += PREFERENCES["bare_noun"]
            elif "noun" in names:
                det = False
        return cost

    def candidates(self, goal: Type, particles: bool = False,
                   allowed: frozenset[Shape] | None = None) -> list[str]:
        """The words worth trying for ``goal``, in lexicon order, one per group of words
        with the same lexical actions ("is" for "'s", "are", "'re"): some entry of the
        word (a) changes the tree (entries whose every branch is ``do_nothing`` or
        ``abort``, "so", "called", "job", are left out), (b) says nothing the goal does
        not contain (its content names: the names it puts into formulas beyond those
        every entry of its template shares, or, for a template with one set of names,
        beyond the structural names many templates use: ``x``, ``e1``, ``subj``, ...),
        (c) marks a question (``+Q``, ``+wh``: "what", "?") only when the goal has a
        ``question`` predicate, and (d) when its individual is whoever speaks or is
        addressed ("i", "you"), only when the goal names a participant. With
        ``particles`` (generation in a dialogue context) a particle's own name does not
        count in (b), and one particle per group with the same actions up to that name
        is tried ("yes" for "yep", "ok"). (b) is checked per way through the entry's
        IF/THEN/ELSE that puts a formula, and with ``allowed`` (content shapes) so are the
        shapes it puts ("no" as a rejection puts ``neg``)."""
        have = content_names(goal)
        question = "question" in have
        speaker = bool(have & frozenset(self.parser.participants))
        order = self._particle_order if particles else self._order
        out: list[str] = []
        kept: list[tuple[str, ...]] = []
        for w in order:
            if not any(_usable(e, have, question, speaker, particles, allowed)
                       for e in self._vocab[w]):
                continue
            # the words of one template that differ only in names the goal does not have
            # ("did", "can", "will" for a present goal; "who" and "what") say the same for
            # it: the first one stands for the others, and so does a word whose entries
            # begin with another's ("color" for "colors")
            sig = self._masked(w, have)
            if any(k[:len(sig)] == sig for k in kept):
                continue
            kept.append(sig)
            out.append(w)
        return out

    def _masked(self, w: str, have: frozenset[str]) -> tuple[str, ...]:
        out = []
        for la in self.parser.grammar.lexicon[w]:
            names = self._varying.get(la.name, frozenset()) - have

            def sub(m: re.Match[str], names: frozenset[str] = names) -> str:
                return "_" if m.group(0) in names else m.group(0)

            text = _IDENT.sub(sub, _CLASS.sub("class(_)", str(la.action)))
            out.append(f"{la.name}:{la.left_adjust}:{text}")
        return tuple(out)

    def _semantics(self, state: ParseState) -> Type:
        key = state.first
        s = self._sem.get(key)
        if s is None:
            s = state.semantics()
            if len(self._sem) > 100000:
                self._sem.clear()
            self._sem[key] = s
        return s

    def _shapes(self, state: ParseState, i: int = 0,
                clauses: bool = True) -> frozenset[Shape] | None:
        """Field shapes of every formula on the ``i``-th parse's tree and (with
        ``clauses``) on the trees of its earlier clauses (cheap: no reduction), plus
        ``question`` when a node is marked ``+Q``; None if there is no ``i``-th parse."""
        h = state.level.get(i)
        if h is None:
            return None
        if not clauses:
            return self._tree_shapes(h.tree)
        hit = self._proxy.get(h)
        if hit is not None:
            return hit
        res = self._tree_shapes(h.tree)
        for t in h.context:
            res |= self._tree_shapes(t)
        if len(self._proxy) > 100000:
            self._proxy.clear()
        self._proxy[h] = res
        return res

    def _tree_shapes(self, tree: Any) -> frozenset[Shape]:
        hit = self._trees.get(tree)
        if hit is not None:
            return hit
        out: set[Shape] = set()
        for _, node in tree.nodes:
            for lab in node.labels:
                if isinstance(lab, EL.Fo):
                    out |= _formula_shapes(lab.formula)
                elif lab == _Q:
                    out.add(_QUESTION)
        res = frozenset(out)
        if len(self._trees) > 100000:
            self._trees.clear()
        self._trees[tree] = res
        return res

    def estimate(self, goal: Type | str, state: ParseState | None = None,
                 lookahead: int = 3) -> int | None:
        """The lower bound the search uses: words still needed from ``state`` (default: a
        fresh one) to reach ``goal``, by the shapes the closest of the first ``lookahead``
        readings lacks (the next words may settle on another reading) and the words
        of the vocabulary that can put them (see the module docstring); None when a
        missing shape has no word to put it.

        >>> g = generator_for(Parser(DEFAULT_GRAMMAR))
        >>> g.estimate("[x1==this : e|x2==red : e|p4==color(x2) : t|e1==eq : es|"
        ...            "head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")
        3
        """
        g = parse_rt(goal) if isinstance(goal, str) else goal
        st = state if state is not None else self.parser.start()
        gshapes = frozenset(x for x in fingerprint(g) if _content(x))
        words = self.candidates(g, False, gshapes)
        covers: dict[Shape, int] = {}
        for i, w in enumerate(words):
            for s in gshapes:
                if _provides(self._provides[w], s):
                    covers[s] = covers.get(s, 0) | (1 << i)
        best: int | None = None
        for i in range(lookahead):  # as the search: the closest of the first readings
            have = self._shapes(st, i, False)
            if have is None:
                break
            h = lower_bound(gshapes - have, covers)
            if h is not None and (best is None or h < best):
                best = h
        return best

    def generate(self, goal: Type | str, start: ParseState | None = None, speaker: str = "usr",
                 max_words: int | None = None, max_states: int | None = None,
                 full_sentences: bool = False, lookahead: int = 3,
                 judge: Judge | None = None, particles: bool = False,
                 clauses: bool | None = None) -> Generation:
        """The shortest words whose semantics from ``start`` (default: a fresh state) is
        equivalent to ``goal``; raises :class:`NoSentence` when none is found within the
        bounds. With ``full_sentences`` the final tree must also be complete (the -CD
        condition). ``judge(state)`` gives the record type compared with the goal, or
        None for words that may not stand as a turn (default: the state's maximal
        semantics; a dialogue context passes what it would establish); ``particles``
        lets particles into the vocabulary (see :meth:`candidates`). ``clauses``: does the
        content of earlier clauses count (default: only with a ``judge``; a state's own
        semantics is that of its last clause)."""
        g = parse_rt(goal) if isinstance(goal, str) else goal
        state0 = start if start is not None else self.parser.start()
        # content shapes only: a bare ``x : e`` / ``e : es`` is structure the maximal
        # semantics adds for empty nodes, never found in a node's formula
        gshapes = frozenset(x for x in fingerprint(g) if _content(x))
        limit = max_words if max_words is not None else max(4, 2 + len(gshapes))
        # the context's own content may be said again; a particle's event establishes
        # nothing
        if clauses is None:
            clauses = judge is not None
        allowed = gshapes | (self._shapes(state0, 0, clauses) or frozenset())
        if particles:
            allowed |= self._particle_shapes
        words = self.candidates(g, particles, allowed)
        covers: dict[Shape, int] = {}
        gives: list[frozenset[Shape]] = []  # the goal shapes each candidate can put
        for i, w in enumerate(words):
            mine = frozenset(s for s in gshapes if _provides(self._provides[w], s))
            gives.append(mine)
            for s in mine:
                covers[s] = covers.get(s, 0) | (1 << i)
        if judge is None:
            def judge(st: ParseState) -> Type | None:
                if full_sentences and not st.complete:
                    return None
                return self._semantics(st)
        return _Search(self, g, gshapes, allowed, state0, words, gives, covers, speaker,
                       limit, MAX_STATES if max_states is None else max_states, lookahead,
                       judge, clauses, max_states is None).run()


@attrs.define
class _Node:
    state: ParseState
    said: tuple[str, ...]
    h: int
    missing: frozenset[Shape]  # of the closest clean reading
    lag: int
    distance: int  # of its semantics to the goal's, when judged (else _FAR + missing)
    news: frozenset[Shape] = frozenset()  # goal shapes neither agreed nor on its new trees


class _Search:
    """One A* search (see the module docstring)."""

    def __init__(self, gen: Generator, goal: Type, gshapes: frozenset[Shape],
                 allowed: frozenset[Shape], state0: ParseState, words: Sequence[str],
                 gives: Sequence[frozenset[Shape]], covers: dict[Shape, int], speaker: str,
                 limit: int, max_states: int, lookahead: int, judge: Judge,
                 clauses: bool = True, extend: bool = False) -> None:
        self.gen, self.goal, self.gshapes, self.allowed = gen, goal, gshapes, allowed
        self.state0, self.words, self.gives, self.covers = state0, words, gives, covers
        self.speaker, self.limit, self.max_states = speaker, limit, max_states
        self.lookahead, self.judge = lookahead, judge
        self.clauses, self.extend = clauses, extend
        # in a dialogue context the trees' shapes include the whole context, which says
        # little about what a new clause still needs: the greedy phase counts the shapes
        # already agreed and those of the trees this utterance made
        self.trees0 = frozenset((*state0.first.context, state0.first.tree)) if clauses \
            else frozenset()
        agreed0 = judge(state0) if clauses else None
        self.agreed0 = frozenset(fingerprint(agreed0)) if agreed0 is not None else frozenset()
        self._lb: dict[frozenset[Shape], int | None] = {}
        self.question = "question" in content_names(goal)
        # in a context the subject and copula of a new clause ("it is a circle") are
        # already on the context's trees: one more word may bring nothing new
        self.stall = MAX_STALL + 1 if clauses else MAX_STALL

    def lb(self, missing: frozenset[Shape]) -> int | None:
        r = self._lb.get(missing, -1)
        if r == -1:
            r = self._lb[missing] = lower_bound(missing, self.covers)
        return r

    def _lb_news(self, news: frozenset[Shape]) -> int:
        m = self.lb(news)
        return len(news) if m is None else m

    def score(self, st: ParseState) -> tuple[frozenset[Shape] | None, int | None,
                                             frozenset[Shape], frozenset[Shape]]:
        """(the goal shapes the first parse lacks, None if it says something the goal
        does not; the estimate of the closest clean one
        of the first ``lookahead`` parses, None if none is clean; what that one lacks).
        The reading reported first is not always the one the next words settle on
        ("this" as a determiner or a pronoun)."""
        first: frozenset[Shape] | None = None
        best: int | None = None
        best_missing: frozenset[Shape] = frozenset()
        best_i = 0
        for i in range(self.lookahead):
            have = self.gen._shapes(st, i, self.clauses)
            if have is None:
                break
            missing = self.gshapes - have
            if any(_content(x) for x in have - self.allowed):
                continue  # says something the goal does not: no way back by parsing on
            if i == 0:
                first = missing
            h = self.lb(missing)
            if h is not None and (best is None or h < best):
                best, best_missing, best_i = h, missing, i
            if i == 0:
                break  # the reported reading is clean: no need to look further
        if best is None or not self.clauses:
            return first, best, best_missing, best_missing
        hyp = st.level.get(best_i)
        assert hyp is not None
        have = self.agreed0
        for t in (*hyp.context, hyp.tree):
            if t not in self.trees0:
                have = have | self.gen._tree_shapes(t)
        return first, best, best_missing, self.gshapes - have

    def run(self) -> Generation:
        """A* (shortest first); in a dialogue context on a quarter of the budget, and if
        that runs out, a greedy best-first search on the rest (fewest goal shapes missing
        by the context-aware measure, then closest semantics: "it is a circle" after a
        question, whose context has nearly every shape, at the price of the shortest
        guarantee). The default budget (``max_states`` None) is :data:`MAX_STATES`, times
        :data:`LONG_FACTOR` for a goal of at least :data:`LONG_GOAL` words by the lower
        bound, outside a context."""
        g = self.goal
        _, h0, missing0, news0 = self.score(self.state0)
        if h0 is None:
            lacking = sorted(s for s in self.gshapes if s not in self.covers)
            raise NoSentence(f"no sentence has the semantics {g}: no word of the "
                             f"vocabulary can put {lacking or 'its content'}")
        self.root = _Node(self.state0, (), h0, missing0, 0, _FAR, news0)
        self.memo: dict[Any, ParseState] = {}
        self.judged: dict[Any, int] = {}  # first parse -> semantic distance to the goal
        self.steps = 0
        budget = self.max_states
        if self.extend and not self.clauses and h0 >= LONG_GOAL:
            budget *= LONG_FACTOR  # a long sentence: the space grows with its length
        # without a context the A* has it all (what it misses, the greedy search did not
        # find either); in a context the A* has a quarter, the greedy search the rest
        exact = min(budget, max(EXACT_MIN, budget // 4)) if self.clauses else budget
        found = self._phase(False, exact)
        if found is None and self.steps >= exact and exact < budget:
            found = self._phase(True, budget)
        if found is None and self.steps >= budget:
            raise NoSentence(f"no sentence for {g} found within {budget} parser steps "
                             f"({self.limit} words at most)")
        if found is None:
            raise NoSentence(f"no sentence of at most {self.limit} words has the semantics "
                             f"{g} ({self.steps} parser steps)")
        return found

    def _prefer(self, key: Any, said: tuple[str, ...], state: ParseState, nodes: list[_Node],
                node_at: dict[Any, int], found: list[tuple[float, int, Generation]],
                sol_at: dict[Any, int]) -> None:
        """``said`` reaches the parse ``key`` again: a solution keeps the cheaper words
        (words plus dispreference: "a red square" for "red square"), another node the
        less dispreferred of as many words (its descendants then say them too)."""
        d = self.gen.dispreference
        if key in sol_at:
            cost, order, r = found[sol_at[key]]
            c = d(said, self.question)
            if (len(said) + c, c) < (len(r.words) + cost, cost):
                found[sol_at[key]] = (c, order, attrs.evolve(r, words=said, state=state))
        elif key in node_at:
            n = nodes[node_at[key]]
            if d(said, self.question) < d(n.said, self.question):
                n.said = said

    def _phase(self, greedy: bool, budget: int) -> Generation | None:
        """One search until a solution (returned), an empty queue or ``budget`` parser
        steps (None)."""
        g, words = self.goal, self.words
        nodes = [self.root]
        best_depth: dict[Any, int] = {self.state0.first: 0}
        heap: list[tuple[int, ...]] = []
        seq = 0

        def push(ni: int) -> None:
            nonlocal seq
            node = nodes[ni]
            depth = len(node.said)
            if depth >= self.limit or node.lag > self.stall:
                return
            for wi, w in enumerate(words):
                if self.gen._repeats(node.said, w):
                    continue  # no self-repair, no wasted clause: see the module doc
                h = self.lb(node.missing - self.gives[wi])
                if h is None or depth + 1 + h > self.limit:
                    continue
                seq += 1
                if greedy:
                    m = self.lb(node.news - self.gives[wi])
                    heapq.heappush(heap, (h if m is None else max(h, m), node.distance,
                                          depth + 1, seq, ni, wi))
                else:  # A*: words said + words still needed, then the closer
                    heapq.heappush(heap, (depth + 1 + h, h, node.distance, seq, ni, wi))

        # A*: the first solution is a shortest one; a solution costs its words plus its
        # dispreference (:meth:`Generator.dispreference`), so the search goes on (within
        # TIE_STEPS more parser steps) while the queue may still hold a cheaper one
        # ("what is this ?" for "this is ?"), and the cheapest found is returned
        found: list[tuple[float, int, Generation]] = []
        node_at: dict[Any, int] = {}  # parse -> the node that reached it
        sol_at: dict[Any, int] = {}  # parse -> its solution in ``found``
        tie_budget = budget

        def total(f: tuple[float, int, Generation]) -> tuple[float, float, int]:
            return (len(f[2].words) + f[0], f[0], f[1])

        def best() -> Generation | None:
            return min(found, key=total)[2] if found else None

        push(0)
        while heap:
            if found and (heap[0][0] > min(total(f) for f in found)[0]
                          or self.steps >= tie_budget):
                return best()
            *_, ni, wi = heapq.heappop(heap)
            parent, w = nodes[ni], words[wi]
            mk = (parent.state.level, w)
            nxt = self.memo.get(mk)
            if nxt is None:
                if self.steps >= (tie_budget if found else budget):
                    return best()
                self.steps += 1
                nxt = self.memo[mk] = parent.state.advance(w, self.speaker, unknown="fail")
            if not nxt.last_ok:
                continue
            depth = len(parent.said) + 1
            key = nxt.first
            if best_depth.get(key, depth + 1) <= depth:
                # this parse was reached already with as few words: by the words the
                # preference table ranks first ("what color is this" for "what color this is")
                if not greedy and (best_depth[key] == depth or key in sol_at):
                    self._prefer(key, parent.said + (w,), nxt, nodes, node_at, found, sol_at)
                continue
            best_depth[key] = depth
            first, h, missing, news = self.score(nxt)
            said = parent.said + (w,)
            distance = _FAR + len(missing)
            # a candidate: the first parse has all the goal's content and nothing else
            if first is not None and not first:
                distance = self.judged.get(key, -1)
                if distance < 0:
                    sem = self.judge(nxt)
                    if sem is not None and _same_content(sem, self.gshapes) and equivalent(sem, g):
                        result = Generation(g, said, sem, nxt, self.steps)
                        if greedy:
                            return result
                        cost = self.gen.dispreference(said, self.question)
                        if cost == 0 and not found:
                            return result
                        if not found:
                            tie_budget = self.steps + TIE_STEPS
                        sol_at[key] = len(found)
                        found.append((cost, len(found), result))
                        distance = self.judged[key] = 0
                        if cost == 0:
                            continue
                        # dispreferred: a word more may mend it ("?" after "what about
                        # shape"), so it is searched on
                    distance = self.judged[key] = _FAR if sem is None else _distance(sem, g)
            if h is None:
                continue
            # no goal content came closer ("do" in "i do not know", "the" before its noun)
            # (or, in a context, the new clause none closer to what is to be agreed)
            closer = h < parent.h or self._lb_news(news) < self._lb_news(parent.news)
            lag = 0 if closer else parent.lag + 1
            nodes.append(_Node(nxt, said, h, missing, lag, distance, news))
            node_at[key] = len(nodes) - 1
            push(len(nodes) - 1)
        return best()


def _first(words: Sequence[str], lex: Any, templates: set[str]) -> int | None:
    """The position of the first word with an entry of one of ``templates``."""
    for i, w in enumerate(words):
        if any(la.name in templates for la in lex.get(w, ())):
            return i
    return None


def _distance(sem: Type, goal: Type) -> int:
    """How far a record type is from the goal: the fields (shapes, labels forgotten) one
    has and the other lacks."""
    a, b = fingerprint(sem), fingerprint(goal)
    return sum(((a - b) + (b - a)).values())


_FAR = 1000
#: what a realisation costs beyond its words (A* ranks solutions by words plus these), by
#: construction (and per word, ``word:W``): a question that does not end with a word marking it, a wh-word that is
#: not first, a noun with no determiner before it, "correct" as a bare "yes"
PREFERENCES: dict[str, float] = {"question_end": 2.0, "wh_in_situ": 2.0, "uninverted": 2.0,
                                 "bare_noun": 1.5, "adjectival_particle": 1.0}
#: templates after which a new phrase starts (a determiner seen before them does not count)
_BREAKS = frozenset({"comma", "stop", "question", "release_turn", "particle_no",
                     "particle_yes"})
#: parser steps the A* may spend after its first solution looking for an equally short one
#: that is less dispreferred
TIE_STEPS = 600
#: parser steps of the A* phase in a context: a quarter of the budget, at least this
EXACT_MIN = 2000
#: the default budget of parser steps
MAX_STATES = 8000
#: a goal whose lower bound is at least this many words gets LONG_FACTOR times the default
#: budget (outside a context): "do you know the colour of this object?"
LONG_GOAL = 4
LONG_FACTOR = 4


def _same_content(sem: Type, gshapes: frozenset[Shape]) -> bool:
    """A necessary condition of equivalence, cheap: the same content shapes."""
    if not isinstance(sem, RecordType):
        return True
    return frozenset(s for s in fingerprint(sem) if _content(s)) == gshapes


_Q = EL.Feature("+Q")
_QUESTION: Shape = ("p", "question", "1")
#: templates of content words, said at most once in a generated sentence (and ``v_*``)
CONTENT_TEMPLATES = frozenset({"noun", "noun_bare", "concept", "attr_adj", "adj", "name"})
#: words in a row that bring no goal content before a search path is given up
MAX_STALL = 2


def _formula_shapes(t: Any) -> frozenset[Shape]:
    hit = _SHAPES.get(t)
    if hit is not None:
        return hit
    out: set[Shape] = set()
    _walk_shapes(t, out)
    res = frozenset(out)
    if len(_SHAPES) > 200000:
        _SHAPES.clear()
    _SHAPES[t] = res
    return res


_SHAPES: dict[Any, frozenset[Shape]] = {}


def _walk_shapes(t: Any, out: set[Shape]) -> None:
    if isinstance(t, RecordType):
        for f in t.fields:
            if f.label != "head":
                out.add(_shape(f.type))
            if isinstance(f.type, RecordType):
                _walk_shapes(f.type, out)
        return
    if attrs.has(type(t)):
        for a in attrs.fields(type(t)):
            v = getattr(t, a.name)
            if attrs.has(type(v)):
                _walk_shapes(v, out)
            elif isinstance(v, tuple):
                for x in v:
                    if attrs.has(type(x)):
                        _walk_shapes(x, out)


_VAR = re.compile(r"[A-Z][0-9]*")


def _wild(s: Shape) -> Shape:
    """A shape with a metavariable value as the wildcard ``*`` (any value)."""
    match s:
        case ("m", b, v) if _VAR.fullmatch(v):
            return ("m", b, "*")
        case ("a", b, f, n) if _VAR.fullmatch(f):
            return ("a", b, "*", n)
        case ("p", p, n) if _VAR.fullmatch(p):
            return ("p", "*", n)
        case _:
            return s


def _provides(shapes: frozenset[Shape], s: Shape) -> bool:
    """Can a word whose formulas have ``shapes`` (wildcards included) put ``s``?"""
    if s in shapes:
        return True
    match s:
        case ("m", b, _):
            return ("m", b, "*") in shapes
        case ("a", b, _, n):
            return ("a", b, "*", n) in shapes
        case ("p", _, n):
            return ("p", "*", n) in shapes
        case _:
            return False


def _action_shapes(action: Any) -> frozenset[Shape]:
    """Every shape a formula of a lexical action can put (``question`` for ``+Q``),
    metavariable values as wildcards: a generous reading, so the estimate stays a lower
    bound."""
    out: set[Shape] = set()

    def walk(x: Any) -> None:
        if isinstance(x, (RecordType, Lambda, MergeType, MeetType, JoinType)):
            out.update(_wild(s) for s in _formula_shapes(x))
        elif x == _Q:
            out.add(_QUESTION)
        elif isinstance(x, (tuple, list)):
            for y in x:
                walk(y)
        elif attrs.has(type(x)):
            for a in attrs.fields(type(x)):
                walk(getattr(x, a.name))

    walk(action)
    return frozenset(out)


def _particle_names(action: Any) -> frozenset[str]:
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
class _Entry:
    """What one lexical entry of a word can contribute (see :meth:`Generator.candidates`)."""

    content: frozenset[str]
    question: bool = False  # marks a question: +Q / +wh, and is no copula or auxiliary
    personal: bool = False  # its individual is whoever speaks or is addressed
    idle: bool = False  # every branch is do_nothing or abort: the tree never changes
    shapes: frozenset[Shape] = frozenset()  # what its formulas can put (wildcards)
    particle: frozenset[str] = frozenset()  # its names that only name a particle's event
    #: per way through it that puts a formula: its content names and content shapes
    paths: tuple[tuple[frozenset[str], frozenset[Shape]], ...] = ()


def _usable(e: _Entry, have: frozenset[str], question: bool, speaker: bool,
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


def _word_vocabulary(parser: Parser) -> tuple[dict[str, tuple[_Entry, ...]], list[str],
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
    vocab: dict[str, tuple[_Entry, ...]] = {}
    order: list[str] = []
    particle_order: list[str] = []
    seen_actions: set[tuple[str, ...]] = set()
    seen_particles: dict[tuple[str, ...], int] = {}
    for w, las in g.lexicon.items():
        entries: list[_Entry] = []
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
                           for s in map(_wild, _formula_shapes(e.formula))
                           if _content(s) and "*" not in s))
                for p in _paths(la.action) if any(isinstance(e, TTRPut) for e in p))) \
                or ((content, frozenset()),)
            question = bool(_PUTS_QUESTION.search(text)) and not _PUTS_VERBAL.search(text)
            entries.append(_Entry(content, question, personal, _is_idle(text),
                                  _action_shapes(la.action), _particle_names(la.action),
                                  paths))
        vocab[w] = tuple(entries)
        sig = tuple(_CLASS.sub("class(_)", str(la.action)) + str(la.left_adjust) for la in las)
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
            if (_word_cost(w, g.lexicon), len(las)) < (_word_cost(rep, g.lexicon),
                                                       len(g.lexicon[rep])):
                particle_order[i] = w
    return vocab, order, particle_order


def _word_cost(w: str, lex: Any) -> float:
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
_IDENT = re.compile(r"\b[a-z][A-Za-z0-9_]*\b")
#: a word-class mark: a label, never a formula, so "of"/"for"/"with" are one group
_CLASS = re.compile(r"class\([a-z][A-Za-z0-9_]*\)")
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


_GENERATORS: dict[int, Generator] = {}


def generator_for(parser: Parser) -> Generator:
    g = _GENERATORS.get(id(parser))
    if g is None or g.parser is not parser:
        g = _GENERATORS[id(parser)] = Generator(parser)
    return g


# ------------------------------------------------------------------ in context, cached

#: results (and NoSentence reasons) :func:`generate` keeps, least recently used dropped
CACHE_SIZE = 4096
_RESULTS: OrderedDict[Any, Generation | str] = OrderedDict()


def context_judge(context: Any, speaker: str) -> Judge:
    """What ``context.turn(speaker, words)`` would have agreed after the words of a state
    (None when the turn would not be accepted: -CD and not full sentences)."""
    from ds_grammar.context import RELEASE

    release = context.release_turns and RELEASE in context.parser.grammar.lexicon

    def judge(st: ParseState) -> Type | None:
        state = st
        if release:
            r = st.advance(RELEASE, speaker, unknown="fail")
            if r.last_ok:
                state = attrs.evolve(r, words=st.words)
        after = attrs.evolve(context, state=state)
        if not context.cd and not after._full_sentences(state):
            return None
        agreed: Type = after.agreed()
        return agreed

    return judge


def _context_key(context: Any) -> Any:
    """A context's parse state by value: its grammar and search order, the condition,
    and (+CD) the words and speakers of its accepted turns, checked by the first parse."""
    p = context.parser
    base = (id(p), p.order, context.cd, context.release_turns)
    if not context.cd:
        return base  # -CD generates from a fresh clause: the turns before do not matter
    turns = tuple((t.speaker, t.tokens) for t in context.turns if t.accepted)
    return (*base, turns, context.state.first)


def _cached(key: Any, make: Callable[[], Generation]) -> Generation:
    hit = _RESULTS.get(key)
    if hit is not None:
        _RESULTS.move_to_end(key)
        if isinstance(hit, str):
            raise NoSentence(hit)
        return hit
    try:
        r: Generation | str = make()
    except NoSentence as e:
        r = e.reason
    _RESULTS[key] = r
    while len(_RESULTS) > CACHE_SIZE:
        _RESULTS.popitem(last=False)
    if isinstance(r, str):
        raise NoSentence(r)
    return r


def generate(goal: Type | str, context: Any = None, grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR,
             speaker: str | None = None, **options: Any) -> Generation:
    """Generate ``goal`` (a record type or its DyLan notation) in ``context`` (a
    :class:`ds_grammar.context.DialogueContext`, a :class:`ParseState`, or None for a
    fresh start). ``options``: ``max_words``, ``max_states``, ``full_sentences``,
    ``lookahead``. In a dialogue context the goal is the record type the context should
    have agreed after the words (``context.turn(speaker, words).agreed()``); a -CD context
    (``cd=False``) takes full sentences from a fresh clause only. Results are cached
    (:data:`CACHE_SIZE`); a call with a ``judge`` option is not."""
    from ds_grammar.context import DialogueContext, parser_for

    g = parse_rt(goal) if isinstance(goal, str) else goal
    cacheable = "judge" not in options
    opts = tuple(sorted(options.items())) if cacheable else ()
    if isinstance(context, DialogueContext):
        gen = generator_for(context.parser)
        who = speaker or context.participants[-1]
        start = context.state if context.cd else context.parser.start()
        options.setdefault("judge", context_judge(context, who))
        options.setdefault("particles", True)

        def make() -> Generation:
            return gen.generate(g, start, who, **options)

        if not cacheable:
            return make()
        return _cached(("dialogue", _context_key(context), g, who, opts), make)
    if isinstance(context, ParseState):
        gen = generator_for(context.parser)
        who = speaker or "usr"
        if not cacheable:
            return gen.generate(g, context, who, **options)
        return _cached(("state", id(gen), context.words, context.prev_speaker, context.first,
                        g, who, opts),
                       lambda: gen.generate(g, context, who, **options))
    p = parser_for(grammar, ("usr", "sys"))
    gen = generator_for(p)
    who = speaker or "usr"
    if not cacheable:
        return gen.generate(g, None, who, **options)
    return _cached(("fresh", id(gen), g, who, opts), lambda: gen.generate(g, None, who, **options))
