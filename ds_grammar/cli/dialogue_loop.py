"""``dsttr dialogue`` for people: the interactive loop, and piped turns shown turn by turn.

Each turn is printed under a speaker header (``T: what is this?``; left out when the
person just typed it at a terminal) with the speech acts the grammar's rules inferred and
what the turn changed in the agreed record type (``+`` a clause established, ``-`` one
withdrawn, as the record type of its fields, with labels that stay the same from turn to
turn: :class:`~ds_grammar.dialogue.view.AgreedView`); the agreed
record type is printed at the end of each dialogue. ``--words`` adds each word's
semantics, ``--pretty`` draws record types as boxes (:func:`ttr.pretty.to_pretty`).

Lines starting with ``:`` are commands (in piped input too): ``:undo`` takes back the
last turn, ``:reset`` starts a new dialogue (as a blank line does in piped input),
``:tree`` prints the DS tree of the current clause, ``:agreed`` the agreed record type,
``:help`` the list. The participants are the first two speakers of a dialogue (``T`` and
``L`` until they are known).

No logic beyond the book-keeping of the loop: the library parses and keeps the context.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable, Iterator, Sequence
from typing import Any, TextIO

from ds_grammar.cli.common import summary

__all__ = ["HELP", "Session", "participants", "run_loop", "split_turn", "terminal_lines"]

HELP = """\
  SPEAKER: utterance   a turn, e.g. T: what is this?   L: a square.
  :undo                take back the last turn
  :reset               start a new dialogue (a blank line does too, in piped input)
  :tree                the DS tree of the current clause
  :agreed              the record type agreed so far
  :help                this list
  Ctrl-D (end of input) ends"""

_DEFAULT_SPEAKERS = ("T", "L")


def split_turn(line: str) -> tuple[str, str] | None:
    """``"T: what is this?"`` -> ``("T", "what is this?")``; None if there is no speaker.

    >>> split_turn("L:  a square")
    ('L', 'a square')
    >>> split_turn("no speaker here") is None
    True
    """
    head, sep, rest = line.partition(":")
    if not sep or not head.strip() or " " in head.strip():
        return None
    return head.strip(), rest.strip()


def participants(speakers: Sequence[str]) -> tuple[str, ...]:
    """The participants of a dialogue whose turns so far are by ``speakers``: its distinct
    speakers in order, ``T`` and ``L`` filling in while fewer than two are known.

    >>> participants([]), participants(["usr"]), participants(["L", "T", "L"])
    (('T', 'L'), ('usr', 'T'), ('L', 'T'))
    """
    seen: list[str] = []
    for who in speakers:
        if who not in seen:
            seen.append(who)
    for p in _DEFAULT_SPEAKERS:
        if len(seen) < 2 and p not in seen:
            seen.append(p)
    return tuple(seen)


class Session:
    """One dialogue of the loop: its turns, the context after each, and the view of
    what was agreed after each (so that ``:undo`` goes back one turn)."""

    def __init__(self, folder: str, args: argparse.Namespace) -> None:
        self.folder = folder
        self.args = args
        self.said: list[tuple[str, str]] = []
        self.reset()

    def reset(self) -> None:
        self.said = []
        self.agreed_shown = 0  # the number of turns when the agreed record type was last shown
        self.history: list[tuple[Any, Any]] = []
        self.ctx = self._new(_DEFAULT_SPEAKERS)
        self.view = self._view()

    def _new(self, participants: Sequence[str]) -> Any:
        from ds_grammar.dialogue.context import DialogueContext

        return DialogueContext.new(self.folder, participants, cd=not self.args.minus_cd,
                                   release_turns=not self.args.no_release,
                                   order=self.args.order)

    @staticmethod
    def _view() -> Any:
        from ds_grammar.dialogue.view import AgreedView

        return AgreedView()

    def _said(self, who: str, text: str) -> Any:
        return self.ctx.turn(who, text.split() if self.args.pretokenized else text)

    def turn(self, who: str, text: str) -> Any:
        """Parse the turn; the :class:`~ds_grammar.dialogue.view.AgreedDiff` it made."""
        now = participants([w for w, _ in self.said] + [who])
        if now != tuple(self.ctx.participants):  # a new speaker: read the dialogue again
            earlier = self.said
            self.said, self.history = [], []
            self.ctx, self.view = self._new(now), self._view()
            for w, t in earlier:
                self._step(w, t)
        return self._step(who, text)

    def _step(self, who: str, text: str) -> Any:
        self.history.append((self.ctx, self.view))
        self.said.append((who, text))
        self.ctx = self._said(who, text)
        self.view, diff = self.view.after(self.ctx)
        return diff

    def undo(self) -> tuple[str, str] | None:
        """Take back the last turn: the turn (speaker, text), or None when there is none."""
        if not self.history:
            return None
        self.ctx, self.view = self.history.pop()
        return self.said.pop()


def _record(t: Any, pretty: bool, indent: str) -> str:
    from ttr.pretty import to_pretty

    text = to_pretty(t) if pretty else str(t)
    return text.replace("\n", "\n" + indent)


def _print_turn(out: TextIO, session: Session, line: str, diff: Any, header: bool) -> None:
    from ds_grammar.engine.parser import PASS_THROUGH_WORDS

    args, ctx = session.args, session.ctx
    turn = ctx.turns[-1]
    if header:
        print(line.strip(), file=out)
    if args.words:
        for w, ok, sem in zip(turn.tokens, turn.word_ok, turn.word_semantics()):
            print(f"   {'ok  ' if ok else 'FAIL'} {w:12} {_record(sem, args.pretty, ' ' * 21)}",
                  file=out)
    failed = [w if ctx.parser.knows(w) or w in PASS_THROUGH_WORDS else f"{w} (not in the lexicon)"
              for w, ok in zip(turn.tokens, turn.word_ok) if not ok]
    if failed:
        print(f"   failed  {summary(failed)}", file=out)
    if turn.dropped:
        print("   dropped the clause the failed word left open", file=out)
    if not turn.accepted:
        print("   not accepted (-CD: not a full sentence)", file=out)
    print(f"   acts    {', '.join(map(str, turn.acts)) or '-'}", file=out)
    for sign, clauses in (("-", diff.retracted), ("+", diff.added)):
        for clause in clauses:
            print(f"   {sign} {_record(clause, args.pretty, '     ')}", file=out)


def _command(out: TextIO, session: Session, name: str) -> bool:
    """Run a ``:command``; False when there is no such command."""
    from ds_grammar.engine.display.text import tree_text

    match name:
        case "undo":
            undone = session.undo()
            print(f"   (took back {undone[0]}: {undone[1]})" if undone else "   (nothing to undo)",
                  file=out)
        case "reset":
            session.reset()
            print("-- new dialogue", file=out)
        case "tree":
            print(tree_text(session.ctx.state.tree), file=out)
        case "agreed":
            _print_agreed(out, session)
        case "help":
            print(HELP, file=out)
        case _:
            return False
    return True


def _print_agreed(out: TextIO, session: Session) -> None:
    session.agreed_shown = len(session.said)
    agreed = session.view.after(session.ctx)[1].agreed
    print(f"agreed: {_record(agreed, session.args.pretty, ' ' * 8)}", file=out)


def terminal_lines(out: TextIO) -> Iterator[str]:
    """Lines typed at a terminal, each after a ``>`` prompt (with line editing and history
    where the platform has :mod:`readline`), until end of input."""
    try:
        import readline  # noqa: F401  (imported for its effect on input(): line editing)
    except ImportError:  # not on every platform; the loop works without it
        pass
    print("turns as 'T: what is this?' / 'L: a square.'; :help lists the commands; "
          "Ctrl-D ends", file=out)
    while True:
        try:
            yield input("> ")
        except EOFError:
            print(file=out)
            return


def run_loop(lines: Iterable[str], out: TextIO, err: TextIO, folder: str,
             args: argparse.Namespace, interactive: bool) -> int:
    """Read turns and commands from ``lines`` until they end; exit status 1 when some
    turn did not parse or some line was not a turn."""
    session = Session(folder, args)
    status = 0
    for n, line in enumerate(lines, 1):
        text = line.strip()
        if not text:
            if session.said and not interactive:
                if session.agreed_shown != len(session.said):
                    _print_agreed(out, session)
                print("-- new dialogue", file=out)
                session.reset()
            continue
        if text.startswith(":"):
            if not _command(out, session, text[1:].strip()):
                print(f"unknown command {text.split()[0]!r} (:help lists them)", file=err)
                status = 1
            continue
        t = split_turn(text)
        if t is None:
            where = "" if interactive else f"line {n}: "
            print(f"{where}expected 'SPEAKER: utterance' or a :command (:help)", file=err)
            status = 1
            continue
        diff = session.turn(*t)
        _print_turn(out, session, text, diff, header=not interactive)
        if not session.ctx.turns[-1].ok:
            status = 1
    if session.said and not interactive and session.agreed_shown != len(session.said):
        _print_agreed(out, session)
    return status
