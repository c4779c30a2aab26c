"""Grammar test files: utterances with the record type they must parse to (up to
relabelling), utterances that must fail, and dialogues whose turns must reach an agreed
record type or speech acts (the format: docs/grammar-tests.md).

:mod:`~ds_grammar.testing.testfile` reads a test file (its Lark grammar is
``grammar_tests.lark``) into values, :mod:`~ds_grammar.testing.runner` runs them against
a grammar folder and :mod:`~ds_grammar.testing.diff` says how a record type differs from
the expected one, field by field.

May import ``ttr``, :mod:`ds_grammar.errors`, :mod:`ds_grammar.engine`,
:mod:`ds_grammar.grammar` and :mod:`ds_grammar.dialogue`; never ``ds_grammar.generation``
or the CLI.
"""
