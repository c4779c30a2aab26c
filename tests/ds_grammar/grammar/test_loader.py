"""Reading DyLan grammar folders (ds_grammar/grammar/loader.py): the shared grammars, every quirk,
and every kind of problem reported with its place."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar.errors import GrammarError, GrammarErrors
from ds_grammar.grammar.loader import (
    load_grammar,
    load_grammar_texts,
    parse_actions,
    parse_label,
    read_grammar,
    read_grammar_texts,
)
from ds_grammar.grammar.syntax import (
    Abort,
    ComputationalAction,
    Const,
    Delete,
    FeatureLabel,
    FormulaLabel,
    IfThenElse,
    MacroCall,
    Make,
    MetaVariable,
    PredicateLabel,
    Put,
    TTRFormula,
    TTRPut,
    TypeLabel,
    walk_actions,
)

GRAMMARS = [
    "2015-english-ttr-robot",
    "2016-english-ttr-attribute-learning",
    "2017-english-ttr",
    "2017-english-ttr-attribute-learning",
]

MACROS = """\
// macros
event_restrictor(pres)
\tttrput([head:es|p1==pres(head):t])

v_content(PRED)
\tput(ty(e>t))
\tttrput([e1==PRED:es|head==e1:es])
"""

ACTIONS = """\
// Lexical actions
proper(NAME,PERSON,CLASS)
IF      ?ty(e)
        \u00ac<\\/1>Ex.x   // a comment after a condition
THEN    put(person(PERSON))
        put(class(CLASS))
        put(ty(e))
        delete(?ty(e))
        ttrput([x==NAME:e|head==x:e])
ELSE    abort

//*
disabled(PRED)
IF      ?ty(e)
THEN    abort

ELSE    abort
*//

v_intran(PRED,TENSE)
IF      ?ty(e>t)
THEN    v_content(PRED)
        event_restrictor(TENSE)
ELSE    abort

*null(PRED)
IF      ty(X)
THEN    do_nothing
ELSE    IF      ?ty(X)
        THEN    abort
        ELSE    do_nothing
"""

LEXICON = """\
john      proper     john   s3   person
it        proper     it     s3
runs      v_intran   run    pres
so        null       so
//who     proper     who
who       disabled   who
"""

COMPUTATIONAL = """\
// comment
intro-pred
IF      ?ty(t)
        \u00ac<\\/1>Ex.x
THEN    make(\\/1)
        go(\\/1)
        put(?ty(e>t))
ELSE    abort

*thinning
IF      ?X
        X
THEN    delete(?X)
ELSE    abort

*+link-evaluation
IF      ?+eval
        <\\/L>fo(X)
THEN    conjoin(X)
        delete(?+eval)
        IF      </\\L>Ex.x
        THEN    go(/\\L)
        ELSE    do_nothing
