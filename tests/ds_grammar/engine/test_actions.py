"""The action language and its interpreter: every atomic action, IF/THEN/ELSE, bindings."""

from __future__ import annotations

import pytest

from ds_grammar.engine import actions as A
from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import ActionSyntaxError, Env
from ds_grammar.engine.interpreter import execute
from ds_grammar.grammar.readers import read_action, read_effect, read_label
from ds_grammar.engine.tree import Tree
from ttr.parse import parse as parse_formula

ENV = Env()


def run(lines: str, tree: Tree) -> Tree | None:
    return execute(read_action(lines.strip().splitlines()), tree, ENV)


def axiom() -> Tree:
    return Tree.axiom(read_label("?ty(t)"))


@pytest.mark.parametrize(
    "text, cls",
    [
        ("make(\\/0)", A.Make), ("go(/\\1)", A.Go), ("go(Z)", A.Go), ("put(?ty(e))", A.Put),
        ("delete(+Q)", A.Delete), ("ttrput([x:e|head==x:e])", A.TTRPut), ("abort", A.Abort),
        ("do_nothing", A.DoNothing), ("beta-reduce", A.BetaReduce), ("conjoin(X)", A.Conjoin),
        ("merge(<\\/*>)", A.Merge), ("merge(Y)", A.Merge), ("addaxiom", A.AddAxiom),
        ("unreduce", A.Unreduce), ("ground", A.NoOp),
    ],
)
def test_every_atomic_action_parses(text: str, cls: type) -> None:
    assert isinstance(read_effect(text), cls)


@pytest.mark.parametrize("text", ["pot(ty(e))", "make(/\\0)", "make(\\/0\\/1)", "put(ty()"])
def test_bad_actions_raise(text: str) -> None:
    with pytest.raises(ActionSyntaxError):
        read_effect(text)


def test_make_go_put_delete() -> None:
    t = run("IF ?ty(t)\nTHEN make(\\/0)\ngo(\\/0)\nput(?ty(e))\nput(+Q)\ndelete(+Q)\nELSE abort", axiom())
    assert t is not None and t.pointer == "00"
    assert t.pointed.labels == frozenset({read_label("?ty(e)")})


def test_else_branch_and_abort() -> None:
    assert run("IF ty(e)\nTHEN do_nothing\nELSE abort", axiom()) is None
    t = run("IF ty(e)\nTHEN abort\nELSE put(+Q)", axiom())
    assert t is not None and L.Feature("+Q") in t.pointed


def test_an_empty_branch_fails_as_in_dylan() -> None:
    # DyLan's IfThenElse.exec returns the last effect's result, null when the branch taken
    # has no effects: an IF with no ELSE whose condition fails aborts, even inside a THEN.
    assert run("IF ty(e)\nTHEN put(+Q)", axiom()) is None
    t = run("IF ?ty(t)\nTHEN IF ty(e)\nTHEN put(+Q)\nELSE put(+R)", axiom())
    assert t is not None and L.Feature("+R") in t.pointed
    body = "IF ?ty(t)\nTHEN put(+A)\nIF ty(e)\nTHEN put(+B)"
    assert run(body, axiom()) is None
    t = run("IF ?ty(t)\nTHEN put(+A)", axiom())
    assert t is not None and L.Feature("+A") in t.pointed


def test_go_to_missing_node_aborts() -> None:
    assert run("IF ?ty(t)\nTHEN go(\\/0)\nELSE abort", axiom()) is None


def test_metavariable_bound_by_condition_is_used_by_effects() -> None:
    t = axiom().put(L.Ty("t"))
    t2 = run("IF ?X\nX\nTHEN delete(?X)\nELSE abort", t)  # thinning
    assert t2 is not None and read_label("?ty(t)") not in t2.pointed


def test_type_metavariables_match_structure() -> None:
    t = axiom().make("1").go_to("01").put(read_label("ty(e>(e>t))")).go_to("0")
    t2 = run("IF <\\/1>ty(e>X)\nTHEN put(ty(X))\nELSE abort", t)
    assert t2 is not None and read_label("ty(e>t)") in t2.pointed


def test_backtracking_tries_the_next_binding_when_effects_abort() -> None:
    t = axiom().make("0").make("1")
    t = t.go_to("00").put(L.Feature("+Q")).go_to("01").put(L.Feature("+Q")).put(L.Ty("e")).go_to("0")
    # <Y>+Q first binds Y to 00; ty(e) fails there, so the next binding (01) is tried.
    t2 = run("IF <Y>+Q\n<Y>ty(e)\nTHEN go(Y)\nput(+done)\nELSE abort", t)
    assert t2 is not None and t2.pointer == "01"


def test_negation_and_modal_conditions() -> None:
    t = axiom().make("0").go_to("00").put(L.Ty("e")).go_to("0")
    assert run("IF ¬<\\/0>Ex.x\nTHEN do_nothing\nELSE abort", t) is None
    assert run("IF ¬<\\/1>Ex.x\nTHEN do_nothing\nELSE abort", t) is not None


def test_exists_x_needs_a_label_on_the_node() -> None:
    # DyLan's ExistentialLabel matches a label of the node: a daughter just made, with no
    # label yet, is not "some node" for <\/0>Ex.x
    t = axiom().make("0")
    assert run("IF ¬<\\/0>Ex.x\nTHEN do_nothing\nELSE abort", t) is not None
    assert run("IF <\\/0>Ex.x\nTHEN do_nothing\nELSE abort", t) is None


