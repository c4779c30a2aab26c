"""Coverage of our English grammar (lexicon/english/) on the BURCHAK utterance templates.

Reads ``../shared/corpora/burchak/dialogues.txt`` (or ``--corpus DIR``), collects the
distinct utterance templates with their dialogue-act labels, fills the ``%colorvalue`` /
``%shapevalue`` slots with the values of ``slot-values.txt``, tokenises each filled
utterance as the golden README says (``ds_grammar.engine.tokenize``), parses it with our grammar
and prints:

- the share of templates parsed (every filling parsed, every word ok; target >= 90%), and
  the share of filled utterances parsed, with the peer figure of the same run: the shared
  2017 DyLan grammar parsed by the same engine (``--peer none`` to skip it);
- the failures, each with the first word that failed and its position;
- once the engine reports speech acts, the share of templates whose inferred acts match
  the corpus label (target >= 90%), and the mismatches.

Run: ``.venv/bin/python bench/burchak_coverage.py [--grammar DIR] [--corpus DIR]
[--peer DIR|none] [--max-fills N] [--failures N]``.

>>> t = Template("usr", "it is %colorvalue.", "Info(color=%colorvalue)", 3)
>>> [f.text for f in fill(t, {"%colorvalue": ("red", "blue"), "%shapevalue": ("square",)})]
['it is red.', 'it is blue.']
>>> [str(a) for a in label_acts("Ack()&&Info(color=%colorvalue&shape=%shapevalue)", {"%colorvalue": "red", "%shapevalue": "square"})]
['ack', 'info(colour=red, shape=square)']
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import attrs

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_CORPUS = ROOT.parent / "shared" / "corpora" / "burchak"
DEFAULT_GRAMMAR = ROOT / "lexicon" / "english"
DEFAULT_PEER = ROOT.parent / "shared" / "dylan-grammars" / "2017-english-ttr"
SLOTS = ("%colorvalue", "%shapevalue")
SLOT_ATTRIBUTE = {"%colorvalue": "colour", "%shapevalue": "shape"}

_LINE = re.compile(r"^\s*(?P<speaker>[A-Za-z]+)\s*:\s*(?P<utt>.*?)\s*(?:<rt>)?\s*--\s*(?P<act>.*?)\s*$")


@attrs.frozen
class Template:
    """A distinct utterance template, its most frequent act label and how often it occurs."""

    speaker: str
    text: str
    label: str
    count: int


@attrs.frozen
class Filled:
    """One filling of a template's slots."""

    template: Template
    text: str
    values: Mapping[str, str]


@attrs.frozen(order=True)
class Act:
    """A dialogue act in our notation: ``name`` and sorted ``(slot, value|None)`` pairs."""

    name: str
    slots: tuple[tuple[str, str | None], ...] = ()

    def __str__(self) -> str:
        if not self.slots:
            return self.name
        inner = ", ".join(k if v is None else f"{k}={v}" for k, v in self.slots)
        return f"{self.name}({inner})"


def read_slot_values(path: Path) -> dict[str, tuple[str, ...]]:
    """``slot-values.txt``: lines ``%slot:value,value,...``.

    >>> import tempfile, os
    >>> d = tempfile.mkdtemp(); p = Path(d, "s.txt"); _ = p.write_text("%colorvalue:red, blue \\n%shapevalue:square")
    >>> read_slot_values(p)
    {'%colorvalue': ('red', 'blue'), '%shapevalue': ('square',)}
    """
    out: dict[str, tuple[str, ...]] = {}
    text = path.read_text(encoding="utf-8")
    # the shared file has no newline between its two slot lines; split before every %slot:
    for chunk in re.split(r"(?=%[a-z]+:)", text):
        chunk = chunk.strip()
        if not chunk:
            continue
        name, _, values = chunk.partition(":")
        out[name.strip()] = tuple(v.strip() for v in values.split(",") if v.strip())
    return out


def read_templates(path: Path) -> list[Template]:
    """The distinct non-empty utterance templates of ``dialogues.txt``, first-seen order.

    A template's label is its most frequent act annotation (ties: the first seen).

    >>> import tempfile
    >>> d = tempfile.mkdtemp(); p = Path(d, "d.txt")
    >>> _ = p.write_text("sys:  <none> <rt> -- listen()\\nusr:  yes. <rt> -- Ack()\\n\\nusr:  yes. <rt> -- Ack()\\nsys:  %colorvalue <rt> -- info(color)\\n")
    >>> [(t.speaker, t.text, t.label, t.count) for t in read_templates(p)]
    [('usr', 'yes.', 'Ack()', 2), ('sys', '%colorvalue', 'info(color)', 1)]
    """
    labels: dict[str, Counter[str]] = {}
    speakers: dict[str, str] = {}
    order: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        m = _LINE.match(line)
        if not m:
            continue
        utt = " ".join(m.group("utt").split())
        if not utt or utt == "<none>":
            continue
        if utt not in labels:
            labels[utt] = Counter()
            speakers[utt] = m.group("speaker")
            order.append(utt)
        labels[utt][m.group("act")] += 1
    out = []
    for utt in order:
        c = labels[utt]
        best = max(c.values())
        label = next(a for a in c if c[a] == best)
        out.append(Template(speakers[utt], utt, label, sum(c.values())))
    return out


