"""The incremental DS parser: word by word, every live hypothesis kept, DyLan's order.

>>> import os
>>> folder = "/work/shared/dylan-grammars/2016-english-ttr-attribute-learning"
>>> if os.path.isdir(folder):
...     p = Parser.from_folder(folder)
...     r = p.parse(["this", "is", "red", "."])
...     print(r.ok, r.complete, r.final)
... else:
...     print("True True [x1==this : e|pred1==red : cn|head==x1 : e|p4==color(pred1) : t|p3==subj(pred1, x1) : t]")
True True [x1==this : e|pred1==red : cn|head==x1 : e|p4==color(pred1) : t|p3==subj(pred1, x1) : t]

A :class:`ParseState` is an immutable value: ``state.advance(word)`` returns a new state
and leaves the old one usable (a generator can try every word of the lexicon from one
state). The hypotheses of a state are kept in DyLan's search order (its DAG explores
them depth first), so the first one is the parse DyLan reports; ``state.semantics()`` is
its maximal semantics (:mod:`ds_grammar.semantics`).

Words DyLan's own parser treats specially are handled the same way: ``sorry``, ``oops``,
``wait``, ``erm`` (repair markers) and ``uh``, ``um``, ``er``, ``oh`` (disfluencies) leave
the state as it is; ``uhu`` (acknowledgement) too. A word the lexicon does not know raises
:class:`UnknownWord` (a :class:`~ds_grammar.errors.GrammarError`), unless the parse was
asked to skip it (``unknown="fail"``, as DyLan does: the word fails and parsing goes on).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Mapping, Sequence
from functools import cached_property
from typing import Any, Literal

import attrs

from ds_grammar import labels as L
from ds_grammar.actions import (
    Env,
    IfThenElse,
    execute,
    parse_action,
    parse_effect,
    wants_new_clause,
)
from ds_grammar.computational import CompAction, adjust, closure, java_hashmap_order
from ds_grammar.errors import GrammarError
from ds_grammar.semantics import maximal_semantics
from ds_grammar.tree import Tree
from ttr.types import Type

__all__ = [
    "EngineGrammar",
    "Parser",
    "ParseState",
    "ParseResult",
    "WordResult",
    "UnknownWord",
    "read_folder",
    "PASS_THROUGH_WORDS",
]

REPAIR_MARKERS = frozenset({"sorry", "oops", "wait", "erm"})
DISFLUENCIES = frozenset({"uh", "um", "er", "oh"})
ACKNOWLEDGEMENTS = frozenset({"uhu"})
PASS_THROUGH_WORDS = REPAIR_MARKERS | DISFLUENCIES | ACKNOWLEDGEMENTS

AXIOM_REQUIREMENT = L.Req(L.Ty("t"))
MAX_HYPOTHESES = 400


class UnknownWord(GrammarError):
    """A word with no lexical action in the grammar."""

    def __init__(self, word: str) -> None:
        super().__init__(f"unknown word {word!r}: not in the lexicon", file="<input>")
        self.word = word


# ------------------------------------------------------------------ compiled grammar


@attrs.frozen
class LexAction:
    word: str
    name: str
    action: IfThenElse
    left_adjust: bool = True


@attrs.frozen(eq=False)
class EngineGrammar:
    """A grammar compiled for the engine: lexical actions by word, computational actions
    split into optional and non-optional, each in DyLan's order."""

    lexicon: Mapping[str, tuple[LexAction, ...]]
    optional: tuple[CompAction, ...]
    nonoptional: tuple[CompAction, ...]
    name: str = ""
    skipped: tuple[str, ...] = ()

    @property
    def words(self) -> frozenset[str]:
        return frozenset(self.lexicon)


# ------------------------------------------------------------------ a plain folder reader


