"""What observers are told about a run when it starts."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tampkit.components import PredicateModel
from tampkit.model import Scene
from tampkit.robot import RobotSpec


@dataclass(frozen=True)
class RunInfo:
    """A run about to start: its scene, robot, the component chosen for each
    kind (by name), the backtracking limits, the seed, where files go, the
    ``output`` config section (what reporter plugins should write), and the
    run's predicate model (for reporters that draw probabilities)."""

    scene: Scene
    robot: RobotSpec | None
    components: Mapping[str, str]
    geometric_backtracks: int
    symbolic_backtracks: int
    seed: int
    output_dir: Path | None
    output: Mapping[str, Any] = field(default_factory=dict)
    predicates: PredicateModel | None = None
