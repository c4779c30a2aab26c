"""Image folders with a ``labels.csv``: loading, validation and the built-in set.

A dataset folder holds images and a ``labels.csv`` whose first column names the image file
(header ``file``; ``filename``, ``image`` or ``name`` are accepted too) and whose other
columns are attribute *categories*, e.g. ``file,colour,shape`` or ``file,material``: the
categories are the columns, whatever they are. :func:`load_folder` checks the whole folder
before any work starts and raises one :class:`DatasetError` listing every offending row:
missing, unreadable, corrupt or oversized images (:mod:`grounding.images`), files named
outside the folder, duplicate files, empty rows or cells, rows of the wrong length, and a
header without a name column. :func:`check_vocabulary` checks the labels against the words
a grammar knows, listing every label it lacks.

>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "labels.csv").write_text("file,colour\\na.png,red\\na.png,red\\n\\nb.png,\\n")
>>> try:
...     load_folder(d)
... except DatasetError as err:
...     print("\\n".join(err.problems))
line 2: image 'a.png' is missing
line 3: 'a.png' repeats line 2
line 4: empty row
line 5: empty value in column 'colour'
line 5: image 'b.png' is missing

The built-in set (:func:`builtin_dataset`) is rendered once into the cache with a manifest
of checksums; a damaged copy (a truncated ``labels.csv``, an altered image) is detected and
rendered again, never used.
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
from collections.abc import Callable, Collection, Sequence
from pathlib import Path

import attrs
import numpy as np

from grounding.errors import DatasetError, ImageError
from grounding.fingerprint import checksum, fingerprint
from grounding.images import MAX_PIXELS, read_image

__all__ = [
    "NAME_COLUMNS",
    "Dataset",
    "builtin_dataset",
    "check_vocabulary",
    "default_cache_dir",
    "load_dataset",
    "load_folder",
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


@attrs.frozen
class Dataset:
    """Validated images with one label per attribute category.

    ``groups`` are the column names after the file column (also :attr:`categories`);
    ``labels[i][g]`` is image ``i``'s value for ``groups[g]``.
    """

    root: Path
    files: tuple[str, ...]
    groups: tuple[str, ...]
    labels: tuple[tuple[str, ...], ...]

    def __len__(self) -> int:
        return len(self.files)

    @property
    def categories(self) -> tuple[str, ...]:
        """The attribute categories, one per column of ``labels.csv`` after the file's."""
        return self.groups

    @property
    def paths(self) -> list[Path]:
        return [self.root / f for f in self.files]

    def column(self, group: str) -> tuple[str, ...]:
        g = self.groups.index(group)
        return tuple(row[g] for row in self.labels)

    def words(self, group: str) -> tuple[str, ...]:
        """The sorted distinct labels of ``group``."""
        return tuple(sorted(set(self.column(group))))

    def truth(self, i: int) -> dict[str, str]:
        """Image ``i``'s label in each category: ``{"colour": "red", "shape": "square"}``."""
        return dict(zip(self.groups, self.labels[i], strict=True))


def _read_rows(root: Path) -> list[list[str]]:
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
    try:
        rows = list(csv.reader(text.splitlines()))
    except csv.Error as exc:
        raise DatasetError(where, [f"labels.csv is not CSV: {exc}"]) from None
    if not rows or not any(c.strip() for c in rows[0]):
        raise DatasetError(
            where, ["labels.csv is empty (expected a header such as file,colour,shape)"]
        )
    return rows


def _header_problems(header: Sequence[str]) -> list[str]:
    problems: list[str] = []
    if header[0].lower() not in NAME_COLUMNS:
        problems.append(
            f"line 1: the first column must name the image file (header 'file'), got {header[0]!r}"
        )
    groups = list(header[1:])
    if not groups:
        problems.append("line 1: no attribute group columns after the file column")
    for i, g in enumerate(groups):
        if not _WORD.match(g):
            problems.append(f"line 1: bad group name {g!r}")
        if g in groups[:i]:
            problems.append(f"line 1: group {g!r} appears twice")
    return problems


def _outside(root: Path, name: str) -> bool:
    """Whether ``name`` (a cell of the file column) points outside ``root``."""
    if Path(name).is_absolute() or ".." in Path(name).parts:
        return True
    try:
        (root / name).resolve().relative_to(root.resolve())
    except ValueError:  # a symbolic link out of the folder
        return True
    return False


def _image_problem(root: Path, name: str, check: bool, max_pixels: int) -> str | None:
    if _outside(root, name):
        return f"{name!r} is not inside the folder"
    path = root / name
    if not path.is_file():
        return f"image {name!r} is missing"
    if check:
        try:
            read_image(path, max_pixels)
        except ImageError as exc:
            return f"image {name!r} unreadable: {str(exc).split(': ', 1)[-1]}"
    return None


def _value_problems(groups: Sequence[str], values: Sequence[str]) -> list[str]:
    out = []
    for g, v in zip(groups, values, strict=True):
        if not v:
            out.append(f"empty value in column {g!r}")
        elif not _WORD.match(v):
            out.append(f"bad label {v!r} in column {g!r} (use a single word)")
    return out


