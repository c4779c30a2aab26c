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
>>> from ds_grammar.engine.modality import Modality
>>> str(NegatedLabel(ModalLabel(Modality.parse("\\\\/1"), ExistentialLabel("x", BoundVariable("x")))))
'¬<\\\\/1>Ex.x'
>>> Requirement(t) == Requirement(TypeLabel(FunctionDSType(BasicDSType("e"), BasicDSType("t"))))
True
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any, TypeAlias

import attrs

from ds_grammar.engine.effects import (
    Abort,
    AddAxiom,
    BetaReduce,
    Conjoin,
    Delete,
    DoNothing,
    Put,
    TTRPut,
    Unreduce,
)
from ds_grammar.engine.modality import Modality
from ds_grammar.grammar.label_syntax import (
    AddresseeLabel,
    AssertionLabel,
    BottomLabel,
    CompleteTreeLabel,
    ExistentialLabel,
    FeatureLabel,
    FormulaEqualityLabel,
    FormulaLabel,
    Label,
    LabelConjunction,
    LabelDisjunction,
    ModalityTerm,
    ModalLabel,
    NegatedLabel,
    PredicateLabel,
    PrevSpeakerLabel,
    Requirement,
    SpeakerLabel,
    SpeechActLabel,
    SubsumesLabel,
    SubtypeLabel,
    TreeNodeLabel,
    TypeLabel,
    modality_text,
    walk_labels,
)
from ds_grammar.grammar.terms import (
    BasicDSType,
    BoundVariable,
    Const,
    DSType,
    Formula,
    FunctionDSType,
    Location,
    MetaVariable,
    TTRFormula,
)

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


# --------------------------------------------------------------------------- actions

# The atomic actions below that carry a label or a formula are generic in it: the grammar
# AST holds syntax (``Put[Label]``, ``TTRPut[Formula]``) and the engine
# (:mod:`ds_grammar.engine.actions`) runs the same classes over its compiled values
# (``Put[labels.Label]``, ``TTRPut[ttr.types.Type]``); the actions without arguments are
# the engine's too. :func:`ds_grammar.grammar.compile.engine_effect` translates the payload.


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
        return f"go({modality_text(self.modality)[1:-1]})"


@attrs.frozen
class GoFirst:
    """``gofirst(L)``: move the pointer to the first node (DyLan order) carrying ``L``."""

    label: Label

    def __str__(self) -> str:
        return f"gofirst({self.label})"






@attrs.frozen
class FreshPut:
    """``freshput(L)``: put ``L`` with its variables made fresh."""

    label: Label

    def __str__(self) -> str:
        return f"freshput({self.label})"












@attrs.frozen
class Merge:
    """``merge(M)``: merge the pointed node with the node reached by ``M`` (unfixed node)."""

    modality: ModalityTerm

    def __str__(self) -> str:
        return f"merge({modality_text(self.modality)})" if isinstance(
            self.modality, Modality
        ) else f"merge({self.modality})"


@attrs.frozen
class CopyContent:
    """``copy_content(M)``: copy the labels of the node reached by ``M`` to the pointed node."""

    modality: ModalityTerm

    def __str__(self) -> str:
        return f"copy_content({modality_text(self.modality)})"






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
    ``lines`` are the places of the body's lines (in ``lexical-actions.txt``), in order:
    each condition and each atomic action or macro call is one line.
    """

    word: str
    name: str
    arguments: tuple[str, ...]
    body: tuple[Action, ...]
    left_adjustment: bool = True
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)
    entry_location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)
    lines: tuple[Location, ...] = attrs.field(default=(), eq=False, repr=False, kw_only=True)

    def __str__(self) -> str:
        return f"{self.word}: {self.name}({','.join(self.arguments)})"


@attrs.frozen
class ComputationalAction:
    """A computational action of ``computational-actions.txt``.

    ``optional`` is False for DyLan's ``*`` prefix (always applied, to a fixpoint);
    ``exhaustive`` is True for the ``+`` prefix (applied for every successful metavariable
    combination). ``name`` carries no prefix; ``lines`` are the places of the body's
    lines, in order (one condition or atomic action each).
    """

    name: str
    body: tuple[Action, ...]
    optional: bool = True
    exhaustive: bool = False
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)
    lines: tuple[Location, ...] = attrs.field(default=(), eq=False, repr=False, kw_only=True)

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
