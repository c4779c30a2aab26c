"""Warming the realiser's memo in the background while the app starts: a process of its
own tutors a throwaway agent truthfully, so that the learner's usual moves are realised
(and written to the app's on-disk memo, :func:`tutoring.app.service.language_for`) before
a person's turns need them.

The warm-up runs the app's own loop (:class:`tutoring.app.service.Tutoring`, an
in-memory database) with :func:`truthful_reply` as the person, over the built-in images in
a seeded shuffled order (not the order the app shows them). It only saves work: what the
app's realiser takes from the memo is parsed again in context and checked before use, and
the memo's key covers the code and the grammar. Without an on-disk memo
(``$DSTTR_LANGUAGE_DISK=0``) there is nothing to share and no warm-up is started.

>>> truthful_reply(["ask(colour)"], {"color": "red", "shape": "square"})
'red'
>>> truthful_reply(["polar(colour=red)"], {"color": "blue", "shape": "square"})
"no, it's blue"
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from collections.abc import Sequence

import numpy as np

from ds_grammar.dialogue.speech_acts import SpeechAct
from tutoring.app.images import ImageSource, builtin_source
from tutoring.app.service import Tutoring, language_for, save_languages
from tutoring.app.store import Store
from tutoring.moves import read_act

__all__ = ["WARM_DIALOGUES", "start_warming", "truthful_reply", "warm"]

WARM_DIALOGUES = 40
"""Dialogues the warm-up tutors."""
WARM_SEED = 1


def truthful_reply(acts: Sequence[str], truth: dict[str, str]) -> str:
    """What a truthful person says to a learner turn with ``acts`` about an object with
    the labels ``truth`` (``color``, ``shape``)."""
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
            wrong = {a for a, v in slots.items() if v is not None and truth.get(a) != v}
            if not wrong:
                return "yes"
            return f"no, it's {c}" if "color" in wrong else f"no, it's a {s}"
    return f"this is a {c} {s}"


def warm(condition: str, dialogues: int = WARM_DIALOGUES, seed: int = WARM_SEED) -> int:
    """Tutor a throwaway agent of ``condition`` for ``dialogues`` dialogues, saving the
    realiser's memo after each; returns how many realisations the memo then holds."""
    src = builtin_source()
    order = np.random.default_rng(seed).permutation(len(src.train))
    shuffled = ImageSource(src.name, tuple(src.train[i] for i in order), ())
    with tempfile.TemporaryDirectory(prefix="dsttr-warm-") as work:
        app = Tutoring(Store(":memory:"), shuffled, work, condition=condition)
        agent = app.create_agent(condition)
        for i in range(dialogues):
            d = app.new_dialogue(agent)
            truth = shuffled.train[i % len(shuffled.train)][1]
            assert truth is not None
            last = d["turns"][-1]["acts"] if d["turns"] else []
            for _ in range(8):
                r = app.turn(d["dialogue"], truthful_reply(last, truth))
                if r["done"]:
                    break
                learner = [t for t in r["turns"] if t["speaker"] == "L"]
                last = learner[-1]["acts"] if learner else []
            save_languages()
    return language_for(app.grammar).stored()


def start_warming(condition: str, dialogues: int = WARM_DIALOGUES) -> subprocess.Popen[bytes] | None:
    """Start :func:`warm` in a background process at low priority (``None`` without an
    on-disk memo); the caller ends it when the app stops."""
    if os.environ.get("DSTTR_LANGUAGE_DISK", "1") == "0":
        return None
    cmd = [sys.executable, "-m", "tutoring.app.warm", "--condition", condition,
           "--dialogues", str(dialogues)]
    return subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tutoring.app.warm",
                                 description="Warm the tutoring app's realiser memo.")
    ap.add_argument("--condition", default="L+UC+CD")
    ap.add_argument("--dialogues", type=int, default=WARM_DIALOGUES)
    args = ap.parse_args(argv)
    if hasattr(os, "nice"):
        os.nice(10)
    print(warm(args.condition, args.dialogues))
    return 0


if __name__ == "__main__":
    sys.exit(main())
