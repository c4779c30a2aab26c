"""How the parser reached its parse: for every word, the computational actions that fired
(in order) and the lexical entry whose action was applied.

:func:`derive` parses the words (the parser is not changed: nothing is recorded while it
parses) and then walks back from the reported parse, the first hypothesis of the last
state: for each word it finds the hypothesis of the state before that the word's edge came
from (the first in the parser's order) and replays that edge with recording (the closure
under the computational actions, :func:`traced_closure`, and each entry of the word:
:func:`attempts`, in the parser's order and environments). So tracing costs nothing when it
is not asked for, and a derivation is a real path: replayed, it gives the reported tree.

In DyLan's order a word read as a repair (:mod:`~ds_grammar.engine.repair`) is one step
with ``repair`` set: its entry ran where the words it replaced were read, and the steps
before it are those of the parse it repaired (a disfluency or marker is passed through).

Law (a Hypothesis test of the same name): ``derivation_reaches_the_parse``: the tree of a
derivation's last step is the tree of the parse state it explains.

>>> from ds_grammar.grammar.loader import load_grammar_texts
>>> from ds_grammar.grammar.compile import compile_grammar
>>> from ds_grammar.engine.parser import Parser
>>> g = compile_grammar(load_grammar_texts({
...     "lexicon.txt": "john proper john\\nsnores v snore",
...     "lexical-actions.txt": "proper(NAME)\\nIF ?ty(e)\\nTHEN put(ty(e))\\ndelete(?ty(e))\\n"
...         "ttrput([x==NAME:e|head==x:e])\\nELSE abort\\n\\n"
...         "v(PRED)\\nIF ?ty(e>t)\\nTHEN put(ty(e>t))\\ndelete(?ty(e>t))\\n"
...         "ttrput(R^(R ++ [e==PRED:es|head==e:es|p==subj(e, R.head):t]))\\nELSE abort",
...     "computational-actions.txt": "intro\\nIF ?ty(t)\\n¬<\\\\/0>Ex.x\\nTHEN make(\\\\/1)\\ngo(\\\\/1)\\n"
...         "put(?ty(e>t))\\ngo(/\\\\1)\\nmake(\\\\/0)\\ngo(\\\\/0)\\nput(?ty(e))\\nELSE abort\\n\\n"
...         "completion\\nIF ty(X)\\n</\\\\>Ex.x\\nTHEN go(/\\\\)\\nELSE abort\\n\\n"
...         "anticipation\\nIF <\\\\/1>Ex.?x\\nTHEN go(\\\\/1)\\nELSE abort"}))
>>> d = derive(Parser(g), ["john", "snores"])
>>> [(s.word, s.entry.name, [f.name for f in s.fired]) for s in d.steps]
[('john', 'proper', ['intro']), ('snores', 'v', ['completion', 'anticipation'])]
>>> d.steps[-1].tree.pointer
'01'
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Protocol

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import Env
from ds_grammar.engine.compiled import LexAction
from ds_grammar.engine.computational import (
    MAX_ADJUST_STEPS,
    CompAction,
    closure_iter,
    may_succeed,
)
from ds_grammar.engine.interpreter import execute, wants_new_clause
from ds_grammar.engine.parser import (
    AXIOM_REQUIREMENT,
    MAX_PARENTS,
    PASS_THROUGH_WORDS,
    Hypothesis,
    Parser,
    ParseState,
)
from ds_grammar.engine.repair import FORCED_REPAIR, REPAIRANDA, RESTARTERS
from ds_grammar.engine.tree import Tree

__all__ = ["Attempt", "Derivation", "Fired", "Reached", "Step", "Where", "attempts",
           "derivation_lines", "derive", "fired_text", "traced_closure", "word_env"]


@attrs.frozen
class Fired:
    """A computational action that fired: its name, whether it is optional (the ``*``
    ones are applied to a fixpoint after every step), and the pointer when it fired."""

    name: str
    optional: bool
    at: str


@attrs.frozen
class Reached:
    """A hypothesis of a closure and the computational actions that led to it, in order."""

    hypothesis: Hypothesis
    fired: tuple[Fired, ...]


@attrs.frozen
class Step:
    """One word of a derivation: the computational actions fired before the word's action
    (``fired``), the lexical entry applied (``entry``, the ``index``-th of the word's
    entries; None when the word failed or is one the parser passes through), whether its
    edge started a new clause, and the tree after the word."""

    word: str
    ok: bool
    entry: LexAction | None
    index: int | None
    fired: tuple[Fired, ...]
    tree: Tree
    new_clause: bool = False
    repair: bool = False
    """DyLan's order: the word was read as a repair of the words before it."""


@attrs.frozen
class Derivation:
    """The steps that lead to a parse state's first hypothesis, one per word."""

    steps: tuple[Step, ...]
    state: ParseState


def word_env(parser: Parser, speaker: str, prev_speaker: str | None) -> Env:
    """The environment a word of ``speaker`` is parsed in (as the parser builds it)."""
    others = [p for p in parser.participants if p != speaker]
    return Env(speaker=speaker, prev_speaker=prev_speaker,
               addressee=others[0] if len(others) == 1 else None)


