"""One dialogue with a person about one object: the tutor's free-English turns parsed in the
shared context, the learner's replies by the study's policy and realiser, new words asked
about and added to the agent's lexicon, learning when the dialogue ends.

A :class:`DialogueRun` is rebuilt from what the store holds (its turns and its JSON state)
by parsing the turns again, so a restarted server continues a dialogue where it was.

A tutor turn that does not parse leaves the context as it was; the turn is kept with
``ok: false`` and a note naming the word that failed. A word the lexicon lacks starts the
new-word exchange (:mod:`tutoring.app.newwords`): the turn is parsed again with the word's
possible readings; the agent either learns the word's category at once ("pink is a
colour") or asks ("is pink color ?", "what is pink ?"); once it knows, it adds the
category's lexicon lines to its own lexicon, starts a classifier for the word, and reads
the tutor's original turn again.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ds_grammar import DialogueContext, GrammarError, generate
from ds_grammar.dialogue.speech_acts import SpeechAct
from ttr import RecordType
from tutoring.app.errors import AppError
from tutoring.app.newwords import category_claims, is_a_goal, uses, what_is_goal
from tutoring.app.study import (
    LanguageError,
    Lesson,
    Move,
    Next,
    Steps,
    lesson,
    lessons_of,
    move_from_json,
    move_json,
    realise,
    turn_cost,
    tutor_move,
)
from tutoring.app.vocabulary import Vocabulary, VocabularyError, check_word
from tutoring.moves import act_names

__all__ = ["DialogueRun", "Turn"]

MAX_NEW_WORDS = 2
"""New words one tutor turn may bring (more: the agent asks for fewer)."""
MAX_TURNS = 200
"""Turns one dialogue keeps (then it ends)."""
FOCUS_NAME = "this"
"""The grammar's name of the object in focus (the deictic ``this``; ``it`` is read so)."""

Turn = dict[str, Any]
"""A turn as stored and sent: speaker, text, ok, acts, semantics, cost, note."""


def _turn(speaker: str, text: str, ok: bool, acts: Sequence[SpeechAct] = (), semantics: str = "",
          cost: float = 0.0, note: str = "") -> Turn:
    return {"speaker": speaker, "text": text, "ok": ok, "acts": [str(a) for a in acts],
            "semantics": semantics, "cost": cost, "note": note}


