r"""The dialogue context: turns, their speakers, and what has been established so far.

A :class:`DialogueContext` is an immutable value holding one parse state that spans every
turn (each word parsed with its speaker, so DyLan's ``Speaker``/``PrevSpeaker``/
``Addressee`` labels see who says what), the turns so far, and the participants.
``ctx.turn("T", "what is this?")`` returns a new context; the old one stays usable (a
learner can try answers from the same point). Short answers, polar answers, corrections,
split utterances, ellipsis and self-repair are all done by the grammar on that one state;
this module only keeps the books:

- ``Turn.semantics``: the maximal semantics of the parse state after the turn as DyLan
  reports it (:func:`reported_semantics`: ``( unmerged || merged )`` when the tree has one
  unfixed node that may or may not be merged); ``Turn.acts``: the speech acts the
  grammar's rules infer for the clauses the turn closed (:mod:`ds_grammar.dialogue.speech_acts`);
- ``DialogueContext.agreed()``: the record type jointly established so far: the content of
  every finished clause that is not an open question, in order; a bare rejection
  (a clause with no content but the particle, act ``reject``: "no." with nothing to
  negate) withdraws the clause established before it, and later content is simply added
  ("no, it is a circle"). What the grammar does in context shows up here: "no" answering a
  polar question or a statement negates that clause, a fragment correction ("no, a
  circle") is a whole clause built from the rejected one, "i don't know" after a question
  has that question (or its attribute) as its object, a split utterance is one clause.

Three "." tokens in a row (DyLan's tokeniser splits "...") are read as the grammar's one
word ``...``, a trail-off (:func:`join_trail`); the turn's clause then stays open for the
other speaker to complete, and an unfinished clause has no act yet.

A word that fails does not swallow the next turn: when a turn in which some word failed
ends with a clause the release-turn word cannot close, that clause is dropped
(``Turn.dropped``) and the context goes back to the end of the turn's last finished clause
(or to where the turn began). Law ``a_failed_word_does_not_poison_the_next_turn``: after
"what is this?" / "this is a <unknown word> ." the next turn is read as it would be
without that failed turn.

A dialogue of any length costs the same per turn: the parse keeps only its most recent
clauses (:data:`CONTEXT_WINDOW`, more than a search can go back over), what has been
established is kept clause by clause as the clauses are read (a
:class:`~ds_grammar.dialogue.ledger.Ledger`, labels renamed once, so a field keeps its
label from turn to turn), each turn records what it established and withdrew
(``Turn.added``, ``Turn.retracted``), and a turn older than the last keeps its words,
acts and semantics but not its parse states. Law ``context_stays_bounded``: after any
number of turns the context holds at most :data:`CONTEXT_WINDOW` clauses' worth of parse.

Laws (Hypothesis tests of the same names): ``answer_establishes_the_value``: after "what
is this?" / "a C S." the agreed record type is a subtype of "this is a C S" and of no
other colour's value; ``correction_replaces_the_value``: after "is this C?" / "no, D."
(or "no. D.") it says "this is D" and "this is not C".

The -CD condition (``cd=False``): every turn is parsed on its own, from a fresh clause, and a
turn that is not a sequence of full clauses (a fragment such as "a square" or "red", a
split utterance) is not accepted: its ``ok`` is False and the context is left as it was.

>>> ctx = DialogueContext.new().turn("T", "what colour is this?").turn("L", "red.")
>>> [str(a) for a in ctx.turns[-1].acts]
['info(colour=red)']
>>> print(ctx.agreed())  # doctest: +NORMALIZE_WHITESPACE
[x1==red : e|p1==color(x1) : t|pred1==color(x1) : cn|p2==attr(pred1) : t|x2==this : e|e1==eq : es|head==e1 : es|p3==pres(e1) : t|p4==subj(e1, x2) : t|p5==obj(e1, x1) : t]
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import attrs

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.ledger import Established, Ledger, mentions_head
from ds_grammar.dialogue.speech_acts import SpeechAct, SpeechActs, site_semantics
from ds_grammar.engine import labels as EL
from ds_grammar.engine.actions import Env
from ds_grammar.engine.chain import Chain
from ds_grammar.engine.compiled import Order
from ds_grammar.engine.parser import Parser, ParseState
from ds_grammar.engine.semantics import reported_semantics
from ds_grammar.engine.tokenize import tokenize
from ds_grammar.engine.tree import Tree
from ds_grammar.grammar.folder import Parser as FolderParser
from ds_grammar.grammar.folder import folder_stamp
from ttr.memo import IdentityMemo, Memo
from ttr.parse import parse as parse_type
from ttr.relabel import relabel_apart
from ttr.types import BasicType, Field, RecordType, Singleton, Type

__all__ = ["CONTEXT_WINDOW", "DEFAULT_GRAMMAR", "Clause", "DialogueContext", "Turn", "join_trail",
           "parser_for"]

CONTEXT_WINDOW = 256
"""Earlier clauses a dialogue's parse keeps (at least; a search goes back over at most
:data:`~ds_grammar.engine.parser.MAX_BACKTRACK` words, so no older clause can change)."""

_EOC = EL.Feature("+eoc")
RELEASE = "<rt>"
TRAIL = "..."
_QUESTION = (EL.Feature("+Q"), EL.Feature("+wq"))
_REQ = EL.Req
_AXIOM = EL.Req(EL.Ty("t"))

_PARSERS: Memo[tuple[Any, ...], Parser] = Memo(64)


def parser_for(grammar: str | os.PathLike[str], participants: Sequence[str],
               order: Order = "oldest-first") -> Parser:
    """One shared :class:`Parser` per (folder, participants, search order), while the
    folder's files stay the same: its closure memo then serves every dialogue of a study."""
    key = (folder_stamp(grammar), tuple(participants), order)
    p = _PARSERS.get(key)
    if p is None:
        p = _PARSERS.put(key, FolderParser(key[0][0], participants=key[1], order=order))
    return p


