"""ttr.json_form: tagged JSON objects, the round trip law, and errors that name the place."""

from __future__ import annotations

import json

import pytest
from hypothesis import given

from tests.ttr.notation_strategies import terms, types
from ttr.errors import TTRError, TTRSyntaxError
from ttr.json_form import dumps, from_json, to_json
from ttr.parse import parse, parse_field
from ttr.strategies import record_types
from ttr.types import Path, RecordType, Term, Type


def test_shape_of_a_record_type() -> None:
    assert to_json(parse("[x : e|p==red(x) : t]")) == {
        "kind": "record",
        "fields": [
            {"label": "x", "type": {"kind": "basic", "name": "e"}},
            {
                "label": "p",
                "type": {
                    "kind": "ptype",
                    "pred": "red",
                    "args": [{"kind": "path", "labels": ["x"]}],
                },
            },
        ],
    }


def test_field_order_is_kept() -> None:
    labels = [f["label"] for f in to_json(parse("[b : e|a : e|c : e]"))["fields"]]
    assert labels == ["b", "a", "c"]


def test_lambda_without_domain_is_null() -> None:
    assert to_json(parse("R^R")) == {
        "kind": "lambda",
        "var": "R",
        "domain": None,
        "body": {"kind": "var", "name": "R"},
    }


def test_terms_and_fields() -> None:
    assert to_json(Path.of("R.head")) == {"kind": "path", "labels": ["R", "head"]}
    assert to_json(parse_field("x==john : e"))["label"] == "x"


def test_bad_json_text_is_a_syntax_error_with_place() -> None:
    with pytest.raises(TTRSyntaxError) as info:
        from_json('{"kind": "record",\n "fields": [}')
    assert info.value.line == 2


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ([], "expected an object"),
        ({"kind": "nope"}, "unknown type kind 'nope'"),
        ({"kind": "record", "fields": [{"label": "x"}]}, ".fields[0]: missing 'type'"),
        ({"kind": "basic", "name": 3}, "'name' must be a string"),
        ({"kind": "ptype", "pred": "red", "args": [{"kind": "?"}]}, ".args[0]: unknown term"),
        ({"kind": "path", "labels": []}, "unknown type kind 'path'"),
        (
            {"kind": "singleton", "base": {"kind": "top"}, "value": {"kind": "path", "labels": []}},
            "non-empty list",
        ),
        (
            {
                "kind": "record",
                "fields": [
                    {"label": "x", "type": {"kind": "top"}},
                    {"label": "x", "type": {"kind": "top"}},
                ],
            },
            "duplicate label",
        ),
    ],
)
def test_malformed_json_names_the_place(data: object, message: str) -> None:
    with pytest.raises(TTRError, match="bad TTR JSON") as info:
        from_json(data)  # type: ignore[arg-type]
    assert message in str(info.value)


@given(record_types())
def test_json_round_trip(t: RecordType) -> None:
    assert from_json(to_json(t)) == t
    assert from_json(dumps(t)) == t


@given(types())
def test_json_round_trip_every_type_class(t: Type) -> None:
    assert from_json(json.loads(dumps(t, indent=1))) == t


@given(terms())
def test_json_terms_are_plain_json(term: Term) -> None:
    assert json.loads(json.dumps(to_json(term))) == to_json(term)
