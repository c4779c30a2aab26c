"""Agent bundles: an export carries the images, an import on another machine has them,
and a bad bundle is refused with one line naming the entry, leaving nothing behind."""

from __future__ import annotations

import base64
import json
import re
import shutil
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

from tutoring.app.errors import AppError
from tutoring.app.images import ImageSource, folder_source
from tutoring.app.importing import digest
from tutoring.app.service import Tutoring
from tutoring.app.store import Store
from tutoring.app.warm import truthful_reply as truthful


def _png(colour: tuple[int, int, int], side: int = 32) -> bytes:
    img = np.zeros((side, side, 3), dtype=np.uint8)
    img[:] = colour
    ok, enc = cv2.imencode(".png", img)
    assert ok
    return enc.tobytes()


def _teach(app: Tutoring, dialogue: dict[str, Any], truth: dict[str, str]) -> None:
    last = dialogue["turns"][-1]["acts"] if dialogue["turns"] else []
    for _ in range(6):
        r = app.turn(dialogue["dialogue"], truthful(last, truth))
        if r["done"]:
            return
        learner = [t for t in r["turns"] if t["speaker"] == "L"]
        last = learner[-1]["acts"] if learner else []


@pytest.fixture
def taught(tmp_path: Path, source: ImageSource) -> tuple[Tutoring, str]:
    """An agent taught on an image of a folder (a copy of some built-in images: the tests
    delete files), an uploaded photo and a new word."""
    folder = tmp_path / "images"
    folder.mkdir()
    rows = ["file,colour,shape"]
    for p, lab in source.train[:12]:
        assert lab is not None
        shutil.copy(p, folder / p.name)
        rows.append(f"{p.name},{lab['color']},{lab['shape']}")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n")
    images = folder_source(folder)
    app = Tutoring(Store(tmp_path / "a" / "tutor.db"), images, tmp_path / "a" / "files")
    agent = app.create_agent("L+UC+CD")
    truth = images.train[0][1]
    assert truth is not None
    _teach(app, app.new_dialogue(agent), truth)
    _teach(app, app.new_dialogue(agent, _png((0, 0, 255))), {"color": "red", "shape": "square"})
    app.turn(app.new_dialogue(agent)["dialogue"], "magenta is a colour")
    return app, agent


def _rewrite(text: str, edit) -> str:  # type: ignore[no-untyped-def]
    """``text`` with ``edit(records)`` applied and the end record made to match again."""
    records = [json.loads(x) for x in text.splitlines()][:-1]
    edit(records)
    body = "".join(json.dumps(r) + "\n" for r in records)
    end = {"type": "end", "records": len(records), "sha256": digest(body.encode())}
    return body + json.dumps(end) + "\n"


def test_an_import_elsewhere_has_the_images_and_the_same_agent(tmp_path: Path, taught) -> None:  # type: ignore[no-untyped-def]
    app, agent = taught
    text = app.export(agent)
    kinds = [json.loads(x)["type"] for x in text.splitlines()]
    assert kinds[0] == "agent" and kinds[-1] == "end" and kinds.count("image") == 3
    other = Tutoring(Store(tmp_path / "b" / "tutor.db"), ImageSource("none", ()),
                     tmp_path / "b" / "files")
    copy = other.import_jsonl(text)
    a, b = app.agent_info(agent), other.agent_info(copy)
    for key in ("concepts", "lexicon", "objects_seen", "cost", "condition", "thresholds"):
        assert a[key] == b[key], key
    old = app.store.dialogues(agent)
    new = other.store.dialogues(copy)
    assert [app.store.turns(d["id"]) for d in old] == [other.store.turns(d["id"]) for d in new]
    for d, e in zip(old, new, strict=True):
        mine, theirs = app.image_path(d["image"]), other.image_path(e["image"])
        assert theirs.parent == tmp_path / "b" / "files" / "imported"
        assert theirs.read_bytes() == mine.read_bytes()
    # the copy does not depend on the first machine's files
    for d in old:
        path = app.image_path(d["image"])
        assert tmp_path in path.parents
        path.unlink(missing_ok=True)
    assert all(other.image_path(e["image"]).is_file() for e in new)
    # exporting the copy gives the same bundle up to ids
    again = [json.loads(x) for x in other.export(copy).splitlines()]
    first = [json.loads(x) for x in text.splitlines()]
    assert [r.get("sha256") for r in again[1:-1]] == [r.get("sha256") for r in first[1:-1]]


