"""ds_grammar/grammar/tree_check.py: how actions build trees, checked without running them.

Each check on a small grammar that has the problem and on one that does not; the real
grammars have no problem but the one known in DyLan's 2015 grammar (test_lint.py).
"""

from __future__ import annotations

import pytest

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.grammar.loader import load_grammar, load_grammar_texts
from ds_grammar.grammar.tree_check import check_trees

INTRO = """\
intro
IF      ?ty(t)
        \u00ac<\\/0>Ex.x
        \u00ac<\\/1>Ex.x
THEN    make(\\/0)
        go(\\/0)
        put(?ty(e))
        go(/\\0)
        make(\\/1)
        go(\\/1)
        put(?ty(e>t))
ELSE    abort
"""


def problems(actions: str, lexicon: str = "w  t  x", macros: str = "",
             computational: str = INTRO) -> list[str]:
    texts = {"lexicon.txt": lexicon, "lexical-actions.txt": actions,
             "computational-actions.txt": computational}
    if macros:
        texts["lexical-macros.txt"] = macros
    return [f"{p.line}: {p.message}" for p in check_trees(load_grammar_texts(texts))]


def test_a_clean_action_has_no_problem() -> None:
    assert problems("t(X)\nIF ?ty(e>t)\n\u00ac<\\/1>Ex.x\n\u00ac<\\/0>Ex.x\nTHEN make(\\/1)\n"
                    "go(\\/1)\nput(ty(e>(e>t)))\nttrput(R1^R2^(R1 ++ R2))\ngo(/\\1)\n"
                    "make(\\/0)\ngo(\\/0)\nput(?ty(e))\nELSE abort") == []


def test_two_types_on_one_node() -> None:
    assert problems("t(X)\nIF ?ty(e)\nTHEN put(ty(e>t))\nELSE abort") == [
        "3: this node would carry both ?ty(e) and ty(e>t): a node has one DS type"]
    # a requirement replaced by its own type is fine, a deleted one too
    assert problems("t(X)\nIF ?ty(e)\nTHEN put(ty(e))\ndelete(?ty(e))\nELSE abort") == []
    assert problems("t(X)\nIF ?ty(e)\nTHEN delete(?ty(e))\nput(?ty(t))\nELSE abort") == []


def test_the_problem_is_reported_at_the_macro_line_with_its_call() -> None:
    macros = "m(T)\n\tmake(\\/0)\n\tput(?ty(T))\n"
    g = load_grammar_texts({
        "lexicon.txt": "w  t  x", "computational-actions.txt": INTRO,
        "lexical-macros.txt": macros,
        "lexical-actions.txt": "t(X)\nIF ?ty(e>t)\n\u00ac<\\/0>Ex.x\nTHEN m(e)\nELSE abort"})
    (p,) = [p for p in check_trees(g) if "one DS type" in p.message]
    assert p.file == "lexical-macros.txt" and p.line == 3 and p.column == 2
    assert "in macro 'm(e)' called at lexical-actions.txt:4" in (p.note or "")
    assert "for 'w' (lexicon.txt:1)" in (p.note or "")


def test_a_functor_that_does_not_fit() -> None:
    found = problems("t(X)\nIF ?ty(e)\n\u00ac<\\/1>Ex.x\n\u00ac<\\/0>Ex.x\nTHEN make(\\/1)\n"
                     "go(\\/1)\nput(ty(e>(e>t)))\ngo(/\\1)\nmake(\\/0)\ngo(\\/0)\nput(?ty(e))\n"
                     "ELSE abort")
    assert found == ["5: a ty(e>(e>t)) functor under a node of type e: it gives e>t"]


def test_a_node_made_without_a_type() -> None:
    found = problems("t(X)\nIF ?ty(t)\n\u00ac<\\/L>Ex.x\nTHEN make(\\/L)\ngo(\\/L)\nput(+x)\n"
                     "ELSE abort")
    assert found == [("4: the node made here never gets a type or a type requirement "
                      "(ty(..) or ?ty(..))")]


