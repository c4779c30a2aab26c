"""New words taught in dialogue: reading what a word the agent has never heard is used as,
the goals of the agent's questions about it, and what the tutor's answer says.

A tutor turn with a word the lexicon lacks ("this is a pink square") is parsed again with
the word given every reading it might have (:meth:`Vocabulary.provisional_lines`: a value
of each category, or a new category's word). What the parse then says decides the agent's
move, all read off the record type:

- "W is a C" (``W`` the subject, ``C`` an attribute noun: ``x==W : e`` ... ``pred==C(y) :
  cn|attr(pred)``) states the category: the agent adds W to its lexicon at once;
- W used as a value of one category C ("a pink square": ``pink(x)|color(p)``): the agent
  asks "is W a C ?";
- anything else: it asks "what is W ?".

The questions are goal record types (:func:`is_a_goal`, :func:`what_is_goal`) for the
grammar's generator: copula clauses as the study's goals build them
(:func:`tutoring.goals.copula`), ``question`` on the questioned part.

>>> print(is_a_goal("pink", "color", "attr"))  # doctest: +ELLIPSIS
[xs==pink : e|pc==color(xs) : t|o : e|pn==color(o) : cn|pa==attr(pn) : t|e==eq : es|...|pq==question(e) : t]
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ttr import CN, Apply, Const, E, Field, Path, PType, RecordType, Singleton, Type
from tutoring.goals import copula

__all__ = ["category_claims", "is_a_goal", "uses", "what_is_goal"]

_QUESTION, _SUBJ, _OBJ = "question", "subj", "obj"


def _p(pred: str, *labels: str) -> PType:
    return PType(pred, tuple(Path.of(x) for x in labels))


def is_a_goal(word: str, category: str, attribute_class: str) -> RecordType:
    """"is W a C ?": W as a value of C, the subject; an attribute noun C the object."""
    fields = [Field("xs", Singleton(E, Const(word))), Field("pc", _p(category, "xs")),
              Field("o", E), Field("pn", Singleton(CN, Apply(category, (Path.of("o"),)))),
              Field("pa", _p(attribute_class, "pn"))]
    return RecordType((*copula(fields, "xs", "o").fields, Field("pq", _p(_QUESTION, "e"))))


def what_is_goal(word: str, category: str) -> RecordType:
    """"what is W ?" (W read, for the words, as a value of ``category``)."""
    fields = [Field("pq", _p(_QUESTION, "o")), Field("o", E),
              Field("xs", Singleton(E, Const(word))), Field("pc", _p(category, "xs"))]
    return copula(fields, "xs", "o")


# ------------------------------------------------------------------ reading parses
def _fields(t: Type) -> tuple[Field, ...]:
    return t.fields if isinstance(t, RecordType) else ()


def _arg(t: PType, i: int = 0) -> str | None:
    if len(t.args) > i and isinstance(t.args[i], Path):
        return t.args[i].labels[0]  # type: ignore[union-attr]
    return None


def category_claims(rt: Type, words: Iterable[str], attribute_class: str | None
                    ) -> list[tuple[str, str]]:
    """``(W, C)`` for every "W is a C" in ``rt`` with W one of ``words``: W the subject
    of a copula clause whose object is an attribute noun C (of ``attribute_class``)."""
    if attribute_class is None:
        return []
    wanted = set(words)
    fs = _fields(rt)
    by_label = {f.label: f for f in fs}
    nouns: dict[str, str] = {}  # the object's label -> C
    for f in fs:
        if isinstance(f.type, PType) and f.type.pred == attribute_class:
            noun = by_label.get(_arg(f.type) or "")
            if noun is not None and isinstance(noun.type, Singleton) and \
                    isinstance(noun.type.value, Apply) and noun.type.value.args:
                (x,) = noun.type.value.args[:1]
                if isinstance(x, Path):
                    nouns[x.labels[0]] = noun.type.value.functor
    out: list[tuple[str, str]] = []
    subjects = {_arg(f.type, 0): _arg(f.type, 1) for f in fs
                if isinstance(f.type, PType) and f.type.pred == _SUBJ}
    objects = {_arg(f.type, 0): _arg(f.type, 1) for f in fs
               if isinstance(f.type, PType) and f.type.pred == _OBJ}
    for event, subject in subjects.items():
        obj = objects.get(event)
        s = by_label.get(subject or "")
        if obj in nouns and s is not None and isinstance(s.type, Singleton) and \
                isinstance(s.type.value, Const) and s.type.value.name in wanted:
            out.append((s.type.value.name, nouns[obj]))  # type: ignore[index]
    return out


def uses(rt: Type, word: str, categories: Sequence[str]) -> list[str]:
    """The categories ``word`` is used as a value of in ``rt`` (``x==W : e|C(x)``,
    ``p==W(x) : t|C(p)``, ``pred==W(x) : cn|C(pred)``)."""
    fs = _fields(rt)
    mine: set[str] = set()
    for f in fs:
        t = f.type
        if isinstance(t, Singleton) and (
                (isinstance(t.value, Const) and t.value.name == word)
                or (isinstance(t.value, Apply) and t.value.functor == word)) or isinstance(t, PType) and t.pred == word:
            mine.add(f.label)
    found = [c for c in categories for f in fs
             if isinstance(f.type, PType) and f.type.pred == c and _arg(f.type) in mine]
    return list(dict.fromkeys(found))


