"""The KDE classifier of the paper's Eqs. 4-6, computed in log space.

``Pr(C|G) = K+(G) / (K+(G) + K-(G))`` with ``K(G) = 1/n sum_i exp(-||G_i - G||^2 / h^2)``
over the positive (resp. negative) examples. Each class sum is taken as a
log-sum-exp shifted by its own largest term, so both sums are at least one
before the shift is added back: far from every example the probability is
still defined (it goes to whichever class has the nearest examples), never
0/0.

The squared distances come from one matrix product per class: with centred
examples ``P`` and queries ``X``, ``-||x - p||^2 / h^2 = (2 x.p - |p|^2) / h^2 - |x|^2 / h^2``
and the last term is the same for every example, so it cancels in the ratio
and in the gradient; ``[X, 1] @ [2P/h^2; -|P|^2/h^2]`` gives the rest.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from tampkit.components import PredicateEvaluation

FloatArray = npt.NDArray[np.float64]

CHUNK_ROWS = 2048
"""Queries evaluated per block, bounding the (rows x examples) work matrix."""

FLOOR = -80.0
"""Shifted kernel exponents are raised to this before the exponential: a term below it weighs
less than e^-80 of the largest (which is 1), and single-precision exponentials that fall
below the normal range (about e^-87) are several times slower to compute."""


@dataclass(frozen=True)
class LogDensities:
    """Per query, ``log K+`` and ``log K-`` up to one shared per-query constant,
    and (when asked for) their gradients with respect to the query."""

    log_pos: FloatArray
    log_neg: FloatArray
    grad_pos: FloatArray | None = None
    grad_neg: FloatArray | None = None


def log_sum_exp(exponents: npt.NDArray[np.floating[Any]], *, normalise: bool) -> FloatArray:
    """Row-wise log-sum-exp shifted by each row's largest term, in place.

    With ``normalise`` the array is left holding the row-normalised weights
    (the softmax the gradient needs).
    """
    shift = exponents.max(axis=1, keepdims=True)
    exponents -= shift
    np.maximum(exponents, FLOOR, out=exponents)
    np.exp(exponents, out=exponents)
    # summing in the array's own precision is twice as fast as accumulating float32 in float64, and
    # numpy's pairwise summation keeps the relative error near 1e-6 for these terms in [0, 1]
    total = exponents.sum(axis=1).astype(np.float64)
    if normalise:
        exponents /= total[:, None]
    log_sum: FloatArray = shift[:, 0] + np.log(total)
    return log_sum


class _ClassExamples:
    """One class's examples as the matrix ``[2P/h^2; -|P|^2/h^2]`` (D + 1, n),
    in double precision (for gradients) and single precision (for fast batched
    classification: after the shift every term lies in [0, 1])."""

    def __init__(self, centred: FloatArray, bandwidth: float) -> None:
        scale = 1.0 / bandwidth**2
        self.points = centred
        self.count = len(centred)
        self.matrix = np.vstack([2.0 * scale * centred.T, -scale * (centred**2).sum(axis=1)[None, :]])
        self.matrix32 = self.matrix.astype(np.float32)


class KdeClassifier:
    """``Pr(C|G)`` from positive and negative examples with one Gaussian bandwidth.

    ``positives`` and ``negatives`` have shape (n, D); ``bandwidth`` is ``h``
    of Eqs. 5-6 (in the units of the features: metres for the 17-D vectors).
    """

    def __init__(self, positives: FloatArray, negatives: FloatArray, bandwidth: float) -> None:
        positives = np.asarray(positives, dtype=np.float64)
        negatives = np.asarray(negatives, dtype=np.float64)
        if positives.ndim != 2 or negatives.ndim != 2 or positives.shape[1] != negatives.shape[1]:
            raise ValueError(f"examples must be (n, D) arrays of one D, got {positives.shape} and {negatives.shape}")
        if len(positives) == 0 or len(negatives) == 0:
            raise ValueError("a KDE classifier needs positive and negative examples")
        if not (np.isfinite(bandwidth) and bandwidth > 0):
            raise ValueError(f"the bandwidth must be a positive number, got {bandwidth}")
        self.bandwidth = float(bandwidth)
        self.dimension = positives.shape[1]
        self._centre = np.vstack([positives, negatives]).mean(axis=0)
        self._pos = _ClassExamples(positives - self._centre, self.bandwidth)
        self._neg = _ClassExamples(negatives - self._centre, self.bandwidth)
        self._matrix = np.hstack([self._pos.matrix, self._neg.matrix])
        self._linear, self._offset = self._matrix[:-1].copy(), self._matrix[-1].copy()
        self._points_t = np.ascontiguousarray(np.vstack([self._pos.points, self._neg.points]).T)
        self._log_count_ratio = float(np.log(self._neg.count) - np.log(self._pos.count))

    def log_densities(self, features: FloatArray, *, gradient: bool = False) -> LogDensities:
        """``log K+`` and ``log K-`` at each row of ``features`` (N, D), see :class:`LogDensities`."""
        queries = np.asarray(features, dtype=np.float64) - self._centre
        augmented = np.hstack([queries, np.ones((len(queries), 1))])
        if not gradient:
            augmented32 = augmented.astype(np.float32)
            logs = [np.empty(len(queries)), np.empty(len(queries))]

            def chunk(start: int) -> None:
                for log_sum, examples in zip(logs, (self._pos, self._neg), strict=True):
                    block = augmented32[start : start + CHUNK_ROWS] @ examples.matrix32
                    log_sum[start : start + CHUNK_ROWS] = log_sum_exp(block, normalise=False)

            starts = range(0, len(queries), CHUNK_ROWS)
            if len(starts) > 1:
                # numpy releases the GIL in the product, exp and sums: big batches use every core
                with ThreadPoolExecutor(max_workers=min(len(starts), os.cpu_count() or 1)) as pool:
                    list(pool.map(chunk, starts))
            else:
                chunk(0)
            return LogDensities(logs[0], logs[1] - self._log_count_ratio)
        factor = -2.0 / self.bandwidth**2
        n_pos = self._pos.count
        log_pos, log_neg = np.empty(len(queries)), np.empty(len(queries))
        grad_pos, grad_neg = np.empty_like(queries), np.empty_like(queries)
        for start in range(0, len(queries), CHUNK_ROWS):
            stop = start + CHUNK_ROWS
            block = augmented[start:stop] @ self._matrix
            weights_pos, weights_neg = block[:, :n_pos], block[:, n_pos:]
            log_pos[start:stop] = log_sum_exp(weights_pos, normalise=True)
            log_neg[start:stop] = log_sum_exp(weights_neg, normalise=True)
            grad_pos[start:stop] = factor * (queries[start:stop] - weights_pos @ self._pos.points)
            grad_neg[start:stop] = factor * (queries[start:stop] - weights_neg @ self._neg.points)
        # The means of Eqs. 5-6 divide by the class sizes.
        return LogDensities(log_pos, log_neg - self._log_count_ratio, grad_pos, grad_neg)

    def _single(self, query: FloatArray) -> PredicateEvaluation:
        """:meth:`evaluate` with gradient for one centred query in as few array operations as possible
        (the optimiser's and the latency benchmark's case, where call overhead dominates): one
        exponential over both classes, and one product giving ``d log K+ - d log K-`` at once."""
        exponents = query @ self._linear
        exponents += self._offset
        n_pos = self._pos.count
        positive, negative = exponents[:n_pos], exponents[n_pos:]
        shift_pos, shift_neg = float(positive.max()), float(negative.max())
        positive -= shift_pos
        negative -= shift_neg
        np.exp(exponents, out=exponents)
        total_pos, total_neg = float(positive.sum()), float(negative.sum())
        positive *= -1.0 / total_pos
        negative *= 1.0 / total_neg
        # with signed, normalised weights s: s @ points = E-[p] - E+[p], so the difference of the
        # two classes' log-density gradients is factor * (E-[p] - E+[p]), the query cancelling.
        difference = self._points_t @ exponents
        difference *= -2.0 / self.bandwidth**2
        log_pos = shift_pos + math.log(total_pos)
        log_neg = shift_neg + math.log(total_neg) - self._log_count_ratio
        top = max(log_pos, log_neg)
        log_total = top + math.log1p(math.exp(-abs(log_pos - log_neg)))
        log_p, log_not_p = log_pos - log_total, log_neg - log_total
        return PredicateEvaluation(
            np.array([log_p]),
            np.array([log_not_p]),
            (math.exp(log_not_p) * difference)[None],
            (-math.exp(log_p) * difference)[None],
        )

    def evaluate(self, features: FloatArray, *, gradient: bool = False) -> PredicateEvaluation:
        """``log Pr(C|G)``, ``log (1 - Pr(C|G))`` and optionally their gradients, for (N, D) features."""
        features = np.atleast_2d(np.asarray(features, dtype=np.float64))
        if features.ndim != 2 or features.shape[1] != self.dimension:
            raise ValueError(f"expected {self.dimension}-D features, got shape {features.shape}")
        if gradient and len(features) == 1:
            return self._single(features[0] - self._centre)
        return evaluation_from_densities(self.log_densities(features, gradient=gradient))


def evaluation_from_densities(densities: LogDensities) -> PredicateEvaluation:
    """Eq. 4 in log space: ``log p = log K+ - log(K+ + K-)`` and likewise for ``1 - p``."""
    log_total = np.logaddexp(densities.log_pos, densities.log_neg)
    log_p = densities.log_pos - log_total
    log_not_p = densities.log_neg - log_total
    if densities.grad_pos is None or densities.grad_neg is None:
        return PredicateEvaluation(log_p, log_not_p)
    # d log p = (1 - p) (d log K+ - d log K-);  d log(1 - p) = -p (d log K+ - d log K-).
    difference = densities.grad_pos - densities.grad_neg
    grad_log_p = np.exp(log_not_p)[:, None] * difference
    grad_log_not_p = -np.exp(log_p)[:, None] * difference
    return PredicateEvaluation(log_p, log_not_p, grad_log_p, grad_log_not_p)
