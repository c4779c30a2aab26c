"""The DS engine proper: LOFT trees, node labels, modalities, formulas, the action language
and its interpreter, computational actions, maximal semantics, tokenisation and the
incremental parser.

Everything here is a value or a function over values; grammar folders arrive already
compiled (:class:`~ds_grammar.engine.compiled.EngineGrammar`, built by
:mod:`ds_grammar.grammar.compile`). Imports ``ttr`` and :mod:`ds_grammar.errors` only:
never ``ds_grammar.grammar``, ``ds_grammar.dialogue``, ``ds_grammar.generation`` or the
CLI.
"""
