"""Source closures and code digests: everything that computes a value is in its key."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tutoring.provenance import (
    code_digest,
    files_digest,
    folder_digest,
    imports_of_file,
    source_closure,
)

ROOT = Path(__file__).resolve().parents[2]


def _names(paths: tuple[Path, ...]) -> set[str]:
    return {p.relative_to(ROOT).as_posix() for p in paths}


def test_closure_follows_function_local_imports_and_packages() -> None:
    names = _names(source_closure(["tutoring.costs"]))
    assert {"tutoring/costs.py", "tutoring/__init__.py", "tutoring/errors.py"} <= names
    assert "tutoring/experiment.py" not in names  # nothing it does not import


def test_the_fold_closure_holds_what_computes_lessons() -> None:
    names = _names(source_closure(["tutoring.dialogue"]))
    assert {"grounding/learning.py", "grounding/scene.py", "grounding/classifiers.py",
            "tutoring/learner.py", "tutoring/tutor.py", "tutoring/costs.py"} <= names
    assert any(n.startswith("ds_grammar/") for n in names)
    assert any(n.startswith("ttr/") for n in names)


def test_lazily_exported_names_resolve_to_their_module() -> None:
    f = Path(tempfile.mkdtemp()) / "plugin.py"
    f.write_text("from ds_grammar import load_grammar\nimport tutoring.moves\n")
    mods = imports_of_file(f)
    assert "tutoring.moves" in mods and "ds_grammar" in mods
    assert any(m.startswith("ds_grammar.") and m != "ds_grammar" for m in mods)


def _copy(tmp: Path, text: str) -> Path:
    p = tmp / "mod.py"
    p.write_text(text)
    return p


BASE = '"""Doc."""\n\n\ndef f(x):\n    """Say."""\n    return x + {k}  # comment {c}\n'


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 1000), st.integers(0, 1000), st.integers(0, 1000))
def test_code_digest_changes_with_the_code(k: int, other: int, c: int) -> None:
    tmp = Path(tempfile.mkdtemp())
    a = files_digest([_copy(tmp, BASE.format(k=k, c=c))])
    # a comment or a docstring edited: the same code
    b = files_digest([_copy(tmp, BASE.format(k=k, c=c + 1).replace("Say.", "Tell."))])
    assert a == b
    changed = files_digest([_copy(tmp, BASE.format(k=other, c=c))])
    assert (changed == a) == (other == k)


def test_code_digest_is_stable() -> None:
    assert code_digest(["tutoring.costs"]) == code_digest(["tutoring.costs"])
    assert code_digest(["tutoring.costs"]) != code_digest(["tutoring.conditions"])


def test_folder_digest_sees_names_and_bytes() -> None:
    d = Path(tempfile.mkdtemp())
    (d / "a.txt").write_text("x")
    first = folder_digest(d)
    (d / "a.txt").write_text("y")
    second = folder_digest(d)
    (d / "a.txt").rename(d / "b.txt")
    assert len({first, second, folder_digest(d)}) == 3
