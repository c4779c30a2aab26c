"""Generation: a search of the lexicon for words that reach a goal record type, from a
parse state or in a dialogue context, worded as the grammar folder's example utterances
prefer.

:mod:`~ds_grammar.generation.generator` (the entry points: ``generate``, ``Generator``),
:mod:`~ds_grammar.generation.search` (the A* and greedy searches),
:mod:`~ds_grammar.generation.vocabulary` and :mod:`~ds_grammar.generation.reading` (what
each word can say, read off the syntax trees of its actions),
:mod:`~ds_grammar.generation.shapes` (field shapes and the admissible estimate),
:mod:`~ds_grammar.generation.wording` (the preferences: a class n-gram model of example
utterances) and :mod:`~ds_grammar.generation.results`. No module names a template, word
or feature of a particular grammar.

May import ``ttr``, :mod:`ds_grammar.errors`, :mod:`ds_grammar.engine`,
:mod:`ds_grammar.grammar` and :mod:`ds_grammar.dialogue`; never the CLI.
"""
