"""ds_grammar/__init__.py: the default grammar is found in the checkout and installed."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

import ds_grammar


def test_default_grammar_is_the_checkouts_lexicon_english() -> None:
    assert Path(ds_grammar.DEFAULT_GRAMMAR) == Path(__file__).resolve().parents[2] / "lexicon" / "english"


def test_default_grammar_is_found_installed_without_a_checkout(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    installed = tmp_path / "dsttr_lexicon"
    (installed / "english").mkdir(parents=True)
    (installed / "__init__.py").write_text("")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "dsttr_lexicon", raising=False)
    real = os.path.isdir
    monkeypatch.setattr(os.path, "isdir", lambda p: False if p.endswith(os.path.join(
        "lexicon", "english")) else real(p))
    assert Path(ds_grammar._default_grammar()) == installed / "english"


def test_exported_names_are_the_functions_even_after_their_modules_load() -> None:
    import ds_grammar.engine.tokenize
    import ds_grammar.generation.generator
    import ds_grammar.grammar.lint  # noqa: F401

    assert callable(ds_grammar.lint) and callable(ds_grammar.tokenize)
    assert ds_grammar.generate is ds_grammar.generation.generator.generate
