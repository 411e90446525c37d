"""The config parameters of the ``kde`` predicate model (``conf/predicates/kde.yaml``)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class LearnedPredicateParams:
    """One learned predicate.

    ``data`` is its labelled dataset (a path, or a file name among the bundled
    datasets). ``arg_types`` lists, per argument, the object types it applies
    to (empty: any type). ``bandwidth`` is ``h`` of Eqs. 5-6 in metres;
    ``null`` chooses it by leave-one-out cross-validation among
    ``bandwidth_candidates``. ``feature_weights`` scales named feature columns
    before the kernel (a diagonal bandwidth: column ``c`` effectively gets
    ``h / weight``); unnamed columns keep weight 1, the paper's isotropic kernel.
    """

    data: str = ""
    arity: int = 2
    arg_types: list[list[str]] = field(default_factory=list)
    bandwidth: float | None = None
    bandwidth_candidates: list[float] = field(default_factory=lambda: [0.005, 0.0075, 0.01, 0.015, 0.02, 0.03, 0.04])
    feature_weights: dict[str, float] = field(default_factory=dict)


@dataclass
class KdeParams:
    """The ``kde`` model: the classification threshold and the learned predicates by name."""

    threshold: float = 0.8
    predicates: dict[str, LearnedPredicateParams] = field(default_factory=dict)
