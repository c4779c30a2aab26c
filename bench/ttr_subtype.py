"""Benchmark: ``ttr.subtype.is_subtype`` (plain and ``relabel=True``) against the PyPI
package ``dynamicsyntax`` (DyLan's ``TTRRecordType`` subsumption), on the same record types.

Usage::

    .venv/bin/python bench/ttr_subtype.py            # all sizes, cap 20 s
    .venv/bin/python bench/ttr_subtype.py --quick    # 10, 16, 50 fields and up to 16 objects, cap 2 s

Scenes are DyLan-style record types: objects ``xK==oK : e`` with a colour ``cK==red(xK) : t``
and a shape ``sK==square(xK) : t``. The right-hand side of a *true* case drops manifest
values and some shape fields (a supertype); a *false* case also gives the last object a
colour it does not have (one that other objects do have, so that no signature filter alone
rules it out). The relabelled cases rename every right label (``xK`` to ``yK`` ...).

Symmetric cases are what a dialogue context accumulates: ``n`` objects of one shape,
``[x_i : e|p_i==man(x_i) : t]``, against a relabelled copy (true) and against a copy in
which two ``man`` fields are about one object (false); and ``n`` objects in two cycles of
``near(x_i, x_(i+1))`` against one cycle of all ``n`` (false: every object has the same
degrees, only the search can tell) or a relabelled copy (true). For each relabelled case
the ``nodes`` column is the smallest search-node budget (a power of two) under which
``find_relabelling`` answers.

The peer: plain is ``right.subsumes_strict_label_identity(left)``, relabelled is
``right.subsumes_mapped(left, {})`` (both mean ``left <= right``). Every peer call runs in
its own subprocess with a time cap; a call that exceeds it is reported as ``>cap``.

Times are mean *CPU* times (``time.process_time``) over repeated calls lasting at least
0.3 s, on both sides, so that other processes on a shared machine do not distort the
ratios; the cap is on CPU time too.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from collections.abc import Callable
from functools import partial

from ttr.relabelling import RelabellingBudgetExceeded, find_relabelling
from ttr.subtype import is_subtype
from ttr.types import Const, E, Field, Path, PType, RecordType, Singleton, Type

COLOURS = ("red", "blue", "green", "yellow", "white")
SHAPES = ("square", "circle", "triangle", "star")


def scene(n: int, prefix: tuple[str, str, str] = ("x", "c", "s")) -> list[Field]:
    """``n`` fields of objects with a colour and a shape."""
    px, pc, ps = prefix
    fields: list[Field] = []
    k = 0
    while len(fields) < n:
        x = f"{px}{k}"
        fields.append(Field(x, Singleton(E, Const(f"o{k}"))))
        fields.append(Field(f"{pc}{k}", PType(COLOURS[k % len(COLOURS)], (Path.of(x),))))
        fields.append(Field(f"{ps}{k}", PType(SHAPES[k % len(SHAPES)], (Path.of(x),))))
        k += 1
    fields = fields[:n]
    return fields


def cases(n: int) -> dict[str, tuple[RecordType, RecordType]]:
    left = RecordType(tuple(scene(n)))
    coloured = max(int(f.label[1:]) for f in left if f.label.startswith("c"))

    def widen(fields: list[Field], false: bool, rename: bool) -> RecordType:
        out: list[Field] = []
        last = coloured
        for f in fields:
            ty: Type = f.type
            kind, k = f.label[0], int(f.label[1:])
            if kind == "x":
                ty = E
            if kind == "s" and k % 2 == 0:
                continue
            if false and kind == "c" and k == last:
                assert isinstance(ty, PType)
                ty = PType(COLOURS[(k + 1) % len(COLOURS)], ty.args)
            label = f.label
            if rename:
                label = {"x": "y", "c": "q", "s": "r"}[kind] + f.label[1:]
                if isinstance(ty, PType):
                    ty = PType(ty.pred, tuple(Path.of("y" + a.labels[0][1:]) for a in ty.args))  # type: ignore[union-attr]
            out.append(Field(label, ty))
        return RecordType(tuple(out))

    base = list(left.fields)
    return {
        "plain true": (left, widen(base, False, False)),
        "plain false": (left, widen(base, True, False)),
        "relabel true": (left, widen(base, False, True)),
        "relabel false": (left, widen(base, True, True)),
    }


def _objects(n: int, x: str, p: str, man_of: list[int] | None = None) -> RecordType:
    targets = man_of if man_of is not None else list(range(n))
    fields = [Field(f"{x}{i}", E) for i in range(n)]
    fields += [Field(f"{p}{i}", PType("man", (Path.of(f"{x}{j}"),))) for i, j in enumerate(targets)]
    return RecordType(tuple(fields))


def _cycles(sizes: list[int], x: str, p: str) -> RecordType:
    n = sum(sizes)
    fields = [Field(f"{x}{i}", E) for i in range(n)]
    start = 0
    for size in sizes:
        for i in range(size):
            a, b = start + i, start + (i + 1) % size
            near = PType("near", (Path.of(f"{x}{a}"), Path.of(f"{x}{b}")))
            fields.append(Field(f"{p}{a}", near))
        start += size
    return RecordType(tuple(fields))


def symmetric_cases(n: int) -> dict[str, tuple[RecordType, RecordType]]:
    """``n`` objects of one shape, and ``n`` objects in cycles (all relabelled)."""
    left = _objects(n, "x", "p")
    two_on_one = _objects(n, "y", "q", [*range(n - 1), n - 2])
    halves = _cycles([n // 2, n - n // 2], "x", "p")
    return {
        "symmetric true": (left, _objects(n, "y", "q")),
        "symmetric false": (left, two_on_one),
        "cycles true": (halves, _cycles([n // 2, n - n // 2], "y", "q")),
        "cycles false": (halves, _cycles([n], "y", "q")),
    }


def nodes_needed(left: RecordType, right: RecordType) -> int:
    """The smallest power-of-two search-node budget under which the search answers."""
    budget = 1
    while True:
        try:
            find_relabelling(left, right, budget=budget)
            return budget
        except RelabellingBudgetExceeded:
            budget *= 2


def best_time(fn: Callable[[], object], budget: float = 0.3) -> tuple[float, object]:
    """Mean CPU time of ``fn`` over repeated calls lasting at least ``budget`` CPU seconds
    (a mean over many calls is robust to the clock's granularity)."""
    result = fn()
    calls = 0
    start = time.process_time()
    while True:
        result = fn()
        calls += 1
        spent = time.process_time() - start
        if spent >= budget:
            return spent / calls, result


PEER = """
import signal, sys, time
from dylan.formula.ttr_record_type import TTRRecordType
left = TTRRecordType.parse(sys.argv[2])
right = TTRRecordType.parse(sys.argv[3])
method, cap = sys.argv[1], float(sys.argv[4])
def call():
    if method == "plain":
        return right.subsumes_strict_label_identity(left)
    if method == "subsumes":
        return right.subsumes(left)
    return right.subsumes_mapped(left, {})
class Cap(Exception):
    pass
def alarm(*_):
    raise Cap
signal.signal(signal.SIGPROF, alarm)
calls = 0
start = time.process_time()
try:
    while True:
        signal.setitimer(signal.ITIMER_PROF, cap)
        r = call()
        signal.setitimer(signal.ITIMER_PROF, 0)
        calls += 1
        best = (time.process_time() - start) / calls
        if time.process_time() - start >= 0.3:
            break
except (Cap, RecursionError):
    print("cap ?")
else:
    print(best, r)
"""


def peer_time(
    method: str, left: RecordType, right: RecordType, cap: float
) -> tuple[float | None, str]:
    """Best CPU time of the peer call, in a subprocess whose call is cut after ``cap`` CPU
    seconds (a profiling interval timer inside it; the import is not timed)."""
    try:
        proc = subprocess.run(
            [sys.executable, "-c", PEER, method, str(left), str(right), str(cap)],
            capture_output=True,
            text=True,
            timeout=cap + 120,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return None, "?"
    if proc.returncode != 0:
        return None, "error: " + proc.stderr.strip().splitlines()[-1]
    seconds, answer = proc.stdout.split()
    if seconds == "cap":
        return None, "?"
    return float(seconds), answer


def fmt(seconds: float | None, cap: float) -> str:
    if seconds is None:
        return f">{cap:g}s"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.0f}us"
    if seconds < 1:
        return f"{seconds * 1e3:.2f}ms"
    return f"{seconds:.2f}s"


def row(label: str, name: str, left: RecordType, right: RecordType, cap: float, peer: bool) -> str:
    relabel = name.startswith(("relabel", "symmetric", "cycles"))
    ours, answer = best_time(partial(is_subtype, left, right, relabel=relabel))
    expected = name.endswith("true")
    assert answer == expected, (name, label, answer)
    if peer:
        theirs, peer_answer = peer_time("mapped" if relabel else "plain", left, right, cap)
    else:
        theirs, peer_answer = None, "-"
    if theirs is None:
        ratio = f">{cap / ours:.0f}x" if peer_answer == "?" else "-"
    else:
        ratio = f"{theirs / ours:.0f}x"
    note = "" if peer_answer in ("?", "-", str(answer)) else f"  (peer says {peer_answer})"
    nodes = str(nodes_needed(left, right)) if relabel else "-"
    peer_text = fmt(theirs, cap) if peer_answer != "-" else "-"
    return (
        f"{label:>8} {name:<16} {answer!s:<6} {nodes:>6} {fmt(ours, cap):>10} "
        f"{peer_text:>14} {ratio:>10}{note}"
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes and a 2 s cap")
    ap.add_argument("--cap", type=float, default=None, help="peer time cap in seconds")
    ap.add_argument("--sizes", type=int, nargs="*", default=None, help="scene sizes (fields)")
    ap.add_argument("--objects", type=int, nargs="*", default=None, help="symmetric sizes")
    ap.add_argument("--no-peer", action="store_true", help="time dsttr only")
    args = ap.parse_args(argv)
    sizes = args.sizes or ([10, 16, 50] if args.quick else [10, 16, 50, 200, 800])
    objects = args.objects or ([4, 8, 16] if args.quick else [4, 8, 16, 25])
    cap = args.cap if args.cap is not None else (2.0 if args.quick else 20.0)
    peer = not args.no_peer
    print(
        f"{'size':>8} {'case':<16} {'answer':<6} {'nodes':>6} {'dsttr':>10} "
        f"{'dynamicsyntax':>14} {'ratio':>10}"
    )
    for n in sizes:
        for name, (left, right) in cases(n).items():
            print(row(f"{n} fl", name, left, right, cap, peer), flush=True)
    for n in objects:
        for name, (left, right) in symmetric_cases(n).items():
            label = f"{n} ob"
            print(row(label, name, left, right, cap, peer), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