def fill(template: Template, values: Mapping[str, Sequence[str]], max_fills: int | None = None) -> list[Filled]:
    """Every filling of the template's slots: the k-th uses the k-th value of each slot
    present (cycling), for as many k as the longest value list of the slots present; a
    template without slots has one filling, itself.

    >>> t = Template("sys", "%colorvalue %shapevalue", "info(color&shape)", 1)
    >>> [f.text for f in fill(t, {"%colorvalue": ("red", "blue", "green"), "%shapevalue": ("square", "circle")})]
    ['red square', 'blue circle', 'green square']
    """
    present = [s for s in SLOTS if s in template.text]
    if not present:
        return [Filled(template, template.text, {})]
    n = max(len(values[s]) for s in present)
    if max_fills is not None:
        n = min(n, max_fills)
    out = []
    for k in range(n):
        chosen = {s: values[s][k % len(values[s])] for s in present}
        text = template.text
        for s, v in chosen.items():
            text = text.replace(s, v)
        out.append(Filled(template, text, chosen))
    return out


_ACT_NAMES = {
    "info": "info", "ask": "ask", "polar": "polar", "reject": "reject", "ack": "ack",
    "accept": "accept", "donotknow": "dontknow", "dontknow": "dontknow", "openask": "ask",
    "next": "next",
}
_ATTR = {"color": "colour", "colour": "colour", "shape": "shape"}


def label_acts(label: str, values: Mapping[str, str]) -> list[Act]:
    """The corpus label as our acts. ``Ack()`` -> ack, ``Info(color=%colorvalue)`` ->
    info(colour=<filled value>), ``info(color&shape)`` -> info(colour=<value>,
    shape=<value>) when the utterance's values are known, ``Ask(color)`` -> ask(colour),
    ``donotknow(shape*color)`` -> dontknow(colour, shape), ``OpenAsk()`` -> ask. Labels
    with no counterpart among our acts (RepeatRequest, Check, Try, listen) keep their
    lower-cased name, so they never match.

    >>> [str(a) for a in label_acts("polar(color)", {"%colorvalue": "red"})]
    ['polar(colour=red)']
    >>> [str(a) for a in label_acts("donotknow(shape*color)", {})]
    ['dontknow(colour, shape)']
    """
    acts = []
    for part in label.split("&&"):
        m = re.match(r"\s*([A-Za-z]+)\s*\((.*)\)\s*$", part)
        if not m:
            continue
        raw, inner = m.group(1).lower(), m.group(2).strip()
        name = _ACT_NAMES.get(raw, raw)
        slots: dict[str, str | None] = {}
        for item in re.split(r"[&*]", inner) if inner else []:
            key, _, val = item.partition("=")
            attr = _ATTR.get(key.strip().lower(), key.strip().lower())
            v = val.strip() or None
            if v in values:
                v = values[v]
            if v is None and name in ("info", "polar"):
                slot = "%colorvalue" if attr == "colour" else "%shapevalue"
                v = values.get(slot)
            slots[attr] = v
        if name == "ack" or name == "reject":
            slots = {}
        acts.append(Act(name, tuple(sorted(slots.items()))))
    return acts


def parse_act(text: str) -> Act:
    """``info(colour=red, shape=square)`` -> Act; ``ask(shape)``; ``ack``.

    >>> str(parse_act("info(shape=square, colour=red)"))
    'info(colour=red, shape=square)'
    """
    m = re.match(r"\s*([a-z]+)\s*(?:\((.*)\))?\s*$", text)
    if not m:
        return Act(text.strip())
    slots: dict[str, str | None] = {}
    for item in (m.group(2) or "").split(","):
        if item.strip():
            k, _, v = item.partition("=")
            slots[k.strip()] = v.strip() or None
    return Act(m.group(1), tuple(sorted(slots.items())))


def acts_match(ours: Iterable[Act], label: Iterable[Act]) -> bool:
    """Same acts as a set, ``accept`` counting as ``ack`` (the corpus labels both ``Ack``).

    >>> acts_match([Act("accept")], [Act("ack")])
    True
    """
    def norm(a: Act) -> Act:
        return Act("ack") if a.name in ("accept", "ack") else a

    return {norm(a) for a in ours} == {norm(a) for a in label}


# ------------------------------------------------------------------ the engine side


def _engine() -> tuple[Any, Any]:
    from ds_grammar import Parser
    from ds_grammar.engine.tokenize import tokenize

    return Parser, tokenize