def test_an_image_file_gone_at_export_is_marked_missing(tmp_path: Path, taught) -> None:  # type: ignore[no-untyped-def]
    app, agent = taught
    d = app.store.dialogues(agent)[1]
    assert app.store.image(d["image"])["kind"] == "upload"
    app.image_path(d["image"]).unlink()
    text = app.export(agent)
    images = [json.loads(x) for x in text.splitlines() if '"type":"image"' in x]
    assert [i.get("missing", False) for i in images] == [False, True, False]
    copy = app.import_jsonl(text)
    row = app.store.dialogues(copy)[1]
    assert app.store.image(row["image"])["path"] == ""


@pytest.mark.parametrize(("edit", "named"), [
    (lambda rs: rs[1].update(data=base64.b64encode(b"\x89PNG not really").decode()),
     "line 2 (image record i0): the image's SHA-256 does not match"),
    (lambda rs: rs[1].update(data=base64.b64encode(b"<svg/>").decode(),
                             sha256=digest(b"<svg/>")),
     "line 2 (image record i0): the upload is not a PNG, JPEG or BMP image"),
    (lambda rs: rs[0].update(classifiers_sha256="0" * 64),
     "line 1 (agent record): the classifiers' SHA-256 does not match"),
    (lambda rs: rs[-1].update(image="i99"),
     "(dialogue record): the dialogue names image 'i99'"),
    (lambda rs: rs[0]["lexicon"].append({"word": "x", "category": "color",
                                         "line": "x evil_template x color"}),
     "line 1 (agent record): bad lexicon line"),
    (lambda rs: rs[0].update(version=1), "line 1: bundle version 1"),
    (lambda rs: rs.insert(2, {"type": "script"}), "line 3 (script record): unknown record type"),
])
def test_a_bad_bundle_is_refused_naming_the_entry_and_nothing_is_written(  # type: ignore[no-untyped-def]
        taught, edit, named) -> None:
    app, agent = taught
    bad = _rewrite(app.export(agent), edit)
    before = (len(app.agents()), sorted((app.work / "imported").glob("*"))
              if (app.work / "imported").exists() else [])
    with pytest.raises(AppError) as exc:
        app.import_jsonl(bad)
    message = str(exc.value)
    assert exc.value.status == 400 and "\n" not in message and named in message, message
    after = (len(app.agents()), sorted((app.work / "imported").glob("*"))
             if (app.work / "imported").exists() else [])
    assert after == before


def test_a_truncated_or_edited_bundle_is_refused(taught) -> None:  # type: ignore[no-untyped-def]
    app, agent = taught
    text = app.export(agent)
    lines = text.splitlines(keepends=True)
    with pytest.raises(AppError, match="no end record"):
        app.import_jsonl("".join(lines[:-2]))
    edited = re.sub(r'"objects_seen":(\d+)', r'"objects_seen":1\1', text, count=1)
    assert edited != text
    with pytest.raises(AppError, match="truncated or edited"):
        app.import_jsonl(edited)
    with pytest.raises(AppError, match="line 1: not JSON"):
        app.import_jsonl("{nope\n")
    with pytest.raises(AppError, match="empty"):
        app.import_jsonl("\n\n")


def test_a_folder_image_larger_than_an_upload_may_be_is_carried(tmp_path: Path, taught) -> None:  # type: ignore[no-untyped-def]
    from tutoring.app.images import MAX_UPLOAD_BYTES

    app, agent = taught
    big = np.random.default_rng(0).integers(0, 256, (1800, 1800, 3), dtype=np.uint8)
    ok, enc = cv2.imencode(".png", big)
    assert ok and len(enc) > MAX_UPLOAD_BYTES
    data = enc.tobytes()

    def grow(records):  # type: ignore[no-untyped-def]
        first = next(r for r in records if r["type"] == "image" and r["kind"] == "source")
        first.update(data=base64.b64encode(data).decode(), sha256=digest(data), bytes=len(data))

    copy = app.import_jsonl(_rewrite(app.export(agent), grow))
    paths = [app.image_path(d["image"]) for d in app.store.dialogues(copy)]
    assert paths[0].read_bytes() == data
    as_upload = _rewrite(app.export(agent), lambda rs: (grow(rs), rs[1].update(kind="upload")))
    with pytest.raises(AppError, match="bytes; at most"):
        app.import_jsonl(as_upload)
