"""How fast the tutoring app answers a tutor's turn (parse, learn, generate, store), against
the study's own dialogue loop measured in the same run.

A scripted person tutors a fresh agent (condition L+UC+CD by default) on the built-in
images through :class:`tutoring.app.service.Tutoring`, answering each learner turn
truthfully in free English ("what is it ?" -> "this is a red square", "is it red ?" ->
"yes" / "no, it's blue", ...), with a SQLite database on disk. Every call of
``Tutoring.turn`` is timed, and so is each dialogue of the study's loop
(:func:`tutoring.dialogue.tutoring_dialogue`, simulated tutor, same images, a learner of the
same condition), per turn. Each part runs in a process of its own. ``--cold`` starts
the realiser's memo empty (``DSTTR_LANGUAGE_DISK=0``: as on a machine where neither the
study nor the app ever ran); by default the study's shared realiser is used with whatever
memo it has on disk. A few turns also go through the HTTP API (the
ASGI test client) to show the server's own overhead.

    python bench/app.py [--dialogues 40] [--condition L+UC+CD] [--cold]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any


def reply(acts: list[str], truth: dict[str, str]) -> str:
    """What a truthful person says to a learner turn with ``acts``."""
    from ds_grammar.dialogue.speech_acts import SpeechAct
    from tutoring.moves import read_act

    c, s = truth["color"], truth["shape"]
    for act in acts:
        name, slots = read_act(SpeechAct.from_text(act))
        if name == "ask":
            if set(slots) == {"color"}:
                return c
            if set(slots) == {"shape"}:
                return f"a {s}"
            return f"this is a {c} {s}"
        if name in ("polar", "info"):
            wrong = {a: v for a, v in slots.items() if v is not None and truth.get(a) != v}
            if not wrong:
                return "yes"
            if "color" in wrong:
                return f"no, it's {c}"
            return f"no, it's a {s}"
        if name == "dontknow":
            return f"this is a {c} {s}"
    return f"this is a {c} {s}"


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def run_app(n: int, condition: str, cold: bool) -> tuple[list[float], int]:
    from tutoring.app.images import builtin_source
    from tutoring.app.service import Tutoring
    from tutoring.app.store import Store

    src = builtin_source()
    work = Path(tempfile.mkdtemp(prefix="bench-app-"))
    app = Tutoring(Store(work / "tutor.db"), src, work, condition=condition)
    agent = app.create_agent(condition)
    times: list[float] = []
    for i in range(n):
        d = app.new_dialogue(agent)
        truth = src.train[i][1]
        assert truth is not None
        last = d["turns"][-1]["acts"] if d["turns"] else []
        for _ in range(8):
            text = reply(last, truth)
            t0 = time.perf_counter()
            r = app.turn(d["dialogue"], text)
            times.append(time.perf_counter() - t0)
            if r["done"]:
                break
            learner = [t for t in r["turns"] if t["speaker"] == "L"]
            last = learner[-1]["acts"] if learner else []
    return times, n


def run_study(n: int, condition: str) -> list[float]:
    import numpy as np

    from tutoring.app.images import builtin_source
    from tutoring.conditions import Condition
    from tutoring.dialogue import tutoring_dialogue
    from tutoring.learner import Learner
    from tutoring.tutor import Tutor

    src = builtin_source()
    from grounding.features import FeatureExtractor

    fe = FeatureExtractor(n_jobs=1)
    X = np.asarray(fe.features([p for p, _ in src.train[:n]]), dtype=np.float64)
    learner = Learner(Condition.parse(condition))
    per_turn: list[float] = []
    for i in range(n):
        truth = src.train[i][1]
        assert truth is not None
        t0 = time.perf_counter()
        rec = tutoring_dialogue(learner, Tutor(), X[i], truth)
        tutor_turns = sum(1 for t in rec.turns if t.speaker == "T")
        if tutor_turns:  # a dialogue the learner ends at once ("next") has no tutor turn
            per_turn += [(time.perf_counter() - t0) / tutor_turns] * tutor_turns
    return per_turn


def run_http(condition: str) -> list[float]:
    import warnings

    warnings.simplefilter("ignore")  # starlette's note about its test client's HTTP library
    from starlette.testclient import TestClient

    from tutoring.app.images import builtin_source
    from tutoring.app.server import make_app
    from tutoring.app.service import Tutoring
    from tutoring.app.store import Store

    src = builtin_source()
    work = Path(tempfile.mkdtemp(prefix="bench-app-http-"))
    client = TestClient(make_app(Tutoring(Store(work / "tutor.db"), src, work)))
    agent = client.post("/api/agents", json={"condition": condition}).json()["agent"]
    times: list[float] = []
    for i in range(5):
        d = client.post(f"/api/agents/{agent}/dialogues", json={}).json()
        truth = src.train[i][1]
        assert truth is not None
        last = d["turns"][-1]["acts"] if d["turns"] else []
        for _ in range(6):
            t0 = time.perf_counter()
            r = client.post(f"/api/dialogues/{d['dialogue']}/turns",
                            json={"text": reply(last, truth)}).json()
            times.append(time.perf_counter() - t0)
            if r["done"]:
                break
            learner = [t for t in r["turns"] if t["speaker"] == "L"]
            last = learner[-1]["acts"] if learner else []
    return times


def _part(part: str, args: Any) -> list[float]:
    """One measurement in a process of its own (so no cache of one warms the other)."""
    import json
    import os
    import subprocess

    env = dict(os.environ, DSTTR_LANGUAGE_DISK="0") if args.cold else None
    cmd = [sys.executable, __file__, "--part", part, "--dialogues", str(args.dialogues),
           "--condition", args.condition] + (["--cold"] if args.cold else [])
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    return [float(x) for x in json.loads(out.strip().splitlines()[-1])]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dialogues", type=int, default=40)
    ap.add_argument("--condition", default="L+UC+CD")
    ap.add_argument("--cold", action="store_true", help="the realisers start empty")
    ap.add_argument("--part", choices=["app", "study", "http"], help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.part is not None:
        import json

        got = {"app": lambda: run_app(args.dialogues, args.condition, args.cold)[0],
               "study": lambda: run_study(args.dialogues, args.condition),
               "http": lambda: run_http(args.condition)}[args.part]()
        print(json.dumps(got))
        return 0
    ms = [1000 * t for t in _part("app", args)]
    sm = [1000 * t for t in _part("study", args)]
    hm = [1000 * t for t in _part("http", args)]
    first, rest = ms[: len(ms) // 4], ms[len(ms) // 4:]
    print(f"app, {args.condition}, {args.dialogues} dialogues, {len(ms)} tutor turns "
          f"({'empty realiser memo' if args.cold else 'the study realiser memo on disk'}):")
    print(f"  turn latency p50 {statistics.median(ms):.1f} ms, p95 {pct(ms, 0.95):.1f} ms, "
          f"max {max(ms):.0f} ms (target p95 <= 200 ms)")
    print(f"  first quarter p95 {pct(first, 0.95):.1f} ms, the rest p95 {pct(rest, 0.95):.1f} ms")
    print(f"study loop (simulated tutor, same images), {len(sm)} tutor turns, per tutor turn: "
          f"p50 {statistics.median(sm):.1f} ms, p95 {pct(sm, 0.95):.1f} ms")
    print(f"  ratio app / study: p50 {statistics.median(ms) / max(1e-9, statistics.median(sm)):.2f}, "
          f"p95 {pct(ms, 0.95) / max(1e-9, pct(sm, 0.95)):.2f}")
    print(f"HTTP API (ASGI test client), {len(hm)} turns: p50 {statistics.median(hm):.1f} ms, "
          f"p95 {pct(hm, 0.95):.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