@attrs.frozen
class Clause:
    """One finished (or, for the last, still open) clause of the dialogue."""

    tree: Tree
    closed: bool
    question: bool
    semantics: Type
    acts: tuple[SpeechAct, ...]

    @property
    def complete(self) -> bool:
        """No requirement is left on the clause's tree."""
        return _complete(self.tree)

    @property
    def particle_only(self) -> bool:
        """Only events, no content ("yes.", "no.", "ok."): nothing to establish."""
        fs = self.semantics.fields if isinstance(self.semantics, RecordType) else ()
        return all(
            f.label == "head" or _is_event(f.type) for f in fs
        )


def _is_event(t: Type) -> bool:
    match t:
        case BasicType(name="es"):
            return True
        case Singleton(base=BasicType(name="es")):
            return True
        case _:
            return False


@attrs.frozen(eq=False)
class Turn:
    """One turn: who spoke to whom, what was said, what it did."""

    speaker: str
    addressee: str | None
    tokens: tuple[str, ...]
    word_ok: tuple[bool, ...]
    states: tuple[ParseState, ...]  # after each word (lazy semantics)
    acts: tuple[SpeechAct, ...]
    accepted: bool = True  # False only under -CD for a turn that is not full sentences
    dropped: bool = False  # a failed word left a clause open, and the context dropped it
    added: tuple[RecordType, ...] = ()
    """The contents the turn established, as :meth:`DialogueContext.agreed` shows them
    (``head`` left out)."""
    retracted: tuple[RecordType, ...] = ()
    """The contents the turn withdrew (a rejection, or a clause read anew)."""
    final: str | None = None
    """The semantics, kept as text once the turn is no longer the last (then ``states``
    is empty)."""

    @property
    def ok(self) -> bool:
        """Every word parsed (and, under -CD, the turn was full sentences)."""
        return self.accepted and all(self.word_ok)

    @property
    def semantics(self) -> Type:
        """The maximal semantics of the parse state after the turn, as DyLan reports it
        (:func:`reported_semantics`: a disjunction when an unfixed node may or may not be
        merged)."""
        if not self.states and self.final is not None:
            return parse_type(self.final)
        return reported_semantics(self.states[-1].tree)

    def word_semantics(self) -> list[Type]:
        """The semantics after each word (the last turn only: older turns keep no states)."""
        return [s.semantics() for s in self.states]

    def compact(self) -> Turn:
        """The turn without its parse states (its semantics kept as text)."""
        if not self.states:
            return self
        return attrs.evolve(self, states=(), final=str(self.semantics))


# a clause by its tree (with the counters, which decide the fresh labels of its semantics)
# and the rules that read its acts
_CLAUSES: Memo[tuple[Tree, tuple[tuple[str, int], ...], SpeechActs], Clause] = Memo(512, lru=True)


@attrs.frozen(eq=False)
class _Read:
    """A clause of the context read into the ledger: its position in the dialogue's clauses,
    its tree, and the ledger after it."""

    pos: int
    tree: Tree
    ledger: Ledger


