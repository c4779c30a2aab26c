r"""How actions build trees, checked without running them: the problems that would make
the engine fail on a tree, or make a branch of an action never succeed.

:func:`check_trees` follows every path through each lexical action (as instantiated for
each lexicon line, macro bodies in place) and each computational action, keeping what
is certain about the nodes around the pointer: the nodes the path makes (their daughters
are exactly those it makes), the labels its conditions test and its ``put`` lines add,
the daughters a condition says are absent (``¬<\/0>Ex.x``). A path ends at ``abort`` or
at the end of the action; once the pointer moves along a modality that cannot be
followed statically (a metavariable, ``\/*`` to a node not made here, the context) the
rest of the path is not checked. It reports, at the line responsible:

- a node that would carry two different DS types (``ty(..)`` / ``?ty(..)``): a node has
  one type, so a tree with both never completes and its content cannot be computed
  (a macro that lost its ``go(\/0)`` puts the complement's ``?ty(e)`` on the predicate);
- a functor daughter whose type does not fit its mother or its argument (``ty(e>(e>t))``
  under a ``?ty(e)``);
- a node made here that never gets a type or a type requirement;
- a node that ends a lexical action with one fixed daughter (``\/0`` or ``\/1``) but not
  the other: a DS node has both or none, and the meaning of such a tree cannot be
  computed (also when the node was there before the action: unless a condition or a
  ``go`` says the sister exists, the action must test for it or make it);
- a ``go`` to a daughter that certainly does not exist (nothing made it and a condition
  said it is absent, or its mother was made here without it): that branch never succeeds;
- a function formula (``R^(..)``) on a node of basic type (``ty(e)``).

>>> from ds_grammar.grammar.loader import load_grammar_texts
>>> g = load_grammar_texts({"lexicon.txt": "john proper john",
...     "lexical-actions.txt": "proper(NAME)\nIF ?ty(e)\nTHEN put(ty(t))\nELSE abort",
...     "computational-actions.txt": ""})
>>> [p.message for p in check_trees(g)]
['this node would carry both ?ty(e) and ty(t): a node has one DS type']
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import attrs

from ds_grammar.engine.modality import Modality, Op
from ds_grammar.errors import GrammarError
from ds_grammar.grammar import syntax as S
from ds_grammar.grammar.files import keyword
from ttr.types import Lambda

__all__ = ["check_trees"]

MAX_PATHS = 4000
"""Paths followed per action before the rest of its paths are left unchecked."""

Step = tuple[bool, str]
"""One move: (upwards, "0" | "1" | "L" | "*")."""
Address = tuple[Step, ...]
"""A node relative to the node the action starts on, as the moves that reach it."""

_FIXED = ("0", "1", "L")


@attrs.frozen
class _At:
    """An action with the place of its line (and, for an IF, its located parts)."""

    action: Any
    where: S.Location | None
    conditions: tuple[tuple[S.Label, S.Location | None], ...] = ()
    then: tuple[_At, ...] = ()
    orelse: tuple[_At, ...] = ()
    body: tuple[_At, ...] = ()
    note: str | None = None


@attrs.define
class _Node:
    labels: set[Any] = attrs.field(factory=set)
    typed: bool = False
    fresh: bool = False
    touched: bool = False
    present: set[str] = attrs.field(factory=set)
    absent: set[str] = attrs.field(factory=set)
    made_at: _At | None = None
    formula: Any = None
    formula_at: _At | None = None

    def copy(self) -> _Node:
        return attrs.evolve(self, labels=set(self.labels), present=set(self.present),
                            absent=set(self.absent))


@attrs.define
class _State:
    nodes: dict[Address, _Node]
    pointer: Address | None = ()

    def copy(self) -> _State:
        return _State({a: n.copy() for a, n in self.nodes.items()}, self.pointer)

    def node(self, at: Address) -> _Node:
        if at not in self.nodes:
            self.nodes[at] = _Node()
        return self.nodes[at]


class _Report:
    """The problems found, one per place and message, the first context kept as a note."""

    def __init__(self) -> None:
        self.problems: dict[tuple[str, int, int, str], GrammarError] = {}

    def add(self, at: _At | None, message: str, hint: str | None = None,
            severity: str = "error") -> None:
        if at is None or at.where is None:
            return
        w = at.where
        stripped = w.text.strip()
        offset = keyword(stripped)[2] if stripped else 0
        key = (w.file, w.line, w.column + offset, message)
        if key not in self.problems:
            self.problems[key] = GrammarError(
                message, file=w.file, line=w.line, column=w.column + offset, text=w.text,
                hint=hint, note=at.note, severity=severity,
            )


def check_trees(grammar: S.Grammar) -> list[GrammarError]:
    """Every problem in how ``grammar``'s lexical and computational actions build trees."""
    report = _Report()
    macros = _macro_index(grammar)
    done: set[tuple[Any, ...]] = set()
    for la in grammar.lexical_actions:
        key = (la.body, la.location)
        if key in done:
            continue
        done.add(key)
        entry = la.entry_location
        note = f"for '{la.word}' ({entry.file}:{entry.line})" if entry else None
        items = _locate(la.body, la.lines, macros, note)
        _explore(items, report, lexical=True)
    for ca in grammar.computational_actions:
        _explore(_locate(ca.body, ca.lines, macros, None), report, lexical=False)
    return list(report.problems.values())


