"""From the checked grammar AST (:mod:`ds_grammar.grammar.syntax`) to the engine's compiled form.

:func:`compile_grammar` turns a :class:`~ds_grammar.grammar.syntax.Grammar` read by
:func:`ds_grammar.grammar.loader.load_grammar` (structure, comments, placeholder substitution,
macros and ``*`` prefixes already settled, every problem reported with its place) into
the :class:`~ds_grammar.engine.compiled.EngineGrammar` the parser runs. Each label and atomic
action is translated directly to the engine's value (:func:`engine_label`,
:func:`engine_effect`), without printing and re-reading it; the IF/THEN/ELSE structure
comes from the AST.

- a lexical action's top-level IFs run in sequence (``IF THEN ite1; ite2``);
- a macro call is replaced by its body, in place;
- computational actions are put in the engine's DyLan order
  (:func:`ds_grammar.engine.computational.dylan_order`: Java ``HashMap`` iteration), split into
  optional and non-optional (``*``) ones;
- ``LexicalAction.left_adjustment`` becomes ``LexAction.left_adjust``.

>>> from ds_grammar.grammar.loader import parse_actions
>>> ite = compile_action(parse_actions("IF ?ty(e)\\nTHEN put(ty(e))\\nELSE abort"))
>>> str(ite)
'IF ?ty(e) THEN put(ty(e)) ELSE abort'
"""

from __future__ import annotations

from collections import Counter
from functools import cache

import re
from typing import assert_never

from ds_grammar.engine import actions as A
from ds_grammar.engine import labels as L
from ds_grammar.engine.compiled import EngineGrammar, LexAction
from ds_grammar.engine.computational import CompAction, dylan_order
from ds_grammar.engine.modality import Modality
from ds_grammar.errors import GrammarError
from ds_grammar.grammar import syntax as S
from ds_grammar.grammar.java_text import java_hash, templated_macros
from ds_grammar.grammar.sources import Sources
from ttr.errors import TTRError
from ttr.parse import parse as parse_formula
from ttr.types import Type

__all__ = ["compile_action", "compile_grammar", "engine_effect", "engine_label"]


def compile_grammar(grammar: S.Grammar) -> EngineGrammar:
    """The engine form of a loaded grammar (lexicon by word, computational actions)."""
    lexicon: dict[str, list[LexAction]] = {}
    templated = templated_macros(grammar)
    several = {w for w, n in Counter(la.word for la in grammar.lexical_actions).items() if n > 1}
    sources = Sources.of(grammar)
    for la in grammar.lexical_actions:
        action = _located(la.location, lambda la=la: compile_action(la.body))
        # DyLan's order of a word's entries needs their Java hash (two or more, on demand)
        jhash = cache(lambda la=la: java_hash(la, engine_label, engine_effect, templated)) \
            if la.word in several else None
        lexicon.setdefault(la.word, []).append(
            LexAction(la.word, la.name, action, left_adjust=la.left_adjustment,
                      java_hash_of=jhash,
                      where=sources.entry(la.word, len(lexicon.get(la.word, ()))))
        )
    comp = {
        ca.name: CompAction(
            ca.name, _located(ca.location, lambda ca=ca: compile_action(ca.body)), ca.optional
        )
        for ca in grammar.computational_actions
    }
    ordered = dylan_order([ca.name for ca in grammar.computational_actions])
    return EngineGrammar(
        {w: tuple(v) for w, v in lexicon.items()},
        tuple(comp[n] for n in ordered if comp[n].optional),
        tuple(comp[n] for n in ordered if not comp[n].optional),
        name=grammar.name,
        skipped=tuple(str(w) for w in grammar.warnings),
        speech_act_rules=grammar.speech_act_rules,
    )


def compile_action(body: tuple[S.Action, ...]) -> A.IfThenElse:
    """One engine ``IfThenElse`` for an action body (several top-level IFs in sequence)."""
    effects = _effects(body)
    if len(effects) == 1 and isinstance(effects[0], A.IfThenElse):
        return effects[0]
    return A.IfThenElse((), tuple(effects), ())


def _effects(actions: tuple[S.Action, ...]) -> list[A.Effect]:
    out: list[A.Effect] = []
    for a in actions:
        match a:
            case S.IfThenElse(conditions, then, orelse):
                out.append(
                    A.IfThenElse(
                        tuple(engine_label(c) for c in conditions),
                        tuple(_effects(then)),
                        tuple(_effects(orelse)),
                    )
                )
            case S.MacroCall(body=body):
                out.extend(_effects(body))
            case _:
                out.append(engine_effect(a))
    return out


