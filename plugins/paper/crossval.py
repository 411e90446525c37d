"""``report=crossval``: leave-one-out cross-validation of each predicate (Section 5)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from omegaconf import DictConfig
from tampkit_plugins.kde.crossval import confusion, loo_probabilities
from tampkit_plugins.kde.model import KdePredicateModel
from tampkit_plugins.paper.common import components, paper_scene, write_json

from tampkit.errors import InputError


def run(cfg: DictConfig, output_dir: Path) -> dict[str, Any]:
    """Confusion matrices at ``report.threshold`` and over ``report.sweep``; writes ``crossval.json``."""
    model, _ = components(cfg, paper_scene("tray_a", 2))
    if not isinstance(model, KdePredicateModel):
        raise InputError("report=crossval needs predicates=kde: it cross-validates the KDE classifiers")
    threshold = float(cfg.report.threshold)
    result: dict[str, Any] = {"threshold": threshold, "predicates": {}, "sweep": {}}
    for name, learned in model.predicates.items():
        dataset = learned.weighted_dataset
        probabilities = loo_probabilities(dataset, learned.bandwidth)
        matrix = confusion(probabilities, dataset.labels, threshold)
        result["predicates"][name] = matrix.to_dict()
        result["sweep"][name] = {
            f"{t:.2f}": confusion(probabilities, dataset.labels, float(t)).to_dict() for t in cfg.report.sweep
        }
        print(f"{name} (h = {learned.bandwidth}) at {threshold}:")
        print(f"                 predicted {name:>9}  predicted not")
        print(f"  actual {name:>9}  {matrix.tp:>16}  {matrix.fn:>13}")
        print(f"  actual not       {matrix.fp:>16}  {matrix.tn:>13}")
        errors = ", ".join(f"{t}: {m['fn'] + m['fp']}" for t, m in result["sweep"][name].items())
        print(f"  errors by threshold: {errors}")
    write_json(output_dir / "crossval.json", result)
    return result