def load_folder(
    folder: Path | str, *, check_images: bool = True, max_pixels: int = MAX_PIXELS
) -> Dataset:
    """Read and validate ``folder/labels.csv`` and its images (all problems at once).

    ``check_images``: decode every image now (an image over ``max_pixels`` pixels is
    refused from its header, before decoding); without it only their presence is checked.
    """
    root = Path(folder)
    rows = _read_rows(root)
    header = [c.strip() for c in rows[0]]
    problems = _header_problems(header)
    if problems:
        raise DatasetError(str(root), problems)
    groups = header[1:]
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
        if name in seen:
            problems.append(f"line {lineno}: {name!r} repeats line {seen[name]}")
            continue
        seen[name] = lineno
        found = _value_problems(groups, values)
        image = _image_problem(root, name, check_images, max_pixels)
        found += [image] if image is not None else []
        problems.extend(f"line {lineno}: {p}" for p in found)
        if not found:
            files.append(name)
            labels.append(tuple(values))
    if problems:
        raise DatasetError(str(root), problems)
    if not files:
        raise DatasetError(str(root), ["labels.csv lists no images"])
    return Dataset(root, tuple(files), tuple(groups), tuple(labels))


load_dataset = load_folder
"""The same function as :func:`load_folder`."""


def check_vocabulary(
    dataset: Dataset, words: Collection[str] | Callable[[str], bool], what: str = "the grammar"
) -> None:
    """Check that every label of ``dataset`` is one of ``words`` (or that ``words(label)``
    holds); raise one :class:`DatasetError` listing each missing label with its column,
    how many images carry it and the first of them.

    >>> ds = Dataset(Path("imgs"), ("a.png", "b.png", "c.png"), ("colour", "shape"),
    ...              (("red", "tri"), ("red", "square"), ("mauve", "tri")))
    >>> check_vocabulary(ds, {"red", "square", "triangle"})
    Traceback (most recent call last):
    ...
    grounding.errors.DatasetError: dataset imgs rejected (2 problems):
      column 'colour': 'mauve' (1 image, c.png) is not a word of the grammar
      column 'shape': 'tri' (2 images, a.png...) is not a word of the grammar
    """
    known = words if callable(words) else frozenset(words).__contains__
    problems = []
    for g, group in enumerate(dataset.groups):
        carriers: dict[str, list[str]] = {}
        for f, row in zip(dataset.files, dataset.labels, strict=True):
            if not known(row[g]):
                carriers.setdefault(row[g], []).append(f)
        for label in sorted(carriers):
            fs = carriers[label]
            more = "..." if len(fs) > 1 else ""
            n = f"{len(fs)} image{'s' if len(fs) != 1 else ''}, {fs[0]}{more}"
            problems.append(f"column {group!r}: {label!r} ({n}) is not a word of {what}")
    if problems:
        raise DatasetError(str(dataset.root), problems)


# ------------------------------------------------------------------ the built-in set
_RENDER_MODULES = ("grounding.render",)


def _sha_file(path: Path) -> str:
    return checksum(path.read_bytes())


def _manifest(folder: Path, fp: str) -> dict[str, object]:
    files = {p.name: _sha_file(p) for p in sorted(folder.iterdir()) if p.suffix == ".jpg"}
    body: dict[str, object] = {"fingerprint": fp, "labels.csv": _sha_file(folder / "labels.csv"),
                               "files": files}
    body["checksum"] = checksum(json.dumps(body, sort_keys=True))
    return body


def _intact(folder: Path, fp: str) -> bool:
    """Whether the rendered ``folder`` is exactly what its manifest records (and was
    rendered by this code): every file's checksum, the manifest's own."""
    try:
        recorded = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
        body = {k: v for k, v in recorded.items() if k != "checksum"}
        if recorded.get("checksum") != checksum(json.dumps(body, sort_keys=True)):
            return False
        return bool(recorded["fingerprint"] == fp and _manifest(folder, fp) == recorded)
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return False


def _render_into(folder: Path, n: int, seed: int, size: int, fp: str) -> None:
    from grounding.render import render_dataset

    tmp = folder.with_name(f"{folder.name}.tmp-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    render_dataset(tmp, n=n, seed=seed, size=size)
    (tmp / "manifest.json").write_text(json.dumps(_manifest(tmp, fp), sort_keys=True) + "\n")
    old = folder.with_name(f"{folder.name}.old-{os.getpid()}")
    if folder.exists():
        folder.rename(old)
    tmp.rename(folder)
    shutil.rmtree(old, ignore_errors=True)


def builtin_dataset(
    n: int = 600, seed: int = 0, size: int = 128, cache_dir: Path | str | None = None
) -> Dataset:
    """The built-in rendered set, written once under the cache dir (with a manifest of
    checksums, keyed by the renderer's fingerprint) and loaded like any folder; a copy that
    does not match its manifest is rendered again."""
    from grounding.render import RENDER_VERSION, dataset_labels

    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    fp = fingerprint({"n": n, "seed": seed, "size": size}, modules=_RENDER_MODULES)
    folder = cache / "images" / f"builtin-v{RENDER_VERSION}-n{n}-seed{seed}-px{size}-{fp[:12]}"
    if not _intact(folder, fp):
        folder.parent.mkdir(parents=True, exist_ok=True)
        _render_into(folder, n, seed, size, fp)
    ds = load_folder(folder, check_images=False)
    if list(ds.labels) != [tuple(x) for x in dataset_labels(n, seed)]:
        raise DatasetError(str(folder), ["the rendered labels are not the renderer's"])
    return ds


def split(n: int, n_train: int, seed: int) -> tuple[Sequence[int], Sequence[int]]:
    """A seeded random split of ``range(n)`` into ``n_train`` and the rest."""
    if not 0 < n_train < n:
        raise DatasetError(
            "split", [f"{n_train} training images must be between 1 and {n - 1} for {n} images"]
        )
    order = np.random.default_rng(np.random.SeedSequence([seed, 11])).permutation(n)
    return [int(i) for i in order[:n_train]], [int(i) for i in order[n_train:]]
