r"""DyLan text read straight to engine values: one label, one DS type, one atomic action,
one action body.

Each goes through the grammar loader's line reader (the one reader of DyLan notation,
:mod:`ds_grammar.grammar.lines`) and :mod:`ds_grammar.grammar.compile`; a problem is the
engine's :class:`~ds_grammar.engine.labels.LabelSyntaxError` or
:class:`~ds_grammar.engine.actions.ActionSyntaxError`.

>>> read_label("¬<\\/1>Ex.x")
Not(label=Modal(modality=Modality(ops=(Op(up=False, path='1'),)), label=Exists(what='x')))
>>> read_label("?ty(e>(e>t))")
Req(label=Ty(type=Fn(arg='e', res=Fn(arg='e', res='t'))))
>>> str(read_dstype("e>e>t")), str(read_dstype("(e>t)>t"))
('e>(e>t)', '(e>t)>t')
>>> read_effect("go(/\\1)")
Go(target=Modality(ops=(Op(up=True, path='1'),)))
>>> str(read_action(["IF ?ty(e)", "THEN put(ty(e))", "ELSE abort"]))
'IF ?ty(e) THEN put(ty(e)) ELSE abort'
"""

from __future__ import annotations

from collections.abc import Sequence

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import ActionSyntaxError, Effect, IfThenElse
from ds_grammar.errors import GrammarError
from ds_grammar.grammar.compile import compile_action, engine_effect, engine_label
from ds_grammar.grammar.lines import parse_action, parse_label
from ds_grammar.grammar.loader import parse_actions

__all__ = ["read_action", "read_dstype", "read_effect", "read_label"]


def read_label(text: str) -> L.Label:
    """One DyLan label (a node decoration or a condition) as the engine's value."""
    try:
        return engine_label(parse_label(text))
    except GrammarError as e:
        raise L.LabelSyntaxError(str(e)) from e


def read_dstype(text: str) -> L.DSType:
    """``e``, ``e>t``, ``e>(e>t)``, ``cn>(e>t)``, ``Y>X`` (right associative)."""
    label = read_label(f"ty({text})")
    if not isinstance(label, L.Ty):
        raise L.LabelSyntaxError(f"bad DS type {text!r}")
    return label.type


def read_effect(text: str) -> Effect:
    """One atomic action (``make(\\/1)``, ``put(?ty(e))``, ``ttrput([x:e])``...)."""
    try:
        return engine_effect(parse_action(text))
    except ActionSyntaxError:
        raise
    except (GrammarError, L.LabelSyntaxError) as e:
        raise ActionSyntaxError(f"{e} in action {text!r}") from e


def read_action(lines: Sequence[str]) -> IfThenElse:
    """An action body (lines, comments already removed), as the grammar loader reads it.

    A body that does not start with ``IF`` is a plain effect sequence (a macro body),
    read as ``IF THEN effects``.
    """
    ls = [ln for ln in lines if ln.strip()]
    if not ls:
        raise ActionSyntaxError("empty action")
    if not ls[0].lstrip().startswith("IF"):
        return IfThenElse((), tuple(read_effect(x) for x in ls), ())
    try:
        return compile_action(parse_actions("\n".join(ls)))
    except (GrammarError, L.LabelSyntaxError) as e:
        raise ActionSyntaxError(str(e)) from e
