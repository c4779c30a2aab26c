r"""Generation from a goal record type, word by word, with the parser's own grammar.

DS generation is parsing with a goal: a word is a candidate when the parser can take it
from the current state, and a sequence is a solution when what the state after it
establishes (its maximal semantics, or in a dialogue context the record type the context
would then have agreed) is equivalent to the goal: subtype both ways, up to relabelling.
:func:`generate` looks for the shortest such sequence by an A* search over the lexicon,
on a quarter of its budget of parser steps (at least :data:`EXACT_MIN`); if that runs out,
a greedy best-first search goes on with the rest (fewest goal shapes missing, then the
closest semantics, :func:`distance`), which is not shortest-first. The search:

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
  more for long goals: :meth:`Search.run`); when they run out, or the queue
  is empty, :class:`NoSentence` (a :class:`~ds_grammar.errors.GrammarError`) says so: the
  search always terminates.

In a :class:`~ds_grammar.dialogue.context.DialogueContext` the words are judged as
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
ds_grammar.generation.results.NoSentence: no sentence ...
"""
from __future__ import annotations

import os
import re
from collections import OrderedDict
from collections.abc import Callable, Sequence
from typing import Any

import attrs

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import RELEASE, DialogueContext, parser_for
from ds_grammar.engine import labels as EL
from ds_grammar.engine.parser import Parser, ParseState
from ds_grammar.generation.results import Generation, NoSentence, equivalent
from ds_grammar.generation.search import MAX_STATES, Search
from ds_grammar.generation.shapes import (
    QUESTION_MARK,
    QUESTION_SHAPE,
    Shape,
    content_names,
    fingerprint,
    formula_shapes,
    is_content,
    lower_bound,
    provides,
)
from ds_grammar.generation.vocabulary import (
    BREAKS,
    CLASS_MARK,
    CONTENT_TEMPLATES,
    IDENT,
    PREFERENCES,
    usable,
    word_cost,
    word_vocabulary,
)
from ttr.parse import parse as parse_rt
from ttr.types import Type

__all__ = ["CACHE_SIZE", "Generation", "Generator", "NoSentence", "context_judge", "equivalent",
           "generate"]

#: one word's judge: the record type the words up to a state establish, None if rejected
Judge = Callable[[ParseState], Type | None]


class Generator:
    """Generation with one parser; per-word vocabularies and shapes are computed once."""

    def __init__(self, parser: Parser) -> None:
        self.parser = parser
        self._vocab, self._order, self._particle_order = word_vocabulary(parser)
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
                    frozenset(IDENT.findall(str(la.action))))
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

        >>> g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
        >>> g.dispreference("what color is this ?".split(), True)
        0.0
        >>> g.dispreference("this is what color ?".split(), True), g.dispreference(["correct"], False)
        (4.0, 1.0)
        """
        lex = self.parser.grammar.lexicon
        cost = sum(word_cost(w, lex) for w in words)
        if question and words:
            marks = [any(e.question for e in self._vocab.get(w, ())) for w in words]
            if not marks[-1]:
                cost += PREFERENCES["question_end"]  # "is it blue ." for "is it blue ?"
            wh = [i for i, m in enumerate(marks[:-1]) if m]
            if wh and wh[0] != 0:
                cost += PREFERENCES["wh_in_situ"]  # "this is what color ?"
            verb = first_of(words, lex, {"copula", "aux"})
            subject = first_of(words, lex, {"pronoun", "det_deictic", "speaker_pronoun",
                                          "addressee_pronoun"})
            if verb is not None and subject is not None and subject < verb:
                cost += PREFERENCES["uninverted"]  # "what color this is ?"
        det = False
        for w in words:
            names = {la.name for la in lex.get(w, ())}
            if names & BREAKS:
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
            if not any(usable(e, have, question, speaker, particles, allowed)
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

            text = IDENT.sub(sub, CLASS_MARK.sub("class(_)", str(la.action)))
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
                    out |= formula_shapes(lab.formula)
                elif lab == QUESTION_MARK:
                    out.add(QUESTION_SHAPE)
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

        >>> g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
        >>> g.estimate("[x1==this : e|x2==red : e|p4==color(x2) : t|e1==eq : es|"
        ...            "head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")
        3
        """
        g = parse_rt(goal) if isinstance(goal, str) else goal
        st = state if state is not None else self.parser.start()
        gshapes = frozenset(x for x in fingerprint(g) if is_content(x))
        words = self.candidates(g, False, gshapes)
        covers: dict[Shape, int] = {}
        for i, w in enumerate(words):
            for s in gshapes:
                if provides(self._provides[w], s):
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
        gshapes = frozenset(x for x in fingerprint(g) if is_content(x))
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
            mine = frozenset(s for s in gshapes if provides(self._provides[w], s))
            gives.append(mine)
            for s in mine:
                covers[s] = covers.get(s, 0) | (1 << i)
        if judge is None:
            def judge(st: ParseState) -> Type | None:
                if full_sentences and not st.complete:
                    return None
                return self._semantics(st)
        return Search(self, g, gshapes, allowed, state0, words, gives, covers, speaker,
                       limit, MAX_STATES if max_states is None else max_states, lookahead,
                       judge, clauses, max_states is None).run()


def first_of(words: Sequence[str], lex: Any, templates: set[str]) -> int | None:
    """The position of the first word with an entry of one of ``templates``."""
    for i, w in enumerate(words):
        if any(la.name in templates for la in lex.get(w, ())):
            return i
    return None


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
    :class:`ds_grammar.dialogue.context.DialogueContext`, a :class:`ParseState`, or None for a
    fresh start). ``options``: ``max_words``, ``max_states``, ``full_sentences``,
    ``lookahead``. In a dialogue context the goal is the record type the context should
    have agreed after the words (``context.turn(speaker, words).agreed()``); a -CD context
    (``cd=False``) takes full sentences from a fresh clause only. Results are cached
    (:data:`CACHE_SIZE`); a call with a ``judge`` option is not."""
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
