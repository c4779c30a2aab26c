"""Dialogues of our own, each exercising one mechanism of DyLan's dialogue parser, with the
turn outcomes Java DyLan gives (run at the golden files' commit, ac70d021e5dc, on the 2017
grammar, one context per dialogue as the golden harness does): success, and the maximal
semantics after the turn up to relabelling. A case names the DyLan source it follows."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.dialogue.golden import compare_dialogue

CASES = {
    'own-1': (
        "a fragment answer after a wh-question continues the question's clause (late *-adjunction), because DyLan orders an edge whose actions apply trp after others (a CompletionEdge) after every other edge",
        [
            ('sys', 'that is a blue object', True,
             '[x7 : e|e7==eq : es|x2==that : e|p12==blue(x7) : t|p13==color(p12) : t|head==e7 : es|p9==pres(e7) : t|p11==subj(e7, x2) : t|p10==obj(e7, x7) : t]'),
            ('usr', 'yes .', False,
             '[x7 : e|e7==eq : es|x2==that : e|p12==blue(x7) : t|p13==color(p12) : t|head==e7 : es|p9==pres(e7) : t|p11==subj(e7, x2) : t|p10==obj(e7, x7) : t]'),
            ('sys', 'and what shape ?', True,
             '[e24 : es|x14 : e|head==e24 : es|pred1==shape(x14) : cn|p29==attr(pred1) : t|p33==question(x14) : t]'),
            ('usr', 'circle', True,
             '[e28 : es|x18==circle : e|head==e28 : es|pred1==shape(x18) : cn|p29==attr(pred1) : t|p37==shape(x18) : t]'),
        ]),
    'own-2': (
        "</\\C> reads the tree DyLan's context walk reaches (the tree before the clause's trp, or the last complete one), here the answer 'green .'",
        [
            ('usr', 'what color ?', True,
             '[e14 : es|x5 : e|head==e14 : es|pred1==color(x5) : cn|p11==attr(pred1) : t|p15==question(x5) : t]'),
            ('sys', 'green .', True,
             '[e23 : es|x11==green : e|head==e23 : es|pred1==color(x11) : cn|p11==attr(pred1) : t|p24==color(x11) : t]'),
            ('usr', 'yes .', True,
             '[e27 : es|x11==green : e|head==e27 : es|pred1==color(x11) : cn|p11==attr(pred1) : t|p24==color(x11) : t]'),
            ('sys', 'and the shape ?', True,
             '[e37 : es|x14 : e|head==e37 : es|p32==question(x14) : t|p29==def(x14) : t|pred2==shape(x14) : cn|p30==attr(pred2) : t]'),
            ('usr', 'this shape is triangle .', True,
             '[x21==triangle : e|e45==eq : es|x17 : e|p44==shape(x21) : t|head==e45 : es|p38==def(x17) : t|p37==here(x17) : t|pred3==shape(x17) : cn|p40==attr(pred3) : t|p41==pres(e45) : t|p43==subj(e45, x17) : t|p42==obj(e45, x21) : t]'),
            ('sys', 'okay', True,
             '[x21==triangle : e|e45==eq : es|x17 : e|p44==shape(x21) : t|head==e45 : es|p38==def(x17) : t|p37==here(x17) : t|pred3==shape(x17) : cn|p40==attr(pred3) : t|p41==pres(e45) : t|p43==subj(e45, x17) : t|p42==obj(e45, x21) : t]'),
        ]),
    'own-3': (
        'a tree with two unfixed nodes is reported as ( unmerged || merged ) (Tree.mergeUnfixed merges every unfixed node)',
        [
            ('sys', 'red', True,
             '[e6 : es|x4 : e|head==e6 : es|p8==red(x4) : t|p9==color(p8) : t]'),
            ('usr', 'what is it ?', False,
             '([e25 : es|x9==this : e|x6 : e|e26 : es|x3==red : e|head==e26 : es|p7==color(x3) : t|p30==subj(e25, x9) : t|p31==subj(e26, x6) : t] || [e28 : es|x3==red : e|x9==this : e|e27 : es|x6 : e|head==e28 : es|p7==color(x3) : t|p33==subj(e28, x3) : t|p32==subj(e27, x9) : t])'),
            ('sys', 'red square ?', False,
             '([e25 : es|x9==this : e|x6 : e|e26 : es|x3==red : e|head==e26 : es|p7==color(x3) : t|p30==subj(e25, x9) : t|p31==subj(e26, x6) : t] || [e28 : es|x3==red : e|x9==this : e|e27 : es|x6 : e|head==e28 : es|p7==color(x3) : t|p33==subj(e28, x3) : t|p32==subj(e27, x9) : t])'),
        ]),
    'own-4': (
        "Ex.tn(x) holds at a locally fixed address below an unfixed node; '?' after a copula question reads the complete context clause",
        [
            ('usr', 'the shape is circle .', True,
             '[x5==circle : e|e7==eq : es|x2 : e|p8==shape(x5) : t|head==e7 : es|p3==def(x2) : t|pred1==shape(x2) : cn|p4==attr(pred1) : t|p5==pres(e7) : t|p7==subj(e7, x2) : t|p6==obj(e7, x5) : t]'),
            ('sys', 'circle', True,
             '[e10 : es|x6==circle : e|head==e10 : es|p9==shape(x6) : t|p12==subj(e10, x6) : t]'),
            ('usr', 'yes . color is ?', False,
             '[x7==circle : e|e20==eq : es|x12 : e|p11==shape(x7) : t|head==e20 : es|p31==question(e20) : t|pred3==color(x12) : cn|p22==attr(pred3) : t|p26==pres(e20) : t|p28==subj(e20, x12) : t|p27==obj(e20, x7) : t]'),
            ('sys', 'black', True,
             '[e25 : es|x20 : e|head==e25 : es|p38==black(x20) : t|p39==color(p38) : t]'),
        ]),
    'own-r1': (
        "a repair marker: the word after 'sorry' replaces the last repairable word ('blue' for 'red'; InteractiveContextParser.parseWord forcedRepair, backtrackAndParse)",
        [
            ('sys', 'this is a red sorry blue square', True,
             '[x7 : e|e7==eq : es|x2==this : e|p14==blue(x7) : t|p15==color(p14) : t|pred1==square(x7) : cn|p17==shape(pred1) : t|head==e7 : es|p9==pres(e7) : t|p11==subj(e7, x2) : t|p10==obj(e7, x7) : t]'),
            ('usr', 'yes .', False,
             '[x7 : e|e7==eq : es|x2==this : e|p14==blue(x7) : t|p15==color(p14) : t|pred1==square(x7) : cn|p17==shape(pred1) : t|head==e7 : es|p9==pres(e7) : t|p11==subj(e7, x2) : t|p10==obj(e7, x7) : t]'),
        ]),
    'own-r2': (
        "a disfluency switches repair processing on: a word that then fails is read as a local repair ('blue' replaces 'red' after 'uh')",
        [
            ('usr', 'it is red uh blue', True,
             '[x10 : e|e5==eq : es|x1==this : e|p15==blue(x10) : t|p16==color(p15) : t|head==e5 : es|p3==pres(e5) : t|p5==subj(e5, x1) : t|p4==obj(e5, x10) : t]'),
            ('sys', 'ok .', False,
             '[x11==blue : e|e5==eq : es|x1==this : e|p17==color(x11) : t|head==e5 : es|p3==pres(e5) : t|p5==subj(e5, x1) : t|p4==obj(e5, x11) : t]'),
        ]),
    'own-r3': (
        "after 'um' a word that fails ('a' after 'a red') repairs the words before it back to the last repairable edge",
        [
            ('usr', 'what is this ?', True,
             '[x6 : e|e11==eq : es|x16==this : e|p30==question(x6) : t|head==e11 : es|p11==pres(e11) : t|p13==subj(e11, x16) : t|p12==obj(e11, x6) : t]'),
            ('sys', 'a red um a green circle .', True,
             '[x23 : e|e11==eq : es|x16==this : e|p39==green(x23) : t|p40==color(p39) : t|pred1==circle(x23) : cn|p41==shape(pred1) : t|head==e11 : es|p11==pres(e11) : t|p13==subj(e11, x16) : t|p12==obj(e11, x23) : t]'),
        ]),
    'own-r4': (
        "a restarter ('yeah' while repair processing is on) makes the next word restart at its own earlier occurrence (InteractiveContextParser.restart)",
        [
            ('usr', 'the red uh yeah the blue square', True,
             '[e11 : es|x3 : e|head==e11 : es|p6==def(x3) : t|pred1==square(x3) : cn|p9==shape(pred1) : t|p7==blue(x3) : t|p8==color(p7) : t]'),
        ]),
    'own-r5': (
        "'sorry' after an answer: the repair walk goes back over the non-repairing '.' into the clause the fragment answer continued, to the first edge the new word can replace",
        [
            ('usr', 'what color is this ?', True,
             '[x5 : e|e13==eq : es|x16==this : e|p33==question(x5) : t|pred1==color(x5) : cn|p11==attr(pred1) : t|head==e13 : es|p14==pres(e13) : t|p16==subj(e13, x16) : t|p15==obj(e13, x5) : t]'),
            ('sys', 'red .', True,
             '[x24==red : e|e13==eq : es|x16==this : e|p42==color(x24) : t|pred1==color(x24) : cn|p11==attr(pred1) : t|head==e13 : es|p14==pres(e13) : t|p16==subj(e13, x16) : t|p15==obj(e13, x24) : t]'),
            ('usr', 'sorry what shape is it ?', True,
             '[x26 : e|e22==eq : es|x34==this : e|p61==question(x26) : t|pred2==shape(x26) : cn|p46==attr(pred2) : t|head==e22 : es|p49==pres(e22) : t|p51==subj(e22, x34) : t|p50==obj(e22, x26) : t]'),
        ]),
    'own-r6': (
        "repair processing stays on after a word that fails as a repair; an entry of a non-repairing type ('ok': accept) repairs nothing",
        [
            ('sys', 'oh ok what is it ?', False,
             '[x6 : e|e12==eq : es|x13==this : e|p23==question(x6) : t|head==e12 : es|p11==pres(e12) : t|p13==subj(e12, x13) : t|p12==obj(e12, x6) : t]'),
        ]),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_turns_agree_with_dylan(name: str, shared_dir: Path) -> None:
    mechanism, turns = CASES[name]
    rec = {"id": name, "participants": ["usr", "sys"],
           "turns": [{"speaker": s, "tokens": t.split(), "ok": ok, "semantics": sem}
                     for s, t, ok, sem in turns], "words": []}
    got = compare_dialogue(rec, shared_dir / "dylan-grammars" / "2017-english-ttr")
    bad = [(g["turn"], g["ours"]) for g in got if not g["agree"]]
    assert not bad, (mechanism, bad)


# DyLan's edge count after each word of a dialogue of our own (WordLevelContextDAG's
# idPoolEdges, printed by Java DyLan at the golden files' commit). "is" in "what is the
# color ?" cannot be parsed: DyLan's search goes back over every parse of "the shape is
# called circle . red circle what", the clause grounded by "." (and the words after it),
# and stops at its root, after "yeah": it makes 45 edges (every one, equal trees too) and
# none before that root.
BARRIER_TURNS = [
    ("usr", "this color is called red . you got that ?"),
    ("sys", "yeah"),
    ("usr", "the shape is called circle . red circle"),
    ("sys", "what is the color ?"),
    ("usr", "red ."),
]
BARRIER_EDGES = [4, 5, 6, 7, 9, 10, 12, 13, 15, 16, 18, 20, 21, 22, 24, 25, 26, 30, 31, 35, 80, 81, 82, 88, 88, 88]


def test_search_stops_at_the_grounded_clause_root(shared_dir: Path) -> None:
    ctx = DialogueContext.new(shared_dir / "dylan-grammars" / "2017-english-ttr",
                              ("usr", "sys"), release_turns=False, order="dylan")
    made = []
    for speaker, text in BARRIER_TURNS:
        ctx = ctx.turn(speaker, text.split())
        made += [s.edges_made for s in ctx.turns[-1].states]
    assert made == BARRIER_EDGES