_READS: Chain[_Read] = Chain(window=2 * CONTEXT_WINDOW)


def _as_turns(turns: Any) -> Chain[Turn]:
    return turns if isinstance(turns, Chain) else Chain(turns)


@attrs.frozen(eq=False)
class DialogueContext:
    """The shared context of one dialogue (immutable; ``turn`` returns a new one)."""

    parser: Parser
    state: ParseState
    acts_rules: SpeechActs
    turns: Chain[Turn] = attrs.field(default=Chain(), converter=_as_turns)
    cd: bool = True
    release_turns: bool = True
    reads: Chain[_Read] = _READS
    """The clauses of the context read so far, most recent last (:meth:`_ledger_of`)."""
    shown: Ledger = Ledger()
    """What has been established after the last turn (the current clause included)."""
    shown_at: ParseState | None = None
    """The parse state ``shown`` belongs to; a context whose ``state`` was replaced (a
    generator trying words from it) derives what it shows from its own state instead."""

    @classmethod
    def new(cls, grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR,
            participants: Sequence[str] = ("T", "L"), cd: bool = True,
            release_turns: bool = True, order: Order = "oldest-first") -> DialogueContext:
        """An empty dialogue between ``participants`` (the addressee of a word is the other
        one); ``cd=False`` is the -CD condition (full sentences only). With
        ``release_turns`` the grammar's release-turn word ``<rt>`` is parsed after every
        turn (it closes a finished clause or fragment and fails, changing nothing, on an
        unfinished one, which stays open for a completion); DyLan's golden turns do not
        have it, so the parity bench switches it off. ``order`` is the parser's search
        order (:class:`~ds_grammar.engine.parser.Parser`; the parity bench uses DyLan's,
        ``"dylan"``)."""
        p = parser_for(grammar, participants, order)
        start = p.start(CONTEXT_WINDOW)
        return cls(p, start, SpeechActs.for_folder(grammar), Chain(), cd, release_turns,
                   shown_at=start)

    @property
    def participants(self) -> tuple[str, ...]:
        return self.parser.participants

    @property
    def last(self) -> Turn | None:
        return self.turns[-1] if self.turns else None

    def addressee(self, speaker: str) -> str | None:
        others = [p for p in self.participants if p != speaker]
        return others[0] if len(others) == 1 else None

    # ------------------------------------------------------------ turns
    def turn(self, speaker: str, text: str | Sequence[str]) -> DialogueContext:
        """The context after ``speaker`` says ``text`` (a string, tokenised as DyLan does, or
        a token list). Unknown and unparsable words fail and are skipped, as in DyLan."""
        tokens = tuple(tokenize(text)) if isinstance(text, str) else tuple(text)
        if TRAIL in self.parser.grammar.lexicon:
            tokens = join_trail(tokens)
        start = self.state if self.cd else self._fresh_clause()
        before = start.first.tree
        state = start
        oks: list[bool] = []
        states: list[ParseState] = []
        for w in tokens:
            state = state.advance(w, speaker, unknown="fail")
            oks.append(state.last_ok)
            states.append(state)
        dropped = False
        if self.release_turns and RELEASE in self.parser.grammar.lexicon:
            released = state.advance(RELEASE, speaker, unknown="fail")
            if released.last_ok:
                state = attrs.evolve(released, words=state.words)
                states.append(state) if not states else states.__setitem__(-1, state)
            elif not all(oks):  # a failed word left its clause open: drop that clause
                state = next((s for s in reversed(states) if _ends_clause(s)), start)
                dropped = True
        if not states:
            states.append(state)
        state.check_has_semantics()
        env = Env(speaker=speaker, addressee=self.addressee(speaker))
        new_trees = [t for t in _since(start, state) if t != before]
        # a clause the release-turn word could not close is unfinished (a split utterance
        # waiting for its completion): it has no act yet
        acts = tuple(self.acts_rules.of_trees(
            new_trees, env, closed_only=self.release_turns and RELEASE in self.parser.grammar.lexicon)) \
            if new_trees else ()
        accepted = True
        if not self.cd and not self.full_sentences(state):
            accepted = False
        turn = Turn(speaker, self.addressee(speaker), tokens, tuple(oks), tuple(states), acts,
                    accepted, dropped)
        if not accepted:
            return attrs.evolve(self, turns=self._logged(turn))
        reads, ledger = self._ledger_of(state)
        shown = self._with_current(ledger, state)
        added, gone = shown.since(self.shown)
        turn = attrs.evolve(turn, added=tuple(_shown(p) for p in added),
                            retracted=tuple(_shown(p) for p in gone))
        return attrs.evolve(self, state=state, turns=self._logged(turn), reads=reads,
                            shown=shown, shown_at=state)

    def _logged(self, turn: Turn) -> Chain[Turn]:
        """The turns with ``turn`` added (the last one before it compacted)."""
        turns = self.turns
        if turns:
            rest = turns.rest if turns.rest is not None else Chain()
            turns = rest + (turns[-1].compact(),)
        return turns + (turn,)

    def turns_from(self, lines: Sequence[tuple[str, str]]) -> DialogueContext:
        """Several turns ``(speaker, text)`` in order."""
        ctx = self
        for who, text in lines:
            ctx = ctx.turn(who, text)
        return ctx

    # ------------------------------------------------------------ the record
    def clauses(self) -> list[Clause]:
        """The clauses of the dialogue so far (first hypothesis), oldest first."""
        return [self._clause(t) for t in self.trees(self.state)]

    def established(self) -> list[Established]:
        """The parts jointly established so far, oldest first (see the module docstring):
        what :meth:`agreed` combines, each with its content as shown. The clause a part
        came from is kept while the part is recent (:meth:`clause_of`): an old part costs
        its content only."""
        return self._current().established()

    def clause_of(self, part: Established) -> Clause | None:
        """The clause ``part`` (one of :meth:`established`) came from, while it is one of
        the :data:`~ds_grammar.dialogue.ledger.SOURCES` parts established last; else None."""
        src = self._current().source(part)
        return src if isinstance(src, Clause) else None

    def agreed(self) -> RecordType:
        """The record type jointly established so far (see the module docstring), each
        field with the label it was first shown with."""
        return self._current().record_type()

    def _current(self) -> Ledger:
        """What is established at ``state``: ``shown`` when it was computed for it."""
        if self.shown_at is self.state:
            return self.shown
        return self._with_current(self._ledger_of(self.state)[1], self.state)

    def _ledger_of(self, state: ParseState) -> tuple[Chain[_Read], Ledger]:
        """The ledger of ``state``'s earlier clauses, and the clauses read: those read
        before are not read again (a clause is identified by its position and tree), so
        a turn reads only the clauses it closed (or, when its parse went back over earlier
        words, those it read anew)."""
        context = state.first.context
        reads: Chain[_Read] | None = self.reads
        pending: list[tuple[int, Tree]] = []
        node: Chain[Tree] | None = context
        base: Chain[_Read] | None = None
        while node is not None and len(node):
            pos = node.dropped + len(node) - 1
            while reads is not None and len(reads) and reads.last.pos > pos:
                reads = reads.rest
            if reads is not None and len(reads) and reads.last.pos == pos \
                    and reads.last.tree is node.last:
                base = reads
                break
            pending.append((pos, node.last))
            node = node.rest
        else:  # the clauses before the window are as read before
            while reads is not None and len(reads) and reads.last.pos >= context.dropped:
                reads = reads.rest
            base = reads if reads is not None and len(reads) else None
        ledger = base.last.ledger if base is not None else Ledger()
        kept: Chain[_Read] = base if base is not None else _READS
        for pos, tree in reversed(pending):
            ledger = _step(ledger, self._clause(tree))
            kept = kept + (_Read(pos, tree, ledger),)
        return kept, ledger

    def _with_current(self, ledger: Ledger, state: ParseState) -> Ledger:
        """``ledger`` with the clause still being built (unless it is a fresh axiom)."""
        tree = state.first.tree
        if state.first.context and len(tree) == 1 and not tree.root.labels - {_AXIOM}:
            return ledger
        return _step(ledger, self._clause(tree))

    @staticmethod
    def trees(state: ParseState) -> list[Tree]:
        """The clause trees of ``state``'s first hypothesis, in order (a fresh axiom after
        the last closed clause left out)."""
        h = state.first
        trees = list(h.context) + [h.tree]
        if len(trees) > 1 and len(h.tree) == 1 and not h.tree.root.labels - {EL.Req(EL.Ty("t"))}:
            trees.pop()  # a fresh axiom after the last closed clause
        return trees

    def _fresh_clause(self) -> ParseState:
        return self.parser.start(CONTEXT_WINDOW)

    def full_sentences(self, state: ParseState) -> bool:
        """-CD: every clause of the turn is a whole clause read at its root, none a fragment,
        and the turn ends with no clause left open."""
        trees = self.trees(state)
        for t in trees:
            if t.pointer != "0":
                return False
            if not _complete(t) and _EOC not in t.root.labels:
                return False
        return True

    def _clause(self, tree: Tree) -> Clause:
        key = (tree, tree.counters, self.acts_rules)
        c = _CLAUSES.get(key)
        if c is not None:
            return c
        closed = _EOC in tree.pointed.labels
        node = tree.pointed if closed else tree.root
        question = any(q in node.labels for q in _QUESTION)
        sem = site_semantics(tree)
        acts = tuple(self.acts_rules.of_tree(tree)) if closed else ()
        return _CLAUSES.put(key, Clause(tree, closed, question, sem, acts))


