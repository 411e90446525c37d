"""A geometry optimiser that samples poses on the supporting surfaces and keeps the best.

The example third-party plugin of the tampkit README: a baseline to compare
the BFGS optimiser against. For each object to place (one after the other),
it draws ``samples`` positions over the footprints of the objects the literals
want it above, resting on their tops, scores every candidate with
``log Pr(S|G)`` through the learned predicate model, and keeps the best.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind, GeometryRequest, GeometryResult, StageStatus
from tampkit.mapping import log_probability
from tampkit.model import Failure, Pose, Stage
from tampkit.registry import ComponentRegistry


@dataclass
class SamplingParams:
    """Parameters of the sampling optimiser."""

    samples: int = 400
    """Candidate positions drawn per object."""
    threshold: float = 0.8
    """The least ``Pr(S|G)`` accepted."""


class SamplingOptimiser:
    """Best-of-N sampling on supporting surfaces (see the module docstring)."""

    def __init__(self, context: ComponentContext) -> None:
        self.samples = int(context.params["samples"])
        self.threshold = float(context.params["threshold"])

    def solve(self, request: GeometryRequest) -> GeometryResult:
        """For each object to place, the best of ``samples`` random poses on what it
        must stand above; a failure where the placement's ``Pr`` stays under ``threshold``."""
        rng = np.random.default_rng(request.seed)
        poses = dict(request.fixed.poses)
        for name in request.place:
            supports = [
                lit.atom.args[1]
                for lit in request.literals
                if lit.positive and lit.atom.predicate == "above" and lit.atom.args[0] == name
            ]
            candidates = [s for s in supports if s in poses]
            if not candidates:
                return _failed(f"{name} has no placed object to stand above", name)
            best, best_score = None, -math.inf
            for _ in range(self.samples):
                support = request.scene.object(candidates[rng.integers(len(candidates))])
                base = poses[support.name].position
                x, y = (rng.uniform(-0.5, 0.5, 2) * np.array(support.size[:2])) + base[:2]
                pose = Pose((float(x), float(y), base[2] + support.size[2]))
                state = request.fixed.with_poses({**poses, name: pose})
                own = [
                    lit
                    for lit in request.literals
                    if lit.atom.args[0] == name and all(a in state for a in lit.atom.args)
                ]
                score = log_probability(request.model, request.scene, state, own)
                if score > best_score:
                    best, best_score = pose, score
            assert best is not None
            poses[name] = best
        state = request.fixed.with_poses({n: poses[n] for n in request.place})
        probability = math.exp(log_probability(request.model, request.scene, state, request.literals))
        if probability < self.threshold:
            return _failed(f"the best sample reaches Pr(S|G) = {probability:.3f} < {self.threshold}", *request.place)
        return GeometryResult(StageStatus.OK, poses={n: poses[n] for n in request.place}, probability=probability)


def _failed(message: str, *objects: str) -> GeometryResult:
    return GeometryResult(
        StageStatus.FAILED, failure=Failure(Stage.GEOMETRY, "no_geometry", message, {"objects": list(objects)})
    )


@hookimpl
def tampkit_register_components(registry: ComponentRegistry) -> None:
    """Register the sampling optimiser."""
    registry.add(
        ComponentKind.GEOMETRY_OPTIMISER,
        "sampling",
        SamplingOptimiser,
        params=SamplingParams,
        description="best-of-N sampling on supporting surfaces (example third-party plugin)",
    )
