"""The tutoring app's core, without HTTP: agents, their dialogues, images, learning steps,
persistence. The web server (:mod:`tutoring.app.server`) and the terminal loop
(:mod:`tutoring.app.terminal`) are thin layers over :class:`Tutoring`.

An agent is a learner of one condition (and a threshold policy: constant, or a trained
adaptive one), its classifiers, and its own lexicon extension. Every change is written to
the store before a call returns; an agent or dialogue not in memory is rebuilt from the
store, so a new :class:`Tutoring` over the same database continues where the last one
stopped. After every :data:`STEP` finished dialogues the agent is tested on the held-out
images (mean over categories of :func:`grounding.evaluate.group_accuracy`, as the study
measures) and its threshold policy chooses the next positive threshold.
"""

from __future__ import annotations

import atexit
import os
import secrets
import threading
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import parser_for
from ds_grammar.generation.generator import generator_for
from grounding.dataset import default_cache_dir
from tutoring.app.errors import AppError
from tutoring.app.images import ImageSource, UploadError, save_upload
from tutoring.app.importing import export_agent, import_agent
from tutoring.app.overlay import overlay_folder
from tutoring.app.session import DialogueOver, DialogueRun, Turn
from tutoring.app.state import dump_classifiers, load_classifiers
from tutoring.app.store import Store
from tutoring.app.study import Language, LanguageError, Learner, Lesson
from tutoring.app.vocabulary import Vocabulary
from tutoring.conditions import Condition, ConstantThreshold, StepObservation, Thresholds

__all__ = ["STEP", "AgentRun", "Tutoring"]

STEP = 10
"""Dialogues per learning step (the study's)."""
_LANGUAGES: dict[str, Language] = {}
_SAVING: list[object] = []  # the exit handler, once registered


def app_cache_dir() -> Path:
    """Where the app keeps its realisers' memos: a folder of its own in the cache
    (:func:`grounding.dataset.default_cache_dir`), apart from the study's memo."""
    return default_cache_dir() / "app"


def language_for(folder: str | os.PathLike[str]) -> Language:
    """One realiser per grammar folder (its memo serves every agent with that grammar,
    an agent's extended grammar having a memo of its own: its key,
    :meth:`Language.fingerprint`, covers the folder's files, added lines included), kept on
    disk under :func:`app_cache_dir` unless ``$DSTTR_LANGUAGE_DISK`` is ``0``. The app's
    memo is apart from the study's: the app realises moves after the histories a person's
    turns led to, and nothing it stores reaches a study."""
    key = str(Path(folder))
    lang = _LANGUAGES.get(key)
    if lang is None:
        if len(_LANGUAGES) >= 8:
            _LANGUAGES.pop(next(iter(_LANGUAGES))).save()
        disk = os.environ.get("DSTTR_LANGUAGE_DISK", "1") != "0"
        lang = _LANGUAGES[key] = (Language.on_disk(key, cache_dir=app_cache_dir()) if disk
                                  else Language(key))
        if disk and not _SAVING:
            _SAVING.append(atexit.register(save_languages))
    return lang


def save_languages() -> None:
    """Write the realisations the agents' own languages found to their stores."""
    for lang in list(_LANGUAGES.values()):
        lang.save()


def _policy(text: str | None, positive: float | None) -> Any:
    if text is None:
        return ConstantThreshold(positive if positive is not None else Thresholds().positive)
    from tutoring.policy import AdaptiveThreshold

    return AdaptiveThreshold.from_json(text, source="the agent's policy")


