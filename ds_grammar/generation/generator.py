r"""Generation from a goal record type, word by word, with the parser's own grammar.

DS generation is parsing with a goal: a word is a candidate when the parser can take it
from the current state, and a sequence is a solution when what the state after it
establishes (its maximal semantics, or in a dialogue context the record type the context
would then have agreed) is equivalent to the goal: subtype both ways, up to relabelling.
:func:`generate` looks for the cheapest such sequence by an A* search over the lexicon
(:mod:`ds_grammar.generation.search`), where a sequence costs its words plus its
improbability under the grammar folder's wording preferences
(:mod:`ds_grammar.generation.wording`, estimated from the folder's example utterances,
:mod:`ds_grammar.grammar.corpus`, or from any file of them): of the realisations of one
goal the shortest and most natural wins ("this is a red square", not "this is red
square"; "what color is this ?", not "this is what color ?"). In a dialogue context the
A* has a quarter of the budget of parser steps (at least ``EXACT_MIN``); if that runs
out, a greedy best-first search goes on with the rest (fewest goal shapes missing, then
the closest semantics), which is not cheapest-first. The search:

- *cost so far*: the words said and their surprisal; *estimate*: a lower bound on the
  words still needed. Every word's lexical actions are read once, off their syntax trees
  (:mod:`ds_grammar.generation.reading`), for the field shapes their formulas can put on a
  tree (a field's type with its labels forgotten: ``x==red : e`` is ``(m, e, red)``,
  ``pred==circle(x) : cn`` is ``(a, cn, circle, 1)``, ``+Q`` is ``question``; a
  metavariable value stands for any value). A goal shape the closest reading of a state
  still lacks must be put by a later word that can put it; shapes no single word can put
  together need a word each, so the number of missing shapes whose sets of possible
  providers are pairwise disjoint (greedily chosen, rarest first) is a lower bound
  (*admissible*: it never overestimates, and every word costs at least one, so the first
  solution the queue cannot undercut is a cheapest one). A goal shape no candidate word
  can put means there is no sentence: :class:`NoSentence` at once;
- *lazy edges, goal-directed order*: a (state, word) edge is queued with its cost and
  the estimate the word's own shapes give, and parsed only when it comes first; among
  equal keys the edge whose state's semantics is closer to the goal, then the older
  (lexicon order) comes first. A state is judged only when its first reading has every
  goal shape and nothing foreign; the judge's semantics must have the goal's content
  shapes before the (costlier) equivalence test;
- *a context*: there the trees' shapes include the whole context and say little about
  what a new clause ("it is a circle" after "what shape is this?") still needs, so the
  greedy phase also counts what neither the agreed record nor the trees the utterance
  made or changed have, and progress by that measure is no stall;
- *memo by tree*: a parse already reached as cheaply is not searched again ("also",
  "uh", "please" add nothing: the same tree), and a step parsed in this call is looked up;
- *vocabulary*: only words with an entry that has a way through its IF/THEN/ELSE whose
  formulas introduce no content name and no content shape absent from the goal (a colour
  not in the goal is never said; "not" only for a ``neg`` goal; a word marking a question
  with ``+Q`` only for a question), that changes the tree at all ("so", "called" never
  do), and whose individual is the speaker or addressee ("i", "you") only for a goal
  naming a participant; one word per group of words whose lexical actions are the same
  up to labels no condition of the grammar reads ("is" for "'s") and, for the goal, up
  to the names their template's entries differ in that the goal lacks ("did" for "can",
  "will"), a word whose entries begin with another's
  standing for both ("color" for "colors"); of a group, the word the wording prefers.
  In a dialogue context a particle ("yes", "no", "ok": an entry whose own name is only
  the value of an event, which a particle-only clause establishes nothing with) is
  usable whatever the goal, one per group of particles with the same actions up to that
  name;
- *no foreign content*: a state whose readings all say something the goal (or the
  context) does not (a content shape) is pruned, since parsing on never takes content
  back;
- *no self-repair, no wasted clause*: a word is never said twice in a row, and words
  that put the same content names ("color", "colors") are said at most as often as the
  goal has the commonest of them: "the" twice for two definite noun phrases, "square"
  once ("the shape shape is square square" means "the shape is square" in a grammar that
  reads a second value of a class as a self-repair);
- *stalls*: a path on which ``MAX_STALL`` + 1 words in a row (in a context, one more:
  "it is a" before "circle" after "i don't know") bring no goal content closer is given
  up ("is colour this square square ...");
- *bounds*: at most ``max_words`` words and ``max_states`` parser steps (a step already
  parsed in this call is looked up, not counted again; by default ``MAX_STATES``, more
  for long goals: :meth:`~ds_grammar.generation.search.Search.run`); when they run out,
  or the queue is empty, :class:`NoSentence` (a :class:`~ds_grammar.errors.GrammarError`)
  says so: the search always terminates.

In a :class:`~ds_grammar.dialogue.context.DialogueContext` the words are judged as
``context.turn(speaker, words)`` would take them: parsed on from the context's state
(-CD: from a fresh clause, and only a turn of full sentences is accepted), the turn
released with ``<rt>``, and the context's ``agreed()`` record type compared with the goal.
:func:`generate` caches its results by (generator: grammar and wording preferences,
context state: the words and speakers of its turns, goal, speaker, options), bounded
(:data:`CACHE_SIZE`), so a study that generates the same move again and again pays once.

Laws (Hypothesis tests of the same names): ``generate_round_trip``: the generated words
parse back to a record type equivalent to the goal, and are no more than the words of the
sentence the goal came from; ``estimate_is_admissible``: after every prefix of a sentence,
:meth:`Generator.estimate` of the sentence's own semantics, and the estimate the search
goes by (:meth:`Generator.search`'s ``score``), is at most the number of its words still
to come.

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
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import attrs

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import RELEASE, DialogueContext, parser_for
from ds_grammar.engine import labels as EL
from ds_grammar.engine.parser import Parser, ParseState
from ds_grammar.generation.reading import mask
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
from ds_grammar.generation.vocabulary import template_names, usable, word_vocabulary
from ds_grammar.generation.wording import WEIGHT, Wording, word_classes
from ds_grammar.grammar.corpus import Corpus, folder_corpus, read_corpus
from ds_grammar.grammar.folder import engine_grammar
from ttr.memo import IdentityMemo, Memo
from ttr.parse import parse as parse_rt
from ttr.types import Type

__all__ = ["CACHE_SIZE", "CorpusSource", "Generation", "Generator", "NoSentence",
           "context_judge", "equivalent", "generate", "generator_for", "wording_corpus"]

#: one word's judge: the record type the words up to a state establish, None if rejected
Judge = Callable[[ParseState], Type | None]

CorpusSource = Corpus | str | os.PathLike[str] | Sequence[str | os.PathLike[str]]
"""Example utterances: a :class:`~ds_grammar.grammar.corpus.Corpus`, or the path of a file
of them, or several paths."""

_MEMO = 100_000


class Generator:
    """Generation with one parser and one set of wording preferences; per-word
    vocabularies and shapes are computed once."""

    def __init__(self, parser: Parser, wording: Wording | None = None) -> None:
        self.parser = parser
        lexicon = parser.grammar.lexicon
        self.wording = wording if wording is not None else \
            Wording.estimate(word_classes(lexicon), Corpus())
        self.vocabulary = vocabulary = word_vocabulary(parser.grammar,
                                                       lambda w: self.wording.cost([w]))
        self._vocab = vocabulary.entries
        self._order, self._particle_order = vocabulary.order, vocabulary.particle_order
        self._tests = vocabulary.tests
        self._sem: Memo[Any, Type] = Memo(_MEMO)
        self._proxy: Memo[Any, frozenset[Shape]] = Memo(_MEMO)
        self._trees: Memo[Any, frozenset[Shape]] = Memo(_MEMO)
        self._signatures: Memo[tuple[str, frozenset[str]], tuple[Any, ...]] = Memo(_MEMO)
        # per template, the names its entries differ in (its arguments: "red", "color")
        self._varying = {t: frozenset.union(*ns) - frozenset.intersection(*ns)
                         for t, ns in template_names(lexicon).items()}
        self._provides = {w: frozenset().union(*(e.shapes for e in es))
                          for w, es in self._vocab.items()}
        #: per word, the content names it says: words that say the same ("color",
        #: "colors") are counted together by :meth:`repeats`
        self._says = {w: frozenset().union(*(e.content for e in es))
                      for w, es in self._vocab.items()}
        #: the events particles put ("yes": (m, es, yes)): a particle-only clause, which
        #: establishes nothing
        self._particle_shapes = frozenset(
            ("m", "es", n) for es in self._vocab.values() for e in es for n in e.particle)

    def repeats(self, said: tuple[str, ...], w: str, goal: Mapping[str, int]) -> bool:
        """``w`` would say again what ``said`` said: the same word twice in a row, or
        its content names, said as often already as ``goal`` (the goal's
        :func:`~ds_grammar.generation.shapes.name_counts`) has the commonest of them."""
        if not said:
            return False
        if w == said[-1]:
            return True
        mine = self._says.get(w)
        if not mine:
            return False
        times = sum(1 for x in said if self._says.get(x) == mine)
        return times > 0 and times >= max((goal.get(s, 0) for s in mine), default=0)

    def dispreference(self, words: Sequence[str]) -> float:
        """How much less natural ``words`` are than their length says: the wording
        preferences' cost beyond one per word (0 without example utterances).

        >>> g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
        >>> d = g.dispreference
        >>> d("what color is this ?".split()) < d("this is what color ?".split())
        True
        """
        return self.wording.dispreference(words)

    def candidates(self, goal: Type, particles: bool = False,
                   allowed: frozenset[Shape] | None = None) -> list[str]:
        """The words worth trying for ``goal``, in lexicon order, one per group of words
        with the same lexical actions ("is" for "'s", "are", "'re"): some entry of the
        word (a) changes the tree (entries whose every branch is ``do_nothing`` or
        ``abort``, "so", "called", "job", are left out), (b) has a way through it that
        says nothing the goal does not contain: its content names (the names it puts into
        formulas beyond those every entry of its template shares, or, for a template with
        one set of names, beyond the structural names many templates use: ``x``, ``e1``,
        ``subj``, ...) and the content shapes it puts (``question`` for ``+Q``) are in
        the goal (or in ``allowed``, default the goal's content shapes), and (c) when its
        individual is whoever speaks or is addressed ("i", "you"), only when the goal
        names a participant. With ``particles`` (generation in a dialogue context) a
        particle's own name does not count in (b), and one particle per group with the
        same actions up to that name is tried ("yes" for "yep", "ok")."""
        have = content_names(goal)
        if allowed is None:
            allowed = frozenset(x for x in fingerprint(goal) if is_content(x))
        speaker = bool(have & frozenset(self.parser.participants))
        order = self._particle_order if particles else self._order
        out: list[str] = []
        kept: list[tuple[Any, ...]] = []
        for w in order:
            if not any(usable(e, have, speaker, particles, allowed) for e in self._vocab[w]):
                continue
            # the words of one template that differ only in names the goal does not have
            # ("did", "can", "will" for a present goal; "who" and "what") say the same for
            # it: the first one stands for the others, and so does a word whose entries
            # begin with another's ("color" for "colors")
            sig = self._signature(w, have)
            if any(k[:len(sig)] == sig for k in kept):
                continue
            kept.append(sig)
            out.append(w)
        return out

    def _signature(self, w: str, have: frozenset[str]) -> tuple[Any, ...]:
        """The word's actions with the names of its templates' arguments the goal lacks
        and the labels no condition reads masked."""
        las = self.parser.grammar.lexicon[w]
        hidden = frozenset().union(*(self._varying.get(la.name, frozenset()) for la in las))
        return self._signatures.lookup((w, hidden - have), lambda: tuple(
            (la.name, la.left_adjust,
             mask(la.action, self._varying.get(la.name, frozenset()) - have, self._tests))
            for la in las))

    def semantics(self, state: ParseState) -> Type:
        """The maximal semantics of ``state`` (memoised by its first parse)."""
        return self._sem.lookup(state.first, state.semantics)

    def shapes(self, state: ParseState, i: int = 0,
               clauses: bool = True) -> frozenset[Shape] | None:
        """Field shapes of every formula on the ``i``-th parse's tree and (with
        ``clauses``) on the trees of its earlier clauses (cheap: no reduction), plus
        ``question`` when a node is marked ``+Q``; None if there is no ``i``-th parse."""
        h = state.level.get(i)
        if h is None:
            return None
        if not clauses:
            return self.tree_shapes(h.tree)
        hit = self._proxy.get(h)
        if hit is not None:
            return hit
        res = self.tree_shapes(h.tree)
        for t in h.context:
            res |= self.tree_shapes(t)
        return self._proxy.put(h, res)

    def tree_shapes(self, tree: Any) -> frozenset[Shape]:
        """The field shapes of a tree's formulas (``question`` for ``+Q``), memoised."""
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
        return self._trees.put(tree, frozenset(out))

    def covers(self, words: Sequence[str], gshapes: frozenset[Shape]
               ) -> tuple[list[frozenset[Shape]], dict[Shape, int]]:
        """Per candidate word the goal shapes it can put, and per goal shape the set (a
        bit mask over ``words``) of words that can put it."""
        covers: dict[Shape, int] = {}
        gives: list[frozenset[Shape]] = []
        for i, w in enumerate(words):
            mine = frozenset(s for s in gshapes if provides(self._provides[w], s))
            gives.append(mine)
            for s in mine:
                covers[s] = covers.get(s, 0) | (1 << i)
        return gives, covers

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
        _, covers = self.covers(self.candidates(g, False, gshapes), gshapes)
        best: int | None = None
        for i in range(lookahead):  # as the search: the closest of the first readings
            have = self.shapes(st, i, False)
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
        """The cheapest words whose semantics from ``start`` (default: a fresh state) is
        equivalent to ``goal``; raises :class:`NoSentence` when none is found within the
        bounds. With ``full_sentences`` the final tree must also be complete (the -CD
        condition). ``judge(state)`` gives the record type compared with the goal, or
        None for words that may not stand as a turn (default: the state's maximal
        semantics; a dialogue context passes what it would establish); ``particles``
        lets particles into the vocabulary (see :meth:`candidates`). ``clauses``: does the
        content of earlier clauses count (default: only with a ``judge``; a state's own
        semantics is that of its last clause)."""
        return self.search(goal, start, speaker, max_words, max_states, full_sentences,
                           lookahead, judge, particles, clauses).run()

    def search(self, goal: Type | str, start: ParseState | None = None, speaker: str = "usr",
               max_words: int | None = None, max_states: int | None = None,
               full_sentences: bool = False, lookahead: int = 3,
               judge: Judge | None = None, particles: bool = False,
               clauses: bool | None = None) -> Search:
        """The search :meth:`generate` runs (same arguments), not yet run: its
        :meth:`~ds_grammar.generation.search.Search.score` is the estimate it goes by.

        >>> g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
        >>> s = g.search("[x1==this : e|x2==red : e|p4==color(x2) : t|e1==eq : es|"
        ...              "head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")
        >>> s.score(g.parser.start())[1], s.run().text
        (3, 'this is red')
        """
        g = parse_rt(goal) if isinstance(goal, str) else goal
        state0 = start if start is not None else self.parser.start()
        # content shapes only: a bare ``x : e`` / ``e : es`` is structure the maximal
        # semantics adds for empty nodes, never found in a node's formula
        gshapes = frozenset(x for x in fingerprint(g) if is_content(x))
        limit = max_words if max_words is not None else max(4, 2 + len(gshapes))
        if clauses is None:
            clauses = judge is not None
        # the context's own content may be said again; a particle's event establishes
        # nothing
        allowed = gshapes | (self.shapes(state0, 0, clauses) or frozenset())
        if particles:
            allowed |= self._particle_shapes
        words = self.candidates(g, particles, allowed)
        gives, covers = self.covers(words, gshapes)
        if judge is None:
            def judge(st: ParseState) -> Type | None:
                if full_sentences and not st.complete:
                    return None
                return self.semantics(st)
        return Search(self, g, gshapes, allowed, state0, words, gives, covers, speaker,
                      limit, MAX_STATES if max_states is None else max_states, lookahead,
                      judge, clauses, max_states is None)