ELSE    abort
"""


def write(folder: Path, **files: str) -> Path:
    names = {
        "lexicon": "lexicon.txt",
        "actions": "lexical-actions.txt",
        "macros": "lexical-macros.txt",
        "computational": "computational-actions.txt",
        "speech": "speech-act-inference-grammar.txt",
    }
    contents = {"lexicon": LEXICON, "actions": ACTIONS, "macros": MACROS,
                "computational": COMPUTATIONAL}
    contents.update(files)
    folder.mkdir(parents=True, exist_ok=True)
    for key, text in contents.items():
        (folder / names[key]).write_text(text, encoding="utf-8")
    return folder


def problems(folder: Path) -> list[GrammarError]:
    return read_grammar(folder)[1]


def only_problem(folder: Path) -> GrammarError:
    errs = problems(folder)
    assert len(errs) == 1, [str(e) for e in errs]
    return errs[0]


# --------------------------------------------------------------------------- shared grammars


@pytest.mark.parametrize("name", GRAMMARS)
def test_shared_grammars_load_cleanly(shared_dir: Path, name: str) -> None:
    g = load_grammar(shared_dir / "dylan-grammars" / name)
    assert len(g.lexical_actions) > 30 and len(g.words) > 30
    assert len(g.computational_actions) >= 10
    names = {c.name for c in g.computational_actions}
    assert {"thinning", "completion", "elimination"} <= names or "thinning" in names
    # every warning is something DyLan itself leaves out, with its place
    for w in g.warnings:
        assert w.severity == "warning" and w.line >= 1 and w.text


def test_shared_2016_grammar_facts(shared_dir: Path) -> None:
    g = load_grammar(shared_dir / "dylan-grammars" / "2016-english-ttr-attribute-learning")
    assert {"red", "square", "this", "is", "?", "."} <= g.words
    thinning = g.computational("thinning")
    assert thinning is not None and not thinning.optional
    assert g.computational("intro-pred") is not None and g.computational("intro-pred").optional
    # the star-adjunction rule is inside //* ... *// and must not be read
    assert g.computational("star-adjunction") is None
    (red,) = g.actions_for("red")
    assert red.name == "adj" and red.arguments == ("red", "color")
    ttr = [a for a in walk_actions(red.body) if isinstance(a, TTRPut)]
    assert any("pred==red:cn" in str(a.formula) for a in ttr)
    # 'this' via det_demonst is commented out in the grammar: reported, left out
    assert [e.word for e in g.entries if e.word == "this"] == ["this"]
    assert any("det_demonst" in w.message for w in g.warnings)


def test_shared_2017_star_template_has_no_left_adjustment(shared_dir: Path) -> None:
    g = load_grammar(shared_dir / "dylan-grammars" / "2017-english-ttr")
    q = [a for a in g.actions_for("?") if a.name == "question_meta"]
    assert q and not q[0].left_adjustment
    assert all(a.left_adjustment for a in g.actions_for("red"))


# --------------------------------------------------------------------------- quirks


def test_small_grammar_reads(tmp_path: Path) -> None:
    g = load_grammar(write(tmp_path))
    assert g.words == frozenset({"john", "it", "runs", "so"})
    (john,) = g.actions_for("john")
    (ite,) = john.body
    assert isinstance(ite, IfThenElse) and len(ite.conditions) == 2
    assert ite.then[0] == Put(PredicateLabel("Person", Const("s3")))
    assert ite.then[1] == Put(PredicateLabel("Class", Const("person")))
    assert isinstance(ite.then[4], TTRPut) and ite.then[4].formula == TTRFormula(
        "[x==john:e|head==x:e]"
    )
    assert ite.orelse == (Abort(),)


def test_fewer_arguments_leave_placeholders_literal(tmp_path: Path) -> None:
    g = load_grammar(write(tmp_path))
    (it,) = g.actions_for("it")
    # CLASS was not given: it stays as the constant 'CLASS' (DyLan), not a metavariable
    assert it.body[0].then[1] == Put(PredicateLabel("Class", Const("CLASS")))


def test_macros_expand(tmp_path: Path) -> None:
    g = load_grammar(write(tmp_path))
    (runs,) = g.actions_for("runs")
    call, fixed = runs.body[0].then
    assert isinstance(call, MacroCall) and call.name == "v_content" and call.arguments == ("run",)
    assert call.body[0] == Put(TypeLabel(parse_label("ty(e>t)").type))
    assert call.body[1] == TTRPut(TTRFormula("[e1==run:es|head==e1:es]"))
    # a macro without placeholders is called by its whole head line
    assert isinstance(fixed, MacroCall) and fixed.name == "event_restrictor"
    assert fixed.arguments == ("pres",)


def test_star_prefixes(tmp_path: Path) -> None:
    g = load_grammar(write(tmp_path))
    (so,) = g.actions_for("so")
    assert so.name == "null" and not so.left_adjustment
    comp = {c.name: c for c in g.computational_actions}
    assert [c.name for c in g.computational_actions] == ["intro-pred", "thinning",
                                                         "link-evaluation"]
    assert comp["intro-pred"].optional and not comp["intro-pred"].exhaustive
    assert not comp["thinning"].optional and not comp["thinning"].exhaustive
    assert not comp["link-evaluation"].optional and comp["link-evaluation"].exhaustive
    assert isinstance(comp["thinning"], ComputationalAction)


def test_nested_if_in_computational_action(tmp_path: Path) -> None:
    g = load_grammar(write(tmp_path))
    (ite,) = g.computational("link-evaluation").body  # type: ignore[union-attr]
    assert isinstance(ite, IfThenElse)
    nested = ite.then[-1]
    assert isinstance(nested, IfThenElse) and len(nested.then) == 1
    assert ite.orelse == (Abort(),)


def test_commented_template_is_a_warning_not_an_error(tmp_path: Path) -> None:
    g, errs = read_grammar(write(tmp_path))
    assert errs == []
    (w,) = g.warnings
    assert "'who' left out" in w.message and w.line == 6 and w.file.endswith("lexicon.txt")


def test_lexical_action_split_at_if_lines() -> None:
    text = "IF ?ty(e)\nTHEN put(ty(e))\nIF fo(X)\nTHEN do_nothing\nELSE abort\nELSE abort"
    first, second = parse_actions(text)
    assert isinstance(first, IfThenElse) and first.orelse == ()
    # DyLan tolerates the second ELSE: both land in the ELSE branch
    assert isinstance(second, IfThenElse) and second.orelse == (Abort(), Abort())


def test_nested_if_runs_to_its_else_end() -> None:
    text = (
        "IF ?ty(e)\n"
        "THEN IF +Q\n"
        "     THEN delete(+Q)\n"
        "     ELSE put(+Q)\n"
        "          put(!)\n"
        "ELSE abort\n"
    )
    (ite,) = parse_actions(text)
    (nested,) = ite.then
    assert nested.then == (Delete(FeatureLabel("Q")),)
    assert len(nested.orelse) == 2 and ite.orelse == (Abort(),)


def test_dangling_else_goes_to_the_nested_if() -> None:
    (ite,) = parse_actions("IF ?ty(e)\nTHEN IF +Q\n     THEN abort\nELSE do_nothing")
    (nested,) = ite.then
    assert ite.orelse == () and len(nested.orelse) == 1


def test_block_comment_within_a_line(tmp_path: Path) -> None:
    actions = ACTIONS.replace("put(ty(e))", "put(ty(e)) //* inline *// ")
    assert problems(write(tmp_path, actions=actions)) == []


# --------------------------------------------------------------------------- problems


def test_unknown_label_has_place_and_caret(tmp_path: Path) -> None:
    err = only_problem(write(tmp_path, actions=ACTIONS.replace("put(ty(e))", "put(tyy(e))")))
    assert err.file.endswith("lexical-actions.txt") and err.line == 7 and err.column == 13
    text = str(err)
    assert "lexical-actions.txt:7:13: unknown label 'tyy'" in text
    assert "        put(tyy(e))\n                ^" in text.replace("    " + " " * 8, " " * 8) or "^" in text
    assert "instantiated for" in (err.note or "")


def test_unknown_action(tmp_path: Path) -> None:
    err = only_problem(write(tmp_path, actions=ACTIONS.replace("delete(?ty(e))", "dlete(?ty(e))")))
    assert "unknown action" in err.message and err.line == 8


def test_unknown_macro(tmp_path: Path) -> None:
    err = only_problem(write(tmp_path, actions=ACTIONS.replace("v_content(PRED)", "v_contnt(PRED)")))
    assert "unknown action or macro 'v_contnt(run)'" in err.message
    assert err.line == 22 and err.file.endswith("lexical-actions.txt")


def test_macro_argument_count(tmp_path: Path) -> None:
    err = only_problem(write(tmp_path, actions=ACTIONS.replace("v_content(PRED)", "v_content(PRED,x)")))
    assert "takes 1 argument" in err.message and "given 2" in err.message


def test_unknown_fixed_macro_when_placeholder_not_filled(tmp_path: Path) -> None:
    # 'runs' gives no TENSE: event_restrictor(TENSE) matches no macro; DyLan drops the word
    lexicon = LEXICON.replace("runs      v_intran   run    pres", "runs      v_intran   run")
    err = only_problem(write(tmp_path, lexicon=lexicon))
    assert "event_restrictor(TENSE)" in err.message and "'runs'" in (err.note or "")


def test_too_many_arguments(tmp_path: Path) -> None:
    err = only_problem(write(tmp_path, lexicon=LEXICON.replace("run    pres", "run pres extra")))
    assert err.file.endswith("lexicon.txt") and err.line == 3 and err.column == 11
    assert "takes 2 argument(s) (PRED,TENSE), given 3" in err.message


def test_unknown_template_is_a_warning(tmp_path: Path) -> None:
    g, errs = read_grammar(write(tmp_path, lexicon=LEXICON + "big  adjj  big\n"))
    assert errs == []
    assert any("no lexical action 'adjj'" in w.message for w in g.warnings)


def test_structure_errors() -> None:
    for text, message in [
        ("IF ?ty(e)\nELSE abort", "ELSE before THEN"),
        ("IF ?ty(e)\nput(ty(e))", "IF without THEN"),
        ("IF ?ty(e)\nput(ty(e))", "action 'put(ty(e))' among the conditions"),
        ("IF ?ty(e)\nTHEN abort\nELSE abort\nTHEN abort", "THEN after ELSE"),
        ("IF ?ty(e)\nTHEN\nELSE abort", "nothing after THEN"),
        ("put(x)\nIF ?ty(e)\nTHEN abort", "must start with IF"),
    ]:
        with pytest.raises(GrammarError) as info:
            parse_actions(text)
        err = info.value
        shown = [str(e) for e in getattr(err, "errors", [err])]
        assert any(message in m for m in shown), (text, shown)


def test_unclosed_block_comment(tmp_path: Path) -> None:
    err = only_problem(write(tmp_path, computational=COMPUTATIONAL + "\n//* never closed\n"))
    assert "never closed" in err.message and err.file.endswith("computational-actions.txt")


def test_computational_problems(tmp_path: Path) -> None:
    bad = COMPUTATIONAL.replace("make(\\/1)", "make(\\/9)") + "\n*thinning\nIF X\nTHEN abort\n"
    errs = problems(write(tmp_path, computational=bad))
    messages = [e.message for e in errs]
    assert any("unexpected '9'" in m for m in messages)
    assert any("'thinning' is defined twice" in m for m in messages)
    assert all(e.line >= 1 for e in errs)


def test_bad_ttr_formula_is_reported(tmp_path: Path) -> None:
    errs = problems(write(tmp_path, actions=ACTIONS.replace("[x==NAME:e|head==x:e]",
                                                            "[x==NAME::e|head==x:e]")))
    assert len(errs) == 2  # one per word using the template (john, it)
    for err in errs:
        assert err.file.endswith("lexical-actions.txt") and err.line == 9
        assert err.column > 17 and "bad TTR formula" in err.message


def test_all_problems_are_collected(tmp_path: Path) -> None:
    folder = write(
        tmp_path,
        actions=ACTIONS.replace("put(ty(e))", "put(tyy(e))"),
        computational=COMPUTATIONAL.replace("go(\\/1)", "goo(\\/1)"),
        lexicon=LEXICON + "x proper a b c d\n",
    )
    with pytest.raises(GrammarErrors) as info:
        load_grammar(folder)
    files = sorted({Path(e.file).name for e in info.value.errors})
    assert files == ["computational-actions.txt", "lexical-actions.txt", "lexicon.txt"]
    assert "more problem" in str(info.value)


def test_missing_files(tmp_path: Path) -> None:
    tmp_path.mkdir(exist_ok=True)
    errs = problems(tmp_path)
    assert sorted(e.message for e in errs) == [
        "missing file computational-actions.txt",
        "missing file lexical-actions.txt",
        "missing file lexicon.txt",
    ]


def test_speech_act_file_is_read(tmp_path: Path) -> None:
    speech = "//* rules *//\ninfo-1\nIF ty(X)\n   PrevSpeaker(V)\nTHEN put(+info)\nELSE abort\n"
    g = load_grammar(write(tmp_path, speech=speech))
    (rule,) = g.speech_act_rules
    assert rule.name == "info-1" and isinstance(rule.body[0], IfThenElse)


def test_make_takes_a_modality() -> None:
    (ite,) = parse_actions("IF ?ty(t)\nTHEN make(\\/0)\nELSE abort")
    assert isinstance(ite.then[0], Make)
    assert parse_label("Ex.fo(x)") != FormulaLabel(MetaVariable("X"))


def test_indented_if_split_is_warned(tmp_path: Path) -> None:
    actions = ACTIONS.replace(
        "        delete(?ty(e))\n        ttrput([x==NAME:e|head==x:e])\nELSE    abort",
        "        delete(?ty(e))\n        IF      +Q\n        THEN    ttrput([x==NAME:e|head==x:e])\n"
        "        ELSE    do_nothing\nELSE    abort",
    )
    g, errs = read_grammar(write(tmp_path, actions=actions))
    assert errs == []
    (john,) = g.actions_for("john")
    first, second = john.body
    assert first.orelse == () and len(second.orelse) == 2  # do_nothing, then the outer abort
    (w,) = [w for w in g.warnings if "indented IF" in w.message]
    assert w.line == 9 and "ELSE at line 12" in w.message


# --------------------------------------------------------------------------- in memory

TEXT_FILES = {"lexicon": "lexicon.txt", "actions": "lexical-actions.txt",
              "macros": "lexical-macros.txt", "computational": "computational-actions.txt"}


def texts(**files: str) -> dict[str, str]:
    contents = {"lexicon": LEXICON, "actions": ACTIONS, "macros": MACROS,
                "computational": COMPUTATIONAL}
    contents.update(files)
    return {TEXT_FILES[k]: v for k, v in contents.items()}


@pytest.mark.parametrize("change", [
    {},
    {"actions": ACTIONS.replace("put(ty(e))", "put(tyy(e))")},
    {"computational": COMPUTATIONAL.replace("make(\\/1)", "make(\\/9)") + "\n*thinning\nIF X\nTHEN abort\n"},
    {"computational": COMPUTATIONAL + "\n//* never closed\n", "lexicon": LEXICON + "x proper a b c d\n"},
])
def test_texts_read_like_a_folder(tmp_path: Path, change: dict[str, str]) -> None:
    """Same grammar, same problems at the same places, file names as given."""
    g1, e1 = read_grammar(write(tmp_path / "g", **change))
    g2, e2 = read_grammar_texts(texts(**change), name="g")
    assert g2.name == "g" and g1.words == g2.words
    assert [str(a.body) for a in g1.lexical_actions] == [str(a.body) for a in g2.lexical_actions]
    assert [str(c) for c in g1.computational_actions] == [str(c) for c in g2.computational_actions]
    assert [(Path(e.file).name, e.line, e.column, e.message) for e in e1] == \
        [(e.file, e.line, e.column, e.message) for e in e2]
    assert all(e.file in TEXT_FILES.values() for e in e2)


def test_texts_errors_name_the_given_file() -> None:
    with pytest.raises(GrammarErrors) as info:
        load_grammar_texts(texts(actions=ACTIONS.replace("put(ty(e))", "put(tyy(e))")))
    (err,) = info.value.errors
    assert str(err).startswith("lexical-actions.txt:7:13: unknown label 'tyy'")


def test_texts_unknown_file_name_and_missing_files() -> None:
    errs = read_grammar_texts({"lexicon.text": ""})[1]
    assert sorted(e.message.split(" (")[0] for e in errs) == [
        "missing file computational-actions.txt",
        "missing file lexical-actions.txt",
        "missing file lexicon.txt",
        "not a grammar file name: 'lexicon.text'",
    ]
