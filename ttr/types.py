"""The closed set of TTR types, terms and fields.

Every value here is immutable (attrs ``frozen``) with structural equality and hashing. A
record type's equality is by meaning: two record types with the same fields in another order
are equal (order is kept only because dependent fields read earlier labels).

Terms (what a manifest field or a ptype argument holds):

- :class:`Const` - an individual constant (``john``, ``o1``, ``eq``);
- :class:`Path` - a reference to a field by labels (``x``, ``R.head``, ``r.l1.l2``);
- :class:`Apply` - a functor applied to terms (``shape(x11)`` in ``pred1==shape(x11) : cn``).

Types (the closed set every operation dispatches over, see :data:`Type`):

- :class:`BasicType` (``e``, ``t``, ``es``, ``cn``, ``Ind``), :class:`PType` (``red(x)``),
  :class:`Singleton` (a manifest field's type, DyLan ``x==john : e``),
- :class:`RecordType` of :class:`Field` s, :class:`FunctionType`, :class:`Lambda` abstracts
  over record types with :class:`Var` s for their bound record, unevaluated :class:`MergeType`
  (DyLan ``R ++ [...]``), :class:`ListType`, :class:`MeetType`, :class:`JoinType`
  (DyLan ``(A||B)``), :class:`Top` and :class:`Bottom`.

``str()`` of every value is DyLan's notation and Jupyter shows LaTeX (both installed by
:mod:`ttr.display` when the package is imported).

>>> rt = RecordType.of(("x", Singleton(BasicType("e"), Const("john"))),
...                    ("p", PType("man", (Path.of("x"),))))
>>> rt.labels
('x', 'p')
>>> rt.get("p")
PType(pred='man', args=(Path(labels=('x',)),))
>>> str(rt)
'[x==john : e|p==man(x) : t]'
>>> rt == RecordType.of(("p", PType("man", (Path.of("x"),))),
...                     ("x", Singleton(BasicType("e"), Const("john"))))
True
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from typing import ClassVar, TypeAlias

import attrs

from ttr.errors import TTRError

__all__ = [
    "BOTTOM",
    "CN",
    "ES",
    "TERM_CLASSES",
    "TOP",
    "TYPE_CLASSES",
    "Application",
    "Apply",
    "BasicType",
    "Bottom",
    "Const",
    "E",
    "Field",
    "FunctionType",
    "JoinType",
    "Lambda",
    "ListType",
    "MeetType",
    "MergeType",
    "PType",
    "Path",
    "RecordType",
    "Singleton",
    "T",
    "Term",
    "Top",
    "Type",
    "Var",
]


# ---------------------------------------------------------------------------------- terms


@attrs.frozen
class Const:
    """An individual constant: ``john``, ``o1``, ``eq``."""

    name: str


@attrs.frozen
class Path:
    """A path to a field: ``x`` is ``Path(("x",))``, ``R.head`` is ``Path(("R", "head"))``.

    The first label names a field of an enclosing record type (the nearest one that has it)
    or the variable of an enclosing :class:`Lambda`.
    """

    labels: tuple[str, ...]

    @classmethod
    def of(cls, dotted: str) -> Path:
        """``Path.of("r.l1.l2") == Path(("r", "l1", "l2"))``."""
        return cls(tuple(dotted.split(".")))

    @property
    def head(self) -> str:
        return self.labels[0]


@attrs.frozen
class Apply:
    """A functor applied to terms, as a manifest value: ``shape(x11)``."""

    functor: str
    args: tuple[Term, ...]


Term: TypeAlias = Const | Path | Apply

# ---------------------------------------------------------------------------------- types


@attrs.frozen
class BasicType:
    """A declared basic type: ``e`` (entities), ``t`` (propositions), ``es`` (events)..."""

    name: str


@attrs.frozen
class PType:
    """A predicate type ``pred(a1, ..., an)``; its arguments are terms, usually paths.

    DyLan writes a ptype field as ``p==red(x) : t``; in TTR it is the field ``p : red(x)``.
    """

    pred: str
    args: tuple[Term, ...]


@attrs.frozen
class Singleton:
    """The singleton type ``base_value``: only ``value`` (of type ``base``) witnesses it.

    A manifest field ``x==john : e`` is the field ``x : Singleton(e, john)``; with a path as
    its value (``head==x : e``) it is a dependent manifest field.
    """

    base: Type
    value: Term


@attrs.frozen(cache_hash=True)
class Field:
    """One field ``label : type`` of a record type."""

    label: str
    type: Type


def _index(fields: tuple[Field, ...]) -> Mapping[str, Type]:
    index: dict[str, Type] = {}
    for f in fields:
        if f.label in index:
            raise TTRError(f"duplicate label {f.label!r} in record type")
        index[f.label] = f.type
    return index


@attrs.frozen(cache_hash=True)
class RecordType:
    """A record type: fields with distinct labels, kept in order, equal by meaning.

    >>> RecordType.EMPTY
    RecordType(fields=())
    >>> str(RecordType.EMPTY)
    '[]'
    """

    fields: tuple[Field, ...] = attrs.field(eq=frozenset)
    _by_label: Mapping[str, Type] | None = attrs.field(
        init=False, default=None, eq=False, repr=False)
    """Label -> type, built when first asked for (many record types are only read whole)."""

    EMPTY: ClassVar[RecordType]

    def __attrs_post_init__(self) -> None:
        fields = self.fields
        if len(fields) > 1 and len({f.label for f in fields}) != len(fields):
            _index(fields)  # raises: a label is repeated

    def _built(self) -> Mapping[str, Type]:
        index = self._by_label
        if index is None:
            index = _index(self.fields)
            object.__setattr__(self, "_by_label", index)
        return index

    @classmethod
    def of(cls, *pairs: tuple[str, Type]) -> RecordType:
        """Build from ``(label, type)`` pairs in order."""
        return cls(tuple(Field(label, type_) for label, type_ in pairs))

    @classmethod
    def from_fields(cls, fields: Iterable[Field]) -> RecordType:
        return cls(tuple(fields))

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(f.label for f in self.fields)

    @property
    def index(self) -> Mapping[str, Type]:
        """Label -> type, for O(1) lookups."""
        index = self._by_label
        return index if index is not None else self._built()

    def get(self, label: str) -> Type | None:
        index = self._by_label
        return (index if index is not None else self._built()).get(label)

    def __contains__(self, label: object) -> bool:
        index = self._by_label
        return label in (index if index is not None else self._built())

    def __iter__(self) -> Iterator[Field]:
        return iter(self.fields)

    def __len__(self) -> int:
        return len(self.fields)

    def extend(self, *fields: Field) -> RecordType:
        """A new record type with ``fields`` appended (labels must be new)."""
        return RecordType(self.fields + fields)


@attrs.frozen
class FunctionType:
    """``(domain -> codomain)``: contravariant in the domain, covariant in the codomain."""

    domain: Type
    codomain: Type


@attrs.frozen
class Var:
    """A variable over record types, bound by a :class:`Lambda` (DyLan's ``R``, ``R1``)."""

    name: str


@attrs.frozen
class Lambda:
    """A lambda abstract over record types: DyLan ``R^(R ++ [p==red(R.head):t])``.

    ``domain`` is the type the bound record must have (``None``: unrestricted, as DyLan
    writes it). Inside ``body`` the variable occurs as :class:`Var` (a whole record type) or
    as the first label of a :class:`Path` (``R.head``).
    """

    var: str
    domain: Type | None
    body: Type


@attrs.frozen
class MergeType:
    """The asymmetric merge ``left ++ right`` left unevaluated (a side is still a variable)."""

    left: Type
    right: Type


@attrs.frozen
class Application:
    """``functor`` applied to ``argument`` at the type level, left unevaluated: a
    :class:`Lambda` applied to a record type (``ttr.substitute.beta_reduce`` reduces it)."""

    functor: Type
    argument: Type


@attrs.frozen
class ListType:
    """``list(element)``: lists all of whose members are of type ``element``."""

    element: Type


@attrs.frozen
class MeetType:
    """``(left && right)``: witnessed by what witnesses both (type conjunction)."""

    left: Type
    right: Type


@attrs.frozen
class JoinType:
    """``(left || right)``: witnessed by what witnesses either (DyLan's disjunction)."""

    left: Type
    right: Type


@attrs.frozen
class Top:
    """The type everything witnesses; every type is a subtype of it."""


@attrs.frozen
class Bottom:
    """The inconsistent type: nothing witnesses it; it is a subtype of every type."""


Type: TypeAlias = (
    BasicType
    | PType
    | Singleton
    | RecordType
    | FunctionType
    | Lambda
    | Var
    | MergeType
    | Application
    | ListType
    | MeetType
    | JoinType
    | Top
    | Bottom
)

TYPE_CLASSES: tuple[type, ...] = (
    BasicType,
    PType,
    Singleton,
    RecordType,
    FunctionType,
    Lambda,
    Var,
    MergeType,
    Application,
    ListType,
    MeetType,
    JoinType,
    Top,
    Bottom,
)

TERM_CLASSES: tuple[type, ...] = (Const, Path, Apply)

TOP = Top()
BOTTOM = Bottom()
E = BasicType("e")
T = BasicType("t")
ES = BasicType("es")
CN = BasicType("cn")
RecordType.EMPTY = RecordType(())
