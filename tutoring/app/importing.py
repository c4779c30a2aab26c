"""An agent as a self-contained bundle of JSON lines, and reading one back as a new agent.

:func:`export_agent` writes, one JSON object a line:

1. the agent record (``{"type": "agent", "format": "dsttr-agent", "version": 2, ...}``):
   condition, threshold policy, counters, lexicon extension, accuracy curve, and the
   classifier archive (:func:`tutoring.app.state.dump_classifiers`) in base64 with its
   SHA-256;
2. one ``image`` record per distinct image the agent was shown (an uploaded photo or an
   image of a folder or of the built-in set): the file's bytes in base64, their SHA-256,
   size, kind and labels, under a reference (``"i0"``, ...) the dialogues use; an image
   whose file was gone at export is ``"missing": true`` without data;
3. one ``dialogue`` record per dialogue, with its turns and state, naming its image;
4. the ``end`` record: how many records came before it and the SHA-256 of their text, so
   a truncated or edited bundle is refused.

:func:`import_agent` checks everything before it writes anything: the bundle's checksum,
every record's shape, each image's checksum and that it decodes as an image within the
limits of its kind (:func:`tutoring.app.images.decode_upload`: an uploaded photo within
the upload limits, an image of a folder within those of image folders,
:mod:`grounding.images`), the classifier archive
(:func:`tutoring.app.state.load_classifiers`), the condition, the policy and each lexicon
line (a known template, plain word arguments, so an imported bundle cannot put arbitrary
text into a grammar folder). The images are then written under generated names (no name
or path from the bundle reaches the file system) and the agent with its dialogues is
stored in one transaction: a bad bundle leaves no trace. A refusal is an
:class:`~tutoring.app.errors.AppError` (400) of one line naming the bundle line and entry.

>>> digest(b"abc")[:12]
'ba7816bf8f01'
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import json
import re
import secrets
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from ds_grammar import DEFAULT_GRAMMAR
from grounding.images import MAX_FILE_BYTES as FOLDER_FILE_BYTES
from grounding.images import MAX_PIXELS as FOLDER_PIXELS
from tutoring.app.errors import AppError
from tutoring.app.images import UploadError, decode_upload
from tutoring.app.state import StateError, load_classifiers
from tutoring.app.store import Store
from tutoring.app.vocabulary import Vocabulary, read_lines
from tutoring.conditions import Condition
from tutoring.errors import TutoringError

__all__ = ["FORMAT", "VERSION", "digest", "export_agent", "import_agent"]

FORMAT = "dsttr-agent"
VERSION = 2
"""The bundle layout this program writes and reads (version 1 carried image paths only)."""

_ARG = re.compile(r"^[A-Za-z][A-Za-z0-9_\-']{0,40}$")
_SUFFIX = {b"\x89P": ".png", b"\xff\xd8": ".jpg", b"BM": ".bmp"}


def digest(data: bytes) -> str:
    """The SHA-256 of ``data`` in hex (the bundle's checksums)."""
    return hashlib.sha256(data).hexdigest()


def _dump(record: dict[str, Any]) -> str:
    return json.dumps(record, ensure_ascii=False, allow_nan=False, separators=(",", ":"))


# ------------------------------------------------------------------ export
def _image_records(store: Store, dialogues: list[dict[str, Any]]) -> tuple[list[str], dict[str, str]]:
    """One line per distinct image file of ``dialogues``; their references by image id."""
    lines: list[str] = []
    refs: dict[str, str] = {}
    by_sha: dict[str, str] = {}
    for d in dialogues:
        row = store.image(d["image"])
        if row is None or d["image"] in refs:
            continue
        base = {"type": "image", "kind": row["kind"], "labels": row["labels"]}
        path = Path(row["path"])
        try:
            data = path.read_bytes() if row["path"] else None
        except OSError:
            data = None
        if data is None:
            ref = refs[d["image"]] = f"i{len(lines)}"
            lines.append(_dump({**base, "ref": ref, "missing": True}))
            continue
        sha = digest(data)
        known = by_sha.get(f"{sha}/{row['kind']}/{_dump(row['labels'] or {})}")
        if known is not None:
            refs[d["image"]] = known
            continue
        ref = refs[d["image"]] = by_sha[f"{sha}/{row['kind']}/{_dump(row['labels'] or {})}"] = \
            f"i{len(lines)}"
        lines.append(_dump({**base, "ref": ref, "sha256": sha, "bytes": len(data),
                            "data": base64.b64encode(data).decode("ascii")}))
    return lines, refs


def export_agent(store: Store, ident: str) -> str:
    """The agent ``ident`` with its images and dialogues as the bundle's JSON lines."""
    row = store.agent(ident)
    if row is None:
        raise AppError(404, f"no agent {ident!r}")
    blob = row["classifiers"] or b""
    head = {"type": "agent", "format": FORMAT, "version": VERSION, "id": ident,
            "condition": row["condition"], "policy": row["policy"],
            "objects_seen": row["objects_seen"], "cost": row["cost"],
            "positive": row["positive"], "step_cost": row["step_cost"],
            "next_image": row["next_image"],
            "classifiers": base64.b64encode(blob).decode("ascii"),
            "classifiers_sha256": digest(blob),
            "lexicon": store.lexicon_rows(ident),
            "accuracy": [list(p) for p in store.accuracy(ident)]}
    dialogues = store.dialogues(ident)
    images, refs = _image_records(store, dialogues)
    lines = [_dump(head), *images]
    for d in dialogues:
        lines.append(_dump({"type": "dialogue", "id": d["id"], "seq": d["seq"],
                            "done": d["done"], "cost": d["cost"], "updates": d["updates"],
                            "state": d["state"], "image": refs.get(d["image"]),
                            "turns": store.turns(d["id"])}))
    body = "".join(line + "\n" for line in lines)
    end = {"type": "end", "records": len(lines), "sha256": digest(body.encode("utf-8"))}
    return body + _dump(end) + "\n"


# ------------------------------------------------------------------ import: checks
class _Bad(Exception):
    """A problem with one entry of the bundle (turned into the one-line refusal)."""


def _bad(where: str, message: str) -> AppError:
    return AppError(400, f"not an exported agent: {where}: {message}")


def _records(text: str) -> list[tuple[int, dict[str, Any]]]:
    """The records with their line numbers, the end record's count and checksum checked."""
    raw = text.splitlines(keepends=True)
    out: list[tuple[int, dict[str, Any]]] = []
    for n, line in enumerate(raw, start=1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            raise _bad(f"line {n}", f"not JSON ({exc.msg})") from None
        if not isinstance(rec, dict):
            raise _bad(f"line {n}", "not a JSON object")
        out.append((n, rec))
    if not out:
        raise _bad("line 1", "the bundle is empty")
    n1, head = out[0]
    if head.get("type") != "agent" or head.get("format") != FORMAT:
        raise _bad(f"line {n1}", f"the first line must be the agent record (format {FORMAT!r})")
    if head.get("version") != VERSION:
        raise _bad(f"line {n1}", f"bundle version {head.get('version')!r}; this program reads "
                   f"version {VERSION} (version 1 exports carried image paths, not images: "
                   "export the agent again)")
    n_end, end = out[-1]
    if end.get("type") != "end":
        raise _bad(f"line {n_end}", "the bundle has no end record (truncated?)")
    body = "".join(line for line in raw[:n_end - 1] if line.strip())
    if end.get("records") != len(out) - 1 or end.get("sha256") != digest(body.encode("utf-8")):
        raise _bad(f"line {n_end}", "the end record's count or SHA-256 does not match the "
                   "lines before it (the bundle was truncated or edited)")
    return out[:-1]


def _str(rec: dict[str, Any], key: str) -> str:
    v = rec.get(key)
    if not isinstance(v, str):
        raise _Bad(f"{key!r} is not a string")
    return v


def _num(rec: dict[str, Any], key: str, default: float = 0.0) -> float:
    v = rec.get(key, default)
    if v is None:
        return default
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise _Bad(f"{key!r} is not a number")
    return float(v)


def _lexicon(rows: Any, grammar: str) -> list[dict[str, str]]:
    templates = {line.template for line in Vocabulary.from_folder(grammar).lines}
    if not isinstance(rows, list):
        raise _Bad("'lexicon' is not a list")
    out = []
    for r in rows:
        if not isinstance(r, dict) or not all(isinstance(r.get(k), str)
                                              for k in ("word", "category", "line")):
            raise _Bad(f"bad lexicon entry {str(r)[:80]!r}")
        parsed = read_lines(r["line"])
        if len(parsed) != 1 or "\n" in r["line"] or parsed[0].template not in templates or \
                not all(_ARG.match(t) for t in (parsed[0].word, *parsed[0].args)):
            raise _Bad(f"bad lexicon line {r['line'][:80]!r}")
        out.append({k: r[k] for k in ("word", "category", "line")})
    return out


def _agent(head: dict[str, Any], grammar: str) -> dict[str, Any]:
    try:
        condition = Condition.parse(str(head.get("condition"))).name
        blob = base64.b64decode(_str(head, "classifiers"), validate=True)
        if digest(blob) != head.get("classifiers_sha256"):
            raise _Bad("the classifiers' SHA-256 does not match their data")
        if blob:
            load_classifiers(blob)
        policy = head.get("policy")
        if policy is not None:
            from tutoring.policy import AdaptiveThreshold  # loaded only for an adaptive agent

            AdaptiveThreshold.from_json(_str(head, "policy"), source="the imported policy")
    except (TutoringError, StateError, binascii.Error, ValueError) as exc:
        raise _Bad(str(exc)) from None
    curve = head.get("accuracy", [])
    if not isinstance(curve, list) or not all(
            isinstance(p, list) and len(p) == 2 and all(isinstance(v, (int, float)) for v in p)
            for p in curve):
        raise _Bad("'accuracy' is not a list of [dialogues, accuracy] pairs")
    positive = head.get("positive")
    return {"condition": condition, "policy": policy, "classifiers": blob,
            "objects_seen": int(_num(head, "objects_seen")), "cost": _num(head, "cost"),
            "positive": _num(head, "positive", 0.9) if positive is not None else 0.9,
            "step_cost": _num(head, "step_cost"), "next_image": int(_num(head, "next_image")),
            "lexicon": _lexicon(head.get("lexicon", []), grammar),
            "accuracy": [(int(n), float(a)) for n, a in curve]}


def _image(rec: dict[str, Any]) -> dict[str, Any]:
    kind = _str(rec, "kind")
    if kind not in ("source", "upload"):
        raise _Bad(f"unknown image kind {kind!r}")
    labels = rec.get("labels")
    if labels is not None and not (isinstance(labels, dict) and all(
            isinstance(k, str) and isinstance(v, str) for k, v in labels.items())):
        raise _Bad("'labels' is not an object of strings")
    if rec.get("missing") is True:
        return {"kind": kind, "labels": labels, "data": None}
    try:
        data = base64.b64decode(_str(rec, "data"), validate=True)
    except binascii.Error:
        raise _Bad("the image data is not base64") from None
    if digest(data) != rec.get("sha256"):
        raise _Bad("the image's SHA-256 does not match its data")
    try:  # a photo within the upload limits, an image of a folder within the folders' own
        if kind == "upload":
            decode_upload(data)
        else:
            decode_upload(data, FOLDER_FILE_BYTES, FOLDER_PIXELS)
    except UploadError as exc:
        raise _Bad(str(exc)) from None
    return {"kind": kind, "labels": labels, "data": data}


def _turns(raw: Any) -> list[dict[str, Any]]:
    if not isinstance(raw, list):
        raise _Bad("'turns' is not a list")
    out = []
    for i, t in enumerate(raw):
        if not isinstance(t, dict):
            raise _Bad(f"turn {i} is not an object")
        speaker = t.get("speaker")
        acts = t.get("acts", [])
        if speaker not in ("T", "L") or not isinstance(acts, list):
            raise _Bad(f"turn {i}: bad speaker or acts")
        out.append({"speaker": speaker, "text": _str(t, "text"), "ok": bool(t.get("ok")),
                    "acts": [str(a) for a in acts], "semantics": str(t.get("semantics", "")),
                    "cost": _num(t, "cost"), "note": str(t.get("note", ""))})
    return out


def _dialogue(rec: dict[str, Any], images: dict[str, Any]) -> dict[str, Any]:
    ref = rec.get("image")
    if not isinstance(ref, str) or ref not in images:
        raise _Bad(f"the dialogue names image {ref!r}, which no image record before it has")
    state = rec.get("state")
    if not isinstance(state, dict):
        raise _Bad("'state' is not an object")
    return {"image": ref, "state": {**state, "done": True}, "turns": _turns(rec.get("turns", [])),
            "cost": _num(rec, "cost"), "updates": int(_num(rec, "updates"))}


def _checked(records: list[tuple[int, dict[str, Any]]], grammar: str
             ) -> tuple[dict[str, Any], dict[str, Any], list[dict[str, Any]]]:
    images: dict[str, Any] = {}
    dialogues: list[dict[str, Any]] = []
    n, head = records[0]
    where = f"line {n} (agent record)"
    try:
        agent = _agent(head, grammar)
        for n, rec in records[1:]:
            kind = rec.get("type")
            ref = rec.get("ref")
            where = f"line {n} ({kind} record{f' {ref}' if isinstance(ref, str) else ''})"
            if kind == "image":
                if not isinstance(ref, str) or ref in images:
                    raise _Bad("an image needs a reference of its own")
                images[ref] = _image(rec)
            elif kind == "dialogue":
                dialogues.append(_dialogue(rec, images))
            else:
                raise _Bad(f"unknown record type {kind!r}")
    except _Bad as exc:
        raise _bad(where, str(exc)) from None
    except (TypeError, ValueError, OverflowError) as exc:
        raise _bad(where, f"bad value ({exc})") from None
    return agent, images, dialogues


# ------------------------------------------------------------------ import: writing
def _write_images(images: dict[str, Any], folder: Path) -> Iterator[tuple[str, str]]:
    """Each image's file written under a generated name: (reference, path)."""
    folder.mkdir(parents=True, exist_ok=True)
    for ref, img in images.items():
        if img["data"] is None:
            yield ref, ""
            continue
        path = folder / f"{secrets.token_hex(12)}{_SUFFIX.get(img['data'][:2], '.img')}"
        tmp = path.with_suffix(".tmp")
        tmp.write_bytes(img["data"])
        tmp.replace(path)
        yield ref, str(path)


def import_agent(store: Store, text: str, images_dir: str | Path,
                 grammar: str = DEFAULT_GRAMMAR,
                 new_id: Callable[[int], str] = secrets.token_hex) -> str:
    """Store the agent of the bundle ``text`` under a new id (returned), its images under
    ``images_dir``; nothing is written unless every part checks out."""
    agent, images, dialogues = _checked(_records(text), grammar)
    ident = new_id(6)
    paths = dict(_write_images(images, Path(images_dir)))
    try:
        with store.transaction():
            store.add_agent(ident, agent["condition"], agent["policy"])
            store.save_agent(ident, classifiers=agent["classifiers"],
                             objects_seen=agent["objects_seen"], cost=agent["cost"],
                             positive=agent["positive"], step_cost=agent["step_cost"])
            store.set_next_image(ident, agent["next_image"])
            for r in agent["lexicon"]:
                store.add_lexicon(ident, r["word"], r["category"], [r["line"]])
            for n, acc in agent["accuracy"]:
                store.add_accuracy(ident, n, acc)
            ids = {ref: new_id(8) for ref in images}
            for ref, img in images.items():
                store.add_image(ids[ref], ident, img["kind"], paths[ref], img["labels"])
            for d in dialogues:
                did = new_id(8)
                store.add_dialogue(did, ident, ids[d["image"]], d["state"])
                store.add_turns(did, d["turns"], d["state"], cost=d["cost"], done=True,
                                updates=d["updates"])
    except BaseException:
        for p in paths.values():
            if p:
                Path(p).unlink(missing_ok=True)
        raise
    return ident
