"""Type Theory with Records: record types, records, judgement and the type algebra.

Standalone: this package imports nothing else of dsttr.
"""

from ttr.errors import TTRError, TTRSyntaxError
from ttr.join import join
from ttr.judgement import Judge, Model
from ttr.meet import meet
from ttr.merge import merge, symmetric_merge
from ttr.of_type import of_type
from ttr.parse import parse
from ttr.printing import to_dylan
from ttr.records import Record
from ttr.relabel import alpha_equivalent, relabel
from ttr.subtype import is_subtype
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

__all__ = [
    "BOTTOM",
    "CN",
    "ES",
    "TOP",
    "Apply",
    "BasicType",
    "Bottom",
    "Const",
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
    "Record",
    "RecordType",
    "Singleton",
    "T",
    "TTRError",
    "TTRSyntaxError",
    "Term",
    "Top",
    "Type",
    "Var",
    "alpha_equivalent",
    "is_subtype",
    "join",
    "meet",
    "merge",
    "of_type",
    "parse",
    "relabel",
    "symmetric_merge",
    "to_dylan",
]
