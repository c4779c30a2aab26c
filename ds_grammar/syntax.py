"""The abstract syntax of DyLan's action language: labels, actions, grammar declarations.

Everything here is an immutable value (attrs ``frozen``, structural equality). Source
positions (:class:`Location`) ride along but never take part in equality, so the same
rule read from two places compares equal.

Labels (what a node carries, and what ``IF`` lines check) form the closed union
:data:`Label`:

- atomic: :class:`TypeLabel` ``ty(e>t)``, :class:`FormulaLabel` ``fo([x:e])``,
  :class:`TreeNodeLabel` ``tn(0)``, :class:`FeatureLabel` ``+Q``, :class:`BottomLabel` ``!``,
  :class:`PredicateLabel` ``person(s3)`` ``class(obj)`` ``tense(pres)``,
  :class:`SpeakerLabel`, :class:`PrevSpeakerLabel`, :class:`AddresseeLabel`,
  :class:`AssertionLabel`, :class:`SpeechActLabel` ``sa:info(colour:X)``,
  :class:`CompleteTreeLabel` ``complete``;
- relational: :class:`FormulaEqualityLabel` ``X=Y``, :class:`SubsumesLabel` ``subsumes(Y)``,
  :class:`SubtypeLabel` ``W << [x:e]``;
- compound: :class:`Requirement` ``?L``, :class:`ExistentialLabel` ``Ex.fo(x)``,
  :class:`ModalLabel` ``<\\/0>L``, :class:`NegatedLabel` ``¬L``,
  :class:`LabelConjunction` ``(A & B)``, :class:`LabelDisjunction` ``(A || B)``;
- variables: :class:`MetaVariable` (rule metavariables ``V``..``Z``, bound by matching) and
  :class:`BoundVariable` (``x`` in ``Ex.x``, the whole label) may stand for a label.

Actions form the closed union :data:`Action`: :class:`IfThenElse` (nested) and the atomic
actions :class:`Make`, :class:`Go`, :class:`GoFirst`, :class:`Put`, :class:`Delete`,
:class:`FreshPut`, :class:`TTRPut`, :class:`Abort`, :class:`DoNothing`, :class:`BetaReduce`,
:class:`Conjoin`, :class:`Merge`, :class:`CopyContent`, :class:`AddAxiom`, :class:`Unreduce`,
:class:`GroundToRoot`, :class:`InferSpeechAct`, and :class:`MacroCall` (a lexical macro
already expanded into its body).

Declarations: :class:`LexicalTemplate` (a ``lexical-actions.txt`` entry, unparsed, with its
placeholders), :class:`LexicalAction` (a template instantiated for one word),
:class:`ComputationalAction`, :class:`LexicalMacro`, :class:`LexiconEntry` and the bundle
:class:`Grammar`.

>>> t = TypeLabel(FunctionDSType(BasicDSType("e"), BasicDSType("t")))
>>> str(t), str(Requirement(t))
('ty(e>t)', '?ty(e>t)')
>>> from ds_grammar.modality import Modality
>>> str(NegatedLabel(ModalLabel(Modality.parse("\\\\/1"), ExistentialLabel("x", BoundVariable("x")))))
'¬<\\\\/1>Ex.x'
>>> Requirement(t) == Requirement(TypeLabel(FunctionDSType(BasicDSType("e"), BasicDSType("t"))))
True
"""

from __future__ import annotations

import functools
import importlib
from collections.abc import Iterator, Mapping
from typing import Any, Generic, Literal, TypeAlias, TypeVar

import attrs

from ds_grammar.errors import GrammarError
from ds_grammar.modality import Modality

