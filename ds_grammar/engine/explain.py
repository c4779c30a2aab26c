r"""Why a word failed: each of its lexical entries, tried where the parser tried it, and
the first part of its action that failed, at which node.

The parser tries a word's entries on every tree of the closure of every live hypothesis
(:func:`~ds_grammar.engine.derivation.traced_closure`). :func:`explain` does the same
and, for every entry, steps through its action as the interpreter runs it (conditions in
order, every way of binding their metavariables, then the effects of the branch taken,
nested IFs included) to find where it stopped. Of all the trees an entry was tried on, the
attempt that got furthest is reported (the first among equals), with the computational
actions that led to that tree. Nothing here runs while parsing.

>>> from ds_grammar.grammar.loader import load_grammar_texts
>>> from ds_grammar.grammar.compile import compile_grammar
>>> from ds_grammar.engine.parser import Parser
>>> g = compile_grammar(load_grammar_texts({
...     "lexicon.txt": "john proper john",
...     "lexical-actions.txt": "proper(NAME)\nIF ?ty(e)\nTHEN put(ty(e))\ndelete(?ty(e))\n"
...         "ttrput([x==NAME:e|head==x:e])\nELSE abort",
...     "computational-actions.txt": "intro\nIF ?ty(t)\n¬<\\/0>Ex.x\nTHEN make(\\/0)\n"
...         "go(\\/0)\nput(?ty(e))\nELSE abort"}))
>>> p = Parser(g)
>>> why = explain(p, p.start(), "blorf")
>>> why.unknown
True
>>> why = explain(p, p.start().advance("john"), "john")
>>> print(why.entries[0].failure)
IF condition 1 ?ty(e) fails at node 00 (ty(e), fo([x1==john : e|head==x1 : e]))
"""

from __future__ import annotations

import difflib
from collections.abc import Iterator, Sequence

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import Abort, Bindings, Effect, Env, IfThenElse
from ds_grammar.engine.compiled import LexAction
from ds_grammar.engine.conditions import check_at
from ds_grammar.engine.derivation import Fired, Where, attempts, fired_text, word_env
from ds_grammar.engine.display.decorations import decorations
from ds_grammar.engine.interpreter import run_effects
from ds_grammar.engine.parser import Parser, ParseState
from ds_grammar.engine.tree import Tree
from ttr.errors import clip

__all__ = ["EntryAttempt", "Failure", "WordExplanation", "explain", "explanation_lines"]

MAX_HYPOTHESES = 50
"""Live hypotheses :func:`explain` tries a word on (the first ones, in the parser's order)."""


@attrs.frozen
class Failure:
    """Where an action stopped: ``where`` is the branch path to it (``THEN effect 2``...),
    ``what`` the condition (the ``condition``-th of its IF) or the effect (``condition``
    0), ``node`` the pointer there and ``labels`` the pointed node's labels.
    ``progress`` orders attempts: the further, the larger."""

    where: tuple[str, ...]
    what: str
    node: str
    labels: str
    condition: int
    progress: tuple[int, ...]

    def __str__(self) -> str:
        path = "".join(f"{w}: " for w in self.where)
        if self.condition:
            said = f"IF condition {self.condition} {self.what} fails"
        else:
            said = f"{self.what} aborts"
        return clip(f"{path}{said} at node {self.node} ({self.labels})")


@attrs.frozen
class EntryAttempt:
    """One lexical entry of the word: the attempt that got furthest (its ``failure``, the
    ``hypothesis`` it was tried on and the computational actions ``fired`` before it), and
    how many trees it was tried on. ``failure`` is None when the entry applies (beyond the
    parser's search bound)."""

    index: int
    entry: LexAction
    failure: Failure | None
    hypothesis: int
    fired: tuple[Fired, ...]
    tried: int


@attrs.frozen
class WordExplanation:
    """Why ``word`` could not be parsed after ``state``: ``unknown`` (not in the lexicon,
    with the lexicon's ``close`` words), or each entry's furthest attempt."""

    word: str
    unknown: bool
    close: tuple[str, ...] = ()
    entries: tuple[EntryAttempt, ...] = ()
    hypotheses: int = 0


def _labels(tree: Tree, address: str) -> str:
    node = tree.get(address)
    if node is None:
        return "no such node"
    return ", ".join(d.text for d in decorations(node)) or "no labels"


def _leaves(conds: Sequence[L.Label], tree: Tree, b: Bindings,
            env: Env) -> Iterator[tuple[int, Bindings]]:
    """The interpreter's search over the conditions: every binding path, with the number
    of conditions that held on it (``len(conds)``: all of them)."""
    if not conds:
        yield 0, b
        return
    held = False
    for nb in check_at(conds[0], tree, tree.pointer, b, env):
        held = True
        for n, bb in _leaves(conds[1:], tree, nb, env):
            yield n + 1, bb
    if not held:
        yield 0, b


