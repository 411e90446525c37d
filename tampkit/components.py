"""The contracts between the Algorithm 1 driver and the five component kinds.

Every component is built once per run by a factory that a plugin registers
(see :mod:`tampkit.hookspecs`); the factory receives a
:class:`ComponentContext`. The driver then talks to it only through the
protocol of its kind below, with a request dataclass in and a typed result
out. Failures are results with a :class:`StageStatus` and a
:class:`~tampkit.model.Failure`, never exceptions.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from tampkit.features import PAIR_SIZE, UNARY_SIZE
from tampkit.model import (
    Failure,
    GeometricPlan,
    GeometricState,
    Literal,
    Pose,
    Scene,
    SymbolicPlan,
    SymbolicState,
)
from tampkit.robot import RobotSpec
from tampkit.timing import Deadline

FloatArray = npt.NDArray[np.float64]


class ComponentKind(StrEnum):
    """The five kinds of component; each value is also its config group."""

    SYMBOLIC_PLANNER = "planner"
    PREDICATE_MODEL = "predicates"
    GEOMETRY_OPTIMISER = "optimiser"
    MOTION_PLANNER = "motion"
    SIMULATOR = "simulator"


class StageStatus(StrEnum):
    """How a stage ended."""

    OK = "ok"
    FAILED = "failed"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class ComponentContext:
    """What a factory gets to build its component for one run.

    ``params`` are the component's config parameters, already checked against
    the schema the component registered. ``seed`` is the run's seed: every
    random choice a component makes must flow from it.
    """

    params: Mapping[str, Any]
    scene: Scene
    robot: RobotSpec | None
    seed: int
    output_dir: Path | None = None


def _check_outcome(status: StageStatus, failure: Failure | None, payload: object) -> None:
    if status is StageStatus.OK and (payload is None or failure is not None):
        raise ValueError("an OK result carries its payload and no failure")
    if status is not StageStatus.OK and failure is None:
        raise ValueError("a failed or timed-out result must say why (failure)")


# --- Symbolic planning -------------------------------------------------------


@dataclass(frozen=True)
class SymbolicProblem:
    """A planning problem in the terms of a PDDL domain file.

    ``objects`` maps every object to its PDDL type; ``initial`` holds every
    true atom (learned predicates from the forward mapping, static facts and
    the robot's own); ``goal`` is a PDDL goal expression.
    """

    domain: Path
    objects: Mapping[str, str]
    initial: SymbolicState
    goal: str


@dataclass(frozen=True)
class SymbolicPlanRequest:
    """Asks for a plan. ``previous`` are the plans already returned for this
    problem: the new plan must differ from each of them in what it asks of the
    geometry. ``feedback`` are the failures the later stages reported for
    them, which a planner may turn into symbolic knowledge."""

    problem: SymbolicProblem
    previous: tuple[SymbolicPlan, ...] = ()
    feedback: tuple[Failure, ...] = ()
    deadline: Deadline = field(default_factory=Deadline.never)


@dataclass(frozen=True)
class SymbolicPlanResult:
    """A validated plan with the states it visits, or why there is none."""

    status: StageStatus
    plan: SymbolicPlan | None = None
    failure: Failure | None = None

    def __post_init__(self) -> None:
        _check_outcome(self.status, self.failure, self.plan)


@runtime_checkable
class SymbolicPlanner(Protocol):
    """Plans symbolically (Fast Downward in the paper)."""

    def plan(self, request: SymbolicPlanRequest) -> SymbolicPlanResult:
        """Return a plan differing from ``request.previous``, or a failure."""
        ...


# --- Predicate models ---------------------------------------------------------


@dataclass(frozen=True)
class PredicateSignature:
    """A learned predicate: its arity (1 or 2) and, per argument, the object
    types it applies to (an empty tuple admits every type)."""

    name: str
    arity: int
    arg_types: tuple[tuple[str, ...], ...] = ()

    def __post_init__(self) -> None:
        if self.arity not in (1, 2):
            raise ValueError(f"predicate {self.name!r}: arity must be 1 or 2, got {self.arity}")
        if self.arg_types and len(self.arg_types) != self.arity:
            raise ValueError(f"predicate {self.name!r}: give types for each of its {self.arity} arguments")

    def admits(self, types: tuple[str, ...]) -> bool:
        """Whether objects of these types may be its arguments."""
        return not self.arg_types or all(
            not allowed or t in allowed for t, allowed in zip(types, self.arg_types, strict=True)
        )

    @property
    def feature_size(self) -> int:
        """17 for a pair of objects (Eq. 2 of the paper), 10 for one (Eq. 3)."""
        return PAIR_SIZE if self.arity == 2 else UNARY_SIZE


@dataclass(frozen=True)
class PredicateEvaluation:
    """``Pr(C|G)`` for a batch of N feature vectors, in log space.

    ``log_p`` and ``log_not_p`` have shape (N,); the gradients, present when
    asked for, have shape (N, D) and are taken with respect to the features.
    """

    log_p: FloatArray
    log_not_p: FloatArray
    grad_log_p: FloatArray | None = None
    grad_log_not_p: FloatArray | None = None


@runtime_checkable
class PredicateModel(Protocol):
    """The learned classifier behind each geometric predicate.

    It sees only feature vectors (:mod:`tampkit.features`); the forward
    mapping over a whole scene is :func:`tampkit.mapping.classify`.
    """

    @property
    def signatures(self) -> Mapping[str, PredicateSignature]:
        """The predicates the model knows, by name."""
        ...

    @property
    def threshold(self) -> float:
        """The probability above which an atom is taken to hold (0.8 in the paper)."""
        ...

    def evaluate(self, predicate: str, features: FloatArray, *, gradient: bool = False) -> PredicateEvaluation:
        """Evaluate ``predicate`` on features of shape (N, D)."""
        ...


# --- Geometry -----------------------------------------------------------------


@dataclass(frozen=True)
class GeometryRequest:
    """Asks for poses of the objects in ``place`` that make every literal hold.

    ``fixed`` holds the poses of every other object. ``avoid`` are earlier
    solutions for the same placement that later stages rejected: the new
    solution must differ from them (the paper's masks, Eqs. 7 and 8).
    ``seed`` seeds the request's random choices: the driver derives it from the
    run's seed, the symbolic and geometric attempt and the plan state, so that
    no two requests of a run, or of runs with different seeds, share a stream.
    """

    scene: Scene
    model: PredicateModel
    place: tuple[str, ...]
    fixed: GeometricState
    literals: tuple[Literal, ...]
    avoid: tuple[GeometricState, ...] = ()
    seed: int = 0
    deadline: Deadline = field(default_factory=Deadline.never)


@dataclass(frozen=True)
class GeometryResult:
    """The poses found for the placed objects and ``Pr(S|G)`` there, or why none."""

    status: StageStatus
    poses: Mapping[str, Pose] | None = None
    probability: float = 0.0
    failure: Failure | None = None

    def __post_init__(self) -> None:
        _check_outcome(self.status, self.failure, self.poses)


@runtime_checkable
class GeometryOptimiser(Protocol):
    """Finds geometric states for symbolic ones (the reverse mapping)."""

    def solve(self, request: GeometryRequest) -> GeometryResult:
        """Return poses for ``request.place``, or a failure."""
        ...


# --- Motion -------------------------------------------------------------------


@dataclass(frozen=True)
class MotionRequest:
    """Asks for grasps and arm trajectories for every step of ``plan``."""

    plan: GeometricPlan
    deadline: Deadline = field(default_factory=Deadline.never)


@dataclass(frozen=True)
class MotionResult:
    """The plan with grasps and trajectories filled in, or why not (the
    failure's details name the step)."""

    status: StageStatus
    plan: GeometricPlan | None = None
    failure: Failure | None = None

    def __post_init__(self) -> None:
        _check_outcome(self.status, self.failure, self.plan)


@runtime_checkable
class MotionPlanner(Protocol):
    """Plans the robot's motions (RRT in the paper) for the run's robot and scene."""

    def plan(self, request: MotionRequest) -> MotionResult:
        """Return the plan with motions, or a failure."""
        ...


# --- Simulation ---------------------------------------------------------------


@dataclass(frozen=True)
class ObjectTrack:
    """An object's pose over simulated time."""

    times: tuple[float, ...]
    poses: tuple[Pose, ...]


@dataclass(frozen=True, eq=False)
class RobotTrack:
    """The robot over simulated time, enough to draw it as a stick figure.

    ``times`` are the robot's own samples (a simulator may sample it less
    often than the objects). ``links`` names the robot's links (the URDF's),
    every parent before its children; ``parents[i]`` is the index in
    ``links`` of link ``i``'s parent (``-1`` for the root);
    ``positions[t, i]`` is the world position (x, y, z) of link ``i``'s frame
    at ``times[t]``, an array of shape ``(len(times), len(links), 3)``."""

    times: tuple[float, ...]
    links: tuple[str, ...]
    parents: tuple[int, ...]
    positions: FloatArray


@dataclass(frozen=True)
class SimulationRequest:
    """Asks to execute ``plan`` (with its trajectories) in physics."""

    plan: GeometricPlan
    deadline: Deadline = field(default_factory=Deadline.never)


@dataclass(frozen=True)
class SimulationResult:
    """The simulated poses after each step (one state per step), the track of
    every object and of the robot (``None`` when the plan ran without it), the
    simulated time at which each executed step began (``step_starts[i]`` for
    step ``i + 1``), or why the execution failed."""

    status: StageStatus
    states: tuple[GeometricState, ...] | None = None
    tracks: Mapping[str, ObjectTrack] = field(default_factory=dict)
    failure: Failure | None = None
    robot_track: RobotTrack | None = None
    step_starts: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        _check_outcome(self.status, self.failure, self.states)


@runtime_checkable
class Simulator(Protocol):
    """Executes a geometric plan in physics before the robot does."""

    def simulate(self, request: SimulationRequest) -> SimulationResult:
        """Return the simulated outcome of every step, or a failure."""
        ...


COMPONENT_PROTOCOLS: Mapping[ComponentKind, type] = {
    ComponentKind.SYMBOLIC_PLANNER: SymbolicPlanner,
    ComponentKind.PREDICATE_MODEL: PredicateModel,
    ComponentKind.GEOMETRY_OPTIMISER: GeometryOptimiser,
    ComponentKind.MOTION_PLANNER: MotionPlanner,
    ComponentKind.SIMULATOR: Simulator,
}
