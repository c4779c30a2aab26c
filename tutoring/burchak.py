"""The BURCHAK corpus (``../shared/corpora/burchak``): its distinct utterance templates
with their dialogue-act labels, the slot values, the fillings of a template, and a label
read as acts in our act names (:class:`Act`), compared with ours by :func:`acts_match`.

>>> t = Template("usr", "it is %colorvalue.", "Info(color=%colorvalue)", 3)
>>> [f.text for f in fill(t, {"%colorvalue": ("red", "blue"), "%shapevalue": ("square",)})]
['it is red.', 'it is blue.']
>>> [str(a) for a in label_acts("Ack()&&Info(color=%colorvalue&shape=%shapevalue)", {"%colorvalue": "red", "%shapevalue": "square"})]
['ack', 'info(colour=red, shape=square)']
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import attrs

__all__ = ["SLOTS", "Act", "Filled", "Template", "acts_match", "fill", "label_acts", "parse_act",
           "read_slot_values", "read_templates"]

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
