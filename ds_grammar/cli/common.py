"""What every ``dsttr`` command of the DS layer shares: one line and exit 1 for every
failure that is not a usage error, never a traceback.

:func:`command` wraps a command function ``func(args) -> int``: a grammar problem
(:class:`~ds_grammar.errors.GrammarError`) is printed as the library words it; an
operating-system failure (a file where a folder should be, a folder where a file should
be, no permission, a full disk, standard output closed) is one line naming the file and
the reason; input that is not UTF-8 text is one line saying where. Standard output is
flushed inside the wrapper, so a full disk is reported there too. :func:`input_lines`
reads standard input or a file as text lines; :func:`write_file` writes a file whole or
not at all, and its failure names the file; :func:`summary` lists words for people in a
line that stays short however many there are.

>>> import argparse
>>> @command("demo")
... def run(args: argparse.Namespace) -> int:
...     open("/nonexistent/folder/file.txt", "w")
...     return 0
>>> import contextlib, io
>>> err = io.StringIO()
>>> with contextlib.redirect_stderr(err):
...     run(argparse.Namespace())
1
>>> print(err.getvalue().strip())
dsttr demo: /nonexistent/folder/file.txt: No such file or directory
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import functools
import gc
import os
import sys
from collections import Counter
from collections.abc import Callable, Iterable, Iterator

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.errors import GrammarError
from ttr.errors import clip

__all__ = ["YOUNG_COLLECTION_THRESHOLD", "add_grammar_arguments", "command", "fail",
           "grammar_folder", "input_lines", "settle_heap",
           "os_failure", "summary", "write_file"]

Command = Callable[[argparse.Namespace], int]


def add_grammar_arguments(parser: argparse.ArgumentParser, order: bool = False) -> None:
    """``--grammar DIR`` and, with ``order``, ``--order dylan|oldest-first``: the options of
    every command that parses with a grammar folder."""
    parser.add_argument("--grammar", metavar="DIR",
                        help="grammar folder (default: lexicon/english)")
    if order:
        parser.add_argument("--order", choices=("dylan", "oldest-first"), default="oldest-first",
                            help="search order among the parses of a word: DyLan's, or the "
                            "oldest edge first (default)")


def grammar_folder(args: argparse.Namespace, name: str) -> str | None:
    """The grammar folder ``--grammar`` names (default: ``lexicon/english``), or None after
    saying on standard error that there is no such folder (a usage error)."""
    folder: str = args.grammar or DEFAULT_GRAMMAR
    if not os.path.isdir(folder):
        print(f"dsttr {name}: no grammar folder {folder!r} (use --grammar DIR)", file=sys.stderr)
        return None
    return folder


def fail(name: str, message: str) -> int:
    """Print ``dsttr NAME: message`` (cut to a window) on standard error; exit code 1."""
    print(f"dsttr {name}: {clip(message)}", file=sys.stderr)
    return 1


def os_failure(exc: OSError) -> str:
    """An operating-system failure in one line: the file and the reason."""
    reason = exc.strerror or exc.__class__.__name__
    if exc.filename is not None:
        return f"{exc.filename}: {reason}"
    if exc.errno in (errno.EPIPE, errno.ENOSPC, errno.EIO, errno.EBADF):
        return f"cannot write the output: {reason}"
    return reason


def _silence_stdout() -> None:
    """Standard output cannot be written: point it at the null device, so that the
    interpreter's own flush at exit does not fail again."""
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def command(name: str) -> Callable[[Command], Command]:
    """Wrap the command ``dsttr NAME`` (see the module docstring)."""

    def wrap(func: Command) -> Command:
        @functools.wraps(func)
        def run(args: argparse.Namespace) -> int:
            try:
                status = func(args)
                sys.stdout.flush()
                return status
            except BrokenPipeError:
                _silence_stdout()
                return 0
            except GrammarError as exc:
                print(exc, file=sys.stderr)
                return 1
            except UnicodeEncodeError as exc:
                return fail(name, f"the output's encoding ({exc.encoding}) cannot write "
                                  f"{exc.object[exc.start:exc.end]!r}")
            except UnicodeDecodeError as exc:
                return fail(name, f"the input is not UTF-8 text (byte {exc.object[exc.start:exc.start + 1]!r} "
                                  f"at offset {exc.start})")
            except OSError as exc:
                if exc.filename is None:
                    _silence_stdout()
                return fail(name, os_failure(exc))

        return run

    return wrap


def input_lines(source: str) -> Iterator[str]:
    """The lines of ``source`` (``-``: standard input, read as it comes; else a file),
    without their line ends. Both are read as UTF-8, strictly: bytes that are not UTF-8
    raise :class:`UnicodeDecodeError` (:func:`command` words it), whatever the locale."""
    if source == "-":
        if callable(getattr(sys.stdin, "reconfigure", None)):
            sys.stdin.reconfigure(encoding="utf-8", errors="strict")  # type: ignore[union-attr]
        for line in sys.stdin:
            yield line.rstrip("\r\n")
        return
    with open(source, encoding="utf-8") as fh:
        for line in fh:
            yield line.rstrip("\r\n")


def summary(items: Iterable[str], limit: int = 10) -> str:
    """``items`` in one line for people: each distinct item once, in the order of its first
    occurrence, with ``(xN)`` when it occurs N > 1 times; at most ``limit`` of them, then
    how many more; each item cut as :func:`~ttr.errors.clip` cuts.

    >>> summary(["blorf", ".", "blorf"])
    'blorf (x2), .'
    >>> summary(["w%d" % (i % 30) for i in range(3000)], limit=3)
    'w0 (x100), w1 (x100), w2 (x100) and 27 more'
    """
    counts = Counter(items)
    shown = [clip(item) + (f" (x{n})" if n > 1 else "")
             for item, n in list(counts.items())[:limit]]
    more = len(counts) - len(shown)
    return ", ".join(shown) + (f" and {more} more" if more else "")


def write_file(path: str, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` whole or not at all: into a temporary file beside
    it, then renamed over it, so a full disk leaves no cut-off file. An operating-system
    failure is an :class:`OSError` whose ``filename`` is ``path``.

    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "a.svg")
    >>> write_file(path, "<svg/>"); open(path).read()
    '<svg/>'
    >>> try:
    ...     write_file(os.path.join(path, "b.svg"), "x")
    ... except OSError as e:
    ...     print(e.filename == os.path.join(path, "b.svg"), e.strerror)
    True Not a directory
    """
    # beside the file (a rename within one folder is atomic), made as open() makes files
    # (the permissions the umask allows, unlike a mkstemp file's 0600)
    tmp = os.path.join(os.path.dirname(path), f".{os.path.basename(path)}.{os.getpid()}.tmp")
    try:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise OSError(exc.errno, exc.strerror, path) from exc


#: objects allocated between two young collections of the garbage collector, once a
#: command's grammar is loaded (Python's default is 700)
YOUNG_COLLECTION_THRESHOLD = 20_000


def settle_heap() -> None:
    """Tune the garbage collector for a command that has loaded its grammar: the grammar
    lives as long as the process, so it is frozen out of every later collection, and
    young collections run less often. A long parse keeps a growing state alive, and at
    the default rate the collector's work per word grows with it; with this the time per
    word stays about flat (``bench/ds_parse.py`` does the same). Once a process: what
    is frozen is never collected, so it is collected first and frozen only once."""
    if gc.get_freeze_count():
        return
    gc.collect()
    gc.freeze()
    _, older, oldest = gc.get_threshold()
    gc.set_threshold(YOUNG_COLLECTION_THRESHOLD, older, oldest)
