"""``make demo``: a tour of dsttr on the built-in data.

1. The TTR algebra on the paper's own record types (Fig. 1 and Fig. 2).
2. Dynamic Syntax: our English grammar parses a tutor's turn word by word; the record type
   after each word.
3. Grounding: render a small set of handmade-looking objects, extract the paper's features,
   train the colour and shape classifiers and judge held-out objects as TTR ptypes.
4. The tutoring study: learner and simulated tutor talking through DS-TTR in the 2x2x2
   conditions, then a small study (2 folds per condition) with its ANOVA and Fig. 6 in
   ``demo-output/`` (the paper-size study is ``make study``).

Run with ``--quick`` for a smaller grounding run.
"""

from __future__ import annotations

import argparse
import sys
import time

from ttr import is_subtype, join, meet, merge, parse
from ttr.antiunify import most_specific_common_supertype
from ttr.decompose import atomic_types
from ttr.latex import to_latex
from ttr.pretty import to_pretty


def banner(title: str) -> None:
    print()
    print(title)
    print("=" * len(title))


def ttr_tour() -> None:
    banner("1. TTR: record types, subtyping, meet, merge, join")
    red_square = parse("[x==o1 : e|p2==red(x) : t|p3==square(x) : t]")
    red_thing = parse("[x : e|p2==red(x) : t]")
    square_thing = parse("[x : e|p3==square(x) : t]")
    print("the scene (paper, Fig. 1):")
    print(to_pretty(red_square))
    print("LaTeX:", to_latex(red_square))
    print(f"{red_square}  <=  {red_thing} ?", is_subtype(red_square, red_thing))
    print(f"{red_thing}  <=  {red_square} ?", is_subtype(red_thing, red_square))
    print("every record type <= [] ?", is_subtype(red_thing, parse("[]")))
    print("meet(red thing, square thing) =", meet(red_thing, square_thing))
    print("merge(red thing, [x==o2 : e])   =", merge(red_thing, parse("[x==o2 : e]")))
    print("meet with a clashing manifest   =", meet(red_square, parse("[x==o2 : e]")))
    print("join(red square, [x : e|p3==square(x) : t]) =", join(red_square, square_thing))
    relabelled = parse("[y==o1 : e|q==square(y) : t]")
    print(f"{red_square} <= {relabelled} up to relabelling ?",
          is_subtype(red_square, relabelled, relabel=True))
    other = parse("[z==o1 : e|q1==square(z) : t|q2==blue(z) : t]")
    print("most specific common supertype of the red and the blue square:",
          most_specific_common_supertype(red_square, other))
    print("atomic judgements a learner trains on:",
          ", ".join(str(a) for a in atomic_types(red_square)))


def ds_tour() -> None:
    banner("2. Dynamic Syntax: word-by-word parsing with our English grammar")
    from ds_grammar import DEFAULT_GRAMMAR, Parser
    from ds_grammar.engine.tokenize import tokenize

    parser = Parser(DEFAULT_GRAMMAR)
    for sentence in ["this is a red square", "what colour is this ?"]:
        print(f"\n  {sentence!r}")
        state = parser.start()
        for word in tokenize(sentence):
            state = state.advance(word)
            print(f"    {word:>8}  {state.semantics()}")


def dialogue_tour() -> None:
    banner("2b. Dialogue: a shared context across turns, speech acts, generation")
    from ds_grammar.dialogue.context import DialogueContext
    from ds_grammar.generation.generator import generate

    ctx = DialogueContext.new(participants=("T", "L"))
    for speaker, text in [("T", "what is this ?"), ("L", "a square ."),
                          ("T", "no , it is a circle ."), ("L", "ok .")]:
        ctx = ctx.turn(speaker, text)
        print(f"  {speaker}: {text:24} acts {[str(a) for a in ctx.turns[-1].acts]}")
    print("  agreed so far:", ctx.agreed())
    question = DialogueContext.new(participants=("T", "L")).turn("T", "what colour is this ?")
    goal = question.turn("L", "red .").agreed()
    reply = generate(goal, question, speaker="L")
    print(f"  the learner generates its answer to 'what colour is this ?' from the goal:"
          f" {reply.text!r}")


