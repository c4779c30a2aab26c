"""Dialogue on top of the engine: the speech-act rules of a grammar folder run on parse
trees (:mod:`~ds_grammar.dialogue.speech_acts`) and the shared dialogue context of turns,
speakers and what has been agreed (:mod:`~ds_grammar.dialogue.context`).

May import ``ttr``, :mod:`ds_grammar.errors`, :mod:`ds_grammar.engine` and
:mod:`ds_grammar.grammar` (to read the speech-act rules and the grammar of a folder);
never ``ds_grammar.generation`` or the CLI.
"""
