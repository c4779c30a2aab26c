"""The ``dsttr`` sub-commands of the DS layer, one module each with ``register(subparsers)``:
``lint`` (:mod:`~ds_grammar.cli.lint_cli`), ``parse`` (:mod:`~ds_grammar.cli.parse_cli`),
``dialogue`` and ``generate`` (:mod:`~ds_grammar.cli.dialogue_cli`).

The top layer of ``ds_grammar``: may import every other part of it (lazily, inside the
command functions, so that ``dsttr --help`` stays fast); nothing in ``ds_grammar`` imports
it. No logic lives here: parse the arguments, call the library, print.
"""