class AgentRun:
    """An agent in memory: its learner, policy and lexicon (mutable)."""

    def __init__(self, row: Mapping[str, Any], lexicon: list[str], store: Store,
                 base_grammar: str, work: Path) -> None:
        self.id: str = row["id"]
        self.condition = Condition.parse(row["condition"])
        self.policy_text: str | None = row["policy"]
        self.policy = _policy(self.policy_text, None)
        positive = row["positive"] if row["positive"] is not None else self.policy.start()
        self.learner = Learner(self.condition, Thresholds().with_positive(positive))
        if row["classifiers"] is not None:
            self.learner.classifiers = load_classifiers(row["classifiers"])
        self.objects_seen = int(row["objects_seen"])
        self.cost = float(row["cost"])
        self.step_cost = float(row["step_cost"])
        self.next_image = int(row["next_image"])
        self.store = store
        self.base_grammar = base_grammar
        self.work = work
        self.extension = list(lexicon)
        self._base_vocabulary = Vocabulary.from_folder(base_grammar)
        self.vocabulary = self._base_vocabulary.extend(self.extension)

    @property
    def grammar(self) -> Path:
        return overlay_folder(self.base_grammar, self.extension, self.work)

    @property
    def language(self) -> Language:
        return language_for(str(self.grammar))

    def provisional_folder(self, words: Sequence[str], first: str | None) -> Path:
        """The agent's grammar with every reading ``words`` might have: values of the
        categories first, except for ``first``, whose reading as a new category's word
        comes first (the parser reports the first reading that works)."""
        lines: list[str] = []
        for w in words:
            readings = list(self.vocabulary.provisional_lines(w))
            if w == first:
                cat = list(self.vocabulary.category_lines(w))
                readings = cat + [r for r in readings if r not in cat]
            lines += readings
        return overlay_folder(self.base_grammar, self.extension + lines, self.work)

    def folder_with(self, word: str, category: str) -> Path:
        """The grammar folder the agent would have after :meth:`add_word`."""
        if self.vocabulary.category_of(word) == category:
            return self.grammar
        return overlay_folder(self.base_grammar,
                              self.extension + list(self.vocabulary.lines_for(word, category)),
                              self.work)

    def add_word(self, word: str, category: str) -> None:
        """Add ``word`` as a value of ``category`` to the agent's lexicon (and a new
        category's own word), stored at once; start its classifier."""
        if self.vocabulary.category_of(word) != category:
            lines = list(self.vocabulary.lines_for(word, category))
            self.store.add_lexicon(self.id, word, category, lines)
            self.extension += lines
            self.vocabulary = self._base_vocabulary.extend(self.extension)
        self.learner.classifiers.set_category(word, category)
        self.save()

    def learn(self, x: np.ndarray, lessons: tuple[Lesson, ...]) -> int:
        return self.learner.learn(x, lessons)

    def save(self) -> None:
        self.store.save_agent(self.id, classifiers=dump_classifiers(self.learner.classifiers),
                              objects_seen=self.objects_seen, cost=self.cost,
                              positive=self.learner.thresholds.positive, step_cost=self.step_cost)

    def concepts(self) -> dict[str, dict[str, Any]]:
        cs = self.learner.classifiers
        groups = list(dict.fromkeys([*self.vocabulary.categories,
                                     *(cs.category(c) for c in cs.concepts if cs.category(c))]))
        declared = [c for g in groups if g is not None for c in cs.in_category(g)]
        names = list(dict.fromkeys([*cs.concepts, *declared]))
        return {c: {"category": cs.category(c), "examples": sum(cs.counts(c))} for c in names}

    def confidences(self, x: np.ndarray) -> dict[str, float]:
        cs = self.learner.classifiers
        out: dict[str, float] = {}
        for c in cs.concepts:
            d = cs.degree(c, x)
            if d is not None:
                out[c] = round(float(d), 4)
        return out