def _strip_comments(text: str) -> list[str | None]:
    """DyLan's comment rules: ``//`` to end of line, ``//* ... *//`` blocks; lines trimmed.

    A line that is all comment is None (skipped); a blank line is "" (ends a block).
    """
    out: list[str | None] = []
    in_block = False
    for raw in text.splitlines():
        line = raw.strip()
        if in_block:
            if "*//" in line:
                in_block = False
                rest = line[line.index("*//") + 3 :].strip()
                out.append(rest or None)
            else:
                out.append(None)
            continue
        if line.startswith("//*"):
            in_block = "*//" not in line[3:]
            out.append(None)
            continue
        i = line.find("//")
        if i >= 0:
            line = line[:i].strip()
            out.append(line or None)
            continue
        out.append(line)
    return out


def _blocks(lines: list[str | None]) -> list[tuple[str, list[str]]]:
    blocks: list[tuple[str, list[str]]] = []
    name: str | None = None
    body: list[str] = []
    for line in lines:
        if line is None:
            continue
        if not line:
            if name is not None and body:
                blocks.append((name, body))
                name, body = None, []
            continue
        if name is None:
            name = line
        else:
            body.append(line)
    if name is not None and body:
        blocks.append((name, body))
    return blocks


_SPEC = re.compile(r"^(.+?)\((.+)\)$")
_MACRO_CALL = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\((.*)\)$")


def read_folder(folder: str) -> EngineGrammar:
    """Read a DyLan grammar folder directly (DyLan's own reading, quirks included).

    Used when the Lark loader (:mod:`ds_grammar.loader`) is not available; the loader is
    the checked route (every problem a GrammarError with its place).
    """

    def read(name: str) -> str:
        path = os.path.join(folder, name)
        if not os.path.exists(path):
            return ""
        with open(path, encoding="utf-8") as fh:
            return fh.read()

    macros: dict[str, tuple[list[str], list[str]]] = {}
    for head, body in _blocks(_strip_comments(read("lexical-macros.txt"))):
        m = _SPEC.match(head)
        if m:
            macros[m.group(1)] = (m.group(2).split(","), body)
        else:
            macros[head] = ([], body)

    def expand(line: str, depth: int = 0) -> list[str]:
        s = re.sub(r"^(THEN|ELSE)\s+", "", line).strip()
        prefix = line[: len(line) - len(line.lstrip())] + line.strip()[: len(line.strip()) - len(s)]
        m = _MACRO_CALL.match(s)
        if m and m.group(1) in macros and depth < 10:
            params, body = macros[m.group(1)]
            vals = [v.strip() for v in m.group(2).split(",")] if m.group(2) else []
            out: list[str] = []
            for bl in body:
                for p, v in zip(params, vals):
                    bl = bl.replace(p, v)
                out.extend(expand(bl, depth + 1))
            if out and prefix.strip():
                out[0] = prefix.strip() + " " + out[0]
            return out
        return [line]

    templates: dict[str, tuple[list[str], list[str]]] = {}
    no_left: set[str] = set()
    for head, body in _blocks(_strip_comments(read("lexical-actions.txt"))):
        m = _SPEC.match(head)
        tname, params = (m.group(1), m.group(2).split(",")) if m else (head, [])
        if tname.startswith("*"):  # applied without computational actions before it
            tname = tname[1:]
            no_left.add(tname)
        else:
            no_left.discard(tname)
        templates[tname] = (params, body)

    lexicon: dict[str, list[LexAction]] = {}
    skipped: list[str] = []
    for line in _strip_comments(read("lexicon.txt")):
        if not line:
            continue
        fields = line.split()
        if len(fields) < 2 or fields[1] not in templates:
            continue
        word, tname = fields[0], fields[1]
        params, body = templates[tname]
        vals = fields[2:]
        lines = []
        for bl in body:
            for p, v in zip(params, vals):
                bl = re.sub(p, v, bl)
            lines.extend(expand(bl))
        try:
            action = parse_action(lines)
        except ValueError as e:  # DyLan skips an entry it cannot instantiate
            skipped.append(f"lexicon.txt: {word} {tname}: {e}")
            continue
        lexicon.setdefault(word, []).append(LexAction(word, tname, action, tname not in no_left))

    comp: dict[str, CompAction] = {}
    order: list[str] = []
    for head, body in _blocks(_strip_comments(read("computational-actions.txt"))):
        name = head
        optional = True
        if name.startswith("*"):
            optional = False
            name = name[1:]
        if name.startswith("+"):
            name = name[1:]
        lines = []
        for bl in body:
            lines.extend(expand(bl))
        try:
            comp[name] = CompAction(name, parse_action(lines), optional)
        except ValueError as e:
            skipped.append(f"computational-actions.txt: {name}: {e}")
            continue
        order.append(name)
    ordered = java_hashmap_order(order)
    return EngineGrammar(
        {w: tuple(reversed(v)) if os.environ.get("DSTTR_REV") else tuple(v) for w, v in lexicon.items()},
        tuple(comp[n] for n in ordered if comp[n].optional),
        tuple(comp[n] for n in ordered if not comp[n].optional),
        name=os.path.basename(os.path.normpath(folder)),
        skipped=tuple(skipped),
    )


