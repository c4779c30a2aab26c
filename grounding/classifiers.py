"""One incremental binary classifier per atomic type: the grounded concepts.

Each concept (``red``, ``square``, any word the tutor uses) is grounded by its own logistic
regression learned online by stochastic gradient descent; it is created the first time the
concept is learned, so the set of concepts is open. Its confidence that an object (a
feature vector) witnesses the concept is ``P(concept | x)``, the logistic of ``w . x + b``.

**The model is scikit-learn's** ``SGDClassifier(loss="log_loss", penalty="l2")`` **updated
with** ``partial_fit``, computed here in NumPy instead: ``partial_fit`` spends ~1.5 ms of
checks per call, this tens of microseconds (``bench/classifiers.py``). The update is the
one of scikit-learn's plain (non-averaged) ``_plain_sgd``, in its order: for each row,
predict ``p = w . x + b``; take the log-loss gradient ``g = sigmoid(p) - y``; shrink ``w``
by the L2 step ``1 - eta * alpha`` (kept as a separate scale of ``w``, folded in when it
falls below 1e-9 and at the end of each call, as scikit-learn does); add
``-eta * g * weight`` times the row to ``w`` and to ``b``. Law
(``test_updates_equal_scikit_learn_partial_fit``): after any sequence of updates the
weights and the probabilities equal ``partial_fit``'s to 1e-9 (the differences are
rounding, ~1e-15). ``ClassifierSettings(engine="sklearn")`` uses ``partial_fit`` itself;
``average=True`` (averaged SGD) is only served that way. ``learn_many`` updates many
concepts with one row at once; ``degrees`` of all concepts is one matrix product.

**The settings live here, in** :class:`ClassifierSettings` **and nowhere else**, with
named presets in :data:`PRESETS`.

The paper names its learner (incremental logistic regression by SGD; a footnote points at
WEKA's incremental SGD) and no hyper-parameter. The default is that learner as plainly as
it comes: log loss, a light L2 penalty (``alpha`` 1e-4, WEKA's and scikit-learn's default),
no class weighting (neither library weights an incremental update by class), a constant
learning rate (WEKA's schedule). The one number left open, the learning rate, is chosen
by a criterion measured on the built-in set, the one quantity the paper reports for its
classifiers' confidence at work: **the rate at which L+UC+CD's total tutoring cost over
500 dialogues (the thresholds 0.5 / 0.9) is closest to the paper's roughly 1000**
(:data:`PAPER_L_UC_CD_COST`; Discussion: "the first 1000 units of cost (roughly the total
cost in L+UC+CD condition)"), among :data:`CRITERION_RATES`. ``bench/classifiers.py``
measures it; the README shows the table. The rate has the property the paper describes:
confidence is unreliable early. One positive example moves the weights by a large step, so
after a few examples a concept is above 0.9 on many objects it does not fit, and a +UC
learner that trusts it stops asking; slower rates (below about 3) keep confidence under
0.9 long enough for the learner to ask about almost everything, faster ones (5 and over)
make it certain of the first concepts it hears on every object.

``PRESETS["calibrated"]`` is the setting tuned for reliable confidence: a constant
learning rate of 0.5 with class weighting (each update weighted by the inverse frequency
of its class among the examples the concept has seen so far: ``partial_fit`` cannot use
``class_weight="balanced"``), so that confidence above 0.9 is rare and then right.
``bench/features.py`` prints, for every preset and some alternatives, the share of test
predictions above 0.9 and above 0.5 after 1, 10, 50 and 500 fully supervised examples and
how many of them are right.

>>> import numpy as np
>>> cs = ClassifierSet()
>>> x_red, x_blue = np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]])
>>> cs.degree("red", x_red[0]) is None      # an unknown concept: no opinion
True
>>> cs.learn("red", x_red, [True])
>>> cs.concepts
('red',)
>>> cs.degree("red", x_red[0]) > 0.9         # one example: certain already
True
>>> round(cs.degree("red", x_blue[0]), 2)     # and leaning red on what it never saw
0.85
>>> for _ in range(40):
...     cs.learn("red", np.vstack([x_red, x_blue]), [True, False])
>>> cs.degree("red", x_red[0]) > 0.9, cs.degree("red", x_blue[0]) < 0.1
(True, True)
>>> calibrated = ClassifierSet(PRESETS["calibrated"])
>>> calibrated.learn("red", x_red, [True])
>>> 0.5 < calibrated.degree("red", x_red[0]) < 0.9   # one example: leaning, not certain
True
"""

