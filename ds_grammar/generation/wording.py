r"""Wording preferences: which of the word sequences that reach a goal sounds most natural,
estimated from example utterances (:mod:`ds_grammar.grammar.corpus`).

A :class:`Wording` is a class-based 4-gram model (Brown et al. 1992) of the example
utterances. A word's *class* is read off the grammar: the names of its lexical entries'
templates (``red`` and ``blue`` share one, ``is`` and ``'s`` another), so what the examples
say of one colour holds for every word the grammar treats alike, and a word the examples
never use still has a probability. Utterances are padded with ``<s>`` and ended by
``</s>``; the probability of the word ``w`` after the words ``h`` is

    P(w | h) = P(C(w) | h) * P(w | C(w))

- whether the utterance ends (``C(w)`` is ``</s>``) is conditioned on the class of its
  first word and of its last (a question begun by its verb ends with "?", whatever came
  between), backing off to the last three classes; any other class on the last three
  classes alone, scaled to the probability the end leaves;
- every conditional distribution over classes is smoothed by *interpolated absolute
  discounting* (Ney, Essen and Kneser 1994): for a history ``h`` whose continuations were
  counted ``N(h c)`` times, ``N(h)`` in all, ``P(c | h) = (N(h c) - d(h c)) / N(h) +
  D(h) / N(h) * P(c | h')`` with ``d(h c) = min(N(h c), DISCOUNT)`` and ``D(h)`` the sum of
  the ``d(h c)``; ``h'`` is the next, shorter history (an unseen history is
  ``P(c | h')``), down to the uniform distribution over the grammar's classes, ``</s>``
  and ``<unk>`` (:data:`DISCOUNT`, :data:`ORDER`);
- the word within its class by add-one: ``P(w | C) = (n(w) + 1) / (n(C) + |C|)``, ``n``
  the counts in the examples, ``|C|`` the grammar's words of the class.

Example tokens the grammar does not know stand for the class ``<unk>``; a slot ``%name``
stands for each of its declared values (weighted equally: its count is shared among them).

A realisation ``w1 .. wn`` costs ``n + WEIGHT * S`` where ``S`` is its surprisal
``-log2 P(w1 .. wn </s>)`` in bits (:meth:`Wording.cost`): the generator's A* search ranks
by it, so of two realisations of one goal with as many words the more probable wins, and
one of more words wins when it is more probable by more than ``1 / WEIGHT`` bits a word
("this is a red square" against "this is red square"). Without example utterances every
word costs one: the shortest realisation wins, the lexicon's order breaks ties.

Laws (Hypothesis tests of the same names): ``probabilities_sum_to_one``: after any words
the probabilities of the grammar's words, ``</s>`` and an unknown word add up to one;
``cost_counts_words``: a realisation costs at least its number of words, and exactly that
without example utterances; ``prefix_costs_grow``: saying a word more never costs less
(what lets the A* search stop at the first solution nothing queued can undercut).

>>> from ds_grammar.grammar.corpus import corpus_of_text
>>> classes = {"this": "PRO", "it": "PRO", "is": "COP", "a": "DET", "red": "ADJ",
...            "blue": "ADJ", "square": "N", "circle": "N"}
>>> w = Wording.estimate(classes, corpus_of_text("this is a red square\nit is blue\n"
...                                              "it is a circle"))
>>> w.cost("this is a blue square".split()) < w.cost("this is blue square".split())
True
>>> w.cost("it is red".split()) < w.cost("red is it".split())
True
>>> Wording.estimate(classes, corpus_of_text("")).cost(["square", "is", "this"])
3.0
"""

from __future__ import annotations

import itertools
import math
from collections import Counter, defaultdict
from collections.abc import Iterator, Mapping, Sequence
from typing import Protocol

from ds_grammar.grammar.corpus import Corpus
from ttr.memo import Memo

__all__ = ["BOS", "DISCOUNT", "EOS", "ORDER", "UNKNOWN", "WEIGHT", "Named", "Wording",
           "word_classes"]

#: words per bit of surprisal: what a realisation's improbability costs against its length
WEIGHT = 0.5
#: the absolute discount of every seen n-gram count
DISCOUNT = 0.75
#: the model's order (4-grams)
ORDER = 4
BOS, EOS, UNKNOWN = "<s>", "</s>", "<unk>"

_History = tuple[str, ...]


