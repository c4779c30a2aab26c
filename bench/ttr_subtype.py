"""Benchmark: ``ttr.subtype.is_subtype`` (plain and ``relabel=True``) against the PyPI
package ``dynamicsyntax`` (DyLan's ``TTRRecordType`` subsumption), on the same record types.

Usage::

    .venv/bin/python bench/ttr_subtype.py            # 10, 16, 50, 200, 800 fields, cap 20 s
    .venv/bin/python bench/ttr_subtype.py --quick    # 10, 16, 50 fields, cap 2 s

Scenes are DyLan-style record types: objects ``xK==oK : e`` with a colour ``cK==red(xK) : t``
and a shape ``sK==square(xK) : t``. The right-hand side of a *true* case drops manifest
values and some shape fields (a supertype); a *false* case also gives the last object a
colour it does not have (one that other objects do have, so that no signature filter alone
rules it out). The relabelled cases rename every right label (``xK`` to ``yK`` ...).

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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="sizes 10, 16, 50 and a 2 s cap")
    ap.add_argument("--cap", type=float, default=None, help="peer time cap in seconds")
    ap.add_argument("--sizes", type=int, nargs="*", default=None)
    ap.add_argument("--no-peer", action="store_true", help="time dsttr only")
    args = ap.parse_args(argv)
    sizes = args.sizes or ([10, 16, 50] if args.quick else [10, 16, 50, 200, 800])
    cap = args.cap if args.cap is not None else (2.0 if args.quick else 20.0)

    print(
        f"{'fields':>6} {'case':<14} {'answer':<6} {'dsttr':>10} {'dynamicsyntax':>14} {'ratio':>10}"
    )
    for n in sizes:
        for name, (left, right) in cases(n).items():
            relabel = name.startswith("relabel")
            ours, answer = best_time(partial(is_subtype, left, right, relabel=relabel))
            expected = name.endswith("true")
            assert answer == expected, (name, n, answer)
            if args.no_peer:
                theirs, peer_answer = None, "-"
            else:
                theirs, peer_answer = peer_time("mapped" if relabel else "plain", left, right, cap)
            if theirs is None:
                ratio = f">{cap / ours:.0f}x" if peer_answer == "?" else "-"
            else:
                ratio = f"{theirs / ours:.0f}x"
            note = "" if peer_answer in ("?", "-", str(answer)) else f"  (peer says {peer_answer})"
            print(
                f"{n:>6} {name:<14} {answer!s:<6} {fmt(ours, cap):>10} "
                f"{fmt(theirs, cap) if peer_answer != '-' else '-':>14} {ratio:>10}{note}",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