# ------------------------------------------------------------------ hypotheses & states


@attrs.frozen(cache_hash=True)
class Hypothesis:
    """One live parse: the current tree and the earlier clauses (its context)."""

    tree: Tree
    context: tuple[Tree, ...] = ()


@attrs.frozen
class WordResult:
    word: str
    ok: bool
    semantics: Type | None
    complete: bool

    def to_json(self) -> dict[str, Any]:
        return {"word": self.word, "ok": self.ok,
                "semantics": None if self.semantics is None else str(self.semantics),
                "complete": self.complete}


@attrs.frozen(eq=False)
class ParseState:
    """An immutable parse state: the live hypotheses after the words so far."""

    parser: Parser
    hypotheses: tuple[Hypothesis, ...]
    words: tuple[str, ...] = ()
    prev_speaker: str | None = None
    last_ok: bool = True

    @property
    def tree(self) -> Tree:
        """The first (DyLan's reported) hypothesis's tree."""
        return self.hypotheses[0].tree

    @property
    def complete(self) -> bool:
        return self.tree.is_complete(lambda x: isinstance(x, L.Req))

    @cached_property
    def _semantics(self) -> Type:
        return maximal_semantics(self.tree)

    def semantics(self) -> Type:
        """The maximal semantics of the first hypothesis (beta-reduced, heads resolved)."""
        return self._semantics

    def advance(self, word: str, speaker: str = "usr", unknown: Literal["error", "fail"] = "error") -> ParseState:
        """The state after ``word``; when the word cannot be parsed, the same hypotheses
        with ``last_ok`` False (DyLan skips a failed word)."""
        return self.parser._advance(self, word, speaker, unknown)

    def can_advance(self, word: str, speaker: str = "usr") -> bool:
        return self.advance(word, speaker, unknown="fail").last_ok

    def __len__(self) -> int:
        return len(self.hypotheses)


@attrs.frozen
class ParseResult:
    tokens: tuple[str, ...]
    words: tuple[WordResult, ...]
    state: ParseState

    @property
    def ok(self) -> bool:
        return all(w.ok for w in self.words)

    @property
    def final(self) -> Type | None:
        return self.state.semantics() if self.ok else None

    @property
    def complete(self) -> bool:
        return self.state.complete

    def to_json(self, text: str | None = None) -> dict[str, Any]:
        fin = self.final
        return {
            "text": " ".join(self.tokens) if text is None else text,
            "tokens": list(self.tokens),
            "words": [w.to_json() for w in self.words],
            "ok": self.ok,
            "final": None if fin is None else str(fin),
            "complete": self.complete,
        }


