"""``dsttr tutor`` (the tutoring app: a web page, or ``--terminal``) and ``dsttr agent
export|import|eval|list``: argument parsing and printing only.

Exit codes: 0 done; 1 input rejected (one line on stderr); 2 usage.
"""

from __future__ import annotations

import ipaddress
import secrets
import sys
from pathlib import Path
from typing import Any

_MISSING = ("the tutoring app needs its optional dependencies: "
            "pip install 'dsttr[app]' (starlette, uvicorn, python-multipart)")


def register(subparsers: Any) -> None:
    p = subparsers.add_parser("tutor", help="teach the agent yourself: a web page (or --terminal)",
                              description="Start the tutoring app and print its URL.")
    _store_options(p)
    p.add_argument("--images", metavar="DIR", default=None,
                   help="a folder of images (labels.csv optional); default: the built-in set")
    p.add_argument("--condition", default="L+UC+CD",
                   help="the condition of new agents (default L+UC+CD)")
    p.add_argument("--policy", metavar="FILE", default=None,
                   help="an adaptive threshold policy (dsttr train-policy) for new agents")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8000, help="port (default 8000; 0: any free)")
    p.add_argument("--token", default=None,
                   help="the access token (required, and generated if not given, on an "
                   "address other than loopback)")
    p.add_argument("--terminal", action="store_true", help="the same loop in this terminal")
    p.add_argument("--agent", default=None, help="--terminal: continue this agent")
    p.add_argument("--no-warm", action="store_true",
                   help="do not warm the realiser's memo in the background at start")
    p.set_defaults(func=run_tutor)

    a = subparsers.add_parser("agent", help="export, import, evaluate or list tutored agents")
    sub = a.add_subparsers(dest="agent_command", metavar="ACTION")
    e = sub.add_parser("export", help="an agent and its dialogues as JSON lines")
    e.add_argument("agent")
    e.add_argument("--out", metavar="FILE", default=None, help="write here (default stdout)")
    _store_options(e)
    e.set_defaults(func=run_export)
    i = sub.add_parser("import", help="an exported agent, as a new agent")
    i.add_argument("file", help="the exported JSON lines (- for stdin)")
    _store_options(i)
    i.set_defaults(func=run_import)
    v = sub.add_parser("eval", help="an agent's accuracy on a labelled image folder")
    v.add_argument("agent")
    v.add_argument("--images", metavar="DIR", required=True, help="a folder with labels.csv")
    _store_options(v)
    v.set_defaults(func=run_eval)
    ls = sub.add_parser("list", help="the agents in the database")
    _store_options(ls)
    ls.set_defaults(func=run_list)
    a.set_defaults(func=lambda args: (a.print_help(sys.stderr), 2)[1])


def _store_options(p: Any) -> None:
    p.add_argument("--db", metavar="FILE", default=None,
                   help="the database (default: tutor.db in the user data directory; "
                   "`tutor` and `agent import` create it, the others need it)")


def _fail(message: str) -> int:
    print(f"dsttr: {message}", file=sys.stderr)
    return 1


def _tutoring(args: Any, images: str | None = None, condition: str = "L+UC+CD",
              policy: str | None = None) -> Any:
    from tutoring.app.images import builtin_source, folder_source
    from tutoring.app.service import Tutoring
    from tutoring.app.store import Store, default_db_path

    db = Path(args.db) if args.db else default_db_path()
    work = db.parent / f"{db.stem}-files"
    source = folder_source(images) if images else builtin_source()
    policy_text = Path(policy).read_text(encoding="utf-8") if policy else None
    if policy_text is not None:
        from tutoring.policy import AdaptiveThreshold

        AdaptiveThreshold.from_json(policy_text, source=str(policy))
    return Tutoring(Store(db), source, work, condition=condition, policy_text=policy_text), db


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def run_tutor(args: Any) -> int:
    from tutoring.errors import TutoringError

    try:
        tutoring, db = _tutoring(args, args.images, args.condition, args.policy)
    except (TutoringError, OSError, ValueError) as exc:
        return _fail(f"{exc} (check --db, --images, --condition and --policy)")
    warming = None
    if not args.no_warm:
        import threading

        from tutoring.app.warm import start_warming

        warming = start_warming(tutoring.condition)
        threading.Thread(target=tutoring.warm_up, name="dsttr-warm-up", daemon=True).start()
    try:
        return _serve(args, tutoring, db)
    finally:
        if warming is not None and warming.poll() is None:
            warming.terminate()
            warming.wait(timeout=10)
        from tutoring.app.service import save_languages

        save_languages()