def test_one_fixed_daughter_at_the_end_of_a_word() -> None:
    found = problems("t(X)\nIF ?ty(t)\n\u00ac<\\/0>Ex.x\n\u00ac<\\/1>Ex.x\nTHEN make(\\/1)\n"
                     "go(\\/1)\nput(?ty(e>t))\nELSE abort")
    assert found == [("5: this makes a \\/1 daughter and nothing makes its \\/0 sister: a DS "
                      "node has both fixed daughters or none, and the meaning of such a tree "
                      "cannot be computed")]



def test_one_fixed_daughter_of_a_node_that_was_there() -> None:
    """A node the action did not make, with nothing said about the sister: the tree has one
    fixed daughter unless something made the sister before (the parser could not compute
    its meaning); a condition or a ``go`` that says the sister is there is enough."""
    assert problems("t(X)\nIF ?ty(t)\nTHEN make(\\/1)\ngo(\\/1)\nput(?ty(e>t))\nELSE abort") == [
        ("3: this makes a \\/1 daughter of a node this action did not make, and nothing here "
         "says its \\/0 sister exists: where it does not, the tree's meaning cannot be computed")]
    assert problems("t(X)\nIF ?ty(t)\n<\\/0>Ex.x\nTHEN make(\\/1)\ngo(\\/1)\nput(?ty(e>t))\n"
                    "ELSE abort") == []
    assert problems("t(X)\nIF ?ty(t)\nTHEN go(\\/0)\ngo(/\\0)\nmake(\\/1)\ngo(\\/1)\n"
                    "put(?ty(e>t))\nELSE abort") == []


def test_a_go_that_cannot_succeed() -> None:
    up = problems("t(X)\nIF ?ty(t)\n\u00ac<\\/1>Ex.x\n\u00ac<\\/0>Ex.x\nTHEN make(\\/1)\n"
                  "go(\\/1)\nput(?ty(e>t))\ngo(/\\0)\nELSE abort")
    assert "8: go(/\\0) cannot succeed here: the pointer is on a \\/1 daughter, not a \\/0 one" in up
    down = problems("t(X)\nIF ?ty(t)\n\u00ac<\\/0>Ex.x\nTHEN go(\\/0)\nput(?ty(e))\nELSE abort")
    assert down == ["4: go(\\/0) cannot succeed here: there is no \\/0 daughter (nothing made it)"]


def test_a_function_formula_on_a_basic_type() -> None:
    found = problems("t(X)\nIF ?ty(e)\nTHEN put(ty(e))\ndelete(?ty(e))\nttrput(R^(R ++ [x : e]))\n"
                     "ELSE abort")
    assert found == ["5: a function formula on a node of type e"]


def test_paths_that_abort_are_not_checked() -> None:
    assert problems("t(X)\nIF ?ty(e)\nTHEN abort\nELSE put(ty(t))") == []


def test_a_lost_pointer_stops_the_checks() -> None:
    assert problems("t(X)\nIF ?ty(t)\n<Z>+Q\nTHEN go(Z)\nput(ty(e))\nELSE abort") == []


def test_computational_actions_are_checked() -> None:
    bad = INTRO.replace("put(?ty(e>t))", "put(?ty(e))\n        put(ty(t))")
    assert "12: this node would carry both ?ty(e) and ty(t): a node has one DS type" in \
        problems("t(X)\nIF ?ty(e)\nTHEN put(ty(e))\nELSE abort", computational=bad)


def test_english_grammar_has_no_problem() -> None:
    assert [str(p) for p in check_trees(load_grammar(DEFAULT_GRAMMAR))] == []


@pytest.mark.parametrize("name", ["2016-english-ttr-attribute-learning", "2017-english-ttr",
                                  "2017-english-ttr-attribute-learning"])
def test_dylan_grammars_have_no_problem(shared_dir, name: str) -> None:  # type: ignore[no-untyped-def]
    grammar = load_grammar(shared_dir / "dylan-grammars" / name)
    assert [str(p) for p in check_trees(grammar)] == []