from __future__ import annotations

import copy as _copy
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import attrs
import numpy as np

from grounding.errors import GroundingError

if TYPE_CHECKING:
    from sklearn.linear_model import SGDClassifier

__all__ = [
    "CRITERION_RATES",
    "DEFAULT_SETTINGS",
    "PAPER_L_UC_CD_COST",
    "PRESETS",
    "ClassifierSet",
    "ClassifierSettings",
]

_RATES = ("constant", "optimal", "invscaling", "adaptive")
_NEGATIVES = ("dialogue", "category")
_ENGINES = ("auto", "numpy", "sklearn")
_POWER_T = 0.5  # SGDClassifier's default exponent for "invscaling"
_WSCALE_RESET = 1e-9  # scikit-learn folds the weight scale in below this (float64)
_MAX_DLOSS = 1e12  # scikit-learn clips the loss gradient to this


@attrs.frozen
class ClassifierSettings:
    """The one documented place for the classifiers' hyper-parameters (see module doc)."""

    alpha: float = 1e-4
    """L2 penalty per update."""
    eta0: float = 3.5
    """The constant learning rate (chosen by the module docstring's criterion)."""
    learning_rate: str = "constant"
    """``"constant"``, ``"optimal"``, ``"invscaling"`` or ``"adaptive"`` (scikit-learn's
    schedules; within ``partial_fit`` ``"adaptive"`` never adapts, so it is constant)."""
    class_weighting: bool = False
    """Weight each update by the inverse frequency of its class for this concept so far."""
    average: bool = False
    """Averaged SGD (scikit-learn's ``average=True``); needs the ``"sklearn"`` engine."""
    seed: int = 0
    engine: str = "auto"
    """``"numpy"``: this module's SGD (fast); ``"sklearn"``: ``SGDClassifier.partial_fit``
    itself (slow, the reference); ``"auto"``: numpy unless ``average``."""
    negatives: str = "dialogue"
    """Where negative examples come from when learning from instances
    (:func:`grounding.learning.update`): ``"dialogue"``, only the concepts the instance
    rejects; ``"category"``, also category exclusion (a positive ``c(o)`` makes ``o`` a
    negative of every other concept of ``c``'s category)."""

    def __attrs_post_init__(self) -> None:
        if self.learning_rate not in _RATES:
            raise GroundingError(
                f"learning_rate {self.learning_rate!r} is not one of {', '.join(_RATES)}"
            )
        if self.negatives not in _NEGATIVES:
            raise GroundingError(
                f"negatives {self.negatives!r} is not one of {', '.join(_NEGATIVES)}"
            )
        if self.engine not in _ENGINES:
            raise GroundingError(f"engine {self.engine!r} is not one of {', '.join(_ENGINES)}")
        if self.engine == "numpy" and self.average:
            raise GroundingError("average=True (averaged SGD) needs engine='sklearn' or 'auto'")
        if not self.alpha >= 0.0:
            raise GroundingError(f"alpha must be >= 0, got {self.alpha}")
        if self.learning_rate == "optimal" and not self.alpha > 0.0:
            raise GroundingError("the 'optimal' schedule needs alpha > 0")
        if self.learning_rate != "optimal" and not self.eta0 > 0.0:
            raise GroundingError(f"eta0 must be > 0 for {self.learning_rate!r}, got {self.eta0}")

    @property
    def uses_sklearn(self) -> bool:
        """Whether updates go through scikit-learn's ``partial_fit`` (see ``engine``)."""
        return self.engine == "sklearn" or (self.engine == "auto" and self.average)

    def make(self) -> SGDClassifier:
        """A fresh, untrained scikit-learn classifier with these settings (the reference
        the NumPy engine is equal to, and the ``"sklearn"`` engine's model)."""
        from sklearn.linear_model import SGDClassifier

        return SGDClassifier(
            loss="log_loss",
            penalty="l2",
            alpha=self.alpha,
            learning_rate=self.learning_rate,
            eta0=self.eta0,
            average=self.average,
            shuffle=False,  # rows are learned in the order given (the dialogue's order)
            random_state=self.seed,
        )