def grounding_tour(quick: bool) -> None:
    banner("3. Grounding: features, classifiers, judgements, question answering")
    from grounding import ClassifierJudge, ClassifierSet, FeatureExtractor
    from grounding.dataset import builtin_dataset, split
    from grounding.evaluate import group_accuracy, train_supervised
    from ds_grammar import DEFAULT_GRAMMAR, Parser
    from tutoring.grounded import answer_question, learning_instance, scene

    n = 180 if quick else 600
    start = time.perf_counter()
    data = builtin_dataset(n=n, seed=0)
    features = FeatureExtractor().features(data.paths)
    print(f"  {n} rendered images -> {features.shape[1]}-d features"
          f" ({time.perf_counter() - start:.1f} s; cached for the next run)")
    train, test = split(len(data), n * 5 // 6, seed=0)
    classifiers = ClassifierSet()
    train_supervised(classifiers, features, data.labels, data.groups, train)
    accuracy = group_accuracy(classifiers, features, data.labels, data.groups, test)
    print(f"  fully supervised on {len(train)}, tested on {len(test)}: "
          + ", ".join(f"{g} accuracy {a:.2f}" for g, a in accuracy.items()))

    parser = Parser(DEFAULT_GRAMMAR)
    for obj in test[:2]:
        print(f"\n  held-out image {data.files[obj]} (truly {' '.join(data.labels[obj])}):")
        judge = ClassifierJudge(classifiers, {"o1": features[obj]})
        print("   ", "  ".join(f"{c}(o1)={judge.degree(c, ('o1',)):.2f}"
                              for c in sorted(classifiers.concepts)))
        seen = scene(classifiers, {"o1": features[obj]}, threshold=0.5)
        print("    scene record type:", seen)
        for question in ["what colour is this ?", "what shape is this ?", "is this red ?"]:
            reply = answer_question(parser.parse(question).final, seen, focus="o1")
            said = ", ".join(reply.values) if reply.kind == "wh" else str(reply.holds)
            print(f"    {question!r:26} -> {said}   (by unification with the scene)")
        colour, shape = data.labels[obj]
        truth = f"this is {'an' if colour[0] in 'aeiou' else 'a'} {colour} {shape} ."
        taught = learning_instance(parser.parse(truth).final, focus="o1")
        print(f"    the tutor says {truth!r}: the learner trains on "
              + ", ".join(f"{j.concept}({j.obj})" for j in taught.judgements))


def study_tour(out: str) -> None:
    banner("4. The tutoring study: dialogues through DS-TTR, costs, the 2x2x2 design")
    import numpy as np

    from tutoring.cli import main as dsttr
    from tutoring.conditions import CONDITIONS
    from tutoring.dialogue import tutoring_dialogue
    from tutoring.experiment import load_study_data
    from tutoring.learner import Learner
    from tutoring.tutor import Tutor

    data = load_study_data()
    obj = 7
    colour, shape = data.labels[obj]
    truth = {"color": colour, "shape": shape}
    print(f"one object ({colour} {shape}); a learner trained on 30 other images, each condition:")
    for condition in CONDITIONS:
        learner = Learner(condition)
        for i in range(40, 70):
            c, s = data.labels[i]
            tutoring_dialogue(learner, Tutor(), data.X[i], {"color": c, "shape": s},
                              rng=np.random.default_rng(i))
        record = tutoring_dialogue(learner, Tutor(), data.X[obj], truth,
                                   rng=np.random.default_rng(0))
        print(f"\n  {condition.name}  (tutoring cost {record.cost:g})")
        for turn in record.turns:
            print(f"    {turn.speaker}: {turn.text:32} {', '.join(map(str, turn.acts)):34} {turn.cost:g}")
    print("\na small study, 2 folds x 50 dialogues per condition (`dsttr experiment --quick`):")
    dsttr(["experiment", "--quick", "--out", out])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller grounding run")
    ap.add_argument("--out", default="demo-output", help="where the small study writes")
    args = ap.parse_args(argv)
    ttr_tour()
    ds_tour()
    dialogue_tour()
    grounding_tour(args.quick)
    study_tour(args.out)
    print("\nTeach the agent yourself: `dsttr tutor` starts the tutoring app and prints its URL "
          "(`dsttr tutor --terminal` for a terminal; see docs/app.md).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
