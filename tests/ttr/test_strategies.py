"""ttr.strategies, installed: what each strategy promises, and a clear message without
Hypothesis."""

from __future__ import annotations

import subprocess
import sys

from hypothesis import given, settings
from hypothesis import strategies as st

from ttr.relabel import top_labels
from ttr.strategies import (
    equivalents_of,
    independent_pairs,
    record_types,
    relabellings,
    related_pairs,
    subtypes_of,
    supertypes_of,
)
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import RecordType
from ttr.wellformed import is_well_formed


@settings(max_examples=30)
@given(st.data())
def test_related_types_stand_in_their_relation(data: st.DataObject) -> None:
    a = data.draw(record_types(max_depth=2))
    assert is_well_formed(a)
    assert is_subtype(data.draw(subtypes_of(a)), a)
    assert is_subtype(a, data.draw(supertypes_of(a)))
    assert is_equivalent(a, data.draw(equivalents_of(a)))
    renamed, mapping = data.draw(relabellings(a))
    assert set(renamed.labels) == {mapping[x] for x in a.labels}
    assert is_subtype(a, renamed, relabel=True)


@settings(max_examples=30)
@given(independent_pairs(), related_pairs())
def test_pairs_are_pairs_of_well_formed_record_types(
    p: tuple[RecordType, RecordType], q: tuple[RecordType, RecordType]
) -> None:
    for t in (*p, *q):
        assert isinstance(t, RecordType) and is_well_formed(t) and top_labels(t) == set(t.labels)


def test_without_hypothesis_the_message_says_how_to_install() -> None:
    code = "import sys; sys.modules['hypothesis'] = None; import ttr.strategies"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert proc.returncode != 0
    assert "pip install 'dsttr[hypothesis]'" in proc.stderr
