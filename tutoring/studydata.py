"""The study's data: feature rows and labels, from the built-in rendered set or any image
folder with a ``labels.csv``, its labels checked against the grammar's lexicon before any
feature is computed.

A folder's categories are its ``labels.csv`` columns after the file column, named as the
grammar names them: a column is an attribute noun of the lexicon (``colour`` is the
grammar's ``color``), every label of it a word the lexicon gives that category
(:func:`vocabulary`, read from the grammar folder: data, not names in code). Every
attribute the dialogues talk about needs a column. :func:`check_labels` lists every
problem at once in one :class:`StudyDataError`.

>>> v = vocabulary()
>>> v.category_of("colour"), sorted(v.values["shape"])
('color', ['circle', 'square', 'triangle'])
"""

from __future__ import annotations

import hashlib
import json
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import attrs
import numpy as np

from ds_grammar import DEFAULT_GRAMMAR, load_grammar
from ds_grammar.errors import GrammarError
from grounding.dataset import Dataset, builtin_dataset, load_folder
from grounding.errors import DatasetError
from grounding.features import FeatureExtractor
from tutoring.moves import ATTRIBUTES
from tutoring.results import ExperimentError

__all__ = [
    "StudyData",
    "StudyDataError",
    "Vocabulary",
    "check_labels",
    "load_image_folder",
    "load_study_data",
    "vocabulary",
]


class StudyDataError(ExperimentError):
    """The images' labels do not fit the grammar (``problems`` lists each)."""

    def __init__(self, where: str, problems: Sequence[str], *, setting: str = "images"
                 ) -> None:
        self.where = where
        self.problems = tuple(problems)
        super().__init__(f"{where}: " + "; ".join(self.problems), setting=setting)

    def __reduce__(self) -> tuple[Any, ...]:
        return (StudyDataError, (self.where, self.problems))


def _array_eq(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a, b))


@attrs.frozen
class StudyData:
    """Feature rows ``X`` and each row's labels, one per group of ``groups`` (the
    grammar's category names: ``color``, ``shape``); ``source`` says where the images
    came from (recorded, not compared)."""

    X: np.ndarray = attrs.field(eq=attrs.cmp_using(eq=_array_eq), repr=False)
    labels: tuple[tuple[str, ...], ...] = attrs.field(repr=False)
    groups: tuple[str, ...] = ("color", "shape")
    source: str = attrs.field(default="", eq=False)

    def __attrs_post_init__(self) -> None:
        if len(self.X) != len(self.labels):
            raise ExperimentError(f"{len(self.X)} feature rows but {len(self.labels)} labels")
        if any(len(row) != len(self.groups) for row in self.labels):
            raise ExperimentError(f"every label row needs one value per group {self.groups}")

    def __len__(self) -> int:
        return len(self.labels)

    def truth(self, i: int) -> dict[str, str]:
        """What the omniscient tutor knows about image ``i``: ``{"color": "red", ...}``."""
        return dict(zip(self.groups, self.labels[i], strict=True))

    def fingerprint(self) -> str:
        """A short hash of the features, labels and groups (the study key records it)."""
        h = hashlib.sha256(np.ascontiguousarray(self.X, dtype=np.float32).tobytes())
        h.update(json.dumps([self.groups, self.labels]).encode())
        return h.hexdigest()[:16]


@attrs.frozen
class Vocabulary:
    """A grammar's attribute categories: ``values[category]`` the words the lexicon gives
    the category, ``nouns[word]`` the category an attribute noun names (``colour`` ->
    ``color``)."""

    grammar: str
    values: Mapping[str, frozenset[str]]
    nouns: Mapping[str, str]

    def category_of(self, column: str) -> str | None:
        """The category a ``labels.csv`` column names (its attribute noun), or None."""
        c = column.strip().lower()
        return self.nouns.get(c, c if c in self.values else None)


