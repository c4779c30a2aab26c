"""Unification of record types up to relabelling, as question answering uses it.

A question is a record type with unrestricted fields where the answer goes (``c : colour``);
the scene (the visual context, or the dialogue context) is a more specific record type with
manifest values (``c1==red : colour``). Unifying them finds the relabelling that places the
question inside the scene, and reads the answer off the scene's values.

>>> from ttr.types import *
>>> COLOUR = BasicType("colour")
>>> scene = RecordType.of(("x1", Singleton(E, Const("o1"))),
...                       ("c1", Singleton(COLOUR, Const("red"))),
...                       ("p1", PType("colour_of", (Path.of("x1"), Path.of("c1")))),
...                       ("p2", PType("square", (Path.of("x1"),))))
>>> question = RecordType.of(("x", Singleton(E, Const("o1"))), ("c", COLOUR),
...                          ("p", PType("colour_of", (Path.of("x"), Path.of("c")))))
>>> u = unify(question, scene)
>>> dict(u.bindings)
{'x': Const(name='o1'), 'c': Const(name='red')}
>>> print(u.answer)
[x==o1 : e|c==red : colour|p==colour_of(x, c) : t]
>>> sorted(u.relabelling.items())
[('c', 'c1'), ('p', 'p1'), ('x', 'x1')]
>>> unify(RecordType.of(("x", E), ("p", PType("circle", (Path.of("x"),)))), scene) is None
True
"""

from __future__ import annotations

from collections.abc import Mapping

import attrs

from ttr._rewrite import Rewrite
from ttr.canonical import Canonicaliser, closed_term, path_heads
from ttr.relabelling import DEFAULT_BUDGET, find_relabelling
from ttr.types import (
    Application,
    Field,
    FunctionType,
    Lambda,
    Path,
    RecordType,
    Singleton,
    Term,
    Type,
)

__all__ = ["Unification", "rename_top_labels", "unify"]


@attrs.frozen
class Unification:
    """The result of :func:`unify`.

    - ``general_first``: ``True`` when the first argument was the general one (the
      question), ``False`` when the roles had to be swapped;
    - ``relabelling``: general label -> specific label;
    - ``bindings``: general label -> the value (a constant or functor application) that
      the specific record type gives it, for every general field whose label the specific
      side pins down; the answer to a wh-question is among the bindings of the fields the
      question left unrestricted (see ``unrestricted``);
    - ``unrestricted``: the general labels that were not manifest in the general type;
    - ``answer``: the general record type instantiated: its labels, with each field's type
      taken from the specific side (so manifest where the scene is); fields the specific
      side needs to state them that have no general counterpart are kept under their own
      labels (renamed apart if they clash), and so is a field whose general label a
      nested field of the same name would capture;
    - ``type``: the unified record type, the meet of both sides after relabelling, which,
      since the specific side is a subtype of the relabelled general one, is the specific
      side.
    """

    general_first: bool
    relabelling: Mapping[str, str] = attrs.field(eq=False)
    bindings: Mapping[str, Term] = attrs.field(eq=False)
    unrestricted: frozenset[str]
    answer: RecordType
    type: RecordType
    _key: tuple[frozenset[tuple[str, str]], frozenset[tuple[str, Term]]] = attrs.field(
        init=False, repr=False
    )

    def __attrs_post_init__(self) -> None:
        object.__setattr__(
            self,
            "_key",
            (frozenset(self.relabelling.items()), frozenset(self.bindings.items())),
        )


def unify(
    s: RecordType, t: RecordType, *, budget: int | None = DEFAULT_BUDGET
) -> Unification | None:
    """Unify two record types up to a one-to-one relabelling of the more general one.

    First ``s`` is taken as the general side (the question): a relabelling ``sigma`` of
    ``s``'s top-level labels is sought with ``t <= sigma(s)``
    (:func:`ttr.relabelling.find_relabelling`); failing that, the roles are swapped. ``None``
    when neither side fits inside the other (partial overlaps are not unified). Raises
    :class:`ttr.relabelling.RelabellingBudgetExceeded` when the search exceeds ``budget``.

    What a question-answering caller needs is in the result: the ``bindings`` of the
    question's unrestricted labels are the answer values, ``answer`` is the answered
    question as a record type (ready to be generated from), and ``relabelling`` says which
    scene fields were used.

    Laws (tests in ``tests/ttr/test_unify.py``): the specific side is a subtype of the
    relabelled general side, and (modulo relabelling) of ``answer``; ``answer`` is a
    subtype of the general side (modulo relabelling; with the same labels unless a nested
    label would capture one); unifying a record type with itself gives the identity.

    >>> from ttr.types import *
    >>> a = RecordType.of(("x", Singleton(E, Const("john"))), ("p", PType("run", (Path.of("x"),))))
    >>> u = unify(RecordType.of(("y", E)), a)
    >>> dict(u.bindings), u.general_first
    ({'y': Const(name='john')}, True)
    >>> unify(a, RecordType.of(("y", E))).general_first
    False
    """
    sigma = find_relabelling(t, s, budget=budget)
    if sigma is not None:
        return _result(s, t, sigma, True)
    sigma = find_relabelling(s, t, budget=budget)
    if sigma is not None:
        return _result(t, s, sigma, False)
    return None


