"""Types, terms and fields as JSON: nested objects tagged by ``"kind"``.

>>> from ttr.parse import parse
>>> t = parse("[x==john : e|p==man(x) : t]")
>>> print(dumps(t))
{"kind": "record", "fields": [{"label": "x", "type": {"kind": "singleton", "base": {"kind": "basic", "name": "e"}, "value": {"kind": "const", "name": "john"}}}, {"label": "p", "type": {"kind": "ptype", "pred": "man", "args": [{"kind": "path", "labels": ["x"]}]}}]}
>>> from_json(dumps(t)) == t
True

Kinds: types ``basic`` (name), ``ptype`` (pred, args), ``singleton`` (base, value),
``record`` (fields: list of {label, type}, in order), ``function`` (domain, codomain),
``lambda`` (var, domain or null, body), ``var`` (name), ``merge`` / ``meet`` / ``join``
(left, right), ``application`` (functor, argument), ``list`` (element), ``top``,
``bottom``; terms ``const`` (name), ``path`` (labels), ``apply`` (functor, args). A field
alone is ``{"label": ..., "type": ...}``.

Law (``test_json_round_trip``): ``from_json(to_json(T)) == T`` (and through :func:`dumps`).
"""

from __future__ import annotations

import json
from typing import Any, assert_never

from ttr.errors import TTRError, TTRSyntaxError
from ttr.types import (
    BOTTOM,
    TOP,
    Application,
    Apply,
    BasicType,
    Bottom,
    Const,
    Field,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Top,
    Type,
    Var,
)

__all__ = ["dumps", "from_json", "loads", "to_json"]

Json = dict[str, Any]


def _term(t: Term) -> Json:
    match t:
        case Const(name):
            return {"kind": "const", "name": name}
        case Path(labels):
            return {"kind": "path", "labels": list(labels)}
        case Apply(functor, args):
            return {"kind": "apply", "functor": functor, "args": [_term(a) for a in args]}
        case _:
            assert_never(t)


def _field(f: Field) -> Json:
    return {"label": f.label, "type": _type(f.type)}


def _pair(kind: str, a: str, x: Type, b: str, y: Type) -> Json:
    return {"kind": kind, a: _type(x), b: _type(y)}


def _type(t: Type) -> Json:
    match t:
        case BasicType(name):
            return {"kind": "basic", "name": name}
        case PType(pred, args):
            return {"kind": "ptype", "pred": pred, "args": [_term(a) for a in args]}
        case Singleton(base, value):
            return {"kind": "singleton", "base": _type(base), "value": _term(value)}
        case RecordType():
            return {"kind": "record", "fields": [_field(f) for f in t.fields]}
        case FunctionType(domain, codomain):
            return _pair("function", "domain", domain, "codomain", codomain)
        case Lambda(var, domain, body):
            dom = None if domain is None else _type(domain)
            return {"kind": "lambda", "var": var, "domain": dom, "body": _type(body)}
        case Var(name):
            return {"kind": "var", "name": name}
        case MergeType(left, right):
            return _pair("merge", "left", left, "right", right)
        case Application(functor, argument):
            return _pair("application", "functor", functor, "argument", argument)
        case ListType(element):
            return {"kind": "list", "element": _type(element)}
        case MeetType(left, right):
            return _pair("meet", "left", left, "right", right)
        case JoinType(left, right):
            return _pair("join", "left", left, "right", right)
        case Top():
            return {"kind": "top"}
        case Bottom():
            return {"kind": "bottom"}
        case _:
            assert_never(t)


def to_json(value: Type | Term | Field) -> Json:
    """A JSON-ready ``dict`` for a type, a term or a field.

    >>> to_json(Path.of("R.head"))
    {'kind': 'path', 'labels': ['R', 'head']}
    """
    if isinstance(value, Field):
        return _field(value)
    if isinstance(value, (Const, Path, Apply)):
        return _term(value)
    return _type(value)


def dumps(value: Type | Term | Field, indent: int | None = None) -> str:
    """:func:`to_json` as text.

    >>> dumps(Path.of("x"))
    '{"kind": "path", "labels": ["x"]}'
    """
    return json.dumps(to_json(value), indent=indent, ensure_ascii=False)


# ---------------------------------------------------------------------------- reading