__all__ = [
    "Abort",
    "Action",
    "AddAxiom",
    "AddresseeLabel",
    "AssertionLabel",
    "BasicDSType",
    "BetaReduce",
    "BottomLabel",
    "BoundVariable",
    "CompleteTreeLabel",
    "ComputationalAction",
    "Conjoin",
    "Const",
    "CopyContent",
    "DSType",
    "Delete",
    "DoNothing",
    "ExistentialLabel",
    "FeatureLabel",
    "Formula",
    "FormulaEqualityLabel",
    "FormulaLabel",
    "FreshPut",
    "FunctionDSType",
    "Go",
    "GoFirst",
    "Grammar",
    "GroundToRoot",
    "IfThenElse",
    "InferSpeechAct",
    "Label",
    "LabelConjunction",
    "LabelDisjunction",
    "LexicalAction",
    "LexicalMacro",
    "LexicalTemplate",
    "LexiconEntry",
    "Location",
    "MacroCall",
    "Make",
    "Merge",
    "MetaVariable",
    "ModalLabel",
    "ModalityTerm",
    "NegatedLabel",
    "PredicateLabel",
    "PrevSpeakerLabel",
    "Put",
    "Requirement",
    "SpeakerLabel",
    "SpeechActLabel",
    "SubsumesLabel",
    "SubtypeLabel",
    "TTRFormula",
    "TTRPut",
    "TreeNodeLabel",
    "TypeLabel",
    "Unreduce",
    "walk_actions",
    "walk_labels",
]


# --------------------------------------------------------------------------- positions


@attrs.frozen
class Location:
    """A place in a grammar file: ``file:line:col`` (1-based) and the line's text."""

    file: str
    line: int
    column: int = 1
    text: str = attrs.field(default="", repr=False)

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


# Every ``location`` field: optional, keyword-only, never part of equality, hash or repr.


# --------------------------------------------------------------------------- variables


@attrs.frozen
class MetaVariable:
    """A rule metavariable (DyLan ``V``..``Z``, also ``R``/``A``.. inside formulas).

    Bound by matching an ``IF`` line against the tree; the binding holds for the rest of
    the action (a label, a DS type, a formula, a modality or a predicate argument).
    """

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen
class BoundVariable:
    """A variable bound by ``Ex.`` (``x`` in ``Ex.x``, ``Ex.fo(x)``, ``Ex.tn(x)``)."""

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen
class Const:
    """A constant argument of a predicate label (``s3`` in ``person(s3)``)."""

    name: str

    def __str__(self) -> str:
        return self.name


Argument: TypeAlias = "Const | MetaVariable | BoundVariable"


# --------------------------------------------------------------------------- printing


def _arrow_text(argument: object, result: object, function_class: type) -> str:
    """``a>b``, a side that is itself a function type (a ``function_class``) in brackets
    (shared by this module's :class:`FunctionDSType` and the engine's ``labels.Fn``)."""
    return ">".join(
        f"({side})" if isinstance(side, function_class) else str(side) for side in (argument, result)
    )


def _bracketed(separator: str, items: tuple[object, ...]) -> str:
    """``(a & b)``: the items joined by ``separator``, in brackets."""
    return "(" + separator.join(str(x) for x in items) + ")"


# --------------------------------------------------------------------------- DS types


@attrs.frozen
class BasicDSType:
    """A basic DS type: ``e``, ``t``, ``es``, ``cn``, ``cnev``, ..."""

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen
class FunctionDSType:
    """``argument>result`` (right-associative: ``e>e>t`` is ``e>(e>t)``)."""

    argument: DSType
    result: DSType

    def __str__(self) -> str:
        return _arrow_text(self.argument, self.result, FunctionDSType)


DSType: TypeAlias = "BasicDSType | FunctionDSType | MetaVariable | BoundVariable"


# --------------------------------------------------------------------------- formulas


@functools.lru_cache(maxsize=4096)
def _parse_ttr(text: str) -> Any:
    parse = importlib.import_module("ttr.parse").parse
    return parse(text)


