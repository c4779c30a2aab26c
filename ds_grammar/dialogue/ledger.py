"""What a dialogue has jointly established, kept clause by clause as the dialogue goes.

A :class:`Ledger` is an immutable value: the established parts, newest last, and the
label counters that give each new part labels no earlier part uses. :meth:`Ledger.step`
reads one more clause of the dialogue (in order) and returns the next ledger, in time and
space proportional to that clause, so a dialogue of any length costs the same per turn:

- a question, or an unfinished clause, establishes nothing;
- a clause with nothing but the particle ("yes.", "ok.") establishes nothing; a bare
  rejection (act ``reject``: "no." with nothing to negate) withdraws the part established
  last;
- any other clause establishes its content, its labels renamed once to fresh ones (they
  stay the same from turn to turn).

:meth:`Ledger.record_type` is the agreed record type (the newest part keeps its ``head``;
the older parts without it), :meth:`Ledger.since` what changed between two ledgers.

Law (a Hypothesis test of the same name): ``stepped_ledger_is_combined``: the record type
of the ledger stepped through a dialogue's clauses is, up to relabelling, what
:func:`~ds_grammar.dialogue.context.combine` makes of the parts
:meth:`~ds_grammar.dialogue.context.DialogueContext.established` lists.

>>> from ttr.parse import parse
>>> red = Established(parse("[x==red : e|p==color(x) : t|head==x : e]"))
>>> this = Established(parse("[x==this : e|e==eq : es|head==e : es]"))
>>> print(Ledger().push(red).push(this).record_type())
[x2==this : e|e1==eq : es|head==e1 : es|x1==red : e|p1==color(x1) : t]
>>> print(Ledger().push(red).pop().record_type())
[]
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import attrs

from ds_grammar.engine.chain import Chain
from ttr.relabel import prefix_of, relabel
from ttr.types import Field, Path, RecordType, Type

__all__ = ["SOURCES", "Established", "Ledger", "mentions_head", "replay"]

HEAD = "head"


SOURCES = 32
"""How many of the parts pushed last keep what they came from (:meth:`Ledger.source`)."""


@attrs.frozen(eq=False)
class Established:
    """One established part: the content as the clause gave it, and what it is shown as
    (``content`` with labels no earlier part uses; set by :meth:`Ledger.push`)."""

    semantics: Type
    content: Type | None = None
    source: Any = None
    """What the part came from (the dialogue's clause), for the caller. A ledger keeps
    it apart (:meth:`Ledger.source`): the parts in a ledger have none."""


_RECENT: Chain[tuple[Established, Any]] = Chain(window=SOURCES)


@attrs.frozen(eq=False)
class Ledger:
    """The parts established so far (newest last), the label counters, and what the
    parts pushed last came from (``recent``: at least :data:`SOURCES` of them; an older
    part keeps its content only, so a ledger costs its contents, not their clauses)."""

    parts: Chain[Established] = Chain()
    counters: tuple[tuple[str, int], ...] = ()
    recent: Chain[tuple[Established, Any]] = _RECENT

    def source(self, part: Established) -> Any:
        """What ``part`` (one of :attr:`parts`) came from, while it is one of the parts
        pushed last; None for an older one."""
        for p, src in reversed(self.recent):
            if p is part:
                return src
        return None

    def push(self, part: Established) -> Ledger:
        """``part`` established: its labels renamed to fresh ones (``head`` kept); what it
        came from is kept apart (:meth:`source`)."""
        counters = dict(self.counters)
        sem = part.semantics
        content: Type = sem
        if isinstance(sem, RecordType):
            mapping: dict[str, str] = {}
            for f in sem.fields:
                if f.label != HEAD and f.label not in mapping:
                    prefix = prefix_of(f.label)
                    counters[prefix] = counters.get(prefix, 0) + 1
                    mapping[f.label] = f"{prefix}{counters[prefix]}"
            content = relabel(sem, mapping)
        shown = Established(sem, content)
        recent = self.recent + ((shown, part.source),) if part.source is not None else self.recent
        return Ledger(self.parts + (shown,), tuple(sorted(counters.items())), recent)

    def pop(self) -> Ledger:
        """The part established last withdrawn (labels are not reused)."""
        if not self.parts:
            return self
        rest = self.parts.rest if self.parts.rest is not None else Chain()
        return Ledger(rest, self.counters, self.recent)

    def established(self) -> list[Established]:
        """The parts, oldest first."""
        return list(self.parts)

    def record_type(self) -> RecordType:
        """The agreed record type: every part's fields, the newest first and the only
        one keeping its ``head`` (older parts lose ``head`` and what reads it)."""
        fields: list[Field] = []
        for k, part in enumerate(reversed(self.parts)):
            content = part.content if part.content is not None else part.semantics
            if not isinstance(content, RecordType):
                if k == 0:
                    fields.append(Field("content", content))
                continue
            fields.extend(f for f in content.fields
                          if k == 0 or (f.label != HEAD and not mentions_head(f.type)))
        return RecordType(tuple(fields))

    def since(self, before: Ledger) -> tuple[tuple[Established, ...], tuple[Established, ...]]:
        """What changed from ``before`` to this ledger: the parts established since (oldest
        first) and those withdrawn since (oldest first). Costs the number of changes."""
        a: Chain[Established] | None = self.parts
        b: Chain[Established] | None = before.parts
        added: list[Established] = []
        gone: list[Established] = []
        while a is not None and b is not None and len(a) > len(b):
            added.append(a.last)
            a = a.rest
        while a is not None and b is not None and len(b) > len(a):
            gone.append(b.last)
            b = b.rest
        while a is not None and b is not None and a is not b and len(a):
            if a.last is b.last or _same(a.last, b.last):
                a, b = a.rest, b.rest
                continue
            added.append(a.last)
            gone.append(b.last)
            a, b = a.rest, b.rest
        return tuple(reversed(added)), tuple(reversed(gone))


def _same(a: Established, b: Established) -> bool:
    """The same part established again (its clause read once more from the same ledger:
    the same content, labels included), whether or not a memo gave the same object."""
    return a.content is not None and a.content == b.content and str(a.content) == str(b.content)


def mentions_head(t: Any) -> bool:
    """Does a type or term read a path starting at ``head`` (through singleton values,
    predicate arguments and bases; a record type inside is not searched)?"""
    if isinstance(t, Path):
        return t.labels[:1] == (HEAD,)
    for name in ("value", "args", "base"):
        v = getattr(t, name, None)
        if v is None:
            continue
        if isinstance(v, tuple):
            if any(mentions_head(x) for x in v):
                return True
        elif mentions_head(v):
            return True
    return False


def replay(parts: Sequence[Type]) -> Ledger:
    """A ledger with ``parts`` established in order (tests and examples)."""
    ledger = Ledger()
    for p in parts:
        ledger = ledger.push(Established(p))
    return ledger