def _acts_of(result: Any) -> list[Act] | None:
    """The speech acts the engine inferred for a parse, or None if it does not report any."""
    for holder in (result, getattr(result, "state", None)):
        if holder is None:
            continue
        acts = getattr(holder, "acts", None)
        if callable(acts):
            acts = acts()
        if acts is not None:
            return [parse_act(str(a)) for a in acts]
    return None


@attrs.frozen
class Outcome:
    filled: Filled
    tokens: tuple[str, ...]
    ok: bool
    complete: bool
    failed_at: int | None
    acts: tuple[Act, ...] | None
    seconds: float


def run(parser: Any, tokenize: Any, filled: Filled, speaker: str) -> Outcome:
    tokens = tuple(tokenize(filled.text))
    t0 = time.perf_counter()
    try:
        result = parser.parse(list(tokens), speaker=speaker, unknown="fail")
    except TypeError:
        result = parser.parse(list(tokens))
    dt = time.perf_counter() - t0
    oks = [w.ok for w in result.words]
    failed = next((i for i, o in enumerate(oks) if not o), None)
    acts = _acts_of(result)
    return Outcome(filled, tokens, all(oks), bool(result.complete), failed,
                   None if acts is None else tuple(acts), dt)


def measure(grammar: Path, templates: Sequence[Template], values: Mapping[str, Sequence[str]],
            max_fills: int | None) -> dict[Template, list[Outcome]]:
    Parser, tokenize = _engine()
    parser = Parser(str(grammar))
    out: dict[Template, list[Outcome]] = {}
    for t in templates:
        out[t] = [run(parser, tokenize, f, t.speaker) for f in fill(t, values, max_fills)]
    return out


def summary(name: str, results: Mapping[Template, list[Outcome]]) -> tuple[float, float]:
    n_t = len(results)
    ok_t = sum(all(o.ok for o in outs) for outs in results.values())
    outs = [o for os_ in results.values() for o in os_]
    ok_u = sum(o.ok for o in outs)
    comp = sum(o.complete for o in outs)
    secs = sorted(o.seconds for o in outs)
    med = secs[len(secs) // 2] * 1000 if secs else 0.0
    print(f"{name}: templates parsed {ok_t}/{n_t} = {ok_t / n_t:.1%}; filled utterances parsed "
          f"{ok_u}/{len(outs)} = {ok_u / len(outs):.1%}; complete at the end {comp}/{len(outs)}; "
          f"median {med:.1f} ms/utterance")
    return ok_t / n_t, ok_u / len(outs)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--grammar", type=Path, default=DEFAULT_GRAMMAR)
    ap.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    ap.add_argument("--peer", default=str(DEFAULT_PEER), help="grammar folder to compare with, or 'none'")
    ap.add_argument("--max-fills", type=int, default=None, help="at most N fillings per template")
    ap.add_argument("--failures", type=int, default=200, help="list at most N failures")
    args = ap.parse_args(argv)
    if not (args.corpus / "dialogues.txt").is_file():
        print(f"corpus not found: {args.corpus}", file=sys.stderr)
        return 1
    values = read_slot_values(args.corpus / "slot-values.txt")
    templates = read_templates(args.corpus / "dialogues.txt")
    try:
        _engine()
    except ImportError as e:
        print(f"{len(templates)} templates read; the parser is not available ({e})", file=sys.stderr)
        return 1
    ours = measure(args.grammar, templates, values, args.max_fills)
    summary(f"ours ({args.grammar})", ours)
    if args.peer != "none" and Path(args.peer).is_dir():
        peer = measure(Path(args.peer), templates, values, args.max_fills)
        summary(f"peer ({args.peer})", peer)
    failures = [(t, o) for t, outs in ours.items() for o in outs if not o.ok]
    seen: set[Template] = set()
    print("\nfailures (first filling that fails, per template):")
    shown = 0
    for t, o in failures:
        if t in seen or shown >= args.failures:
            continue
        seen.add(t)
        shown += 1
        i = o.failed_at if o.failed_at is not None else -1
        word = o.tokens[i] if 0 <= i < len(o.tokens) else "?"
        print(f"  [{t.label}] {' '.join(o.tokens)!r}: word {i + 1} {word!r} fails")
    have_acts = [o for outs in ours.values() for o in outs if o.acts is not None]
    if not have_acts:
        print("\nspeech acts: the engine reports none yet (no `acts` on the parse result)")
        return 0
    matched = 0
    mismatches = []
    for t, outs in ours.items():
        good = all(o.acts is not None and acts_match(o.acts, label_acts(t.label, o.filled.values))
                   for o in outs)
        matched += good
        if not good:
            o = outs[0]
            mismatches.append((t, o))
    print(f"\nspeech acts matching the label: {matched}/{len(ours)} = {matched / len(ours):.1%} of templates")
    for t, o in mismatches[: args.failures]:
        want = ", ".join(map(str, label_acts(t.label, o.filled.values)))
        got = "none" if o.acts is None else ", ".join(map(str, o.acts))
        print(f"  {' '.join(o.tokens)!r}: label [{want}] inferred [{got}]")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
