"""The JSON API through the ASGI test client."""

from __future__ import annotations

import json
import warnings

import cv2
import numpy as np
import pytest

from tutoring.app.server import MAX_JSON_BYTES
from tutoring.app.server import make_app as asgi_app

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # starlette's note about its client's HTTP library
    from starlette.testclient import TestClient


@pytest.fixture
def client(make_app):  # type: ignore[no-untyped-def]
    return TestClient(asgi_app(make_app()), raise_server_exceptions=False)


def _png() -> bytes:
    ok, data = cv2.imencode(".png", np.full((64, 64, 3), (40, 40, 200), np.uint8))
    assert ok
    return data.tobytes()


def test_the_api_as_the_issue_lists_it(client, source) -> None:  # type: ignore[no-untyped-def]
    r = client.post("/api/agents", json={"condition": "L+UC+CD"})
    assert r.status_code == 201
    agent = r.json()["agent"]
    info = client.get(f"/api/agents/{agent}").json()
    assert {"condition", "objects_seen", "concepts", "accuracy", "cost"} <= set(info)
    d = client.post(f"/api/agents/{agent}/dialogues", json={}).json()
    assert {"dialogue", "image", "turns"} <= set(d) and d["turns"][0]["speaker"] == "L"
    img = client.get(d["image"])
    assert img.status_code == 200 and img.headers["content-type"].startswith("image/")
    truth = source.train[0][1]
    t = client.post(f"/api/dialogues/{d['dialogue']}/turns",
                    json={"text": f"this is a {truth['color']} {truth['shape']}"}).json()
    assert {"turns", "done", "confidences"} <= set(t)
    assert {"speaker", "text", "acts", "semantics"} <= set(t["turns"][0]) and t["done"]
    whole = client.get(f"/api/dialogues/{d['dialogue']}").json()
    assert [x["speaker"] for x in whole["turns"]] == ["L", "T"]
    export = client.get(f"/api/agents/{agent}/export")
    assert f"agent-{agent}.jsonl" in export.headers["content-disposition"]
    lines = export.text.splitlines()
    assert [json.loads(x)["type"] for x in lines] == ["agent", "image", "dialogue", "end"]
    assert client.get(f"/api/agents/{agent}").json()["objects_seen"] == 1


def test_an_uploaded_photo_is_the_next_object(client) -> None:  # type: ignore[no-untyped-def]
    agent = client.post("/api/agents", json={}).json()["agent"]
    r = client.post(f"/api/agents/{agent}/dialogues", files={"image": ("../../etc/x.png", _png(), "image/png")})
    assert r.status_code == 201
    assert client.get(r.json()["image"]).content[:8] == b"\x89PNG\r\n\x1a\n"
    bad = client.post(f"/api/agents/{agent}/dialogues", files={"image": ("x.png", b"GIF89a....", "image/png")})
    assert bad.status_code == 400 and "PNG" in bad.json()["error"]


def test_every_error_is_json_with_its_status(client) -> None:  # type: ignore[no-untyped-def]
    cases = [
        client.get("/api/agents/nope"),
        client.get("/no/such/route"),
        client.post("/api/agents", content=b"{not json", headers={"content-type": "application/json"}),
        client.post("/api/agents", json={"condition": "X+Y"}),
        client.post("/api/agents", content=b"x" * (MAX_JSON_BYTES + 1)),
        client.post("/api/dialogues/nope/turns", json={"text": "hi"}),
        client.post("/api/dialogues/nope/turns", json={"text": ""}),
        client.delete("/api/agents"),
    ]
    assert [r.status_code for r in cases] == [404, 404, 400, 400, 413, 404, 400, 405]
    for r in cases:
        body = r.json()
        assert body["status"] == r.status_code and body["error"] and "Traceback" not in r.text


def test_a_turn_that_does_not_parse_says_which_word(client) -> None:  # type: ignore[no-untyped-def]
    agent = client.post("/api/agents", json={}).json()["agent"]
    d = client.post(f"/api/agents/{agent}/dialogues", json={}).json()
    r = client.post(f"/api/dialogues/{d['dialogue']}/turns", json={"text": "this is is"}).json()
    assert r["turns"][0]["ok"] is False and "'is'" in r["error"]


def test_a_token_is_required_when_set(make_app) -> None:  # type: ignore[no-untyped-def]
    c = TestClient(asgi_app(make_app(), token="s3cret"), raise_server_exceptions=False)
    assert c.get("/api/agents").status_code == 401
    assert c.get("/api/agents", headers={"Authorization": "Bearer s3cret"}).status_code == 200
    page = c.get("/?token=s3cret")
    assert page.status_code == 200 and "dsttr_token" in page.headers.get("set-cookie", "")
    assert c.get("/api/agents").status_code == 200  # the cookie the page got


def test_the_page_and_its_files_are_served(client) -> None:  # type: ignore[no-untyped-def]
    assert "<title>" in client.get("/").text
    assert client.get("/static/app.js").status_code == 200
    assert client.get("/static/..%2fservice.py").status_code == 404


def _png_claiming(width: int, height: int) -> bytes:
    """A PNG whose header names ``width`` x ``height`` pixels, with almost no data (the
    shape of a decompression bomb)."""
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 64))
            + chunk(b"IEND", b""))


