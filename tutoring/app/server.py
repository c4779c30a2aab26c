"""The web server: the JSON API the page uses, the page itself, and the images (an ASGI
app, Starlette; ``dsttr tutor`` serves it with uvicorn).

API (every error is ``{"error": message, "status": code}`` with that HTTP status):

- ``POST /api/agents`` ``{"condition": "L+UC+CD"}`` -> ``{"agent": ID}``;
  ``GET /api/agents`` -> the agents; ``GET /api/agents/ID`` -> ``{"condition",
  "objects_seen", "concepts": {word: {"category", "examples"}}, "accuracy", "cost", ...}``;
- ``POST /api/agents/ID/dialogues`` ``{}`` or a multipart upload (field ``image``) ->
  ``{"dialogue": ID, "image": URL, "turns": [...]}`` (the learner's opening turns);
- ``POST /api/dialogues/ID/turns`` ``{"text": "..."}`` -> ``{"turns": [{"speaker",
  "text", "acts", "semantics", "ok", "cost", "note"}...], "done", "confidences"}``;
- ``GET /api/dialogues/ID`` -> the whole dialogue; ``GET /api/dialogues/ID/tree`` -> the
  DS tree of its last utterance (SVG); ``GET /api/agents/ID/export`` -> JSON lines;
- ``GET /api/images/ID`` -> an image shown to an agent.

Safety: request bodies are bounded (:data:`MAX_JSON_BYTES`, uploads
:data:`MAX_BODY_BYTES`); a JSON body must be sent as ``application/json`` and a request
whose ``Origin`` is another site is refused (so a page elsewhere cannot drive the API);
with a ``token`` every request must carry it (header ``Authorization: Bearer TOKEN``, or
the cookie the page gets from ``/?token=TOKEN``); no traceback is ever sent.
"""

from __future__ import annotations

import hmac
import json
import sys
import traceback
from importlib import resources
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Route
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from tutoring.app.errors import AppError
from tutoring.app.images import MAX_UPLOAD_BYTES
from tutoring.app.service import Tutoring
from tutoring.errors import TutoringError

__all__ = ["MAX_BODY_BYTES", "MAX_JSON_BYTES", "make_app"]

MAX_JSON_BYTES = 64 * 1024
MAX_BODY_BYTES = MAX_UPLOAD_BYTES + 64 * 1024
MAX_TEXT = 500
COOKIE = "dsttr_token"
_STATIC = {"app.js": "text/javascript", "app.css": "text/css", "index.html": "text/html"}


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message, "status": status}, status_code=status)


def _same_origin(scope: Scope) -> bool:
    """No ``Origin`` header (not a browser's cross-site request), or one naming this
    server's own host and port: a page of another site cannot drive the API."""
    headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
    origin = headers.get("origin")
    if origin is None:
        return True
    host = headers.get("host", "")
    return bool(origin.partition("://")[2].rstrip("/") == host)


class _Guard:
    """Bounds request bodies and checks the token (pure ASGI, before any route)."""

    def __init__(self, app: ASGIApp, token: str | None) -> None:
        self.app = app
        self.token = token

    def _authorised(self, scope: Scope) -> bool:
        if self.token is None:
            return True
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
        given = ""
        auth = headers.get("authorization", "")
        if auth.lower().startswith("bearer "):
            given = auth[7:].strip()
        for part in headers.get("cookie", "").split(";"):
            k, _, v = part.strip().partition("=")
            if k == COOKIE and not given:
                given = v
        query = scope.get("query_string", b"").decode("latin-1")
        for part in query.split("&"):
            k, _, v = part.partition("=")
            if k == "token" and not given:
                given = v
        return hmac.compare_digest(given.encode(), self.token.encode())

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        if not self._authorised(scope):
            await _error(401, "this server needs its token (see the URL it printed)")(
                scope, receive, send)
            return
        if not _same_origin(scope):
            await _error(403, "requests from another site's page are refused")(
                scope, receive, send)
            return
        multipart = any(k == b"content-type" and v.startswith(b"multipart/")
                        for k, v in scope["headers"])
        limit = MAX_BODY_BYTES if multipart else MAX_JSON_BYTES
        for k, v in scope["headers"]:
            if k == b"content-length" and v.isdigit() and int(v) > limit:
                await _error(413, f"the request body is over {limit} bytes")(scope, receive, send)
                return
        seen = 0

        async def bounded() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > limit:
                    raise AppError(413, f"the request body is over {limit} bytes")
            return message

        await self.app(scope, bounded, send)


async def _json_body(request: Request) -> dict[str, Any]:
    raw = await request.body()
    if not raw.strip():
        return {}
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if kind != "application/json":
        raise AppError(415, "the request body must be JSON, sent as application/json")
    try:
        body = json.loads(raw)
    except (json.JSONDecodeError, UnicodeDecodeError, RecursionError):
        raise AppError(400, "the request body is not JSON") from None
    if not isinstance(body, dict):
        raise AppError(400, "the request body must be a JSON object")
    return body


async def _app_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, AppError)
    return _error(exc.status, str(exc))