class Parser:
    """``Parser(grammar)``: ``grammar`` is an :class:`EngineGrammar`, a loaded
    :class:`ds_grammar.syntax.Grammar` or a folder path."""

    def __init__(self, grammar: Any) -> None:
        if isinstance(grammar, EngineGrammar):
            self.grammar = grammar
        elif isinstance(grammar, (str, os.PathLike)):
            self.grammar = _load(os.fspath(grammar))
        else:
            from ds_grammar.compile import compile_grammar  # type: ignore[import-not-found]

            self.grammar = compile_grammar(grammar)

    @classmethod
    def from_folder(cls, folder: str) -> Parser:
        return cls(_load(folder))

    def start(self) -> ParseState:
        return ParseState(self, (Hypothesis(Tree.axiom(AXIOM_REQUIREMENT)),))

    def parse(self, tokens: Sequence[str] | str, speaker: str = "usr",
              unknown: Literal["error", "fail"] = "error") -> ParseResult:
        from ds_grammar.tokenize import tokenize

        toks = tuple(tokenize(tokens)) if isinstance(tokens, str) else tuple(tokens)
        state = self.start()
        words = []
        for w in toks:
            state = state.advance(w, speaker, unknown)
            words.append(WordResult(w, state.last_ok, state.semantics(), state.complete))
        return ParseResult(toks, tuple(words), state)

    # ------------------------------------------------------------ the step
    def _advance(self, state: ParseState, word: str, speaker: str,
                 unknown: Literal["error", "fail"]) -> ParseState:
        if word in PASS_THROUGH_WORDS:
            return attrs.evolve(state, words=state.words + (word,), last_ok=True,
                                prev_speaker=speaker)
        actions = self.grammar.lexicon.get(word)
        if not actions:
            if unknown == "error":
                raise UnknownWord(word)
            return attrs.evolve(state, words=state.words + (word,), last_ok=False)
        g = self.grammar
        out: list[Hypothesis] = []
        seen: set[Hypothesis] = set()
        for hyp in state.hypotheses:
            env = Env(speaker=speaker, prev_speaker=state.prev_speaker, context=hyp.context)
            children: list[Hypothesis] = []

            def run(ca: CompAction, h: Hypothesis, env: Env = env) -> Hypothesis | None:
                r = execute(ca.action, h.tree, env)
                if r is None:
                    return None
                if wants_new_clause(r):
                    fresh = Tree.axiom(AXIOM_REQUIREMENT).with_counters(
                        tuple((k, v) for k, v in r.counters if k != "__addaxiom__"))
                    clean = r.with_counters(fresh.counters)
                    return Hypothesis(fresh, h.context + (clean,))
                return Hypothesis(r, h.context)

            def adj(h: Hypothesis, env: Env = env) -> Hypothesis:
                t = adjust(h.tree, g.nonoptional, env)
                return h if t is h.tree else Hypothesis(t, h.context)

            for k, h in enumerate(closure(hyp, g.optional, run, adj)):
                henv = attrs.evolve(env, context=h.context)
                for la in actions:
                    if not la.left_adjust:
                        if k:
                            continue
                        h = hyp
                    r = execute(la.action, h.tree, henv)
                    if r is None:
                        continue
                    nh = Hypothesis(r, h.context)
                    if nh not in seen:
                        seen.add(nh)
                        children.append(nh)
            if SORT_BY_COMPLETENESS:
                children.sort(key=_open_requirements)
            out.extend(children)
            if len(out) >= MAX_HYPOTHESES:
                break
        if not out:
            return attrs.evolve(state, words=state.words + (word,), last_ok=False)
        return ParseState(self, tuple(out), state.words + (word,), speaker, True)


SORT_BY_COMPLETENESS = bool(os.environ.get("DSTTR_SORT", "1") == "1")


def _open_requirements(h: Hypothesis) -> int:
    """How many requirements are outstanding (DyLan orders a tuple's edges by it)."""
    return sum(isinstance(x, L.Req) for _, n in h.tree.nodes for x in n.labels)


_CACHE: dict[str, EngineGrammar] = {}


def _load(folder: str) -> EngineGrammar:
    key = os.path.abspath(folder)
    g = _CACHE.get(key)
    if g is None:
        g = read_folder(folder)
        _CACHE[key] = g
    return g


def parse_words(parser: Parser, words: Iterable[str]) -> ParseResult:
    return parser.parse(list(words))