class _Reader:
    def __init__(self) -> None:
        self.where: list[str] = []

    def fail(self, message: str) -> TTRError:
        at = "".join(self.where) or "top level"
        return TTRError(f"bad TTR JSON at {at}: {message}")

    def get(self, obj: Json, key: str) -> Any:
        if key not in obj:
            raise self.fail(f"missing {key!r}")
        return obj[key]

    def string(self, obj: Json, key: str) -> str:
        value = self.get(obj, key)
        if not isinstance(value, str):
            raise self.fail(f"{key!r} must be a string")
        return value

    def items(self, obj: Json, key: str) -> list[Any]:
        value = self.get(obj, key)
        if not isinstance(value, list):
            raise self.fail(f"{key!r} must be a list")
        return value

    def sub(self, obj: Json, key: str, read: Any) -> Any:
        value = self.get(obj, key)
        self.where.append(f".{key}")
        try:
            return read(value)
        finally:
            self.where.pop()

    def each(self, values: list[Any], key: str, read: Any) -> list[Any]:
        out = []
        for i, v in enumerate(values):
            self.where.append(f".{key}[{i}]")
            try:
                out.append(read(v))
            finally:
                self.where.pop()
        return out

    def obj(self, data: Any) -> Json:
        if not isinstance(data, dict):
            raise self.fail(f"expected an object, got {type(data).__name__}")
        return data

    def term(self, data: Any) -> Term:
        o = self.obj(data)
        kind = o.get("kind")
        if kind == "const":
            return Const(self.string(o, "name"))
        if kind == "path":
            labels = self.items(o, "labels")
            if not labels or not all(isinstance(x, str) for x in labels):
                raise self.fail("'labels' must be a non-empty list of strings")
            return Path(tuple(labels))
        if kind == "apply":
            args = self.each(self.items(o, "args"), "args", self.term)
            return Apply(self.string(o, "functor"), tuple(args))
        raise self.fail(f"unknown term kind {kind!r}")

    def field(self, data: Any) -> Field:
        o = self.obj(data)
        return Field(self.string(o, "label"), self.sub(o, "type", self.type))

    def type(self, data: Any) -> Type:
        o = self.obj(data)
        kind = o.get("kind")
        pair: dict[str, tuple[Any, str, str]] = {
            "function": (FunctionType, "domain", "codomain"),
            "merge": (MergeType, "left", "right"),
            "meet": (MeetType, "left", "right"),
            "join": (JoinType, "left", "right"),
            "application": (Application, "functor", "argument"),
        }
        if kind in pair:
            make, a, b = pair[kind]
            built: Type = make(self.sub(o, a, self.type), self.sub(o, b, self.type))
            return built
        if kind == "basic":
            return BasicType(self.string(o, "name"))
        if kind == "ptype":
            args = self.each(self.items(o, "args"), "args", self.term)
            return PType(self.string(o, "pred"), tuple(args))
        if kind == "singleton":
            return Singleton(self.sub(o, "base", self.type), self.sub(o, "value", self.term))
        if kind == "record":
            fields = self.each(self.items(o, "fields"), "fields", self.field)
            try:
                return RecordType(tuple(fields))
            except TTRError as exc:
                raise self.fail(str(exc)) from None
        if kind == "lambda":
            domain = None if o.get("domain") is None else self.sub(o, "domain", self.type)
            return Lambda(self.string(o, "var"), domain, self.sub(o, "body", self.type))
        if kind == "var":
            return Var(self.string(o, "name"))
        if kind == "list":
            return ListType(self.sub(o, "element", self.type))
        if kind == "top":
            return TOP
        if kind == "bottom":
            return BOTTOM
        raise self.fail(f"unknown type kind {kind!r}")


def from_json(data: Json | str) -> Type:
    """Read a type from :func:`to_json`'s ``dict`` or from JSON text.

    Raises :class:`~ttr.errors.TTRSyntaxError` for text that is not JSON and
    :class:`~ttr.errors.TTRError` (naming the place) for JSON that is not a type.

    >>> from_json({"kind": "record", "fields": [{"label": "x", "type": {"kind": "basic", "name": "e"}}]})
    RecordType(fields=(Field(label='x', type=BasicType(name='e')),))
    >>> from_json({"kind": "record", "fields": [{"label": "x"}]})
    Traceback (most recent call last):
    ...
    ttr.errors.TTRError: bad TTR JSON at .fields[0]: missing 'type'
    """
    return _Reader().type(loads(data) if isinstance(data, str) else data)


def loads(text: str, source: str = "<json>") -> Any:
    """Parse JSON text, reporting malformed text as :class:`~ttr.errors.TTRSyntaxError`.

    >>> loads('{"kind": "top"}')
    {'kind': 'top'}
    >>> loads('{"kind": top}')
    Traceback (most recent call last):
    ...
    ttr.errors.TTRSyntaxError: <json>:1:10: Expecting value
        {"kind": top}
                 ^
    """
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise TTRSyntaxError(
            exc.msg, text=text, line=exc.lineno, column=exc.colno, source=source
        ) from None
    except RecursionError:
        raise TTRSyntaxError("JSON nested too deeply", text=text, source=source) from None
