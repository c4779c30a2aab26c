"""Type Theory with Records: record types, records, judgement and the type algebra.

Standalone: this package imports nothing else of dsttr.

>>> from ttr import parse, is_subtype, meet
>>> red_square = parse("[x==o1 : e|p2==red(x) : t|p3==square(x) : t]")
>>> is_subtype(red_square, parse("[x : e|p2==red(x) : t]"))
True
>>> print(meet(parse("[x : e|p==red(x) : t]"), parse("[x : e|q==square(x) : t]")))
[x : e|p==red(x) : t|q==square(x) : t]

The public API: :func:`parse` (DyLan's notation, the readable one or Cooper's; ``strict=True``
for well-formed types only), ``str(T)`` (DyLan notation, round-trips through ``parse``),
:func:`is_subtype` (``relabel=True`` for subtyping up to relabelling, by
:func:`find_relabelling`), :func:`meet`, :func:`join`, :func:`merge` (DyLan's asymmetric
``++``) and :func:`symmetric_merge`, :func:`normalise` (the canonical normal form),
:func:`check` and :func:`free_paths` (well-formedness), :func:`of_type`,
:func:`probability` and :func:`witnesses` with :class:`Model` and the :class:`Judge`
protocol, :class:`Record`, :func:`relabel` and :func:`alpha_equivalent`, the type classes,
:func:`clear_caches`, :class:`TTRError` and :class:`TTRSyntaxError`. One module per
operation holds the rest (``ttr.unify``, ``ttr.antiunify``, ``ttr.flatten``,
``ttr.restrict``, ``ttr.substitute`` (substitution, beta-reduction, evaluating merges,
:func:`~ttr.substitute.apply_to_record`), ``ttr.decompose``, the printers ``ttr.cooper``,
``ttr.pretty``, ``ttr.latex``, ``ttr.json_form``, and ``ttr.strategies``, Hypothesis
strategies for users' own law tests). The machinery is public too: ``ttr.canonical``
(canonical terms), ``ttr.checker`` (the subtype check), ``ttr.capture``. Several modules
share their name with the function they define, which this package re-exports, so
``ttr.meet`` is the function: import from a module with
``from ttr.meet import meet, symmetric_merge``.
"""

import ttr.display  # noqa: F401  (installs str() and the Jupyter displays on the value classes)
from ttr.alpha import alpha_equivalent
from ttr.canonical import normalise
from ttr.errors import TTRError, TTRSyntaxError
from ttr.join import join
from ttr.judgement import DegreeTable, Judge, Model
from ttr.meet import meet, symmetric_merge
from ttr.memo import clear_caches
from ttr.merge import merge
from ttr.of_type import of_type
from ttr.parse import parse
from ttr.printing import to_dylan
from ttr.probability import conditional_probability, probability
from ttr.records import Proof, Record, parse_record
from ttr.relabel import relabel
from ttr.relabelling import RelabellingBudgetExceeded, find_relabelling
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import (
    BOTTOM,
    CN,
    ES,
    TOP,
    Apply,
    BasicType,
    Bottom,
    Const,
    E,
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
    T,
    Term,
    Top,
    Type,
    Var,
)
from ttr.wellformed import check, free_paths, is_well_formed
from ttr.witnesses import record_of, witnesses

__all__ = [
    "BOTTOM",
    "CN",
    "ES",
    "TOP",
    "Apply",
    "BasicType",
    "Bottom",
    "Const",
    "DegreeTable",
    "E",
    "Field",
    "FunctionType",
    "JoinType",
    "Judge",
    "Lambda",
    "ListType",
    "MeetType",
    "MergeType",
    "Model",
    "PType",
    "Path",
    "Proof",
    "Record",
    "RecordType",
    "RelabellingBudgetExceeded",
    "Singleton",
    "T",
    "TTRError",
    "TTRSyntaxError",
    "Term",
    "Top",
    "Type",
    "Var",
    "alpha_equivalent",
    "check",
    "clear_caches",
    "conditional_probability",
    "find_relabelling",
    "free_paths",
    "is_equivalent",
    "is_subtype",
    "is_well_formed",
    "join",
    "meet",
    "merge",
    "normalise",
    "of_type",
    "parse",
    "parse_record",
    "probability",
    "record_of",
    "relabel",
    "symmetric_merge",
    "to_dylan",
    "witnesses",
]