def _recent_complete(context: tuple[Tree, ...]) -> tuple[Tree, ...]:
    for t in reversed(context):
        if t.is_complete(lambda x: isinstance(x, L.Req)):
            return (t,)
    return ()


def _closure_env(parser: Parser, env: Env, hyp: Hypothesis) -> Callable[[tuple[Tree, ...]], Env]:
    """The environment the parser runs actions in on the closure items of ``hyp`` (by the
    item's context): in DyLan's order every run reads the tree ``hyp`` carries for
    ``</\\C>``; otherwise the most recent complete earlier clause."""
    if parser.order == "dylan":
        fixed = attrs.evolve(env, context=(hyp.ctx,)) if hyp.ctx is not None else env
        return lambda context: fixed
    return lambda context: attrs.evolve(env, context=_recent_complete(context)) if context else env


def _adjust(tree: Tree, actions: Sequence[CompAction], env: Env) -> tuple[Tree, list[Fired]]:
    """:func:`~ds_grammar.engine.computational.adjust`, recording the actions that changed
    the tree (the same loop: rounds in order until a whole cycle changes nothing)."""
    fired: list[Fired] = []
    n = len(actions)
    unchanged = 0
    for i in range(MAX_ADJUST_STEPS * n):
        ca = actions[i % n]
        res = execute(ca.action, tree, env) if may_succeed(ca.action, tree) else None
        if res is not None and res != tree:
            fired.append(Fired(ca.name, False, tree.pointer))
            tree = res
            unchanged = 0
        else:
            unchanged += 1
            if unchanged == n:
                break
    return tree, fired


def _new_clause(r: Tree, h: Hypothesis) -> Hypothesis:
    """The hypothesis after a tree asked for a new clause (``addaxiom``), as the parser
    makes it: a fresh axiom, the finished tree appended to the context."""
    fresh = Tree.axiom(AXIOM_REQUIREMENT).with_counters(
        tuple((k, v) for k, v in r.counters if k != "__addaxiom__"))
    return attrs.evolve(h, tree=fresh, context=h.context + (r.with_counters(fresh.counters),))


def _after(r: Tree, h: Hypothesis) -> Hypothesis:
    return _new_clause(r, h) if wants_new_clause(r) else attrs.evolve(h, tree=r)


def traced_closure(parser: Parser, hyp: Hypothesis, env: Env) -> Iterator[Reached]:
    """The closure of ``hyp`` under the parser's computational actions, in the parser's
    order (:func:`~ds_grammar.engine.computational.closure_iter`), each hypothesis with the
    actions that led to it from ``hyp`` (``env``: the word's environment)."""
    g = parser.grammar
    env_of = _closure_env(parser, env, hyp)
    trail: list[tuple[Hypothesis | None, Fired | None, list[Fired]]] = []
    last: list[tuple[Hypothesis, Fired]] = []

    def run(ca: CompAction, h: Hypothesis) -> Hypothesis | None:
        if not may_succeed(ca.action, h.tree):
            return None
        r = execute(ca.action, h.tree, env_of(h.context))
        if r is None:
            return None
        last.append((h, Fired(ca.name, True, h.tree.pointer)))
        return _after(r, h)

    def adj(h: Hypothesis) -> Hypothesis:
        t, fired = _adjust(h.tree, g.nonoptional, env_of(h.context))
        source, action = last.pop() if last else (None, None)
        trail.append((source, action, fired))
        return h if t is h.tree else attrs.evolve(h, tree=t)

    paths: dict[int, tuple[Fired, ...]] = {}
    for n, reached in enumerate(closure_iter(hyp, g.optional, run, adj)):
        source, action, fired = trail[n]
        before = paths.get(id(source), ()) if source is not None else ()
        path = before + ((action,) if action is not None else ()) + tuple(fired)
        paths.setdefault(id(reached), path)
        yield Reached(reached, path)


@attrs.frozen
class Attempt:
    """A lexical entry tried on a tree, as the parser tries it: the entry (the ``index``-th
    of the word's), the hypothesis it is applied to (a closure item, or ``hyp`` itself for
    an entry without left adjustment), the environment, and the actions fired before."""

    index: int
    entry: LexAction
    source: Hypothesis
    env: Env
    fired: tuple[Fired, ...]


def attempts(parser: Parser, hyp: Hypothesis, word: str, env: Env) -> Iterator[Attempt]:
    """Every application of ``word``'s entries the parser makes from ``hyp``, in its
    creation order (entries without left adjustment on ``hyp`` itself)."""
    entries = parser.grammar.lexicon.get(word, ())
    if parser.order == "dylan":
        fixed = _closure_env(parser, env, hyp)(())
        for index, la in enumerate(entries):
            if not la.left_adjust:
                yield Attempt(index, la, hyp, fixed, ())
    env_of = _closure_env(parser, env, hyp)
    for k, reached in enumerate(traced_closure(parser, hyp, env)):
        h = reached.hypothesis
        for index, la in enumerate(entries):
            if la.left_adjust:
                yield Attempt(index, la, h, env_of(h.context), reached.fired)
            elif k == 0 and parser.order != "dylan":
                yield Attempt(index, la, hyp, env, ())


