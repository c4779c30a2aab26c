"""Java DyLan's HashSet order of a word's lexical entries (ds_grammar.engine.java_order)."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar import Parser
from ds_grammar.engine.java_order import java_hash_order, java_string_hash

_INT32 = st.integers(-(2**31), 2**31 - 1)


def test_string_hash_is_javas() -> None:
    # values of String.hashCode printed by a JVM
    assert java_string_hash("hello") == 99162322
    assert java_string_hash("polygenelubricants") == -(2**31)  # wraps around
    assert java_string_hash("¬") == 0xAC
    assert java_string_hash("\U0001F600") == 0xD83D * 31 + 0xDE00  # UTF-16 code units


@given(st.text(max_size=30), st.text(max_size=30))
def test_string_hash_is_polynomial(a: str, b: str) -> None:
    """Law: ``hash(a + b) == hash(a) * 31^len16(b) + hash(b)`` modulo 2^32 (related
    inputs: a string and its two halves)."""
    n = len(b.encode("utf-16-be")) // 2
    want = (java_string_hash(a) * pow(31, n, 2**32) + java_string_hash(b)) % 2**32
    assert java_string_hash(a + b) % 2**32 == want


@given(st.lists(st.tuples(st.integers(0, 40), _INT32), max_size=40))
def test_hash_order_is_a_permutation_of_the_distinct_items(items: list[tuple[int, int]]) -> None:
    """Law: every distinct item once; items of one bucket in the order they were added."""
    hashes = {}
    for k, h in items:
        hashes.setdefault(k, h)
    out = java_hash_order([(k, hashes[k]) for k, _ in items])
    assert sorted(out) == sorted(hashes)
    cap = 16
    while len(hashes) > cap * 0.75:
        cap *= 2

    def bucket(k: int) -> int:
        u = hashes[k] & 0xFFFFFFFF
        return (u ^ (u >> 16)) & (cap - 1)

    assert [bucket(k) for k in out] == sorted(bucket(k) for k in out)
    first_seen = list(dict.fromkeys(k for k, _ in items))
    for b in {bucket(k) for k in out}:
        assert [k for k in out if bucket(k) == b] == [k for k in first_seen if bucket(k) == b]


def test_hash_order_spreads_the_high_bits() -> None:
    # 0x10000 lands in bucket 1 (h ^ h >>> 16), 1 in bucket 1 too, after it
    assert java_hash_order([("a", 0x10000), ("b", 1), ("c", 0)]) == ["c", "a", "b"]


# Java DyLan's iteration order of the entries of some words of the 2017 grammar
# (Lexicon.get(word), printed by a JVM running DyLan at the golden files' commit)
JAVA_ORDER = {
    "know": ["v_tran_obj_prop_inf", "v_tran_inf", "v_intran_fin", "v_intran_inf",
             "v_tran_obj_prop_fin", "v_tran_fin"],
    "yes": ["accept", "yes"],
    "blue": ["color_adj", "concept_name"],
    "black": ["concept_name", "color_adj"],
    "get": ["v_tran_inf", "v_tran_fin", "v_tran_subj_drop"],
    "correct": ["yes", "adj", "accept"],
    "no": ["det_no", "reject"],
}


def test_dylan_order_tries_entries_as_java_dylan(shared_dir: Path) -> None:
    folder = shared_dir / "dylan-grammars" / "2017-english-ttr"
    dylan = Parser(folder, order="dylan")
    for word, names in JAVA_ORDER.items():
        assert [la.name for la in dylan.grammar.lexicon[word]] == names, word


def test_other_order_keeps_the_file_order(shared_dir: Path) -> None:
    folder = shared_dir / "dylan-grammars" / "2017-english-ttr"
    lines = (folder / "lexicon.txt").read_text(encoding="utf-8").splitlines()
    in_file = [ln.split()[1] for ln in lines if ln.split()[:1] == ["know"]]
    assert [la.name for la in Parser(folder).grammar.lexicon["know"]] == in_file
