"""``dsttr dialogue --json -`` answers each turn as soon as its line is read."""

from __future__ import annotations

from collections.abc import Iterator

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.cli.dialogue_cli import dialogue_records


def test_a_record_comes_before_the_next_line_is_read() -> None:
    read: list[str] = []

    def lines() -> Iterator[str]:
        for line in ("T: is this red?", "L: yes."):
            read.append(line)
            yield line

    records = dialogue_records(lines(), DEFAULT_GRAMMAR)
    first = next(records)
    assert read == ["T: is this red?"] and first["acts"] and first["added"] == []
    second = next(records)
    assert len(read) == 2 and second["added"] and "context" not in second


def test_the_whole_context_on_request() -> None:
    recs = list(dialogue_records(["T: this is red."], DEFAULT_GRAMMAR, context=True))
    assert recs[0]["context"].startswith("[") and recs[0]["added"]
