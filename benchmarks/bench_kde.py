"""Speed of the KDE predicate classifier against scikit-learn's KernelDensity.

The ``above`` model: 2000 examples in 17-D. Measures one probability with its
gradient (median latency), batched classification throughput, and the same
ratio ``K+/(K+ + K-)`` from two scikit-learn ``KernelDensity`` estimators
(Gaussian kernel ``exp(-d^2 / 2s^2)`` with ``s = h / sqrt(2)``, the kernel of
Eqs. 5-6) on the same queries. Prints its figures as JSON on the last line.

    .venv/bin/python benchmarks/bench_kde.py
"""

from __future__ import annotations

import os

# Small (N x 18) @ (18 x 2000) products gain nothing from a second BLAS thread, and on a
# shared two-core machine the thread hand-off costs more than the product: one thread, for both.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import json
import math
import statistics
import time

import numpy as np
from omegaconf import OmegaConf
from sklearn.neighbors import KernelDensity
from tampkit_plugins.kde import build

from tampkit import resources
from tampkit.components import ComponentContext
from tampkit.model import GeometricState, Scene

PREDICATE = "above"
BATCH = 100_000
SKLEARN_BATCH = 5_000
TARGETS = {"single_with_gradient_us": 60.0, "batch_per_second": 100_000.0, "speedup_vs_sklearn": 10.0}


def main() -> None:
    """Time the classifier against scikit-learn and print the figures, the last line as JSON."""
    params = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "predicates" / "kde.yaml").params)
    empty = Scene("bench", (), GeometricState({}), "(and)")
    model = build(ComponentContext(params=params, scene=empty, robot=None, seed=0))  # type: ignore[arg-type]
    learned = model.predicates[PREDICATE]
    examples = learned.dataset.features
    rng = np.random.default_rng(0)
    queries = examples[rng.integers(len(examples), size=BATCH)].copy()
    queries[:, 6:9] += rng.normal(0.0, 0.02, size=(BATCH, 3))

    latencies = []
    for row in queries[:3000]:
        start = time.perf_counter()
        model.evaluate(PREDICATE, row[None, :], gradient=True)
        latencies.append(time.perf_counter() - start)
    single_us = statistics.median(latencies[500:]) * 1e6

    start = time.perf_counter()
    ours = model.evaluate(PREDICATE, queries)
    batch_per_second = BATCH / (time.perf_counter() - start)

    bandwidth = learned.bandwidth / math.sqrt(2.0)
    weighted = learned.weighted_dataset
    positive = KernelDensity(kernel="gaussian", bandwidth=bandwidth).fit(weighted.positives)
    negative = KernelDensity(kernel="gaussian", bandwidth=bandwidth).fit(weighted.negatives)
    subset = queries[:SKLEARN_BATCH] * learned.weights
    start = time.perf_counter()
    log_pos = positive.score_samples(subset)
    log_neg = negative.score_samples(subset)
    sklearn_per_second = SKLEARN_BATCH / (time.perf_counter() - start)
    sklearn_p = np.exp(log_pos - np.logaddexp(log_pos, log_neg))
    agreement = float(np.abs(sklearn_p - np.exp(ours.log_p[:SKLEARN_BATCH])).max())

    figures = {
        "model": {"predicate": PREDICATE, "examples": len(examples), "dimension": examples.shape[1]},
        "single_with_gradient_us": round(single_us, 1),
        "batch_per_second": round(batch_per_second),
        "sklearn_batch_per_second": round(sklearn_per_second),
        "speedup_vs_sklearn": round(batch_per_second / sklearn_per_second, 1),
        "max_probability_difference_vs_sklearn": agreement,
        "targets": TARGETS,
    }
    print(f"one probability with gradient: {single_us:.1f} us (target <= 60)")
    print(f"batched: {batch_per_second:,.0f} evaluations/s (target >= 100,000)")
    print(f"scikit-learn KernelDensity: {sklearn_per_second:,.0f} evaluations/s; ours {figures['speedup_vs_sklearn']}x")
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