# ------------------------------------------------------------------ located actions


def _macro_index(grammar: S.Grammar) -> dict[str, S.LexicalMacro]:
    return {m.name: m for m in grammar.macros}


def _macro_of(call: S.MacroCall, macros: dict[str, S.LexicalMacro]) -> S.LexicalMacro | None:
    keys = [call.name, f"{call.name}({','.join(call.arguments)})"]
    return next((macros[k] for k in keys if k in macros), None)


def _locate(body: tuple[S.Action, ...], lines: tuple[S.Location, ...],
            macros: dict[str, S.LexicalMacro], note: str | None) -> tuple[_At, ...]:
    """``body`` with each action paired with its line (one line each, in order); without
    the right number of lines, no places (nothing is reported for that body)."""
    places: Iterator[S.Location | None] = iter(lines)
    located = _located(body, places, macros, note)
    if next(places, None) is not None or _count(body) != len(lines):
        return _located(body, iter(()), macros, note)
    return located


def _count(actions: tuple[S.Action, ...]) -> int:
    n = 0
    for a in actions:
        if isinstance(a, S.IfThenElse):
            n += len(a.conditions) + _count(a.then) + _count(a.orelse)
        else:
            n += 1
    return n


def _located(actions: tuple[S.Action, ...], places: Iterator[S.Location | None],
             macros: dict[str, S.LexicalMacro], note: str | None) -> tuple[_At, ...]:
    out: list[_At] = []
    for a in actions:
        match a:
            case S.IfThenElse(conditions, then, orelse):
                conds = tuple((c, next(places, None)) for c in conditions)
                th = _located(then, places, macros, note)
                el = _located(orelse, places, macros, note)
                out.append(_At(a, conds[0][1] if conds else None, conds, th, el, note=note))
            case S.MacroCall(body=body):
                where = next(places, None)
                macro = _macro_of(a, macros)
                inner_note = f"in macro '{a}' called at {where}" if where else note
                if note and where:
                    inner_note += f" {note}"
                mlines = tuple(loc for loc, _ in macro.lines) if macro else ()
                inner = _locate(body, mlines, macros, inner_note)
                out.append(_At(a, where, body=inner, note=note))
            case _:
                out.append(_At(a, next(places, None), note=note))
    return tuple(out)


# ------------------------------------------------------------------ the paths


def _explore(items: tuple[_At, ...], report: _Report, *, lexical: bool) -> None:
    """Follow every path through ``items`` from a node about which nothing is known."""
    stack: list[tuple[tuple[_At, ...], _State]] = [(items, _State({(): _Node()}))]
    paths = 0
    while stack and paths < MAX_PATHS:
        todo, state = stack.pop()
        while todo:
            first, todo = todo[0], todo[1:]
            match first.action:
                case S.IfThenElse():
                    if first.orelse:
                        stack.append((first.orelse + todo, state.copy()))
                    if not first.then:
                        state = None  # type: ignore[assignment]
                        break
                    for cond, where in first.conditions:
                        _know(state, cond, state.pointer)
                    todo = first.then + todo
                case S.MacroCall():
                    todo = first.body + todo
                case _:
                    if not _step(state, first, report):
                        state = None  # type: ignore[assignment]
                        break
        if state is not None:
            paths += 1
            _finish(state, report, lexical)


def _step(state: _State, at: _At, report: _Report) -> bool:
    """Carry out one atomic action on ``state``; False when the path ends (abort, or a
    move that cannot succeed)."""
    a = at.action
    match a:
        case S.Abort():
            return False
        case S.Make(modality):
            _make(state, modality, at)
        case S.Go(modality):
            return _go(state, modality, at, report)
        case S.Put(label):
            _put(state, label, at, report)
        case S.Delete(label):
            _delete(state, label)
        case S.TTRPut(formula) | S.FreshPut(formula):
            node = _pointed(state)
            if node is not None and node.formula is None:
                node.formula, node.formula_at, node.touched = formula, at, True
        case S.BetaReduce():
            _beta(state, at, report)
        case S.Merge() | S.CopyContent() | S.Conjoin() | S.GoFirst():
            state.pointer = None
        case S.Unreduce() | S.AddAxiom():
            state.pointer = None
        case _:
            pass
    return True


