"""Error messages for :mod:`ttr.parse`: the place, the offending line, a caret and a hint.

Lark reports what token it did not expect; these functions turn that (and the scanner's
own complaints) into a :class:`~ttr.errors.TTRSyntaxError` that says what was meant.

>>> print(syntax_error("[x e]", "<string>", 1, 4, "expected ':'", HINT_FIELD))
<string>:1:4: expected ':'
    [x e]
       ^
hint: a field is written label : type, or label==value : type, e.g. x==john : e
"""

from __future__ import annotations

from collections.abc import Iterable

from lark import Token
from lark.exceptions import UnexpectedToken

from ttr.errors import TTRSyntaxError

__all__ = [
    "HINT_BAR",
    "HINT_FIELD",
    "bad_character",
    "explain",
    "syntax_error",
]

HINT_BAR = (
    "fields are separated by a single '|' (or a line break); "
    "no '|' before the first field or after the last"
)
HINT_FIELD = "a field is written label : type, or label==value : type, e.g. x==john : e"
_HINT_TYPE = "a type is e.g. e, red(x), [x : e], R^(R ++ [...]), ([...] || [...]) or Top"
_TYPE_START = {"LSQB", "NAME", "LPAR"}
_HINT_MANIFEST = "a manifest field is written label==value : type, e.g. x==john : e"

_NICE = {
    "LSQB": "'['",
    "RSQB": "']'",
    "LPAR": "'('",
    "RPAR": "')'",
    "COLON": "':'",
    "COMMA": "','",
    "DOT": "'.'",
    "CIRCUMFLEX": "'^'",
    "MANIFEST": "'=='",
    "NAME": "a name",
    "STRING": "a quoted name",
    "SEP": "'|'",
    "BAR": "'|'",
    "LIST_OPEN": "'list('",
    "$END": "end of input",
}


def _nice(name: str, literals: dict[str, str]) -> str:
    if name in _NICE:
        return _NICE[name]
    if name in literals:
        return repr(literals[name])
    return name


def syntax_error(
    text: str, source: str, line: int, column: int, message: str, hint: str | None
) -> TTRSyntaxError:
    """The error at ``line:column`` of ``text`` (read from ``source``)."""
    return TTRSyntaxError(message, text=text, line=line, column=column, source=source, hint=hint)


def _bracket_problem(text: str) -> tuple[int, int, str] | None:
    """The first unmatched bracket as ``(line, column, message)``, if any."""
    stack: list[tuple[str, int, int]] = []
    line, col = 1, 0
    in_string = in_comment = False
    prev = ""
    for ch in text:
        col += 1
        if ch == "\n":
            line, col, in_comment = line + 1, 0, False
            prev = ch
            continue
        if in_comment:
            continue
        if in_string:
            if ch == '"' and prev != "\\":
                in_string = False
            prev = ch
            continue
        if ch == '"':
            in_string = True
        elif ch == "#":
            in_comment = True
        elif ch in "[({":
            stack.append((ch, line, col))
        elif ch in "])}":
            want = {"]": "[", ")": "(", "}": "{"}[ch]
            if not stack:
                return line, col, f"unmatched {ch!r}"
            if stack[-1][0] != want:
                o, ol, oc = stack[-1]
                return ol, oc, f"{o!r} closed by {ch!r} at {line}:{col}"
            stack.pop()
        prev = ch
    if stack:
        o, ol, oc = stack[-1]
        return ol, oc, f"unclosed {o!r}"
    return None


def bad_character(text: str, body: str, source: str, pos: int, line: int, column: int) -> TTRSyntaxError:
    """A character no token starts with, at offset ``pos`` of ``body`` (``line:column``)."""
    problem = _bracket_problem(body)
    if problem is not None:
        return _unbalanced(text, source, *problem)
    ch = body[pos]
    hint = None
    if ch in "<>-":
        hint = "'->' is the function type arrow; DS types such as e>t are not TTR types"
    elif ch in "{":
        hint = "a singleton type is written T_{a}; braces appear only there"
    elif ch in "&+":
        hint = "the operators are '&&' (meet), '++' (merge) and '||' (join)"
    elif ch == '"':
        hint = 'a quoted name ends on the same line: "name"'
    return syntax_error(text, source, line, column, f"unexpected character {ch!r}", hint)


