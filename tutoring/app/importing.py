"""Reading an exported agent back (:meth:`tutoring.app.service.Tutoring.export`'s JSON
lines) into the store as a new agent, every part checked first: the classifier archive
(:func:`tutoring.app.state.load_classifiers`), the condition, the policy, and each lexicon
line (a known template, plain word arguments), so an imported file cannot put arbitrary
text into a grammar folder.
"""

from __future__ import annotations

import base64
import binascii
import json
import re
import secrets
from typing import Any

from ds_grammar import DEFAULT_GRAMMAR
from tutoring.app.errors import AppError
from tutoring.app.state import StateError, load_classifiers
from tutoring.app.store import Store
from tutoring.app.vocabulary import Vocabulary, read_lines
from tutoring.conditions import Condition
from tutoring.errors import TutoringError

__all__ = ["import_agent"]

_ARG = re.compile(r"^[A-Za-z][A-Za-z0-9_\-']{0,40}$")


def _bad(message: str) -> AppError:
    return AppError(400, f"not an exported agent: {message}")


def _records(text: str) -> list[dict[str, Any]]:
    out = []
    for n, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            raise _bad(f"line {n}: {exc.msg}") from None
        if not isinstance(rec, dict):
            raise _bad(f"line {n}: not a JSON object")
        out.append(rec)
    if not out or out[0].get("type") != "agent" or out[0].get("format") != "dsttr-agent":
        raise _bad("the first line must be the agent record")
    if out[0].get("version") != 1:
        raise _bad(f"version {out[0].get('version')!r}; this program reads version 1")
    return out


def _lexicon(rows: Any, grammar: str) -> list[dict[str, str]]:
    templates = {line.template for line in Vocabulary.from_folder(grammar).lines}
    if not isinstance(rows, list):
        raise _bad("lexicon is not a list")
    out = []
    for r in rows:
        if not isinstance(r, dict) or not all(isinstance(r.get(k), str)
                                              for k in ("word", "category", "line")):
            raise _bad(f"bad lexicon entry {r!r}")
        parsed = read_lines(r["line"])
        if len(parsed) != 1 or "\n" in r["line"] or parsed[0].template not in templates or \
                not all(_ARG.match(t) for t in (parsed[0].word, *parsed[0].args)):
            raise _bad(f"bad lexicon line {r['line']!r}")
        out.append(r)
    return out


def import_agent(store: Store, text: str, grammar: str = DEFAULT_GRAMMAR) -> str:
    """Store the agent of ``text`` under a new id (returned)."""
    records = _records(text)
    head = records[0]
    try:
        condition = Condition.parse(str(head.get("condition"))).name
        blob = base64.b64decode(str(head.get("classifiers", "")), validate=True)
        if blob:
            load_classifiers(blob)
        policy = head.get("policy")
        if policy is not None:
            from tutoring.policy import AdaptiveThreshold

            AdaptiveThreshold.from_json(str(policy), source="the imported policy")
    except (TutoringError, StateError, binascii.Error, ValueError) as exc:
        raise _bad(str(exc)) from None
    lexicon = _lexicon(head.get("lexicon", []), grammar)
    ident = secrets.token_hex(6)
    store.add_agent(ident, condition, policy)
    store.save_agent(ident, classifiers=blob, objects_seen=int(head.get("objects_seen", 0)),
                     cost=float(head.get("cost", 0.0)),
                     positive=float(head["positive"]) if head.get("positive") is not None else 0.9,
                     step_cost=float(head.get("step_cost", 0.0)))
    store.set_next_image(ident, int(head.get("next_image", 0)))
    for r in lexicon:
        store.add_lexicon(ident, r["word"], r["category"], [r["line"]])
    for n, acc in head.get("accuracy", []):
        store.add_accuracy(ident, int(n), float(acc))
    for rec in records[1:]:
        if rec.get("type") != "dialogue" or not isinstance(rec.get("image"), dict):
            raise _bad("a dialogue record without its image")
        image = secrets.token_hex(8)
        img = rec["image"]
        store.add_image(image, ident, str(img.get("kind", "source")), str(img.get("path", "")),
                        img.get("labels") if isinstance(img.get("labels"), dict) else None)
        d = secrets.token_hex(8)
        state = rec.get("state") if isinstance(rec.get("state"), dict) else {}
        state["done"] = True
        store.add_dialogue(d, ident, image, state)
        turns = [t for t in rec.get("turns", []) if isinstance(t, dict)]
        store.add_turns(d, [{"speaker": str(t.get("speaker", "T")), "text": str(t.get("text", "")),
                             "ok": bool(t.get("ok")), "acts": [str(a) for a in t.get("acts", [])],
                             "semantics": str(t.get("semantics", "")),
                             "cost": float(t.get("cost", 0.0)), "note": str(t.get("note", ""))}
                            for t in turns],
                        state, cost=float(rec.get("cost", 0.0)), done=True,
                        updates=int(rec.get("updates", 0)))
    return ident