def _port_taken(host: str, port: int) -> str | None:
    """Why ``host:port`` cannot be served (None: it can), found by binding it once."""
    import socket

    if port == 0:
        return None
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host, port))
        except OSError as exc:
            return exc.strerror or str(exc)
    return None


def _serve(args: Any, tutoring: Any, db: Path) -> int:
    from tutoring.app.errors import AppError

    if args.agent is not None:
        try:
            tutoring.agent(args.agent)
        except AppError as exc:
            return _fail(f"{exc} (check --agent and --db; `dsttr agent list` shows the agents)")
    if args.terminal:
        from tutoring.app.terminal import run_terminal

        return run_terminal(tutoring, args.agent, sys.stdin, sys.stdout, args.condition)
    why = _port_taken(args.host, args.port)
    if why is not None:
        return _fail(f"cannot serve on {args.host}:{args.port}: {why} (try another --port)")
    try:
        import uvicorn

        from tutoring.app.server import make_app
    except ModuleNotFoundError:
        return _fail(_MISSING)
    token = args.token
    if token is None and not _loopback(args.host):
        token = secrets.token_urlsafe(18)
    app = make_app(tutoring, token=token)
    config = uvicorn.Config(app, host=args.host, port=args.port, log_level="warning",
                            access_log=False)
    server = uvicorn.Server(config)
    url_host = f"[{args.host}]" if ":" in args.host else args.host

    def announce() -> None:
        port = args.port
        for s in getattr(server, "servers", []):
            for sock in s.sockets:
                port = sock.getsockname()[1]
        query = f"/?token={token}" if token else "/"
        print(f"dsttr tutor: http://{url_host}:{port}{query}  (database {db}; Ctrl-C stops)",
              flush=True)

    original = server.startup

    async def startup(sockets: Any = None) -> None:
        await original(sockets=sockets)
        announce()

    server.startup = startup  # type: ignore[method-assign]
    try:
        server.run()
    except (OSError, SystemExit) as exc:  # uvicorn exits when it cannot bind
        return _fail(f"cannot serve on {args.host}:{args.port}: {exc} (try another --port)")
    return 0


def run_export(args: Any) -> int:
    from tutoring.errors import TutoringError

    try:
        tutoring, _ = _store_only(args)
        text = tutoring.export(args.agent)
        if args.out:
            Path(args.out).write_text(text, encoding="utf-8")
        else:
            sys.stdout.write(text)
    except (TutoringError, OSError) as exc:
        return _fail(f"{exc} (check the agent id and --db)")
    return 0


def run_import(args: Any) -> int:
    from tutoring.errors import TutoringError

    try:
        text = sys.stdin.read() if args.file == "-" else Path(args.file).read_text(encoding="utf-8")
        tutoring, _ = _store_only(args, create=True)
        print(tutoring.import_jsonl(text))
    except (TutoringError, OSError, UnicodeDecodeError) as exc:
        return _fail(f"{args.file}: {exc}")
    return 0


def run_eval(args: Any) -> int:
    from grounding.errors import GroundingError
    from tutoring.app.service import evaluate
    from tutoring.errors import TutoringError

    try:
        tutoring, _ = _store_only(args)
        r = evaluate(tutoring, args.agent, args.images)
    except (TutoringError, GroundingError, OSError) as exc:
        return _fail(f"{exc} (check the agent id, --images and --db)")
    per = ", ".join(f"{g} {v:.3f}" for g, v in r["categories"].items())
    print(f"agent {args.agent}: accuracy {r['accuracy']:.3f} on {r['images']} images ({per})")
    return 0


def run_list(args: Any) -> int:
    from tutoring.errors import TutoringError

    try:
        tutoring, _ = _store_only(args)
    except (TutoringError, OSError) as exc:
        return _fail(f"{exc} (check --db)")
    for a in tutoring.agents():
        print(f"{a['id']}  {a['condition']:8}  {a['objects_seen']:4} objects  cost {a['cost']:g}")
    return 0


def _store_only(args: Any, create: bool = False) -> Any:
    """The app over the database only (no images); ``create``: a new database is made
    when there is none (an import onto a fresh machine)."""
    from tutoring.app.images import ImageSource
    from tutoring.app.service import Tutoring
    from tutoring.app.store import Store, default_db_path

    db = Path(args.db) if args.db else default_db_path()
    if not create and not db.is_file():
        from tutoring.app.store import StoreError

        raise StoreError(f"{db}: no such database")
    return Tutoring(Store(db), ImageSource("none", ()), db.parent / f"{db.stem}-files"), db
