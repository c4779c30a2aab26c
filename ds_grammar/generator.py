r"""Generation from a goal record type, word by word, with the parser's own grammar.

DS generation is parsing with a goal: a word is a candidate when the parser can take it
from the current state, and a sequence is a solution when the semantics of the state
after it (in the dialogue context it started from) is equivalent to the goal: subtype
both ways, up to relabelling. :func:`generate` runs a bounded beam search over the
lexicon with three safeguards DyLan's generator lacks:

- *progress by subsumption*: a word after which the first parse is the same tree as
  before ("also", "uh", "please") adds nothing and is pruned, and so is a state whose
  parse was already reached by another word sequence; a state whose readings all say
  something the goal does not (a content field, by its type with labels forgotten, that
  no field of the goal has) is pruned too, since parsing on never takes content back;
- *vocabulary*: only words with an entry that introduces no content name absent from the
  goal are tried (a colour not in the goal is never said; "not" only for a ``neg`` goal),
  that changes the tree at all ("so", "called" never do), that marks a question ("what",
  "?") only for a goal with a ``question`` predicate, and whose individual is the
  speaker or addressee ("i", "you") only for a goal naming a participant; one word per
  group of words with identical lexical actions up to their word-class mark ("is" for
  "'s", "are"; "of" for "for", "with"; "what" for "who", "how");
- *no self-repair, no wasted clause*: a word is never said twice in a row, and a content
  word (a noun, a value, an adjective, a verb, a name: :data:`CONTENT_TEMPLATES`) at most
  once, counting word forms that say the same ("color", "colors") as one. The grammar reads a second value of the same class at the same place as a
  self-repair that replaces the first ("the shape shape is square square" means "the
  shape is square"), and the semantics judged is that of the last clause, so "square of
  square is shape . the shape of this is square" parses to the goal too; a speaker who
  means the goal says neither;
- *stalls*: a path on which ``MAX_STALL`` + 1 words in a row bring no goal content
  closer is given up ("is colour this square square ...");
- *bounds*: at most ``max_words`` words and ``max_states`` parser steps (a step already
  parsed in this call is looked up, not counted again); when they run out,
  :class:`NoSentence` (a :class:`~ds_grammar.errors.GrammarError`) says so: the search
  always terminates.

The beam goes by length, so the first solution the beams find is among the shortest the
beam keeps: the states after one more word are ranked by how many of the goal's content
fields the closest of their first readings still lacks ("this" is first read as a
determiner, then as a pronoun; the shapes of the earlier clauses count too), one state
per kind of partial tree is kept, and the best ``width`` go on. If no sentence is found
the search is rerun with a 4x and a 16x wider beam, keeping room for steps that build
structure without adding content ("do" in "i do not know"), and last, with whatever is
left of ``max_states``, by a best-first search over (words said + fields missing), which
is *not* shortest-first: it can reach sentences whose partial readings mislead the
ranking (a wh-word read as the subject until "?"), at the price of longer sentences.

Law (a Hypothesis test of the same name): ``generate_round_trip``: the generated words
parse back to a record type equivalent to the goal, and are no more than the words of the
sentence the goal came from.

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
from collections import Counter
from collections.abc import Iterable, Sequence
from typing import Any

import attrs

from ds_grammar import labels as EL
from ds_grammar.errors import GrammarError
from ds_grammar.parser import Parser, ParseState
from ds_grammar.speech_acts import DEFAULT_GRAMMAR
from ttr.parse import parse as parse_rt
from ttr.relabel import alpha_equivalent
from ttr.subtype import is_subtype
from ttr.types import Apply, BasicType, Const, PType, RecordType, Singleton, Type

__all__ = ["Generation", "Generator", "NoSentence", "equivalent", "generate"]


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


def _shape(t: Type) -> tuple[str, ...]:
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


def fingerprint(t: Type) -> Counter[tuple[str, ...]]:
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


# ------------------------------------------------------------------ the generator


class Generator:
    """Generation with one parser; per-word vocabularies are computed once."""

    def __init__(self, parser: Parser) -> None:
        self.parser = parser
        self._vocab, self._order = _word_vocabulary(parser)
        self._sem: dict[Any, Type] = {}
        self._proxy: dict[Any, frozenset[tuple[str, ...]]] = {}
        self._trees: dict[Any, frozenset[tuple[str, ...]]] = {}
        # content word -> what it says (the names of its entries: "color" and "colors"
        # both say color, attr)
        self._content = {
            w: frozenset().union(*(e.content for e in self._vocab[w]))
            for w, las in parser.grammar.lexicon.items()
            if any(la.name in CONTENT_TEMPLATES or la.name.startswith("v_") for la in las)}

    def _repeats(self, said: tuple[str, ...], w: str) -> bool:
        """``w`` would say again what ``said`` said: the same word twice in a row, or a
        content word whose content a content word of ``said`` has already said."""
        if not said:
            return False
        if w == said[-1]:
            return True
        key = self._content.get(w)
        return bool(key) and any(self._content.get(x) == key for x in said)

    def candidates(self, goal: Type) -> list[str]:
        """The words worth trying for ``goal``, in lexicon order, one per group of words
        with the same lexical actions ("is" for "'s", "are", "'re"): some entry of the
        word (a) changes the tree (entries whose every branch is ``do_nothing`` or
        ``abort``, "so", "called", "job", are left out), (b) says nothing the goal does
        not contain (its content names: the names it puts into formulas beyond those
        every entry of its template shares, or, for a template with one set of names,
        beyond the structural names many templates use: ``x``, ``e1``, ``subj``, ...),
        (c) marks a question (``+Q``, ``+wh``: "what", "?") only when the goal has a
        ``question`` predicate, and (d) when its individual is whoever speaks or is
        addressed ("i", "you"), only when the goal names a participant."""
        have = content_names(goal)
        question = "question" in have
        speaker = bool(have & frozenset(self.parser.participants))
        out = []
        for w in self._order:
            if any(_usable(e, have, question, speaker) for e in self._vocab[w]):
                out.append(w)
        return out

    def _semantics(self, state: ParseState) -> Type:
        key = state.first
        s = self._sem.get(key)
        if s is None:
            s = state.semantics()
            if len(self._sem) > 100000:
                self._sem.clear()
            self._sem[key] = s
        return s

    def _shapes(self, state: ParseState, i: int = 0) -> frozenset[tuple[str, ...]] | None:
        """Field shapes of every formula on the ``i``-th parse's tree and on the trees of
        its earlier clauses (cheap: no reduction), plus ``question`` when a node is marked
        ``+Q``; None if there is no ``i``-th parse."""
        h = state.level.get(i)
        if h is None:
            return None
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

    def _tree_shapes(self, tree: Any) -> frozenset[tuple[str, ...]]:
        hit = self._trees.get(tree)
        if hit is not None:
            return hit
        out: set[tuple[str, ...]] = set()
        for _, node in tree.nodes:
            for lab in node.labels:
                if isinstance(lab, EL.Fo):
                    out |= _formula_shapes(lab.formula)
                elif lab == _Q:
                    out.add(("p", "question", "1"))
        res = frozenset(out)
        if len(self._trees) > 100000:
            self._trees.clear()
        self._trees[tree] = res
        return res

    def generate(self, goal: Type | str, start: ParseState | None = None, speaker: str = "usr",
                 max_words: int | None = None, max_states: int = 8000,
                 full_sentences: bool = False, width: int = 6,
                 lookahead: int = 3, judge: Any = None) -> Generation:
        """Words whose semantics from ``start`` (default: a fresh state) is equivalent to
        ``goal``; raises :class:`NoSentence` when none is found within the bounds. With
        ``full_sentences`` the final tree must also be complete (the -CD condition).
        ``judge(state)`` gives the record type compared with the goal (default: the
        state's maximal semantics; a dialogue context passes what it would establish)."""
        g = parse_rt(goal) if isinstance(goal, str) else goal
        state0 = start if start is not None else self.parser.start()
        # content shapes only: a bare ``x : e`` / ``e : es`` is structure the maximal
        # semantics adds for empty nodes, never found in a node's formula
        gshapes = frozenset(x for x in fingerprint(g) if x[0] in "map")
        size = len(gshapes)
        limit = max_words if max_words is not None else max(4, 2 + size)
        words = self.candidates(g)
        before = self._shapes(state0) or frozenset()  # the context's own content is allowed

        def score(st: ParseState) -> tuple[int, int | None]:
            """(fields of the goal the first parse lacks, the distance of the closest of
            the first ``lookahead`` parses: the reading reported first is not always the
            one the next words settle on, "this" as a determiner or a pronoun)."""
            first = 0
            best: int | None = None
            for i in range(lookahead):
                have = self._shapes(st, i)
                if have is None:
                    break
                missing = len(gshapes - have)
                if i == 0:
                    first = missing
                if any(x[0] in "map" for x in have - gshapes - before):
                    continue  # says something the goal does not: no way back by parsing on
                best = missing if best is None else min(best, missing)
                if i == 0:
                    break  # the reported reading is clean: no need to look further
            return first, best

        steps = 0
        memo: dict[Any, ParseState] = {}
        widths = [w for w in (width, width * 4, width * 16)]
        for k, wd in enumerate(widths):
            found, steps = self._beam(g, gshapes, state0, words, speaker, limit, wd,
                                      max_states, steps, score, full_sentences,
                                      judge or self._semantics, wd // 2 if k else 0, memo)
            if found is not None:
                return found
        found, steps = self._best_first(g, state0, words, speaker, limit, max_states, steps,
                                        score, full_sentences, judge or self._semantics, memo)
        if found is not None:
            return found
        raise NoSentence(f"no sentence of at most {limit} words has the semantics {g} "
                         f"(beam widths {widths}, then best-first; {steps} parser steps)")

    def _best_first(self, g: Type, state0: ParseState, words: Sequence[str], speaker: str,
                    limit: int, max_states: int, steps: int, score: Any,
                    full_sentences: bool, judge: Any,
                    memo: dict[Any, ParseState]) -> tuple[Generation | None, int]:
        """The last resort when the beams fail: best-first over (words said + goal fields
        still missing), the same pruning (no repeated parse, no foreign content, at most
        MAX_STALL words in a row without progress), one state per kind. Not shortest-first:
        it finds a sentence the greedy beams lose ("what colour is this square?", whose
        wh-word is read as the subject until "?" settles it)."""
        heap: list[tuple[int, int, int, ParseState, tuple[str, ...], int, int]] = [
            (0, 0, 0, state0, (), 10**6, 0)]
        seen = {state0.first}
        kinds: set[Any] = set()
        tie = 0
        while heap:
            _, depth, _, state, said, parent, stall = heapq.heappop(heap)
            if depth >= limit:
                continue
            for w in words:
                if steps >= max_states:
                    return None, steps
                if self._repeats(said, w):
                    continue  # no self-repair, no wasted clause: see the module doc
                mk = (state.level, w)
                nxt = memo.get(mk)
                if nxt is None:
                    steps += 1
                    nxt = memo[mk] = state.advance(w, speaker, unknown="fail")
                if not nxt.last_ok or nxt.first in seen:
                    continue
                seen.add(nxt.first)
                first, best = score(nxt)
                if best is None:
                    continue
                if first == 0:
                    sem = judge(nxt)
                    if equivalent(sem, g) and (not full_sentences or nxt.complete):
                        return Generation(g, said + (w,), sem, nxt, steps), steps
                lag = stall + 1 if best >= parent else 0
                t = nxt.first.tree
                kind = (self._shapes(nxt), t.pointer, len(t), t.pointed.labels)
                if lag > MAX_STALL or kind in kinds:
                    continue
                kinds.add(kind)
                tie += 1
                heapq.heappush(heap, (best + depth + 1, depth + 1, tie, nxt, said + (w,),
                                      best, lag))
        return None, steps

    def _beam(self, g: Type, gshapes: frozenset[tuple[str, ...]], state0: ParseState,
              words: Sequence[str], speaker: str, limit: int, width: int, max_states: int,
              steps: int, score: Any, full_sentences: bool,
              judge: Any, reserve: int = 0,
              memo: dict[Any, ParseState] | None = None) -> tuple[Generation | None, int]:
        """One beam search of ``width``: (the first solution, at the smallest depth, or
        None; the parser steps used so far)."""
        memo = {} if memo is None else memo
        beam: list[tuple[ParseState, tuple[str, ...], int, int]] = [(state0, (), 10**6, 0)]
        seen = {state0.first}
        tested: set[Any] = set()
        for depth in range(1, limit + 1):
            scored: list[tuple[int, int, ParseState, tuple[str, ...], bool, int]] = []
            lineage: list[int] = []  # the beam index of each scored state's parent
            for pidx, (state, said, parent, stall) in enumerate(beam):
                for w in words:
                    if steps >= max_states:
                        raise NoSentence(
                            f"no sentence for {g} found within {max_states} parser steps "
                            f"({limit} words at most)")
                    if self._repeats(said, w):
                        continue  # no self-repair, no wasted clause: see the module doc
                    mk = (state.level, w)
                    nxt = memo.get(mk)
                    if nxt is None:  # a wider rerun asks again: parse each step once
                        steps += 1
                        nxt = memo[mk] = state.advance(w, speaker, unknown="fail")
                    if not nxt.last_ok:
                        continue
                    key = nxt.first
                    if key in seen:  # the word added nothing, or this parse was reached already
                        continue
                    seen.add(key)
                    first, best = score(nxt)
                    if best is None:
                        continue
                    # a structural step: the tree moved on but no goal content came in
                    # ("do" in "i do not know", "the" before its noun)
                    structural = best >= parent
                    if first == 0 and key not in tested:
                        tested.add(key)
                        sem = judge(nxt)
                        if equivalent(sem, g) and (not full_sentences or nxt.complete):
                            return Generation(g, said + (w,), sem, nxt, steps), steps
                    # no progress for more than MAX_STALL words in a row: a dead end
                    # ("is color this square square ...": each word changes the tree,
                    # none brings the goal closer)
                    lag = stall + 1 if structural else 0
                    if lag <= MAX_STALL:
                        scored.append((best, len(scored), nxt, said + (w,), structural, lag))
                        lineage.append(pidx)
            if not scored:
                break
            scored.sort(key=lambda x: (x[0], x[1]))
            beam = []
            kinds: set[Any] = set()

            def take(pool: Iterable[tuple[int, int, ParseState, tuple[str, ...], bool, int]],
                     room: int, beam: list[Any] = beam, kinds: set[Any] = kinds) -> None:
                for best, _, st, ws, _, lag in pool:
                    if room <= 0:
                        return
                    # one state per kind of content and tree shape: "this"/"it",
                    # "do"/"did"/"can" say the same for the goal; the beam keeps room
                    # for other readings
                    t = st.first.tree
                    kind = (self._shapes(st), t.pointer, len(t), t.pointed.labels)
                    if kind in kinds:
                        continue
                    kinds.add(kind)
                    beam.append((st, ws, best, lag))
                    room -= 1

            take(scored, width)
            if reserve:
                # the wider reruns also keep lines of the beam alive by their best child
                # ("i do" -> "i do not": progress, but behind "i know the colour"), and
                # keep room for structural steps
                bests: dict[int, Any] = {}
                for x in scored:
                    p = lineage[x[1]]
                    if p not in bests:
                        bests[p] = x
                take(sorted(bests.values(), key=lambda x: (x[0], x[1])), reserve)
                take((x for x in scored if x[4]), reserve)
        return None, steps


_Q = EL.Feature("+Q")
#: templates of content words, said at most once in a generated sentence (and ``v_*``)
CONTENT_TEMPLATES = frozenset({"noun", "noun_bare", "concept", "attr_adj", "adj", "name"})
#: words in a row that bring no goal content before a search path is given up
MAX_STALL = 2


def _formula_shapes(t: Any) -> frozenset[tuple[str, ...]]:
    hit = _SHAPES.get(t)
    if hit is not None:
        return hit
    out: set[tuple[str, ...]] = set()
    _walk_shapes(t, out)
    res = frozenset(out)
    if len(_SHAPES) > 200000:
        _SHAPES.clear()
    _SHAPES[t] = res
    return res


_SHAPES: dict[Any, frozenset[tuple[str, ...]]] = {}


def _walk_shapes(t: Any, out: set[tuple[str, ...]]) -> None:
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


@attrs.frozen
class _Entry:
    """What one lexical entry of a word can contribute (see :meth:`Generator.candidates`)."""

    content: frozenset[str]
    question: bool = False  # marks a question: +Q / +wh, and is no copula or auxiliary
    personal: bool = False  # its individual is whoever speaks or is addressed
    idle: bool = False  # every branch is do_nothing or abort: the tree never changes


def _usable(e: _Entry, have: frozenset[str], question: bool, speaker: bool) -> bool:
    return (not e.idle and e.content <= have and (question or not e.question)
            and (speaker or not e.personal))


def _word_vocabulary(parser: Parser) -> tuple[dict[str, tuple[_Entry, ...]], list[str]]:
    """Per word, per lexical entry: what it can contribute; and the words in lexicon
    order, one per group of identical actions."""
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
    seen_actions: set[tuple[str, ...]] = set()
    for w, las in g.lexicon.items():
        entries: list[_Entry] = []
        for i, la in enumerate(las):
            text = str(la.action)
            content = names[(w, i)] - (structural if la.name in single else shared[la.name])
            personal = bool(_SPEAKER_VALUE.search(text))
            if personal:
                # the individual is whoever speaks / is addressed ("i", "you", imperatives):
                # its literal fallback (``x==i``) is not a name the goal will hold
                content -= frozenset(_INDIVIDUAL.findall(text))
            question = bool(_PUTS_QUESTION.search(text)) and not _PUTS_VERBAL.search(text)
            entries.append(_Entry(content, question, personal, _is_idle(text)))
        vocab[w] = tuple(entries)
        sig = tuple(_CLASS.sub("class(_)", str(la.action)) + str(la.left_adjust) for la in las)
        if sig not in seen_actions:
            seen_actions.add(sig)
            order.append(w)
    return vocab, order


_STRUCTURAL_USES = 5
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


def generate(goal: Type | str, context: Any = None, grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR,
             speaker: str | None = None, **options: Any) -> Generation:
    """Generate ``goal`` (a record type or its DyLan notation) in ``context`` (a
    :class:`ds_grammar.context.DialogueContext`, a :class:`ParseState`, or None for a
    fresh start). ``options``: ``max_words``, ``max_states``, ``full_sentences``. A
    -CD context (``cd=False``) generates full sentences from a fresh clause."""
    from ds_grammar.context import DialogueContext, parser_for

    if isinstance(context, DialogueContext):
        gen = generator_for(context.parser)
        who = speaker or context.participants[-1]
        if not context.cd:
            options.setdefault("full_sentences", True)
            return gen.generate(goal, context.parser.start(), who, **options)

        def established(st: ParseState) -> Type:
            return attrs.evolve(context, state=st).agreed()

        options.setdefault("judge", established)
        return gen.generate(goal, context.state, who, **options)
    if isinstance(context, ParseState):
        return generator_for(context.parser).generate(goal, context, speaker or "usr", **options)
    p = parser_for(grammar, ("usr", "sys"))
    return generator_for(p).generate(goal, None, speaker or "usr", **options)