def _result(
    general: RecordType, specific: RecordType, sigma: Mapping[str, str], general_first: bool
) -> Unification:
    side = Canonicaliser.of(specific)
    bindings: dict[str, Term] = {}
    for label in general.labels:
        v = closed_term(side.walk((), (sigma[label],)))
        if v is not None:
            bindings[label] = v
    unrestricted = frozenset(f.label for f in general.fields if not isinstance(f.type, Singleton))
    # the answer: the specific fields used, under the general labels, with what they read
    back = {v: k for k, v in sigma.items()}
    needed = set(back)
    frontier = list(needed)
    while frontier:
        label = frontier.pop()
        for head in _reads(specific.index[label]):
            if head in specific.index and head not in needed:
                needed.add(head)
                frontier.append(head)
    used_fields = [f for f in specific.fields if f.label in needed]
    inner = _nested_labels(used_fields)
    # a general label that a nested field of the same name would capture stays the scene's
    back = {k: v for k, v in back.items() if v == k or v not in inner}
    taken = set(back.values())
    mapping: dict[str, str] = {}
    for f in used_fields:
        if f.label in back:
            mapping[f.label] = back[f.label]
        else:
            new = f.label
            i = 1
            while new in taken or (new != f.label and new in inner):
                new = f"{f.label}_{i}"
                i += 1
            taken.add(new)
            mapping[f.label] = new
    answer = rename_top_labels(RecordType(tuple(used_fields)), mapping)
    return Unification(general_first, dict(sigma), bindings, unrestricted, answer, specific)


def _nested_labels(fields: list[Field]) -> set[str]:
    out: set[str] = set()
    stack: list[Type] = [f.type for f in fields]
    while stack:
        t = stack.pop()
        if isinstance(t, RecordType):
            out.update(t.labels)
            stack.extend(f.type for f in t.fields)
        elif isinstance(t, Singleton):
            stack.append(t.base)
    return out


def _reads(t: Type) -> frozenset[str]:
    return path_heads(t)


class _TopRenamer(Rewrite[frozenset[str]]):
    """Paths to renamed top-level labels follow them, unless a nested record type in
    between binds the label; function types, lambdas and applications are kept as they
    are. The context is the labels bound by the record types in between."""

    def __init__(self, mapping: Mapping[str, str]) -> None:
        self.mapping = mapping

    def rewrite_path(self, term: Path, bound: frozenset[str]) -> Term:
        head = term.labels[0]
        if head in self.mapping and head not in bound:
            return Path((self.mapping[head],) + term.labels[1:])
        return term

    def inside_record(self, t: RecordType, bound: frozenset[str]) -> frozenset[str]:
        return bound | frozenset(t.labels)

    def type(self, t: Type, bound: frozenset[str]) -> Type:
        if isinstance(t, FunctionType | Lambda | Application):
            return t
        return super().type(t, bound)


def rename_top_labels(t: RecordType, mapping: Mapping[str, str]) -> RecordType:
    """Rename the top-level labels of ``t`` (paths to them follow; a path captured by a
    nested field of the same label does not), through ptypes, singletons, nested record
    types, joins, meets, merges and lists; function types and lambdas are kept as they are.

    >>> from ttr.types import *
    >>> print(rename_top_labels(RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),)))), {"x": "y"}))
    [y : e|p==red(y) : t]
    """
    renamer = _TopRenamer(mapping)
    return RecordType(
        tuple(Field(mapping.get(f.label, f.label), renamer.type(f.type, frozenset())) for f in t)
    )
