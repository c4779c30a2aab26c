"""How fast the tutoring app answers a tutor's turn (parse, learn, generate, store): warm,
cold, cold after the start-up warm-up, and on the turns around a new word; against the
study's own dialogue loop measured in the same run.

A scripted person (:func:`tutoring.app.warm.truthful_reply`) tutors a fresh agent
(condition L+UC+CD by default) on the built-in images through
:class:`tutoring.app.service.Tutoring`, with a SQLite database on disk; every call of
``Tutoring.turn`` is timed. Each measurement runs in a process of its own, with a cache
folder of its own (``$DSTTR_CACHE``: the rendered images and features of the real cache
linked in, the realiser's memo files not):

- ``cold``: the realiser's memo starts empty, as on a machine where neither the study nor
  the app ever ran;
- ``warmed``: the same, after the app's start-up warm-up
  (:func:`tutoring.app.warm.start_warming`, a background process tutoring a throwaway
  agent on other images) has run to its end; its duration is printed;
- ``warm``: the app restarted over the memo the ``cold`` run left (the same dialogues
  again: every realisation is in the memo, checked by parsing before use);
- ``new word``: after the warm run, the agent is taught new colour words ("X is a
  colour") one per dialogue; the turn that teaches the word and the first turn after it
  ("this is a X square" in the next dialogue) are timed separately;
- the study loop (:func:`tutoring.dialogue.tutoring_dialogue`, simulated tutor, same
  images, memo warm), per tutor turn; and a few turns through the HTTP API (the ASGI
  test client) from the start of a process, its warm-up thread still running.

The learner's opening turn is made when a dialogue starts, so each app run also prints the
latency of the dialogue starts ("next object"), the first of which waits for the app's
feature extractor.

    python bench/app.py [--dialogues 60] [--condition L+UC+CD] [--words 6]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

NEW_WORDS = ("magenta", "teal", "mauve", "ochre", "beige", "khaki", "cyan", "lilac")


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, round(q * (len(xs) - 1)))]


def _app(work: Path) -> Any:
    """The app as ``dsttr tutor`` starts it: its in-process warm-up in a background thread."""
    import threading

    from tutoring.app.images import builtin_source
    from tutoring.app.service import Tutoring
    from tutoring.app.store import Store

    app = Tutoring(Store(work / "tutor.db"), builtin_source(), work)
    threading.Thread(target=app.warm_up, daemon=True).start()
    return app


def _dialogues(app: Any, agent: str, n: int, opened: list[float] | None = None) -> list[float]:
    """The tutor turns' latencies of ``n`` scripted dialogues (and of each dialogue's
    start, the learner's opening turn, in ``opened``)."""
    from tutoring.app.warm import truthful_reply

    times: list[float] = []
    for _ in range(n):
        t0 = time.perf_counter()
        d = app.new_dialogue(agent)
        if opened is not None:
            opened.append(time.perf_counter() - t0)
        truth = app.source.train[(app.agent(agent).next_image - 1) % len(app.source.train)][1]
        last = d["turns"][-1]["acts"] if d["turns"] else []
        for _ in range(8):
            t0 = time.perf_counter()
            r = app.turn(d["dialogue"], truthful_reply(last, truth))
            times.append(time.perf_counter() - t0)
            if r["done"]:
                break
            learner = [t for t in r["turns"] if t["speaker"] == "L"]
            last = learner[-1]["acts"] if learner else []
    return times


def run_app(n: int, condition: str, work: Path) -> dict[str, list[float]]:
    """The scripted dialogues with a fresh agent (database under ``work``)."""
    app = _app(work)
    opened: list[float] = []
    turns = _dialogues(app, app.create_agent(condition), n, opened)
    return {"turns": turns, "opened": opened}


def run_new_words(n: int, condition: str, work: Path, words: int) -> dict[str, list[float]]:
    """A fresh agent tutored ``n`` dialogues, then taught ``words`` new colour words."""
    app = _app(work)
    agent = app.create_agent(condition)
    _dialogues(app, agent, n)
    teach: list[float] = []
    after: list[float] = []
    for w in NEW_WORDS[:words]:
        d = app.new_dialogue(agent)
        t0 = time.perf_counter()
        app.turn(d["dialogue"], f"{w} is a colour")
        teach.append(time.perf_counter() - t0)
        d = app.new_dialogue(agent)
        t0 = time.perf_counter()
        app.turn(d["dialogue"], f"this is a {w} square")
        after.append(time.perf_counter() - t0)
    return {"teach": teach, "after": after}


def run_study(n: int, condition: str) -> dict[str, list[float]]:
    import numpy as np

    from grounding.features import FeatureExtractor
    from tutoring.app.images import builtin_source
    from tutoring.conditions import Condition
    from tutoring.dialogue import tutoring_dialogue
    from tutoring.learner import Learner
    from tutoring.tutor import Tutor

    src = builtin_source()
    X = np.asarray(FeatureExtractor(n_jobs=1).features([p for p, _ in src.train[:n]]),
                   dtype=np.float64)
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
    return {"turns": per_turn}