@attrs.frozen
class TTRFormula:
    """A TTR formula as written in the grammar (``[x:e|head==x:e]``, ``R1^(R1 ++ [...])``).

    The text is kept verbatim; :meth:`value` parses it with ``ttr.parse.parse`` on first use
    (cached per text) and re-raises a TTR syntax error as :class:`GrammarError` at the
    formula's place in the grammar file.
    """

    text: str
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)

    def value(self) -> Any:
        """The parsed ``ttr`` value (record type, lambda abstract, merge, ...)."""
        try:
            return _parse_ttr(self.text)
        except GrammarError:
            raise
        except Exception as exc:  # ttr.TTRError (or ImportError while ttr.parse is missing)
            loc = self.location
            col = getattr(exc, "column", 1) or 1
            raise GrammarError(
                f"bad TTR formula: {getattr(exc, 'message', exc)}",
                file=loc.file if loc else "<string>",
                line=loc.line if loc else 0,
                column=(loc.column + col - 1) if loc else col,
                text=loc.text if loc else self.text,
            ) from exc

    def __str__(self) -> str:
        return self.text


Formula: TypeAlias = "TTRFormula | MetaVariable | BoundVariable"


# --------------------------------------------------------------------------- labels


@attrs.frozen
class TypeLabel:
    """``ty(T)``: the node's DS type."""

    type: DSType

    def __str__(self) -> str:
        return f"ty({self.type})"


@attrs.frozen
class FormulaLabel:
    """``fo(F)`` (also written ``Fo(F)``): the node's content, a TTR formula."""

    formula: Formula

    def __str__(self) -> str:
        return f"fo({self.formula})"


@attrs.frozen
class TreeNodeLabel:
    """``tn(A)``: the node's address (``0``, ``0*``, ``01``), a metavariable or bound var."""

    address: str | MetaVariable | BoundVariable

    def __str__(self) -> str:
        return f"tn({self.address})"


@attrs.frozen
class FeatureLabel:
    """``+NAME``: a feature such as ``+Q``, ``+eval``, ``+BE``, ``+indef``, ``+eoc``."""

    name: str

    def __str__(self) -> str:
        return f"+{self.name}"


@attrs.frozen
class BottomLabel:
    """``!``: the bottom restriction (nothing may be built below this node)."""

    def __str__(self) -> str:
        return "!"


@attrs.frozen
class PredicateLabel:
    """A unary predicate label: ``person(s3)``, ``class(obj)``, ``tense(pres)``, ``accept(x)``.

    ``functor`` is normalised to DyLan's capitalised form (``Person``, ``Class``, ``Tense``,
    ``Accept``); the grammar files write either case.
    """

    functor: Literal["Person", "Class", "Tense", "Accept"]
    argument: Argument

    def __str__(self) -> str:
        return f"{self.functor}({self.argument})"


@attrs.frozen
class SpeakerLabel:
    """``Speaker(X)``: the current speaker (context label checked/bound by matching)."""

    argument: Formula

    def __str__(self) -> str:
        return f"Speaker({self.argument})"


@attrs.frozen
class PrevSpeakerLabel:
    """``PrevSpeaker(X)``: the speaker of the previous turn."""

    argument: Formula

    def __str__(self) -> str:
        return f"PrevSpeaker({self.argument})"


@attrs.frozen
class AddresseeLabel:
    """``Addressee(X)``: the current addressee."""

    argument: Formula

    def __str__(self) -> str:
        return f"Addressee({self.argument})"


@attrs.frozen
class AssertionLabel:
    """``Assert(X)``: the node's content is asserted by ``X``."""

    argument: Formula

    def __str__(self) -> str:
        return f"Assert({self.argument})"


@attrs.frozen
class SpeechActLabel:
    """``sa:NAME`` or ``sa:NAME(arg, slot:arg, ...)``: a speech act (DyLan's speech-act
    inference grammar puts these on the root).

    ``arguments`` pairs an optional slot name with a value (``Const`` or ``MetaVariable``):
    ``sa:info(colour:X,shape:Y)`` has ``(("colour", X), ("shape", Y))``; ``sa:ask(colour)``
    has ``((None, Const("colour")),)``.
    """

    act: str
    arguments: tuple[tuple[str | None, Argument], ...] = ()

    def __str__(self) -> str:
        if not self.arguments:
            return f"sa:{self.act}"
        parts = [f"{k}:{v}" if k is not None else str(v) for k, v in self.arguments]
        return f"sa:{self.act}({','.join(parts)})"