def _unbalanced(text: str, source: str, line: int, column: int, message: str) -> TTRSyntaxError:
    first = message[message.index("'") + 1]
    want = {"[": "]", "]": "[", "(": ")", ")": "(", "{": "}", "}": "_{"}[first]
    hint = f"unbalanced brackets: {first!r} needs a matching {want!r}"
    return syntax_error(text, source, line, column, message, hint)


def explain(
    text: str, body: str, source: str, exc: Exception, literals: dict[str, str]
) -> TTRSyntaxError:
    """Lark's ``UnexpectedToken`` or ``UnexpectedEOF`` as a helpful error; ``literals`` are
    the grammar's terminals that stand for one fixed string (name -> string)."""
    problem = _bracket_problem(body)
    if problem is not None:
        return _unbalanced(text, source, *problem)
    if isinstance(exc, UnexpectedToken) and exc.token.type != "$END":
        tok = exc.token
        expected = set(exc.expected)
        got = repr(str(tok.value)) if tok.type != "SEP" else "'|'"
        message = f"unexpected {got}, expected " + _expected(expected, literals)
        hint: str | None = None
        if expected >= _TYPE_START:
            message = f"expected a type, got {got}"
            hint = _HINT_TYPE
        if tok.type == "BAR":
            hint = "'|' separates fields inside [...]; the join of two types is (A || B)"
        elif tok.type == "SEP":
            hint = HINT_BAR
        elif _after_double_bar_in_record(body, tok):
            message = "'||' inside a record type: a field cannot start here"
            hint = HINT_BAR + "; '||' is the join of two types"
        elif tok.type == "MANIFEST":
            message = f"unexpected {got}"
            hint = ("'==' (or '=') goes right after the label: label==value : type"
                    if tok.value != "=" else
                    "write '==' (or '=' in the readable notation) right after the label: "
                    "label==value : type")
        elif expected >= {"COLON", "MANIFEST"}:
            message = f"expected ':' after the label, got {got}"
            hint = HINT_FIELD
        elif "COLON" in expected and not expected & {"SEP", "RSQB"}:
            message = "expected ':' and a type after the manifest value"
            hint = _HINT_MANIFEST
        elif "SEP" in expected and tok.type == "NAME":
            message = f"expected '|' or ']' before {got}"
            hint = HINT_BAR
        return syntax_error(text, source, tok.line, tok.column, message, hint)
    # end of input
    lines = body.splitlines() or [""]
    line, column = len(lines), len(lines[-1]) + 1
    expected = set(getattr(exc, "expected", ()) or ())
    hint = None
    if expected >= {"COLON", "MANIFEST"}:
        hint = HINT_FIELD
    elif "COLON" in expected:
        hint = _HINT_MANIFEST
    elif "CIRCUMFLEX" in expected:
        hint = ("a record type is written in brackets: [x : e]; "
                "NAME:T^body is a lambda with a domain")
    message = "unexpected end of input" + (", expected " + _expected(expected, literals) if expected else "")
    if expected >= _TYPE_START:
        message, hint = "unexpected end of input, expected a type", _HINT_TYPE
    if not body.strip():
        message, hint = "empty input: expected a type", "for example [x : e]"
    return syntax_error(text, source, line, column, message, hint)


def _after_double_bar_in_record(body: str, tok: Token) -> bool:
    """Is ``tok`` right after a ``||`` written where fields are separated (``[a:e||b:e]``)?"""
    lines = body.splitlines()
    line = tok.line or 0
    if not 0 < line <= len(lines):
        return False
    before = lines[line - 1][: (tok.column or 1) - 1]
    if "||" not in before:
        return False
    depth = before.count("[") - before.count("]")
    return depth > 0 and before.rfind("||") > before.rfind("[")


def _expected(names: Iterable[str], literals: dict[str, str]) -> str:
    nice = sorted({_nice(n, literals) for n in names})
    if len(nice) > 6:
        nice = nice[:6] + ["..."]
    return "one of " + ", ".join(nice) if len(nice) > 1 else (nice[0] if nice else "nothing")
