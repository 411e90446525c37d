"""Leave-one-out cross-validation of a KDE classifier and the bandwidth choice it drives."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from tampkit_plugins.kde.dataset import LabelledDataset

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Confusion:
    """A confusion matrix: true and false positives and negatives."""

    tp: int
    fn: int
    fp: int
    tn: int

    @property
    def errors(self) -> int:
        """The misclassified examples: false negatives and false positives."""
        return self.fn + self.fp

    def to_dict(self) -> dict[str, int]:
        """The four counts by their usual names, for JSON."""
        return {"tp": self.tp, "fn": self.fn, "fp": self.fp, "tn": self.tn}


def _class_log_sums(exponents: FloatArray) -> FloatArray:
    from scipy.special import logsumexp

    sums: FloatArray = logsumexp(exponents, axis=1)
    return sums


def loo_probabilities(dataset: LabelledDataset, bandwidth: float) -> FloatArray:
    """``Pr(C|G_i)`` of every example from a model trained on all the others (positives first)."""
    features = dataset.features
    n_pos = len(dataset.positives)
    centred = features - features.mean(axis=0)
    norms = (centred**2).sum(axis=1)
    exponents = -(norms[:, None] + norms[None, :] - 2.0 * centred @ centred.T) / bandwidth**2
    np.fill_diagonal(exponents, -np.inf)
    labels = dataset.labels
    # Leaving an example out shrinks its own class by one.
    n_pos_others = n_pos - labels.astype(float)
    n_neg_others = len(dataset.negatives) - (~labels).astype(float)
    log_pos = _class_log_sums(exponents[:, :n_pos]) - np.log(n_pos_others)
    log_neg = _class_log_sums(exponents[:, n_pos:]) - np.log(n_neg_others)
    probabilities: FloatArray = np.exp(log_pos - np.logaddexp(log_pos, log_neg))
    return probabilities


def confusion(probabilities: FloatArray, labels: npt.NDArray[np.bool_], threshold: float) -> Confusion:
    """The confusion matrix of thresholding ``probabilities`` at ``threshold``."""
    predicted = probabilities >= threshold
    return Confusion(
        tp=int((predicted & labels).sum()),
        fn=int((~predicted & labels).sum()),
        fp=int((predicted & ~labels).sum()),
        tn=int((~predicted & ~labels).sum()),
    )


def choose_bandwidth(dataset: LabelledDataset, candidates: Sequence[float], threshold: float) -> float:
    """The candidate bandwidth with the fewest leave-one-out errors at ``threshold``.

    Ties go to the widest bandwidth: the paper notes that narrow kernels give
    abrupt transitions that are harder to optimise over.
    """
    if not candidates:
        raise ValueError("no candidate bandwidths to choose from")
    scored = [(confusion(loo_probabilities(dataset, h), dataset.labels, threshold).errors, -h) for h in candidates]
    return -min(scored)[1]