@attrs.frozen
class CompleteTreeLabel:
    """``complete``: the whole tree is complete (no outstanding requirements)."""

    def __str__(self) -> str:
        return "complete"


@attrs.frozen
class FormulaEqualityLabel:
    """``X=Y``: the two (bound) formulas are equal."""

    left: Formula
    right: Formula

    def __str__(self) -> str:
        return f"{self.left}={self.right}"


@attrs.frozen
class SubsumesLabel:
    """``subsumes(Y)``: the current node's address subsumes the node reached by ``Y``."""

    target: ModalityTerm

    def __str__(self) -> str:
        t = self.target
        return f"subsumes({t if isinstance(t, MetaVariable) else _modality_text(t)})"


@attrs.frozen
class SubtypeLabel:
    """``W << [x:e|...]``: the formula bound to ``W`` is a subtype of the record type."""

    left: Formula
    right: Formula

    def __str__(self) -> str:
        return f"{self.left} << {self.right}"


@attrs.frozen
class Requirement:
    """``?L``: the node requires label ``L`` (``?ty(e)``, ``?Ex.fo(x)``, ``?+eval``, ``?X``)."""

    label: Label

    def __str__(self) -> str:
        return f"?{self.label}"


@attrs.frozen
class ExistentialLabel:
    """``Ex.L``: some value of ``variable`` makes ``L`` hold.

    ``Ex.x`` is ``ExistentialLabel("x", BoundVariable("x"))`` (the node exists / has some
    label), ``Ex.?x`` has some requirement, ``Ex.fo(x)`` has some formula, ``Ex.tn(x)``
    has some address.
    """

    variable: str
    label: Label

    def __str__(self) -> str:
        return f"E{self.variable}.{self.label}"


ModalityTerm: TypeAlias = "Modality | MetaVariable"


def _modality_text(m: ModalityTerm) -> str:
    return str(m) if isinstance(m, Modality) else f"<{m}>"


@attrs.frozen
class ModalLabel:
    """``<M>L`` (``universal=False``) or ``[M]L`` (``universal=True``).

    ``modality`` is a :class:`ds_grammar.modality.Modality` (``<\\/0>``, ``</\\1\\/0>``,
    ``</\\C>``, ``</\\>``) or a :class:`MetaVariable` (``<Y>+Q``) bound by matching to the
    path of a node where the label holds.
    """

    modality: ModalityTerm
    label: Label
    universal: bool = False

    def __str__(self) -> str:
        inner = _modality_text(self.modality)
        if self.universal:
            inner = "[" + inner[1:-1] + "]"
        return f"{inner}{self.label}"


@attrs.frozen
class NegatedLabel:
    """``¬L``."""

    label: Label

    def __str__(self) -> str:
        return f"¬{self.label}"


@attrs.frozen
class LabelConjunction:
    """``(A & B & ...)``: all hold at the node (used under modalities)."""

    labels: tuple[Label, ...]

    def __str__(self) -> str:
        return _bracketed(" & ", self.labels)


@attrs.frozen
class LabelDisjunction:
    """``(A || B || ...)``: at least one holds (first success binds metavariables)."""

    labels: tuple[Label, ...]

    def __str__(self) -> str:
        return _bracketed(" || ", self.labels)


Label: TypeAlias = (
    "TypeLabel | FormulaLabel | TreeNodeLabel | FeatureLabel | BottomLabel | PredicateLabel"
    " | SpeakerLabel | PrevSpeakerLabel | AddresseeLabel | AssertionLabel | SpeechActLabel"
    " | CompleteTreeLabel"
    " | FormulaEqualityLabel | SubsumesLabel | SubtypeLabel | Requirement | ExistentialLabel"
    " | ModalLabel | NegatedLabel | LabelConjunction | LabelDisjunction"
    " | MetaVariable | BoundVariable"
)


# --------------------------------------------------------------------------- actions