# ------------------------------------------------------------------ one generator each

_GENERATORS: IdentityMemo[Generator] = IdentityMemo(64)
_WORDINGS: IdentityMemo[Wording] = IdentityMemo(64)


def wording_corpus(parser: Parser, corpus: CorpusSource | None = None,
                   grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR) -> Corpus:
    """The example utterances a generator with ``parser`` prefers its wording by:
    ``corpus`` (a corpus, or one or several files of example utterances), else those of
    the grammar folder ``grammar`` when ``parser`` runs that folder's grammar, else none."""
    if isinstance(corpus, Corpus):
        return corpus
    if corpus is not None:
        return read_corpus(corpus)
    if engine_grammar(grammar).lexicon is parser.grammar.lexicon:
        return folder_corpus(grammar)
    return Corpus()


def generator_for(parser: Parser, corpus: CorpusSource | None = None,
                  grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR,
                  weight: float = WEIGHT) -> Generator:
    """The one :class:`Generator` of ``parser`` with the wording preferences of
    :func:`wording_corpus` (its vocabulary and preferences are read once: memoised by the
    parser and the corpus's content)."""
    text = wording_corpus(parser, corpus, grammar)
    g = _GENERATORS.get((parser,), (text, weight))
    if g is None:
        lexicon = parser.grammar.lexicon
        wording = _WORDINGS.get((lexicon,), (text, weight))
        if wording is None:
            wording = _WORDINGS.put((lexicon,), Wording.estimate(word_classes(lexicon), text,
                                                                 weight), (text, weight))
        g = _GENERATORS.put((parser,), Generator(parser, wording), (text, weight))
    return g