def _edges(parser: Parser, hyp: Hypothesis, word: str,
           env: Env) -> Iterator[tuple[Hypothesis, Step]]:
    """Every edge ``word`` makes out of ``hyp``, with its path."""
    for a in attempts(parser, hyp, word, env):
        r = execute(a.entry.action, a.source.tree, a.env)
        if r is not None:
            nh = _after(r, a.source)
            yield nh, Step(word, True, a.entry, a.index, a.fired, nh.tree, wants_new_clause(r))


def _step_to(parser: Parser, before: ParseState, word: str, speaker: str,
             target: Hypothesis) -> tuple[Hypothesis, Step] | None:
    """The hypothesis of ``before`` whose edge for ``word`` leads to ``target``, with that
    edge (the first such hypothesis and edge in the parser's order)."""
    env = word_env(parser, speaker, before.prev_speaker)
    for n, parent in enumerate(before.level):
        if n >= MAX_PARENTS:
            return None
        for child, step in _edges(parser, parent, word, env):
            if child.tree == target.tree and child.context == target.context:
                return parent, step
    return None


def derive(parser: Parser, words: Sequence[str], speaker: str = "usr") -> Derivation:
    """The derivation of the parse of ``words`` (unknown and unparsable words fail and are
    skipped, as ``parser.parse(words, unknown="fail")`` does)."""
    states = [parser.start()]
    for w in words:
        states.append(states[-1].advance(w, speaker, unknown="fail"))
    target = states[-1].first
    steps: list[Step] = []
    for i in range(len(words) - 1, -1, -1):
        word, before, after = words[i], states[i], states[i + 1]
        passed = _passed(parser, word, before)
        if passed or not after.last_ok:
            steps.append(Step(word, passed, None, None, (), target.tree))
            continue
        repaired = _repair_step(parser, word, target)
        if repaired is not None:
            target, step = repaired
            steps.append(step)
            continue
        found = _step_to(parser, before, word, speaker, target)
        if found is None:  # the parse is not reachable by a replayed edge: say so, do not guess
            raise RuntimeError(f"no edge of {word!r} reaches the reported parse")
        target, step = found
        steps.append(step)
    return Derivation(tuple(reversed(steps)), states[-1])


def _passed(parser: Parser, word: str, before: ParseState) -> bool:
    """The parser passes ``word`` through (a disfluency or repair marker)."""
    if parser.order == "dylan":
        return word in REPAIRANDA or word in FORCED_REPAIR or before.pending is None and \
            word in RESTARTERS and before.repairing
    return word in PASS_THROUGH_WORDS


def _repair_step(parser: Parser, word: str,
                 target: Hypothesis) -> tuple[Hypothesis, Step] | None:
    """DyLan's order: the step of a word read as a repair (the parse it repaired, and the
    step), when ``target`` was made by one."""
    edge = target.edge
    if edge is None or edge.src is not None or edge.word != word:
        return None
    entries = parser.grammar.lexicon.get(word, ())
    index = next((i for i, la in enumerate(entries) if la.name == edge.entry), None)
    if index is None:
        return None
    step = Step(word, True, entries[index], index, (), target.tree, repair=True)
    return edge.source, step


class Where(Protocol):
    """Where a grammar's actions are written (:class:`ds_grammar.grammar.sources.Sources`)."""

    def entry(self, word: str, index: int) -> str | None: ...

    def action(self, name: str) -> str | None: ...


def fired_text(fired: Sequence[Fired]) -> str:
    """The computational actions as a grammar file writes their names (``*`` for the
    non-optional ones), each with the node it fired at."""
    return ", ".join(f"{'' if f.optional else '*'}{f.name} at {f.at}" for f in fired) or "none"


def derivation_lines(d: Derivation, where: Where | None = None) -> list[str]:
    """A derivation as text: per word, the computational actions fired before its action
    and the entry applied (with its place in the grammar files, given ``where``), then the
    definitions of the computational actions that fired."""
    out: list[str] = []
    used: dict[str, None] = {}
    for n, step in enumerate(d.steps, 1):
        out.append(f"{n:>3} {step.word}")
        if step.entry is None:
            out.append("      " + ("(passed through)" if step.ok else "FAIL: skipped"))
            continue
        if step.repair:
            out.append("      a repair of the words before it")
        out.append(f"      actions  {fired_text(step.fired)}")
        place = where.entry(step.word, step.index or 0) if where is not None else None
        out.append(f"      entry    {step.entry.name}" + (f": {place}" if place else "")
                   + ("  (starts a new clause)" if step.new_clause else ""))
        used.update((f.name, None) for f in step.fired)
    if where is not None and used:
        out.append("computational actions:")
        out.extend(f"  {name:<16} {where.action(name) or '?'}" for name in used)
    return out