# The atomic actions below that carry a label or a formula are generic in it: the grammar
# AST holds syntax (``Put[Label]``, ``TTRPut[Formula]``) and the engine
# (:mod:`ds_grammar.actions`) runs the same classes over its compiled values
# (``Put[labels.Label]``, ``TTRPut[ttr.types.Type]``); the actions without arguments are
# the engine's too. :func:`ds_grammar.compile.engine_effect` translates the payload.
LabelT = TypeVar("LabelT")
FormulaT = TypeVar("FormulaT")


def _block(actions: tuple[Action, ...], indent: str) -> str:
    lines: list[str] = []
    for a in actions:
        text = str(a)
        first, *rest = text.split("\n")
        lines.append(first)
        lines.extend(indent + r for r in rest)
    return ("\n" + indent).join(lines)


@attrs.frozen
class IfThenElse:
    """``IF c1 c2 ... THEN a1 a2 ... ELSE b1 b2 ...``.

    All conditions must hold (in order, metavariables bound left to right); then the THEN
    actions run in sequence, otherwise the ELSE actions (``ELSE abort`` is the usual end).
    """

    conditions: tuple[Label, ...]
    then: tuple[Action, ...]
    orelse: tuple[Action, ...] = ()
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)

    def __str__(self) -> str:
        pad = " " * 8
        out = "IF      " + ("\n" + pad).join(str(c) for c in self.conditions)
        out += "\nTHEN    " + _block(self.then, pad)
        if self.orelse:
            out += "\nELSE    " + _block(self.orelse, pad)
        return out


@attrs.frozen
class Make:
    """``make(M)``: build a daughter node along a one-step downward modality."""

    modality: Modality

    def __str__(self) -> str:
        return f"make({str(self.modality)[1:-1]})"


@attrs.frozen
class Go:
    """``go(M)``: move the pointer along ``M`` (a modality or a bound metavariable)."""

    modality: ModalityTerm

    def __str__(self) -> str:
        return f"go({_modality_text(self.modality)[1:-1]})"


@attrs.frozen
class GoFirst:
    """``gofirst(L)``: move the pointer to the first node (DyLan order) carrying ``L``."""

    label: Label

    def __str__(self) -> str:
        return f"gofirst({self.label})"


@attrs.frozen
class Put(Generic[LabelT]):
    """``put(L)``: add a label at the pointed node."""

    label: LabelT

    def __str__(self) -> str:
        return f"put({self.label})"


@attrs.frozen
class Delete(Generic[LabelT]):
    """``delete(L)``: remove a label from the pointed node."""

    label: LabelT

    def __str__(self) -> str:
        return f"delete({self.label})"


@attrs.frozen
class FreshPut:
    """``freshput(L)``: put ``L`` with its variables made fresh."""

    label: Label

    def __str__(self) -> str:
        return f"freshput({self.label})"


@attrs.frozen
class TTRPut(Generic[FormulaT]):
    """``ttrput(F)``: put ``fo(F)`` with F's labels made fresh from the context's pools
    (nothing when the node already has a formula)."""

    formula: FormulaT

    def __str__(self) -> str:
        return f"ttrput({self.formula})"


@attrs.frozen
class Abort:
    """``abort``: the action fails."""

    def __str__(self) -> str:
        return "abort"


@attrs.frozen
class DoNothing:
    """``do_nothing``: succeed without change."""

    def __str__(self) -> str:
        return "do_nothing"


@attrs.frozen
class BetaReduce:
    """``beta-reduce``: functor daughter applied to argument daughter (elimination)."""

    def __str__(self) -> str:
        return "beta-reduce"


@attrs.frozen
class Conjoin(Generic[FormulaT]):
    """``conjoin(X)``: conjoin formula ``X`` into the pointed node's formula (LINK eval)."""

    formula: FormulaT

    def __str__(self) -> str:
        return f"conjoin({self.formula})"


@attrs.frozen
class Merge:
    """``merge(M)``: merge the pointed node with the node reached by ``M`` (unfixed node)."""

    modality: ModalityTerm

    def __str__(self) -> str:
        return f"merge({_modality_text(self.modality)})" if isinstance(
            self.modality, Modality
        ) else f"merge({self.modality})"