DEFAULT_SETTINGS = ClassifierSettings()

PAPER_L_UC_CD_COST = 1000.0
"""The paper's total tutoring cost of L+UC+CD over 500 dialogues ("roughly 1000"), the
target of the criterion that chose :attr:`ClassifierSettings.eta0`."""
CRITERION_RATES = (1.0, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0)
"""The constant learning rates the criterion compares (``bench/classifiers.py``)."""

PRESETS: Mapping[str, ClassifierSettings] = {
    "default": DEFAULT_SETTINGS,
    "calibrated": ClassifierSettings(
        alpha=1e-4, eta0=0.5, learning_rate="constant", class_weighting=True
    ),
}
"""Named classifier settings: ``"default"`` (:data:`DEFAULT_SETTINGS`, chosen by the
criterion of the module docstring) and ``"calibrated"`` (constant learning rate 0.5 with
class weighting, tuned so that confidence above 0.9 is rare and then right)."""

_ARRAYS = ("settings", "concepts", "categories", "W", "b", "t", "pos", "neg")
_CLASSES = np.array([0, 1])
_F64 = np.dtype(np.float64)
_CONSTANT = ("constant", "adaptive")  # "adaptive" only adapts between epochs


def _dloss(y: float, p: float) -> float:
    """d/dp of the log loss ``log(1 + e^p) - y p`` (y in {0, 1}): ``sigmoid(p) - y``, with
    scikit-learn's branches (``CyHalfBinomialLoss``)."""
    if p > -37.0:
        e = math.exp(-p)
        return ((1.0 - y) - y * e) / (1.0 + e)
    return math.exp(p) - y


def _sigmoid(z: float) -> float:
    return 1.0 / (1.0 + math.exp(-min(max(z, -500.0), 500.0)))


def _class_weight(y: bool, pos: int, neg: int) -> float:
    """Inverse class frequency among the ``pos + neg`` examples seen so far (this one
    included): ``total / (2 * n_class)``."""
    total = float(pos + neg)
    return total / (2.0 * max(pos, 1)) if y else total / (2.0 * max(neg, 1))