class DialogueRun:
    """A dialogue in progress (mutable). ``agent`` supplies the learner, the grammar
    folders and the lexicon extension (:class:`tutoring.app.service.AgentRun`)."""

    def __init__(self, ident: str, agent: Any, x: np.ndarray, state: dict[str, Any],
                 turns: Sequence[Turn]) -> None:
        self.id = ident
        self.agent = agent
        self.x = x
        self.turns: list[Turn] = list(turns)
        self.history = tuple((s, move_from_json(m)) for s, m in state.get("history", ()))
        self.steps = Steps(agent.learner, x, self.categories, state.get("agreed", {}),
                           state.get("excluded", {}),
                           move_from_json(state["last"]) if state.get("last") else None)
        self.learner_acts: tuple[SpeechAct, ...] = tuple(
            SpeechAct.from_text(a) for a in state.get("learner_acts", ()))
        self.pending: dict[str, Any] | None = state.get("pending")
        self.done = bool(state.get("done", False))
        self.updates = int(state.get("updates", 0))
        self.contexts: list[DialogueContext] = []
        self._replay()

    # ------------------------------------------------------------ state
    @property
    def categories(self) -> tuple[str, ...]:
        """The attribute categories the agent knows (its lexicon's, new ones included)."""
        return tuple(self.agent.vocabulary.categories)

    @property
    def agreed(self) -> dict[str, str]:
        return self.steps.agreed

    @property
    def excluded(self) -> dict[str, set[str]]:
        return self.steps.excluded

    @property
    def last(self) -> Move | None:
        """The learner's last move."""
        return self.steps.last

    @property
    def cd(self) -> bool:
        return bool(self.agent.condition.context_dependent)

    @property
    def cost(self) -> float:
        return float(sum(t["cost"] for t in self.turns))

    def state(self) -> dict[str, Any]:
        return {"history": [[s, move_json(m)] for s, m in self.history],
                "agreed": self.agreed, "excluded": {a: sorted(v) for a, v in self.excluded.items()},
                "last": move_json(self.last) if self.last is not None else None,
                "learner_acts": [str(a) for a in self.learner_acts], "pending": self.pending,
                "done": self.done, "updates": self.updates}

    def _grammar(self) -> str:
        if self.pending is not None:
            return str(self.agent.provisional_folder(self.pending["words"], self.pending["order"]))
        return str(self.agent.grammar)

    def _fresh(self, grammar: str | None = None) -> DialogueContext:
        return DialogueContext.new(grammar or self._grammar(), participants=("T", "L"), cd=self.cd)

    def _replay(self, grammar: str | None = None) -> None:
        """The shared context, parsed again from the turns that were accepted."""
        ctx = self._fresh(grammar)
        self.contexts = []
        for t in self.turns:
            if t["ok"]:
                chain = _parsed(ctx, t["speaker"], t["text"])
                if chain[-1].turns[-1].ok:
                    ctx = chain[-1]
                    self.contexts += chain
        self.ctx = ctx

    @property
    def agreed_type(self) -> Any:
        """The record type agreed so far (+CD: the context's; -CD: the last turn's)."""
        return self.ctx.agreed()

    # ------------------------------------------------------------ the learner speaks
    def _say(self, move: Move) -> list[Turn]:
        """The learner makes ``move``: the study's words for it, parsed into the context."""
        attempts: dict[tuple[str, ...], DialogueContext] = {}

        def fits(words: Sequence[str]) -> bool:
            after = self.ctx.turn("L", " ".join(words))
            attempts[tuple(words)] = after
            return after.turns[-1].ok

        previous = next((m for s, m in reversed(self.history) if s == "T"), None)
        made = realise(self.agent.language, self.history, move, self.cd, fits, self.ctx, previous)
        after = attempts[made.words]
        self.history = made.history
        self.steps.learner_said(made.move)
        return [self._commit("L", " ".join(made.words), after, made.note)]

    def _commit(self, speaker: str, text: str, after: DialogueContext | list[DialogueContext],
                note: str = "", cost: float | None = None) -> Turn:
        chain = after if isinstance(after, list) else [after]
        acts = _acts(chain)
        tokens = tuple(w for c in chain for w in c.turns[-1].tokens)
        if cost is None:
            cost = turn_cost(speaker, acts, tokens,
                             answering=self.learner_acts if speaker == "T" else ())
        if speaker == "L":
            self.learner_acts = acts
        self.ctx = chain[-1]
        self.contexts += chain
        semantics = " ".join(str(c.turns[-1].semantics) for c in chain)
        t = _turn(speaker, text, True, acts, semantics, cost, note)
        self.turns.append(t)
        return t

    def opening(self) -> list[Turn]:
        """The learner's opening turns (learner initiative), if it has anything to ask."""
        self.steps.attributes = self.categories
        move = self.steps.learner_turn(None, talked=False)
        return self._say(move) if move is not None else []

    # ------------------------------------------------------------ the tutor speaks
    def tutor(self, text: str) -> tuple[list[Turn], str | None]:
        """The tutor says ``text``: the turns it makes (the tutor's, then the learner's
        replies) and, for a turn that did not parse, why."""
        text = " ".join(text.split())
        if len(self.turns) >= MAX_TURNS:
            self.done = True
        if self.done:
            raise DialogueOver(self.id)
        chain = _parsed(self.ctx, "T", text)
        tu = chain[-1].turns[-1]
        if tu.ok:
            if self.pending is not None:
                return self._answer_about_word(text, chain), None
            return self._tutor_turn(text, chain), None
        failed = [w for w, ok in zip(tu.tokens, tu.word_ok, strict=False) if not ok]
        unknown = [w for w in dict.fromkeys(failed) if w.lower() not in self.agent.vocabulary.words]
        if not tu.accepted and all(tu.word_ok):
            why = "under -CD the tutor speaks in full sentences: say it as a whole sentence"
        elif unknown and self.pending is not None:
            why = (f"another new word ({', '.join(map(repr, unknown))}) while the agent asks about "
                   f"{self.pending['word']!r}: answer its question first")
        elif unknown:
            return self._new_words(text, unknown)
        else:
            why = (f"the word {failed[0]!r} does not fit here" if failed
                   else "the turn does not parse here")
        t = _turn("T", text, False, note=why)
        self.turns.append(t)
        return [t], why

    def _old_clauses(self, before: DialogueContext) -> set[int]:
        """The clauses of ``before`` a turn after it does not add (their trees): +CD its
        clauses; -CD none, as every turn is parsed afresh (a restated sentence is the very
        same parse, not an old clause)."""
        return {id(c.tree) for c in before.clauses()} if self.cd else set()

    def _about_focus(self, before: DialogueContext, after: DialogueContext) -> set[str]:
        """The concepts the turn's new clauses predicate of the object in focus."""
        old = self._old_clauses(before)
        out: set[str] = set()
        for c in after.clauses():
            if id(c.tree) in old or c.question or not isinstance(c.semantics, RecordType):
                continue
            les: Lesson = lesson(c.semantics)
            out.update(les.positives)
            out.update(les.negatives)
        return out

    def _tutor_turn(self, text: str, chain: list[DialogueContext]) -> list[Turn]:
        before = self.ctx
        self.steps.attributes = self.categories
        move = tutor_move(_acts(chain), self.last, self._about_focus(before, chain[-1]),
                          self.categories)
        out = [self._commit("T", text, chain)]
        if move is not None:
            self.history = self.history + (("T", move),)
        self.steps.tutor_said(move)
        if isinstance(move, Next):
            self.done = True
            return out
        reply = self.steps.learner_turn(move, talked=True)
        if reply is not None:
            out += self._say(reply)
            if isinstance(self.last, Next):
                self.done = True
        elif move is None and not out[0]["note"]:
            out[0]["note"] = ("no move about the object: the turn asks, tells, confirms or "
                              "corrects nothing the agent can take up")
        if self.steps.settled:
            self.done = True
        return out

    # ------------------------------------------------------------ new words
    def _new_words(self, text: str, unknown: list[str]) -> tuple[list[Turn], str | None]:
        note = ", ".join(repr(w) for w in unknown)
        try:
            words = [check_word(w.lower()) for w in unknown]
        except VocabularyError as exc:
            t = _turn("T", text, False, note=f"unknown word {note}: {exc}")
            self.turns.append(t)
            return [t], t["note"]
        if len(words) > MAX_NEW_WORDS:
            t = _turn("T", text, False, note=f"too many new words at once ({note}): "
                      "teach them one or two at a time")
            self.turns.append(t)
            return [t], t["note"]
        vocab: Vocabulary = self.agent.vocabulary
        readings: list[tuple[str, DialogueContext]] = []
        for order in [None, *words]:
            grammar = str(self.agent.provisional_folder(words, order))
            ctx = self._context_in(grammar).turn("T", text)
            if ctx.turns[-1].ok:
                readings.append((order, ctx))
                claims = category_claims(ctx.turns[-1].semantics, words, vocab.attribute_class)
                if claims:
                    for w, c in claims:
                        self.agent.add_word(w, c)
                    self._replay()
                    return self._after_words(text, claims)
        if not readings:
            why = f"unknown word {note}: not in the lexicon, and the turn does not parse " \
                  "with it as a new attribute word"
            t = _turn("T", text, False, note=why)
            self.turns.append(t)
            return [t], why
        order, ctx = readings[0]
        word = words[0]
        hypotheses = uses(ctx.turns[-1].semantics, word, vocab.categories)
        told = _turn("T", text, False, note=f"new word {note}: the agent asks about it")
        self.turns.append(told)
        self.pending = {"text": text, "words": words, "order": order, "word": word,
                        "hypotheses": hypotheses, "tried": []}
        return [told, *self._ask_about_word()], None

    def _context_in(self, grammar: str) -> DialogueContext:
        ctx = self._fresh(grammar)
        for t in self.turns:
            if t["ok"]:
                after = _parsed(ctx, t["speaker"], t["text"])[-1]
                if after.turns[-1].ok:
                    ctx = after
        return ctx

    def _ask_about_word(self) -> list[Turn]:
        """The agent asks "is W a C ?" for the next category the turn suggested, else
        "what is W ?"."""
        p = self.pending
        assert p is not None
        vocab: Vocabulary = self.agent.vocabulary
        left = [c for c in p["hypotheses"] if c not in p["tried"]]
        word = p["word"]
        questions: list[tuple[str | None, RecordType]] = []
        if vocab.attribute_class is not None:
            questions += [(c, is_a_goal(word, c, vocab.attribute_class)) for c in left]
        questions.append((None, what_is_goal(word, vocab.categories[0])))
        self._replay()
        problems: list[str] = []
        for asking, goal in questions:  # the first question the grammar can put into words
            # "is W a C ?" is worded in the grammar where W is a value of C: there W
            # belongs to C's words' class, whose example utterances say "a C"
            grammar = str(self.agent.folder_with(word, asking)) if asking else self._grammar()
            try:
                gen = generate(goal, None, grammar=grammar, speaker="L",
                               full_sentences=True)
            except GrammarError as exc:
                problems.append(str(exc)[:200])
                continue
            p["asking"] = asking
            break
        else:
            raise LanguageError(f"the agent cannot ask about {word!r}: " + " | ".join(problems))
        words = [w for w in gen.words if w != "<rt>"]
        after = self.ctx.turn("L", " ".join(words))
        if not after.turns[-1].ok:
            raise LanguageError(f"the agent's question about {word!r} does not parse: {words}")
        return [self._commit("L", " ".join(words), after, note=f"asking about the new word {word!r}")]

    def _answer_about_word(self, text: str, chain: list[DialogueContext]) -> list[Turn]:
        """The tutor's answer to the agent's question about a new word."""
        p = self.pending
        assert p is not None
        before = self.ctx
        after = chain[-1]
        word, asking = p["word"], p.get("asking")
        old = self._old_clauses(before)
        vocab: Vocabulary = self.agent.vocabulary
        found: list[tuple[str, str]] = []
        for c in after.clauses():
            if id(c.tree) in old or c.question or "reject" in act_names(c.acts):
                continue
            found += [(word, cat) for w, cat in category_claims(
                c.semantics, [word, FOCUS_NAME], vocab.attribute_class)]
        acts = act_names(after.turns[-1].acts)
        if not found and asking and acts & {"accept", "ack"} and "reject" not in acts:
            found = [(word, asking)]
        if not found and word not in after.turns[-1].tokens and \
                not acts & {"accept", "ack", "reject"} and tutor_move(
                after.turns[-1].acts, self.last, self._about_focus(before, after),
                self.categories) is not None:
            # the tutor has moved on to the object itself: the word is left unlearned
            self.pending = None
            self._replay()
            again, _ = self.tutor(text)
            again[0]["note"] = (again[0]["note"] + "; " if again[0]["note"] else "") + \
                f"the agent leaves the word {word!r} unlearned"
            return again
        out = [self._commit("T", text, chain)]
        if not found:
            if asking:
                p["tried"].append(asking)
            return out + self._ask_about_word()
        w, category = found[0]
        self.agent.add_word(w, category)
        remaining = [x for x in p["words"] if x != w]
        original = p["text"]
        self.pending = None
        self._replay()
        if remaining:
            again, _ = self._new_words(original, remaining)
            return out + again
        again, _ = self.tutor(original)
        for t in again[:1]:
            t["note"] = (t["note"] + "; " if t["note"] else "") + "read again with the new word"
        return out + again

    def _after_words(self, text: str, claims: list[tuple[str, str]]) -> tuple[list[Turn], str | None]:
        """The turn that taught the words, read again now that they are known."""
        learned = ", ".join(f"{w} is a {c}" for w, c in claims)
        chain = _parsed(self.ctx, "T", text)
        if not chain[-1].turns[-1].ok:
            t = _turn("T", text, False, note=f"learned {learned}; the turn still does not parse")
            self.turns.append(t)
            return [t], t["note"]
        out = self._tutor_turn(text, chain)
        out[0]["note"] = f"new word: {learned} (added to the agent's lexicon)"
        return out, None

    # ------------------------------------------------------------ the end
    def finish(self, learn: Callable[[np.ndarray, tuple[Lesson, ...]], int]) -> int:
        """End the dialogue; the learner learns what it established (returns the number
        of classifier updates)."""
        if self.pending is not None:
            self.pending = None
            self._replay()
        self.done = True
        self.updates = learn(self.x, lessons_of(self.contexts, self.cd))
        return self.updates


def _parsed(ctx: DialogueContext, speaker: str, text: str) -> list[DialogueContext]:
    """The contexts after ``speaker`` says ``text``: one turn; or, when the whole does not
    parse but its words up to the one that fails do, two sentences said one after the
    other, the second from that word on ("this is not blue this is orange", as the
    study's -CD tutor says a correction); else the failed parse alone."""
    after = ctx.turn(speaker, text)
    tu = after.turns[-1]
    if tu.ok:
        return [after]
    i = next((k for k, ok in enumerate(tu.word_ok) if not ok), len(tu.tokens))
    if 0 < i < len(tu.tokens):
        first = ctx.turn(speaker, " ".join(tu.tokens[:i]))
        if first.turns[-1].ok:
            second = first.turn(speaker, " ".join(tu.tokens[i:]))
            if second.turns[-1].ok:
                return [first, second]
    return [after]


def _acts(chain: Sequence[DialogueContext]) -> tuple[SpeechAct, ...]:
    return tuple(a for c in chain for a in c.turns[-1].acts)


class DialogueOver(AppError):
    """A turn for a dialogue that has ended."""

    def __init__(self, dialogue: str) -> None:
        super().__init__(409, f"dialogue {dialogue} is over: start the next object")

