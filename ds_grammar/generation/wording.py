r"""Wording preferences: which of the word sequences that reach a goal sounds most natural,
estimated from example utterances (:mod:`ds_grammar.grammar.corpus`).

A :class:`Wording` is a class-based trigram model (Brown et al. 1992) of the example
utterances. A word's *class* is read off the grammar: the names of its lexical entries'
templates (``red`` and ``blue`` share one, ``is`` and ``'s`` another), so what the examples
say of one colour holds for every word the grammar treats alike, and a word the examples
never use still has a probability. The probability of the word ``w`` after ``u v`` is

    P(w | u v) = P(C(w) | C(u) C(v)) * P(w | C(w))

(sentences padded with two ``<s>`` and ended by ``</s>``), with

- the class trigram smoothed by *interpolated absolute discounting* (Ney, Essen and Kneser
  1994), :data:`DISCOUNT` subtracted from every seen count at each order: for a history
  ``h`` seen ``N(h)`` times followed by ``T(h)`` distinct classes,
  ``P(c | h) = max(N(h c) - D, 0) / N(h) + D T(h) / N(h) * P(c | h')``, ``h'`` the history
  one class shorter (an unseen history is ``P(c | h')``), down to the uniform distribution
  over the grammar's classes, ``</s>`` and ``<unk>``;
- the word within its class by add-one: ``P(w | C) = (n(w) + 1) / (n(C) + |C|)``.

Example tokens the grammar does not know stand for the class ``<unk>``; a slot ``%name``
stands for each of its declared values (weighted equally: its count is shared among them).

A realisation ``w1 .. wn`` costs ``n + WEIGHT * S`` where ``S`` is its surprisal
``-log2 P(w1 .. wn </s>)`` in bits (:meth:`Wording.cost`): the generator's A* search ranks by
it, so of two realisations of one goal the more probable wins, by :data:`WEIGHT` word per
bit. A sentence of *more* words wins only when it is much more probable ("this is a red
square" against "this is red square"). Without example utterances every word costs one:
the shortest realisation wins, the lexicon's order breaks ties.

Laws (Hypothesis tests of the same names): ``probabilities_sum_to_one``: after any
history the probabilities of the grammar's words and ``</s>`` add up to one;
``cost_counts_words``: a realisation costs at least its number of words, and exactly that
without example utterances.

>>> from ds_grammar.grammar.corpus import corpus_of_text
>>> classes = {"this": "pro", "it": "pro", "is": "cop", "a": "det", "red": "adj",
...            "blue": "adj", "square": "noun"}
>>> w = Wording.estimate(classes, corpus_of_text("this is a red square\nit is blue"))
>>> w.cost(["this", "is", "a", "blue", "square"]) < w.cost(["this", "is", "blue", "square"])
True
>>> Wording.estimate(classes, corpus_of_text("")).cost(["square", "is", "this"])
3.0
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from collections.abc import Iterator, Mapping, Sequence

from ds_grammar.grammar.corpus import Corpus
from ttr.memo import Memo

__all__ = ["BOS", "DISCOUNT", "EOS", "ORDER", "UNKNOWN", "WEIGHT", "Wording", "word_classes"]

#: words per bit of surprisal: what a realisation's improbability costs against its length
WEIGHT = 0.5
#: the absolute discount of every seen n-gram count
DISCOUNT = 0.75
#: the model's order (4-grams)
ORDER = 4
BOS, EOS, UNKNOWN = "<s>", "</s>", "<unk>"

_History = tuple[str, ...]


def word_classes(lexicon: Mapping[str, Sequence[object]]) -> dict[str, str]:
    """Each word's class: the names of its lexical entries' templates, sorted and joined by
    ``+`` (``name`` attributes, as :class:`~ds_grammar.engine.compiled.LexAction` has).

    >>> from types import SimpleNamespace as E
    >>> word_classes({"red": [E(name="concept"), E(name="adj")], "blue": [E(name="adj")]})
    {'red': 'adj+concept', 'blue': 'adj'}
    """
    return {w: "+".join(sorted({str(getattr(e, "name")) for e in entries}))
            for w, entries in lexicon.items()}


class _Counts:
    """The class n-gram counts of one history length: per history, the counts of the
    classes after it, their total and how many distinct classes were seen."""

    __slots__ = ("next", "total", "types")

    def __init__(self) -> None:
        self.next: dict[_History, dict[str, float]] = {}
        self.total: dict[_History, float] = {}
        self.types: dict[_History, int] = {}

    def add(self, history: _History, c: str, weight: float) -> None:
        after = self.next.setdefault(history, {})
        if c not in after:
            self.types[history] = self.types.get(history, 0) + 1
        after[c] = after.get(c, 0.0) + weight
        self.total[history] = self.total.get(history, 0.0) + weight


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
        self._orders = [_Counts() for _ in range(ORDER)]
        self._words: Counter[str] = Counter()
        self._in_class: Counter[str] = Counter()
        self._bits: Memo[tuple[str, str, str], float] = Memo(200_000)
        for sequence, weight_ in self._sequences(corpus):
            padded = (BOS,) * (ORDER - 1) + sequence + (EOS,)
            for i in range(ORDER - 1, len(padded)):
                for k, counts in enumerate(self._orders):
                    counts.add(padded[i - k:i], padded[i], weight_)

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
        shares: Counter[str] = Counter()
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
    def _class_probability(self, c: str, history: _History) -> float:
        lower = 1.0 / self._vocabulary if not history else \
            self._class_probability(c, history[1:])
        counts = self._orders[len(history)]
        after = counts.next.get(history)
        if not after:
            return lower
        total = counts.total[history]
        seen = max(after.get(c, 0.0) - DISCOUNT, 0.0) / total
        return seen + DISCOUNT * counts.types[history] / total * lower

    def _class_of(self, word: str) -> str:
        if word in (BOS, EOS):
            return word
        return self._class.get(word, UNKNOWN)

    def probability(self, word: str, before: Sequence[str] = ()) -> float:
        """``P(word | the last two words of before)`` (``before`` padded with ``<s>``);
        ``word`` is a word of the grammar or :data:`EOS`.

        >>> from ds_grammar.grammar.corpus import corpus_of_text
        >>> w = Wording.estimate({"a": "det", "square": "noun"}, corpus_of_text("a square"))
        >>> w.probability("a") > w.probability("square")
        True
        """
        history = tuple(self._class_of(x) for x in
                        ((BOS,) * (ORDER - 1) + tuple(before))[len(before):][-(ORDER - 1):])
        c = self._class_of(word)
        p = self._class_probability(c, history)
        if word == EOS:
            return p
        n = self._members.get(c, 0)
        return p * (self._words.get(word, 0.0) + 1) / (self._in_class.get(c, 0.0) + max(n, 1))

    def bits(self, word: str, before: Sequence[str] = ()) -> float:
        """The surprisal ``-log2 P(word | before)`` (memoised by the last two words)."""
        tail = tuple(before[-(ORDER - 1):])
        key = ((BOS,) * (ORDER - 1 - len(tail)) + tail + (word,))
        hit = self._bits.get(key)  # type: ignore[arg-type]
        if hit is None:
            hit = self._bits.put(key, -math.log2(self.probability(word, tail)))  # type: ignore[arg-type]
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