class ClassifierSet:
    """The open set of concept classifiers (a mutable learner, not a value).

    ``learn`` creates a concept's classifier on first use; ``degree``/``degrees`` give
    ``P(concept | x)``; a concept never learned has no opinion (``None``). All concepts of
    a set share one feature dimension, fixed by the first update. The weights of all
    concepts are the rows of one matrix, so ``degrees`` is one matrix product. A set is
    picklable and :meth:`copy` forks it.
    """

    def __init__(self, settings: ClassifierSettings | None = None) -> None:
        self.settings = settings or DEFAULT_SETTINGS
        self._index: dict[str, int] = {}  # concept -> row of _W
        self._W = np.zeros((0, 0))  # weights, one row per concept (spare rows at the end)
        self._b = np.zeros(0)  # intercepts
        self._t: list[float] = []  # scikit-learn's t_: 1 + number of rows learned
        self._pos: list[int] = []
        self._neg: list[int] = []
        self._models: dict[str, SGDClassifier] = {}  # the "sklearn" engine's models
        self._categories: dict[str, str] = {}
        s = self.settings
        self._sklearn = s.uses_sklearn
        self._optimal_init = 0.0
        if s.learning_rate == "optimal":
            # scikit-learn's start of the schedule: eta = 1 / (alpha (optimal_init + t - 1))
            typw = math.sqrt(1.0 / math.sqrt(s.alpha))
            self._optimal_init = 1.0 / (typw / max(1.0, _dloss(1.0, -typw)) * s.alpha)

    # ---- the set -----------------------------------------------------------------------

    @property
    def concepts(self) -> tuple[str, ...]:
        """Known concepts, in the order they were first learned."""
        return tuple(self._index)

    def __contains__(self, concept: object) -> bool:
        return concept in self._index

    def category(self, concept: str) -> str | None:
        """The category (attribute group) ``concept`` belongs to, if known: ``red -> color``."""
        return self._categories.get(concept)

    def set_category(self, concept: str, category: str) -> None:
        """Record that ``concept`` is of ``category`` (learned from dialogue or declared)."""
        self._categories[concept] = category

    def in_category(self, category: str) -> tuple[str, ...]:
        """The concepts of ``category`` (trained or only declared), in declaration order."""
        return tuple(c for c, g in self._categories.items() if g == category)

    def counts(self, concept: str) -> tuple[int, int]:
        """``(positives, negatives)`` seen so far by ``concept`` (``(0, 0)`` if unknown)."""
        k = self._index.get(concept)
        return (0, 0) if k is None else (self._pos[k], self._neg[k])

    def weights(self, concept: str) -> tuple[np.ndarray, float] | None:
        """A copy of ``concept``'s ``(coef, intercept)`` (scikit-learn's ``coef_[0]``,
        ``intercept_[0]``), or ``None`` for an unknown concept."""
        k = self._index.get(concept)
        return None if k is None else (self._W[k].copy(), float(self._b[k]))

    def copy(self) -> ClassifierSet:
        """An independent deep copy: learning in one never changes the other.

        Law (``test_a_copy_is_independent_and_equal``).

        >>> a = ClassifierSet()
        >>> a.learn("red", [[1.0, 0.0]], [True])
        >>> b = a.copy()
        >>> b.learn("red", [[1.0, 0.0]], [True])
        >>> a.counts("red"), b.counts("red")
        ((1, 0), (2, 0))
        """
        new = ClassifierSet.__new__(ClassifierSet)
        new.__dict__.update(self.__getstate__())
        new._models = {c: _copy.deepcopy(m) for c, m in self._models.items()}
        return new

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        n = len(self._index)
        state["_W"], state["_b"] = self._W[:n].copy(), self._b[:n].copy()
        for key in ("_index", "_t", "_pos", "_neg", "_models", "_categories"):
            state[key] = _copy.copy(state[key])
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The set as plain arrays, for a store that must not pickle (``np.savez``, read
        back with ``allow_pickle=False``): ``settings`` (0-d JSON text), ``concepts`` and
        ``categories`` (``(concept, category)`` rows, declared-only concepts included) as
        text, ``W``, ``b``, ``t`` (float64), ``pos``, ``neg`` (int64). A set run by
        scikit-learn's own models has state outside them: :class:`GroundingError`.

        Law (``test_arrays_round_trip``): :meth:`from_arrays` of them has the same
        concepts, categories, counts and degrees, and learns on as this set does.

        >>> a = ClassifierSet()
        >>> a.learn("red", [[1.0, 0.0]], [True]); a.set_category("red", "color")
        >>> b = ClassifierSet.from_arrays(a.to_arrays())
        >>> b.concepts, b.category("red"), b.degree("red", [1.0, 0.0]) == a.degree("red", [1.0, 0.0])
        (('red',), 'color', True)
        """
        if self._models:
            raise GroundingError("a set run by scikit-learn's own models is not plain arrays")
        n = len(self._index)
        cats = list(self._categories.items())
        return {"settings": np.array(json.dumps(attrs.asdict(self.settings))),
                "concepts": np.array(list(self._index), dtype=str).reshape(n),
                "categories": np.array(cats, dtype=str).reshape(len(cats), 2),
                "W": self._W[:n].astype(np.float64), "b": self._b[:n].astype(np.float64),
                "t": np.array(self._t, dtype=np.float64).reshape(n),
                "pos": np.array(self._pos, dtype=np.int64).reshape(n),
                "neg": np.array(self._neg, dtype=np.int64).reshape(n)}

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, np.ndarray]) -> ClassifierSet:
        """The set :meth:`to_arrays` gave (every key, kind and shape checked:
        :class:`GroundingError` for anything else)."""
        missing = [k for k in _ARRAYS if k not in arrays]
        if missing:
            raise GroundingError(f"classifier arrays lack {', '.join(missing)}")
        a = {k: np.asarray(arrays[k]) for k in _ARRAYS}
        try:
            settings = ClassifierSettings(**json.loads(str(a["settings"])))
        except (TypeError, ValueError) as exc:
            raise GroundingError(f"classifier arrays: bad settings ({exc})") from None
        concepts = [str(c) for c in a["concepts"].reshape(-1)]
        n = len(concepts)
        W = a["W"]
        ok = (a["concepts"].ndim == 1 and len(set(concepts)) == n and W.ndim == 2
              and W.shape[0] == n and a["categories"].ndim == 2
              and a["categories"].shape[1] == 2
              and all(a[k].shape == (n,) for k in ("b", "t", "pos", "neg"))
              and all(a[k].dtype.kind in "fiu" for k in ("W", "b", "t", "pos", "neg")))
        if not ok:
            raise GroundingError("classifier arrays: kinds or shapes do not match the concepts")
        if not all(np.isfinite(a[k]).all() for k in ("W", "b", "t")):
            raise GroundingError("classifier arrays: non-finite weights")
        if settings.uses_sklearn and n:
            raise GroundingError("classifier arrays of a set run by scikit-learn's own models")
        cs = cls(settings)
        cs._index = {c: i for i, c in enumerate(concepts)}
        cs._W, cs._b = W.astype(np.float64), a["b"].astype(np.float64)
        cs._t = [float(v) for v in a["t"]]
        cs._pos, cs._neg = [int(v) for v in a["pos"]], [int(v) for v in a["neg"]]
        cs._categories = {str(c): str(g) for c, g in a["categories"]}
        return cs

    # ---- learning ----------------------------------------------------------------------

    def learn(self, concept: str, x: np.ndarray, positive: Iterable[bool]) -> None:
        """One incremental update of ``concept`` with feature rows ``x`` and their labels.

        Law (``test_one_batch_update_equals_row_by_row_updates``): rows are learned in
        order, so one call with n rows equals n calls with one row each.
        """
        if not concept:
            raise GroundingError("a concept needs a non-empty name")
        X = x if type(x) is np.ndarray and x.dtype is _F64 else np.asarray(x, dtype=np.float64)
        if X.ndim != 2:
            X = np.atleast_2d(X)
            if X.ndim != 2:
                raise GroundingError(f"feature rows for {concept!r} must be 1-d or 2-d")
        ys = list(positive)
        if len(ys) != len(X):
            raise GroundingError(f"{len(X)} feature rows but {len(ys)} labels for {concept!r}")
        if not ys:
            return
        if X.shape[1] != self._W.shape[1]:
            self._check_dim(concept, X.shape[1])
        if not (math.isfinite(float(X[0] @ X[0])) if len(ys) == 1 else np.isfinite(X).all()):
            raise GroundingError(f"non-finite (or huge) feature values for {concept!r}")
        k = self._index.get(concept)
        new = k is None
        if k is None:
            k = self._add(concept)
        try:
            if self._sklearn:
                self._learn_sklearn(concept, k, X, ys)
            else:
                self._learn_rows(k, X, ys)
        except GroundingError:
            if new:  # a rejected first update leaves no trace
                self._drop_last()
            raise

    def learn_many(self, x: np.ndarray, labels: Mapping[str, bool]) -> None:
        """One update of every concept in ``labels`` with the one feature row ``x`` (one
        vectorised step instead of one ``learn`` call per concept).

        Law (``test_learn_many_equals_one_learn_per_concept``): equal to
        ``for c, y in labels.items(): learn(c, x[None], [y])``.

        >>> cs = ClassifierSet()
        >>> cs.learn_many([1.0, 0.0], {"red": True, "blue": False})
        >>> cs.concepts, cs.counts("red"), cs.counts("blue")
        (('red', 'blue'), (1, 0), (0, 1))
        """
        row = np.asarray(x, dtype=np.float64)
        if row.ndim == 2 and row.shape[0] == 1:
            row = row[0]
        if row.ndim != 1:
            raise GroundingError(f"learn_many takes one feature row, got shape {row.shape}")
        if not labels:
            return
        if any(not c for c in labels):
            raise GroundingError("a concept needs a non-empty name")
        if row.shape[0] != self._W.shape[1]:
            self._check_dim(next(iter(labels)), row.shape[0])
        if not np.isfinite(row).all():
            raise GroundingError("non-finite feature values")
        s = self.settings
        ks: list[int] = [self._add(c) if (k := self._index.get(c)) is None else k for c in labels]
        etas = [self._eta(self._t[k]) for k in ks]
        shrink = [max(0.0, 1.0 - eta * s.alpha) for eta in etas]
        if self._sklearn or len(ks) == 1 or min(shrink) < _WSCALE_RESET:
            # one concept, the reference engine, or steps so large that the weight scale
            # must be folded in mid-step: one learn call per concept
            for c, y in labels.items():
                self.learn(c, row[None], [y])
            return
        first, n = ks[0], len(ks)
        rows: slice | list[int] = (
            slice(first, first + n) if ks == list(range(first, first + n)) else ks
        )
        V, b = self._W[rows], self._b[rows]  # views for a slice, copies for a list
        p = (V @ row + b).tolist()
        u = [0.0] * n
        for i, (k, y) in enumerate(zip(ks, labels.values(), strict=True)):
            if y:
                self._pos[k] += 1
            else:
                self._neg[k] += 1
            g = min(max(_dloss(1.0 if y else 0.0, p[i]), -_MAX_DLOSS), _MAX_DLOSS)
            update = -etas[i] * g
            if s.class_weighting:
                update *= _class_weight(y, self._pos[k], self._neg[k])
            u[i] = update
            self._t[k] += 1.0
        # the row step with the L2 shrink as a separate scale, then the scale folded in
        ua, sa = np.array(u), np.array(shrink)
        V += np.outer(ua / sa, row)
        V *= sa[:, None]
        b += ua
        if isinstance(rows, list):
            self._W[rows], self._b[rows] = V, b

    def _check_dim(self, concept: str, d: int) -> None:
        if self._index:
            trained = "was" if concept in self._index else "would be"
            raise GroundingError(
                f"{concept!r} {trained} trained on {self._W.shape[1]}-d features"
                f" (every concept of a set is), got {d}-d"
            )
        self._W = np.zeros((self._W.shape[0], d))

    def _add(self, concept: str) -> int:
        k = len(self._index)
        if k == self._W.shape[0]:
            cap = max(8, 2 * k)
            W, b = np.zeros((cap, self._W.shape[1])), np.zeros(cap)
            W[:k], b[:k] = self._W[:k], self._b[:k]
            self._W, self._b = W, b
        self._index[concept] = k
        self._t.append(1.0)
        self._pos.append(0)
        self._neg.append(0)
        if self._sklearn:
            self._models[concept] = self.settings.make()
        return k

    def _drop_last(self) -> None:
        concept = next(reversed(self._index))
        k = self._index.pop(concept)
        self._W[k], self._b[k] = 0.0, 0.0
        del self._t[k], self._pos[k], self._neg[k]
        self._models.pop(concept, None)

    def _eta(self, t: float) -> float:
        """The learning rate of the update with scikit-learn's counter ``t``."""
        rate = self.settings.learning_rate
        if rate == "optimal":
            return 1.0 / (self.settings.alpha * (self._optimal_init + t - 1.0))
        if rate == "invscaling":
            return self.settings.eta0 / math.pow(t, _POWER_T)
        return self.settings.eta0

    def _learn_rows(self, k: int, X: np.ndarray, ys: list[Any]) -> None:
        """scikit-learn's ``_plain_sgd`` (log loss, L2, dense rows, one epoch, in order)
        on row ``k`` of the weight matrix, the weights kept as ``wscale * v``."""
        s = self.settings
        alpha, weighted, constant = s.alpha, s.class_weighting, s.learning_rate in _CONSTANT
        v = self._W[k]  # a view: updated in place
        b = float(self._b[k])
        t, pos, neg = self._t[k], self._pos[k], self._neg[k]
        wscale = 1.0
        for x, y in zip(X, ys, strict=True):
            p = wscale * float(v @ x) + b
            if not math.isfinite(p):  # the weights overflowed (features are checked finite)
                if wscale != 1.0:
                    v *= wscale
                self._b[k] = b
                self._t[k], self._pos[k], self._neg[k] = t, pos, neg
                raise GroundingError("the weights overflowed: feature values too large?")
            if y:
                pos += 1
            else:
                neg += 1
            eta = s.eta0 if constant else self._eta(t)
            g = min(max(_dloss(1.0 if y else 0.0, p), -_MAX_DLOSS), _MAX_DLOSS)
            update = -eta * g
            if weighted:
                update *= _class_weight(y, pos, neg)
            wscale *= max(0.0, 1.0 - eta * alpha)
            if wscale < _WSCALE_RESET:
                v *= wscale
                wscale = 1.0
            if update != 0.0:
                v += x * (update / wscale)
                b += update
            t += 1.0
        if wscale != 1.0:
            v *= wscale
        self._b[k] = b
        self._t[k], self._pos[k], self._neg[k] = t, pos, neg

    def _learn_sklearn(self, concept: str, k: int, X: np.ndarray, ys: list[Any]) -> None:
        y = np.array([bool(v) for v in ys], dtype=np.int64)
        pos = self._pos[k] + np.cumsum(y)
        neg = self._neg[k] + np.cumsum(1 - y)
        weight = None
        if self.settings.class_weighting:
            # Row k is weighted by its class's frequency among the examples seen up to and
            # including row k, so one call with n rows equals n calls with one row each.
            total = (pos + neg).astype(np.float64)
            weight = np.where(
                y == 1, total / (2.0 * np.maximum(pos, 1)), total / (2.0 * np.maximum(neg, 1))
            )
        model = self._models[concept]
        try:
            model.partial_fit(X, y, classes=_CLASSES, sample_weight=weight)
        except ValueError as e:
            raise GroundingError(f"{concept!r}: {e}") from e
        self._pos[k], self._neg[k] = int(pos[-1]), int(neg[-1])
        self._t[k] = float(model.t_)
        self._W[k], self._b[k] = model.coef_[0], model.intercept_[0]

    # ---- judging -----------------------------------------------------------------------

    def degree(self, concept: str, x: np.ndarray) -> float | None:
        """``P(concept | x)`` for one feature vector, or ``None`` for an unknown concept."""
        k = self._index.get(concept)
        if k is None:
            return None
        row = np.asarray(x, dtype=np.float64)
        if row.ndim != 1:
            row = np.atleast_2d(row)[0]
        if row.shape[0] != self._W.shape[1]:
            raise GroundingError(
                f"{concept!r} is trained on {self._W.shape[1]}-d features, got {row.shape[0]}-d"
            )
        return _sigmoid(float(self._W[k] @ row) + float(self._b[k]))

    def degrees(self, x: np.ndarray, concepts: Sequence[str] | None = None) -> np.ndarray:
        """``P(concept | row)`` for rows of ``x`` (shape ``(n, len(concepts))``), in the
        order of ``concepts`` (default: :attr:`concepts`); every concept must be known."""
        if concepts is None:
            n = len(self._index)
            W, b = self._W[:n], self._b[:n]
        else:
            names = tuple(concepts)
            unknown = [c for c in names if c not in self._index]
            if unknown:
                raise GroundingError(f"unknown concept(s): {', '.join(unknown)}")
            idx = [self._index[c] for c in names]
            W, b = self._W[idx], self._b[idx]
        X = np.atleast_2d(np.asarray(x, dtype=np.float64))
        if len(b) == 0:
            return np.zeros((len(X), 0))
        if X.shape[1] != W.shape[1]:
            raise GroundingError(
                f"the concepts are trained on {W.shape[1]}-d features, got {X.shape[1]}-d"
            )
        z = X @ W.T + b
        return 1.0 / (1.0 + np.exp(-np.clip(z, -500.0, 500.0)))

    def judgements(self, x: np.ndarray) -> Mapping[str, float]:
        """Every known concept's degree for one feature vector."""
        row = self.degrees(np.atleast_2d(x))[0] if self._index else np.zeros(0)
        return dict(zip(self.concepts, (float(v) for v in row), strict=True))
