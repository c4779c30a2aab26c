"""The Lark transformer from the parse tree of one grammar-file line to syntax values
(:mod:`ds_grammar.grammar.syntax`), one small method per rule, and the problems it finds
while building (an unknown DS type).
"""

from __future__ import annotations

import re
from typing import Any

import attrs
from lark import Token, Transformer, v_args

from ds_grammar.engine.modality import Modality
from ds_grammar.grammar.suggest import did_you_mean
from ds_grammar.grammar.syntax import (
    Abort,
    Action,
    AddAxiom,
    AddresseeLabel,
    AssertionLabel,
    BasicDSType,
    BetaReduce,
    BottomLabel,
    BoundVariable,
    CompleteTreeLabel,
    Conjoin,
    Const,
    CopyContent,
    Delete,
    DoNothing,
    ExistentialLabel,
    FeatureLabel,
    FormulaEqualityLabel,
    FormulaLabel,
    FreshPut,
    FunctionDSType,
    Go,
    GoFirst,
    GroundToRoot,
    InferSpeechAct,
    Label,
    LabelConjunction,
    LabelDisjunction,
    Location,
    Make,
    Merge,
    MetaVariable,
    ModalLabel,
    NegatedLabel,
    PredicateLabel,
    PrevSpeakerLabel,
    Put,
    Requirement,
    SpeakerLabel,
    SpeechActLabel,
    SubsumesLabel,
    SubtypeLabel,
    TreeNodeLabel,
    TTRFormula,
    TTRPut,
    TypeLabel,
    Unreduce,
)

__all__ = ["BASIC_DS_TYPES", "Build", "LineProblem", "MacroRef", "Span", "argument"]

#: DS basic types DyLan knows (``cnev``: event-restrictor nominals of the 2017 grammars).
BASIC_DS_TYPES = frozenset({"e", "t", "es", "cn", "cnev"})


@attrs.frozen
class Span:
    """Where a formula sits in the parsed text (0-based, end exclusive)."""

    start: int
    end: int


@attrs.frozen
class MacroRef:
    """A macro call as parsed, before expansion (never leaves this module)."""

    name: str
    args: str | None
    text: str


