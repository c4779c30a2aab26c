"""Extension points of the study: the learner and tutor protocols, loading a component
named ``module:Class`` (or ``path/to/file.py:Class``), and a component's identity.

A study plugs in any learner and any tutor that keep these protocols; nothing in the
package needs editing. The dialogue (:func:`tutoring.dialogue.tutoring_dialogue`) calls
exactly the methods below, the fold runner sets ``thresholds`` between learning steps and
tests ``classifiers`` on the held-out images.

- A **learner class** is called ``cls(condition, thresholds, settings)`` for a fresh
  learner of each fold (``settings``: the :class:`grounding.ClassifierSettings`, their
  ``seed`` the fold's) and keeps :class:`LearnerAgent`.
- A **tutor class** is called ``cls()``, or ``cls(seed=...)`` when its constructor takes
  a ``seed`` (the fold's seed: a tutor with randomness of its own draws it from a
  generator seeded with it, so that a fold gives the same result every time), and keeps
  :class:`TutorAgent`.

Each component has an identity (:func:`identify`): its ``module:QualName``, its version
(the class's ``version`` attribute, else its distribution's version) and a digest of its
code and of everything of ours it imports (:mod:`tutoring.provenance`). The study journal
and the result file record it, so a custom learner never reuses the default's folds.
``docs/extending.md`` shows two examples (``examples/erring_tutor.py``,
``examples/joint_check_learner.py``).

>>> from tutoring.learner import Learner
>>> load_component("tutoring.learner:Learner", "learner") is Learner
True
>>> identify(Learner).name
'tutoring.learner:Learner'
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import importlib.metadata
import importlib.util
import inspect
import sys
from collections.abc import Collection, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, Protocol, runtime_checkable

import attrs
import numpy as np

from tutoring.provenance import (
    OUR_PACKAGES,
    code_digest,
    files_digest,
    imports_of_file,
    qualified_name,
    source_closure,
)
from tutoring.results import ExperimentError

if TYPE_CHECKING:
    from tutoring.conditions import Condition, Thresholds

__all__ = [
    "Component",
    "ComponentError",
    "LearnerAgent",
    "TutorAgent",
    "identify",
    "load_component",
    "make_tutor",
]

Kind = Literal["learner", "tutor"]

_REQUIRED: dict[str, tuple[str, ...]] = {
    "learner": ("initiate", "respond", "learn"),
    "tutor": ("order", "initiate", "respond"),
}


class ComponentError(ExperimentError):
    """A component cannot be loaded: no such module or class, or it lacks the protocol's
    methods (``setting``: ``"learner"`` or ``"tutor"``)."""


@runtime_checkable
class LearnerAgent(Protocol):
    """A learner, as a fold and a dialogue use it (mutable: it learns).

    ``condition`` is the study condition it plays; ``thresholds`` its confidence
    thresholds (the fold replaces them between learning steps); ``classifiers`` a
    :class:`grounding.ClassifierSet` (tested after every step).
    """

    condition: Condition
    thresholds: Thresholds
    classifiers: Any

    def initiate(self, x: np.ndarray, agreed: Mapping[str, str],
                 excluded: Mapping[str, Collection[str]], talked: bool) -> Any:
        """Learner initiative: its next move about the attributes not in ``agreed``
        (``excluded``: values the tutor rejected in this dialogue; ``talked``: whether
        the dialogue has started), or ``None`` when it needs nothing from the tutor. The
        study calls it so; a learner that also takes ``attributes=`` (the categories to
        discuss, as :class:`tutoring.learner.Learner` does) can be tutored about any
        category (:func:`tutoring.dialogue.learner_turn`)."""
        ...

    def respond(self, x: np.ndarray, asked: Sequence[str],
                excluded: Mapping[str, Collection[str]]) -> Any:
        """Tutor initiative: its answer to a question about the attributes ``asked``."""
        ...

    def learn(self, x: np.ndarray, lessons: Sequence[Any]) -> int:
        """Train on what the dialogue established: each of ``lessons`` has
        ``positives``, ``negatives`` and ``categories`` (a
        :class:`grounding.learning.Evidence`); the number of classifier updates made."""
        ...


@runtime_checkable
class TutorAgent(Protocol):
    """A tutor, as a dialogue uses it."""

    def order(self, rng: np.random.Generator | None = None) -> tuple[str, ...]:
        """Under tutor initiative: the order in which it asks about the attributes."""
        ...

    def initiate(self, agreed: Mapping[str, str], order: Sequence[str] = ...) -> Any:
        """Tutor initiative: its next question, or ``None`` when everything is agreed."""
        ...

    def respond(self, truth: Mapping[str, str], move: Any, *, initiative: str) -> Any:
        """Its answer to the learner's ``move`` about an object whose labels are
        ``truth`` (``None``: nothing to answer)."""
        ...


@attrs.frozen
class Component:
    """Who a component is: ``module:QualName``, version, and a digest of its code."""

    name: str
    version: str
    code: str

    def __str__(self) -> str:
        return f"{self.name} {self.version or '-'} {self.code}"


def _import(module: str, kind: Kind) -> Any:
    path = Path(module)
    if module.endswith(".py"):
        if not path.is_file():
            raise ComponentError(f"no such file: {module}", setting=kind)
        name = "dsttr_component_" + hashlib.sha1(str(path.resolve()).encode()).hexdigest()[:12]
        if name in sys.modules:
            return sys.modules[name]
        spec = importlib.util.spec_from_file_location(name, path)
        if spec is None or spec.loader is None:
            raise ComponentError(f"cannot load {module}", setting=kind)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        try:
            spec.loader.exec_module(mod)
        except Exception as exc:  # noqa: BLE001 - a user's module may raise anything
            del sys.modules[name]
            raise ComponentError(f"{module}: {type(exc).__name__}: {exc}", setting=kind) from None
        _ship_by_value(mod)
        return mod
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ComponentError(f"cannot import {module!r} ({exc})", setting=kind) from None


def _ship_by_value(module: Any) -> None:
    """A module loaded from a file is not importable in worker processes: pickle its
    classes by value, so they reach the workers with the tasks."""
    try:
        import cloudpickle
    except ImportError:  # without cloudpickle, folds run in this process only
        return
    cloudpickle.register_pickle_by_value(module)


def load_component(spec: str, kind: Kind) -> type:
    """The class ``spec`` names (``package.module:Class`` or ``path/file.py:Class``),
    checked to have the methods of a ``kind`` (``"learner"`` or ``"tutor"``)."""
    module, sep, qualname = spec.rpartition(":")
    if not sep or not module or not qualname:
        raise ComponentError(f"{kind} {spec!r} is not of the form module:Class", setting=kind)
    obj: Any = _import(module, kind)
    for part in qualname.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise ComponentError(f"{module!r} has no {qualname!r}", setting=kind) from None
    if not isinstance(obj, type):
        raise ComponentError(f"{spec!r} is not a class", setting=kind)
    missing = [m for m in _REQUIRED[kind] if not callable(getattr(obj, m, None))]
    if missing:
        raise ComponentError(f"{spec!r} is not a {kind}: it lacks {', '.join(missing)}",
                             setting=kind)
    return obj


def make_tutor(cls: Any, seed: int) -> Any:
    """A fresh tutor of ``cls`` for a fold with ``seed`` (passed when the constructor
    takes a ``seed``)."""
    return cls(seed=seed) if _takes_seed(cls) else cls()


@functools.lru_cache(maxsize=64)
def _takes_seed(cls: Any) -> bool:
    try:
        params = inspect.signature(cls).parameters
    except (TypeError, ValueError):
        return False
    return "seed" in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


def _version(obj: Any) -> str:
    v = getattr(obj, "version", None)
    if isinstance(v, (str, int, float)) and not isinstance(v, bool):
        return str(v)
    top = (getattr(obj, "__module__", "") or "").split(".")[0]
    dist = "dsttr" if top in OUR_PACKAGES else top
    try:
        return importlib.metadata.version(dist)
    except (importlib.metadata.PackageNotFoundError, ValueError):
        return ""


def _code(obj: Any) -> str:
    module = getattr(obj, "__module__", None) or ""
    if module.split(".")[0] in OUR_PACKAGES:
        return code_digest([module])
    try:
        src = inspect.getsourcefile(obj)
    except TypeError:
        src = None
    if src is None:
        return ""
    return files_digest([Path(src), *source_closure(imports_of_file(Path(src)))])


def identify(obj: Any) -> Component:
    """The identity of a class or function: name, version, code digest."""
    return Component(qualified_name(obj), _version(obj), _code(obj))