@attrs.frozen
class CopyContent:
    """``copy_content(M)``: copy the labels of the node reached by ``M`` to the pointed node."""

    modality: ModalityTerm

    def __str__(self) -> str:
        return f"copy_content({_modality_text(self.modality)})"


@attrs.frozen
class AddAxiom:
    """``addaxiom``: start a new clause (turn-taking, ``trp``): the tree is put into
    context and a fresh axiom replaces it."""

    def __str__(self) -> str:
        return "addaxiom"


@attrs.frozen
class Unreduce:
    """``unreduce``: undo beta-reduction above the pointed node (late merge): the types
    above the pointer turn back into requirements, their formulas dropped."""

    def __str__(self) -> str:
        return "unreduce"


@attrs.frozen
class GroundToRoot:
    """``ground``: ground the pointed node's content to the root (DyLan ``GroundToRoot``)."""

    def __str__(self) -> str:
        return "ground"


@attrs.frozen
class InferSpeechAct:
    """``infer-sa``: run the speech-act inference grammar on the current tree."""

    def __str__(self) -> str:
        return "infer-sa"


@attrs.frozen
class MacroCall:
    """A lexical macro call (``event_restrictor(pres)``) with its body already expanded.

    The engine runs ``body`` in sequence, exactly as if it were written in place.
    """

    name: str
    arguments: tuple[str, ...]
    body: tuple[Action, ...]
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)

    def __str__(self) -> str:
        return f"{self.name}({','.join(self.arguments)})" if self.arguments else self.name


Action: TypeAlias = (
    "IfThenElse | Make | Go | GoFirst | Put[Label] | Delete[Label] | FreshPut"
    " | TTRPut[Formula] | Abort | DoNothing | BetaReduce | Conjoin[Formula] | Merge"
    " | CopyContent | AddAxiom | Unreduce | GroundToRoot | InferSpeechAct | MacroCall"
)


# --------------------------------------------------------------------------- declarations


@attrs.frozen
class LexicalTemplate:
    """A ``lexical-actions.txt`` entry: ``name(PLACEHOLDER,...)`` and its lines, unparsed.

    DyLan instantiates a template per lexicon line by plain text substitution of the
    placeholders (in order, only as many as there are arguments); so do we
    (:meth:`instantiate`), then the result is parsed. ``lines`` pairs each line's place
    with its text (comments removed). ``left_adjustment`` is False for DyLan's ``*name``
    templates: the parser applies no computational actions before such a word.
    """

    name: str
    parameters: tuple[str, ...]
    lines: tuple[tuple[Location, str], ...]
    left_adjustment: bool = True
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)

    def instantiate(self, arguments: tuple[str, ...]) -> tuple[tuple[Location, str], ...]:
        """The body lines with the first ``len(arguments)`` placeholders substituted.

        >>> t = LexicalTemplate("adj", ("PRED", "META"), ((Location("f", 2), "put(class(PRED))"),))
        >>> t.instantiate(("red",))[0][1]
        'put(class(red))'
        """
        pairs = [(p, a) for p, a in zip(self.parameters, arguments) if p]
        out = []
        for where, text in self.lines:
            for param, arg in pairs:
                text = text.replace(param, arg)
            out.append((where, text))
        return tuple(out)


@attrs.frozen
class LexicalAction:
    """A lexical action: template ``name`` instantiated for ``word`` with ``arguments``.

    ``body`` is the parsed action sequence: one IF/THEN/ELSE per top-level ``IF`` line, run
    in order (any failing makes the whole action fail). ``left_adjustment`` is False for
    DyLan's ``*``-prefixed templates (no computational actions before this word).
    """

    word: str
    name: str
    arguments: tuple[str, ...]
    body: tuple[Action, ...]
    left_adjustment: bool = True
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)
    entry_location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)

    def __str__(self) -> str:
        return f"{self.word}: {self.name}({','.join(self.arguments)})"