@v_args(inline=True)
class Build(Transformer[Token, Any]):
    """Parse tree of one line -> syntax values (one small method per rule)."""

    def __init__(self, text: str, where: Location) -> None:
        super().__init__()
        self.text = text
        self.where = where
        self.placed = False

    # labels
    def negated(self, _neg: Token, label: Label) -> Label:
        return NegatedLabel(label)

    def requirement(self, label: Label) -> Label:
        return Requirement(label)

    def existential(self, tok: Token, label: Label) -> Label:
        return ExistentialLabel(str(tok)[1], label)

    def modal(self, modality: Modality, label: Label) -> Label:
        return ModalLabel(modality, label)

    def modal_var(self, var: Token, label: Label) -> Label:
        return ModalLabel(MetaVariable(str(var)), label)

    def modal_universal(self, modality: Modality, label: Label) -> Label:
        return ModalLabel(modality, label, universal=True)

    def conjunction(self, *labels: Label) -> Label:
        return LabelConjunction(tuple(labels))

    def disjunction(self, *labels: Label) -> Label:
        return LabelDisjunction(tuple(labels))

    def type_label(self, _ty: Token, t: Any) -> Label:
        return TypeLabel(t)

    def formula_label(self, _fo: Token, f: Span) -> Label:
        return FormulaLabel(self._formula(f))

    def tree_node_label(self, _tn: Token, a: Any) -> Label:
        return TreeNodeLabel(a)

    def feature_label(self, name: Token) -> Label:
        return FeatureLabel(str(name))

    def bottom_label(self) -> Label:
        return BottomLabel()

    def predicate_label(self, functor: Token, arg: Token) -> Label:
        f = str(functor)
        name = f[0].upper() + f[1:]
        return PredicateLabel(name, argument(str(arg)))  # type: ignore[arg-type]

    def participant_label(self, who: Token, span: Span) -> Label:
        f = self._formula(span)
        match str(who):
            case "Speaker":
                return SpeakerLabel(f)
            case "PrevSpeaker":
                return PrevSpeakerLabel(f)
            case "Addressee":
                return AddresseeLabel(f)
            case _:
                return AssertionLabel(f)

    def speech_act_label(self, name: Token, *args: Any) -> Label:
        return SpeechActLabel(str(name), tuple(a for a in args if a is not None))

    def sa_value(self, value: Token) -> Any:
        return (None, argument(str(value)))

    def sa_slot(self, slot: Token, value: Token) -> Any:
        return (str(slot), argument(str(value)))

    def complete_label(self) -> Label:
        return CompleteTreeLabel()

    def subsumes_label(self, target: Any) -> Label:
        return SubsumesLabel(target)

    def equality_label(self, a: Token, b: Token) -> Label:
        return FormulaEqualityLabel(MetaVariable(str(a)), MetaVariable(str(b)))

    def subtype_label(self, a: Token, f: Span) -> Label:
        return SubtypeLabel(MetaVariable(str(a)), self._formula(f))

    def meta_label(self, a: Token) -> Label:
        return MetaVariable(str(a))

    def bound_label(self, a: Token) -> Label:
        return BoundVariable(str(a))

    # DS types
    def function_type(self, a: Any, b: Any) -> Any:
        return FunctionDSType(a, b)

    def basic_type(self, tok: Token) -> Any:
        name = str(tok)
        if re.fullmatch(r"[x-z]", name):
            return BoundVariable(name)
        if name not in BASIC_DS_TYPES:
            raise LineProblem(
                f"unknown DS type '{name}'",
                tok.column or 1,
                hint=did_you_mean(name, BASIC_DS_TYPES)
                or "DS basic types are " + ", ".join(sorted(BASIC_DS_TYPES)),
            )
        return BasicDSType(name)

    def type_var(self, tok: Token) -> Any:
        return MetaVariable(str(tok))

    def address_const(self, tok: Token) -> Any:
        return str(tok)

    def address_var(self, tok: Token) -> Any:
        return MetaVariable(str(tok))

    def address_bound(self, tok: Token) -> Any:
        return BoundVariable(str(tok))

    def formula(self, *parts: Any) -> Span:
        spans: list[tuple[int, int]] = [
            (p.start_pos or 0, p.end_pos or 0) if isinstance(p, Token) else (p.start, p.end)
            for p in parts
            if p is not None
        ]
        return Span(min(a for a, _ in spans), max(b for _, b in spans))

    def _formula(self, span: Span) -> Any:
        text = self.text[span.start : span.end]
        if re.fullmatch(r"[A-Z]", text):
            return MetaVariable(text)
        if re.fullmatch(r"[x-z]", text):
            return BoundVariable(text)
        w = self.where
        self.placed = True
        return TTRFormula(
            text,
            location=Location(w.file, w.line, w.column + span.start, w.text),
        )

    # modalities
    def modality_ops(self, *ops: Token) -> Modality:
        return Modality.parse("".join(str(o) for o in ops))

    def modality_var(self, tok: Token) -> MetaVariable:
        return MetaVariable(str(tok))

    # actions
    def make(self, m: Modality) -> Action:
        return Make(m)

    def go(self, m: Any) -> Action:
        return Go(m)

    def gofirst(self, label: Label) -> Action:
        return GoFirst(label)

    def put(self, label: Label) -> Action:
        return Put(label)

    def delete(self, label: Label) -> Action:
        return Delete(label)

    def freshput(self, label: Label) -> Action:
        return FreshPut(label)

    def ttrput(self, f: Span) -> Action:
        return TTRPut(self._formula(f))

    def conjoin(self, f: Span) -> Action:
        return Conjoin(self._formula(f))

    def merge(self, m: Any) -> Action:
        return Merge(m)

    def copy_content(self, m: Any) -> Action:
        return CopyContent(m)

    def abort(self) -> Action:
        return Abort()

    def do_nothing(self) -> Action:
        return DoNothing()

    def beta_reduce(self) -> Action:
        return BetaReduce()

    def addaxiom(self) -> Action:
        return AddAxiom()

    def unreduce(self) -> Action:
        return Unreduce()

    def ground(self) -> Action:
        return GroundToRoot()

    def infer_sa(self) -> Action:
        return InferSpeechAct()

    def macro_call(self, name: Token, args: Token | None) -> Any:
        return MacroRef(str(name), None if args is None else str(args), self.text.strip())

    def macro_call_bare(self, name: Token) -> Any:
        return MacroRef(str(name), None, self.text.strip())


def argument(a: str) -> Any:
    """A predicate argument: metavariable ``V``..``Z``, bound ``x``..``z``, else a constant."""
    if re.fullmatch(r"[V-Z]", a):
        return MetaVariable(a)
    if re.fullmatch(r"[x-z]", a):
        return BoundVariable(a)
    return Const(a)


class LineProblem(Exception):
    """A problem found while building one line (column relative to the parsed text)."""

    def __init__(self, message: str, column: int, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.column = column
        self.hint = hint
