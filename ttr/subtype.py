"""The TTR subtype relation ``left <= right``, plain and modulo relabelling.

The paper's Fig. 2: ``R1 <= R2`` iff every field ``l : T2`` of ``R2`` has a field
``l : T1`` in ``R1`` with ``T1 <= T2``; a manifest field is a subtype of its unrestricted
type, and every record type is a subtype of the empty record type ``R3 = []``.

>>> from ttr.types import *
>>> T1, T2, T3 = BasicType("T1"), BasicType("T2"), BasicType("T3")
>>> R1 = RecordType.of(("l1", T1), ("l2", Singleton(T2, Const("a"))),
...                    ("l3", PType("p", (Path.of("l2"),))))
>>> R2 = RecordType.of(("l1", T1), ("l2", T2))
>>> R3 = RecordType.EMPTY
>>> is_subtype(R1, R2), is_subtype(R2, R1)
(True, False)
>>> is_subtype(R1, R3), is_subtype(R2, R3), is_subtype(R3, R3)
(True, True, True)

With ``T2 <= T2'`` failing (here ``T2'`` is another basic type) ``R1 <= R2'`` fails:

>>> is_subtype(R1, RecordType.of(("l1", T1), ("l2", BasicType("T2'"))))
False

Dependent fields are compared through manifest chains in the left type's context: with
``x==john`` and ``head==x`` a record's ``head`` *is* ``john``.

>>> left = RecordType.of(("x", Singleton(E, Const("john"))), ("head", Singleton(E, Path.of("x"))),
...                      ("p", PType("man", (Path.of("head"),))))
>>> is_subtype(left, RecordType.of(("x", E), ("p", PType("man", (Path.of("x"),)))))
True
>>> is_subtype(left, RecordType.of(("head", Singleton(E, Const("john")))))
True

Modulo relabelling (``relabel=True``) the labels of ``right`` may be renamed one-to-one:

>>> q = RecordType.of(("y", E), ("c", PType("man", (Path.of("y"),))))
>>> is_subtype(left, q), is_subtype(left, q, relabel=True)
(False, True)
>>> sorted(find_relabelling(left, q).items())
[('c', 'p'), ('y', 'x')]
"""

from __future__ import annotations

from ttr.checker import SubtypeChecker
from ttr.relabelling import find_relabelling
from ttr.types import RecordType, Type

__all__ = ["is_equivalent", "is_subtype"]


def is_subtype(left: Type, right: Type, relabel: bool = False) -> bool:
    """Is ``left`` a subtype of ``right`` (every witness of ``left`` witnesses ``right``)?

    Record types follow the paper's Fig. 2 (width and depth subtyping, label-indexed, so
    linear in the number of fields up to manifest chains); a manifest field ``l==a : T`` is
    below ``l : T``; every record type is below ``[]``. Paths (ptype arguments, manifest
    values) of both sides are resolved in the *left* type's context and compared by their
    canonical value: a path is followed through manifest fields (``head==x``, ``x==john``)
    to a constant or to the first unrestricted field of its chain. A record type with a
    field of type Bottom is uninhabited and below everything. Function types are
    contravariant in the domain, lists covariant; lambda abstracts compare bodies up to the
    renaming of their variable (domains contravariantly); ``MergeType`` and
    ``Application`` nodes are evaluated first (:func:`ttr.merge.evaluate_merges`, which
    beta-reduces), and compared structurally if they stay unevaluated. A join on the left
    and a meet on the right are split (both parts must hold), then a join on the right or
    a meet on the left (one part must hold, or, on the left, the computed meet; a meet is
    a singleton of ``v`` when one conjunct is). The check is label-indexed: ``O(|right|)``
    field look-ups plus the manifest chains followed (memoised per call).

    With ``relabel=True`` and two record types, ``right``'s top-level labels may be renamed
    one-to-one into ``left``'s (see :func:`find_relabelling`; a search that exceeds its
    node budget raises :class:`RelabellingBudgetExceeded`, a :class:`TTRError`); in any
    other case ``relabel`` changes nothing.

    Complete for this fragment, read with a flat order of basic types (no declared basic
    subtypes), distinct constants naming distinct objects, and no equations between
    objects other than those manifest fields state: record types nested to any depth whose
    fields are basic types, ptypes, singletons over basic or record types, record types,
    lists and non-dependent function types of these, ``Top`` and ``Bottom``, with a join
    on the left or a meet on the right at any depth; manifest values and ptype arguments
    are constants, paths or functor applications, compared after canonicalisation. Sound
    but not complete beyond it: a meet on the left is below a type when one conjunct is
    (or, for two record types, their computed meet), so meets of other types that only
    together fall below a type are missed, as are equations a meet of two singletons
    implies; a join on the right is met by one disjunct, so distributive facts such as
    ``[a : (A||B)] <= ([a : A] || [a : B])`` are missed; function domains that read
    enclosing labels are compared as closed types; lambdas and unevaluated merges or
    applications only up to the renaming of bound variables.

    Laws (each with a Hypothesis test of the same name in ``tests/ttr/test_subtype.py``):

    - reflexivity: ``is_subtype(a, a)``;
    - transitivity: ``a <= b`` and ``b <= c`` imply ``a <= c``;
    - antisymmetry up to equivalence: ``a <= b`` and ``b <= a`` imply
      ``normalise(a) == normalise(b)``;
    - bottom and top: ``Bottom <= a <= Top``, and every record type ``<= []``;
    - relabel invariance: ``is_subtype(a, b, relabel=True)`` equals
      ``is_subtype(a, rho(b), relabel=True)`` for any one-to-one relabelling ``rho``, and
      ``a <= b`` implies ``is_subtype(a, b, relabel=True)``.

    >>> from ttr.types import *
    >>> is_subtype(RecordType.of(("x", Singleton(E, Const("john")))), RecordType.of(("x", E)))
    True
    >>> is_subtype(FunctionType(RecordType.EMPTY, E), FunctionType(RecordType.of(("x", E)), E))
    True
    >>> is_subtype(RecordType.of(("x", E)), JoinType(RecordType.of(("x", E)), BOTTOM))
    True
    """
    if relabel and isinstance(left, RecordType) and isinstance(right, RecordType):
        # (the plain check first: an uninhabited left side is below anything, relabelled
        # or not, even a right side with more labels than it has)
        return SubtypeChecker().check(left, right) or find_relabelling(left, right) is not None
    return SubtypeChecker().check(left, right)


def is_equivalent(a: Type, b: Type) -> bool:
    """Mutual subtyping: ``a <= b`` and ``b <= a``.

    >>> from ttr.types import *
    >>> is_equivalent(RecordType.of(("x", E), ("y", Singleton(E, Path.of("x")))),
    ...               RecordType.of(("x", Singleton(E, Path.of("y"))), ("y", E)))
    True
    """
    return is_subtype(a, b) and is_subtype(b, a)