def _pointed(state: _State) -> _Node | None:
    return None if state.pointer is None else state.node(state.pointer)


def _move(at: Address, op: Op) -> Address | None:
    """The address one move away, None when it cannot be told statically (or the move
    cannot succeed: a ``/\\0`` from a ``\\/1`` daughter; see :func:`_impossible`)."""
    if op.path not in _FIXED + ("*",):
        return None
    if at and at[-1] == (not op.up, op.path):
        return at[:-1]
    if op.up and at and not at[-1][0]:
        return None
    return at + ((op.up, op.path),)


def _impossible(at: Address, op: Op) -> bool:
    return bool(op.up and op.path in _FIXED + ("*",) and at and not at[-1][0]
                and at[-1][1] != op.path)


def _exists(state: _State, at: Address) -> bool | None:
    """True/False when it is certain that the node at ``at`` exists or not, else None."""
    if not at:
        return True
    up, step = at[-1]
    if up:
        return None
    mother = state.nodes.get(at[:-1])
    if mother is None:
        return None
    if step in mother.present:
        return True
    if step in _FIXED and (step in mother.absent or mother.fresh):
        return False
    return None


def _make(state: _State, modality: Modality, at: _At) -> None:
    if state.pointer is None or len(modality.ops) != 1:
        return
    step = modality.ops[0].path
    here = state.node(state.pointer)
    target = state.pointer + ((False, step),)
    if _exists(state, target):
        return
    fresh = step in here.absent or here.fresh
    here.present.add(step)
    here.touched = True
    state.nodes[target] = _Node(fresh=fresh, touched=True, made_at=at)


def _go(state: _State, modality: S.ModalityTerm, at: _At, report: _Report) -> bool:
    if state.pointer is None:
        return True
    if not isinstance(modality, Modality):
        state.pointer = None
        return True
    here: Address | None = state.pointer
    for op in modality.ops:
        if here is None:
            break
        if _impossible(here, op):
            report.add(at, f"go({str(modality)[1:-1]}) cannot succeed here: the pointer is on "
                       f"a {_step_text(here[-1])} daughter, not a \\/{op.path} one")
            return False
        nxt = _move(here, op)
        if nxt is not None and not op.up and _exists(state, nxt) is False:
            report.add(at, f"go({str(modality)[1:-1]}) cannot succeed here: there is no "
                       f"\\/{op.path} daughter (nothing made it)",
                       hint=f"make(\\/{op.path}) first")
            return False
        if nxt is not None and not op.up:
            state.node(here).present.add(op.path)  # the go succeeded: the daughter is there
        here = nxt
    state.pointer = here
    return True


def _step_text(step: Step) -> str:
    return ("/\\" if step[0] else "\\/") + step[1]


# ------------------------------------------------------------------ labels


def _ground(x: Any) -> bool:
    """No metavariable or bound variable anywhere in a label or a DS type."""
    match x:
        case S.MetaVariable() | S.BoundVariable():
            return False
        case S.FunctionDSType(a, r):
            return _ground(a) and _ground(r)
        case S.TypeLabel(t) | S.Requirement(S.TypeLabel(t)):
            return _ground(t)
        case S.PredicateLabel(_, arg):
            return _ground(arg)
        case S.FeatureLabel() | S.BottomLabel() | S.Const() | S.BasicDSType():
            return True
        case S.Requirement(inner):
            return _ground(inner)
        case _:
            return False


def _type_of(label: Any) -> S.DSType | None:
    """The DS type a ``ty(T)`` or ``?ty(T)`` label gives its node."""
    match label:
        case S.TypeLabel(t) | S.Requirement(S.TypeLabel(t)):
            return t
        case _:
            return None


def _types(node: _Node) -> list[Any]:
    return [lab for lab in node.labels if _type_of(lab) is not None]


def _know(state: _State, cond: S.Label, at: Address | None) -> None:
    """What a condition that held says about the node at ``at`` and those around it."""
    if at is None:
        return
    match cond:
        case S.NegatedLabel(S.ModalLabel(Modality(ops=(Op(up=False, path=step),)),
                                         S.ExistentialLabel("x", S.BoundVariable("x")), False)):
            if step in _FIXED:
                state.node(at).absent.add(step)
        case S.ModalLabel(Modality() as m, inner, False) if not m.is_context:
            here: Address | None = at
            for op in m.ops:
                if here is None or _impossible(here, op):
                    return
                nxt = _move(here, op)
                if nxt is not None and not op.up:
                    state.node(here).present.add(op.path)
                here = nxt
            _know(state, inner, here)
        case S.LabelConjunction(labels):
            for lab in labels:
                _know(state, lab, at)
        case _:
            node = state.node(at)
            if _type_of(cond) is not None:
                node.typed = True
            if _ground(cond):
                node.labels.add(cond)