def test_exists_tn_holds_at_a_locally_fixed_address() -> None:
    # DyLan: Ex.tn(x) checks Node.isLocallyFixed, so a node below an unfixed one has it
    t = axiom().make("*").go_to("0*").put(L.Ty("e")).make("0").go_to("0*0").put(L.Ty("e"))
    assert run("IF Ex.tn(x)\nTHEN do_nothing\nELSE abort", t) is not None
    assert run("IF Ex.tn(x)\nTHEN do_nothing\nELSE abort", t.go_to("0*")) is None


def test_nested_if_then_else() -> None:
    t = run("IF ?ty(t)\nTHEN IF +Q\nTHEN abort\nELSE put(+R)\nELSE abort", axiom())
    assert t is not None and L.Feature("+R") in t.pointed


def test_sequence_of_top_level_ifs_all_must_succeed() -> None:
    body = "IF ?ty(t)\nTHEN put(+A)\nELSE abort\nIF +A\nTHEN put(+B)\nELSE abort"
    t = run(body, axiom())
    assert t is not None and L.Feature("+B") in t.pointed
    assert run("IF ?ty(t)\nTHEN put(+A)\nELSE abort\nIF +C\nTHEN put(+B)\nELSE abort", axiom()) is None


def test_ttrput_freshens_labels_so_words_never_collide() -> None:
    t = axiom().make("0").make("1")
    t = run("IF ?ty(t)\nTHEN go(\\/0)\nttrput([x:e|head==x:e])\ngo(/\\0)\ngo(\\/1)\nttrput([x:e|p==red(x):t])\nELSE abort", t)
    assert t is not None
    f0 = next(x.formula for x in t.get("00") if isinstance(x, L.Fo))
    f1 = next(x.formula for x in t.get("01") if isinstance(x, L.Fo))
    assert set(f0.labels) - {"head"} and not (set(f0.labels) - {"head"}) & set(f1.labels)


def test_ttrput_instantiates_bound_metavariables() -> None:
    env = Env(speaker="sys")
    act = read_action(["IF Speaker(X)", "THEN ttrput([x==X:e|head==x:e])", "ELSE abort"])
    t = execute(act, axiom(), env)
    assert t is not None
    assert "x1==sys" in str(next(x for x in t.root if isinstance(x, L.Fo)))


def test_ttrput_instantiates_a_bound_metavariable_as_a_predicate_name() -> None:
    """A value read off a label (``tense(V)``) names the predicate of a ptype field, as
    DyLan instantiates a ``MetaPredicate``; unbound names and other predicates stay."""
    t = axiom().put(read_label("tense(past)"))
    act = read_action(["IF tense(V)",
                       "THEN ttrput([e1:es|p==V(e1):t|q==W(e1):t|r==like(e1):t|head==e1:es])",
                       "ELSE abort"])
    out = execute(act, t, ENV)
    assert out is not None
    fo = next(x.formula for x in out.root if isinstance(x, L.Fo))
    preds = sorted(f.type.pred for f in fo.fields if hasattr(f.type, "pred"))
    assert preds == ["W", "like", "past"]


def test_beta_reduce() -> None:
    t = axiom().make("0").make("1")
    t = t.go_to("00").put(L.Ty("e")).put(L.Fo(parse_formula("[x==john:e|head==x:e]")))
    t = t.go_to("01").put(read_label("ty(e>t)"))
    t = t.put(L.Fo(parse_formula("R^(R ++ [e==run:es|head==e:es|p==subj(e, R.head):t])"))).go_to("0")
    t2 = run("IF ?ty(X)\nTHEN beta-reduce\nELSE abort", t)
    assert t2 is not None and L.Ty("t") in t2.root
    fo = next(x.formula for x in t2.root if isinstance(x, L.Fo))
    assert str(fo) == "[x==john : e|e==run : es|head==e : es|p==subj(e, x) : t]"


def test_conjoin_identifies_heads() -> None:
    t = axiom().put(L.Fo(parse_formula("[x==john:e|head==x:e]")))
    t = t.make("L").go_to("0L").put(L.Fo(parse_formula("[head:e|p==tall(head):t]"))).go_to("0")
    t2 = run("IF <\\/L>fo(X)\nTHEN conjoin(X)\nELSE abort", t)
    fo = next(x.formula for x in t2.root if isinstance(x, L.Fo))  # type: ignore[union-attr]
    assert str(fo) == "[x==john : e|head==x : e|p==tall(x) : t]"


def test_merge_unfixed_node() -> None:
    t = axiom().make("*").go_to("0*").put(L.Ty("e")).put(read_label("?Ex.tn(x)")).go_to("0")
    t = t.make("0").go_to("00").put(read_label("?ty(e)"))
    t2 = run("IF </\\0\\/*>ty(e)\nTHEN merge(</\\0\\/*>)\nELSE abort", t)
    assert t2 is not None and "0*" not in t2 and L.Ty("e") in t2.get("00")


def test_unreduce_turns_types_above_into_requirements() -> None:
    t = axiom().put(L.Ty("t")).make("0").go_to("00").put(L.Ty("e"))
    t2 = run("IF Ex.x\nTHEN unreduce\nELSE abort", t)
    assert t2 is not None and read_label("?ty(t)") in t2.root and L.Ty("t") not in t2.root


def test_context_predicates() -> None:
    act = read_action(["IF Speaker(X)", "PrevSpeaker(Y)", "X=Y", "THEN do_nothing", "ELSE abort"])
    assert execute(act, axiom(), Env(speaker="a", prev_speaker="a")) is not None
    assert execute(act, axiom(), Env(speaker="a", prev_speaker="b")) is None
    assert execute(act, axiom(), Env(speaker="a", prev_speaker=None)) is None


def test_complete_label() -> None:
    t = Tree.axiom().put(L.Ty("t"))
    assert run("IF complete\nTHEN do_nothing\nELSE abort", t) is not None
    assert run("IF complete\nTHEN do_nothing\nELSE abort", axiom()) is None
