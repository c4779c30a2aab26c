"""``dsttr tutor --terminal``: the same tutoring loop in a terminal, for people on ssh.

Each object is shown by its image file's path; the learner's turns, the speech acts and
the agent's confidence about the object (text bars against the thresholds) are printed
after every turn. Lines starting with ``:`` are commands (``:next``, ``:agent``,
``:help``, ``:quit``); anything else is the tutor's turn.

>>> print(bar(0.63, 0.5, 0.9, width=20))
████████████▌░░░░░░░ 0.63
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, TextIO

from tutoring.app.errors import AppError
from tutoring.app.service import Tutoring
from tutoring.errors import TutoringError

__all__ = ["bar", "run_terminal"]

HELP = """Type what the tutor says ("what is this?", "this is a red square", "no, it's a
circle", "pink is a colour"). Commands: :next (next object), :agent (what the agent
knows), :help, :quit."""


def bar(p: float, base: float, positive: float, width: int = 30) -> str:
    """A text bar for a degree ``p`` (half blocks); the thresholds are marked below it by
    :func:`scale`."""
    full = p * width
    n = int(full)
    half = "▌" if full - n >= 0.5 and n < width else ""
    return "█" * n + half + "░" * (width - n - len(half)) + f" {p:.2f}"


def scale(base: float, positive: float, width: int = 30) -> str:
    marks = [" "] * width
    for v, ch in ((base, "b"), (positive, "p")):
        marks[min(width - 1, int(v * width))] = ch
    return "".join(marks)


def _turns(out: TextIO, turns: Iterable[dict[str, Any]]) -> None:
    for t in turns:
        who = "You  " if t["speaker"] == "T" else "Agent"
        acts = f"   [{', '.join(t['acts'])}]" if t["acts"] else ""
        mark = "" if t["ok"] else "   (not understood)"
        print(f"{who}: {t['text']}{acts}{mark}", file=out)
        if t.get("note"):
            print(f"       {t['note']}", file=out)


def _mind(out: TextIO, tutoring: Tutoring, agent: str, status: dict[str, Any]) -> None:
    info = tutoring.agent_info(agent)
    th = info["thresholds"]
    conf = status.get("confidences", {})
    if conf:
        print(f"  {'':10} {scale(th['base'], th['positive'])}  (b base, p positive threshold)",
              file=out)
        for word, p in sorted(conf.items(), key=lambda kv: -kv[1]):
            print(f"  {word:10} {bar(p, th['base'], th['positive'])}", file=out)
    if status.get("done"):
        acc = info["accuracy"]
        print(f"  done. objects seen {info['objects_seen']}, cost so far {info['cost']}"
              + (f", held-out accuracy {acc:.3f}" if acc is not None else ""), file=out)


def _start(out: TextIO, tutoring: Tutoring, agent: str) -> dict[str, Any]:
    d = tutoring.new_dialogue(agent)
    path = tutoring.image_path(d["image"].rsplit("/", 1)[-1])
    print(f"\nObject: {path}", file=out)
    _turns(out, d["turns"])
    _mind(out, tutoring, agent, d)
    return d


def _resume(out: TextIO, tutoring: Tutoring, agent: str, dialogue: str) -> dict[str, Any]:
    """The agent's open dialogue, shown again as it was left."""
    d = tutoring.dialogue_info(dialogue)
    print(f"\nObject: {tutoring.image_path(d['image'].rsplit('/', 1)[-1])} (the dialogue "
          "left open)", file=out)
    _turns(out, d["turns"])
    _mind(out, tutoring, agent, d)
    return d


def run_terminal(tutoring: Tutoring, agent: str | None, lines: Iterable[str], out: TextIO,
                 condition: str | None = None) -> int:
    """Run the loop reading the tutor's turns from ``lines``; returns the exit code."""
    agent = agent or tutoring.create_agent(condition)
    info = tutoring.agent_info(agent)
    print(f"Agent {agent} ({info['condition']}), {info['objects_seen']} objects seen. "
          f"{HELP}", file=out)
    d = _resume(out, tutoring, agent, info["dialogue"]) if info["dialogue"] else \
        _start(out, tutoring, agent)
    for raw in lines:
        line = raw.strip()
        if not line:
            continue
        try:
            if line in (":quit", ":q"):
                break
            if line == ":help":
                print(HELP, file=out)
            elif line == ":next":
                d = _start(out, tutoring, agent)
            elif line == ":agent":
                info = tutoring.agent_info(agent)
                for w, c in info["concepts"].items():
                    print(f"  {w:10} {c['category'] or '?':8} {c['examples']} examples", file=out)
            else:
                r = tutoring.turn(d["dialogue"], line)
                _turns(out, r["turns"])
                if r.get("error"):
                    print(f"  ! {r['error']}", file=out)
                _mind(out, tutoring, agent, r)
                if r["done"]:
                    d = _start(out, tutoring, agent)
        except (AppError, TutoringError) as exc:
            print(f"  ! {exc}", file=out)
    print(f"Bye. The agent {agent} is saved; `dsttr tutor --terminal --agent {agent}` continues.",
          file=out)
    return 0