def _fail(where: tuple[str, ...], what: object, tree: Tree, condition: int,
          progress: tuple[int, ...]) -> Failure:
    return Failure(where, str(what), tree.pointer, _labels(tree, tree.pointer), condition, progress)


def _ite(ite: IfThenElse, tree: Tree, b: Bindings, env: Env,
         where: tuple[str, ...]) -> Tree | Failure:
    """Run ``ite`` as the interpreter does: its result, or the failure that got furthest."""
    best: Failure | None = None
    tried_else = False
    n = len(ite.conditions)
    for held, nb in _leaves(ite.conditions, tree, b, env):
        if held == n:
            out = (_seq(ite.then, tree, nb, env, where, "THEN", (n + 1,)) if ite.then
                   else _fail(where, "an empty THEN", tree, 0, (n + 1,)))
        else:
            if tried_else:
                continue
            tried_else = True
            out = _fail(where, ite.conditions[held], tree, held + 1, (held,))
            if ite.else_ and ite.else_[0] != Abort():
                inner = _seq(ite.else_, tree, b, env, where, "ELSE", (held,))
                out = inner if isinstance(inner, Tree) else out
        if isinstance(out, Tree):
            return out
        if best is None or out.progress > best.progress:
            best = out
    assert best is not None
    return best


def _seq(effects: Sequence[Effect], tree: Tree, b: Bindings, env: Env, where: tuple[str, ...],
         branch: str, progress: tuple[int, ...]) -> Tree | Failure:
    """Run a branch's effects in order: the tree after the last, or where it stopped."""
    t = tree
    for j, e in enumerate(effects, 1):
        here = where + (f"{branch} effect {j}",)
        if isinstance(e, IfThenElse):
            out = _ite(e, t, b, env, here)
            if isinstance(out, Failure):
                return attrs.evolve(out, progress=progress + (j,) + out.progress)
            t = out
            continue
        r = run_effects((e,), t, b, env)
        if r is None:
            return _fail(here, e, t, 0, progress + (j,))
        t = r
    return t


def explain(parser: Parser, state: ParseState, word: str, speaker: str = "usr") -> WordExplanation:
    """Why ``word`` cannot be parsed after ``state`` (see the module docstring)."""
    entries = parser.grammar.lexicon.get(word)
    if not entries:
        close = difflib.get_close_matches(word, list(parser.grammar.lexicon), n=3)
        return WordExplanation(word, True, tuple(close))
    env = word_env(parser, speaker, state.prev_speaker)
    best: dict[int, EntryAttempt] = {}
    hypotheses = 0
    for h_index, hyp in enumerate(state.level):
        if h_index >= MAX_HYPOTHESES:
            break
        hypotheses += 1
        for a in attempts(parser, hyp, word, env):
            out = _ite(a.entry.action, a.source.tree, {}, a.env, ())
            failure = None if isinstance(out, Tree) else out
            old = best.get(a.index)
            tried = (old.tried if old else 0) + 1
            if old is None or _better(failure, old.failure):
                best[a.index] = EntryAttempt(a.index, a.entry, failure, h_index, a.fired, tried)
            else:
                best[a.index] = attrs.evolve(old, tried=tried)
    return WordExplanation(word, False, (), tuple(best[i] for i in sorted(best)), hypotheses)


def _better(new: Failure | None, old: Failure | None) -> bool:
    if old is None:
        return False
    return new is None or new.progress > old.progress


def explanation_lines(why: WordExplanation, where: Where | None = None,
                      left_out: Sequence[str] = ()) -> list[str]:
    """An explanation as text: the word, then each entry (with its place in the grammar
    files, given ``where``) and where its furthest attempt stopped. ``left_out`` are the
    word's lexicon lines that loading left out, each with its reason
    (:meth:`ds_grammar.grammar.sources.Sources.left_out`): for an unknown word they say
    why it is unknown."""
    if why.unknown:
        close = f" (did you mean {', '.join(why.close)}?)" if why.close and not left_out \
            else ""
        return [f"{why.word}: not in the lexicon{close}"] + [
            f"  {clip(line)}" for line in left_out]
    trees = sum(a.tried for a in why.entries)
    entries = f"{len(why.entries)} entr{'y' if len(why.entries) == 1 else 'ies'}"
    hypotheses = f"{why.hypotheses} hypothes{'is' if why.hypotheses == 1 else 'es'}"
    tried = f"{trees} tree{'' if trees == 1 else 's'}"
    out = [f"{why.word}: no entry applies ({entries} tried on {tried} of {hypotheses})"]
    for a in why.entries:
        place = where.entry(why.word, a.index) if where is not None else None
        out.append(f"  {a.entry.name}" + (f": {place}" if place else ""))
        after = f"after {fired_text(a.fired)}: " if a.fired else ""
        on = f"hypothesis {a.hypothesis + 1}, " if why.hypotheses > 1 else ""
        if a.failure is None:
            out.append(f"      applies ({on}{after.rstrip(': ')}) beyond the parser's search bound")
        else:
            out.append(f"      {on}{after}{a.failure}")
    return out