class Named(Protocol):
    """A lexical entry as far as its class goes: its template's name."""

    @property
    def name(self) -> str: ...


def word_classes(lexicon: Mapping[str, Sequence[Named]]) -> dict[str, str]:
    """Each word's class: the names of its lexical entries' templates, sorted and joined by
    ``+`` (``name`` attributes, as :class:`~ds_grammar.engine.compiled.LexAction` has).

    >>> from types import SimpleNamespace as E
    >>> word_classes({"red": [E(name="VALUE"), E(name="ADJ")], "blue": [E(name="ADJ")]})
    {'red': 'ADJ+VALUE', 'blue': 'ADJ'}
    """
    return {w: "+".join(sorted({e.name for e in entries}))
            for w, entries in lexicon.items()}


class _Counts:
    """The class n-gram counts of one kind of history: per history, the counts of the
    classes after it, their total and (once asked) what discounting takes off them."""

    __slots__ = ("_discounted", "next", "total")

    def __init__(self) -> None:
        self.next: dict[_History, dict[str, float]] = {}
        self.total: dict[_History, float] = {}
        self._discounted: dict[_History, float] = {}

    def add(self, history: _History, c: str, weight: float) -> None:
        after = self.next.setdefault(history, {})
        after[c] = after.get(c, 0.0) + weight
        self.total[history] = self.total.get(history, 0.0) + weight

    def discounted(self, history: _History) -> float:
        """What the discount takes off the counts after ``history`` (:data:`DISCOUNT`
        each, or the whole count when it is smaller: a slot's share): the mass left to
        the shorter history."""
        d = self._discounted.get(history)
        if d is None:
            d = self._discounted[history] = sum(min(n, DISCOUNT)
                                                for n in self.next[history].values())
        return d