def vocabulary(grammar: str | Path | None = None) -> Vocabulary:
    """The attribute categories of the grammar folder ``grammar`` (default: ours), from
    its lexicon: an entry whose last argument is ``attr`` makes its word an attribute
    noun of the category named by its first argument; an entry whose last argument is a
    category makes its first argument, the concept it predicates, a value of it (so a
    plural "squares" names the value "square")."""
    folder = str(DEFAULT_GRAMMAR if grammar is None else grammar)
    try:
        entries = load_grammar(folder).entries
    except (GrammarError, OSError) as exc:
        lines = str(exc).splitlines() or [type(exc).__name__]
        raise ExperimentError(f"grammar {folder}: {lines[0]}", setting="grammar") from None
    nouns = {e.word: e.arguments[0] for e in entries
             if len(e.arguments) >= 2 and e.arguments[-1] == "attr"}
    cats = set(nouns.values())
    values: dict[str, set[str]] = {c: set() for c in cats}
    for e in entries:
        if len(e.arguments) >= 2 and e.arguments[-1] in cats and e.word not in nouns:
            values[e.arguments[-1]].add(e.arguments[0])
    return Vocabulary(folder, {c: frozenset(v) for c, v in values.items()}, nouns)


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def check_labels(columns: Sequence[str], labels: Sequence[Sequence[str]], vocab: Vocabulary,
                 needed: Sequence[str] = (), where: str = "labels.csv") -> tuple[str, ...]:
    """The grammar's category of each column; :class:`StudyDataError` listing every
    column that is no attribute of the grammar, every label that is no word of its
    category (with how many images carry it) and every category in ``needed`` without a
    column."""
    problems: list[str] = []
    cats: list[str] = []
    for col in columns:
        cat = vocab.category_of(col)
        if cat is None:
            problems.append(f"column {col!r} is not an attribute of the grammar "
                            f"(it has {', '.join(sorted(vocab.values))})")
        cats.append(cat or col)
    for k, (col, cat) in enumerate(zip(columns, cats, strict=True)):
        if cat not in vocab.values:
            continue
        counts = Counter(row[k] for row in labels)
        missing = sorted(w for w in counts if w not in vocab.values[cat])
        if missing:
            problems.append(f"{_plural(len(missing), 'label')} of column {col!r} not in the "
                            f"lexicon as a {cat} word: "
                            + ", ".join(f"{w!r} ({_plural(counts[w], 'image')})" for w in missing))
    for cat in needed:
        if cat not in cats:
            problems.append(f"no column for the attribute {cat!r}, which the dialogues discuss")
    if problems:
        raise StudyDataError(f"{where} (grammar {vocab.grammar})", problems)
    return tuple(cats)


def load_image_folder(folder: Path | str, *, grammar: str | Path | None = None,
                      cache_dir: Path | str | None = None, n_jobs: int = -1) -> StudyData:
    """An image folder with a ``labels.csv`` (:func:`grounding.dataset.load_folder`), its
    labels checked against the grammar (:func:`check_labels`) before any feature is
    computed, then its features (cached)."""
    try:
        ds = load_folder(folder)
    except DatasetError as exc:
        raise StudyDataError(f"images {exc.where}", exc.problems) from None
    return _with_features(ds, grammar, cache_dir, n_jobs, source=str(Path(folder).resolve()))


def _with_features(ds: Dataset, grammar: str | Path | None, cache_dir: Path | str | None,
                   n_jobs: int, source: str) -> StudyData:
    groups = check_labels(ds.groups, ds.labels, vocabulary(grammar), ATTRIBUTES,
                          where=f"{source}/labels.csv")
    X = FeatureExtractor(cache_dir=cache_dir, n_jobs=n_jobs).features(ds.paths)
    return StudyData(X, tuple(tuple(r) for r in ds.labels), groups, source)


def load_study_data(n: int = 600, seed: int = 0, cache_dir: Path | str | None = None,
                    n_jobs: int = -1, *, grammar: str | Path | None = None) -> StudyData:
    """The built-in rendered set (:func:`grounding.dataset.builtin_dataset`) with its
    features (cached: only the first call computes them), labels checked against
    ``grammar`` like any folder's."""
    ds = builtin_dataset(n=n, seed=seed, cache_dir=cache_dir)
    return _with_features(ds, grammar, cache_dir, n_jobs, source=f"builtin-n{n}-seed{seed}")