@attrs.frozen
class ComputationalAction:
    """A computational action of ``computational-actions.txt``.

    ``optional`` is False for DyLan's ``*`` prefix (always applied, to a fixpoint);
    ``exhaustive`` is True for the ``+`` prefix (applied for every successful metavariable
    combination). ``name`` carries no prefix.
    """

    name: str
    body: tuple[Action, ...]
    optional: bool = True
    exhaustive: bool = False
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)

    @property
    def prefix(self) -> str:
        return ("" if self.optional else "*") + ("+" if self.exhaustive else "")

    def __str__(self) -> str:
        return self.prefix + self.name + "\n" + _block(self.body, "")


@attrs.frozen
class LexicalMacro:
    """A ``lexical-macros.txt`` entry.

    DyLan keys a macro without metavariables by its whole head line
    (``event_restrictor(past)``), and one with metavariables (``v_tran_content(PRED)``) by
    its name, substituting the call's arguments into the text.
    """

    name: str
    parameters: tuple[str, ...]
    lines: tuple[tuple[Location, str], ...]
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)


@attrs.frozen
class LexiconEntry:
    """A ``lexicon.txt`` line: ``word template arg1 arg2 ...``."""

    word: str
    template: str
    arguments: tuple[str, ...]
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)


def _index_lexicon(actions: tuple[LexicalAction, ...]) -> Mapping[str, tuple[LexicalAction, ...]]:
    index: dict[str, list[LexicalAction]] = {}
    for a in actions:
        index.setdefault(a.word, []).append(a)
    return {w: tuple(v) for w, v in index.items()}


@attrs.frozen
class Grammar:
    """A whole grammar folder: lexicon, lexical actions, computational actions, macros.

    ``lexical_actions`` keeps lexicon order; :meth:`actions_for` gives a word's actions.
    ``speech_act_rules`` come from ``speech-act-inference-grammar.txt`` when present.
    ``warnings`` lists what was read but deliberately left out, as DyLan does (each a
    ``GrammarError`` with ``severity="warning"``).
    """

    name: str
    lexical_actions: tuple[LexicalAction, ...]
    computational_actions: tuple[ComputationalAction, ...]
    templates: tuple[LexicalTemplate, ...] = ()
    macros: tuple[LexicalMacro, ...] = ()
    entries: tuple[LexiconEntry, ...] = ()
    speech_act_rules: tuple[ComputationalAction, ...] = ()
    warnings: tuple[Any, ...] = attrs.field(default=(), eq=False, repr=False)
    _by_word: Mapping[str, tuple[LexicalAction, ...]] = attrs.field(
        init=False, eq=False, repr=False
    )

    def __attrs_post_init__(self) -> None:
        object.__setattr__(self, "_by_word", _index_lexicon(self.lexical_actions))

    def actions_for(self, word: str) -> tuple[LexicalAction, ...]:
        """Every lexical action of ``word`` (empty when the word is unknown)."""
        return self._by_word.get(word, ())

    @property
    def words(self) -> frozenset[str]:
        return frozenset(self._by_word)

    def computational(self, name: str) -> ComputationalAction | None:
        """The computational action called ``name`` (no prefix), or None."""
        for a in self.computational_actions:
            if a.name == name:
                return a
        return None


# --------------------------------------------------------------------------- traversal


def walk_actions(actions: tuple[Action, ...]) -> Iterator[Action]:
    """Every action in ``actions``, nested IF branches and macro bodies included (preorder)."""
    for a in actions:
        yield a
        if isinstance(a, IfThenElse):
            yield from walk_actions(a.then)
            yield from walk_actions(a.orelse)
        elif isinstance(a, MacroCall):
            yield from walk_actions(a.body)


def walk_labels(label: Label) -> Iterator[Label]:
    """``label`` and every label inside it (preorder)."""
    yield label
    match label:
        case Requirement(inner) | ExistentialLabel(_, inner) | NegatedLabel(inner):
            yield from walk_labels(inner)
        case ModalLabel(_, inner, _):
            yield from walk_labels(inner)
        case LabelConjunction(labels) | LabelDisjunction(labels):
            for x in labels:
                yield from walk_labels(x)
        case _:
            pass