# ------------------------------------------------------------------ in context, cached

#: results (and NoSentence reasons) :func:`generate` keeps, least recently used dropped
CACHE_SIZE = 4096
_RESULTS: Memo[Any, Generation | str] = Memo(CACHE_SIZE, lru=True)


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
        if not context.cd and not after.full_sentences(state):
            return None
        agreed: Type = after.agreed()
        return agreed

    return judge


def _context_key(context: Any) -> Any:
    """A context's parse state by value: its grammar and search order, the condition,
    and (+CD) the words and speakers of its accepted turns, checked by the first parse."""
    p = context.parser
    base = (p, p.order, context.cd, context.release_turns)
    if not context.cd:
        return base  # -CD generates from a fresh clause: the turns before do not matter
    turns = tuple((t.speaker, t.tokens) for t in context.turns if t.accepted)
    return (*base, turns, context.state.first)


def _cached(key: Any, make: Callable[[], Generation]) -> Generation:
    hit = _RESULTS.get(key)
    if hit is not None:
        if isinstance(hit, str):
            raise NoSentence(hit)
        return hit
    try:
        r: Generation | str = make()
    except NoSentence as e:
        r = e.reason
    _RESULTS.put(key, r)
    if isinstance(r, str):
        raise NoSentence(r)
    return r


