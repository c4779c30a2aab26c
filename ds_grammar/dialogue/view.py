r"""The agreed record type as a person follows it: turn by turn, what was added and what
retracted, with labels that stay the same from turn to turn.

:meth:`DialogueContext.agreed` renames every clause's labels apart each time it is asked
(the labels of a field can change from one turn to the next). An :class:`AgreedView`
remembers how each established clause was first shown: a new clause is renamed apart
from every label shown before in the dialogue, and keeps those labels while it stays
established. :meth:`AgreedView.after` gives the next view and the :class:`AgreedDiff` of
the turn: the clauses it established (``added``) and those it withdrew (``retracted``),
each as the record type of its fields (``head`` left out).

Laws (Hypothesis tests of the same names): ``shown_agreed_is_the_agreed``: the shown
record type is the context's agreed record type up to relabelling;
``shown_labels_are_stable``: a field shown after a turn is shown with the same label
after the next one, unless that turn retracted it.

>>> from ds_grammar.dialogue.context import DialogueContext
>>> ctx = DialogueContext.new().turn("T", "is this red?")
>>> view, diff = AgreedView().after(ctx)
>>> diff.added, diff.retracted
((), ())
>>> view, diff = view.after(ctx.turn("L", "yes."))
>>> print(*diff.added)
[x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]
"""

from __future__ import annotations

from collections.abc import Sequence

import attrs

from ds_grammar.dialogue.context import DialogueContext, combine
from ttr.alpha import alpha_equivalent
from ttr.relabel import names, relabel_apart
from ttr.types import Field, RecordType, Type

__all__ = ["AgreedDiff", "AgreedView"]


@attrs.frozen
class AgreedDiff:
    """What one turn changed in the agreed record type, in the labels shown: the clauses
    established and withdrawn, each as the record type of its fields (no ``head``)."""

    added: tuple[RecordType, ...]
    retracted: tuple[RecordType, ...]
    agreed: RecordType

    @property
    def changed(self) -> bool:
        return bool(self.added or self.retracted)

    @property
    def added_fields(self) -> tuple[Field, ...]:
        return tuple(f for t in self.added for f in t.fields)

    @property
    def retracted_fields(self) -> tuple[Field, ...]:
        return tuple(f for t in self.retracted for f in t.fields)


def _fields(t: Type) -> RecordType:
    fields = t.fields if isinstance(t, RecordType) else (Field("content", t),)
    return RecordType(tuple(f for f in fields if f.label != "head"))


@attrs.frozen
class AgreedView:
    """How each established part is shown (by the part, one of
    :meth:`~ds_grammar.dialogue.context.DialogueContext.established`) and every label
    shown so far in the dialogue."""

    shown: tuple[tuple[object, Type], ...] = ()
    used: frozenset[str] = frozenset()

    def after(self, ctx: DialogueContext) -> tuple[AgreedView, AgreedDiff]:
        """The view after the context's last turn, and what that turn changed.

        A clause whose tree changed but whose content is the same up to relabelling (the
        parse of a later turn can re-read an earlier clause) keeps the labels it was shown
        with."""
        before = dict(self.shown)
        keyed: list[tuple[object, Type]] = [(part, part.semantics) for part in ctx.established()]
        keys = {k for k, _ in keyed}
        unclaimed = [(k, t) for k, t in self.shown if k not in keys]
        used = self.used
        now: list[tuple[object, Type]] = []
        added: list[RecordType] = []
        for key, semantics in keyed:
            shown = before.get(key)
            if shown is None:
                same = next((i for i, (_, t) in enumerate(unclaimed)
                             if alpha_equivalent(t, semantics)), None)
                if same is not None:
                    shown = unclaimed.pop(same)[1]
                else:
                    shown = relabel_apart(semantics, used)
                    used = used | names(shown)
                    added.append(_fields(shown))
            now.append((key, shown))
        retracted = [_fields(t) for _, t in unclaimed]
        agreed = combine([t for _, t in now])
        return (AgreedView(tuple(now), used),
                AgreedDiff(tuple(added), tuple(retracted), agreed))

    @classmethod
    def replay(cls, contexts: Sequence[DialogueContext]) -> AgreedView:
        """The view after each of ``contexts`` in turn (a dialogue's contexts, in order)."""
        view = cls()
        for ctx in contexts:
            view, _ = view.after(ctx)
        return view