def _located(loc: S.Location | None, build):  # type: ignore[no-untyped-def]
    """Run ``build``; an engine reader's complaint becomes a GrammarError at ``loc``."""
    try:
        return build()
    except (ValueError, L.LabelSyntaxError) as exc:
        raise GrammarError(
            f"the engine cannot read this action: {exc}",
            file=loc.file if loc else "<grammar>",
            line=loc.line if loc else 0,
            column=loc.column if loc else 0,
            text=loc.text if loc else "",
        ) from exc


# ------------------------------------------------------------------ AST -> engine values

_PRED_ARG = re.compile(r"^[A-Za-z0-9_\-*]+$")
_FEATURE = re.compile(r"^[A-Za-z0-9_]+$")


def engine_label(label: S.Label) -> L.Label:
    """The engine's value for a loader label (what :func:`ds_grammar.grammar.readers.read_label` reads from its text).

    Labels the engine has no value for (``sa:..``, ``W << T``, ``[M]L``, ``Ex.`` over
    anything but ``x``, ``fo(x)``, ``tn(x)``, ``?x``) raise :class:`~ds_grammar.engine.labels.LabelSyntaxError`.

    >>> from ds_grammar.grammar.loader import parse_label
    >>> engine_label(parse_label("¬<\\\\/1>Ex.x"))
    Not(label=Modal(modality=Modality(ops=(Op(up=False, path='1'),)), label=Exists(what='x')))
    >>> engine_label(parse_label("Person(s3)"))
    Pred(functor='person', args=('s3',))
    """
    match label:
        case S.TypeLabel(t):
            return L.Ty(_dstype(t))
        case S.FormulaLabel(f):
            return L.Fo(_formula(f))
        case S.TreeNodeLabel(address):
            return L.Pred("tn", _pred_args(str(address)))
        case S.FeatureLabel(name):
            if not _FEATURE.match(name):
                raise L.LabelSyntaxError(f"bad feature label {str(label)!r}")
            return L.Feature("+" + name)
        case S.BottomLabel():
            return L.BOTTOM_LABEL
        case S.PredicateLabel(functor, argument):
            return L.Pred(functor.lower(), _pred_args(str(argument)))
        case S.SpeakerLabel(a):
            return L.Pred("Speaker", _pred_args(str(a)))
        case S.PrevSpeakerLabel(a):
            return L.Pred("PrevSpeaker", _pred_args(str(a)))
        case S.AddresseeLabel(a):
            return L.Pred("Addressee", _pred_args(str(a)))
        case S.AssertionLabel(a):
            return L.Pred("Assert", _pred_args(str(a)))
        case S.CompleteTreeLabel():
            return L.Complete()
        case S.FormulaEqualityLabel(left, right):
            if L.is_meta_name(str(left)) and L.is_meta_name(str(right)):
                return L.Equals(L.Meta(str(left)), L.Meta(str(right)))
        case S.SubsumesLabel(target):
            if isinstance(target, S.MetaVariable) and L.is_meta_name(target.name):
                return L.Subsumes(L.Meta(target.name))
            raise L.LabelSyntaxError(f"subsumes needs a metavariable: {str(label)!r}")
        case S.Requirement(inner):
            return L.Req(engine_label(inner))
        case S.ExistentialLabel("x", inner):
            match inner:
                case S.BoundVariable("x"):
                    return L.Exists("x")
                case S.FormulaLabel(S.BoundVariable("x")):
                    return L.Exists("fo")
                case S.TreeNodeLabel(S.BoundVariable("x")):
                    return L.Exists("tn")
                case S.Requirement(S.BoundVariable("x")):
                    return L.Exists("?")
        case S.ModalLabel(modality, inner, universal=False):
            if isinstance(modality, S.MetaVariable):
                if L.is_meta_name(modality.name):
                    return L.MetaModal(L.Meta(modality.name), engine_label(inner))
            elif _ENGINE_MODALITY.fullmatch(str(modality)):
                return L.Modal(modality, engine_label(inner))
        case S.NegatedLabel(inner):
            return L.Not(engine_label(inner))
        case S.LabelConjunction(labels) if len(labels) > 1:
            return L.And(tuple(engine_label(x) for x in labels))
        case S.LabelDisjunction(labels) if len(labels) > 1:
            return L.Or(tuple(engine_label(x) for x in labels))
        case S.MetaVariable(name) if L.is_meta_name(name):
            return L.Meta(name)
        case _:
            pass
    raise L.LabelSyntaxError(f"unknown label {str(label)!r}")