def _put(state: _State, label: S.Label, at: _At, report: _Report) -> None:
    node = _pointed(state)
    if node is None:
        return
    node.touched = True
    t = _type_of(label)
    if t is not None:
        node.typed = True
        if _ground(label):
            clash = [x for x in _types(node) if _ground(x) and _type_of(x) != t]
            if clash:
                report.add(at, f"this node would carry both {clash[0]} and {label}: a node has "
                           "one DS type")
    if _ground(label):
        node.labels.add(label)


def _delete(state: _State, label: S.Label) -> None:
    node = _pointed(state)
    if node is None:
        return
    if _ground(label):
        node.labels.discard(label)
        return
    kind = type(label.label) if isinstance(label, S.Requirement) else type(label)
    node.labels = {x for x in node.labels
                   if not (type(x) is type(label) and (not isinstance(x, S.Requirement)
                                                       or type(x.label) is kind))}
    if _type_of(label) is not None and not _types(node):
        node.typed = False


def _beta(state: _State, at: _At, report: _Report) -> None:
    if state.pointer is None:
        return
    fn = state.nodes.get(state.pointer + ((False, "1"),))
    node = state.node(state.pointer)
    ft = next((_type_of(x) for x in _types(fn) if _ground(x)), None) if fn else None
    if isinstance(ft, S.FunctionDSType):
        _put(state, S.TypeLabel(ft.result), at, report)
    else:
        node.typed = True


# ------------------------------------------------------------------ the end of a path


def _finish(state: _State, report: _Report, lexical: bool) -> None:
    for address, node in state.nodes.items():
        if node.fresh and not node.typed and state.pointer is not None:
            report.add(node.made_at, "the node made here never gets a type or a type "
                       "requirement (ty(..) or ?ty(..))")
        if lexical and state.pointer is not None:
            _one_daughter(state, address, node, report)
        _functor_fits(state, address, node, report)
        _formula_fits(node, report)


def _one_daughter(state: _State, address: Address, node: _Node, report: _Report) -> None:
    made = [s for s in ("0", "1") if s in node.present]
    if len(made) != 1:
        return
    other = "1" if made[0] == "0" else "0"
    daughter = state.nodes.get(address + ((False, made[0]),))
    if node.fresh or other in node.absent:
        report.add(daughter.made_at if daughter else None,
                   f"this makes a \\/{made[0]} daughter and nothing makes its \\/{other} "
                   "sister: a DS node has both fixed daughters or none, and the meaning of "
                   "such a tree cannot be computed")
    elif daughter is not None and daughter.made_at is not None:
        report.add(daughter.made_at,
                   f"this makes a \\/{made[0]} daughter of a node this action did not make, "
                   f"and nothing here says its \\/{other} sister exists: where it does not, "
                   "the tree's meaning cannot be computed",
                   hint=f"test for the sister first (<\\/{other}>Ex.x), or make it too")


def _first_type(node: _Node | None) -> Any:
    if node is None:
        return None
    return next((_type_of(x) for x in _types(node) if _ground(x)), None)


def _functor_fits(state: _State, address: Address, node: _Node, report: _Report) -> None:
    fn = state.nodes.get(address + ((False, "1"),))
    ft = _first_type(fn)
    if fn is None or not isinstance(ft, S.FunctionDSType):
        return
    arg = state.nodes.get(address + ((False, "0"),))
    mine, theirs = _first_type(node), _first_type(arg)
    where = fn.made_at or (arg.made_at if arg else None) or node.made_at
    if not (fn.touched or node.touched or (arg is not None and arg.touched)):
        return
    if mine is not None and mine != ft.result:
        report.add(where, f"a ty({ft}) functor under a node of type {mine}: it gives "
                   f"{ft.result}")
    if theirs is not None and theirs != ft.argument:
        report.add(where, f"a ty({ft}) functor beside an argument of type {theirs}: it "
                   f"takes {ft.argument}")


def _formula_fits(node: _Node, report: _Report) -> None:
    t = _first_type(node)
    if node.formula_at is None or not isinstance(t, S.BasicDSType):
        return
    if not isinstance(node.formula, S.TTRFormula):
        return
    try:
        value = node.formula.value()
    except GrammarError:
        return
    if isinstance(value, Lambda):
        report.add(node.formula_at, f"a function formula on a node of type {t}",
                   hint="a lambda abstract R^(..) goes on a node of function type (e>t, cn>e, ...)")