class Wording:
    """The wording preferences estimated from a corpus for a grammar whose words have
    ``classes`` (see the module docstring); :meth:`estimate` builds one."""

    def __init__(self, classes: Mapping[str, str], corpus: Corpus, weight: float = WEIGHT
                 ) -> None:
        self.corpus = corpus
        self.weight = weight if corpus else 0.0
        self._class = dict(classes)
        self._members = Counter(self._class.values())
        self._vocabulary = len(self._members) + 2  # the classes, </s> and <unk>
        # the histories of :meth:`_histories`: first and last class, then by length
        self._levels = [_Counts() for _ in range(ORDER + 1)]
        self._words: defaultdict[str, float] = defaultdict(float)  # counts in the examples
        self._in_class: defaultdict[str, float] = defaultdict(float)
        self._bits: Memo[tuple[str, ...], float] = Memo(200_000)
        for sequence, weight_ in self._sequences(corpus):
            first = sequence[0] if sequence else BOS
            padded = (BOS,) * (ORDER - 1) + sequence + (EOS,)
            for i in range(ORDER - 1, len(padded)):
                histories = self._histories(padded[:i], first if i >= ORDER else BOS)
                for counts, history in zip(self._levels, histories):
                    counts.add(history, padded[i], weight_)

    @classmethod
    def estimate(cls, classes: Mapping[str, str], corpus: Corpus, weight: float = WEIGHT
                 ) -> Wording:
        """The preferences of ``corpus`` for words of ``classes`` (:func:`word_classes`)."""
        return cls(classes, corpus, weight)

    # ------------------------------------------------------------ estimation
    def _token_classes(self, token: str, corpus: Corpus) -> list[tuple[str, float]]:
        """What a corpus token stands for: its class, or a slot's values' classes with
        their shares (counting the values as words, too); ``<unk>`` when unknown."""
        c = self._class.get(token)
        if c is not None:
            self._words[token] += 1
            self._in_class[c] += 1
            return [(c, 1.0)]
        values = [v for v in corpus.values(token) if v in self._class]
        if not values:
            return [(UNKNOWN, 1.0)]
        shares: defaultdict[str, float] = defaultdict(float)
        for v in values:
            self._words[v] += 1 / len(values)
            self._in_class[self._class[v]] += 1 / len(values)
            shares[self._class[v]] += 1 / len(values)
        return list(shares.items())

    def _sequences(self, corpus: Corpus) -> Iterator[tuple[tuple[str, ...], float]]:
        """Each utterance as class sequences with their weights (one, unless a slot's
        values fall in several classes)."""
        for utterance in corpus.utterances:
            options = [self._token_classes(t, corpus) for t in utterance]
            for combination in itertools.product(*options):
                weight = math.prod(w for _, w in combination)
                yield tuple(c for c, _ in combination), weight

    # ------------------------------------------------------------ probabilities
    @staticmethod
    def _histories(before: _History, first: str) -> list[_History]:
        """The histories counted: the first class and the last one (for the end of the
        utterance), then the last ``ORDER - 1`` classes, ..., none (``before`` padded)."""
        return [(first, *before[-1:]), *(before[len(before) - k:] if k else ()
                                        for k in range(ORDER - 1, -1, -1))]

    def _chain(self, c: str, levels: Sequence[_Counts], histories: Sequence[_History]
               ) -> float:
        """Interpolated absolute discounting down ``levels`` (most specific first) to the
        uniform distribution."""
        p = 1.0 / self._vocabulary
        for counts, history in zip(reversed(levels), reversed(histories)):
            after = counts.next.get(history)
            if after:
                total = counts.total[history]
                n = after.get(c, 0.0)
                p = (n - min(n, DISCOUNT)) / total + counts.discounted(history) / total * p
        return p

    def class_probability(self, c: str, before: Sequence[str] = ()) -> float:
        """``P(c | before)`` for a class ``c`` (or :data:`EOS`): the end of the utterance
        by the first word's class and the last one, backing off to the last three; any
        other class by the last three, scaled to what the end leaves."""
        padded = tuple(self._class_of(x) for x in (BOS,) * (ORDER - 1) + tuple(before))
        histories = self._histories(padded, self._class_of(before[0]) if before else BOS)
        end = self._chain(EOS, self._levels, histories)
        if c == EOS:
            return end
        plain_end = self._chain(EOS, self._levels[1:], histories[1:])
        return (1.0 - end) * self._chain(c, self._levels[1:], histories[1:]) / (1.0 - plain_end)

    def _class_of(self, word: str) -> str:
        if word in (BOS, EOS):
            return word
        return self._class.get(word, UNKNOWN)

    def probability(self, word: str, before: Sequence[str] = ()) -> float:
        """``P(word | before)``: after its first word and its last three (``before``
        padded with ``<s>``); ``word`` is a word of the grammar or :data:`EOS`.

        >>> from ds_grammar.grammar.corpus import corpus_of_text
        >>> w = Wording.estimate({"a": "DET", "square": "N"}, corpus_of_text("a square"))
        >>> w.probability("a") > w.probability("square")
        True
        """
        c = self._class_of(word)
        p = self.class_probability(c, before)
        if word == EOS:
            return p
        n = self._members.get(c, 0)
        return p * (self._words.get(word, 0.0) + 1) / (self._in_class.get(c, 0.0) + max(n, 1))

    def bits(self, word: str, before: Sequence[str] = ()) -> float:
        """The surprisal ``-log2 P(word | before)`` in bits (memoised by what it depends
        on: the first word and the last ``ORDER - 1``)."""
        tail = tuple(before[-(ORDER - 1):])
        key = (before[0] if before else BOS, *(BOS,) * (ORDER - 1 - len(tail)), *tail, word)
        hit = self._bits.get(key)
        if hit is None:
            context = tuple(before) if len(before) <= ORDER else (before[0], *tail)
            hit = self._bits.put(key, -math.log2(self.probability(word, context)))
        return hit

    # ------------------------------------------------------------ costs
    def step(self, before: Sequence[str], word: str) -> float:
        """What saying ``word`` after ``before`` costs: one, plus :data:`WEIGHT` per bit."""
        return 1.0 + (self.weight * self.bits(word, before) if self.weight else 0.0)

    def end(self, words: Sequence[str]) -> float:
        """What ending the utterance after ``words`` costs (:data:`WEIGHT` per bit)."""
        return self.weight * self.bits(EOS, words) if self.weight else 0.0

    def cost(self, words: Sequence[str]) -> float:
        """A realisation's cost: its words, plus :data:`WEIGHT` per bit of its surprisal."""
        ws = list(words)
        return sum(self.step(ws[:i], w) for i, w in enumerate(ws)) + self.end(ws)

    def dispreference(self, words: Sequence[str]) -> float:
        """The cost beyond the number of words (0 without example utterances)."""
        return self.cost(words) - len(words)
