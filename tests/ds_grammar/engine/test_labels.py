"""The label language: every form the DyLan grammars use, printing, DS types."""

from __future__ import annotations

import pytest

from ds_grammar.engine import labels as L
from ds_grammar.engine.labels import LabelSyntaxError
from ds_grammar.grammar.readers import read_dstype, read_label


@pytest.mark.parametrize(
    "text, cls",
    [
        ("ty(e)", L.Ty),
        ("Ty(cn>e)", L.Ty),
        ("?ty(e>t)", L.Req),
        ("?Ex.fo(x)", L.Req),
        ("?+eval", L.Req),
        ("Ex.x", L.Exists),
        ("Ex.tn(x)", L.Exists),
        ("Ex.?x", L.Exists),
        ("+Q", L.Feature),
        ("!", L.Feature),
        ("¬!", L.Not),
        ("person(s3)", L.Pred),
        ("tn(0*)", L.Pred),
        ("Speaker(X)", L.Pred),
        ("<\\/1>Ex.x", L.Modal),
        ("</\\0\\/1>?ty(e>t)", L.Modal),
        ("<Y>?Ex.tn(x)", L.MetaModal),
        ("(ty(t) || ty(e>t))", L.Or),
        ("(ty(cn)& fo(Y)& ¬+Q)", L.And),
        ("complete", L.Complete),
        ("subsumes(Y)", L.Subsumes),
        ("X=Y", L.Equals),
        ("X", L.Meta),
        ("fo(X)", L.Fo),
        ("fo([x==john:e|head==x:e])", L.Fo),
    ],
)
def test_every_label_form_parses(text: str, cls: type) -> None:
    assert isinstance(read_label(text), cls)


def test_negated_modal_existential_structure() -> None:
    lab = read_label("¬<\\/0>Ex.x")
    assert isinstance(lab, L.Not) and isinstance(lab.label, L.Modal)
    assert lab.label.label == L.Exists("x")


def test_type_metavariables() -> None:
    assert read_label("ty(Y>X)") == L.Ty(L.Fn(L.Meta("Y"), L.Meta("X")))


def test_dstype_is_right_associative_and_prints_back() -> None:
    assert read_dstype("e>e>t") == read_dstype("e>(e>t)")
    assert str(read_dstype("(e>t)>t")) == "(e>t)>t"
    for text in ("e", "cn>(e>t)", "e>(es>cn)"):
        assert str(read_dstype(text)) == text


@pytest.mark.parametrize("text", ["", "ty(", "<\\/9>Ex.x", "+", "foo bar", "ty(e>)"])
def test_bad_labels_raise(text: str) -> None:
    with pytest.raises(LabelSyntaxError):
        read_label(text)


def test_print_round_trip() -> None:
    for text in ("?ty(e>(e>t))", "+Q", "¬<\\/1>Ex.x", "person(s3)"):
        assert str(read_label(str(read_label(text)))) == str(read_label(text))
