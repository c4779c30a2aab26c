"""Grammar folders: the Lark grammar of DyLan's file format (``grammar_files.lark``), the
syntax tree of grammar files (:mod:`~ds_grammar.grammar.syntax`), the loader that reads and
checks a folder (:mod:`~ds_grammar.grammar.loader` and its steps), lint, the compilation of
a loaded grammar to engine values (:mod:`~ds_grammar.grammar.compile`), readers of DyLan
text straight to engine values (:mod:`~ds_grammar.grammar.readers`) and the parser of a
grammar folder (:mod:`~ds_grammar.grammar.folder`).

May import ``ttr``, :mod:`ds_grammar.errors` and :mod:`ds_grammar.engine`; never
``ds_grammar.dialogue``, ``ds_grammar.generation`` or the CLI.
"""
