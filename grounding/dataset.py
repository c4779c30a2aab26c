"""Image folders with a ``labels.csv``: loading, validation and the built-in set.

A dataset folder holds images and a ``labels.csv`` whose first column names the image file
(header ``file``; ``filename``, ``image`` or ``name`` are accepted too) and whose other
columns are attribute groups, e.g. ``file,colour,shape``. :func:`load_dataset` checks the
whole folder before any work starts and raises one :class:`DatasetError` listing every
offending row: missing, unreadable or corrupt images, duplicate files, empty rows or
cells, rows of the wrong length, and a header without a name column.

>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "labels.csv").write_text("file,colour\\na.png,red\\na.png,red\\n\\nb.png,\\n")
>>> try:
...     load_dataset(d)
... except DatasetError as err:
...     print("\\n".join(err.problems))
line 2: image 'a.png' is missing
line 3: 'a.png' repeats line 2
line 4: empty row
line 5: empty value in column 'colour'
line 5: image 'b.png' is missing
"""

from __future__ import annotations

import csv
import os
import re
from collections.abc import Sequence
from pathlib import Path

import attrs
import cv2
import numpy as np

from grounding.errors import DatasetError, ImageError

__all__ = [
    "NAME_COLUMNS",
    "Dataset",
    "builtin_dataset",
    "default_cache_dir",
    "load_dataset",
    "read_image",
    "split",
]

NAME_COLUMNS = ("file", "filename", "image", "name")
_WORD = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")


def default_cache_dir() -> Path:
    """Where features, dictionaries and rendered sets are cached.

    ``$DSTTR_CACHE`` if set; else ``.dsttr-cache/`` at the root of the source checkout this
    package runs from (git-ignored); else (an installed package) the user cache
    ``$XDG_CACHE_HOME/dsttr`` or ``~/.cache/dsttr``.
    """
    env = os.environ.get("DSTTR_CACHE")
    if env:
        return Path(env)
    root = Path(__file__).resolve().parent.parent
    if (root / "pyproject.toml").is_file() and (root / "grounding").is_dir():
        return root / ".dsttr-cache"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "dsttr"


def read_image(path: Path | str) -> np.ndarray:
    """Decode an image file to BGR ``uint8``; :class:`ImageError` if it cannot be read."""
    path = Path(path)
    try:
        data = np.fromfile(path, dtype=np.uint8)
    except OSError as exc:
        raise ImageError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if data.size == 0:
        raise ImageError(f"{path}: empty file")
    try:
        img = cv2.imdecode(data, cv2.IMREAD_COLOR)
    except cv2.error:
        img = None
    if img is None or img.ndim != 3 or img.shape[0] < 8 or img.shape[1] < 8:
        raise ImageError(f"{path}: not a decodable image (corrupt or unsupported format)")
    return img


@attrs.frozen
class Dataset:
    """Validated images with one label per attribute group.

    ``groups`` are the column names after the file column; ``labels[i][g]`` is image
    ``i``'s value for ``groups[g]``.
    """

    root: Path
    files: tuple[str, ...]
    groups: tuple[str, ...]
    labels: tuple[tuple[str, ...], ...]

    def __len__(self) -> int:
        return len(self.files)

    @property
    def paths(self) -> list[Path]:
        return [self.root / f for f in self.files]

    def column(self, group: str) -> tuple[str, ...]:
        g = self.groups.index(group)
        return tuple(row[g] for row in self.labels)

    def words(self, group: str) -> tuple[str, ...]:
        """The sorted distinct labels of ``group``."""
        return tuple(sorted(set(self.column(group))))


def load_dataset(folder: Path | str, *, check_images: bool = True) -> Dataset:
    """Read and validate ``folder/labels.csv`` and its images (all problems at once)."""
    root = Path(folder)
    where = str(root)
    if not root.is_dir():
        raise DatasetError(where, [f"not a folder: {root}"])
    labels_csv = root / "labels.csv"
    if not labels_csv.is_file():
        raise DatasetError(where, ["no labels.csv in the folder"])
    try:
        text = labels_csv.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise DatasetError(where, [f"labels.csv cannot be read: {exc}"]) from None
    rows = list(csv.reader(text.splitlines()))
    if not rows or not any(c.strip() for c in rows[0]):
        raise DatasetError(where, ["labels.csv is empty (expected a header such as file,colour,shape)"])
    header = [c.strip() for c in rows[0]]
    problems: list[str] = []
    if header[0].lower() not in NAME_COLUMNS:
        problems.append(
            f"line 1: the first column must name the image file (header 'file'), got {header[0]!r}"
        )
    groups = header[1:]
    if not groups:
        problems.append("line 1: no attribute group columns after the file column")
    for i, g in enumerate(groups):
        if not _WORD.match(g):
            problems.append(f"line 1: bad group name {g!r}")
        if g in groups[:i]:
            problems.append(f"line 1: group {g!r} appears twice")
    if problems:
        raise DatasetError(where, problems)

    files: list[str] = []
    labels: list[tuple[str, ...]] = []
    seen: dict[str, int] = {}
    for lineno, row in enumerate(rows[1:], start=2):
        cells = [c.strip() for c in row]
        if not any(cells):
            problems.append(f"line {lineno}: empty row")
            continue
        if len(cells) != len(header):
            problems.append(f"line {lineno}: {len(cells)} values, expected {len(header)}")
            continue
        name, values = cells[0], cells[1:]
        if not name:
            problems.append(f"line {lineno}: empty file name")
            continue
        bad_row = False
        if name in seen:
            problems.append(f"line {lineno}: {name!r} repeats line {seen[name]}")
            continue
        seen[name] = lineno
        for g, v in zip(groups, values, strict=True):
            if not v:
                problems.append(f"line {lineno}: empty value in column {g!r}")
                bad_row = True
            elif not _WORD.match(v):
                problems.append(f"line {lineno}: bad label {v!r} in column {g!r} (use a single word)")
                bad_row = True
        path = root / name
        if not path.is_file():
            problems.append(f"line {lineno}: image {name!r} is missing")
            bad_row = True
        elif check_images:
            try:
                read_image(path)
            except ImageError as exc:
                problems.append(f"line {lineno}: image {name!r} unreadable: {str(exc).split(': ', 1)[-1]}")
                bad_row = True
        if not bad_row:
            files.append(name)
            labels.append(tuple(values))
    if problems:
        raise DatasetError(where, problems)
    if not files:
        raise DatasetError(where, ["labels.csv lists no images"])
    return Dataset(root, tuple(files), tuple(groups), tuple(labels))


def builtin_dataset(
    n: int = 600, seed: int = 0, size: int = 128, cache_dir: Path | str | None = None
) -> Dataset:
    """The built-in rendered set, written once under the cache dir and loaded like any folder."""
    from grounding.render import RENDER_VERSION, render_dataset

    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    folder = cache / "images" / f"builtin-v{RENDER_VERSION}-n{n}-seed{seed}-px{size}"
    done = folder / ".complete"
    if not done.is_file():
        render_dataset(folder, n=n, seed=seed, size=size)
        done.write_text("ok\n")
    return load_dataset(folder, check_images=False)


def split(n: int, n_train: int, seed: int) -> tuple[Sequence[int], Sequence[int]]:
    """A seeded random split of ``range(n)`` into ``n_train`` and the rest."""
    if not 0 < n_train < n:
        raise DatasetError("split", [f"--train {n_train} must be between 1 and {n - 1} for {n} images"])
    order = np.random.default_rng(np.random.SeedSequence([seed, 11])).permutation(n)
    return [int(i) for i in order[:n_train]], [int(i) for i in order[n_train:]]
