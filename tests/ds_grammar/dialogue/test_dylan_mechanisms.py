"""Dialogues of our own, each exercising one mechanism of DyLan's dialogue parser, with the
turn outcomes Java DyLan gives (run at the golden files' commit, ac70d021e5dc, on the 2017
grammar, one context per dialogue as the golden harness does): success, and the maximal
semantics after the turn up to relabelling. A case names the DyLan source it follows."""

from __future__ import annotations

from pathlib import Path

import pytest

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
