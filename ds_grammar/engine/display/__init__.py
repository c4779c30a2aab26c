"""Seeing DS trees: what a node shows (:mod:`~ds_grammar.engine.display.decorations`), an
indented text tree (:mod:`~ds_grammar.engine.display.text`), the positions of a drawn tree
(:mod:`~ds_grammar.engine.display.layout`), SVG pictures drawn as DS papers draw trees
(:mod:`~ds_grammar.engine.display.svg`) and Jupyter's displays of trees and parse states
(:mod:`~ds_grammar.engine.display.jupyter`).

Pure Python: no system binary, no third-party drawing library. Imports
:mod:`ds_grammar.engine.tree`, :mod:`ds_grammar.engine.labels` and ``ttr`` only; the parser
imports it (for the displays of parse states), never the other way round.
"""
