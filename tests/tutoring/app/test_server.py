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
    lines = client.get(f"/api/agents/{agent}/export").text.splitlines()
    assert json.loads(lines[0])["type"] == "agent" and len(lines) == 2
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