def join_trail(tokens: Sequence[str]) -> tuple[str, ...]:
    """Three "." tokens in a row (DyLan's tokeniser splits "...") are the one word "...",
    the trail-off of an unfinished turn ("so this is ..."), which the grammar reads.

    >>> join_trail(["so", "this", "is", ".", ".", "."])
    ('so', 'this', 'is', '...')
    >>> join_trail(["yes", ".", "it", "is", "."])
    ('yes', '.', 'it', 'is', '.')
    """
    out: list[str] = []
    i = 0
    while i < len(tokens):
        if tuple(tokens[i:i + 3]) == (".", ".", "."):
            out.append(TRAIL)
            i += 3
        else:
            out.append(tokens[i])
            i += 1
    return tuple(out)


def _since(start: ParseState, state: ParseState) -> list[Tree]:
    """The clause trees ``state`` has beyond those ``start`` had (its clause then
    included), oldest first: a walk over the new clauses only."""
    had = start.first.context
    stop = had.dropped + len(had)
    out: list[Tree] = []
    node: Chain[Tree] | None = state.first.context
    while node is not None and len(node) and node.dropped + len(node) > stop:
        out.append(node.last)
        node = node.rest
    out.reverse()
    tree = state.first.tree
    if not (out or state.first.context) or len(tree) != 1 or tree.root.labels - {_AXIOM}:
        out.append(tree)
    return out


