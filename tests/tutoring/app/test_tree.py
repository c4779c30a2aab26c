"""The DS-tree panel of the tutoring app: ``GET /api/dialogues/ID/tree`` draws the tree of
the dialogue's last utterance with ``ds_grammar.tree_svg``."""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ET

from tutoring.app.server import make_app as asgi_app

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # starlette's note about its client's HTTP library
    from starlette.testclient import TestClient


def test_the_tree_endpoint_draws_the_last_utterance(make_app) -> None:  # type: ignore[no-untyped-def]
    client = TestClient(asgi_app(make_app()), raise_server_exceptions=False)
    agent = client.post("/api/agents", json={}).json()["agent"]
    dialogue = client.post(f"/api/agents/{agent}/dialogues", json={}).json()["dialogue"]
    r = client.get(f"/api/dialogues/{dialogue}/tree")
    assert r.status_code == 200 and "svg" in r.headers["content-type"]
    root = ET.fromstring(r.text)
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    addresses = {g.get("data-address") for g in root.iter("{http://www.w3.org/2000/svg}g")}
    assert "0" in addresses
    texts = "".join(t.text or "" for t in root.iter("{http://www.w3.org/2000/svg}text"))
    assert "Agent: what is this ?" in texts  # the caption: the utterance drawn
    assert client.get("/api/dialogues/nope/tree").status_code == 404