async def _tutoring_error(request: Request, exc: Exception) -> Response:
    return _error(400, str(exc))


async def _http_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, HTTPException)
    return _error(exc.status_code, str(exc.detail))


async def _server_error(request: Request, exc: Exception) -> Response:
    traceback.print_exception(exc, file=sys.stderr)
    return _error(500, f"internal error ({type(exc).__name__}); the server log has details")


def _page_routes(token: str | None) -> list[Route]:
    async def index(request: Request) -> Response:
        page = resources.files("tutoring.app").joinpath("static/index.html").read_text("utf-8")
        response = Response(page, media_type="text/html")
        if token is not None and request.query_params.get("token") == token:
            response.set_cookie(COOKIE, token, httponly=True, samesite="strict")
        return response

    async def static(request: Request) -> Response:
        name = request.path_params["name"]
        if name not in _STATIC:
            raise AppError(404, f"no such file {name!r}")
        data = resources.files("tutoring.app").joinpath(f"static/{name}").read_bytes()
        return Response(data, media_type=_STATIC[name])

    return [Route("/", index), Route("/static/{name}", static)]


def _agent_routes(tutoring: Tutoring) -> list[Route]:
    async def create_agent(request: Request) -> Response:
        body = await _json_body(request)
        condition = body.get("condition")
        if condition is not None and not isinstance(condition, str):
            raise AppError(400, "condition must be a string such as \"L+UC+CD\"")
        ident = await run_in_threadpool(tutoring.create_agent, condition)
        return JSONResponse({"agent": ident}, status_code=201)

    async def list_agents(request: Request) -> Response:
        return JSONResponse({"agents": await run_in_threadpool(tutoring.agents)})

    async def get_agent(request: Request) -> Response:
        return JSONResponse(await run_in_threadpool(tutoring.agent_info, request.path_params["agent"]))

    async def new_dialogue(request: Request) -> Response:
        agent = request.path_params["agent"]
        upload: bytes | None = None
        if request.headers.get("content-type", "").startswith("multipart/"):
            form = await request.form(max_files=1, max_fields=4, max_part_size=MAX_UPLOAD_BYTES)
            part = form.get("image")
            if part is None or isinstance(part, str):
                raise AppError(400, "the upload needs a file field named \"image\"")
            upload = await part.read()
            await form.close()
        else:
            await _json_body(request)
        out = await run_in_threadpool(tutoring.new_dialogue, agent, upload)
        return JSONResponse(out, status_code=201)

    async def export(request: Request) -> Response:
        agent = request.path_params["agent"]
        text = await run_in_threadpool(tutoring.export, agent)
        return Response(text, media_type="application/x-ndjson", headers={
            "content-disposition": f'attachment; filename="agent-{agent}.jsonl"'})

    return [Route("/api/agents", create_agent, methods=["POST"]),
            Route("/api/agents", list_agents, methods=["GET"]),
            Route("/api/agents/{agent}", get_agent, methods=["GET"]),
            Route("/api/agents/{agent}/dialogues", new_dialogue, methods=["POST"]),
            Route("/api/agents/{agent}/export", export, methods=["GET"])]


def _dialogue_routes(tutoring: Tutoring) -> list[Route]:
    async def add_turn(request: Request) -> Response:
        body = await _json_body(request)
        text = body.get("text")
        if not isinstance(text, str) or not text.strip():
            raise AppError(400, "the turn needs a non-empty \"text\"")
        if len(text) > MAX_TEXT:
            raise AppError(400, f"a turn has at most {MAX_TEXT} characters")
        out = await run_in_threadpool(tutoring.turn, request.path_params["dialogue"], text)
        return JSONResponse(out)

    async def get_dialogue(request: Request) -> Response:
        return JSONResponse(await run_in_threadpool(tutoring.dialogue_info,
                                                    request.path_params["dialogue"]))

    async def tree(request: Request) -> Response:
        svg = await run_in_threadpool(tutoring.tree_svg, request.path_params["dialogue"])
        return Response(svg, media_type="image/svg+xml")

    async def image(request: Request) -> Response:
        path = await run_in_threadpool(tutoring.image_path, request.path_params["image"])
        if not path.is_file():
            raise AppError(404, "the image file is gone")
        return FileResponse(path)

    return [Route("/api/dialogues/{dialogue}", get_dialogue, methods=["GET"]),
            Route("/api/dialogues/{dialogue}/turns", add_turn, methods=["POST"]),
            Route("/api/dialogues/{dialogue}/tree", tree, methods=["GET"]),
            Route("/api/images/{image}", image, methods=["GET"])]


def make_app(tutoring: Tutoring, *, token: str | None = None) -> ASGIApp:
    """The ASGI app over ``tutoring`` (``token``: required on every request)."""
    routes = _page_routes(token) + _agent_routes(tutoring) + _dialogue_routes(tutoring)
    app = Starlette(routes=routes, exception_handlers={
        AppError: _app_error, TutoringError: _tutoring_error, HTTPException: _http_error,
        Exception: _server_error})
    return _Guard(app, token)