_STEPS: IdentityMemo[Ledger] = IdentityMemo(512)


def _step(ledger: Ledger, clause: Clause) -> Ledger:
    """The ledger after one more clause (see :mod:`~ds_grammar.dialogue.ledger`); the same
    ledger for the same clause read after the same ledger."""
    hit = _STEPS.get((ledger, clause))
    if hit is not None:
        return hit
    nxt = ledger
    if clause.question or (not clause.closed and not _complete(clause.tree)):
        pass
    elif clause.particle_only:
        if any(a.name == "reject" for a in clause.acts):
            nxt = ledger.pop()
    else:
        nxt = ledger.push(Established(clause.semantics, source=clause))
    return _STEPS.put((ledger, clause), nxt)


def _shown(part: Established) -> RecordType:
    """A part as a turn reports it: its fields as shown, ``head`` left out."""
    content = part.content if part.content is not None else part.semantics
    fields = content.fields if isinstance(content, RecordType) else (Field("content", content),)
    return RecordType(tuple(f for f in fields if f.label != "head"))


def _ends_clause(state: ParseState) -> bool:
    """The state is between clauses: its clause is closed, or not begun."""
    tree = state.first.tree
    return _EOC in tree.pointed.labels or (len(tree) == 1 and not tree.root.labels - {_AXIOM})


def _complete(tree: Tree) -> bool:
    return tree.is_complete(lambda x: isinstance(x, _REQ))


def combine(parts: Sequence[Type]) -> RecordType:
    """One record type with the fields of every part, labels kept apart; only the last
    part keeps its ``head``.

    >>> from ttr.parse import parse
    >>> print(combine([parse("[x1==this : e|e1==eq : es|head==e1 : es]"),
    ...                parse("[x1==red : e|head==x1 : e]")]))
    [x1==red : e|head==x1 : e|x2==this : e|e1==eq : es]
    """
    if not parts:
        return RecordType(())
    acc = parts[-1]
    if not isinstance(acc, RecordType):
        acc = RecordType((Field("content", acc),))
    for p in reversed(parts[:-1]):
        if not isinstance(p, RecordType):
            continue
        kept = RecordType(tuple(f for f in p.fields if f.label != "head"
                                and not mentions_head(f.type)))
        apart = relabel_apart(kept, acc)
        assert isinstance(apart, RecordType)
        acc = RecordType(acc.fields + tuple(f for f in apart.fields if f not in acc.fields))
    return acc