def run_http(condition: str, work: Path) -> dict[str, list[float]]:
    import warnings

    warnings.simplefilter("ignore")  # starlette's note about its test client's HTTP library
    from starlette.testclient import TestClient

    from tutoring.app.server import make_app
    from tutoring.app.warm import truthful_reply

    app = _app(work)
    client = TestClient(make_app(app))
    agent = client.post("/api/agents", json={"condition": condition}).json()["agent"]
    times: list[float] = []
    for i in range(8):
        d = client.post(f"/api/agents/{agent}/dialogues", json={}).json()
        truth = app.source.train[i][1]
        last = d["turns"][-1]["acts"] if d["turns"] else []
        for _ in range(6):
            t0 = time.perf_counter()
            r = client.post(f"/api/dialogues/{d['dialogue']}/turns",
                            json={"text": truthful_reply(last, truth)}).json()
            times.append(time.perf_counter() - t0)
            if r["done"]:
                break
            learner = [t for t in r["turns"] if t["speaker"] == "L"]
            last = learner[-1]["acts"] if learner else []
    return {"turns": times}


def _cache_without_memo() -> Path:
    """A cache folder with the real cache's rendered images, features and dictionaries
    linked in, and no realiser memo."""
    from grounding.dataset import default_cache_dir

    real = default_cache_dir()
    tmp = Path(tempfile.mkdtemp(prefix="bench-app-cache-"))
    for name in ("images", "features", "dictionary"):
        if (real / name).is_dir():
            (tmp / name).symlink_to(real / name, target_is_directory=True)
    return tmp


def _part(part: str, args: Any, cache: Path, work: Path) -> dict[str, list[float]]:
    """One measurement in a process of its own (so no in-memory cache of one serves another)."""
    env = dict(os.environ, DSTTR_CACHE=str(cache), DSTTR_LANGUAGE_DISK="1")
    cmd = [sys.executable, __file__, "--part", part, "--dialogues", str(args.dialogues),
           "--condition", args.condition, "--words", str(args.words), "--work", str(work)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    return {k: [1000 * t for t in v] for k, v in json.loads(out.strip().splitlines()[-1]).items()}


def _warm_up(condition: str, cache: Path) -> float:
    """Run the app's start-up warm-up to its end in ``cache``; its duration in seconds."""
    env = dict(os.environ, DSTTR_CACHE=str(cache), DSTTR_LANGUAGE_DISK="1")
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "tutoring.app.warm", "--condition", condition],
                   check=True, capture_output=True, env=env)
    return time.perf_counter() - t0


def _line(name: str, ms: list[float]) -> str:
    if not ms:
        return f"  {name:34} (no turns)"
    return (f"  {name:34} {len(ms):4} turns  p50 {statistics.median(ms):7.1f} ms  "
            f"p95 {pct(ms, 0.95):7.1f} ms  max {max(ms):7.0f} ms")


def _load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dialogues", type=int, default=60)
    ap.add_argument("--condition", default="L+UC+CD")
    ap.add_argument("--words", type=int, default=6, help="new words taught (at most 8)")
    ap.add_argument("--part", choices=["app", "words", "study", "http"], help=argparse.SUPPRESS)
    ap.add_argument("--work", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.part is not None:
        work = Path(args.work or tempfile.mkdtemp(prefix="bench-app-"))
        got = {"app": lambda: run_app(args.dialogues, args.condition, work),
               "words": lambda: run_new_words(args.dialogues, args.condition, work, args.words),
               "study": lambda: run_study(args.dialogues, args.condition),
               "http": lambda: run_http(args.condition, work)}[args.part]()
        print(json.dumps(got))
        return 0
    print(f"app, {args.condition}, {args.dialogues} scripted dialogues per run; target: "
          "p95 <= 200 ms per tutor turn")
    print(f"[{_load()}]")
    cold_cache, warmed_cache = _cache_without_memo(), _cache_without_memo()
    cold = _part("app", args, cold_cache, Path(tempfile.mkdtemp(prefix="bench-app-")))
    print(_line("cold (empty memo)", cold["turns"]), f"[{_load()}]")
    print(_line("  its dialogue starts", cold["opened"]))
    took = _warm_up(args.condition, warmed_cache)
    warmed = _part("app", args, warmed_cache, Path(tempfile.mkdtemp(prefix="bench-app-")))
    print(_line(f"cold, after the warm-up ({took:.0f} s)", warmed["turns"]), f"[{_load()}]")
    print(_line("  its dialogue starts", warmed["opened"]))
    again = _part("app", args, cold_cache, Path(tempfile.mkdtemp(prefix="bench-app-")))
    warm = again["turns"]
    print(_line("warm (restart over the memo)", warm), f"[{_load()}]")
    print(_line("  its dialogue starts", again["opened"]))
    words = _part("words", args, cold_cache, Path(tempfile.mkdtemp(prefix="bench-app-")))
    print(_line("teaching a new word (X is a colour)", words["teach"]), f"[{_load()}]")
    print(_line("first turn after a new word", words["after"]), f"[{_load()}]")
    study = _part("study", args, cold_cache, Path(tempfile.mkdtemp(prefix="bench-app-")))["turns"]
    print(_line("study loop, per tutor turn", study), f"[{_load()}]")
    http = _part("http", args, cold_cache, Path(tempfile.mkdtemp(prefix="bench-app-")))["turns"]
    print(_line("HTTP API, from the process start", http), f"[{_load()}]")
    print(f"ratio app warm / study loop: p50 "
          f"{statistics.median(warm) / max(1e-9, statistics.median(study)):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
