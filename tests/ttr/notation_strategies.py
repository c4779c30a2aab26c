"""Hypothesis strategies over the whole closed set of types, for the notation tests.

``ttr.strategies`` builds well-formed record types (the algebra's inputs); the
printers must also cope with every other type class and with awkward names (constants that
look like labels, paths to unknown labels, free variables, names that are not identifiers,
reserved words), so these strategies draw from all of them.
"""

from __future__ import annotations

from hypothesis import strategies as st

from ttr.types import (
    BOTTOM,
    TOP,
    Application,
    Apply,
    BasicType,
    Const,
    Field,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Type,
    Var,
)

__all__ = ["IDENTS", "terms", "types"]

# Identifiers (usable as labels, lambda variables, path components): DyLan-variable-like,
# constant-like, reserved-looking, with digits, underscores and primes.
IDENTS = ("x", "x1", "e5", "head", "p", "R", "R1", "r", "john", "o1", "agent", "Top", "Bot",
          "list", "a_b", "l'", "pred2", "i", "t", "e")
# Any names (constants, basic types, functors): identifiers plus names needing quotes.
NAMES = IDENTS + ("a b", "", 'q"uote', "back\\slash", "x.y", "e_{", "ö")

_ident = st.sampled_from(IDENTS)
_name = st.sampled_from(NAMES)


def _terms() -> st.SearchStrategy[Term]:
    base = st.one_of(
        st.builds(Const, _name),
        st.builds(lambda ls: Path(tuple(ls)), st.lists(_ident, min_size=1, max_size=3)),
    )
    return st.recursive(
        base,
        lambda inner: st.builds(
            lambda f, args: Apply(f, tuple(args)), _name, st.lists(inner, max_size=3)
        ),
        max_leaves=6,
    )


@st.composite
def _record(draw: st.DrawFn, inner: st.SearchStrategy[Type]) -> RecordType:
    labels = draw(st.lists(_ident, max_size=4, unique=True))
    return RecordType(tuple(Field(label, draw(inner)) for label in labels))


def _types() -> st.SearchStrategy[Type]:
    leaves = st.one_of(
        st.builds(BasicType, _name),
        st.builds(Var, _ident),
        st.just(TOP),
        st.just(BOTTOM),
        st.builds(lambda p, args: PType(p, tuple(args)), _name, st.lists(_TERMS, max_size=3)),
        st.just(RecordType.EMPTY),
    )

    def extend(inner: st.SearchStrategy[Type]) -> st.SearchStrategy[Type]:
        return st.one_of(
            _record(inner),
            st.builds(Singleton, inner, _TERMS),
            st.builds(FunctionType, inner, inner),
            st.builds(Lambda, _ident, st.none() | inner, inner),
            st.builds(MergeType, inner, inner),
            st.builds(Application, inner, inner),
            st.builds(ListType, inner),
            st.builds(MeetType, inner, inner),
            st.builds(JoinType, inner, inner),
        )

    return st.recursive(leaves, extend, max_leaves=12)


_TERMS = _terms()
_TYPES = _types()


def terms() -> st.SearchStrategy[Term]:
    """Constants, paths and applications with awkward names."""
    return _TERMS


def types() -> st.SearchStrategy[Type]:
    """Every type class, nested, with awkward names."""
    return _TYPES
