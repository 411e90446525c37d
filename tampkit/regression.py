"""Plan regression (Section 2 of the paper): from a symbolic plan to a geometric one.

Every ``move`` action places its object; a *placement* is that object and the
step that placed it. Walking the visited states from the last back to the
first, each state's placements that have no pose yet are optimised jointly,
with every other object fixed at its pose in that state (the initial pose if
it has not moved, the pose of its current placement otherwise). The final
state thus optimises every moved object's last placement at once; an object
moved more than once gets a pose for each of its placements, solved at the
latest state in which that placement holds.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from tampkit.components import GeometryOptimiser, GeometryRequest, PredicateModel, StageStatus
from tampkit.loading import DomainSpec
from tampkit.mapping import literals_for
from tampkit.model import (
    Failure,
    GeometricPlan,
    GeometricState,
    GeometricStep,
    Pose,
    PrimitiveKind,
    Scene,
    Stage,
    SymbolicPlan,
)
from tampkit.timing import Deadline

Placement = tuple[str, int]
"""An object and the index of the action that placed it."""

Batch = tuple[Placement, ...]
"""Placements optimised together."""


@dataclass(frozen=True)
class RegressionResult:
    """The geometric plan, or the failure with the state it happened in.

    ``solutions`` are the poses found per batch, which the driver hands back
    as ``avoid`` when it backtracks geometrically.
    """

    status: StageStatus
    plan: GeometricPlan | None = None
    solutions: Mapping[Batch, GeometricState] = field(default_factory=dict)
    failure: Failure | None = None


def placements(plan: SymbolicPlan, domain: DomainSpec) -> list[Placement]:
    """The placements of a plan, in plan order."""
    found = []
    for index, action in enumerate(plan.actions):
        primitive = domain.primitive(action.name)
        if primitive.kind is PrimitiveKind.MOVE:
            found.append((action.args[primitive.object_arg], index))
    return found


def _current(all_placements: list[Placement], state_index: int) -> dict[str, Placement]:
    """Each moved object's placement in force in state ``state_index``."""
    current: dict[str, Placement] = {}
    for obj, step in all_placements:
        if step + 1 <= state_index:
            current[obj] = (obj, step)
    return current


def request_seed(*entropy: int) -> int:
    """A seed for one request, independent of the seed of any other ``entropy``
    (numpy's ``SeedSequence``: sums such as ``seed + 100 * attempt`` collide)."""
    return int(np.random.SeedSequence(entropy).generate_state(1)[0])


def regress(
    plan: SymbolicPlan,
    *,
    scene: Scene,
    domain: DomainSpec,
    model: PredicateModel,
    optimiser: GeometryOptimiser,
    avoid: Mapping[Batch, tuple[GeometricState, ...]],
    seed: tuple[int, ...],
    deadline: Deadline,
) -> RegressionResult:
    """Generate poses for every placement of ``plan``; see the module docstring.
    Each request's seed is derived from ``seed`` (the run's seed and the
    attempt) and the state's index (:func:`request_seed`)."""
    all_placements = placements(plan, domain)
    poses: dict[Placement, Pose] = {}
    solutions: dict[Batch, GeometricState] = {}

    def state_at(index: int) -> dict[str, Pose]:
        state = dict(scene.initial.poses)
        for obj, placement in _current(all_placements, index).items():
            if placement in poses:
                state[obj] = poses[placement]
        return state

    for index in range(len(plan.states) - 1, 0, -1):
        batch: Batch = tuple(sorted(p for p in _current(all_placements, index).values() if p not in poses))
        if not batch:
            continue
        place = tuple(obj for obj, _ in batch)
        fixed = {name: pose for name, pose in state_at(index).items() if name not in place}
        request = GeometryRequest(
            scene=scene,
            model=model,
            place=place,
            fixed=GeometricState(fixed),
            literals=tuple(literals_for(model, scene, plan.states[index], place)),
            avoid=avoid.get(batch, ()),
            seed=request_seed(*seed, index),
            deadline=deadline,
        )
        result = optimiser.solve(request)
        if result.status is not StageStatus.OK or result.poses is None:
            assert result.failure is not None
            failure = Failure(
                Stage.GEOMETRY,
                result.failure.reason,
                f"state {index} (after {plan.actions[index - 1]}): {result.failure.message}",
                {**result.failure.details, "state": index, "objects": list(place)},
            )
            return RegressionResult(result.status, solutions=solutions, failure=failure)
        for placement in batch:
            poses[placement] = result.poses[placement[0]]
        solutions[batch] = GeometricState({obj: result.poses[obj] for obj in place})

    steps = tuple(
        GeometricStep(action, domain.primitive(action.name), GeometricState(state_at(index + 1)))
        for index, action in enumerate(plan.actions)
    )
    return RegressionResult(StageStatus.OK, GeometricPlan(scene.initial, steps), solutions)