_ENGINE_MODALITY = re.compile(r"<((?:/\\|\\/)[01L*UC]?)*>")


def _dstype(t: S.DSType) -> L.DSType:
    match t:
        case S.FunctionDSType(a, r):
            return L.Fn(_dstype(a), _dstype(r))
        case S.BasicDSType(name) | S.MetaVariable(name) | S.BoundVariable(name):
            if not re.match(r"^[A-Za-z][A-Za-z0-9_]*$", name):
                raise L.LabelSyntaxError(f"bad DS type {name!r}")
            return L.Meta(name) if L.is_meta_name(name) else name
        case _:
            assert_never(t)


def _formula(f: S.Formula) -> Type | L.Meta:
    text = str(f).strip()
    if L.is_meta_name(text):
        return L.Meta(text)
    try:
        return f.value() if isinstance(f, S.TTRFormula) else parse_formula(text)
    except (ValueError, TTRError, GrammarError) as e:
        raise L.LabelSyntaxError(f"bad formula {text!r}: {e}") from e


def _pred_args(text: str) -> tuple[str | L.Meta, ...]:
    args = tuple(a.strip() for a in text.split(",")) if text.strip() else ()
    if any(not _PRED_ARG.match(a) for a in args):
        raise L.LabelSyntaxError(f"bad predicate arguments {text!r}")
    return tuple(L.Meta(a) if L.is_meta_name(a) else a for a in args)


def _target(m: S.ModalityTerm) -> Modality | L.Meta:
    if isinstance(m, S.MetaVariable):
        if L.is_meta_name(m.name):
            return L.Meta(m.name)
        raise A.ActionSyntaxError(f"bad modality {m.name!r}")
    return m


def engine_effect(action: S.Action) -> A.Effect:
    """The engine's value for an atomic loader action (what
    :func:`ds_grammar.grammar.readers.read_effect` reads from its text); ``gofirst``,
    ``copy_content`` and ``freshput`` of a label the engine has no value for raise :class:`~ds_grammar.engine.actions.ActionSyntaxError`. The actions without
    arguments are one class for the grammar and the engine and come back as they are;
    ``put``, ``delete``, ``ttrput`` and ``conjoin`` keep their class, over the engine's
    label or formula.

    >>> from ds_grammar.grammar.loader import parse_action
    >>> engine_effect(parse_action("go(/\\\\1)"))
    Go(target=Modality(ops=(Op(up=True, path='1'),)))
    """
    match action:
        case S.Make(modality):
            if len(modality.ops) != 1 or modality.ops[0].up:
                raise A.ActionSyntaxError(f"make needs one downward step: {str(action)!r}")
            return A.Make(modality.ops[0].path)
        case S.Go(m):
            return A.Go(_target(m))
        case S.Merge(m):
            return A.Merge(_target(m))
        case S.Put(label):
            return A.Put(engine_label(label))
        case S.Delete(label):
            return A.Delete(engine_label(label))
        case S.TTRPut(f):
            value = _formula(f)
            if isinstance(value, L.Meta):
                value = parse_formula(value.name)
            return A.TTRPut(value)
        case S.FreshPut(label):  # DyLan's freshput: the label text read as a formula
            try:
                return A.TTRPut(parse_formula(str(label)))
            except (ValueError, TTRError) as e:
                raise A.ActionSyntaxError(f"{e} in action {str(action)!r}") from e
        case S.Conjoin(f):
            return A.Conjoin(_formula(f))
        case S.Abort() | S.DoNothing() | S.BetaReduce() | S.AddAxiom() | S.Unreduce():
            return action  # one class for the grammar and the engine
        case S.GroundToRoot():
            return A.NoOp("ground")
        case S.InferSpeechAct():
            return A.NoOp("infer-sa")
        case S.GoFirst() | S.CopyContent() | S.IfThenElse() | S.MacroCall():
            raise A.ActionSyntaxError(f"unknown action {str(action)!r}")
        case _:
            assert_never(action)
