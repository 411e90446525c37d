"""The ``kde`` predicate model: one :class:`KdeClassifier` per learned predicate."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np
import numpy.typing as npt
from tampkit_plugins.kde.classifier import KdeClassifier
from tampkit_plugins.kde.conditional import ConditionalEvaluator, ExampleGroups
from tampkit_plugins.kde.crossval import choose_bandwidth
from tampkit_plugins.kde.dataset import DATA_DIR, LabelledDataset, feature_columns, load_dataset
from tampkit_plugins.kde.params import KdeParams, LearnedPredicateParams

from tampkit import resources
from tampkit.components import PredicateEvaluation, PredicateSignature
from tampkit.errors import InputError

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class LearnedPredicate:
    """A predicate's signature, its dataset (in unweighted features), the
    per-column feature weights, the bandwidth in use and the classifier."""

    signature: PredicateSignature
    dataset: LabelledDataset
    weights: FloatArray
    bandwidth: float
    classifier: KdeClassifier

    @property
    def weighted_dataset(self) -> LabelledDataset:
        """The dataset in the space the kernel sees."""
        return LabelledDataset(self.dataset.positives * self.weights, self.dataset.negatives * self.weights)


def _weights(name: str, params: LearnedPredicateParams, dimension: int) -> FloatArray:
    columns = feature_columns(dimension)
    weights = np.ones(dimension)
    for column, weight in params.feature_weights.items():
        if column not in columns:
            raise InputError(
                f"predicates.params.predicates.{name}.feature_weights: unknown column {column!r} "
                f"(columns: {', '.join(columns)})"
            )
        if not (np.isfinite(weight) and weight > 0):
            raise InputError(f"predicates.params.predicates.{name}.feature_weights.{column}: must be positive")
        weights[columns.index(column)] = weight
    return weights


def learn_predicate(name: str, params: LearnedPredicateParams, threshold: float) -> LearnedPredicate:
    """Load a predicate's dataset and fit its classifier (choosing the bandwidth if none is set)."""
    where = f"predicates.params.predicates.{name}"
    try:
        signature = PredicateSignature(name, params.arity, tuple(tuple(types) for types in params.arg_types))
    except ValueError as error:
        raise InputError(f"{where}: {error}") from None
    if not params.data:
        raise InputError(f"{where}.data: name the predicate's dataset file")
    try:
        path = resources.resolve(params.data, DATA_DIR)
    except FileNotFoundError as error:
        raise InputError(f"{where}.data: {error}") from None
    dataset = load_dataset(Path(path), signature.feature_size)
    weights = _weights(name, params, signature.feature_size)
    weighted = LabelledDataset(dataset.positives * weights, dataset.negatives * weights)
    if params.bandwidth is None:
        candidates = list(params.bandwidth_candidates)
        if not candidates or not all(np.isfinite(h) and h > 0 for h in candidates):
            raise InputError(f"{where}.bandwidth_candidates={candidates}: name one or more positive bandwidths")
        bandwidth = choose_bandwidth(weighted, candidates, threshold)
    elif np.isfinite(params.bandwidth) and params.bandwidth > 0:
        bandwidth = params.bandwidth
    else:
        raise InputError(
            f"{where}.bandwidth={params.bandwidth}: must be a positive number"
            " (or null to choose it by cross-validation)"
        )
    classifier = KdeClassifier(weighted.positives, weighted.negatives, bandwidth)
    return LearnedPredicate(signature, dataset, weights, bandwidth, classifier)


class KdePredicateModel:
    """``Pr(C|G)`` for every configured predicate from its KDE classifier
    (implements :class:`tampkit.components.PredicateModel`)."""

    def __init__(self, predicates: Mapping[str, LearnedPredicate], threshold: float) -> None:
        self.predicates = MappingProxyType(dict(predicates))
        self._signatures = MappingProxyType({name: p.signature for name, p in predicates.items()})
        self._threshold = threshold
        self._groups: dict[tuple[str, int | None, int | None], tuple[ExampleGroups, ExampleGroups]] = {}

    @classmethod
    def from_params(cls, params: KdeParams) -> KdePredicateModel:
        """Build the model a ``predicates=kde`` config describes."""
        if not 0.0 < params.threshold < 1.0:
            raise InputError(f"predicates.params.threshold={params.threshold}: must lie strictly between 0 and 1")
        if not params.predicates:
            raise InputError("predicates.params.predicates: configure at least one learned predicate")
        learned = {name: learn_predicate(name, p, params.threshold) for name, p in params.predicates.items()}
        return cls(learned, params.threshold)

    @property
    def signatures(self) -> Mapping[str, PredicateSignature]:
        """The learned predicates by name."""
        return self._signatures

    @property
    def threshold(self) -> float:
        """The probability from which an atom holds."""
        return self._threshold

    def positive_examples(self, predicate: str) -> FloatArray:
        """The positive training examples of ``predicate`` (the optimiser's initial estimates)."""
        return self.predicates[predicate].dataset.positives

    def conditional(self, predicate: str, base: FloatArray, varying: slice) -> ConditionalEvaluator:
        """A fast evaluator of ``predicate`` for atoms whose features differ from ``base`` (N, D) only in the
        ``varying`` columns (see :mod:`tampkit_plugins.kde.conditional`)."""
        learned = self._learned(predicate)
        key = (predicate, varying.start, varying.stop)
        classes = self._groups.get(key)
        if classes is None:
            dataset = learned.weighted_dataset
            classes = self._groups[key] = (
                ExampleGroups.of(dataset.positives, varying),
                ExampleGroups.of(dataset.negatives, varying),
            )
        return ConditionalEvaluator(classes, learned.weights, learned.bandwidth, base, varying)

    def _learned(self, predicate: str) -> LearnedPredicate:
        learned = self.predicates.get(predicate)
        if learned is None:
            raise KeyError(f"the kde model has no predicate {predicate!r} (it has {', '.join(self.predicates)})")
        return learned

    def evaluate(self, predicate: str, features: FloatArray, *, gradient: bool = False) -> PredicateEvaluation:
        """``log Pr`` and ``log (1 - Pr)`` of ``predicate`` for (N, D) features, with gradients if asked."""
        learned = self._learned(predicate)
        weights = learned.weights
        evaluation = learned.classifier.evaluate(np.atleast_2d(features) * weights, gradient=gradient)
        if not gradient:
            return evaluation
        assert evaluation.grad_log_p is not None and evaluation.grad_log_not_p is not None
        return PredicateEvaluation(
            evaluation.log_p, evaluation.log_not_p, evaluation.grad_log_p * weights, evaluation.grad_log_not_p * weights
        )
