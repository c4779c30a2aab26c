"""LOFT modalities: parsing, reachability, literal moves, paths between addresses."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.modality import Modality, go, path_to, reach
from ds_grammar.engine.tree import Tree


def _tree() -> Tree:
    t = Tree.axiom().make("0").make("1").make("*")
    t = t.go_to("01").make("0").make("1").make("L")
    return t.go_to("0")


def test_parse_and_print_round_trip() -> None:
    for text in ("<\\/0>", "</\\1>", "<\\/*>", "</\\L>", "</\\0\\/1>", "</\\C>", "</\\>"):
        assert str(Modality.parse(text)) == text


def test_down_and_up_fixed_steps() -> None:
    t = _tree()
    assert list(reach(t, "0", Modality.parse("\\/1"))) == ["01"]
    assert list(reach(t, "010", Modality.parse("/\\0/\\1"))) == ["0"]
    assert list(reach(t, "00", Modality.parse("/\\1"))) == []


def test_sister_via_mother() -> None:
    assert list(reach(_tree(), "00", Modality.parse("/\\0\\/1"))) == ["01"]


def test_down_star_prefers_the_unfixed_daughter() -> None:
    assert list(reach(_tree(), "0", Modality.parse("\\/*"))) == ["0*"]


def test_down_star_without_unfixed_daughter_reaches_every_node_below_not_through_link() -> None:
    t = _tree()
    got = sorted(reach(t, "01", Modality.parse("\\/*")))
    assert got == ["010", "011"]


def test_up_star_from_unfixed_goes_to_mother() -> None:
    assert list(reach(_tree(), "0*", Modality.parse("/\\*"))) == ["0"]


def test_link_steps() -> None:
    t = _tree()
    assert list(reach(t, "01", Modality.parse("\\/L"))) == ["01L"]
    assert list(reach(t, "01L", Modality.parse("/\\L"))) == ["01"]


def test_go_is_literal() -> None:
    assert go(_tree(), "010", Modality.parse("/\\0/\\1\\/0")) == "00"
    assert go(_tree(), "0", Modality.parse("/\\0")) is None


addresses = st.lists(st.sampled_from("01L"), max_size=5).map(lambda p: "0" + "".join(p))


@given(addresses, addresses)
def test_path_to_then_go_law(a: str, b: str) -> None:
    """Going along the path from a to b ends at b."""
    assert go(Tree.axiom(), a, path_to(a, b)) == b