def generate(goal: Type | str, context: Any = None,
             grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR, speaker: str | None = None,
             corpus: CorpusSource | None = None, **options: Any) -> Generation:
    """Generate ``goal`` (a record type or its DyLan notation) in ``context`` (a
    :class:`ds_grammar.dialogue.context.DialogueContext`, a :class:`ParseState`, or None for a
    fresh start with the grammar folder ``grammar``). The wording preferences are those of
    ``corpus`` (a corpus or files of example utterances) or else of the grammar folder
    (:func:`wording_corpus`). ``options``: ``max_words``, ``max_states``,
    ``full_sentences``, ``lookahead``. In a dialogue context the goal is the record type
    the context should have agreed after the words (``context.turn(speaker,
    words).agreed()``); a -CD context (``cd=False``) takes full sentences from a fresh
    clause only. Results are cached (:data:`CACHE_SIZE`); a call with a ``judge`` option
    is not."""
    g = parse_rt(goal) if isinstance(goal, str) else goal
    cacheable = "judge" not in options
    opts = tuple(sorted(options.items())) if cacheable else ()
    if isinstance(context, DialogueContext):
        gen = generator_for(context.parser, corpus, grammar)
        who = speaker or context.participants[-1]
        start = context.state if context.cd else context.parser.start()
        options.setdefault("judge", context_judge(context, who))
        options.setdefault("particles", True)

        def make() -> Generation:
            return gen.generate(g, start, who, **options)

        if not cacheable:
            return make()
        return _cached(("dialogue", gen, _context_key(context), g, who, opts), make)
    if isinstance(context, ParseState):
        gen = generator_for(context.parser, corpus, grammar)
        who = speaker or "usr"
        if not cacheable:
            return gen.generate(g, context, who, **options)
        return _cached(("state", gen, context.words, context.prev_speaker, context.first,
                        g, who, opts),
                       lambda: gen.generate(g, context, who, **options))
    gen = generator_for(parser_for(grammar, ("usr", "sys")), corpus, grammar)
    who = speaker or "usr"
    if not cacheable:
        return gen.generate(g, None, who, **options)
    return _cached(("fresh", gen, g, who, opts), lambda: gen.generate(g, None, who, **options))