def test_a_hostile_client_gets_json_errors_and_breaks_nothing(client) -> None:  # type: ignore[no-untyped-def]
    agent = client.post("/api/agents", json={}).json()["agent"]
    d = client.post(f"/api/agents/{agent}/dialogues", json={}).json()
    turns = f"/api/dialogues/{d['dialogue']}/turns"
    before = client.get(f"/api/dialogues/{d['dialogue']}").json()["turns"]

    def chunks():  # type: ignore[no-untyped-def]
        for _ in range(100):
            yield b" " * 1024

    upload = f"/api/agents/{agent}/dialogues"
    cases = {
        "deeply nested JSON": (client.post(turns, content=b"[" * 30_000 + b"]" * 30_000,
                                           headers={"content-type": "application/json"}), 400),
        "JSON sent as text/plain": (client.post(turns, content=b'{"text": "red"}',
                                                headers={"content-type": "text/plain"}), 415),
        "a form post": (client.post("/api/agents", data={"condition": "L+UC+CD"}), 415),
        "a body without a length": (client.post(turns, content=chunks(),
                                                headers={"content-type": "application/json"}), 413),
        "another site's page": (client.post("/api/agents", json={},
                                            headers={"origin": "http://evil.example"}), 403),
        "a turn that is not text": (client.post(turns, json={"text": {"a": 1}}), 400),
        "an unknown image": (client.get("/api/images/0123"), 404),
        "the tree of an unknown dialogue": (client.get("/api/dialogues/zz/tree"), 404),
        "an upload that is no image": (client.post(upload, files={"image": ("x.png", b"hello", "text/plain")}), 400),
        "a decompression bomb": (client.post(upload, files={"image": ("x.png", _png_claiming(30_000, 30_000), "image/png")}), 413),
        "an image whose data is missing": (client.post(upload, files={"image": ("x.png", _png_claiming(400, 400), "image/png")}), 400),
        "an upload too large": (client.post(upload, files={"image": ("x.png", b"\x89PNG" + b"0" * (9 << 20), "image/png")}), 413),
        "two files": (client.post(upload, files=[("image", ("a.png", _png(), "image/png")),
                                                 ("image", ("b.png", _png(), "image/png"))]), 400),
        "a broken multipart body": (client.post(upload, content=b"--xx\r\nbroken",
                                                headers={"content-type": "multipart/form-data; boundary=xx"}), 400),
    }
    for name, (r, status) in cases.items():
        assert r.status_code == status, (name, r.status_code, r.text[:200])
        body = r.json()
        assert body["status"] == status and body["error"] and "Traceback" not in r.text, name
    assert client.get("/api/agents", headers={"origin": "http://testserver"}).status_code == 200
    # nothing of it reached the dialogue, which goes on
    assert client.get(f"/api/dialogues/{d['dialogue']}").json()["turns"] == before
    assert client.post(turns, json={"text": "what is this ?"}).status_code == 200


def test_a_turn_the_agent_cannot_go_on_from_leaves_the_dialogue_as_it_was(client) -> None:  # type: ignore[no-untyped-def]
    agent = client.post("/api/agents", json={}).json()["agent"]
    d = client.post(f"/api/agents/{agent}/dialogues", json={}).json()
    before = client.get(f"/api/dialogues/{d['dialogue']}").json()["turns"]
    r = client.post(f"/api/dialogues/{d['dialogue']}/turns", json={"text": "this is a"})
    if r.status_code == 422:
        assert "the dialogue is as it was" in r.json()["error"]
        assert client.get(f"/api/dialogues/{d['dialogue']}").json()["turns"] == before
    else:
        assert r.status_code == 200
    assert client.post(f"/api/dialogues/{d['dialogue']}/turns",
                       json={"text": "this is a red square"}).status_code == 200


def test_concurrent_turns_on_one_dialogue_are_answered_one_at_a_time(client) -> None:  # type: ignore[no-untyped-def]
    import threading

    agent = client.post("/api/agents", json={}).json()["agent"]
    d = client.post(f"/api/agents/{agent}/dialogues", json={}).json()
    answers: list[tuple[int, dict]] = []

    def say(text: str) -> None:
        r = client.post(f"/api/dialogues/{d['dialogue']}/turns", json={"text": text})
        answers.append((r.status_code, r.json()))

    threads = [threading.Thread(target=say, args=(t,)) for t in
               ("what colour is this ?", "what shape is this ?", "what is this ?", "is this red ?")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(code in (200, 409) for code, _ in answers) and any(c == 200 for c, _ in answers)
    stored = client.get(f"/api/dialogues/{d['dialogue']}").json()["turns"]
    said = [t for code, body in answers if code == 200 for t in body["turns"]]
    assert len(stored) == len(d["turns"]) + len(said)  # every answered turn is stored, once
    assert sorted(map(json.dumps, stored[len(d["turns"]):])) == sorted(map(json.dumps, said))


def test_a_restart_between_turns_loses_nothing(make_app, source) -> None:  # type: ignore[no-untyped-def]
    first = TestClient(asgi_app(make_app()), raise_server_exceptions=False)
    agent = first.post("/api/agents", json={}).json()["agent"]
    d = first.post(f"/api/agents/{agent}/dialogues", json={}).json()
    first.post(f"/api/dialogues/{d['dialogue']}/turns", json={"text": "what is this ?"})
    seen = first.get(f"/api/dialogues/{d['dialogue']}").json()
    second = TestClient(asgi_app(make_app()), raise_server_exceptions=False)  # the same database
    again = second.get(f"/api/dialogues/{d['dialogue']}").json()
    assert again["turns"] == seen["turns"] and again["agreed"] == seen["agreed"]
    truth = source.train[0][1]
    r = second.post(f"/api/dialogues/{d['dialogue']}/turns",
                    json={"text": f"this is a {truth['color']} {truth['shape']}"})
    assert r.status_code == 200
    assert len(second.get(f"/api/dialogues/{d['dialogue']}").json()["turns"]) > len(seen["turns"])