class Tutoring:
    """The app: agents, dialogues and images over one :class:`Store` (thread-safe: one
    call at a time)."""

    def __init__(self, store: Store, source: ImageSource, work: str | Path, *,
                 grammar: str = DEFAULT_GRAMMAR, condition: str = "L+UC+CD",
                 policy_text: str | None = None, features: Any = None) -> None:
        self.store = store
        self.source = source
        self.work = Path(work)
        self.grammar = str(grammar)
        self.condition = Condition.parse(condition).name
        self.policy_text = policy_text
        self._features = features
        self._agents: dict[str, AgentRun] = {}
        self._dialogues: dict[str, DialogueRun] = {}
        self._test: tuple[np.ndarray, list[tuple[str, ...]], tuple[str, ...]] | None = None
        self.lock = threading.RLock()

    # ------------------------------------------------------------ features
    @property
    def features(self) -> Any:
        if self._features is None:
            from grounding.features import FeatureExtractor

            self._features = FeatureExtractor(n_jobs=1)
        return self._features

    def vector(self, path: str | Path) -> np.ndarray:
        return np.asarray(self.features.features([Path(path)])[0], dtype=np.float64)

    def _test_set(self) -> tuple[np.ndarray, list[tuple[str, ...]], tuple[str, ...]] | None:
        if not self.source.test:
            return None
        if self._test is None:
            groups = self.source.groups
            X = np.asarray(self.features.features([p for p, _ in self.source.test]), dtype=np.float64)
            self._test = (X, [tuple(lab[g] for g in groups) for _, lab in self.source.test], groups)
        return self._test

    def accuracy_of(self, learner: Learner) -> float | None:
        """Mean held-out accuracy over the source's categories (``None``: no test set)."""
        from grounding.evaluate import group_accuracy

        test = self._test_set()
        if test is None:
            return None
        X, labels, groups = test
        acc = group_accuracy(learner.classifiers, X, labels, groups, range(len(labels)))
        return float(np.mean([acc[g] for g in groups]))

    def warm_up(self) -> None:
        """Build what the first turns need (the feature extractor, the realiser's root
        contexts, the grammar's parsers and generators) so that a person's first turn does
        not wait for it; ``dsttr tutor`` runs it in a background thread at start. The
        extractor and the contexts are made under the app's lock, as a turn makes them;
        the generators, built from the grammar alone, outside it (a turn that needs one
        first builds its own, the same)."""
        with self.lock:
            _ = self.features
            lang = language_for(self.grammar)
            parsers = [lang.root(True).parser, lang.root(False).parser,
                       parser_for(self.grammar, ("usr", "sys"))]
        for parser in dict.fromkeys(parsers):
            generator_for(parser, grammar=self.grammar)

    # ------------------------------------------------------------ agents
    def create_agent(self, condition: str | None = None) -> str:
        cond = Condition.parse(condition or self.condition).name
        ident = secrets.token_hex(6)
        with self.lock:
            self.store.add_agent(ident, cond, self.policy_text)
            self.agent(ident).save()
        return ident

    def agent(self, ident: str) -> AgentRun:
        with self.lock:
            run = self._agents.get(ident)
            if run is None:
                row = self.store.agent(ident)
                if row is None:
                    raise AppError(404, f"no agent {ident!r}")
                run = self._agents[ident] = AgentRun(row, self.store.lexicon(ident), self.store,
                                                     self.grammar, self.work / "grammars")
            return run

    def agent_info(self, ident: str) -> dict[str, Any]:
        with self.lock:
            a = self.agent(ident)
            curve = self.store.accuracy(ident)
            return {"agent": ident, "condition": a.condition.name,
                    "adaptive": a.policy_text is not None, "objects_seen": a.objects_seen,
                    "concepts": a.concepts(), "accuracy": curve[-1][1] if curve else None,
                    "accuracy_curve": [list(p) for p in curve], "cost": round(a.cost, 4),
                    "thresholds": {"base": a.learner.thresholds.base,
                                   "positive": a.learner.thresholds.positive},
                    "lexicon": self.store.lexicon_rows(ident),
                    "dialogue": self.store.open_dialogue(ident),
                    "test_images": len(self.source.test)}

    def agents(self) -> list[dict[str, Any]]:
        return self.store.agents()

    # ------------------------------------------------------------ dialogues
    def dialogue(self, ident: str) -> DialogueRun:
        with self.lock:
            run = self._dialogues.get(ident)
            if run is None:
                row = self.store.dialogue(ident)
                if row is None:
                    raise AppError(404, f"no dialogue {ident!r}")
                image = self.store.image(row["image"])
                assert image is not None
                run = DialogueRun(ident, self.agent(row["agent"]), self.vector(image["path"]),
                                  row["state"], self.store.turns(ident))
                if len(self._dialogues) >= 64:
                    self._dialogues.pop(next(iter(self._dialogues)))
                self._dialogues[ident] = run
            return run

    def new_dialogue(self, agent: str, upload: bytes | None = None) -> dict[str, Any]:
        """The next object for ``agent`` (the uploaded photo, else the source's next
        image); an open dialogue of the agent ends first (and is learned from)."""
        with self.lock:
            a = self.agent(agent)
            if upload is None and not self.source.train:
                raise AppError(409, "no images to show: upload a photo")
            path: Path | None = None
            if upload is not None:  # checked before anything changes
                try:
                    path = save_upload(upload, self.work / "uploads")
                except UploadError as exc:
                    raise AppError(413 if exc.too_large else 400, str(exc)) from None
            try:
                return self._next_dialogue(a, path)
            except BaseException:
                self._forget(a)
                raise

    def _next_dialogue(self, a: AgentRun, path: Path | None) -> dict[str, Any]:
        """End ``a``'s open dialogue, then start one about the uploaded image stored at
        ``path``, else the source's next image."""
        open_ = self.store.open_dialogue(a.id)
        if open_ is not None:
            self._finish(self.dialogue(open_))
        image = secrets.token_hex(8)
        labels: dict[str, str] | None = None
        kind = "upload"
        if path is None:
            path, labels = self.source.train[a.next_image % len(self.source.train)]
            kind = "source"
            a.next_image += 1
            self.store.set_next_image(a.id, a.next_image)
        self.store.add_image(image, a.id, kind, str(path), labels)
        x = self.vector(path)
        ident = secrets.token_hex(8)
        run = DialogueRun(ident, a, x, {}, [])
        self.store.add_dialogue(ident, a.id, image, run.state())
        self._dialogues[ident] = run
        turns = run.opening()
        self._save(run, turns)
        return {"dialogue": ident, "image": f"/api/images/{image}", "turns": turns,
                **self._status(run)}

    def _save(self, run: DialogueRun, turns: list[Turn]) -> None:
        self.store.add_turns(run.id, turns, run.state(), cost=run.cost, done=run.done,
                             updates=run.updates)

    def _status(self, run: DialogueRun) -> dict[str, Any]:
        from ttr.pretty import to_pretty

        agreed = run.agreed_type
        return {"done": run.done, "confidences": run.agent.confidences(run.x),
                "agreed": str(agreed), "agreed_pretty": to_pretty(agreed) if agreed.fields else "",
                "cost": round(run.cost, 4), "pending_word": (run.pending or {}).get("word")}

    def turn(self, dialogue: str, text: str) -> dict[str, Any]:
        """The tutor says ``text`` in ``dialogue``: the turns made and the agent's state."""
        if not text.strip():
            raise AppError(400, "the turn is empty")
        with self.lock:
            run = self.dialogue(dialogue)
            if run.done:
                raise DialogueOver(dialogue)
            stored = len(run.turns)
            try:
                turns, error = run.tutor(text)
                new = run.turns[stored:]
                if run.done:
                    self._finish(run, new)
                else:
                    self._save(run, new)
            except BaseException as exc:
                self._forget(run.agent)
                if isinstance(exc, LanguageError):
                    raise AppError(422, f"the agent cannot go on from this turn "
                                   f"({str(exc)[:300]}); the dialogue is as it was: say it "
                                   "another way") from None
                raise
            if not run.done:
                self._prepare(run)
            out = {"turns": turns, **self._status(run)}
            if error is not None:
                out["error"] = error
            return out

    def _forget(self, agent: AgentRun) -> None:
        """Drop ``agent`` and its dialogues from memory after a failed call (whatever it
        changed in memory may not be in the store): they are rebuilt from the store."""
        self._agents.pop(agent.id, None)
        for ident, run in list(self._dialogues.items()):
            if run.agent is agent:
                del self._dialogues[ident]

    def _prepare(self, run: DialogueRun) -> None:
        """While the person answers the agent's question about a new word ("is pink a
        colour ?"), build in a background thread what each answer it expects would need:
        the grammar the agent would then have and its generators (the costly part of the
        turn that adds a word). Only work is saved: the answer's turn builds the same
        folder and finds them memoised by its stamp."""
        p = run.pending
        if p is None or not p.get("asking"):
            return
        folders = [str(run.agent.folder_with(p["word"], c)) for c in p["hypotheses"]]
        folders = [f for f in folders if f != str(run.agent.grammar)]

        def build() -> None:
            for f in folders:
                generator_for(parser_for(f, ("T", "L")), grammar=f)
                generator_for(parser_for(f, ("usr", "sys")), grammar=f)

        if folders:
            threading.Thread(target=build, name="dsttr-new-word", daemon=True).start()

    def next_object(self, dialogue: str) -> None:
        with self.lock:
            run = self.dialogue(dialogue)
            if not run.done:
                run.done = True
                self._finish(run)

    def _finish(self, run: DialogueRun, new: list[Turn] | None = None) -> None:
        """End ``run``: learn, count, test after every step, save."""
        a = run.agent
        run.finish(a.learn)
        a.objects_seen += 1
        a.cost += run.cost
        a.step_cost += run.cost
        if a.objects_seen % STEP == 0:
            acc = self.accuracy_of(a.learner)
            curve = self.store.accuracy(a.id)
            if acc is not None:
                self.store.add_accuracy(a.id, a.objects_seen, acc)
                before = curve[-1][1] if curve else 0.0
                used = a.learner.thresholds.positive
                obs = StepObservation(a.objects_seen, used, acc, acc - before, a.step_cost)
                a.learner.thresholds = a.learner.thresholds.with_positive(a.policy.next(obs))
            a.step_cost = 0.0
        self._save(run, new or [])
        a.save()

    def dialogue_info(self, ident: str) -> dict[str, Any]:
        with self.lock:
            run = self.dialogue(ident)
            row = self.store.dialogue(ident)
            assert row is not None
            return {"dialogue": ident, "agent": run.agent.id,
                    "image": f"/api/images/{row['image']}", "turns": run.turns,
                    **self._status(run)}

    def image_path(self, image: str) -> Path:
        row = self.store.image(image)
        if row is None:
            raise AppError(404, f"no image {image!r}")
        return Path(row["path"])

    def tree_svg(self, dialogue: str) -> str:
        """The DS tree of the dialogue's last utterance as SVG."""
        import ds_grammar

        draw = getattr(ds_grammar, "tree_svg", None)
        if draw is None:
            raise AppError(501, "this ds_grammar cannot draw trees (no ds_grammar.tree_svg)")
        with self.lock:
            run = self.dialogue(dialogue)
            if not run.ctx.turns:
                raise AppError(404, "nothing said yet")
            last = run.ctx.turns[-1]
            caption = f"{'Agent' if last.speaker == 'L' else 'You'}: {' '.join(last.tokens)}"
            return str(draw(last.states[-1].tree, caption))

    # ------------------------------------------------------------ export / import
    def export(self, ident: str) -> str:
        """The agent as a bundle of JSON lines with its images and dialogues
        (:func:`tutoring.app.importing.export_agent`)."""
        with self.lock:
            return export_agent(self.store, ident)

    def import_jsonl(self, text: str) -> str:
        """A new agent from :meth:`export`'s bundle (its images stored under the app's
        work folder); returns its id."""
        with self.lock:
            return import_agent(self.store, text, self.work / "imported", grammar=self.grammar)


def evaluate(tutoring: Tutoring, agent: str, folder: str | Path) -> dict[str, Any]:
    """``agent``'s accuracy on every image of a labelled folder (``labels.csv``): per
    category the share whose most probable concept is the label, and their mean."""
    from grounding.dataset import load_dataset
    from grounding.evaluate import group_accuracy
    from tutoring.app.images import category_name

    ds = load_dataset(folder)
    groups = tuple(category_name(g) for g in ds.groups)
    X = np.asarray(tutoring.features.features(ds.paths), dtype=np.float64)
    with tutoring.lock:
        a = tutoring.agent(agent)
        acc = group_accuracy(a.learner.classifiers, X, list(ds.labels), groups, range(len(ds)))
    return {"agent": agent, "images": len(ds), "accuracy": float(np.mean(list(acc.values()))),
            "categories": acc}
