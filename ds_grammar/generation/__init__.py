"""Generation: a search of the lexicon for words that reach a goal record type, from a
parse state or in a dialogue context.

May import ``ttr``, :mod:`ds_grammar.errors`, :mod:`ds_grammar.engine`,
:mod:`ds_grammar.grammar` and :mod:`ds_grammar.dialogue`; never the CLI.
"""
